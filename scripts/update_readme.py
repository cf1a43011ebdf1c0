#!/usr/bin/python3
"""Writes the generated sections of README.md and docs/results.md from the result tables, tune
tables, traces and benchmarks.

    update_readme.py [--readme README.md] [--page docs/results.md] [--results results]
                     [--traces results/traces] [--figures results/figures]
                     [--benchmarks results/benchmarks/uvms_benchmarks.json]
                     [--reference smc_eal] [--check]

In each file it rewrites what lies between the markers

    <!-- results:begin -->
    <!-- results:end -->

and nothing else; a file without them gets them appended, under "## Results" (README) or
"## Published results" (the page). README's section is the front page's: the verdict of every
claim of the seed paper, computed from the tables by the rules of scripts/readme/claims.py, the
tuned-against-tuned tracking table and the ratios to MuJoCo. The page's (docs/results.md shows
it) holds the rest: the claims' detail; each result table, the studies under disturbance first
(compare_tuned, compare_current, compare_current_noise), then those without, each with its
tracking- and transient-phase tables, the window-robustness check and the paired differences
against the reference controller; the studies at the thruster level apart; the switching
amplitude of the reference controller on paper_helix, from its trace; one row per tuned
controller; the published files; the figures that exist. A table that is absent is skipped with
a note on stderr. The code is the package scripts/readme/ beside this file.

Deterministic: the same inputs give the same bytes (no dates, sorted inputs, fixed number
formatting). --check writes nothing and exits 1 if either file is not up to date. Standard
library only.
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readme.splicing import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
