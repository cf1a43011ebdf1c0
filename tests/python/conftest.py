"""Shared fixtures of the Python tests: the package from the build tree (PYTHONPATH, set by
CTest), the source tree's studies, the CLI for comparisons, and one Python PD law registered
once per process (the registry refuses a second registration of a name)."""

import os
import pathlib

import numpy as np
import pytest

import uvmsbench

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
STUDIES = SOURCE_DIR / "studies"


def cli_path():
    path = os.environ.get("UVMSBENCH_CLI")
    if not path:
        pytest.skip("UVMSBENCH_CLI is not set (CTest sets it to the built uvmsbench)")
    return path


def pid_default(name):
    """The built-in pid's default of `name` in the short form of any arm: the vehicle's six
    DOFs, then one value for every joint (the registry lists it so for num_dof = 7)."""
    pid = next(c for c in uvmsbench.list_controllers(num_dof=7) if c["name"] == "pid")
    value = next(p for p in pid["params"] if p["name"] == name)["default"]
    return np.broadcast_to(np.asarray(value, dtype=float), (7,)).copy()


class PythonPd:
    """PD in xi coordinates with the nominal restoring forces fed forward, the built-in pid's
    law with ki = 0 (controllers/pid.h): tau = J(xi)^T (kp e + kd e_dot) + g_nominal(xi)."""

    def __init__(self, params, model):
        self.kp = np.asarray(params["kp"], dtype=float)
        self.kd = np.asarray(params["kd"], dtype=float)
        self.model = model
        self.resets = 0

    def reset(self):
        self.resets += 1

    def step(self, t, xi, zeta, reference):
        e = reference.xi_d - xi
        e_dot = reference.xi_d_dot - uvmsbench.xi_dot(xi, zeta)
        f_xi = self.kp * e + self.kd * e_dot
        return uvmsbench.kinematic_jacobian(xi).T @ f_xi + self.model.restoring(xi)


class FailsLater:
    """Raises ZeroDivisionError from t = 1 s on."""

    def __init__(self, params, model):
        self.inner = PythonPd(params, model)

    def step(self, t, xi, zeta, reference):
        if t >= 1.0:
            return 1.0 / 0.0
        return self.inner.step(t, xi, zeta, reference)


class WrongShape:
    def __init__(self, params, model):
        pass

    def step(self, t, xi, zeta, reference):
        return np.zeros(3)


class BrokenConstructor:
    def __init__(self, params, model):
        raise KeyError("no such gain")


def _register_once():
    names = {c["name"] for c in uvmsbench.list_controllers()}
    if "py_pd" in names:
        return
    gains = [
        {"name": "kp", "default": pid_default("kp").tolist(), "lower": 1e-3, "upper": 1e5,
         "unit": "N/m | N m/rad", "meaning": "proportional gain", "log_scale": True},
        {"name": "kd", "default": pid_default("kd").tolist(), "lower": 1e-3, "upper": 1e5,
         "unit": "N s/m | N m s/rad", "meaning": "derivative gain", "log_scale": True},
    ]
    uvmsbench.register_controller("py_pd", PythonPd, gains, "PD with restoring feed-forward")
    uvmsbench.register_controller("py_fails_later", FailsLater, gains)
    uvmsbench.register_controller("py_wrong_shape", WrongShape)
    uvmsbench.register_controller("py_broken_constructor", BrokenConstructor)


_register_once()


def short_study(duration_s=3.0, trials=1, **extra):
    """paper_helix_current as a dict: a current, short, with the study's folder as base."""
    import json
    study = json.loads((STUDIES / "paper_helix_current.json").read_text())
    study["duration_s"] = duration_s
    study["trials"] = trials
    study["metrics"] = {"transient_s": 1.0}
    study.pop("$schema", None)
    study.update(extra)
    return study
