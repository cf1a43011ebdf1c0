"""The README's "The paper's claims, tested": the rules as data (CLAIMS) and the verdict of
each, computed from the tables."""

from .formatting import and_join, fmt, fmt_ci
from .inputs import STUDY_ORDER, entry_of, estimate, metric_name, paired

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
ABSENT = "absent"
WORD = {True: "holds", False: "does not hold", None: "undecided", ABSENT: "not tested"}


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


def claims_section(tables, details_link=None):
    """README's part: the verdict of every claim, one row each; `details_link` names the page
    that holds the detail (the per-rival table of claim (e))."""
    lines = ["### The paper's claims, tested", "",
             "Computed by `scripts/update_readme.py` from the tables, by the rules in its `CLAIMS` "
             "list: a rule holds when the whole 95 % confidence interval lies on the good side of "
             "its threshold, does not hold when the whole interval lies on the other side, and is "
             "undecided when the interval straddles it (one trial: the value itself). A claim "
             "tested in several cases \"holds only\" in those where it holds.", "",
             "| claim | study, metric | measured, mean [95 % CI] | rule | verdict |",
             "|---|---|---|---|---|"]
    claims = evaluate_claims(tables)
    for c in claims:
        lines.append(f"| ({c['id']}) {c['claim']} | {c['where']} | {'<br>'.join(c['measured'])} | "
                     f"{c['rule']} | **{c['verdict']}** |")
    lines.append("")
    if details_link and any(c["detail"] for c in claims):
        lines += [f"Each claim's detail: [{details_link}]({details_link}#the-claims-in-detail).", ""]
    return lines


def claims_details(tables):
    """The results page's part: the detail of the claims that have one."""
    details = [line for c in evaluate_claims(tables) for line in c["detail"]]
    if not details:
        return []
    return ["### The claims in detail", "",
            "The verdicts, with the rules, are in the README's \"The paper's claims, tested\".",
            ""] + details
