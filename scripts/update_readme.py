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

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readme.splicing import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
