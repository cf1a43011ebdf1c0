#!/usr/bin/env python3
"""Faults inside trials, end to end: what `uvmsbench run` records when a trial goes wrong.

A fault inside a trial (divergence, a solver failure, a controller exception, a non-finite
torque) ends that trial only: its row is marked failed with the time and the reason, its metrics
are null, its controller counts it, and the campaign goes on to exit 0 with a table that
scripts/validate_results.py accepts. A plugin the loader refuses stops the program before any
work: exit 2, one line on stderr naming the plugin, nothing written.

Each --case is one CTest test (tests/faults/CMakeLists.txt); the misbehaving plugins come from
tests/plugins/ and are passed as --plugin KIND=PATH. Studies are cut to a few seconds.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HELIX = "studies/paper_helix.json"
MONTE_CARLO = "studies/compare_current.json"
MODEL = "plant/models/paper_uvms.json"
THROW_REASON = "controller: fault_throw: Step throws on purpose"  # tests/plugins/fault_controller.h
# The trial loop's sanity checks (studies/simulation/trial.cc SanityFailure): how a diverging
# state is named.
DIVERGENCE_REASON = re.compile(r"^(non-finite state|velocity beyond the sanity bounds|"
                               r"position error \S+ m beyond the sanity bound \S+ m)$")


def check(condition, message):
    if not condition:
        sys.exit("FAIL: " + message)


def run(a, *args, expect=0, plugins=(), ranks=1):
    """`uvmsbench [--plugin P ...] ARGS`, on `ranks` MPI ranks when ranks > 1."""
    command = [a.binary]
    for plugin in plugins:
        command += ["--plugin", plugin]
    command += list(args)
    if ranks > 1:
        command = [a.mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(ranks),
                   *command]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=100)
    check(proc.returncode == expect,
          f"{' '.join(command)}: exit {proc.returncode}, expected {expect}\n"
          f"stdout: {proc.stdout[-2000:]}\nstderr: {proc.stderr[-2000:]}")
    return proc


def write_study(a, tmp, base, name="study.json", **changes):
    """`base` with the model path made absolute (the study moves to tmp) and `changes` applied
    at the top level."""
    with open(os.path.join(a.source, base)) as f:
        doc = json.load(f)
    doc["model"] = os.path.join(a.source, MODEL)
    doc.update(changes)
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


def run_table(a, study, out, plugins=(), threads=1, ranks=1):
    """Runs the campaign (exit 0), checks the table with scripts/validate_results.py (schema
    and the cross-checks of failure counts, row order and statistics) and returns it."""
    run(a, "run", study, "--out", out, "--threads", str(threads), plugins=plugins, ranks=ranks)
    validator = os.path.join(a.source, "scripts", "validate_results.py")
    proc = subprocess.run([sys.executable, validator, out], capture_output=True, text=True)
    check(proc.returncode == 0, f"validate_results.py refuses the table: {proc.stderr[-3000:]}")
    with open(out) as f:
        return json.load(f)


def rows_of(table, label):
    return [r for r in table["trials"] if r["controller"] == label]


def controller_entry(table, label):
    return next(c for c in table["controllers"] if c["label"] == label)


def check_failed_row(row, duration_s):
    """The parts every failed row shares: status, a time inside the trial, a reason, no metric."""
    where = f"{row['controller']} trial {row['trial']}"
    check(row["status"] == "failed", f"{where} is marked failed: {row}")
    check(row["failure_reason"] != "", f"{where} names a reason")
    t = row["failure_time_s"]
    check(t is not None and 0.0 <= t <= duration_s,
          f"{where} failed at {t} s, inside the {duration_s} s trial")
    check(row["metrics"] and all(v is None for v in row["metrics"].values()),
          f"{where}: every metric of a failed trial is null: {row['metrics']}")


def check_ok_row(row):
    where = f"{row['controller']} trial {row['trial']}"
    check(row["status"] == "ok", f"{where} is ok: {row['status']} ({row['failure_reason']})")
    check(row["failure_time_s"] is None and row["failure_reason"] == "",
          f"{where}: an ok row has no failure time or reason")
    error = row["metrics"]["rms_position_error_m"]
    check(error is not None and math.isfinite(error), f"{where} has its metrics: {error}")


def check_counted(table, label, failed_rows):
    """The controller's summary lists exactly `failed_rows`, with their times and reasons, and
    its statistics leave them out."""
    entry = controller_entry(table, label)
    check(entry["failed"] == len(failed_rows),
          f"{label}: failed = {entry['failed']}, expected {len(failed_rows)}")
    listed = [(f["trial"], f["time_s"], f["reason"]) for f in entry["failures"]]
    expected = [(r["trial"], r["failure_time_s"], r["failure_reason"]) for r in failed_rows]
    check(listed == expected, f"{label}: failures {listed}, the rows say {expected}")
    for name, stats in entry["statistics"].items():
        check(stats["excluded"] >= len(failed_rows),
              f"{label}.{name}: {stats['excluded']} excluded, fewer than the "
              f"{len(failed_rows)} failed trials")


def one_row_table(a, tmp, plugins=(), **changes):
    """A one-controller, one-trial helix study run to a table; its only row."""
    study = write_study(a, tmp, HELIX, trials=1, **changes)
    table = run_table(a, study, os.path.join(tmp, "table.json"), plugins=plugins)
    check(len(table["trials"]) == 1, f"one row: {len(table['trials'])}")
    return table, table["trials"][0]


def samples_before(t_s, rate_hz):
    """How many control samples precede the instant t_s, which must be one."""
    k = round(t_s * rate_hz)
    check(abs(k / rate_hz - t_s) < 1e-12, f"{t_s} s is a control instant at {rate_hz} Hz")
    return k


def case_divergence(a):
    """Gains far too high for a 2 Hz sampled loop: the state grows from sample to sample until
    it leaves the sanity bounds."""
    duration_s, rate_hz = 20.0, 2.0
    unstable = [{"name": "ctc", "label": "ctc_unstable", "params": {"kp": 5.0, "kd": 6.0}}]
    with tempfile.TemporaryDirectory() as tmp:
        table, row = one_row_table(a, tmp, controllers=unstable, control_rate_hz=rate_hz,
                                   duration_s=duration_s, metrics={"transient_s": 5.0},
                                   integrator={"kind": "rk4"})
        check_failed_row(row, duration_s)
        check(DIVERGENCE_REASON.match(row["failure_reason"]),
              f"the reason names the divergence: {row['failure_reason']!r}")
        # The sanity bounds are checked at the samples, and the initial state is within them.
        samples_before(row["failure_time_s"], rate_hz)
        check(row["failure_time_s"] > 0.0, "the trial starts inside the bounds")
        check_counted(table, "ctc_unstable", [row])

        # With only the position bound in reach, the reason gives the error and the bound.
        table, row = one_row_table(
            a, tmp, controllers=unstable, control_rate_hz=1.0, duration_s=duration_s,
            metrics={"transient_s": 5.0}, integrator={"kind": "cvode"},
            sanity={"max_position_error_m": 5.0, "max_speed_mps": 1e9,
                    "max_angular_rate_radps": 1e9})
        check_failed_row(row, duration_s)
        match = re.match(r"^position error (\S+) m beyond the sanity bound 5 m$",
                         row["failure_reason"])
        check(match and float(match.group(1)) > 5.0,
              f"the reason gives the error beyond the 5 m bound: {row['failure_reason']!r}")
        samples_before(row["failure_time_s"], 1.0)
        check_counted(table, "ctc_unstable", [row])


def case_solver_failure(a):
    """CVODE allowed one internal step per sample cannot reach the next sample (CV_TOO_MUCH_WORK):
    an integrator failure, recorded with CVODE's reason."""
    duration_s = 2.0
    common = dict(duration_s=duration_s, metrics={"transient_s": 0.5}, controllers=["smc_eal"])
    with tempfile.TemporaryDirectory() as tmp:
        # The same study with CVODE's default step budget runs: the budget is the only cause.
        _, row = one_row_table(a, tmp, integrator={"kind": "cvode"}, **common)
        check_ok_row(row)
        table, row = one_row_table(
            a, tmp, integrator={"kind": "cvode", "cvode": {"max_steps": 1}}, **common)
        check_failed_row(row, duration_s)
        reason = row["failure_reason"]
        check(reason.startswith("integrator: CVODE adams: ") and "CV_TOO_MUCH_WORK" in reason,
              f"the reason is CVODE's, with its flag: {reason!r}")
        # It fails inside the first sample period, the first that needs more than one step.
        check(row["failure_time_s"] <= 0.01, f"fails within the first 10 ms sample")
        check(row["solver"]["advances"] == 1, f"one advance attempted: {row['solver']}")
        check_counted(table, "smc_eal", [row])


def case_euler_singularity(a):
    """A reference that steers the pitch to within 1e-7 rad of pi/2: the state reaches the ZYX
    Euler singularity inside a sample, where the integrator refuses it (the controllers'
    own guard, Controller::Step, never sees a singular state at a sample)."""
    duration_s = 10.0
    near_singular_pitch_rad = math.pi / 2 - 1e-7
    pose = {"attitude_rad": [0, near_singular_pitch_rad, 0]}
    with tempfile.TemporaryDirectory() as tmp:
        table, row = one_row_table(
            a, tmp, duration_s=duration_s, metrics={"transient_s": 1.0}, controllers=["ctc"],
            trajectory={"type": "setpoint", "step_time_s": 0.0, "initial": pose, "target": pose},
            initial_state={"xi": [0, 0, 0, 0, 1.5, 0, 0, 0], "zeta": [0] * 8})
        check_failed_row(row, duration_s)
        match = re.match(r"^integrator: Euler singularity: pitch theta = (\S+) rad at t = \S+ s$",
                         row["failure_reason"])
        check(match and abs(math.cos(float(match.group(1)))) <= 1e-6,
              f"the reason names the singularity and the pitch: {row['failure_reason']!r}")
        check(row["failure_time_s"] > 0.0, "the trial starts away from the singularity")
        check_counted(table, "ctc", [row])


def case_plugin_controller_exception(a):
    """A plugin's Step() throws std::runtime_error at 0.5 s: the row carries its message."""
    duration_s, rate_hz, fault_s = 2.0, 100.0, 0.5
    with tempfile.TemporaryDirectory() as tmp:
        table, row = one_row_table(
            a, tmp, plugins=[a.plugins["throw"]], duration_s=duration_s,
            metrics={"transient_s": 0.5},
            controllers=[{"name": "fault_throw", "params": {"fault_from_s": fault_s}}])
        check_failed_row(row, duration_s)
        check(row["failure_reason"] == THROW_REASON,
              f"the reason is the plugin's message: {row['failure_reason']!r}")
        check(row["failure_time_s"] == fault_s, f"at the sample it threw: {row['failure_time_s']}")
        # Every sample before the fault was integrated, none after.
        check(row["solver"]["advances"] == samples_before(fault_s, rate_hz),
              f"{samples_before(fault_s, rate_hz)} samples advanced: {row['solver']}")
        check_counted(table, "fault_throw", [row])


def case_plugin_non_std_exception(a):
    """A plugin's Step() throws a bare const char*, not a std::exception. FINDING (issue 11): the
    trial loop catches only std::exception (studies/simulation/trial.cc, TrialRunner::Run), so
    today this escapes the trial and std::terminate ends the campaign (SIGABRT). Expected: a
    failed row like any other controller exception, the campaign exiting 0."""
    duration_s = 2.0
    with tempfile.TemporaryDirectory() as tmp:
        table, row = one_row_table(
            a, tmp, plugins=[a.plugins["throw"]], duration_s=duration_s,
            metrics={"transient_s": 0.5},
            controllers=[{"name": "fault_throw_non_std", "params": {"fault_from_s": 0.5}}])
        check_failed_row(row, duration_s)
        reason = row["failure_reason"]
        check(reason.startswith("controller: ") and "exception" in reason,
              f"the reason says the controller threw: {reason!r}")
        check(row["failure_time_s"] == 0.5, f"at the sample it threw: {row['failure_time_s']}")
        check_counted(table, "fault_throw_non_std", [row])


def case_plugin_constructor_exception(a):
    """A plugin whose constructor throws fails only its own law's trials, each a failed row with
    the reason, while the campaign goes on to exit 0 with the other laws' rows ok: the semantics
    of a Python factory that raises. Before issue 28 the exception ended the whole campaign
    (exit 1, no table)."""
    trials = 2
    reason = ("controller: the factory of 'fault_throw_construct' threw: fault_throw_construct: "
              "the constructor throws on purpose")  # tests/plugins/fault_controller.h
    with tempfile.TemporaryDirectory() as tmp:
        study = write_study(a, tmp, MONTE_CARLO, trials=trials, duration_s=2.0,
                            metrics={"transient_s": 0.5},
                            controllers=["smc_eal", "fault_throw_construct"])
        table = run_table(a, study, os.path.join(tmp, "table.json"),
                          plugins=[a.plugins["throw"]], threads=2)
        failed = rows_of(table, "fault_throw_construct")
        check(len(failed) == trials, f"{trials} rows of fault_throw_construct: {failed}")
        for row in failed:
            check_failed_row(row, 2.0)
            check(row["failure_reason"] == reason, f"the factory's reason: {row['failure_reason']!r}")
            check(row["failure_time_s"] == 0.0, f"before the first step: {row['failure_time_s']}")
            check(row["solver"]["advances"] == 0, f"nothing integrated: {row['solver']}")
        check_counted(table, "fault_throw_construct", failed)
        for row in rows_of(table, "smc_eal"):
            check_ok_row(row)
        check_counted(table, "smc_eal", [])
        # `simulate` runs the one trial and reports it failed the same way.
        out = json.loads(run(a, "simulate", study, "--controller", "fault_throw_construct",
                             plugins=[a.plugins["throw"]]).stdout)
        check(out["status"] == "failed" and out["failure_reason"] == reason,
              f"simulate reports the failed trial: {out}")


def nested(levels):
    return "[" * levels + "]" * levels


def check_too_deep(proc, source, levels):
    """One line on stderr, naming `source` and the depth, and nothing on stdout."""
    err = proc.stderr
    check(err.count("\n") == 1 and proc.stdout == "", f"one line, nothing on stdout: {err!r}")
    expected = (f"uvmsbench: {source}: /: {levels} levels of nested arrays/objects (level 65 at ")
    check(err.startswith(expected), f"starts with {expected!r}: {err!r}")
    check(err.endswith("): expected at most 64 levels of nested arrays/objects\n"),
          f"says what was expected: {err!r}")


def case_deep_json_inputs(a):
    """Every JSON input nested 100,000 levels deep (60,000 on the command line, whose argument
    cannot exceed 128 KiB) is refused with exit 2 and one line. Before issue 28 each crashed the
    program with SIGSEGV: nlohmann's parser is iterative, but copying, comparing and dumping a
    json recurse once per level."""
    deep = nested(100000)
    with tempfile.TemporaryDirectory() as tmp:
        def write(name, text):
            path = os.path.join(tmp, name)
            with open(path, "w") as f:
                f.write(text)
            return path

        out = os.path.join(tmp, "out.json")
        study = write("study.json", '{"controllers": ' + deep + "}")
        check_too_deep(run(a, "run", study, "--out", out, expect=2), study, 100001)
        # The paper's model with its vehicle nested: every key is known, so that only the
        # depth can refuse it.
        with open(os.path.join(a.source, MODEL)) as f:
            paper = json.load(f)
        paper["vehicle"] = "@@"
        model = write("model.json", json.dumps(paper).replace('"@@"', deep))
        check_too_deep(run(a, "model", "--model", model, "--urdf", expect=2), model, 100001)
        study_with_model = write("with_model.json",
                                 json.dumps({"model": model, "controllers": ["smc_eal"]}))
        check_too_deep(run(a, "run", study_with_model, "--out", out, expect=2), model, 100001)
        tune = write("tune.json", '{"schema": "uvmsbench.tune/1", "study": ' + deep + "}")
        check_too_deep(run(a, "tune", tune, "--out", out, expect=2), tune, 100001)
        good = write_study(a, tmp, HELIX, duration_s=1.0, metrics={"transient_s": 0.5},
                           controllers=["smc_eal"])
        check_too_deep(run(a, "run", good, "--out", out, "--set", "controllers=" + nested(60000),
                           expect=2), "--set controllers", 60000)
        check_too_deep(run(a, "model", "--model", os.path.join(a.source, MODEL), "--state",
                           nested(60000), expect=2), "--state", 60000)
        checkpoint = write("checkpoint.jsonl", deep + "\n")
        check_too_deep(run(a, "run", good, "--out", out, "--checkpoint", checkpoint, "--resume",
                           expect=2), checkpoint + ": line 1", 100000)
        check(not os.path.exists(out), "nothing was written")


def case_non_finite_torque(a):
    """A plugin's law returns a NaN torque from 1 s on: the trial ends at that sample, names the
    non-finite torque, and never hands the NaN to the integrator."""
    duration_s, rate_hz, fault_s = 2.0, 100.0, 1.0
    with tempfile.TemporaryDirectory() as tmp:
        table, row = one_row_table(
            a, tmp, plugins=[a.plugins["nan"]], duration_s=duration_s,
            metrics={"transient_s": 0.5},
            controllers=[{"name": "fault_nan", "params": {"fault_from_s": fault_s}}])
        check_failed_row(row, duration_s)
        # Controller::Step (controllers/controller.cc) refuses a non-finite tau of any law.
        check(row["failure_reason"] == "controller: Controller::Step: the control law produced "
              "a non-finite tau at t = 1 s", f"the reason names the non-finite torque and its "
              f"time: {row['failure_reason']!r}")
        check(row["failure_time_s"] == fault_s, f"at the sample of the NaN: {row['failure_time_s']}")
        check(row["solver"]["advances"] == samples_before(fault_s, rate_hz),
              f"the NaN torque was never integrated: {row['solver']}")
        check_counted(table, "fault_nan", [row])


def campaign_study(a, tmp, trials):
    """compare_current cut to `trials` trials of 3 s: two built-in laws around a plugin that
    throws on every step."""
    return write_study(a, tmp, MONTE_CARLO, trials=trials, duration_s=3.0,
                       metrics={"transient_s": 1.0}, controllers=["smc_eal", "fault_throw", "pid"])


def check_campaign(table, trials):
    check(len(table["trials"]) == 3 * trials, f"3 controllers x {trials} trials")
    duration_s = table["study"]["duration_s"]
    failed = rows_of(table, "fault_throw")
    check(len(failed) == trials, f"{trials} rows of fault_throw")
    for row in failed:
        check_failed_row(row, duration_s)
        check(row["failure_reason"] == THROW_REASON, f"the plugin's reason: {row}")
        check(row["failure_time_s"] == 0.0, f"it throws at the first step: {row}")
        check(row["solver"]["advances"] == 0, f"nothing integrated: {row['solver']}")
    check_counted(table, "fault_throw", failed)
    entry = controller_entry(table, "fault_throw")
    check(entry["failed"] == entry["trials"] == trials, f"failed == trials: {entry['failed']}")
    for name, stats in entry["statistics"].items():
        check(stats["count"] == 0 and stats["excluded"] == trials,
              f"fault_throw.{name}: no trial counted, {trials} excluded: {stats}")
    for label in ("smc_eal", "pid"):
        rows = rows_of(table, label)
        check(len(rows) == trials, f"{trials} rows of {label}")
        for row in rows:
            check_ok_row(row)
        check_counted(table, label, [])
        stats = controller_entry(table, label)["statistics"]["rms_position_error_m"]
        check(stats["count"] == trials, f"{label}: every trial counted: {stats}")


def without_timing(table):
    """Everything a result table holds outside timing and provenance."""
    return {k: v for k, v in table.items() if k not in ("timing", "provenance")}


def case_plugin_throws_every_step(a):
    """A campaign on 2 threads in which one controller throws on every step still completes:
    all its rows fail with the reason, the others' are ok, and the table is the one 1 thread
    gives."""
    trials = 4
    with tempfile.TemporaryDirectory() as tmp:
        study = campaign_study(a, tmp, trials)
        two = run_table(a, study, os.path.join(tmp, "two.json"), plugins=[a.plugins["throw"]],
                        threads=2)
        check(two["timing"]["threads"] == 2, f"ran on 2 threads: {two['timing']}")
        check_campaign(two, trials)
        one = run_table(a, study, os.path.join(tmp, "one.json"), plugins=[a.plugins["throw"]],
                        threads=1)
        check(without_timing(one) == without_timing(two),
              "1 and 2 threads give the same table outside timing and provenance")


def case_plugin_throws_every_step_mpi(a):
    """The same campaign on 2 MPI ranks completes with the table of one process on 2 threads
    (outside timing and provenance): a failing trial is a result, not a failed work item."""
    trials = 3
    with tempfile.TemporaryDirectory() as tmp:
        study = campaign_study(a, tmp, trials)
        threads = run_table(a, study, os.path.join(tmp, "threads.json"),
                            plugins=[a.plugins["throw"]], threads=2)
        ranks = run_table(a, study, os.path.join(tmp, "ranks.json"),
                          plugins=[a.plugins["throw"]], threads=1, ranks=2)
        check(ranks["timing"]["ranks"] == 2, f"two ranks took part: {ranks['timing']}")
        check_campaign(ranks, trials)
        check(without_timing(ranks) == without_timing(threads),
              "2 MPI ranks give the table of 2 threads outside timing and provenance")


def program_abi_version(a):
    """kControllerPluginAbiVersion, as controllers/plugin.h defines it."""
    with open(os.path.join(a.source, "controllers", "plugin.h")) as f:
        return int(re.search(r"kControllerPluginAbiVersion = (\d+);", f.read()).group(1))


def refused_plugins(a, tmp):
    """(plugin path, what its one line must say besides the path) for every plugin the loader
    must refuse; the pieces are the facts, not the wording around them."""
    not_elf = os.path.join(tmp, "libnot_a_library.so")
    with open(not_elf, "w") as f:
        f.write("this is a text file, not an ELF shared object; dlopen must refuse it\n" * 2)
    version = program_abi_version(a)
    return [
        (a.plugins["wrong_abi"], ["ABI", f"version {version + 1}", f"version {version}"]),
        (a.plugins["taken_name"], ["'smc_eal'", "already registered"]),
        (a.plugins["throwing_registration"],
         ["registration", "fault_registration: registration throws on purpose"]),
        (os.path.join(tmp, "no_such_dir", "libmissing_plugin.so"),
         ["No such file or directory"]),  # dlerror()'s words
        (not_elf, ["invalid ELF header"]),  # dlerror()'s words
        # A real shared library without the plugin's entry points.
        ("libm.so.6", ["uvms_controller_plugin_abi_version"]),
    ]


def refusal_line(a, tmp, plugin):
    """Runs a short campaign with `plugin`; checks it stops before any work (exit 2, nothing on
    stdout, no table or checkpoint written) and returns its one line on stderr."""
    study = write_study(a, tmp, HELIX, duration_s=1.0, metrics={"transient_s": 0.5},
                        controllers=["smc_eal"])
    before = sorted(os.listdir(tmp))
    proc = run(a, "run", study, "--out", os.path.join(tmp, "table.json"), "--checkpoint",
               os.path.join(tmp, "checkpoint.jsonl"), plugins=[plugin], expect=2)
    check(proc.stdout == "", f"{plugin}: nothing on stdout: {proc.stdout!r}")
    check(sorted(os.listdir(tmp)) == before,
          f"{plugin}: nothing was run or written: {sorted(os.listdir(tmp))}")
    err = proc.stderr
    check(err.endswith("\n") and err.count("\n") == 1, f"{plugin}: one line: {err!r}")
    check(err.startswith("uvmsbench: ") and plugin in err,
          f"{plugin}: the line names the plugin: {err!r}")
    return err


def case_plugin_refused(a):
    """Each plugin the loader must refuse stops `run` before any work: exit 2, one line on stderr
    naming the plugin and what is wrong with it, nothing written. The wrong-ABI plugin's
    registration function aborts, so a loader that called it would not exit 2."""
    with tempfile.TemporaryDirectory() as tmp:
        for plugin, facts in refused_plugins(a, tmp):
            err = refusal_line(a, tmp, plugin)
            for fact in facts:
                check(fact in err, f"{plugin}: the line says {fact!r}: {err!r}")


def case_plugin_refusal_says_what_was_expected(a):
    """FINDING (issue 11, bad input): every refused input is one line FILE: POINTER: VALUE:
    expected WHAT (common/input_error.h FormatInputError), but the plugin loader's lines
    (controllers/plugin.cc LoadControllerPlugin) name the plugin and the problem without saying
    what was expected. Expected: the same form, "expected ..." included."""
    with tempfile.TemporaryDirectory() as tmp:
        for plugin, _ in refused_plugins(a, tmp):
            err = refusal_line(a, tmp, plugin)
            check(": expected " in err, f"{plugin}: the line says what was expected: {err!r}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--case", required=True)
    parser.add_argument("--plugin", action="append", default=[], metavar="KIND=PATH",
                        help="a test plugin of tests/plugins/ (throw, nan, wrong_abi, "
                        "taken_name, throwing_registration)")
    parser.add_argument("--mpiexec", default="mpirun")
    a = parser.parse_args()
    a.plugins = dict(p.split("=", 1) for p in a.plugin)
    os.chdir(a.source)
    globals()["case_" + a.case](a)
    print("ok:", a.case)


if __name__ == "__main__":
    main()
