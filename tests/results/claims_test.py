#!/usr/bin/python3
"""The README's "The paper's claims, tested": each rule of scripts/update_readme.py CLAIMS gives
the verdict its 95 % intervals imply, on fixture tables built to hold, fail or straddle.

    /usr/bin/python3 -m pytest tests/results/claims_test.py
"""

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True
sys.path[:0] = [HERE, os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts")]
import fixtures  # noqa: E402
from readme import claims, inputs  # noqa: E402

SMC = {"c": [1.0] * 8, "eps": [0.05] * 8, "k": 20.0}
GOOD = {"rms_position_error_m": 5e-4, "rms_attitude_error_deg": 0.05, "sliding_fraction_min": 0.95,
        "hf_fraction_mean": 0.004}
POOR = {"rms_position_error_m": 3e-3, "rms_attitude_error_deg": 4.0, "sliding_fraction_min": 0.3,
        "hf_fraction_mean": 0.6}


def jitter(value, trials, spread=0.01):
    """`trials` values around `value`, +- spread relative, so the table has an interval."""
    return [value * (1.0 + spread * ((t % 3) - 1)) for t in range(trials)]


def table(name, controllers, values, trials=1, disturbed=False):
    """A fixture table; values {label: {metric: value}} spread over the trials when trials > 1."""
    spread = {label: {m: jitter(v, trials) if trials > 1 and not isinstance(v, list) else v
                      for m, v in metrics.items()} for label, metrics in values.items()}
    return fixtures.result_table(name, trials=trials, fail=None, controllers=controllers,
                                 values=spread, disturbed=disturbed)


def helix(eal=GOOD, **extra):
    controllers = [("smc_eal", SMC), ("smc_cr_same_eps", "smc_cr", SMC), ("ctc", {})]
    values = {"smc_eal": dict(eal), "ctc": {"hf_fraction_mean": 0.001}}
    for label, metrics in extra.items():
        values.setdefault(label, {}).update(metrics)
    return table("paper_helix", controllers, values)


def current(eal=POOR, designed=GOOD, ctc_hf=0.01, trials=6):
    controllers = [("smc_eal", SMC), ("smc_eal_designed", "smc_eal", SMC), ("ctc", {})]
    return table("compare_current", controllers, {"smc_eal": dict(eal), "smc_eal_designed": dict(designed),
                                                  "ctc": {"hf_fraction_mean": ctc_hf}},
                 trials=trials, disturbed=True)


def verdicts(**tables):
    return {c["id"]: c["verdict"] for c in claims.evaluate_claims(tables)}


# --- (a) accurate tracking -----------------------------------------------------------------------

def test_accuracy_holds_only_without_disturbance_and_with_designed_gains():
    v = verdicts(paper_helix=helix(), compare_current=current())
    assert v["a"] == ("holds only without disturbance and with eps above the disturbance bound "
                      "(designed gains)")


def test_accuracy_holds_only_without_disturbance():
    v = verdicts(paper_helix=helix(), compare_current=current(designed=POOR))
    assert v["a"] == "holds only without disturbance"


def test_accuracy_holds_everywhere_and_fails_everywhere():
    assert verdicts(paper_helix=helix(), compare_current=current(eal=GOOD))["a"] == "holds"
    assert verdicts(paper_helix=helix(eal=POOR), compare_current=current(designed=POOR))["a"] == \
        "does not hold"


def test_accuracy_straddling_the_bound_is_undecided():
    near = dict(GOOD, rms_position_error_m=[0.8e-3, 1.2e-3, 0.9e-3, 1.1e-3, 1.0e-3, 1.0e-3])
    v = verdicts(compare_current=current(eal=near, designed=near))
    assert v["a"] == "undecided at 95 %; not tested without disturbance"


# --- (b) chattering ------------------------------------------------------------------------------

def test_chattering_against_the_smooth_law():
    v = verdicts(paper_helix=helix(), compare_current=current(designed=POOR))
    # paper_helix: 0.004 below the 1 % floor; compare_current: 0.6 above 2 x ctc's 0.01
    assert v["b"] == "holds only without disturbance"
    v = verdicts(paper_helix=helix(), compare_current=current(eal=GOOD, designed=GOOD))
    assert v["b"] == "holds"


def test_chattering_bound_is_twice_the_smooth_law_above_the_floor():
    # ctc 0.2: bound 0.4; smc_eal 0.3 holds although far above the 1 % floor
    doc = current(eal=dict(POOR, hf_fraction_mean=0.3), designed=dict(POOR, hf_fraction_mean=0.5),
                  ctc_hf=0.2)
    assert verdicts(compare_current=doc)["b"] == \
        "holds only under current and mismatch with the default gains; not tested without disturbance"


# --- (c) reaching time ---------------------------------------------------------------------------

@pytest.mark.parametrize("eal,cr,verdict", [(1.0, 2.0, "holds"), (2.0, 1.0, "does not hold"),
                                            (1.0, None, "holds"), (None, 1.0, "does not hold")])
def test_reaching_time_one_trial(eal, cr, verdict):
    doc = helix(smc_eal={"reaching_time_s": eal}, smc_cr_same_eps={"reaching_time_s": cr})
    assert verdicts(paper_helix_reaching=doc)["c"] == verdict


def test_reaching_time_absent_is_not_tested():
    doc = helix()
    for c in doc["controllers"]:
        c["statistics"].pop("reaching_time_s", None)
    assert verdicts(paper_helix_reaching=doc)["c"].startswith("not tested")


def test_reaching_time_many_trials_uses_the_paired_interval():
    controllers = [("smc_eal", SMC), ("smc_cr_same_eps", "smc_cr", SMC)]
    doc = table("paper_helix_reaching", controllers, {"smc_eal": {"reaching_time_s": [1.0, 1.1, 0.9, 1.0]},
                                             "smc_cr_same_eps": {"reaching_time_s": [1.2, 1.3, 1.1, 1.2]}},
                trials=4)
    assert verdicts(paper_helix_reaching=doc)["c"] == "holds"
    doc = table("paper_helix_reaching", controllers, {"smc_eal": {"reaching_time_s": [1.0, 1.5, 0.9, 1.0]},
                                             "smc_cr_same_eps": {"reaching_time_s": [1.2, 1.0, 1.1, 1.0]}},
                trials=4)
    assert verdicts(paper_helix_reaching=doc)["c"] == "undecided"


def test_student_t_quantiles():
    assert inputs.t_quantile(0.975, 1) == pytest.approx(12.7062, abs=1e-3)
    assert inputs.t_quantile(0.975, 4) == pytest.approx(2.7764, abs=1e-4)
    assert inputs.t_quantile(0.975, 199) == pytest.approx(1.9720, abs=1e-4)


# --- (d) robustness ------------------------------------------------------------------------------

def test_robustness_holds_only_with_designed_gains():
    v = verdicts(compare_current=current(designed=dict(GOOD, rms_attitude_error_deg=0.3)))
    assert v["d"] == ("holds only when eps is above the matched-disturbance bound (designed gains); "
                      "not tested with the designed gains and measurement noise")


def test_robustness_needs_sliding():
    v = verdicts(compare_current=current(designed=dict(GOOD, sliding_fraction_min=0.5)))
    assert v["d"].startswith("does not hold")


# --- (e) better than the alternatives ------------------------------------------------------------

def tuned(pid=(2e-3, 0.5), ctc=(3e-3, 0.6), trials=6):
    controllers = [("smc_eal_tuned", "smc_eal", SMC), ("pid_tuned", "pid", {}), ("ctc_tuned", "ctc", {})]
    values = {"smc_eal_tuned": {"rms_position_error_m": 1e-3, "rms_attitude_error_deg": 0.2}}
    for label, (p, a) in (("pid_tuned", pid), ("ctc_tuned", ctc)):
        values[label] = {"rms_position_error_m": p, "rms_attitude_error_deg": a}
    return table("compare_tuned", controllers, values, trials=trials, disturbed=True)


def test_best_holds_when_every_rival_is_worse():
    assert verdicts(compare_tuned=tuned())["e"] == "holds"


def test_best_does_not_hold_naming_the_best_rival():
    assert verdicts(compare_tuned=tuned(ctc=(0.9e-3, 0.5)))["e"] == \
        "does not hold: `ctc_tuned` is more accurate"
    # Both better on one metric: the best is the larger sum of relative differences (pid_tuned's
    # halved attitude error outweighs ctc_tuned's 10 % lower position error).
    assert verdicts(compare_tuned=tuned(pid=(2e-3, 0.1), ctc=(0.9e-3, 0.5)))["e"] == \
        "does not hold: `pid_tuned` is more accurate"


def test_best_not_distinguishable():
    doc = tuned(pid=(1e-3, 0.5))  # pid_tuned's position error equals smc_eal_tuned's
    assert verdicts(compare_tuned=doc)["e"] == "not distinguishable from `pid_tuned`"


def test_absent_tables_are_not_tested():
    v = verdicts()
    assert all(text.startswith("not tested") for text in v.values()), v


def test_section_prints_every_threshold():
    tables = {"paper_helix": helix(), "compare_current": current(), "compare_tuned": tuned()}
    text = "\n".join(claims.claims_section(tables, "docs/results.md"))
    for needle in ("### The paper's claims, tested", "< 0.001 m", "< 0.1 deg", "≥ 0.9", "< 0.5 deg",
                   "max(2 × `ctc`'s mean in the same study, 0.01)", "| (e) better accuracy",
                   "**holds**", "[docs/results.md](docs/results.md#the-claims-in-detail)"):
        assert needle in text, needle
    # The detail of claim (e), one row per rival, is on the results page.
    detail = "\n".join(claims.claims_details(tables))
    assert detail.startswith("### The claims in detail") and "| `pid_tuned` |" in detail
    assert "| `pid_tuned` |" not in text
