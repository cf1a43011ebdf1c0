#!/usr/bin/python3
"""The designed smc_eal actually slides (issue 9, docs/controllers.md "Designed gains").

    /usr/bin/python3 -m pytest tests/results/sliding_test.py

In the published results/compare_current.json (current and model mismatch, no noise), every
trial of smc_eal_designed must keep |s_i| inside its quasi-sliding band Delta_i = 2 eps_i T /
(1 - k T) for at least 90 % of the tracking phase on every DOF: sliding_fraction_min >= 0.9 on
each trial row, not just on average. Its reaching time must be finite on every trial. The default
smc_eal, whose eps lies below the bound, must not slide, or the designed entry would prove nothing.
"""

import json
import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RESULTS = os.environ.get("UVMS_RESULTS", os.path.join(ROOT, "results"))
TABLE = os.path.join(RESULTS, "compare_current.json")


def rows(doc, label):
    return [r for r in doc["trials"] if r["controller"] == label]


def sliding_failures(doc, label, least=0.9):
    """Trial rows of `label` that failed, or whose sliding fraction or reaching time falls short."""
    out = []
    for r in rows(doc, label):
        m = r.get("metrics", {})
        fraction, reach = m.get("sliding_fraction_min"), m.get("reaching_time_s")
        if r.get("status") != "ok" or fraction is None or fraction < least or reach is None:
            out.append(f"{label} trial {r['trial']}: sliding_fraction_min {fraction}, "
                       f"reaching_time_s {reach}")
    return out


def table():
    if not os.path.exists(TABLE):
        pytest.fail(f"{TABLE} is missing: scripts/run_studies.sh writes it")
    with open(TABLE) as f:
        return json.load(f)


def test_designed_smc_eal_slides_on_every_trial():
    doc = table()
    assert len(rows(doc, "smc_eal_designed")) == doc["study"]["trials"]
    failures = sliding_failures(doc, "smc_eal_designed")
    assert not failures, "\n".join(failures[:10])


def test_default_smc_eal_does_not_slide():
    doc = table()
    assert len(sliding_failures(doc, "smc_eal")) == len(rows(doc, "smc_eal")) > 0


def test_checker_flags_a_short_fraction():
    def row(trial, fraction, reach):
        return {"controller": "a", "trial": trial, "status": "ok",
                "metrics": {"sliding_fraction_min": fraction, "reaching_time_s": reach}}
    doc = {"trials": [row(0, 0.95, 1.0), row(1, 0.89, 1.0), row(2, 1.0, None)]}
    assert [line.split(":")[0] for line in sliding_failures(doc, "a")] == ["a trial 1", "a trial 2"]
