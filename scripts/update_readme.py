#!/usr/bin/python3
"""Writes README.md's results section from the result tables, tune tables and traces.

    update_readme.py [--readme README.md] [--results results] [--traces results/traces]
                     [--figures results/figures] [--reference smc_eal] [--check]

Rewrites what lies between the markers

    <!-- results:begin -->
    <!-- results:end -->

and nothing else; without markers it appends a "## Results" section holding them. The section
(docs/results.md shows it): "The paper's claims, tested", one row per claim with a verdict
computed from the tables by the rules in CLAIMS below; then each result table, the studies
under disturbance first (compare_tuned, compare_current, compare_current_noise), then those
without (paper_helix, paper_helix_reaching, paper_helix_1khz), each with a tracking-phase table, a transient-phase
table, the window-robustness check and the paired differences against the study's first
controller; the studies at the thruster level (docs/actuation.md) apart, under "At the thruster
level": each with its thruster metrics, then each <s>_thrusters against its generalised-force
twin <s> per controller, with one sentence computed from both tables; the switching amplitude
of the reference controller on paper_helix, from its trace;
one row per tuned controller; the published files; the figures that exist. A table that is
absent is skipped with a note on stderr.

Deterministic: the same inputs give the same README bytes (no dates, sorted inputs, fixed number
formatting). --check writes nothing and exits 1 if the README is not up to date. Standard
library only.
"""

import argparse
import math
import os
import statistics
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from uvms_tools import (TAU_COLUMNS, TAU_TEXT, TAU_UNITS, MarkerError, load_tables,  # noqa: E402
                        read_trace, splice_markers, with_fallback, write_atomic)

# --- the paper's claims: the rules, as data ---------------------------------------------------
#
# Every rule compares a 95 % confidence interval with a threshold and gives one of three states:
# it holds when the whole interval is on the good side, it does not hold when the whole interval
# is on the bad side, and it is undecided when the interval straddles the threshold. A table of
# one trial has no interval: its value is compared. A claim tested in several cases (studies,
# gain sets) holds if every case holds, does not hold if none does, and otherwise "holds only"
# in the cases (their `scope`) where it does.
#
# kind "bounds":   every condition (metric, "<" or ">=", threshold, unit) of each case
#                  (study, controller label, scope); "<" is decided on the upper bound, ">=" on
#                  the lower.
# kind "relative": the metric's upper bound below max(ratio x the reference controller's mean in
#                  the same study, floor).
# kind "lower":    the controller's metric lower than the rival's on the same trials (one trial:
#                  the values; more: the paired 95 % interval of controller - rival below 0).
# kind "best":     for every other controller of the study, the paired interval of controller -
#                  rival below 0 on every metric (lower error: better); does not hold if a rival's
#                  interval lies above 0 on some metric; otherwise not distinguishable.
CLAIMS = [
    {"id": "a", "claim": "accurate tracking", "kind": "bounds",
     "cases": [("paper_helix", "smc_eal", "without disturbance"),
               ("compare_current", "smc_eal", "under current and mismatch with the default gains"),
               ("compare_current", "smc_eal_designed",
                "with eps above the disturbance bound (designed gains)")],
     "conditions": [("rms_position_error_m", "<", 1e-3, "m"),
                    ("rms_attitude_error_deg", "<", 0.1, "deg")]},
    {"id": "b", "claim": "chattering eliminated", "kind": "relative",
     "cases": [("paper_helix", "smc_eal", "without disturbance"),
               ("compare_current", "smc_eal", "under current and mismatch with the default gains"),
               ("compare_current", "smc_eal_designed", "with the designed gains")],
     "metric": "hf_fraction_mean", "reference": "ctc", "ratio": 2.0, "floor": 0.01},
    {"id": "c", "claim": "arrival (reaching) time reduced compared with the constant-rate law",
     "kind": "lower", "study": "paper_helix_reaching", "controller": "smc_eal",
     "rival": "smc_cr_same_eps",
     "metric": "reaching_time_s", "unit": "s"},
    {"id": "d", "claim": "robustness to uncertainty and time-varying disturbances", "kind": "bounds",
     "cases": [("compare_current", "smc_eal", "with the default gains"),
               ("compare_current", "smc_eal_designed",
                "when eps is above the matched-disturbance bound (designed gains)"),
               ("compare_current_noise", "smc_eal_designed",
                "with the designed gains and measurement noise")],
     # "errors small": inside the settling bands of docs/metrics.md (1 cm, 0.5 deg)
     "conditions": [("sliding_fraction_min", ">=", 0.9, ""),
                    ("rms_attitude_error_deg", "<", 0.5, "deg"),
                    ("rms_position_error_m", "<", 0.01, "m")]},
    {"id": "e", "claim": "better accuracy than the alternatives under disturbances", "kind": "best",
     "study": "compare_tuned", "controller": "smc_eal_tuned",
     "metrics": [("rms_position_error_m", "m"), ("rms_attitude_error_deg", "deg")]},
]

MARKERS = "results"  # the section lies between <!-- results:begin --> and <!-- results:end -->
# Study order within each group (under disturbance first, compare_tuned leading); other tables
# follow in their group by name.
STUDY_ORDER = ["paper_helix", "paper_helix_reaching", "paper_helix_1khz", "compare_tuned",
               "compare_current", "compare_current_noise", "station_keeping_waves",
               "paper_helix_thrusters", "bluerov2_helix"]  # at the thruster level
TUNE_ORDER = ["smc_eal", "smc_cr", "smc_bl", "smc_pr", "smc_sta", "pid", "ctc"]
COMMAND = "/usr/bin/python3 scripts/update_readme.py"

METRIC_NAMES = {
    "rms_position_error_m": "RMS position error",
    "rms_attitude_error_deg": "RMS attitude error",
    "rms_joint_error_deg": "RMS joint error",
    "tv_tau_per_s": "TV(τ)/s",
    "mean_square_input_N2": "mean-square input",
    "effort_N2_s": "effort",
    "hf_fraction_mean": "high-frequency fraction",
    "reaching_time_s": "reaching time",
    "sliding_fraction_min": "sliding fraction (min over DOFs)",
}
# Tracking phase (t >= transient_s). A table without mean_square_input_N2 (written before it
# existed) shows effort_N2_s in its place.
TRACKING = [
    ("rms_position_error_m", "RMS position error [m]"),
    ("rms_attitude_error_deg", "RMS attitude error [deg]"),
    ("rms_joint_error_deg", "RMS joint error [deg]"),
    ("tv_tau_per_s", "TV(τ)/s [N/s]¹"),
    ("mean_square_input_N2", "mean-square input (1/T)∫‖τ‖²dt [N²]¹"),
]
TRACKING_FALLBACK = {"mean_square_input_N2": ("effort_N2_s", "effort ∫‖τ‖²dt [N² s]¹")}
# Transient phase (t < transient_s); `True`: only for controllers with a sliding surface.
TRANSIENT = [
    ("reaching_time_s", "reaching time [s]²", True),
    ("settling_time_position_s", "settling time, position [s]", False),
    ("overshoot_position_m", "overshoot, position [m]", False),
    ("transient_iae_position_error_m_s", "IAE position, transient [m s]", False),
    ("sliding_fraction_min", "sliding fraction, min over DOFs²", True),
]
# The window-robustness check (tests/results/window_test.py): each published tracking mean and
# its late_ twin over the window starting robustness_shift_s later.
ROBUST_METRICS = ["rms_position_error_m", "rms_attitude_error_deg", "rms_joint_error_deg",
                  "tv_tau_per_s", "mean_square_input_N2"]
ROBUST_RELATIVE = 0.02
NOT_APPLICABLE = "—"
# (trace column, name, unit): ("tau_Fx_N", "F_x", "N") ... ("tau_tau2_N_m", "τ_2", "N m")
TAU = list(zip(TAU_COLUMNS, TAU_TEXT, TAU_UNITS))
FIGURES = [  # (file suffix, caption); per study, in this order
    ("trajectory_3d", "desired and actual 3-D trajectory (the paper's Fig. 4)"),
    ("inputs_position", "position control inputs F_x, F_y, F_z (Fig. 5)"),
    ("inputs_attitude", "attitude control inputs W_x, W_y, W_z (Fig. 6)"),
    ("inputs_joints", "joint control inputs τ_1, τ_2 (Fig. 7)"),
    ("tracking_errors", "tracking error norms over time, the phases marked"),
    ("sliding_surface", "sliding variables |s(t)| of the sliding-mode controllers"),
    ("boxplots", "per-trial tracking-phase RMS errors, chattering and mean-square input"),
    ("tracking_vs_chattering", "tracking against chattering, one point per controller, 95 % CI"),
    ("thrusts", "thrust of each thruster over time, smc_eal against smc_bl, with a zoom; the "
                "thruster limits dashed"),
    ("thruster_metrics", "thruster metrics across controllers: thrust variation, reversals, time "
                         "at a limit, wrench error and mean power"),
]
# The thruster level (docs/actuation.md): the per-study table of the thruster metrics (tracking
# phase; the power column only when some controller has a finite mean), and the comparison of a
# thruster study <s>_thrusters with its generalised-force twin <s>: (metric, heading) at both
# levels, then at the thruster level alone.
THRUSTER = [
    ("thrust_tv_N_per_s", "thrust TV/s [N/s]³"),
    ("thrust_reversals_per_s", "thrust reversals [1/s]³"),
    ("thrust_limit_fraction", "time at a limit [-]⁴"),
    ("wrench_error_rms_N", "wrench error RMS [N]⁵"),
    ("wrench_error_max_N", "wrench error max [N]⁵"),
    ("thrust_mean_power_W", "mean power [W]³"),
]
THRUSTER_NOTE = ("³ Summed over the thrusters. ⁴ The share of the tracking phase with any "
                 "thruster at a limit. ⁵ ‖τ_v − B f‖ on the controlled DOFs, N and N m mixed. "
                 "docs/actuation.md gives every formula.")
TWIN_SUFFIX = "_thrusters"
TWIN_BOTH = [("rms_position_error_m", "RMS position error [m]"),
             ("tv_tau_per_s", "TV(τ)/s [N/s]"),
             ("hf_fraction_mean", "high-frequency fraction")]
TWIN_THRUSTERS = [("thrust_tv_N_per_s", "thrust TV/s [N/s]"),
                  ("thrust_reversals_per_s", "thrust reversals [1/s]"),
                  ("thrust_limit_fraction", "time at a limit [-]")]
THRUST_PAIR = ("smc_eal", "smc_bl")  # the pair the comparison sentence ranks
UNCHANGED = 0.005  # a relative change below 0.5 % is "unchanged" in the sentence
# A study <s>_dry_arm repeats <s> with the arm's strips and Froude-Krylov off (docs/hydrodynamics.md):
# shown under <s> as what the arm in water moved, not as a study of its own.
DRY_SUFFIX = "_dry_arm"
DRY_BOTH = [("rms_position_error_m", "RMS position error [m]"),
            ("rms_attitude_error_deg", "RMS attitude error [deg]"),
            ("rms_joint_error_deg", "RMS joint error [deg]"),
            ("mean_square_input_N2", "mean-square input")]
DRY_WHY = (
    "Why: each link now carries its strip's added mass (2.5 kg on link 2, +32 % on M77) and the "
    "drag of the water moving past it (4.8 N on link 2 at 0.5 m/s across it), and every body the "
    "Froude–Krylov force ρV a_c of the accelerating current. The model-based laws (the sliding "
    "modes and ctc) carry the same strips in their nominal model, in still water: the links' "
    "added mass and drag enter their inverse dynamics, and the joints' share of the disturbance "
    "left to the switching or feedback term shrinks, while the current's drag on the links, "
    "which no controller measures, and the Froude–Krylov force push the vehicle. pid has no "
    "model: it meets the links' added mass and drag as a disturbance of the joints. The designed "
    "gains follow the new bound (docs/controllers.md).")
SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


# --- numbers -----------------------------------------------------------------------------------

def _exponent(x):
    return int(math.floor(math.log10(abs(x)))) if x else 0


def _scaled(e):
    return f"·10{str(e).translate(SUPERSCRIPT)}"


def fmt(x, digits=3):
    """x to `digits` significant digits; powers of ten outside [1e-3, 1e4)."""
    if x is None or not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    e = _exponent(x)
    if -3 <= e < 4:
        decimals = max(0, digits - 1 - e)
        return f"{x:.{decimals}f}"
    return f"{x / 10 ** e:.{digits - 1}f}{_scaled(e)}"


def fmt_pm(mean, half):
    """mean ± half-width, the half-width to 2 significant digits and the mean to the same
    decimal place (at most 6 significant digits); one power of ten for both outside
    [1e-3, 1e4)."""
    if mean is None or not math.isfinite(mean):
        return "–"
    if half is None or not math.isfinite(half):
        return fmt(mean)
    if half == 0:
        return f"{fmt(mean)} ± 0"
    e = _exponent(mean) if mean else _exponent(half)
    scale, suffix = (1.0, "") if -3 <= e < 4 else (10.0 ** e, _scaled(e))
    m, h = mean / scale, half / scale
    decimals = max(0, 1 - _exponent(h))
    decimals = min(decimals, max(0, 5 - _exponent(m)))
    mtext = f"{m:.{decimals}f}"
    if float(mtext) == 0:
        mtext = mtext.lstrip("-")  # no "-0.00"
    text = f"{mtext} ± {h:.{decimals}f}"
    return f"({text}){suffix}" if suffix else text


def half_width(stats):
    if not stats or stats.get("ci_low") is None or stats.get("ci_high") is None:
        return None
    return (stats["ci_high"] - stats["ci_low"]) / 2.0


def percent(x):
    return "–" if x is None else f"{100.0 * x:.0f} %"


# --- inputs ------------------------------------------------------------------------------------

def disturbed(doc):
    """Whether a table's study has a current, waves, model mismatch or measurement noise."""
    study = doc["study"]
    realism = study.get("realism", {})
    return bool(study.get("current", {}).get("enabled")
                or study.get("waves", {}).get("enabled")
                or realism.get("model_mismatch", {}).get("enabled")
                or realism.get("measurement_noise", {}).get("enabled"))


def thruster_level(doc):
    """Whether a table's study ran at the thruster level (docs/actuation.md)."""
    actuation = doc["study"].get("actuation")
    return isinstance(actuation, dict) and actuation.get("level") == "thrusters"


def study_order(names):
    first = [n for n in STUDY_ORDER if n in names]
    return first + sorted(n for n in names if n not in STUDY_ORDER)


def rel(path, start):
    return os.path.relpath(path, start).replace(os.sep, "/")


def entry_of(doc, label):
    return next((c for c in doc["controllers"] if c["label"] == label), None)


def estimate(doc, label, metric):
    """{mean, lo, hi, n} of a controller's metric: the 95 % interval of the mean, or lo = hi =
    the value for a single trial; None if the controller or a finite mean is missing."""
    entry = entry_of(doc, label)
    s = entry["statistics"].get(metric) if entry else None
    if not s or s.get("mean") is None:
        return None
    n = s.get("count", 0)
    if n >= 2 and s.get("ci_low") is not None and s.get("ci_high") is not None:
        return {"mean": s["mean"], "lo": s["ci_low"], "hi": s["ci_high"], "n": n}
    return {"mean": s["mean"], "lo": s["mean"], "hi": s["mean"], "n": n}


def windows(doc):
    """(transient_s, robustness_shift_s or None) from a table's study echo."""
    m = doc["study"].get("metrics", {})
    return float(m.get("transient_s", 0.0)), m.get("robustness_shift_s")


# --- Student's t, for paired intervals the table does not hold ---------------------------------

def _betacf(a, b, x):
    """Continued fraction of the incomplete beta function (Numerical Recipes, 3rd ed., 6.4)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        for aa in (m * (b - m) * x / ((qam + m2) * (a + m2)),
                   -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + aa / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def _betainc(a, b, x):
    """Regularised incomplete beta I_x(a, b)."""
    if x <= 0.0 or x >= 1.0:
        return max(0.0, min(1.0, x))
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                     + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_quantile(p, df):
    """The p-quantile (p > 0.5) of Student's t with df degrees of freedom, by bisection."""
    lo, hi = 0.0, 1e4
    for _ in range(200):
        t = 0.5 * (lo + hi)
        upper_tail = 0.5 * _betainc(0.5 * df, 0.5, df / (df + t * t))
        lo, hi = (t, hi) if 1.0 - upper_tail < p else (lo, t)
    return 0.5 * (lo + hi)


def paired(doc, a, b, metric):
    """{mean, lo, hi, n} of a_i - b_i on the same trials: the table's paired difference if it
    holds one (either order), else computed from the rows (Student's paired t interval)."""
    for p in doc.get("paired_differences", []):
        if p["metric"] == metric and {p["a"], p["b"]} == {a, b} and p["mean_difference"] is not None:
            sign = 1.0 if p["a"] == a else -1.0
            m, lo, hi = (sign * p["mean_difference"], p["ci_low"], p["ci_high"])
            if lo is None or hi is None:
                lo = hi = m
            elif sign < 0:
                lo, hi = -hi, -lo
            return {"mean": m, "lo": lo, "hi": hi, "n": p["pairs"]}
    rows = {}
    for r in doc.get("trials", []):
        if r["controller"] in (a, b):
            rows.setdefault(r["trial"], {})[r["controller"]] = r["metrics"].get(metric)
    d = [v[a] - v[b] for _, v in sorted(rows.items())
         if v.get(a) is not None and v.get(b) is not None]
    if not d:
        return None
    mean = sum(d) / len(d)
    if len(d) < 2:
        return {"mean": mean, "lo": mean, "hi": mean, "n": len(d)}
    half = t_quantile(0.975, len(d) - 1) * statistics.stdev(d) / math.sqrt(len(d))
    return {"mean": mean, "lo": mean - half, "hi": mean + half, "n": len(d)}


# --- the paper's claims, tested ------------------------------------------------------------------

ABSENT = "absent"
WORD = {True: "holds", False: "does not hold", None: "undecided", ABSENT: "not tested"}


def fmt_ci(v, unit=""):
    """A figure with its 95 % interval, "m [lo, hi] unit", to as many digits as tell the bounds
    apart (3 to 6); a single trial's value is marked as such."""
    u = f" {unit}" if unit else ""
    if v["n"] < 2:
        return f"{fmt(v['mean'])}{u} (one trial)"
    half = (v["hi"] - v["lo"]) / 2.0
    digits = 3 if half <= 0 or not v["mean"] else \
        min(6, max(3, _exponent(v["mean"]) - _exponent(half) + 2))
    return f"{fmt(v['mean'], digits)}{u} [{fmt(v['lo'], digits)}, {fmt(v['hi'], digits)}]"


def below(v, limit):
    """True if the interval lies below limit, False if at or above it, None if it straddles."""
    return True if v["hi"] < limit else False if v["lo"] >= limit else None


def at_least(v, limit):
    return True if v["lo"] >= limit else False if v["hi"] < limit else None


def combine(states):
    """All of several conditions: False if one fails, ABSENT if one could not be tested (and none
    failed), True if all hold, else None."""
    if False in states:
        return False
    if ABSENT in states:
        return ABSENT
    return True if all(s is True for s in states) else None


def and_join(items):
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def compose(cases):
    """The verdict of a claim from its cases [(scope, state)]."""
    present = [(scope, st) for scope, st in cases if st != ABSENT]
    absent = [scope for scope, st in cases if st == ABSENT]
    if not present:
        return "not tested: the tables lack it"
    true = [scope for scope, st in present if st is True]
    false = [scope for scope, st in present if st is False]
    open_ = [scope for scope, st in present if st is None]
    if len(true) == len(present):
        verdict = "holds"
    elif len(false) == len(present):
        verdict = "does not hold"
    elif not true and not false:
        verdict = "undecided at 95 %"
    else:
        parts = [f"holds only {and_join(true)}"] if true else [f"does not hold {and_join(false)}"]
        if open_:
            parts.append(f"undecided at 95 % {and_join(open_)}")
        verdict = "; ".join(parts)
    if absent:
        verdict += f"; not tested {and_join(absent)}"
    return verdict


def metric_name(metric):
    return METRIC_NAMES.get(metric, metric)


def case_doc(tables, study, label):
    """(table, None) or (None, why it is missing)."""
    if study not in tables:
        return None, f"no table `results/{study}.json`"
    if entry_of(tables[study], label) is None:
        return None, f"no `{label}` in {study}"
    return tables[study], None


def claim_bounds(rule, tables):
    lines, cases = [], []
    for study, label, scope in rule["cases"]:
        doc, why = case_doc(tables, study, label)
        if doc is None:
            lines.append(f"{study} `{label}`: {why}")
            cases.append((scope, ABSENT))
            continue
        states, parts = [], []
        for metric, op, limit, unit in rule["conditions"]:
            v = estimate(doc, label, metric)
            if v is None:
                states.append(ABSENT)
                parts.append(f"{metric_name(metric)} –")
                continue
            states.append(below(v, limit) if op == "<" else at_least(v, limit))
            parts.append(f"{metric_name(metric)} {fmt_ci(v, unit)}")
        state = combine(states)
        cases.append((scope, state))
        lines.append(f"{study} `{label}`: " + "; ".join(parts) + f" → {WORD[state]}")
    rule_text = " and ".join(
        f"{metric_name(m)} {'upper' if op == '<' else 'lower'} bound {'<' if op == '<' else '≥'} "
        f"{limit:g}{' ' + unit if unit else ''}" for m, op, limit, unit in rule["conditions"])
    studies = sorted({c[0] for c in rule["cases"]}, key=STUDY_ORDER.index)
    where = (", ".join(studies) + "; " + ", ".join(metric_name(c[0]) for c in rule["conditions"])
             + ", tracking phase")
    return where, lines, rule_text, compose(cases), []


def claim_relative(rule, tables):
    metric, ref = rule["metric"], rule["reference"]
    lines, cases, cutoff = [], [], None
    for study, label, scope in rule["cases"]:
        doc, why = case_doc(tables, study, label)
        r = estimate(doc, ref, metric) if doc else None
        v = estimate(doc, label, metric) if doc else None
        if doc is None or v is None or r is None:
            why = why or f"no {metric} of `{label}` and `{ref}` in {study}"
            lines.append(f"{study} `{label}`: {why}")
            cases.append((scope, ABSENT))
            continue
        cutoff = cutoff or doc["study"].get("metrics", {}).get("hf_cutoff_hz")
        limit = max(rule["ratio"] * r["mean"], rule["floor"])
        state = below(v, limit)
        cases.append((scope, state))
        lines.append(f"{study} `{label}` {fmt_ci(v)} against `{ref}` {fmt(r['mean'])}, "
                     f"bound {fmt(limit)} → {WORD[state]}")
    rule_text = (f"upper bound < max({rule['ratio']:g} × `{ref}`'s mean in the same study, "
                 f"{rule['floor']:g})")
    studies = sorted({c[0] for c in rule["cases"]}, key=STUDY_ORDER.index)
    share = f"share of input power above {cutoff:g} Hz" if cutoff else "share of high-frequency input power"
    where = f"{', '.join(studies)}; {metric} ({share}), tracking phase; `{ref}` a smooth law"
    return where, lines, rule_text, compose(cases), []


def claim_lower(rule, tables):
    study, own, rival, metric, unit = (rule[k] for k in ("study", "controller", "rival", "metric", "unit"))
    where = f"{study}; {metric_name(metric)} (`{metric}`), transient phase"
    rule_text = (f"`{own}`'s lower than `{rival}`'s (one trial: the values; more: the paired 95 % "
                 "interval of the difference below 0)")
    doc = tables.get(study)
    missing = [lab for lab in (own, rival) if doc is None or entry_of(doc, lab) is None
               or metric not in entry_of(doc, lab)["statistics"]]
    if missing:
        why = f"no table `results/{study}.json`" if doc is None else \
            f"no {metric} of {and_join(f'`{m}`' for m in missing)} in {study}"
        return where, [why], rule_text, "not tested: the tables lack it", []
    a, b = estimate(doc, own, metric), estimate(doc, rival, metric)
    text = lambda v: "never reached" if v is None else fmt_ci(v, unit)  # noqa: E731
    line = f"`{own}` {text(a)}, `{rival}` {text(b)}"
    if doc["study"]["trials"] < 2 or a is None or b is None:
        if a is None:
            state = False
        else:
            state = b is None or a["mean"] < b["mean"]
    else:
        d = paired(doc, own, rival, metric)
        state = None if d is None else True if d["hi"] < 0 else False if d["lo"] > 0 else None
        if d is not None:
            line += f"; paired difference {fmt_ci(d, unit)}"
    return where, [line + f" → {WORD[state]}"], rule_text, WORD[state], []


def claim_best(rule, tables):
    study, own, metrics = rule["study"], rule["controller"], rule["metrics"]
    names = " and ".join(metric_name(m) for m, _ in metrics)
    where = f"{study}; paired differences `{own}` − rival, {names}, tracking phase"
    rule_text = (f"for every rival, the paired 95 % interval of `{own}` − rival below 0 on "
                 f"{names}; does not hold if one lies above 0")
    doc, why = case_doc(tables, study, own)
    if doc is None:
        return where, [why], rule_text, "not tested: the tables lack it", []
    rows = []  # (rival, [(metric, unit, d, state)], state, relative advantage of the rival)
    for rival in (c["label"] for c in doc["controllers"] if c["label"] != own):
        cells, score = [], 0.0
        for metric, unit in metrics:
            d = paired(doc, own, rival, metric)
            st = ABSENT if d is None else True if d["hi"] < 0 else False if d["lo"] > 0 else None
            m = estimate(doc, own, metric)
            if d is not None and m and m["mean"]:
                score += d["mean"] / abs(m["mean"])
            cells.append((metric, unit, d, st))
        rows.append((rival, cells, combine([c[3] for c in cells]), score))
    if not rows:
        return where, [f"{study} has no rival of `{own}`"], rule_text, "not tested: no rival", []
    losing = [r for r in rows if r[2] is False]
    open_ = [r for r in rows if r[2] is None]
    untested = [r for r in rows if r[2] == ABSENT]
    closest = max(losing or rows, key=lambda r: (r[3], r[0]))
    if losing:
        verdict = f"does not hold: `{closest[0]}` is more accurate"
    elif open_:
        verdict = "not distinguishable from " + and_join(f"`{r[0]}`" for r in open_)
    elif untested:
        verdict = "not tested: no paired differences"
    else:
        verdict = "holds"
    if untested and (losing or open_):
        verdict += f"; not tested against {and_join(f'`{r[0]}`' for r in untested)}"
    label = "the most accurate rival" if losing else "the closest rival"
    lines = [f"`{own}` − `{closest[0]}` ({label}): " + "; ".join(
        f"{metric_name(m)} {fmt_ci(d, u) if d else '–'}" for m, u, d, _ in closest[1])]
    detail = [f"Claim ({rule['id']}) against every rival on {study}: paired difference `{own}` − "
              "rival, mean [95 % CI]; below 0: "
              f"`{own}` more accurate.", "",
              "| rival | " + " | ".join(f"Δ {metric_name(m)} [{u}]" for m, u in metrics) + " | |",
              "|---|" + "---:|" * len(metrics) + "---|"]
    verdicts = {True: f"`{own}` more accurate", False: "rival more accurate",
                None: "not distinguishable", ABSENT: "not tested"}
    for rival, cells, st, _ in rows:
        detail.append(f"| `{rival}` | " + " | ".join(fmt_ci(d) if d else "–" for _, _, d, _ in cells)
                      + f" | {verdicts[st]} |")
    return where, lines, rule_text, verdict, detail + [""]


CLAIM_KINDS = {"bounds": claim_bounds, "relative": claim_relative, "lower": claim_lower,
               "best": claim_best}


def evaluate_claims(tables, rules=CLAIMS):
    """[{id, claim, where, measured (lines), rule, verdict, detail (lines)}] for {study: table}."""
    out = []
    for rule in rules:
        where, measured, rule_text, verdict, detail = CLAIM_KINDS[rule["kind"]](rule, tables)
        out.append({"id": rule["id"], "claim": rule["claim"], "where": where, "measured": measured,
                    "rule": rule_text, "verdict": verdict, "detail": detail})
    return out


def claims_section(tables):
    lines = ["### The paper's claims, tested", "",
             "Computed by `scripts/update_readme.py` from the tables, by the rules in its `CLAIMS` "
             "list: a rule holds when the whole 95 % confidence interval lies on the good side of "
             "its threshold, does not hold when the whole interval lies on the other side, and is "
             "undecided when the interval straddles it (one trial: the value itself). A claim "
             "tested in several cases \"holds only\" in those where it holds.", "",
             "| claim | study, metric | measured, mean [95 % CI] | rule | verdict |",
             "|---|---|---|---|---|"]
    details = []
    for c in evaluate_claims(tables):
        lines.append(f"| ({c['id']}) {c['claim']} | {c['where']} | {'<br>'.join(c['measured'])} | "
                     f"{c['rule']} | **{c['verdict']}** |")
        details += c["detail"]
    return lines + [""] + details


# --- sections ----------------------------------------------------------------------------------

def controller_cell(entry):
    label, name = entry["label"], entry["name"]
    return f"`{label}`" if label == name else f"`{label}` ({name})"


def stat_cell(entry, metric):
    s = entry["statistics"].get(metric)
    return fmt_pm(s.get("mean"), half_width(s)) if s else "–"


def is_sliding(entry):
    """Whether a controller has a sliding surface: a sliding-mode law, or s-based metrics."""
    return entry["name"].startswith("smc_") or any(
        k.startswith(("reaching_time", "sliding_fraction", "s_zero_crossings"))
        for k in entry["statistics"])


def tracking_columns(doc):
    return with_fallback(doc, TRACKING, TRACKING_FALLBACK)


def window_text(doc):
    transient, shift = windows(doc)
    late = ("robustness check: not in this table" if shift is None else
            "robustness check: none (robustness_shift_s = 0)" if not shift else
            f"robustness check: window from {transient + shift:g} s")
    return f"transient t < {transient:g} s; tracking t ≥ {transient:g} s; {late}"


def window_robustness(doc, metrics=ROBUST_METRICS, relative=ROBUST_RELATIVE):
    """The window-robustness check of one result table: for every controller and tracking
    metric m it publishes, |mean(late_m) - mean(m)| must be below the 95 % CI half-width of m's
    mean (for a one-trial table, the batch-means half-width of its time average, batch_hw_m), or
    below `relative` x |mean(m)|. Returns (pairs checked, failures), a failure being
    {controller, metric, mean, late, half_width, why}."""
    checked, failures = 0, []
    for entry in doc["controllers"]:
        for metric in metrics:
            s = entry["statistics"].get(metric)
            if not s or s.get("mean") is None:
                continue  # not published (or every trial failed): nothing to move
            checked += 1
            late = entry["statistics"].get("late_" + metric)
            mean, half = s["mean"], half_width(s)
            if half is None and s.get("count") == 1:
                # One trial has no spread across trials: its own time average's uncertainty,
                # the batch-means half-width over the tracking window (docs/metrics.md).
                batch = entry["statistics"].get("batch_hw_" + metric)
                half = None if not batch else batch.get("mean")
            fail = {"controller": entry["label"], "metric": metric, "mean": mean,
                    "late": None if not late else late.get("mean"), "half_width": half}
            if fail["late"] is None:
                failures.append(dict(fail, why=f"no finite late_{metric}"))
                continue
            diff = abs(fail["late"] - mean)
            if diff == 0 or (half is not None and diff < half) or diff < relative * abs(mean):
                continue
            failures.append(dict(fail, why=f"|Δ| = {diff:.4g} is not below the CI half-width "
                                 f"({'none' if half is None else f'{half:.4g}'}) nor "
                                 f"{100 * relative:g} % of |mean| ({relative * abs(mean):.4g})"))
    return checked, failures


def robustness_line(doc):
    transient, shift = windows(doc)
    has_late = any(k.startswith("late_") for c in doc["controllers"] for k in c["statistics"])
    if not shift or not has_late:
        return "Window robustness: this table has no late-window metrics (written before the check)."
    checked, failures = window_robustness(doc)
    head = (f"Window robustness (`tests/results/window_test.py`): moving the tracking window's start "
            f"from {transient:g} s to {transient + shift:g} s")
    if not failures:
        return (f"{head} moves each of the {checked} tracking means by less than its 95 % CI "
                f"half-width or {100 * ROBUST_RELATIVE:g} %.")
    shown = "; ".join(f"`{f['controller']}` {metric_name(f['metric'])} {fmt(f['mean'])} → "
                      f"{fmt(f['late'])}" for f in failures[:5])
    more = f" (and {len(failures) - 5} more)" if len(failures) > 5 else ""
    return (f"{head} moves {len(failures)} of the {checked} tracking means by more than their "
            f"95 % CI half-width and {100 * ROBUST_RELATIVE:g} %: {shown}{more}.")


def study_section(doc, path, readme_dir, reference, level="####"):
    study = doc["study"]
    trials = study["trials"]
    prov = doc["provenance"]
    lines = [f"{level} {study['name']}", ""]
    if study.get("description"):
        lines += [study["description"], ""]
    commit = f"`{prov['commit'][:10]}`" + (" (tree modified)" if prov.get("tree_dirty") else "")
    what = ("mean ± 95 % confidence half-width (Student's t) over the trials that did not fail"
            if trials > 1 else "one trial: the values themselves")
    first = study.get("first_trial")
    span = f" ({first}–{first + trials - 1})" if first else ""
    lines += [f"{trials} trial{'s' if trials > 1 else ''}{span}, seed {study['seed']}, "
              f"{study['duration_s']:g} s at {study['control_rate_hz']:g} Hz; {what}. "
              f"Table: [`{rel(path, readme_dir)}`]({rel(path, readme_dir)}), commit {commit}.", ""]
    windows_line = window_text(doc)
    columns = tracking_columns(doc)
    lines += [f"Tracking phase ({windows_line}):", ""]
    lines.append("| controller | " + " | ".join(h for _, h in columns) + " | failed |")
    lines.append("|---|" + "---:|" * len(columns) + "---:|")
    for entry in doc["controllers"]:
        cells = [stat_cell(entry, m) for m, _ in columns]
        lines.append(f"| {controller_cell(entry)} | " + " | ".join(cells)
                     + f" | {entry['failed']}/{entry['trials']} |")
    lines += ["", f"Transient phase ({windows_line}):", ""]
    lines.append("| controller | " + " | ".join(h for _, h, _ in TRANSIENT) + " |")
    lines.append("|---|" + "---:|" * len(TRANSIENT))
    for entry in doc["controllers"]:
        sliding = is_sliding(entry)
        cells = [NOT_APPLICABLE if only_sliding and not sliding else stat_cell(entry, m)
                 for m, _, only_sliding in TRANSIENT]
        lines.append(f"| {controller_cell(entry)} | " + " | ".join(cells) + " |")
    lines += ["", "¹ Summed over the 6 + n DOFs: N/s (N²) for the forces, N m/s (N² m²) for the moments "
              "and joint torques. ² Sliding-mode laws only (— for the others): the reaching time is "
              "the last DOF's first entry of |s_i| into the law's quasi-sliding band; the sliding "
              "fraction the smallest share, over the DOFs, of the tracking phase with |s_i| in its "
              "band. – : not computed. docs/metrics.md gives every formula.", "",
              robustness_line(doc), ""]
    if trials > 1:
        lines += paired_section(doc, reference, columns)
    reasons = {}
    for entry in doc["controllers"]:
        for failure in entry["failures"]:
            reasons.setdefault(entry["label"], []).append(failure)
    if reasons:
        lines.append("Failed trials:")
        lines.append("")
        for label in [e["label"] for e in doc["controllers"] if e["label"] in reasons]:
            shown = reasons[label][:3]
            text = "; ".join(f"trial {f['trial']} at {fmt(f['time_s'])} s: {f['reason']}" for f in shown)
            more = f" (and {len(reasons[label]) - 3} more)" if len(reasons[label]) > 3 else ""
            lines.append(f"- `{label}`: {text}{more}")
        lines.append("")
    return lines


def paired_section(doc, reference, columns):
    """Paired differences of the reference (--reference if the table has it, else its first
    controller) against every other controller, per tracking metric."""
    labels = [c["label"] for c in doc["controllers"]]
    if reference not in labels:
        reference = labels[0]
    table = {}
    for p in doc["paired_differences"]:
        if reference not in (p["a"], p["b"]):
            continue
        sign = 1.0 if p["a"] == reference else -1.0
        rival = p["b"] if p["a"] == reference else p["a"]
        mean = p["mean_difference"]
        half = None if p["ci_low"] is None or p["ci_high"] is None else (p["ci_high"] - p["ci_low"]) / 2
        frac = p["fraction_a_less"]
        if frac is not None and sign < 0:
            frac = 1.0 - frac
        table[(rival, p["metric"])] = (None if mean is None else sign * mean, half, frac)
    metrics = [(m, h) for m, h in columns if any(k[1] == m for k in table)]
    if not table:
        return []
    lines = [f"Paired differences `{reference}` − rival on the same trials (common random numbers), "
             f"tracking phase: mean ± 95 % CI half-width, and in brackets the share of trials where "
             f"`{reference}` is lower (better).", ""]
    lines.append("| rival | " + " | ".join(h.replace("¹", "") for _, h in metrics) + " |")
    lines.append("|---|" + "---:|" * len(metrics))
    for rival in labels:
        if rival == reference or not any(k[0] == rival for k in table):
            continue
        cells = []
        for metric, _ in metrics:
            if (rival, metric) in table:
                mean, half, frac = table[(rival, metric)]
                cells.append(f"{fmt_pm(mean, half)} ({percent(frac)})")
            else:
                cells.append("–")
        lines.append(f"| `{rival}` | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def mean_of(doc, label, metric):
    entry = entry_of(doc, label)
    s = entry["statistics"].get(metric) if entry else None
    return None if not s or s.get("mean") is None else s["mean"]


def thruster_table(doc):
    """The thruster metrics of a thruster-level table, one row per controller."""
    columns = [(m, h) for m, h in THRUSTER
               if any(mean_of(doc, c["label"], m) is not None for c in doc["controllers"])]
    if not columns:
        return []
    lines = ["Thruster metrics, tracking phase (what the thrusters make of the demand; TV(τ)/s "
             "above is the controller's demand):", "",
             "| controller | " + " | ".join(h for _, h in columns) + " |",
             "|---|" + "---:|" * len(columns)]
    for entry in doc["controllers"]:
        lines.append(f"| {controller_cell(entry)} | "
                     + " | ".join(stat_cell(entry, m) for m, _ in columns) + " |")
    return lines + ["", THRUSTER_NOTE, ""]


def twin_of(name, tables):
    """The generalised-force study a thruster study <s>_thrusters repeats: <s>, if published."""
    if not name.endswith(TWIN_SUFFIX):
        return None
    twin = name[: -len(TWIN_SUFFIX)]
    return twin if twin in tables and not thruster_level(tables[twin]) else None


def relative(a, b):
    """b / a - 1, None without both or with a = 0."""
    return None if a is None or b is None or a == 0 else b / a - 1.0


def pct_text(x):
    """|x| in per cent to 2 significant digits: 0.1234 -> "12 %", 0.000999 -> "0.10 %"."""
    return f"{fmt(float(f'{100.0 * abs(x):.2g}'), 2)} %"


def change_text(x):
    return "0 %" if x == 0 else f"{'+' if x > 0 else '−'}{pct_text(x)}"


def arrow_cell(a, b):
    """"a → b (±x %)" of the two levels' means."""
    if a is None and b is None:
        return "–"
    change = relative(a, b)
    tail = "" if change is None else f" ({change_text(change)})"
    return f"{fmt(a)} → {fmt(b)}{tail}"


def group_text(items, verb, total):
    """"rose for `a` (12 %)" or "rose for 3 of the 7 controllers, by 2 % (`b`) to 12 % (`a`)"
    of [(label, relative change)], by magnitude."""
    items = sorted(items, key=lambda x: (abs(x[1]), x[0]))
    if len(items) == 1:
        return f"{verb} for `{items[0][0]}` ({pct_text(items[0][1])})"
    count = f"all {total}" if len(items) == total else f"{len(items)} of the {total}"
    return (f"{verb} for {count} controllers, by {pct_text(items[0][1])} (`{items[0][0]}`) to "
            f"{pct_text(items[-1][1])} (`{items[-1][0]}`)")


def moved_text(changes):
    """"rose for ... and fell for ... and stayed within 0.5 % for ..." of [(label, relative
    change)], UNCHANGED deciding which."""
    rose = [(l, c) for l, c in changes if c >= UNCHANGED]
    fell = [(l, c) for l, c in changes if c <= -UNCHANGED]
    same = [l for l, c in changes if abs(c) < UNCHANGED]
    groups = ([group_text(rose, "rose", len(changes))] if rose else []) + \
        ([group_text(fell, "fell", len(changes))] if fell else []) + \
        ([f"stayed within {100 * UNCHANGED:g} % for " + and_join(f"`{l}`" for l in same)]
         if same else [])
    return and_join(groups)


def times_text(a, b, verb, same):
    """"vary 2.6 times less" / "vary 1.4 times more" (verb "vary"), or `same` within
    UNCHANGED, for a against b; None without both, or with either 0."""
    if not a or not b:
        return None
    r = a / b
    if abs(r - 1.0) < UNCHANGED:
        return same
    times = lambda x: fmt(float(f"{x:.2g}"), 2)  # noqa: E731
    return f"{verb} {times(1.0 / r)} times less" if r < 1 else f"{verb} {times(r)} times more"


def twin_sentence(twin, thr, gen_doc, thr_doc):
    """One sentence, from the two tables: how the RMS position error moved from the
    generalised-force study to the thruster study per controller, and how THRUST_PAIR's thrust
    variation and reversals compare."""
    labels = [c["label"] for c in thr_doc["controllers"] if entry_of(gen_doc, c["label"])]
    changes = [(l, relative(mean_of(gen_doc, l, "rms_position_error_m"),
                            mean_of(thr_doc, l, "rms_position_error_m"))) for l in labels]
    changes = [(l, c) for l, c in changes if c is not None]
    parts = []
    if changes:
        parts.append(f"From {twin} (generalised forces) to {thr} (thrusters), the RMS position "
                     "error " + moved_text(changes))
    a, b = THRUST_PAIR
    tv = [mean_of(thr_doc, l, "thrust_tv_N_per_s") for l in THRUST_PAIR]
    rev = [mean_of(thr_doc, l, "thrust_reversals_per_s") for l in THRUST_PAIR]
    tv_text = times_text(*tv, "vary", "vary as much")
    rev_text = times_text(*rev, "reverse", "reverse as")
    if tv_text:
        every = [v for c in thr_doc["controllers"]
                 if (v := mean_of(thr_doc, c["label"], "thrust_tv_N_per_s")) is not None]
        rank = [1 + sum(v < x for v in every) for x in tv]  # ties share the better rank
        clause = (f"`{a}`'s thrusts {tv_text} than `{b}`'s (thrust TV {fmt(tv[0])} against "
                  f"{fmt(tv[1])} N/s, {ordinal(rank[0])} and {ordinal(rank[1])} lowest of the "
                  f"{len(every)} controllers)")
        if rev_text:
            clause += (f" and {rev_text} often ({fmt(rev[0])} against {fmt(rev[1])} reversals "
                       "per s)")
        parts.append(clause)
    if not parts:
        return None
    text = "; ".join(parts) + "."
    return text[0].upper() + text[1:]


def dry_arm_section(wet, dry, wet_doc, dry_doc):
    """Per controller of both tables: the means of the tracking phase with the arm dry (strips
    and Froude-Krylov off) -> in water, and one sentence per metric on what moved."""
    labels = [c["label"] for c in wet_doc["controllers"] if entry_of(dry_doc, c["label"])]
    if not labels:
        return []
    lines = [f"#### What the arm in water moved in {wet}", "",
             f"The same trials and gains with the arm's strip model and the Froude–Krylov force "
             f"off ({dry}) → on ({wet}), means of the tracking phase and the relative change:", "",
             "| controller | " + " | ".join(h for _, h in DRY_BOTH) + " |",
             "|---|" + "---:|" * len(DRY_BOTH)]
    for label in labels:
        cells = [arrow_cell(mean_of(dry_doc, label, m), mean_of(wet_doc, label, m))
                 for m, _ in DRY_BOTH]
        lines.append(f"| {controller_cell(entry_of(wet_doc, label))} | " + " | ".join(cells) + " |")
    lines.append("")
    sentences = []
    for metric, heading in DRY_BOTH:
        changes = [(l, relative(mean_of(dry_doc, l, metric), mean_of(wet_doc, l, metric)))
                   for l in labels]
        changes = [(l, c) for l, c in changes if c is not None]
        if not changes:
            continue
        name = heading.split(" [")[0]
        lead = name if name[:2].isupper() else name[0].lower() + name[1:]  # "RMS", not "rMS"
        sentences.append(f"The {lead} " + moved_text(changes) + ".")
    return lines + [" ".join(sentences), "", DRY_WHY, ""]


def ordinal(k):
    return {1: "1st", 2: "2nd", 3: "3rd"}.get(k, f"{k}th")


def twin_section(twin, thr, gen_doc, thr_doc):
    """Per controller of both tables: the means at the generalised level → the thruster level,
    then the thruster metrics; and the sentence of twin_sentence."""
    labels = [c["label"] for c in thr_doc["controllers"] if entry_of(gen_doc, c["label"])]
    if not labels:
        return []
    lines = [f"#### {twin} against {thr}", "",
             f"The same case at both levels, means of the tracking phase: {twin} (the "
             f"controller's τ applied as it is) → {thr} (τ allocated to the thrusters), and the "
             "relative change; then the thrusters alone.", "",
             "| controller | " + " | ".join(f"{h}, forces → thrusters" for _, h in TWIN_BOTH)
             + " | " + " | ".join(h for _, h in TWIN_THRUSTERS) + " |",
             "|---|" + "---:|" * (len(TWIN_BOTH) + len(TWIN_THRUSTERS))]
    for label in labels:
        cells = [arrow_cell(mean_of(gen_doc, label, m), mean_of(thr_doc, label, m))
                 for m, _ in TWIN_BOTH]
        cells += [stat_cell(entry_of(thr_doc, label), m) for m, _ in TWIN_THRUSTERS]
        lines.append(f"| {controller_cell(entry_of(thr_doc, label))} | " + " | ".join(cells) + " |")
    lines.append("")
    sentence = twin_sentence(twin, thr, gen_doc, thr_doc)
    if sentence:
        lines += [sentence, ""]
    return lines


def thruster_group(members, results, tables, readme_dir, reference):
    """The thruster-level studies: each study's section and thruster metrics, and after a
    study <s>_thrusters its comparison with its generalised-force twin <s>."""
    lines = ["### At the thruster level", "",
             "The controller's demand τ is allocated to the model's thrusters and joint actuators, "
             "with their limits and lag (docs/actuation.md). TV(τ)/s and the high-frequency "
             "fraction measure the demand; the thruster metrics what the thrusters make of it.", ""]
    for name in members:
        path, doc = results[name]
        lines += study_section(doc, os.path.abspath(path), readme_dir, reference)
        lines += thruster_table(doc)
        twin = twin_of(name, tables)
        if twin is not None:
            lines += twin_section(twin, name, tables[twin], doc)
        elif name.endswith(TWIN_SUFFIX):
            note(f"{name}: no table of {name[: -len(TWIN_SUFFIX)]} at the generalised level; "
                 "no comparison")
    return lines


def chattering_section(trace_path, readme_dir, transient, controller, study):
    """Switching amplitude against steady input per DOF, from a trace."""
    trace = read_trace(trace_path)
    t = trace["t_s"]
    first = next((k for k, tk in enumerate(t) if tk >= transient), len(t))
    lines = [f"### Chattering of `{controller}` on {study}", "",
             f"From the trace `{rel(trace_path, readme_dir)}` (written by `scripts/run_studies.sh`, "
             "not committed: 5 MB), "
             f"samples with t ≥ {transient:g} s (after the transient): the switching amplitude "
             "A = median over k of |τ_k+1 − τ_k|, the typical jump of the held input from one "
             "sample to the next (peak to peak when it switches every sample); the steady input "
             "U = median over k of |τ_k|; and their ratio A/U. A smooth input has A/U far below "
             "1 %; A/U = 200 % is an input flipping between +U and −U every sample.", "",
             "| DOF | A, switching amplitude | U, steady input | A/U |", "|---|---:|---:|---:|"]
    for column, name, unit in TAU:
        u = trace.get(column)
        if u is None:
            continue
        window = u[first:]
        if len(window) < 2:
            continue
        jumps = [abs(b - a) for a, b in zip(window, window[1:])]
        amplitude = statistics.median(jumps)
        steady = statistics.median(abs(x) for x in window)
        ratio = "–" if steady == 0 else f"{fmt(100.0 * amplitude / steady)} %"
        lines.append(f"| {name} | {fmt(amplitude)} {unit} | {fmt(steady)} {unit} | {ratio} |")
    lines.append("")
    return lines


def span_text(span):
    return f"{span[0]}–{span[1] - 1}" if isinstance(span, list) and len(span) == 2 else "?"


def tunings_in_order(tunes):
    """[(path, tune table, tuning)] of every tuning, in TUNE_ORDER, then by name."""
    out = [(path, doc, t) for path, doc in tunes for t in doc.get("controllers", [])]
    rank = lambda n: (TUNE_ORDER.index(n) if n in TUNE_ORDER else len(TUNE_ORDER), n)  # noqa: E731
    return sorted(out, key=lambda x: (rank(x[2].get("controller", "?")), x[0]))


def held_out_cell(part):
    """The held-out cost change, tuned − default, with its interval and a word on it."""
    if not isinstance(part, dict) or not isinstance(part.get("cost"), dict):
        return "–", "–"
    cost = part["cost"]
    means = (f"{fmt(cost.get('default', {}).get('mean'))} → "
             f"{fmt(cost.get('tuned', {}).get('mean'))}")
    paired = cost.get("tuned_minus_default", {})
    mean, lo, hi = paired.get("mean_difference"), paired.get("ci_low"), paired.get("ci_high")
    if mean is None:
        return means, "–"
    change = cost.get("relative_change")
    change = "" if change is None else f"{100.0 * change:+.1f} %, "
    if lo is None or hi is None:
        return means, f"{fmt(mean)} ({change}no interval)"
    word = "better" if hi < 0 else "worse" if lo > 0 else "not distinguishable"
    return means, f"{fmt_ci({'mean': mean, 'lo': lo, 'hi': hi, 'n': 2})} ({change}{word})"


def tune_section(tunes, readme_dir):
    """One row per tuned controller: its tuned variables, the trials, the evaluations and the
    held-out cost change with its 95 % interval."""
    rows = tunings_in_order(tunes)
    tuned = {t.get("controller") for _, _, t in rows}
    lines = ["### Tuning: default against tuned", "",
             "`uvmsbench tune` (docs/tuning.md) minimises J = Σ w_i m_i / m_i,ref over the training "
             "trials with the same tuner, budget and cost for every controller; the held-out trials "
             "were never seen by the search. compare_tuned (above) sets the tuned controllers "
             "against each other on other held-out trials.", "",
             "| controller | tuned variables, default → tuned | trials: training / held out | "
             "evaluations (best) | held-out J, default → tuned | tuned − default [95 % CI] | "
             "failed, default / tuned |",
             "|---|---|---|---|---:|---:|---:|"]
    for path, doc, tuning in rows:
        name = tuning.get("controller", "?")
        best = tuning.get("best", {})
        evaluations = tuning.get("evaluations", [])
        default = evaluations[0].get("variables", {}) if evaluations else {}
        variables = "; ".join(f"{k} {fmt(default.get(k), 4)} → {fmt(v, 4)}"
                              for k, v in sorted(best.get("variables", {}).items()))
        if not best.get("improved", True):
            variables += " (no improvement: the default)"
        if best.get("feasible") is False:
            variables += " (infeasible: no evaluated point met every constraint)"
        settings = doc.get("settings", {})
        part = tuning.get("comparison", {}).get("validation")
        means, change = held_out_cell(part)
        failed = part.get("failed_trials", {}) if isinstance(part, dict) else {}
        link = f"[`{name}`]({rel(os.path.abspath(path), readme_dir)})"
        lines.append(f"| {link} | {variables or '–'} | {span_text(settings.get('training_trials'))} / "
                     f"{span_text(settings.get('validation_trials'))} | {len(evaluations)} "
                     f"({best.get('evaluation', '?')}, {best.get('phase', '?')}) | {means} | {change} | "
                     f"{failed.get('default', '–')} / {failed.get('tuned', '–')} |")
    missing = [c for c in TUNE_ORDER if c not in tuned]
    lines.append("")
    if missing:
        lines += ["No tune table yet for " + and_join(f"`{c}`" for c in missing) + ".", ""]
    return lines


def figures_section(folder, studies, readme_dir):
    if not os.path.isdir(folder):
        return []
    present = sorted(n for n in os.listdir(folder) if n.endswith(".png"))
    listed, lines = set(), []
    for study in studies:
        for suffix, caption in FIGURES:
            name = f"{study}_{suffix}.png"
            if name in present:
                listed.add(name)
                lines.append(f"**{study}: {caption}**")
                lines += ["", f"![{study}: {caption}]({rel(os.path.join(folder, name), readme_dir)})", ""]
    if "tune_pareto.png" in present:
        listed.add("tune_pareto.png")
        lines.append("**Tuning: Pareto fronts of tracking error against chattering**")
        lines += ["", f"![Pareto fronts]({rel(os.path.join(folder, 'tune_pareto.png'), readme_dir)})", ""]
    for name in present:
        if name not in listed:
            lines.append(f"- [{name}]({rel(os.path.join(folder, name), readme_dir)})")
    if lines and lines[-1].startswith("- "):
        lines.append("")
    return (["### Figures", "", "Made by `/usr/bin/python3 scripts/plot_results.py` from the tables "
             "and traces.", ""] + lines) if lines else []


def note(message):
    print(f"update_readme: {message}", file=sys.stderr)


def build_section(args):
    """The text between the markers: the section's lines, after and before a line break."""
    readme_dir = os.path.dirname(os.path.abspath(args.readme))
    results, tunes = load_tables(args.results, note)
    names = study_order(list(results))
    tables = {name: doc for name, (_, doc) in results.items()}
    absent = [f"{n}.json" for n in STUDY_ORDER if n not in results] + \
        [f"tune_{c}.json" for c in TUNE_ORDER
         if not any(t.get("controller") == c for _, d in tunes for t in d.get("controllers", []))]
    for name in absent:
        note(f"{os.path.join(args.results, name)} absent: its part of the section is skipped")
    lines = ["",
             f"_Written by `{COMMAND}` from `{rel(args.results, readme_dir)}/*.json`"
             + (f" and the traces in `{rel(args.traces, readme_dir)}/`" if os.path.isdir(args.traces) else "")
             + "; `scripts/run_studies.sh` regenerates everything. Do not edit by hand: the next "
             "run overwrites it._", ""]
    if not results and not tunes:
        lines += ["No result tables yet: run `scripts/run_studies.sh`.", ""]
    if absent:
        lines += ["Not in `results/` yet: " + ", ".join(f"`{n}`" for n in absent) + ".", ""]
    if results:
        lines += claims_section(tables)
    # The headline first: every law tuned on equal terms, under the disturbance.
    groups = [
        ("### Under disturbance: current, waves and model mismatch",
         "First the tuned controllers against each other (compare_tuned, paired differences "
         "against `smc_eal_tuned`), then the default and designed gains (compare_current, and "
         "what the arm in water moved there), then the same with measurement noise "
         "(compare_current_noise), then station keeping under waves (station_keeping_waves).",
         [n for n in names if disturbed(tables[n]) and not thruster_level(tables[n])]),
        ("### Without disturbance", "The paper's case: no current, no mismatch, no noise.",
         [n for n in names if not disturbed(tables[n]) and not thruster_level(tables[n])]),
    ]
    for heading, intro, members in groups:
        members = [n for n in members
                   if not (n.endswith(DRY_SUFFIX) and n[: -len(DRY_SUFFIX)] in tables)]
        if not members:
            continue
        lines += [heading, "", intro, ""]
        for name in members:
            path, doc = results[name]
            lines += study_section(doc, os.path.abspath(path), readme_dir, args.reference)
            if name + DRY_SUFFIX in tables:
                lines += dry_arm_section(name, name + DRY_SUFFIX, doc, tables[name + DRY_SUFFIX])
    thrusters = [n for n in names if thruster_level(tables[n])]
    if thrusters:
        lines += thruster_group(thrusters, results, tables, readme_dir, args.reference)
    # The reference controller's chattering on the paper's case, from its trace.
    chatter_study = "paper_helix"
    trace = os.path.join(args.traces, f"{chatter_study}_{args.reference}.csv")
    if os.path.isfile(trace):
        transient = windows(tables[chatter_study])[0] if chatter_study in tables else 5.0
        lines += chattering_section(os.path.abspath(trace), readme_dir, transient, args.reference,
                                    chatter_study)
    if tunes:
        lines += tune_section(tunes, readme_dir)
    published = [p for p, _ in (results[n] for n in names)] + [p for p, _ in tunes]
    if published:
        lines += ["### Published files", ""]
        for p in published:
            lines.append(f"- [`{rel(os.path.abspath(p), readme_dir)}`]({rel(os.path.abspath(p), readme_dir)})")
        lines += ["", "`/usr/bin/python3 scripts/validate_results.py results` checks them against "
                  "`results/result.schema.json` and `results/tune.schema.json` (docs/results.md).", ""]
    lines += figures_section(args.figures, names, readme_dir)
    return "\n" + "\n".join(lines) + "\n"  # between the markers, each on its own line


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--readme", default="README.md")
    parser.add_argument("--results", default="results")
    parser.add_argument("--traces", default=os.path.join("results", "traces"))
    parser.add_argument("--figures", default=os.path.join("results", "figures"))
    parser.add_argument("--reference", default="smc_eal",
                        help="controller of the paired-difference and chattering tables")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if the README is not up to date")
    args = parser.parse_args(argv)
    try:
        with open(args.readme, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        text = ""
    try:
        updated = splice_markers(text, MARKERS, build_section(args), heading="## Results")
    except MarkerError as e:
        print(f"update_readme: {args.readme}: README has {e}", file=sys.stderr)
        return 2
    except ValueError as e:
        print(f"update_readme: {args.readme}: {e}", file=sys.stderr)
        return 2
    if args.check:
        if updated != text:
            print(f"update_readme: {args.readme} is not up to date; run {COMMAND}", file=sys.stderr)
            return 1
        return 0
    if updated != text:
        write_atomic(args.readme, updated)
        print(f"update_readme: wrote {args.readme}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
