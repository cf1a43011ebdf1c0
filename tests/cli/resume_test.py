#!/usr/bin/env python3
"""Interruption, resume and faults of long campaigns, end to end (issue 11).

Each --case is one CTest test:
  interrupt_threads  SIGINT and SIGTERM stop a run within a second with exit 130 and 143 and a
                     valid table marked "complete": false; --resume (on another thread count)
                     ends with the uninterrupted table, byte for byte outside timing/provenance.
  kill_threads       SIGKILL at seeded random moments, several times, then --resume: the same
                     table; a killed run never leaves a half-written table.
  kill_mpi           the same on 2 MPI ranks (the whole process group killed).
  interrupt_mpi      SIGINT to mpirun: a valid incomplete table, then --resume on 2 ranks.
  identity           a checkpoint of another study or seed, of another build or plugin set, an
                     existing one without --resume, or a file that is no checkpoint: refused
                     with exit 2 and one line.
  tune               a tuning interrupted (SIGINT) and killed (SIGKILL), resumed: the same file.
  mpi_failed_item    a law that cannot be built on rank 1 fails only rank 1's trials, each
                     a row with the reason, and both ranks end with exit 0 and the table.
  output_path        an output path that cannot be written is refused before the first trial.
"""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

MC_STUDY = "studies/compare_current.json"
# 12 controllers x 6 trials of 30 s: about 3 s on 2 threads, long enough to interrupt.
# The checkpoint machinery is under test, not the physics: the arm dry (no strips, no
# Froude-Krylov) keeps each trial at the cost the sanitizer run's TIMEOUTs were measured with.
SHORT = ["--set", "trials=6", "--set", "duration_s=30", "--set", "metrics.tracking_duration_s=0",
         "--set", "hydrodynamics.arm_strips=false", "--set", "hydrodynamics.froude_krylov=false"]


def check(condition, message):
    if not condition:
        sys.exit("FAIL: " + message)


def without_timing(path):
    """The table's text before its timing and provenance, which come last (one line each in a
    result table, indented objects in a tuning's)."""
    with open(path) as f:
        lines = f.read().splitlines()
    for i, line in enumerate(lines):
        if line.startswith('  "timing"'):
            return lines[:i]
    sys.exit(f"FAIL: {path} has no timing")


def validate(a, path):
    """The file against its schema and the cross-checks of scripts/validate_results.py."""
    proc = subprocess.run([sys.executable, os.path.join(a.source, "scripts", "validate_results.py"),
                           "--quiet", path], capture_output=True, text=True)
    check(proc.returncode == 0, f"{path} is a valid table: {proc.stdout[-2000:]}"
          f"{proc.stderr[-2000:]}")
    with open(path) as f:
        return json.load(f)


def command(a, *args, ranks=1):
    prefix = []
    if ranks > 1:
        prefix = [a.mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)]
    return prefix + [a.binary, *args]


def run(a, *args, expect=0, ranks=1):
    proc = subprocess.run(command(a, *args, ranks=ranks), capture_output=True, text=True)
    check(proc.returncode == expect, f"{' '.join(args)}: exit {proc.returncode}, expected "
          f"{expect}\nstderr: {proc.stderr[-3000:]}")
    return proc


def lines_of(path):
    try:
        with open(path, "rb") as f:
            return f.read().count(b"\n")
    except FileNotFoundError:
        return 0


def start(a, *args, ranks=1):
    return subprocess.Popen(command(a, *args, ranks=ranks), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)


def wait_for_lines(path, count, proc, timeout=60.0):
    """Waits until the checkpoint holds `count` lines (header included)."""
    deadline = time.monotonic() + timeout
    while lines_of(path) < count:
        if proc.poll() is not None:
            sys.exit(f"FAIL: the run ended before {count} checkpoint lines: "
                     f"{proc.communicate()[1][-2000:]}")
        check(time.monotonic() < deadline, f"no {count} checkpoint lines after {timeout} s")
        time.sleep(0.02)


def interrupt(a, proc, sig, expect_code, ranks=1):
    """Sends `sig` (to mpirun, or to the program) and checks it stops within a second."""
    sent = time.monotonic()
    proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        sys.exit(f"FAIL: {sig.name} did not stop the run within 10 s")
    took = time.monotonic() - sent
    if ranks == 1:
        check(proc.returncode == expect_code,
              f"{sig.name}: exit {proc.returncode}, expected {expect_code}: {err[-2000:]}")
        # A trial checks for the stop every sample; one second is the bound.
        check(took < 1.0, f"{sig.name} stopped the run after {took:.2f} s, expected < 1 s")
    else:
        check(proc.returncode != 0, f"mpirun after {sig.name}: exit 0")
        check(took < 5.0, f"{sig.name} stopped mpirun after {took:.2f} s, expected < 5 s")
    check("continue with --resume" in err, f"tells the user how to continue: {err[-2000:]}")
    return took


def reference_table(a, tmp, *extra):
    path = os.path.join(tmp, "reference.json")
    run(a, "run", MC_STUDY, "--out", path, "--threads", "2", *SHORT, *extra)
    check(not os.path.exists(path + ".checkpoint.jsonl"), "a complete run removes its checkpoint")
    return without_timing(path)


def case_interrupt_threads(a):
    with tempfile.TemporaryDirectory() as tmp:
        reference = reference_table(a, tmp)
        out = os.path.join(tmp, "o.json")
        ckpt = out + ".checkpoint.jsonl"
        for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
            proc = start(a, "run", MC_STUDY, "--out", out, "--threads", "2", *SHORT, "--resume")
            wait_for_lines(ckpt, lines_of(ckpt) + 6, proc)
            took = interrupt(a, proc, sig, code)
            table = validate(a, out)
            check(table["complete"] is False, "marked incomplete")
            rows = table["trials"]
            check(table["progress"]["trials_finished"] == len(rows) > 0, "counts its rows")
            total = table["progress"]["trials_total"]
            check(len(rows) < total, f"stopped early: {len(rows)} of {total} rows")
            check("controllers" not in table, "no statistics over a partial sample")
            order = [(r["controller"], r["trial"]) for r in rows]
            labels = [c["label"] for c in table["study"]["controllers"]]
            check(order == sorted(order, key=lambda k: (labels.index(k[0]), k[1])),
                  "rows in table order")
            print(f"{sig.name}: stopped in {took:.3f} s with {len(rows)} of {total} rows")
        # One thread now: the table does not depend on it.
        run(a, "run", MC_STUDY, "--out", out, "--threads", "1", *SHORT, "--resume")
        check(without_timing(out) == reference, "resumed table equals the uninterrupted one")
        check(not os.path.exists(ckpt), "the checkpoint is removed once the table is complete")


def kill_and_resume(a, ranks, kills, seed):
    rng = random.Random(seed)
    threads = "1" if ranks > 1 else "2"
    # Twice the trials of the other cases, so that every kill lands before the run could end.
    longer = ["--set", "trials=12"]
    with tempfile.TemporaryDirectory() as tmp:
        reference = reference_table(a, tmp, *longer)
        out = os.path.join(tmp, "o.json")
        ckpt = out + ".checkpoint.jsonl"
        for k in range(kills):
            proc = start(a, "run", MC_STUDY, "--out", out, "--threads", threads, *SHORT, *longer,
                         "--resume", ranks=ranks)
            before = lines_of(ckpt)
            # At least one new trial, then a random moment up to 0.3 s later.
            wait_for_lines(ckpt, before + 2, proc)
            time.sleep(rng.uniform(0.0, 0.3))
            finished = proc.poll() is not None
            if not finished:
                os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            # A killed run leaves no table, or (killed after the rename) the complete one: never
            # a half-written one, because the table is renamed into place.
            if os.path.exists(out):
                check(without_timing(out) == reference, f"kill {k}: only a complete table")
            print(f"kill {k}: checkpoint {max(before - 1, 0)} -> {max(lines_of(ckpt) - 1, 0)} "
                  f"trials{' (the run had finished)' if finished else ''}")
            if finished:
                break
        run(a, "run", MC_STUDY, "--out", out, "--threads", threads, *SHORT, *longer, "--resume",
            ranks=ranks)
        check(without_timing(out) == reference, "the resumed table equals the uninterrupted one")


def case_kill_threads(a):
    kill_and_resume(a, ranks=1, kills=4, seed=11)


def case_kill_mpi(a):
    kill_and_resume(a, ranks=2, kills=3, seed=12)


def case_interrupt_mpi(a):
    with tempfile.TemporaryDirectory() as tmp:
        # Six times SHORT's trials, and the signal sent after the first two rows: on a quiet
        # machine 18 trials (216 rows, 1.0 s) still finished on 2 ranks before SIGINT reached
        # them through mpirun.
        longer = ["--set", "trials=36"]
        reference = reference_table(a, tmp, *longer)
        out = os.path.join(tmp, "o.json")
        ckpt = out + ".checkpoint.jsonl"
        proc = start(a, "run", MC_STUDY, "--out", out, "--threads", "1", *SHORT, *longer, ranks=2)
        wait_for_lines(ckpt, 3, proc)
        interrupt(a, proc, signal.SIGINT, None, ranks=2)
        table = validate(a, out)
        check(table["complete"] is False and table["trials"], "an incomplete table with rows")
        run(a, "run", MC_STUDY, "--out", out, "--threads", "1", *SHORT, *longer, "--resume",
            ranks=2)
        check(without_timing(out) == reference, "resumed on 2 ranks: the uninterrupted table")


def one_line_refusal(proc, *fragments):
    err = proc.stderr
    check(len(err.strip().splitlines()) == 1, f"one line: {err}")
    for fragment in fragments:
        check(fragment in err, f"{fragment!r} in {err!r}")


def case_identity(a):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "o.json")
        ckpt = out + ".checkpoint.jsonl"
        proc = start(a, "run", MC_STUDY, "--out", out, "--threads", "2", *SHORT)
        wait_for_lines(ckpt, 3, proc)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        one_line_refusal(run(a, "run", MC_STUDY, "--out", out, *SHORT, expect=2),
                         f"{ckpt}: /: the checkpoint of an unfinished run: expected --resume")
        one_line_refusal(run(a, "run", MC_STUDY, "--out", out, *SHORT, "--set", "seed=7",
                             "--resume", expect=2),
                         f"{ckpt}: /input: ", "the checkpoint of another study, model, seed")
        one_line_refusal(run(a, "run", MC_STUDY, "--out", out, "--set", "trials=7",
                             "--set", "duration_s=30", "--set", "metrics.tracking_duration_s=0",
                             "--resume", expect=2), f"{ckpt}: /input")
        if a.plugin:
            proc = subprocess.run([a.binary, "--plugin", a.plugin, "run", MC_STUDY, "--out", out,
                                   *SHORT, "--resume"], capture_output=True, text=True)
            check(proc.returncode == 2, f"another plugin set: exit {proc.returncode}")
            one_line_refusal(proc, f"{ckpt}: /code: ", "another build of uvmsbench")
        garbage = os.path.join(tmp, "garbage.jsonl")
        with open(garbage, "w") as f:
            f.write('{"not": "a checkpoint"}\n')
        one_line_refusal(run(a, "run", MC_STUDY, "--out", out, *SHORT, "--checkpoint", garbage,
                             "--resume", expect=2),
                         f"{garbage}: /checkpoint: missing: expected \"uvmsbench.checkpoint/1\"")
        # The refused runs left the checkpoint as it was: it still resumes.
        run(a, "run", MC_STUDY, "--out", out, "--threads", "2", *SHORT, "--resume")
        check(not os.path.exists(ckpt), "resumed to the end")


def small_tune(a, tmp):
    tune = json.load(open(os.path.join(a.source, "studies", "tune_smc_eal.json")))
    tune["study"] = os.path.join(a.source, "studies", "compare_current.json")
    tune["study_overrides"] = {"duration_s": 8.0, "metrics.transient_s": 1.0,
                               "metrics.tracking_duration_s": 0}
    tune["training_trials"] = [0, 4]
    tune["validation_trials"] = [100, 104]
    tune["algorithm"].update({"global": "none", "local_evaluations": 14})
    # 8 s trials cannot meet the published 15 s settling constraints' intent; unconstrained, the
    # best evaluation is simply the cheapest.
    tune["cost"]["constraints"] = []
    tune.pop("pareto", None)
    path = os.path.join(tmp, "tune.json")
    json.dump(tune, open(path, "w"))
    return path


def case_tune(a):
    with tempfile.TemporaryDirectory() as tmp:
        tune = small_tune(a, tmp)
        reference = os.path.join(tmp, "reference.json")
        run(a, "tune", tune, "--out", reference, "--threads", "2", "--quiet")
        validate(a, reference)
        out = os.path.join(tmp, "o.json")
        ckpt = out + ".checkpoint.jsonl"
        proc = start(a, "tune", tune, "--out", out, "--threads", "2", "--quiet")
        wait_for_lines(ckpt, 12, proc)
        interrupt(a, proc, signal.SIGINT, 130)
        partial = validate(a, out)
        check(partial["complete"] is False and partial["unfinished"],
              f"incomplete, with the evaluations so far: {partial.get('unfinished')}")
        proc = start(a, "tune", tune, "--out", out, "--threads", "2", "--quiet", "--resume")
        wait_for_lines(ckpt, lines_of(ckpt) + 4, proc)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        run(a, "tune", tune, "--out", out, "--threads", "1", "--quiet", "--resume")
        validate(a, out)
        import difflib
        diff = list(difflib.unified_diff(without_timing(reference), without_timing(out), lineterm="", n=0))
        check(not diff, "the resumed tuning equals the uninterrupted one:\n" + "\n".join(diff[:20]))


def case_mpi_failed_item(a):
    """A law that cannot be built on rank 1 only (its constructor throws there): under MPI as on
    threads, that fails the trials rank 1 ran, each a row with the reason, and the campaign ends
    on both ranks with a complete table and exit 0 (issue 28: a throwing factory fails its
    trials; before, it ended every rank through MPI_Abort with exit 1)."""
    check(bool(a.failing_plugin), "the rank-failure plugin was built")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "o.json")
        began = time.monotonic()
        proc = subprocess.run(
            [a.mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", "2", a.binary,
             "--plugin", a.failing_plugin, "run", MC_STUDY, "--out", out, "--threads", "1",
             "--set", "controllers=[\"fails_on_rank_one\"]", "--set", "trials=4",
             "--set", "duration_s=30", "--set", "metrics.tracking_duration_s=0"],
            capture_output=True, text=True, timeout=60)
        took = time.monotonic() - began
        check(proc.returncode == 0, f"exit {proc.returncode}, expected 0: {proc.stderr[-2000:]}")
        table = validate(a, out)
        check(table.get("complete", True) is not False, "a complete table")
        rows = table["trials"]
        reason = ("controller: the factory of 'fails_on_rank_one' threw: fails_on_rank_one: "
                  "no hardware on this rank")
        failed = [r for r in rows if r["status"] != "ok"]
        check(len(rows) == 4 and 0 < len(failed) < 4,
              f"rank 1's trials failed, rank 0's ran: {[r['status'] for r in rows]}")
        check(all(reason in (r.get("failure_reason") or "") for r in failed),
              f"each failed row names the reason: {failed[0].get('failure_reason')}")
        check(took < 20.0, f"ended after {took:.1f} s")
        print(f"{len(failed)} of 4 trials failed on rank 1; both ranks ended in {took:.1f} s")


def case_output_path(a):
    with tempfile.TemporaryDirectory() as tmp:
        for argv in (["run", MC_STUDY], ["tune", "studies/tune_smc_eal.json"]):
            began = time.monotonic()
            proc = run(a, *argv, "--out", "/nonexistent/dir/x.json", expect=2)
            one_line_refusal(proc, "/nonexistent/dir/x.json: /: not writable (No such file or "
                             "directory): expected a path in an existing, writable directory")
            check(time.monotonic() - began < 5.0, f"{argv[0]}: refused before any trial")
        proc = run(a, "run", MC_STUDY, "--out", tmp, expect=2)
        one_line_refusal(proc, f"{tmp}: /: not writable (a directory)")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--case", required=True)
    parser.add_argument("--plugin", default="")
    parser.add_argument("--failing-plugin", default="")
    parser.add_argument("--mpiexec", default="mpirun")
    a = parser.parse_args()
    os.chdir(a.source)
    globals()["case_" + a.case](a)
    print("ok:", a.case)


if __name__ == "__main__":
    main()
