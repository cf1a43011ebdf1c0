#!/usr/bin/python3
"""Writes the JSON Schemas (draft 2020-12) of the three input formats beside this script:
study.schema.json (uvmsbench.study/1), tune.schema.json (uvmsbench.tune/1) and
model.schema.json (uvmsbench.model/1).

The structure, units and bounds below follow the parsers (studies/simulation/study.cc,
studies/reference/trajectory.cc, integrators/plant_integrator.cc, plant/ocean_current.cc,
plant/waves.cc, plant/actuation.cc, studies/analysis/metrics.cc, studies/tuning/tune_file.cc,
plant/model_parameters.cc) and docs/study_files.md; each controller's "params" are generated from
the controller registry itself (its names, units, bounds, defaults and meanings), read from
tests/schemas/schema_probe. tests/schemas/check_schemas.py (ctest -L schemas) holds every
object of these schemas against the key tables the parsers use, both ways, and checks that the
committed files are this script's output.

  schemas/make_schemas.py --probe BUILD/tests/schemas/schema_probe          rewrite the schemas
  schemas/make_schemas.py --probe BUILD/tests/schemas/schema_probe --check  exit 1 if stale
"""

import argparse
import json
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
DRAFT = "https://json-schema.org/draft/2020-12/schema"
BASE = "https://uvmsbench.invalid/schemas/"  # an identifier only; nothing is fetched from it


def number(description, unit, lower=None, upper=None, lower_open=False, upper_open=False,
           default=None):
    """A number in a bound; the unit in brackets at the end of the description."""
    out = {"type": "number", "description": f"{description} [{unit}]"}
    if lower is not None:
        out["exclusiveMinimum" if lower_open else "minimum"] = lower
    if upper is not None:
        out["exclusiveMaximum" if upper_open else "maximum"] = upper
    if default is not None:
        out["default"] = default
    return out


def integer(description, unit, lower=None, upper=None, default=None):
    out = {"type": "integer", "description": f"{description} [{unit}]"}
    if lower is not None:
        out["minimum"] = lower
    if upper is not None:
        out["maximum"] = upper
    if default is not None:
        out["default"] = default
    return out


def vector(n, description, unit, lower=None, upper=None):
    item = {"type": "number"}
    if lower is not None:
        item["minimum"] = lower
    if upper is not None:
        item["maximum"] = upper
    return {"type": "array", "description": f"{description} [{unit}]", "items": item,
            "minItems": n, "maxItems": n}


def per_dof(description, unit, lower=None, upper=None):
    """One number for every DOF, or 6 + n numbers ordered like xi (n the model's joints)."""
    item = {"type": "number"}
    if lower is not None:
        item["minimum"] = lower
    if upper is not None:
        item["maximum"] = upper
    return {"description": f"{description}: one number for every DOF, or 6 + n ordered like xi "
                           f"[{unit}]",
            "anyOf": [item, {"type": "array", "items": item, "minItems": 7}]}


def string(description, **more):
    return {"type": "string", "description": description, **more}


def boolean(description, default=None):
    out = {"type": "boolean", "description": description}
    if default is not None:
        out["default"] = default
    return out


def enum(description, names, default=None):
    out = {"type": "string", "description": description, "enum": list(names)}
    if default is not None:
        out["default"] = default
    return out


def obj(description, properties, required=(), title=None):
    """An object the parser reads with exactly these keys: any other is refused."""
    out = {"type": "object"}
    if title:
        out["title"] = title
    out["description"] = description
    out["properties"] = properties
    if required:
        out["required"] = list(required)
    out["additionalProperties"] = False
    return out


def ref(name):
    return {"$ref": f"#/$defs/{name}"}


def dollar_schema():
    return string("the JSON Schema of this file, for editors (e.g. "
                  "\"../schemas/study.schema.json\"); the program ignores it")


# ---- Study files -----------------------------------------------------------------------------

def pose():
    return obj("a pose; absent parts are zero", {
        "position_m": vector(3, "position of the vehicle in the earth frame, NED", "m"),
        "attitude_rad": vector(3, "ZYX Euler angles phi, theta, psi; |theta| < pi/2", "rad"),
        "joints_rad": {"type": "array", "items": {"type": "number"},
                       "description": "one angle per joint of the model [rad]"},
    })


def trajectory_defs():
    joints = {"type": "array", "items": {"type": "number"},
              "description": "one angle per joint of the model; default the paper's [10, 20] deg "
                             "for a 2-joint arm, zeros otherwise [rad]"}
    helix = obj("the paper's helix", {
        "type": {"const": "helix", "description": "the helix (the default)"},
        "radius_m": number("radius", "m", 0, default=4),
        "period_s": number("period of one turn (50 s: omega = 0.04 pi rad/s)", "s", 0,
                           lower_open=True, default=50),
        "descent_rate_mps": number("descent rate, positive down", "m/s", default=0.5),
        "center_m": vector(3, "centre of the helix", "m"),
        "attitude_rad": vector(3, "constant attitude phi, theta, psi; |theta| < pi/2", "rad"),
        "joints_rad": joints,
    }, title="helix")
    setpoint = obj("a step from one pose to another", {
        "type": {"const": "setpoint"},
        "step_time_s": number("time of the step", "s", 0, default=0),
        "initial": pose(),
        "target": pose(),
    }, required=["type"], title="setpoint")
    waypoint = obj("a waypoint: a pose at a time", {
        "time_s": number("time, strictly after the previous waypoint's", "s", 0),
        "position_m": vector(3, "position in the earth frame, NED", "m"),
        "attitude_rad": vector(3, "ZYX Euler angles; |theta| < pi/2", "rad"),
        "joints_rad": {"type": "array", "items": {"type": "number"},
                       "description": "one angle per joint of the model [rad]"},
    }, required=["time_s"])
    waypoints = obj("waypoints joined by rest-to-rest quintic (minimum-jerk) segments", {
        "type": {"const": "waypoints"},
        "waypoints": {"type": "array", "minItems": 1, "items": ref("waypoint"),
                      "description": "the waypoints, in time order"},
    }, required=["type", "waypoints"], title="waypoints")
    trajectory = {
        "type": "object",
        "description": "the reference (studies/reference/trajectory.h): \"type\" helix (the "
                       "default), setpoint or waypoints, each with its own keys",
        "if": {"properties": {"type": {"const": "setpoint"}}, "required": ["type"]},
        "then": ref("trajectory_setpoint"),
        "else": {"if": {"properties": {"type": {"const": "waypoints"}}, "required": ["type"]},
                 "then": ref("trajectory_waypoints"), "else": ref("trajectory_helix")},
    }
    return {"trajectory": trajectory, "trajectory_helix": helix, "trajectory_setpoint": setpoint,
            "trajectory_waypoints": waypoints, "waypoint": waypoint}


def integrator():
    cvode = obj("CVODE's options (docs/integrators.md has the measurements behind the defaults)", {
        "method": enum("linear multistep method", ["adams", "bdf"]),
        "iteration": enum("nonlinear iteration", ["default", "fixed_point", "newton"]),
        "relative_tolerance": number("relative tolerance", "-", 1e-15, 0.1, default=1e-10),
        "absolute_tolerance": number("absolute tolerance", "m | rad | m/s | rad/s", 0,
                                     lower_open=True, default=1e-12),
        "max_steps": integer("steps per sample", "-", 1, default=20000),
        "max_step_s": number("largest step, 0 for no limit", "s", 0, default=0),
        "zoh_strategy": enum("how a sample's held input is integrated",
                             ["reinit_each_sample", "stop_time"]),
        "jacobian": enum("Jacobian of the right-hand side",
                         ["structured", "internal_difference_quotient"]),
    })
    rk4 = obj("fixed-step RK4's options", {
        "max_substep_s": number("largest substep inside a sample", "s", 0, lower_open=True,
                                default=5e-3),
    })
    return obj("the plant integrator (docs/integrators.md)", {
        "kind": enum("the integrator", ["cvode", "rk4"], default="cvode"),
        "cvode": cvode,
        "rk4": rk4,
    })


def current():
    s = "m/s"
    return obj("the Gauss-Markov ocean current (docs/ocean_current.md), drawn per trial from the "
               "ocean_current stream of (seed, trial)", {
        "enabled": boolean("the current is on", default=False),
        "mean_speed_mps": number("mean speed", s, 0, default=0.3),
        "speed_sigma_mps": number("standard deviation of the speed", s, 0, default=0.05),
        "speed_time_constant_s": number("time constant of the speed", "s", 0, lower_open=True,
                                        default=60),
        "mean_direction_rad": number("mean direction in the horizontal plane", "rad", default=0),
        "direction_sigma_rad": number("standard deviation of the direction", "rad", 0,
                                      default=0.1),
        "direction_time_constant_s": number("time constant of the direction", "s", 0,
                                            lower_open=True, default=120),
        "mean_vertical_angle_rad": number("mean vertical angle", "rad", default=0),
        "vertical_angle_sigma_rad": number("standard deviation of the vertical angle", "rad", 0,
                                           default=0.02),
        "vertical_angle_time_constant_s": number("time constant of the vertical angle", "s", 0,
                                                 lower_open=True, default=120),
        "grid_step_s": number("step of the grid the processes are drawn on", "s", 0,
                              lower_open=True, default=0.1),
        "max_speed_mps": number("the speed is clipped to this", s, 0, default=2),
        "acceleration_time_constant_s": number(
            "T_a > 0: second-order (integrated) Gauss-Markov processes of bandwidth 1/T_a; 0 keeps "
            "the first-order model", "s", 0, default=0),
    })


def waves():
    return obj("linear irregular waves, JONSWAP spectrum (docs/waves.md has the defaults and "
               "sources), phases drawn per trial from the waves stream of (seed, trial)", {
        "enabled": boolean("the waves are on", default=False),
        "significant_height_m": number("significant wave height", "m", 0, 30, lower_open=True),
        "peak_period_s": number("peak period", "s", 0, 40, lower_open=True),
        "peak_enhancement": number("JONSWAP peak enhancement factor gamma", "-", 1, 7),
        "mean_direction_rad": number("mean direction of propagation", "rad"),
        "spreading_exponent": number("exponent s of the cos^2s spreading", "-", 0, 500),
        "water_depth_m": number("water depth, 0 for deep water", "m", 0),
        "min_frequency_factor": number("lowest frequency, times the peak's", "-", 0, 1,
                                       lower_open=True),
        "max_frequency_factor": number("highest frequency, times the peak's, above the lowest",
                                       "-", upper=20),
        "num_frequencies": integer("frequency components", "-", 1, 4096),
        "num_directions": integer("direction bins; num_frequencies * num_directions <= 65536",
                                  "-", 1, 360),
    })


def realism():
    return {
        "description": "saturation, noise, delay and model mismatch; null or absent: all off. "
                       "Each part, once present, is on unless it says \"enabled\": false",
        "anyOf": [{"type": "null"}, obj("the realism options", {
            "saturation": obj("the plant receives clamp(tau, -tau_max, tau_max)", {
                "enabled": boolean("on", default=True),
                "tau_max": per_dof("the limit (500 on every DOF)", "N | N m", 1e-9, 1e9),
            }),
            "measurement_noise": obj("Gaussian noise on the measurements, independent per "
                                     "sample, from the measurement_noise stream", {
                "enabled": boolean("on", default=True),
                "xi_std": per_dof("standard deviation on xi ([0.02 m x3, 0.0035 rad x5])",
                                  "m | rad", 0, 10),
                "zeta_std": per_dof("standard deviation on zeta ([0.01 m/s x3, 0.0035 rad/s "
                                    "x5])", "m/s | rad/s", 0, 10),
            }),
            "measurement_delay_samples": integer("the controller sees the measurement of this "
                                                 "many samples ago", "-", 0, 1, default=0),
            "model_mismatch": obj("the controller's nominal model is the plant's times "
                                  "(1 + spread u), u ~ U(-1, 1) per trial", {
                "enabled": boolean("on", default=True),
                "spread": number("spread", "-", 0, 0.9, default=0.2),
            }),
        })],
    }


def actuation():
    return obj("the actuation level (docs/actuation.md)", {
        "level": enum("generalized: the plant receives tau; thrusters: tau is allocated to the "
                      "model's thrusters", ["generalized", "thrusters"], default="generalized"),
        "allocation": obj("the thruster allocation", {
            "method": enum("the allocation method", ["pseudo_inverse", "bounded_least_squares"]),
            "dof_weights": vector(6, "priority of each DOF Fx Fy Fz Wx Wy Wz when the demand is "
                                  "infeasible, 0 = not controlled, not all 0", "-", 0),
        }),
    })


def metrics():
    return obj("how traces are measured (docs/metrics.md)", {
        "transient_s": number("end of the transient phase, start of the tracking window; below "
                              "duration_s", "s", 0, default=0),
        "tracking_duration_s": number("length of the tracking window, 0: to the end", "s", 0,
                                      default=0),
        "robustness_shift_s": number("the late_ metrics repeat the tracking metrics on a window "
                                     "this much later; 0: none", "s", 0, default=10),
        "settling_band_position_m": number("settling band of the position", "m", 0,
                                           lower_open=True, default=0.01),
        "settling_band_attitude_deg": number("settling band of the attitude", "deg", 0,
                                             lower_open=True, default=0.5),
        "settling_band_joint_deg": number("settling band of the joints", "deg", 0,
                                          lower_open=True, default=0.5),
        "hf_cutoff_hz": number("cutoff of the high-frequency input fraction", "Hz", 0,
                               lower_open=True, default=5),
        "hf_segment_s": number("segment length of the input spectrum", "s", 0, lower_open=True,
                               default=10),
    })


def controller_defs(registry):
    """One params object per registered controller, from the registry's own table."""
    defs = {}
    names = [entry["name"] for entry in registry]
    for entry in registry:
        properties = {}
        for p in entry["params"]:
            text = f"{p['meaning']} (default {json.dumps(p['default'])}" + \
                   (", log scale" if p["log_scale"] else "") + \
                   ("" if p["tunable"] else ", not tuned") + ")"
            if p["per_dof"]:
                properties[p["name"]] = per_dof(text, p["unit"], p["lower"], p["upper"])
            else:
                properties[p["name"]] = number(text, p["unit"], p["lower"], p["upper"])
        defs["params_" + entry["name"]] = obj(f"{entry['name']}: {entry['summary']}", properties,
                                              title=f"{entry['name']} parameters")
    controller = {
        "type": "object",
        "description": "a registered controller with a label and parameters",
        "properties": {
            "name": enum("the registered controller (`uvmsbench list`)", names),
            "label": string("its name in the tables, unique in the study (default the name)"),
            "params": {"description": "its parameters; any not given takes its default; null: "
                                      "all defaults", "type": ["object", "null"]},
        },
        "required": ["name"],
        "additionalProperties": False,
        "allOf": [{"if": {"properties": {"name": {"const": name}}, "required": ["name"]},
                   "then": {"properties": {"params": {"anyOf": [{"type": "null"},
                                                                ref("params_" + name)]}}}}
                  for name in names],
    }
    defs["controller"] = controller
    defs["controller_name"] = enum("a registered controller (`uvmsbench list`)", names)
    return defs


def study_schema(registry):
    defs = {}
    defs.update(trajectory_defs())
    defs.update(controller_defs(registry))
    properties = {
        "$schema": dollar_schema(),
        "schema": {"const": "uvmsbench.study/1", "description": "format version"},
        "name": string("names the result table and the figures (default the file's stem)"),
        "description": string("free text"),
        "model": string("plant model file, relative to the study file's folder (default "
                        "plant/models/paper_uvms.json, found in the data directory)"),
        "duration_s": number("trial length", "s", 1e-3, 1e5, default=100),
        "control_rate_hz": number("controller rate; it runs at t_k = k / rate with zero-order "
                                  "hold", "Hz", 0.1, 1e5, default=100),
        "initial_state": obj("the initial state (default the paper's xi0, at rest)", {
            "xi": per_dof("initial xi (default [2, 2, 0, 10 deg, 20 deg, 0, 0, 0]); theta away "
                          "from +-pi/2", "m | rad", -1e6, 1e6),
            "zeta": per_dof("initial zeta (default zeros)", "m/s | rad/s", -1e3, 1e3),
        }),
        "trajectory": ref("trajectory"),
        "integrator": integrator(),
        "current": current(),
        "waves": waves(),
        "hydrodynamics": obj("the hydrodynamics switches (docs/hydrodynamics.md)", {
            "arm_strips": boolean("the links' strip model of the model file (the model must have "
                                  "a strip on some link)", default=False),
            "froude_krylov": boolean("the fluid's pressure gradient on every body",
                                     default=False),
        }),
        "realism": realism(),
        "actuation": actuation(),
        "sanity": obj("bounds beyond which a trial is recorded as failed", {
            "max_position_error_m": number("position error", "m", 1e-6, 1e9, default=100),
            "max_speed_mps": number("speed", "m/s", 1e-6, 1e9, default=50),
            "max_angular_rate_radps": number("angular rate", "rad/s", 1e-6, 1e9, default=50),
        }),
        "metrics": metrics(),
        "controllers": {"type": "array", "minItems": 1,
                        "description": "the controllers: registry names, or {name, label, params}",
                        "items": {"anyOf": [ref("controller_name"), ref("controller")]}},
        "trials": integer("Monte Carlo trials first_trial .. first_trial + trials - 1, each under "
                          "every controller", "-", 1, 1000000, default=1),
        "first_trial": integer("index of the first trial", "-", 0, 1000000000000, default=0),
        "seed": integer("master seed of every random stream", "-", 0, default=1),
    }
    schema = {"$schema": DRAFT, "$id": BASE + "study.schema.json",
              "title": "uvmsbench study file (uvmsbench.study/1)",
              "description": "A study: a model, a trajectory, the controllers, the disturbances "
                             "and the metrics' windows (docs/study_files.md).",
              "type": "object", "properties": properties, "required": ["controllers"],
              "additionalProperties": False, "$defs": defs}
    return schema


# ---- Tune files ------------------------------------------------------------------------------

def tune_cost():
    """The cost of a tuning: weights, constraints, penalties, references."""
    return obj("the cost (docs/tuning.md)", {
        "weights": {**ref("metric_map"),
                    "description": "{metric: weight >= 0}, at least one positive [-]",
                    "minProperties": 1},
        "constraints": {"type": "array", "items": ref("constraint"),
                        "description": "bounds on metrics"},
        "failure_penalty": number("cost of a failed trial", "-", 1, 1e12),
        "constraint_penalty": number("weight of a violated constraint", "-", 0, 1e12),
        "references": {**ref("metric_map"),
                       "description": "{metric: reference > 0} each term is divided by "
                                      "[the metric's unit]"},
    })


def tune_algorithm():
    """The optimiser: NLopt's global and local phases and their budgets."""
    algorithm_name = {"description": "an NLopt algorithm, or \"none\" (also null) to skip the "
                                     "phase", "type": ["string", "null"]}
    return obj("the optimiser (NLopt)", {
        "global": algorithm_name,
        "local": algorithm_name,
        "global_evaluations": integer("objective calls of the global phase", "-", 0, 100000),
        "local_evaluations": integer("objective calls of the local phase", "-", 0, 100000),
        "xtol_rel": number("relative tolerance on the parameters", "-", 0, 1),
        "ftol_rel": number("relative tolerance on the cost", "-", 0, 1),
        "local_initial_step": number("initial step of the local phase, in the scaled box",
                                     "-", 1e-6, 1),
        "seed": integer("the optimiser's seed", "-", 0),
    })


def tune_pareto(metric):
    """A sweep of the trade-off between two metrics."""
    return obj("a sweep of the trade-off between two metrics", {
        "metric": metric,
        "y_metric": metric,
        "weights": {"type": "array", "minItems": 1, "items": {"type": "number", "minimum": 0},
                    "description": "weights of metric against y_metric [-]"},
        "bounds": {"type": "array", "minItems": 1,
                   "items": {"type": "number", "exclusiveMinimum": 0},
                   "description": "bounds on metric, instead of weights [the metric's unit]"},
        "local_evaluations": integer("objective calls of each sweep point", "-", 1, 100000),
    })


def tune_schema(registry):
    names = [entry["name"] for entry in registry]
    metric = string("a metric name, e.g. rms_position_error_m (`uvmsbench simulate` prints them "
                    "all)")
    choice = {"description": "a parameter name, or {name, lower, upper}",
              "anyOf": [string("a parameter name of the controller"), ref("parameter_choice")]}
    parameter_list = {"type": "array", "items": choice,
                      "description": "the parameters to tune; a controller without a list tunes "
                                     "every tunable parameter"}
    defs = {
        "parameter_choice": obj("a tuned parameter with bounds in its unit (inside the "
                                "registry's)", {
            "name": string("a parameter name of the controller", minLength=1),
            "lower": number("lower bound", "the parameter's unit"),
            "upper": number("upper bound", "the parameter's unit"),
        }, required=["name"]),
        "trial_range": {"type": "array", "description": "[begin, end): 0 <= begin, begin + 2 <= "
                        "end, at most 1,000,000 trials [-]",
                        "prefixItems": [{"type": "integer", "minimum": 0},
                                        {"type": "integer", "minimum": 2}],
                        "minItems": 2, "maxItems": 2},
        "metric_map": {"type": "object", "description": "{metric: number}",
                       "additionalProperties": {"type": "number", "minimum": 0}},
    }
    properties = {
        "$schema": dollar_schema(),
        "schema": {"const": "uvmsbench.tune/1", "description": "format version"},
        "name": string("names the tuning"),
        "description": string("free text"),
        "study": string("the study file, relative to the tune file's folder", minLength=1),
        "study_overrides": {"type": "object",
                            "description": "{\"dotted.key\": value}: --set overrides of the study",
                            "additionalProperties": True},
        "controller": enum("the controller to tune", names),
        "controllers": {"type": "array", "minItems": 1, "uniqueItems": True,
                        "items": ref("controller_name"), "description": "the controllers to tune"},
        "parameters": {"description": "one parameter list for every controller, or "
                                      "{controller: list}",
                       "anyOf": [parameter_list, {"type": "object",
                                                  "additionalProperties": parameter_list}]},
        "per_dof": {"description": "false: one value for all DOFs; \"groups\": translation, "
                                   "rotation, joints; true: each DOF",
                    "enum": [False, True, "groups"]},
        "cost": tune_cost(),
        "training_trials": ref("trial_range"),
        "validation_trials": ref("trial_range"),
        "algorithm": tune_algorithm(),
        "pareto": tune_pareto(metric),
    }
    defs["constraint"] = obj("a bound on a metric's mean (or on every trial's, statistic max), or "
                             "on its ratio to another metric", {
        "metric": metric,
        "max": number("the bound", "the metric's unit, or a ratio", 0, lower_open=True),
        "relative_to": metric,
        "statistic": enum("the mean over trials, or the worst trial", ["mean", "max"],
                          default="mean"),
    }, required=["metric", "max"])
    defs["controller_name"] = enum("a registered controller", names)
    return {"$schema": DRAFT, "$id": BASE + "tune.schema.json",
            "title": "uvmsbench tune file (uvmsbench.tune/1)",
            "description": "A tuning: a study, the controllers and parameters to tune, the cost, "
                           "the trials and the optimiser (docs/tuning.md).",
            "type": "object", "properties": properties, "required": ["schema", "study"],
            "oneOf": [{"required": ["controller"]}, {"required": ["controllers"]}],
            "additionalProperties": False, "$defs": defs}


# ---- Model files -----------------------------------------------------------------------------

def quantity(description, unit, value, source_required=True, unit_schema=None):
    """{"value", "unit", "source", "note"}: the unit the code works in, the value's provenance."""
    return obj(f"{description} [{unit}]", {
        "value": value,
        "unit": unit_schema if unit_schema is not None else {"const": unit},
        "source": string("where the value comes from", **({"minLength": 1}
                                                           if source_required else {})),
        "note": string("free text"),
    }, required=["value", "unit", "source"] if source_required else ["value", "unit"])


def num_value(lower=None, upper=None, lower_open=False):
    out = {"type": "number"}
    if lower is not None:
        out["exclusiveMinimum" if lower_open else "minimum"] = lower
    if upper is not None:
        out["maximum"] = upper
    return out


def vec_value(n, lower=None, upper=None):
    return {"type": "array", "items": num_value(lower, upper), "minItems": n, "maxItems": n}


def six_units(translation, rotation):
    """The unit of a [lin; ang] 6-vector: `translation` three times, then `rotation`."""
    return {"const": [translation] * 3 + [rotation] * 3}


def column(unit, what):
    """A quantity whose value is a list of numbers in `unit`, its source optional."""
    return quantity(what, unit, {"type": "array", "items": {"type": "number"}},
                    source_required=False)


def model_defs():
    """The $defs the model's sections share: positions, axes, inertia, mass, actuator dynamics,
    the thrust curve and limits."""
    position = quantity("a position", "m", vec_value(3, -100, 100))
    axis = quantity("a unit vector", "-", vec_value(3, -1, 1))
    inertia = quantity("inertia tensor about the centre of mass, symmetric positive definite",
                       "kg m^2", {"type": "array", "minItems": 3, "maxItems": 3,
                                  "items": vec_value(3, -1e6, 1e6)})
    buoyancy = quantity("buoyancy as a fraction of the weight", "-", num_value(0, 100))
    mass = quantity("mass", "kg", num_value(0, 1e6, True))
    dynamics = obj("actuator dynamics: {\"kind\": \"none\"}, {\"kind\": \"first_order\", "
                   "\"time_constant\"} or (thrusters) {\"kind\": \"transfer_function\", "
                   "\"numerator\", \"denominator\", \"source\"}", {
        "kind": enum("the kind", ["none", "first_order", "transfer_function"]),
        "time_constant": quantity("time constant (first_order)", "s", num_value(0, 1e3, True)),
        "numerator": column("-", "numerator coefficients b_0 .. b_m, highest power of s first, "
                                 "unit DC gain (transfer_function)"),
        "denominator": column("-", "denominator coefficients a_0 .. a_k, k <= 3, stable "
                                   "(transfer_function)"),
        "source": string("where the transfer function comes from"),
        "note": string("free text"),
    }, required=["kind"])
    curve = obj("the thrust curve: thrust, command voltage and electrical power at each point", {
        "thrust": column("N", "thrusts, strictly increasing, spanning the thrust limits"),
        "command": column("V", "command voltage at each thrust"),
        "power": column("W", "electrical power at each thrust"),
        "source": string("where the curve comes from", minLength=1),
        "note": string("free text"),
    }, required=["thrust", "command", "power", "source"])
    thrust_limits = quantity("[min, max] with min <= 0 < max: the largest reverse thrust as a "
                             "signed value, then the largest forward thrust", "N",
                             vec_value(2, -1e6, 1e6))
    return {"position": position, "unit_vector": axis, "inertia": inertia,
            "buoyancy_fraction": buoyancy, "mass": mass, "dynamics": dynamics, "curve": curve,
            "thrust_limits": thrust_limits}


def link_schema():
    """A link of the arm, with its joint and its strip model."""
    coefficient = quantity("a hydrodynamic coefficient", "-", num_value(0, 100))
    strip = obj("the link's strip model: a cylinder of cross-flow and axial drag and cross-flow "
                "added mass (docs/hydrodynamics.md)", {
        "diameter": quantity("diameter", "m", num_value(0, 10, True)),
        "length": quantity("length", "m", num_value(0, 100, True)),
        "start": ref("position"),
        "axis": ref("unit_vector"),
        "drag_coefficient": coefficient,
        "axial_drag_coefficient": coefficient,
        "added_mass_coefficient": coefficient,
        "gauss_points": quantity("Gauss points along the strip", "-",
                                 {"type": "integer", "minimum": 1}),
        "note": string("free text"),
    }, required=["diameter", "length", "start", "axis", "drag_coefficient",
                 "axial_drag_coefficient", "added_mass_coefficient"])
    return obj("a link and the joint that carries it", {
        "name": string("the link's name"),
        "joint": obj("the joint", {
            "name": string("an identifier [A-Za-z_][A-Za-z0-9_]* other than x, y, z, phi, theta, "
                           "psi (default q1, q2, ...)", pattern="^[A-Za-z_][A-Za-z0-9_]*$"),
            "origin": ref("position"),
            "rpy": quantity("orientation of the joint frame, roll pitch yaw", "rad",
                            vec_value(3, -10, 10)),
            "axis": ref("unit_vector"),
        }, required=["origin", "rpy", "axis"]),
        "mass": ref("mass"),
        "center_of_mass": ref("position"),
        "inertia": ref("inertia"),
        "buoyancy_fraction": ref("buoyancy_fraction"),
        "center_of_buoyancy": ref("position"),
        "strip": strip,
    }, required=["joint", "mass", "center_of_mass", "inertia", "buoyancy_fraction",
                 "center_of_buoyancy"])


def vehicle_schema():
    """The vehicle body: its mass, inertia, buoyancy, added mass and drag."""
    return obj("the vehicle body", {
        "mass": ref("mass"),
        "inertia": ref("inertia"),
        "buoyancy_fraction": ref("buoyancy_fraction"),
        "center_of_buoyancy": ref("position"),
        "added_mass": quantity("diagonal added mass [lin; ang]", "kg, kg, kg, kg m^2, kg m^2, "
                               "kg m^2", vec_value(6, 0, 1e6),
                               unit_schema=six_units("kg", "kg m^2")),
        "quadratic_drag": quantity("quadratic drag coefficients [lin; ang]", "kg/m, kg/m, kg/m, "
                                   "kg m^2, kg m^2, kg m^2", vec_value(6, 0, 1e6),
                                   unit_schema=six_units("kg/m", "kg m^2")),
        "linear_drag": quantity("linear drag coefficients [lin; ang]", "kg/s, kg/s, kg/s, "
                                "kg m^2/s, kg m^2/s, kg m^2/s", vec_value(6, 0, 1e6),
                                unit_schema=six_units("kg/s", "kg m^2/s")),
    }, required=["mass", "inertia", "buoyancy_fraction", "center_of_buoyancy", "added_mass",
                 "quadratic_drag"])


def actuator_schemas():
    """The thruster types, a thruster and a joint actuator."""
    thruster_type = obj("what a thruster can take from its type", {
        "thrust_limits": ref("thrust_limits"),
        "dynamics": ref("dynamics"),
        "curve": ref("curve"),
        "note": string("free text"),
    })
    thruster = obj("a thruster; a key it leaves out comes from its type", {
        "name": string("an identifier [A-Za-z_][A-Za-z0-9_]* (default t1, t2, ...)",
                       pattern="^[A-Za-z_][A-Za-z0-9_]*$"),
        "type": string("one of the thruster_types"),
        "position": ref("position"),
        "direction": ref("unit_vector"),
        "thrust_limits": ref("thrust_limits"),
        "dynamics": ref("dynamics"),
        "curve": ref("curve"),
        "note": string("free text"),
    }, required=["position", "direction"])
    joint_actuator = obj("the actuator of one joint, in joint order", {
        "joint": string("the joint's name, as a check"),
        "max_torque": quantity("torque limit", "N m", num_value(0, 1e6, True)),
        "dynamics": ref("dynamics"),
        "note": string("free text"),
    }, required=["max_torque"])
    return thruster_type, thruster, joint_actuator


def model_schema():
    defs = model_defs()
    vehicle = vehicle_schema()
    link = link_schema()
    thruster_type, thruster, joint_actuator = actuator_schemas()
    properties = {
        "$schema": dollar_schema(),
        "schema": {"const": "uvmsbench.model/1", "description": "format version"},
        "name": string("the model's name"),
        "description": string("free text"),
        "rigid": boolean("drop every hydrodynamic term and the buoyancy", default=False),
        "gravity": quantity("gravitational acceleration", "m/s^2", num_value(0, 100)),
        "water_density": quantity("water density", "kg/m^3", num_value(0, 2000, True)),
        "vehicle": vehicle,
        "links": {"type": "array", "minItems": 1, "items": link,
                  "description": "the arm's links, base first"},
        "end_effector": ref("position"),
        "thruster_types": {"type": "object", "additionalProperties": thruster_type,
                           "description": "{NAME: type}: thruster types a thruster can name"},
        "thrusters": {"type": "array", "items": thruster, "description": "the thrusters"},
        "joint_actuators": {"type": "array", "items": joint_actuator,
                            "description": "one actuator per joint, in order"},
    }
    return {"$schema": DRAFT, "$id": BASE + "model.schema.json",
            "title": "uvmsbench model file (uvmsbench.model/1)",
            "description": "A vehicle-manipulator model: every parameter with its unit and source "
                           "(docs/model_files.md, \"Describing an arm\").",
            "type": "object", "properties": properties,
            "required": ["schema", "name", "gravity", "vehicle", "links"],
            "additionalProperties": False, "$defs": defs}


def render(schema):
    return json.dumps(schema, indent=2, ensure_ascii=False) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--probe", required=True, help="the schema_probe binary")
    parser.add_argument("--check", action="store_true", help="exit 1 if a schema is stale")
    args = parser.parse_args()
    registry = json.loads(subprocess.run([args.probe], check=True, capture_output=True,
                                         text=True).stdout)["controllers"]
    outputs = {"study.schema.json": study_schema(registry),
               "tune.schema.json": tune_schema(registry),
               "model.schema.json": model_schema()}
    stale = []
    for name, schema in outputs.items():
        path = HERE / name
        text = render(schema)
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(name)
        else:
            path.write_text(text)
    if stale:
        print(f"schemas/{', schemas/'.join(stale)}: not current; run schemas/make_schemas.py "
              "--probe BUILD/tests/schemas/schema_probe", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
