"""uvmsbench.run and uvmsbench.tune from Python give the tables the CLI writes, outside timing
and provenance (the same code, in process)."""

import json
import subprocess

import uvmsbench

from conftest import STUDIES, cli_path, short_study


def without_run_specifics(table):
    table = dict(table)
    table.pop("timing", None)
    table.pop("provenance", None)
    for row in table.get("trials", []):
        row.get("solver", {}).pop("wall_time_s", None)
    return table


def test_run_from_python_equals_the_cli_table(tmp_path):
    study = short_study(duration_s=3.0, trials=3, controllers=["smc_eal", "pid", "ctc"])
    study_file = STUDIES / ".test_python_run_study.json"
    study_file.write_text(json.dumps(study))
    try:
        out = tmp_path / "cli.json"
        subprocess.run([cli_path(), "run", str(study_file), "--out", str(out), "--threads", "2",
                        "--set", "seed=7"], check=True, capture_output=True)
        cli = json.loads(out.read_text())
        from_path = uvmsbench.run(study_file, threads=1, overrides={"seed": 7})
        from_dict = uvmsbench.run(study, threads=2, overrides={"seed": 7}, base_dir=str(STUDIES))
    finally:
        study_file.unlink()
    assert len(cli["trials"]) == 9 and cli["study"]["seed"] == 7
    assert without_run_specifics(from_path) == without_run_specifics(cli)
    # The dict's temporary file has another name; nothing else differs.
    a, b = without_run_specifics(from_dict), without_run_specifics(cli)
    assert a["controllers"] == b["controllers"] and a["trials"] == b["trials"]
    assert a["paired_differences"] == b["paired_differences"]


def test_a_python_controller_runs_in_a_study_and_is_tuned_like_a_built_in():
    study = short_study(duration_s=2.0, trials=2, controllers=["py_pd", "pid"])
    table = uvmsbench.run(study, threads=2, base_dir=str(STUDIES))
    labels = [c["label"] for c in table["controllers"]]
    assert labels == ["py_pd", "pid"]
    assert all(r["status"] == "ok" for r in table["trials"])

    study_file = STUDIES / ".test_python_tune_study.json"
    study_file.write_text(json.dumps(study))
    try:
        tune = {
            "schema": "uvmsbench.tune/1",
            "name": "tune_py_pd",
            "study": study_file.name,
            "controller": "py_pd",
            "parameters": [{"name": "kp", "lower": 0.01, "upper": 1e5}],
            "per_dof": False,
            "cost": {"weights": {"rms_position_error_m": 1.0},
                     "references": {"rms_position_error_m": 0.01}},
            "training_trials": [0, 2],
            "validation_trials": [100, 102],
            "algorithm": {"global": "GN_DIRECT_L", "local": "LN_SBPLX",
                          "global_evaluations": 3, "local_evaluations": 2, "seed": 1},
        }
        result = uvmsbench.tune(tune, threads=2, base_dir=str(STUDIES))
    finally:
        study_file.unlink()
    assert result["schema"] == "uvmsbench.tune/1"
    (tuned,) = result["controllers"]
    assert tuned["controller"] == "py_pd"
    assert 1 <= len(tuned["evaluations"]) <= 5
    assert all(e["cost"] is not None for e in tuned["evaluations"])


def test_run_from_python_prints_no_line_about_its_scratch_table(capfd):
    """The table comes back as a dict: the scratch file it went through is no business of the
    caller's, so no "wrote" line names it (with out=, the CLI's lines name that file)."""
    study = short_study(duration_s=2.0, trials=1, controllers=["pid"])
    table = uvmsbench.run(study, threads=1, base_dir=str(STUDIES))
    assert table["schema"] == "uvmsbench.result/1"
    captured = capfd.readouterr()
    assert "wrote" not in captured.err and "wrote" not in captured.out, captured.err


def test_a_dict_nested_past_the_json_limit_is_refused_not_a_crash():
    # Built in a loop (json.loads would hit Python's limit): whether the package writes it as
    # JSON text or the module converts it (pybind11_json recurses; the module walks the value
    # first), it is refused with the readers' limit, never a crash or a RecursionError.
    import pytest
    deep = []
    for _ in range(100_000):
        deep = [deep]
    study = short_study(controllers=deep)
    with pytest.raises(uvmsbench.InputError, match="at most 64 levels of nested"):
        uvmsbench.run(study, threads=1, base_dir=str(STUDIES))
    with pytest.raises(uvmsbench.InputError, match=r"overrides\[controllers\].*at most 64 levels"):
        uvmsbench.run(short_study(), threads=1, overrides={"controllers": deep},
                      base_dir=str(STUDIES))
    # simulate hands the dict to the module itself, whose iterative walk refuses it.
    with pytest.raises(uvmsbench.InputError, match="at most 64 levels of nested"):
        uvmsbench.simulate(study, controller="pid", base_dir=str(STUDIES))
