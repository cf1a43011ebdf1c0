#!/usr/bin/python3
"""scripts/scaling.py and scripts/plot_scaling.py work, and their output is valid.

    scaling_test.py --source SOURCE_ROOT --binary BUILD/studies/uvmsbench [--mpiexec MPIRUN]

Runs the scaling benchmark's --smoke sweep (tiny sizes, a few seconds; under mpirun too when
--mpiexec is given) into a temporary folder and checks its table: valid against
results/benchmarks/scaling.schema.json, one run per point of every sweep, rows = controllers x
trials, one measured process per rank, a positive peak resident memory for each. The figure is
drawn from it twice and must be the same PNG bytes. The published results/benchmarks/scaling.json,
if there is one, must be valid too. Bad input must exit 2 with one line naming the argument.
Checks correctness only: no timing is compared with anything (timed tests are forbidden).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # plot_scaling is imported from the source tree
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def run(*argv, timeout=120):
    return subprocess.run([sys.executable, *argv], capture_output=True, text=True, timeout=timeout)


def check_table(doc, mpiexec):
    """The smoke table: one run per point of every sweep, rows = controllers x trials, one
    measured process per rank, each with a positive peak resident memory."""
    check(doc["mode"] == "smoke", f"mode {doc['mode']!r}, expected 'smoke'")
    sweeps = [r["sweep"] for r in doc["runs"]]
    expected = {"duration": len(doc["duration"]["duration_s"]),
                "trials": len(doc["trials"]["trials"]), "threads": 2,
                "ranks": 2 if mpiexec else 0, "memory": len(doc["memory"]["rows"])}
    for name, count in expected.items():
        check(sweeps.count(name) == count,
              f"{sweeps.count(name)} runs of sweep {name}, expected {count}")
    for i, r in enumerate(doc["runs"]):
        check(r["rows"] == r["trials"] * doc["controllers"],
              f"runs/{i}: {r['rows']} rows for {r['trials']} trials of {doc['controllers']}")
        check(len(r["processes"]) == r["ranks"],
              f"runs/{i}: {len(r['processes'])} processes measured for {r['ranks']} ranks")
        check(all(p["peak_rss_bytes"] > 0 for p in r["processes"]),
              f"runs/{i}: a process without a peak resident memory")
        check(r["files_bytes"]["table.json"] > 0, f"runs/{i}: an empty table")
        check(r["table_wall_time_s"] is not None, f"runs/{i}: the table's timing not found")
        check("--threads" in r["command"] and str(r["threads"]) in r["command"],
              f"runs/{i}: the command does not name its threads")
    roles = set(doc["memory"]["roles"])
    want = {"writer", "other"} if mpiexec else {"single"}
    check(roles == want, f"memory roles {sorted(roles)}, expected {sorted(want)}")
    check(doc["ranks"] is not None if mpiexec else doc["ranks"] is None,
          f"ranks {doc['ranks']!r} with mpiexec {mpiexec!r}")


def check_figure(plot, scripts, table, tmp):
    """The figure drawn twice from `table` is the same PNG bytes."""
    # The command once, then the module's plot() again in this process (one matplotlib
    # import less): the same table must give the same bytes.
    first, second = os.path.join(tmp, "scaling0.png"), os.path.join(tmp, "scaling1.png")
    p = run(plot, "--in", table, "--out", first)
    check(p.returncode == 0, f"plot_scaling.py: exit {p.returncode}:\n{p.stderr}")
    sys.path.insert(0, scripts)
    import plot_scaling  # noqa: E402
    plot_scaling.plot(plot_scaling.load(table), second)
    pngs = []
    for png in (first, second):
        if os.path.exists(png):
            with open(png, "rb") as f:
                pngs.append(f.read())
    check(len(pngs) == 2 and pngs[0][:8] == b"\x89PNG\r\n\x1a\n", "no PNG written")
    check(len(pngs) == 2 and pngs[0] == pngs[1], "the figure's bytes differ between two draws")


def check_bad_input(scaling, plot, validator, binary, tmp):
    """Bad input exits 2 with one line naming the argument, before any run."""
    out = ["--out", os.path.join(tmp, "x.json")]
    for argv, needle in (
            (["--uvmsbench", os.path.join(tmp, "missing"), *out], "--uvmsbench"),
            (["--uvmsbench", binary, "--study", os.path.join(tmp, "no.json"), *out], "--study"),
            (["--uvmsbench", binary, "--repeats", "0", *out], "--repeats"),
            (["--uvmsbench", binary, "--out", os.path.join(tmp, "no", "dir.json")], "--out")):
        p = run(scaling, *argv)
        lines = p.stderr.strip().splitlines()
        check(p.returncode == 2 and len(lines) == 1 and needle in p.stderr,
              f"scaling.py {argv}: exit {p.returncode}, expected 2 and one line naming "
              f"{needle}:\n{p.stderr}")
    p = run(plot, "--in", validator)
    check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1,
          f"plot_scaling.py on a Python file: exit {p.returncode}, expected 2:\n{p.stderr}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True)
    parser.add_argument("--binary", required=True)
    parser.add_argument("--mpiexec", default="")
    a = parser.parse_args()
    scripts = os.path.join(a.source, "scripts")
    scaling = os.path.join(scripts, "scaling.py")
    plot = os.path.join(scripts, "plot_scaling.py")
    validator = os.path.join(scripts, "validate_results.py")
    schemas = os.path.join(a.source, "results", "benchmarks")
    with tempfile.TemporaryDirectory() as tmp:
        table = os.path.join(tmp, "scaling.json")
        mpi = ["--mpiexec", a.mpiexec] if a.mpiexec else ["--no-mpi"]
        p = run(scaling, "--uvmsbench", a.binary, "--smoke", "--quiet", "--out", table, *mpi)
        check(p.returncode == 0, f"scaling.py --smoke: exit {p.returncode}:\n{p.stderr}")
        if p.returncode != 0:
            return report()

        v = run(validator, "--schemas", schemas, table)
        check(v.returncode == 0, f"the smoke table is not valid:\n{v.stderr}")

        with open(table, encoding="utf-8") as f:
            doc = json.load(f)
        check_table(doc, a.mpiexec)
        check_figure(plot, scripts, table, tmp)
        check_bad_input(scaling, plot, validator, a.binary, tmp)

    published = os.path.join(schemas, "scaling.json")
    if os.path.exists(published):
        v = run(validator, "--schemas", schemas, published)
        check(v.returncode == 0, f"the published {published} is not valid:\n{v.stderr}")
    return report()


def report():
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    print(f"scaling_test: {'FAILED' if failures else 'passed'}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
