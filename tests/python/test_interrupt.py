"""Fault 5.3: Ctrl-C stops uvmsbench.run(), tune() and simulate() started from Python within
about a second and raises KeyboardInterrupt, with the CLI's semantics: the checkpoint stays,
the output path holds a table marked "complete": false, and the same call with resume=True
finishes the table an uninterrupted run writes (byte for byte outside timing and provenance).
Python's own SIGINT handler is back once the call returns."""

import json
import os
import signal
import subprocess
import sys
import time

import uvmsbench

from conftest import SOURCE_DIR, STUDIES

# compare_current, 12 controllers x 6 trials of 30 s with the arm dry: seconds of work on 2
# threads, long enough to be interrupted after its first trials (tests/cli/resume_test.py).
# The study's 50 s tracking window does not fit in 30 s: the window runs to the trial's end.
OVERRIDES = {"trials": 6, "duration_s": 30.0, "hydrodynamics.arm_strips": False,
             "hydrodynamics.froude_krylov": False, "metrics.tracking_duration_s": 0}
STUDY = STUDIES / "compare_current.json"

CHILD = """
import signal, sys
import uvmsbench
kind, out, resume = sys.argv[1], sys.argv[2], sys.argv[3] == "resume"
try:
    if kind == "run":
        uvmsbench.run({study!r}, threads=2, overrides={overrides!r}, out=out, resume=resume)
    elif kind == "tune":
        uvmsbench.tune({tune!r}, threads=2, out=out, resume=resume)
    else:
        print("started", flush=True)
        # A minute of RK4 at 10 us substeps: a minute of work, stopped after a second.
        uvmsbench.simulate({study!r}, controller="smc_eal",
                           overrides={{"duration_s": 60.0, "metrics.tracking_duration_s": 0,
                                      "integrator.kind": "rk4",
                                      "integrator.rk4.max_substep_s": 1e-5}})
except KeyboardInterrupt:
    restored = signal.getsignal(signal.SIGINT) is signal.default_int_handler
    print("KeyboardInterrupt", "restored" if restored else "not restored", flush=True)
    sys.exit(7)
print("finished", flush=True)
"""


def child(kind, out, resume=False, tune=None):
    code = CHILD.format(study=str(STUDY), overrides=OVERRIDES, tune=str(tune))
    return subprocess.Popen([sys.executable, "-c", code, kind, str(out),
                             "resume" if resume else "new"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ))


def finished_items(checkpoint):
    """Lines after the checkpoint's header: finished work items."""
    try:
        with open(checkpoint) as f:
            return max(0, len(f.read().splitlines()) - 1)
    except FileNotFoundError:
        return 0


def interrupt_when(proc, ready, what):
    """Sends SIGINT once ready() holds and returns the seconds until the process ended."""
    deadline = time.monotonic() + 120
    while not ready():
        assert proc.poll() is None, f"{what} ended before it was interrupted: {proc.stderr.read()}"
        assert time.monotonic() < deadline, f"{what} made no progress in 120 s"
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    start = time.monotonic()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        raise AssertionError(f"{what} still ran 10 s after SIGINT")
    return time.monotonic() - start


def assert_stopped_by_keyboard_interrupt(proc, elapsed, what):
    out, err = proc.communicate()
    assert proc.returncode == 7, f"{what}: exit {proc.returncode}\n{out}\n{err[-3000:]}"
    assert "KeyboardInterrupt restored" in out, f"{what}: {out!r}"
    assert elapsed < 2.0, f"{what} took {elapsed:.2f} s to stop after SIGINT"


def without_timing(path):
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        if line.startswith('  "timing"'):
            return lines[:i]
    raise AssertionError(f"{path} has no timing")


def test_ctrl_c_stops_a_run_which_resume_finishes(tmp_path):
    out = tmp_path / "table.json"
    checkpoint = tmp_path / "table.json.checkpoint.jsonl"
    proc = child("run", out)
    elapsed = interrupt_when(proc, lambda: finished_items(checkpoint) >= 2, "run")
    assert_stopped_by_keyboard_interrupt(proc, elapsed, "run")
    partial = json.loads(out.read_text())
    assert partial["complete"] is False
    assert 0 < partial["progress"]["trials_finished"] < 72
    assert checkpoint.exists(), "the checkpoint stays for --resume"

    resumed = child("run", out, resume=True)
    stdout, stderr = resumed.communicate(timeout=600)
    assert resumed.returncode == 0 and "finished" in stdout, stderr[-3000:]
    assert not checkpoint.exists(), "a complete table removes its checkpoint"

    fresh = tmp_path / "fresh.json"
    table = uvmsbench.run(STUDY, threads=2, overrides=OVERRIDES, out=fresh)
    assert table == json.loads(fresh.read_text())
    assert without_timing(out) == without_timing(fresh)


def test_ctrl_c_stops_a_tuning_and_leaves_an_incomplete_table(tmp_path):
    tune = json.loads((STUDIES / "tune_pid.json").read_text())
    tune["study"] = str(STUDY)
    tune["study_overrides"] = dict(tune.get("study_overrides", {}),
                                   **{k: v for k, v in OVERRIDES.items() if k != "trials"})
    tune_file = tmp_path / "tune.json"
    tune_file.write_text(json.dumps(tune))
    out = tmp_path / "tune_out.json"
    checkpoint = tmp_path / "tune_out.json.checkpoint.jsonl"
    proc = child("tune", out, tune=tune_file)
    elapsed = interrupt_when(proc, lambda: finished_items(checkpoint) >= 2, "tune")
    assert_stopped_by_keyboard_interrupt(proc, elapsed, "tune")
    partial = json.loads(out.read_text())
    assert partial["complete"] is False and partial["checkpoint"] == str(checkpoint)
    assert checkpoint.exists()


def test_ctrl_c_stops_a_simulation(tmp_path):
    proc = child("simulate", tmp_path / "unused")
    started = []

    def ready():
        if not started:
            line = proc.stdout.readline()
            started.append(line)
            time.sleep(1.0)  # into the trial
        return True

    elapsed = interrupt_when(proc, ready, "simulate")
    assert_stopped_by_keyboard_interrupt(proc, elapsed, "simulate")


def test_python_keeps_its_own_handler_after_a_call():
    uvmsbench.simulate(STUDY, controller="pid", overrides={"duration_s": 0.5,
                                                           "metrics.transient_s": 0.1,
                                                           "metrics.tracking_duration_s": 0})
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert SOURCE_DIR.exists()
