#!/usr/bin/python3
"""How a study's cost grows: wall time against duration, trials, threads and MPI ranks, and the
peak resident memory of every process against the number of rows (issue 14, docs/scaling.md).

    scripts/scaling.py --uvmsbench BUILD/studies/uvmsbench            # default sweep, < 6 min
    scripts/scaling.py --uvmsbench BUILD/studies/uvmsbench --full     # adds 10^5 rows
    scripts/scaling.py --uvmsbench BUILD/studies/uvmsbench --smoke --out /tmp/s.json  # seconds

Each run is `uvmsbench run STUDY --out TABLE --threads N --set duration_s=.. --set trials=..`
(under `mpirun -np K` for the rank runs) in a temporary folder. The script times the whole
process from the outside (startup and the table's writing included) and reads the peak resident
set of every process from the kernel's rusage of that process (os.wait4, ru_maxrss): under
mpirun each rank runs under this same script's `--probe` mode, which starts the rank, waits for
it and writes its own rusage to a file named by the rank. Rows are controllers x trials; the
table's bytes, and those of any file written beside it (rows streamed as JSON Lines, say), are
counted without loading them.

Sweeps (1 thread and 1 process unless named):
- duration: duration_s in {2, 4, 8, 16} at 16 trials: fit time = a + b duration;
- trials: trials in {4, 8, 16, 32} at 8 s: fit time = a + b trials;
- threads: 1 and 2 threads on 32 trials of 16 s: the speed-up T1 / T2 (target > 1.85);
- ranks: mpirun -np 1 and -np 2, 1 thread each, on the same workload;
- memory: 10^3 and 10^4 rows (and 10^5 with --full) of 0.5 s trials under mpirun -np 2: the
  peak resident memory of the writer rank (rank 0, which writes the table) and of the other,
  against the targets 300 MB and 50 MB at 10^5 rows, and the table's bytes per row.
Every timed point runs --repeats times (default 3) and keeps the fastest run, the one least
disturbed by other work on the machine; every run is recorded. --sweeps picks some of them
(`--sweeps memory`: the memory alone, which the load of the machine does not disturb); the
others are null in the table.

Writes --out (default results/benchmarks/scaling.json, schema uvmsbench.scaling/1, described by
results/benchmarks/scaling.schema.json) atomically, with the machine's load average at start and
end: timings taken while other processes load the CPUs measure the machine, not the program.
scripts/plot_scaling.py draws the figure from it.

Exit codes: 0 written; 2 bad input (one line naming the argument, the value and what was
expected); 1 a run failed (its command and the end of its stderr on stderr).
"""

import argparse
import json
import math
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from uvms_tools import write_atomic  # noqa: E402

SCHEMA = "uvmsbench.scaling/1"
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
MB = 1e6

# Issue 14's targets.
THREAD_SPEEDUP_TARGET = 1.85  # at 2 threads
WRITER_RSS_TARGET_MB = 300.0  # at 10^5 rows
OTHER_RSS_TARGET_MB = 50.0
TARGET_ROWS = 100000

# The sizes of each mode. "memory_rows" are rounded up to whole trials of every controller.
MODES = {
    "default": {
        "durations_s": [2, 4, 8, 16], "duration_trials": 16,
        "trials": [4, 8, 16, 32], "trials_duration_s": 8,
        "speedup_trials": 32, "speedup_duration_s": 16,
        "memory_rows": [1000, 10000], "memory_duration_s": 0.5,
    },
    "full": {
        "durations_s": [2, 4, 8, 16], "duration_trials": 16,
        "trials": [4, 8, 16, 32], "trials_duration_s": 8,
        "speedup_trials": 32, "speedup_duration_s": 16,
        "memory_rows": [1000, 10000, 100000], "memory_duration_s": 0.5,
    },
    # Tiny sizes for the test: proves the script and its output, measures nothing.
    "smoke": {
        "durations_s": [0.2, 0.4], "duration_trials": 1,
        "trials": [1, 2], "trials_duration_s": 0.2,
        "speedup_trials": 2, "speedup_duration_s": 0.2,
        "memory_rows": [12, 24], "memory_duration_s": 0.2,
    },
}


class InputError(Exception):
    """Bad input: exit 2 with this one line."""


class RunFailed(Exception):
    """A measured run did not succeed: exit 1."""


# --- measuring one process ----------------------------------------------------------------------

def run_measured(argv, stdout, stderr):
    """Runs argv to its end; (exit code, wall time [s], peak resident set [bytes]) of that one
    process, the peak from its rusage (Linux reports ru_maxrss in KiB). SIGTERM and SIGINT are
    passed on to it, so that mpirun can stop a rank through its probe."""
    start = time.monotonic()
    child = subprocess.Popen(argv, stdout=stdout, stderr=stderr)
    forward = lambda signum, _frame: child.send_signal(signum)  # noqa: E731
    previous = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        while True:
            try:
                _, status, usage = os.wait4(child.pid, 0)
                break
            except InterruptedError:
                continue
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    wall = time.monotonic() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    return child.returncode, wall, usage.ru_maxrss * 1024


def rank_of_environment():
    for name in ("OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"):
        if name in os.environ:
            return int(os.environ[name])
    return 0


def probe(folder, argv):
    """--probe mode, one per MPI rank: runs argv, writes FOLDER/rank.R.json, exits with its code."""
    rank = rank_of_environment()
    code, wall, rss = run_measured(argv, None, None)
    with open(os.path.join(folder, f"rank.{rank}.json"), "w", encoding="utf-8") as f:
        json.dump({"rank": rank, "exit_code": code, "wall_time_s": wall, "peak_rss_bytes": rss}, f)
    return code


# --- one uvmsbench run --------------------------------------------------------------------------

def metric_overrides(duration):
    """The study's metric windows shrunk to fit a short trial: the transient phase is its first
    quarter, the tracking window runs to the end. Every metric of a row is still computed, so a
    row holds as many numbers as in the full study."""
    return ["--set", f"metrics.transient_s={duration / 4:g}", "--set",
            "metrics.tracking_duration_s=0"]


def table_timing(path):
    """The table's own "timing" object (the trial loop's wall time), read from the end of the
    file without loading it: a table of 10^5 rows is hundreds of MB. None when it is not there."""
    with open(path, "rb") as f:
        f.seek(max(0, os.path.getsize(path) - 65536))
        tail = f.read().decode("utf-8", errors="replace")
    match = re.search(r'"timing"\s*:\s*(\{[^{}]*\})', tail)
    if not match:
        return None
    try:
        return json.loads(match.group(1))
    except ValueError:
        return None


class Runner:
    def __init__(self, args, controllers):
        self.binary = args.uvmsbench
        self.study = args.study
        self.mpiexec = args.mpiexec
        self.controllers = controllers
        self.work = tempfile.mkdtemp(prefix="uvms-scaling-")
        self.runs = []
        self.verbose = not args.quiet

    def close(self):
        shutil.rmtree(self.work, ignore_errors=True)

    def run(self, sweep, duration, trials, threads=1, ranks=None):
        """One run; ranks=None runs the program alone, ranks=K under mpirun -np K. Returns its
        record, appended to self.runs."""
        index = len(self.runs)
        folder = os.path.join(self.work, f"run{index:03d}")
        os.mkdir(folder)
        table = os.path.join(folder, "table.json")
        command = [self.binary, "run", self.study, "--out", table, "--threads", str(threads),
                   "--set", f"duration_s={duration:g}", "--set", f"trials={trials}"]
        command += metric_overrides(duration)
        probes = os.path.join(folder, "ranks")
        if ranks is not None:
            os.mkdir(probes)
            command = [self.mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(ranks),
                       sys.executable, os.path.abspath(__file__), "--probe", probes, "--"] + command
        load_before = os.getloadavg()[0]
        with open(os.path.join(folder, "stdout"), "wb") as out, \
                open(os.path.join(folder, "stderr"), "wb") as err:
            code, wall, rss = run_measured(command, out, err)
        if code != 0:
            with open(os.path.join(folder, "stderr"), "rb") as f:
                tail = f.read().decode("utf-8", errors="replace").strip().splitlines()[-5:]
            raise RunFailed(f"exit code {code}: {shlex.join(command)}\n" + "\n".join(tail))
        if ranks is None:
            processes = [{"rank": 0, "role": "single", "wall_time_s": wall, "peak_rss_bytes": rss}]
        else:
            processes = []
            for r in range(ranks):
                path = os.path.join(probes, f"rank.{r}.json")
                try:
                    with open(path, encoding="utf-8") as f:
                        p = json.load(f)
                except (OSError, ValueError) as e:
                    raise RunFailed(f"no measurement of rank {r} ({path}: {e}): {shlex.join(command)}")
                processes.append({"rank": r, "role": "writer" if r == 0 else "other",
                                  "wall_time_s": p["wall_time_s"],
                                  "peak_rss_bytes": p["peak_rss_bytes"]})
        # The table and whatever the run wrote beside it (a JSON Lines file of rows, say).
        files = {name: os.path.getsize(os.path.join(folder, name)) for name in sorted(os.listdir(folder))
                 if name not in ("stdout", "stderr", "ranks")}
        if "table.json" not in files:
            raise RunFailed(f"no table written: {shlex.join(command)}")
        rows = self.controllers * trials
        timing = table_timing(table)
        if ranks is not None and timing and timing.get("ranks") != ranks:
            # A program built without MPI runs as `ranks` separate copies of the whole study.
            raise RunFailed(f"the table says {timing.get('ranks')} rank(s) under mpirun -np {ranks}: "
                            f"is {self.binary} built with MPI? (else --no-mpi): {shlex.join(command)}")
        record = {
            "sweep": sweep,
            # The temporary folder is gone after the run: named $WORK.
            "command": [c.replace(self.work, "$WORK") for c in command],
            "duration_s": duration,
            "trials": trials,
            "threads": threads,
            "ranks": ranks if ranks is not None else 1,
            "mpirun": ranks is not None,
            "rows": rows,
            "wall_time_s": wall,
            "table_wall_time_s": timing.get("wall_time_s") if timing else None,
            "load_1min_before": load_before,
            "processes": processes,
            "files_bytes": files,
            "written_bytes_per_row": sum(files.values()) / rows,
        }
        self.runs.append(record)
        shutil.rmtree(folder, ignore_errors=True)  # a 10^5-row table is hundreds of MB
        if self.verbose:
            peaks = ", ".join(f"{p['role']} {p['peak_rss_bytes'] / MB:.1f} MB" for p in processes)
            print(f"[{index:3d}] {sweep:8s} duration {duration:g} s, {trials} trials, "
                  f"{threads} thread(s), {record['ranks']} rank(s){' (mpirun)' if ranks else ''}: "
                  f"{wall:.3f} s, {peaks}, load {load_before:.2f}", file=sys.stderr, flush=True)
        return record

    def best(self, repeats, sweep, *args, **kwargs):
        """The fastest of `repeats` runs of one point: its wall time [s]."""
        return min(self.run(sweep, *args, **kwargs)["wall_time_s"] for _ in range(repeats))


# --- analysis -----------------------------------------------------------------------------------

def linear_fit(xs, ys):
    """Least squares y = a + b x: {"a", "b", "r2"}."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    b = sxy / sxx
    a = my - b * mx
    ss_res = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    return {"a": a, "b": b, "r2": 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0}


def memory_summary(runs):
    """Peak resident memory against rows for each rank role, its linear fit (the slope is the
    memory per row), and the targets at 10^5 rows: measured when the sweep reached them, else
    extrapolated from the fit and marked so."""
    roles = {}
    for run in runs:
        for p in run["processes"]:
            entry = roles.setdefault(p["role"], {"rows": [], "peak_rss_bytes": []})
            entry["rows"].append(run["rows"])
            entry["peak_rss_bytes"].append(p["peak_rss_bytes"])
    out = {}
    for role, entry in sorted(roles.items()):
        # With several ranks in one role, the largest of them at each size.
        by_rows = {}
        for r, b in zip(entry["rows"], entry["peak_rss_bytes"]):
            by_rows[r] = max(b, by_rows.get(r, 0))
        rows = sorted(by_rows)
        peaks = [by_rows[r] for r in rows]
        fit = linear_fit(rows, peaks) if len(rows) >= 2 else None
        target = WRITER_RSS_TARGET_MB if role in ("writer", "single") else OTHER_RSS_TARGET_MB
        reached = [r for r in rows if r >= TARGET_ROWS]
        if reached:  # the sweep's rows are whole trials of every controller: 100,008 for 10^5
            at_target, how = by_rows[reached[0]] / MB, "measured"
        elif fit:
            at_target, how = (fit["a"] + fit["b"] * TARGET_ROWS) / MB, "extrapolated"
        else:
            at_target, how = None, "none"
        out[role] = {
            "rows": rows,
            "peak_rss_bytes": peaks,
            "fit": fit,
            "rss_bytes_per_row": fit["b"] if fit else None,
            "target_rows": TARGET_ROWS,
            "target_mb": target,
            "at_target_rows_mb": at_target,
            "at_target_rows_is": how,
            "target_met": None if at_target is None else at_target < target,
        }
    return out


def speedups(runs, target=None):
    """T(1) / T(2) from the fastest run of each: of the whole process (startup, mpirun and the
    table's writing included) and of the trial loop alone (the table's timing.wall_time_s)."""
    t1 = min(r["wall_time_s"] for r in runs[1])
    t2 = min(r["wall_time_s"] for r in runs[2])
    out = {"time_1_s": t1, "time_2_s": t2, "speedup": t1 / t2, "ideal": 2.0}
    loops = [[r["table_wall_time_s"] for r in runs[k]] for k in (1, 2)]
    if all(v is not None for v in loops[0] + loops[1]):
        out.update({"trial_loop_1_s": min(loops[0]), "trial_loop_2_s": min(loops[1]),
                    "trial_loop_speedup": min(loops[0]) / min(loops[1])})
    if target is not None:
        out.update({"target": target, "target_met": t1 / t2 > target})
    return out


# --- the sweeps ---------------------------------------------------------------------------------

SWEEPS = ("duration", "trials", "threads", "ranks", "memory")


def sweep(runner, sizes, repeats, with_mpi, selected):
    """The selected sweeps; those not selected (or ranks without MPI) are None."""
    results = dict.fromkeys(SWEEPS)
    if "duration" in selected:
        ds = sizes["durations_s"]
        times = [runner.best(repeats, "duration", d, sizes["duration_trials"]) for d in ds]
        results["duration"] = {"trials": sizes["duration_trials"], "duration_s": ds,
                               "wall_time_s": times, "fit": linear_fit(ds, times)}
    if "trials" in selected:
        ns = sizes["trials"]
        times = [runner.best(repeats, "trials", sizes["trials_duration_s"], n) for n in ns]
        results["trials"] = {"duration_s": sizes["trials_duration_s"], "trials": ns,
                             "wall_time_s": times, "fit": linear_fit(ns, times)}

    work = (sizes["speedup_duration_s"], sizes["speedup_trials"])
    # Interleaved, 1 then 2 in each round, so that a change of load hits both alike.
    if "threads" in selected:
        t = {1: [], 2: []}
        for _ in range(repeats):
            for threads in (1, 2):
                t[threads].append(runner.run("threads", *work, threads=threads))
        results["threads"] = dict(speedups(t, THREAD_SPEEDUP_TARGET), duration_s=work[0],
                                  trials=work[1])
    if "ranks" in selected and with_mpi:
        t = {1: [], 2: []}
        for _ in range(repeats):
            for ranks in (1, 2):
                t[ranks].append(runner.run("ranks", *work, ranks=ranks))
        results["ranks"] = dict(speedups(t), duration_s=work[0], trials=work[1])
    if "memory" not in selected:
        return results

    memory_runs = []
    for target_rows in sizes["memory_rows"]:
        trials = math.ceil(target_rows / runner.controllers)
        memory_runs.append(runner.run("memory", sizes["memory_duration_s"], trials,
                                      ranks=2 if with_mpi else None))
    rows = [r["rows"] for r in memory_runs]
    written = [sum(r["files_bytes"].values()) for r in memory_runs]
    fit = linear_fit(rows, written) if len(rows) >= 2 else None
    results["memory"] = {
        "duration_s": sizes["memory_duration_s"],
        "ranks": 2 if with_mpi else 1,
        "roles": memory_summary(memory_runs),
        "rows": rows,
        "written_bytes": written,
        # The slope is what a row adds to the files; the intercept the statistics of the table.
        "written_bytes_fit": fit,
        "written_bytes_per_row": fit["b"] if fit else None,
    }
    return results


# --- command line -------------------------------------------------------------------------------

def fail(argument, value, expected):
    raise InputError(f"scaling.py: {argument}: {value}: expected {expected}")


def check_arguments(args):
    if not args.uvmsbench:
        fail("--uvmsbench", "missing", "the path of the built uvmsbench (BUILD/studies/uvmsbench)")
    if not (os.path.isfile(args.uvmsbench) and os.access(args.uvmsbench, os.X_OK)):
        fail("--uvmsbench", args.uvmsbench, "an executable file (BUILD/studies/uvmsbench)")
    args.uvmsbench = os.path.abspath(args.uvmsbench)
    try:
        with open(args.study, encoding="utf-8") as f:
            study = json.load(f)
    except (OSError, ValueError) as e:
        fail("--study", args.study, f"a readable study file ({e})")
    controllers = study.get("controllers") if isinstance(study, dict) else None
    if not isinstance(controllers, list) or not controllers:
        fail("--study", args.study, "a study with a non-empty \"controllers\" list")
    args.study = os.path.abspath(args.study)
    args.sweeps = args.sweeps.split(",")
    unknown = [name for name in args.sweeps if name not in SWEEPS]
    if unknown or not args.sweeps:
        fail("--sweeps", ",".join(args.sweeps), f"a comma-separated list of {', '.join(SWEEPS)}")
    if args.repeats < 1:
        fail("--repeats", args.repeats, "an integer >= 1")
    if args.no_mpi:
        args.mpiexec = None
    else:
        found = shutil.which(args.mpiexec)
        if not found:
            fail("--mpiexec", args.mpiexec, "an mpirun on PATH (or --no-mpi)")
        args.mpiexec = found
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(out_dir):
        fail("--out", args.out, "a file in an existing folder")
    return len(controllers)


def version_of(binary):
    result = subprocess.run([binary, "--version"], capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise InputError(f"scaling.py: --uvmsbench: {binary}: `--version` exited with "
                         f"{result.returncode}, expected 0")
    return result.stdout.strip()


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--probe"]:
        if len(argv) < 4 or argv[2] != "--":
            print("scaling.py: --probe: expected --probe FOLDER -- COMMAND ...", file=sys.stderr)
            return 2
        return probe(argv[1], argv[3:])
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--uvmsbench", help="the built program: BUILD/studies/uvmsbench")
    parser.add_argument("--study", default=os.path.join(ROOT, "studies", "compare_current.json"))
    parser.add_argument("--out", default=os.path.join(ROOT, "results", "benchmarks", "scaling.json"))
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--full", action="store_true", help="adds the 10^5-row memory run")
    mode.add_argument("--smoke", action="store_true", help="tiny sizes, for the test (seconds)")
    parser.add_argument("--repeats", type=int, default=None,
                        help="runs of each timed point, the fastest kept (default 3; 1 in --smoke)")
    parser.add_argument("--sweeps", default=",".join(SWEEPS),
                        help=f"comma-separated, of {', '.join(SWEEPS)} (default: all)")
    parser.add_argument("--mpiexec", default="mpirun")
    parser.add_argument("--no-mpi", action="store_true", help="skip the mpirun runs")
    parser.add_argument("--quiet", action="store_true", help="no line per run on stderr")
    args = parser.parse_args(argv)
    mode_name = "full" if args.full else "smoke" if args.smoke else "default"
    if args.repeats is None:
        args.repeats = 1 if args.smoke else 3
    try:
        controllers = check_arguments(args)
        version = version_of(args.uvmsbench)
    except InputError as e:
        print(e, file=sys.stderr)
        return 2

    load_start = os.getloadavg()
    started = time.time()
    runner = Runner(args, controllers)
    try:
        results = sweep(runner, MODES[mode_name], args.repeats, args.mpiexec is not None,
                        args.sweeps)
    except RunFailed as e:
        print(f"scaling.py: a run failed: {e}", file=sys.stderr)
        return 1
    finally:
        runner.close()
    load_end = os.getloadavg()
    document = {
        "schema": SCHEMA,
        "mode": mode_name,
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(started)),
        "elapsed_s": time.time() - started,
        "uvmsbench_version": version,
        "study": os.path.relpath(args.study, ROOT) if args.study.startswith(ROOT + os.sep) else args.study,
        "controllers": controllers,
        "repeats": args.repeats,
        "sweeps": [name for name in SWEEPS if name in args.sweeps],
        "machine": {"cpus": os.cpu_count(), "load_average_start": list(load_start),
                    "load_average_end": list(load_end)},
        "targets": {"thread_speedup_at_2": THREAD_SPEEDUP_TARGET, "rows": TARGET_ROWS,
                    "writer_peak_rss_mb": WRITER_RSS_TARGET_MB,
                    "other_rank_peak_rss_mb": OTHER_RSS_TARGET_MB},
        **results,
        "runs": runner.runs,
    }
    write_atomic(args.out, json.dumps(document, indent=1) + "\n")
    print(f"wrote {args.out} ({len(runner.runs)} runs, {document['elapsed_s']:.0f} s, "
          f"load {load_start[0]:.2f} -> {load_end[0]:.2f})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
