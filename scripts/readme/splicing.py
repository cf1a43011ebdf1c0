"""The generated section from all the parts, spliced between the markers; the command line."""

import argparse
import os
import sys

from uvms_tools import MarkerError, load_tables, splice_markers, write_atomic

from .claims import claims_section
from .figures import figures_section
from .inputs import STUDY_ORDER, TUNE_ORDER, disturbed, note, rel, study_order, thruster_level, windows
from .tables import DRY_SUFFIX, dry_arm_section, study_section
from .thrusters import thruster_group
from .tuning import chattering_section, tune_section

DESCRIPTION = ("Writes README.md's results section from the result tables, tune tables and "
               "traces.")
MARKERS = "results"  # the section lies between <!-- results:begin --> and <!-- results:end -->
COMMAND = "/usr/bin/python3 scripts/update_readme.py"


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
    parser = argparse.ArgumentParser(description=DESCRIPTION)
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
