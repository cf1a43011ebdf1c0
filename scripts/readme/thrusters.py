"""The studies at the thruster level (docs/actuation.md): each study's thruster metrics, and a
study <s>_thrusters beside its generalised-force twin <s>, with one sentence computed from
both."""

import os

from .formatting import fmt, ordinal
from .inputs import entry_of, mean_of, note, thruster_level
from .tables import (UNCHANGED, arrow_cell, controller_cell, moved_text, relative, stat_cell,
                     study_section)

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
