#!/usr/bin/python3
"""Writes README.md's results section from the result tables, tune tables and traces.

    update_readme.py [--readme README.md] [--results results] [--traces results/traces]
                     [--figures results/figures] [--reference smc_eal] [--check]

Rewrites what lies between the markers

    <!-- results:begin -->
    <!-- results:end -->

and nothing else; without markers it appends a "## Results" section holding them. The section
(docs/results.md shows it) has, for each result table (paper_helix first, then
compare_current, then the rest by name): per controller the mean +- 95 % CI half-width of RMS
position, attitude and joint error, chattering (TV of tau per second) and effort, and the failed
trials; for Monte Carlo tables the paired differences of the reference controller against each
rival; the switching amplitude against the steady input per DOF of the reference controller on
paper_helix, from its trace; default against tuned from every tune table; the published files;
the figures that exist.

Deterministic: the same inputs give the same README bytes (no dates, sorted inputs, fixed number
formatting). --check writes nothing and exits 1 if the README is not up to date. Standard
library only.
"""

import argparse
import csv
import math
import os
import statistics
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from validate_results import load_tables  # noqa: E402  (the shared table reader)

BEGIN = "<!-- results:begin -->"
END = "<!-- results:end -->"
STUDY_ORDER = ["paper_helix", "compare_current"]
COMMAND = "/usr/bin/python3 scripts/update_readme.py"

HEADLINE = [
    ("rms_position_error_m", "RMS position error [m]"),
    ("rms_attitude_error_deg", "RMS attitude error [deg]"),
    ("rms_joint_error_deg", "RMS joint error [deg]"),
    ("tv_tau_per_s", "chattering TV(τ)/s [N/s]¹"),
    ("effort_N2_s", "effort ∫‖τ‖²dt [N² s]¹"),
]
TAU = [("tau_Fx_N", "F_x", "N"), ("tau_Fy_N", "F_y", "N"), ("tau_Fz_N", "F_z", "N"),
       ("tau_Wx_Nm", "W_x", "N m"), ("tau_Wy_Nm", "W_y", "N m"), ("tau_Wz_Nm", "W_z", "N m"),
       ("tau_tau1_Nm", "τ_1", "N m"), ("tau_tau2_Nm", "τ_2", "N m")]
FIGURES = [  # (file suffix, caption); per study, in this order
    ("trajectory_3d", "desired and actual 3-D trajectory (the paper's Fig. 4)"),
    ("inputs_position", "position control inputs F_x, F_y, F_z (Fig. 5)"),
    ("inputs_attitude", "attitude control inputs W_x, W_y, W_z (Fig. 6)"),
    ("inputs_joints", "joint control inputs τ_1, τ_2 (Fig. 7)"),
    ("tracking_errors", "tracking error norms over time"),
    ("sliding_surface", "sliding variables |s(t)| of the sliding-mode controllers"),
    ("boxplots", "per-trial RMS errors, chattering and effort across controllers"),
    ("tracking_vs_chattering", "tracking against chattering, one point per controller, 95 % CI"),
]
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

def study_order(names):
    first = [n for n in STUDY_ORDER if n in names]
    return first + sorted(n for n in names if n not in STUDY_ORDER)


def read_trace(path):
    """{column: [float]} of a trace CSV."""
    with open(path, encoding="utf-8", newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        columns = [[] for _ in header]
        for row in reader:
            for i, value in enumerate(row):
                columns[i].append(float(value))
    return dict(zip(header, columns))


def rel(path, start):
    return os.path.relpath(path, start).replace(os.sep, "/")


# --- sections ----------------------------------------------------------------------------------

def controller_cell(entry):
    label, name = entry["label"], entry["name"]
    return f"`{label}`" if label == name else f"`{label}` ({name})"


def study_section(doc, path, readme_dir, reference):
    study = doc["study"]
    trials = study["trials"]
    prov = doc["provenance"]
    lines = [f"### {study['name']}", ""]
    if study.get("description"):
        lines += [study["description"], ""]
    commit = f"`{prov['commit'][:10]}`" + (" (tree modified)" if prov.get("tree_dirty") else "")
    what = ("mean ± 95 % confidence half-width (Student's t) over the trials that did not fail"
            if trials > 1 else "one trial: the values themselves")
    lines += [f"{trials} trial{'s' if trials > 1 else ''}, seed {study['seed']}, "
              f"{study['duration_s']:g} s at {study['control_rate_hz']:g} Hz, metrics after "
              f"t = {study['metrics']['transient_s']:g} s; {what}. "
              f"Table: [`{rel(path, readme_dir)}`]({rel(path, readme_dir)}), commit {commit}.", ""]
    lines.append("| controller | " + " | ".join(h for _, h in HEADLINE) + " | failed |")
    lines.append("|---|" + "---:|" * len(HEADLINE) + "---:|")
    for entry in doc["controllers"]:
        cells = []
        for metric, _ in HEADLINE:
            s = entry["statistics"].get(metric)
            cells.append(fmt_pm(s.get("mean"), half_width(s)) if s else "–")
        failed = f"{entry['failed']}/{entry['trials']}"
        lines.append(f"| {controller_cell(entry)} | " + " | ".join(cells) + f" | {failed} |")
    lines += ["", "¹ Summed over the 8 DOFs: N/s (N² s) for the forces, N m/s (N² m² s) for the "
              "moments and joint torques; docs/metrics.md gives every formula.", ""]
    if trials > 1:
        lines += paired_section(doc, reference)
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


def paired_section(doc, reference):
    labels = [c["label"] for c in doc["controllers"]]
    if reference not in labels:
        return []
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
    metrics = [(m, h) for m, h in HEADLINE if any(k[1] == m for k in table)]
    if not table:
        return []
    lines = [f"Paired differences `{reference}` − rival on the same trials (common random numbers): "
             f"mean ± 95 % CI half-width, and in brackets the share of trials where `{reference}` "
             "is lower (better).", ""]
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


def tune_section(path, doc, readme_dir):
    lines = []
    settings = doc.get("settings", {})
    training = settings.get("training_trials")
    validation = settings.get("validation_trials")
    for tuning in doc.get("controllers", []):
        name = tuning.get("controller", "?")
        best = tuning.get("best", {})
        lines += [f"#### `{name}`, from [`{rel(path, readme_dir)}`]({rel(path, readme_dir)})", ""]
        variables = best.get("variables", {})
        if variables:
            text = ", ".join(f"{k} = {fmt(v, 4)}" for k, v in sorted(variables.items()))
            default = {}
            evaluations = tuning.get("evaluations", [])
            if evaluations:
                default = evaluations[0].get("variables", {})
            dtext = ", ".join(f"{k} = {fmt(v, 4)}" for k, v in sorted(default.items()))
            lines.append(f"Tuned {text} (default {dtext}); {len(tuning.get('evaluations', []))} "
                         f"evaluations, best: evaluation {best.get('evaluation')} "
                         f"({best.get('phase', '?')}"
                         f"{'' if best.get('improved', True) else ', no improvement over the default'}).")
            lines.append("")
        comparison = tuning.get("comparison", {})
        rows = []
        for set_name, trials in (("training", training), ("validation (held out)", validation)):
            key = set_name.split()[0]
            part = comparison.get(key)
            if not isinstance(part, dict):
                continue
            span = part.get("trials", trials)
            span_text = f"{span[0]}–{span[1] - 1}" if isinstance(span, list) and len(span) == 2 else "?"
            cells = [f"{set_name}, trials {span_text}"]
            for metric in ("cost",) + tuple(m for m, _ in HEADLINE if m != "rms_joint_error_deg"):
                comp = part.get("cost") if metric == "cost" else part.get("metrics", {}).get(metric)
                cells.append(comparison_cell(comp))
            failed = part.get("failed_trials", {})
            cells.append(f"{failed.get('default', '–')} / {failed.get('tuned', '–')}")
            rows.append("| " + " | ".join(cells) + " |")
        verdict = (held_out_verdict(comparison.get("validation")) if best.get("improved", True) else
                   "No evaluation beat the default on the training trials: the tuned parameters "
                   "are the default's.")
        if verdict:
            lines += [verdict, ""]
        if rows:
            heads = ["cost J", "RMS position error [m]", "RMS attitude error [deg]",
                     "chattering TV(τ)/s [N/s]", "effort [N² s]"]
            lines.append("| trials | " + " | ".join(heads) + " | failed default / tuned |")
            lines.append("|---|" + "---:|" * (len(heads) + 1))
            lines += rows
            lines += ["", "Each cell: default → tuned means, then the paired difference tuned − "
                      "default ± 95 % CI half-width on the same trials.", ""]
    return lines


def held_out_verdict(part):
    """One sentence on the held-out cost: the paired difference, relative change and whether
    its 95 % interval excludes zero."""
    if not isinstance(part, dict) or not isinstance(part.get("cost"), dict):
        return ""
    cost = part["cost"]
    paired = cost.get("tuned_minus_default", {})
    mean, lo, hi = paired.get("mean_difference"), paired.get("ci_low"), paired.get("ci_high")
    if mean is None:
        return ""
    rel = cost.get("relative_change")
    rel_text = "" if rel is None else f" ({100.0 * rel:+.1f} % of the default's)"
    if lo is None or hi is None:
        return f"Held-out cost, tuned − default: {fmt(mean)}{rel_text}; too few trials for an interval."
    if hi < 0:
        word = "better than the default: the 95 % interval lies below zero"
    elif lo > 0:
        word = "worse than the default: the 95 % interval lies above zero"
    else:
        word = "not distinguishable from the default at 95 %: the interval contains zero"
    return (f"Held-out cost, tuned − default: {fmt_pm(mean, (hi - lo) / 2)}{rel_text}, "
            f"95 % CI [{fmt(lo)}, {fmt(hi)}]: the tuned parameters are {word}.")


def comparison_cell(comp):
    if not isinstance(comp, dict):
        return "–"
    d = comp.get("default", {}).get("mean")
    t = comp.get("tuned", {}).get("mean")
    paired = comp.get("tuned_minus_default", {})
    mean = paired.get("mean_difference")
    lo, hi = paired.get("ci_low"), paired.get("ci_high")
    half = None if lo is None or hi is None else (hi - lo) / 2
    return f"{fmt(d)} → {fmt(t)}, Δ {fmt_pm(mean, half)}"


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


def build_section(args):
    readme_dir = os.path.dirname(os.path.abspath(args.readme))
    results, tunes = load_tables(args.results,
                                 lambda m: print(f"update_readme: {m}", file=sys.stderr))
    names = study_order(list(results))
    lines = [BEGIN, "",
             f"_Written by `{COMMAND}` from `{rel(args.results, readme_dir)}/*.json`"
             + (f" and the traces in `{rel(args.traces, readme_dir)}/`" if os.path.isdir(args.traces) else "")
             + "; `scripts/run_studies.sh` regenerates everything. Do not edit by hand: the next "
             "run overwrites it._", ""]
    if not results and not tunes:
        lines += ["No result tables yet: run `scripts/run_studies.sh`.", ""]
    for name in names:
        path, doc = results[name]
        lines += study_section(doc, os.path.abspath(path), readme_dir, args.reference)
    # The reference controller's chattering on the paper's case, from its trace.
    chatter_study = "paper_helix"
    trace = os.path.join(args.traces, f"{chatter_study}_{args.reference}.csv")
    if os.path.isfile(trace):
        transient = 5.0
        if chatter_study in results:
            transient = float(results[chatter_study][1]["study"]["metrics"]["transient_s"])
        lines += chattering_section(os.path.abspath(trace), readme_dir, transient, args.reference,
                                    chatter_study)
    if tunes:
        lines += ["### Tuning: default against tuned", "",
                  "`uvmsbench tune` (docs/tuning.md) minimises J = Σ w_i m_i / m_i,ref over the "
                  "training trials; the held-out trials were never seen by the search.", ""]
        for path, doc in tunes:
            lines += tune_section(os.path.abspath(path), doc, readme_dir)
    published = [p for p, _ in (results[n] for n in names)] + [p for p, _ in tunes]
    if published:
        lines += ["### Published files", ""]
        for p in published:
            lines.append(f"- [`{rel(os.path.abspath(p), readme_dir)}`]({rel(os.path.abspath(p), readme_dir)})")
        lines += ["", "`/usr/bin/python3 scripts/validate_results.py results` checks them against "
                  "`results/result.schema.json` and `results/tune.schema.json` (docs/results.md).", ""]
    lines += figures_section(args.figures, names, readme_dir)
    lines.append(END)
    return "\n".join(lines)


def replace_section(text, section):
    begin, end = text.find(BEGIN), text.find(END)
    if begin >= 0 and end > begin:
        return text[:begin] + section + text[end + len(END):]
    if begin >= 0 or end >= 0:
        raise ValueError(f"README has only one of the markers {BEGIN} and {END}, or in the wrong order")
    return text.rstrip("\n") + "\n\n## Results\n\n" + section + "\n"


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
        updated = replace_section(text, build_section(args))
    except ValueError as e:
        print(f"update_readme: {args.readme}: {e}", file=sys.stderr)
        return 2
    if args.check:
        if updated != text:
            print(f"update_readme: {args.readme} is not up to date; run {COMMAND}", file=sys.stderr)
            return 1
        return 0
    if updated != text:
        tmp = args.readme + ".tmp"
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(updated)
        os.replace(tmp, args.readme)
        print(f"update_readme: wrote {args.readme}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
