"""uvmsbench: trajectory-tracking controllers on an underwater vehicle-manipulator system.

The Python face of the benchmark (docs/python.md): the plant model on numpy arrays, one trial
with its trace, whole studies and tunings exactly as the command line runs them, controllers
written in Python that any study can use, and a Gymnasium-style environment.

    import uvmsbench
    table = uvmsbench.run("studies/paper_helix.json", threads=2)
    for c in table["controllers"]:
        print(c["label"], c["statistics"]["rms_position_error_m"]["mean"])
"""

import json
import os
import pathlib
import tempfile


def _use_installed_data():
    """An installed package, <prefix>/lib/python3/dist-packages/uvmsbench, reads its models and
    studies from <prefix>/share/uvmsbench unless UVMS_DATA_DIR names another place."""
    prefix = pathlib.Path(__file__).resolve().parents[4]  # uvmsbench, dist-packages, python3, lib
    data = prefix / "share" / "uvmsbench"
    if (data / "plant" / "models" / "paper_uvms.json").is_file():
        os.environ.setdefault("UVMS_DATA_DIR", str(data))


_use_installed_data()

from ._uvmsbench import (  # noqa: F401  (the compiled core, re-exported)
    Episode,
    InputError,
    Model,
    Reference,
    kinematic_jacobian,
    list_controllers,
    load_plugin,
    register_controller,
    xi_dot,
)
from . import _uvmsbench
from .env import UvmsEnv  # noqa: F401

__all__ = [
    "Episode", "InputError", "Model", "Reference", "UvmsEnv", "kinematic_jacobian",
    "list_controllers", "load_plugin", "register_controller", "run", "simulate", "tune", "xi_dot",
]


def simulate(study, controller=None, trial=0, overrides=None, base_dir=None):
    """One trial, as `uvmsbench simulate` runs it.

    study: a study file's path, or a study as a dict (its relative paths, such as "model",
    are resolved against base_dir, default the working directory). controller: a label or
    registry name (default the study's first controller; a name the study does not list is run
    with its defaults). trial: the trial index, whose random draws (current, waves, noise,
    mismatch) every controller shares. overrides: {dotted key: value}, as `--set key=value`.

    Returns the trial's row of a result table (status, failure_time_s, failure_reason, metrics,
    solver) with "trace": numpy arrays t [s], xi, xi_d [m, rad], zeta [m/s, rad/s], tau [N, N m]
    (one row per control sample; s, current_E and thrust when the trial has them), and
    "dof_names".
    """
    return _uvmsbench.simulate(_study_argument(study), controller, int(trial),
                               dict(overrides or {}), base_dir)


def run(study, threads=None, overrides=None, base_dir=None, out=None, resume=False,
        checkpoint=None):
    """Every controller of a study on every trial: the result table as a dict, the same JSON
    `uvmsbench run STUDY --out FILE` writes (docs/results.md). threads defaults to the CLI's
    (every core); the table is the same on any number.

    out: also keep the table in this file, with the checkpoint of finished trials beside it
    (OUT.checkpoint.jsonl, or `checkpoint`) until the table is complete. Ctrl-C stops the run
    within a second and raises KeyboardInterrupt, as the CLI stops: the checkpoint stays, and
    `out` holds a table marked "complete": false; the same call with resume=True continues."""
    assignments = [_assignment(k, v) for k, v in (overrides or {}).items()]

    def campaign(path, table):
        _uvmsbench.run_campaign(path, table, threads=_threads(threads), overrides=assignments,
                                resume=bool(resume), checkpoint=_path(checkpoint),
                                messages=out is not None)

    return _campaign(campaign, study, base_dir, out)


def tune(tune_file, threads=None, pareto=False, base_dir=None, out=None, resume=False,
         checkpoint=None):
    """Gain tuning as `uvmsbench tune TUNE --out FILE` runs it (docs/tuning.md): the tune table
    as a dict. tune_file is a path or a dict (its "study" resolved against base_dir). out,
    resume and checkpoint, and Ctrl-C, as for run()."""

    def campaign(path, table):
        _uvmsbench.tune_campaign(path, table, threads=_threads(threads), pareto=bool(pareto),
                                 resume=bool(resume), checkpoint=_path(checkpoint),
                                 messages=out is not None)

    return _campaign(campaign, tune_file, base_dir, out)


def _threads(threads):
    return None if threads is None else int(threads)


def _path(path):
    return None if path is None else os.fspath(path)


def _study_argument(study):
    return study if isinstance(study, dict) else os.fspath(study)


def _json_text(value, source):
    """value as JSON text; a value too deeply nested for Python's json (RecursionError, past
    about a thousand levels) is refused as the readers refuse one past MAX_JSON_DEPTH."""
    try:
        return json.dumps(value)
    except RecursionError:
        raise InputError(f"{source}: /: nested too deeply to write as JSON: expected at most "
                         f"{_uvmsbench.MAX_JSON_DEPTH} levels of nested arrays/objects") from None


def _assignment(key, value):
    return f"{key}={_json_text(value, f'overrides[{key}]')}"


def _campaign(campaign, document, base_dir, out):
    """Runs campaign(input path, table path) in process, its input written to a file when it is
    a dict (in base_dir, so that relative paths resolve as for a file there), and returns the
    table it wrote: to `out`, or to a scratch folder removed afterwards."""
    with tempfile.TemporaryDirectory(prefix="uvmsbench-") as scratch:
        written = None
        try:
            if isinstance(document, dict):
                fd, written = tempfile.mkstemp(prefix=".uvmsbench-", suffix=".json",
                                               dir=base_dir or os.getcwd())
                with os.fdopen(fd, "w") as f:
                    f.write(_json_text(document, "<study dict>"))
                path = written
            else:
                path = os.fspath(document)
            table = os.fspath(out) if out is not None else os.path.join(scratch, "table.json")
            campaign(path, table)
            with open(table) as f:
                return json.load(f)
        finally:
            if written is not None:
                os.unlink(written)
