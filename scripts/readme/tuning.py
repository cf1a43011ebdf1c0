"""The chattering table of the reference controller (from its trace) and the table of the
tunings, default against tuned on held-out trials."""

import os
import statistics

from uvms_tools import TAU_COLUMNS, TAU_TEXT, TAU_UNITS, read_trace

from .formatting import and_join, fmt, fmt_ci
from .inputs import TUNE_ORDER, rel

# (trace column, name, unit): ("tau_Fx_N", "F_x", "N") ... ("tau_tau2_N_m", "τ_2", "N m")
TAU = list(zip(TAU_COLUMNS, TAU_TEXT, TAU_UNITS))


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
