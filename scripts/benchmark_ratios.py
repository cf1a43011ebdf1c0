#!/usr/bin/python3
"""Ratios of our dynamics and controller steps to MuJoCo's, from the JSON of uvms_benchmarks.

    build/benchmarks/uvms_benchmarks --benchmark_format=json > bench.json
    scripts/benchmark_ratios.py bench.json          # or: ... | scripts/benchmark_ratios.py -

The ratios are those the interleaved benchmarks measured (benchmarks/peer_benchmark.cc, named
"Interleaved/<ours>-vs-<theirs>/<model>"): ours and MuJoCo's on the same inputs, alternating in
one process over several rounds; each one reports the median over the rounds of the ratio of the
two block times, its quartiles and extremes, and the target the issues set (issue 2: inverse
dynamics <= 1/4 of mj_inverse, the rigid forward dynamics <= 1/2 of mj_forward; issue 14: the
hydrodynamic forward dynamics <= 0.35 of mj_forward, every sliding-mode step <= 0.25 of
mj_inverse). Ratios of benchmarks timed separately are not formed: they move with the order the
suite runs them in (docs/performance.md). With --check the exit status is 1 when a target is
missed or no interleaved benchmark is found. With repetitions, the median aggregate is used.
With --readme docs/performance.md the table of the ratios and of every benchmark's time is
written into that page between <!-- benchmarks:begin --> and <!-- benchmarks:end --> (appended
under "## Performance" when the page has neither; exit status 2 and the page untouched when it
has one alone or the two in the wrong order). README shows only the headline ratios
(scripts/update_readme.py writes them).
"""

import argparse
import json
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from uvms_tools import MarkerError, write_between_markers  # noqa: E402

INTERLEAVED = "Interleaved/"
TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def preferred_runs(document):
    """Maps each benchmark's name to its JSON entry: the median aggregate when there is one, else
    the median of its iterations' entries by `cpu_time`."""
    iterations, medians = {}, {}
    for b in document.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = b
        else:
            iterations.setdefault(name, []).append(b)
    runs = {name: sorted(v, key=lambda b: b["cpu_time"])[len(v) // 2]
            for name, v in iterations.items()}
    runs.update(medians)
    return runs


def load_times(runs, field):
    """Each benchmark's time [ns] (`field`: cpu_time or real_time), the interleaved ones left out
    (their time is a whole measurement, not a call)."""
    return {name: b[field] * TO_NS[b.get("time_unit", "ns")] for name, b in runs.items()
            if not name.startswith(INTERLEAVED)}


# The parts Google Benchmark appends to a registered name: "/iterations:1/repeats:1" and the like.
RUN_SETTINGS = ("iterations:", "repeats:", "min_time:", "threads:", "real_time", "manual_time")


def load_ratios(runs):
    """(ours, theirs, model, counters) of each interleaved benchmark, in the JSON's order."""
    out = []
    for name, b in runs.items():
        if not name.startswith(INTERLEAVED) or "ratio" not in b:
            continue
        parts = [p for p in name[len(INTERLEAVED):].split("/") if not p.startswith(RUN_SETTINGS)]
        pair, model = "/".join(parts[:-1]), parts[-1]
        ours, _, theirs = pair.partition("-vs-")
        out.append((ours, theirs, model, b))
    return out


def verdict(counters):
    """'<= target met', '<= target MISSED' or '' (no target), and whether it was missed."""
    if "target" not in counters:
        return "", False
    met = counters["ratio"] <= counters["target"]
    return f"<= {counters['target']:g} {'met' if met else 'MISSED'}", not met


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", help="benchmark JSON file, or - for standard input")
    parser.add_argument("--time", choices=["cpu", "real"], default="cpu",
                        help="for the table of every benchmark: cpu_time (default; robust on a "
                        "shared machine) or real_time. The interleaved ratios are always the "
                        "thread's CPU time")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    parser.add_argument("--readme", help="write the tables into this Markdown page between markers "
                        "(docs/performance.md)")
    args = parser.parse_args()

    with (sys.stdin if args.json == "-" else open(args.json)) as f:
        document = json.load(f)
    runs = preferred_runs(document)
    ratios = load_ratios(runs)

    missed = 0
    if not ratios:
        print("no interleaved benchmark (Interleaved/...) in the JSON: built without MuJoCo, or "
              "filtered out")
        missed += 1
    print(f"{'ours':36s} {'MuJoCo':10s} {'model':16s} {'ours ns':>8s} {'MuJoCo ns':>9s}  "
          f"{'ratio':>6s}  {'q1':>6s} {'q3':>6s}  {'min':>6s} {'max':>6s}  target")
    for ours, theirs, model, c in ratios:
        text, was_missed = verdict(c)
        missed += was_missed
        print(f"{ours:36s} {theirs:10s} {model:16s} {c['ours_ns']:8.1f} {c['theirs_ns']:9.1f}  "
              f"{c['ratio']:6.3f}  {c['ratio_q1']:6.3f} {c['ratio_q3']:6.3f}  "
              f"{c['ratio_min']:6.3f} {c['ratio_max']:6.3f}  {text}")
    if args.readme:
        try:
            write_readme(args.readme, args.json, document, runs, ratios, args.time)
        except MarkerError as e:
            print(f"benchmark_ratios: {e}", file=sys.stderr)
            return 2
    return 1 if args.check and missed else 0


def format_ns(ns):
    if ns >= 1e6:
        return f"{ns / 1e6:.1f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} us"
    return f"{ns:.0f} ns"


def write_readme(readme, source, document, runs, ratios, field):
    """Replaces the page's benchmark section with tables made from the JSON (appends it under
    "## Performance" when the page has no markers)."""
    context = document.get("context", {})
    rounds = {int(c.get("rounds", 0)) for _, _, _, c in ratios}
    calls = {int(c.get("calls_per_block", 0)) for _, _, _, c in ratios}
    lines = ["",
             "Written by `scripts/benchmark_ratios.py --readme docs/performance.md` "
             f"from `{source}` "
             f"(Google Benchmark; {context.get('num_cpus', '?')} CPUs at "
             f"{context.get('mhz_per_cpu', '?')} MHz, load average "
             f"{', '.join(f'{x:.1f}' for x in context.get('load_avg', []))}). The ratios are "
             "interleaved (`benchmarks/peer_benchmark.cc`): ours and MuJoCo's on the same inputs, "
             f"alternating in one process over {', '.join(map(str, sorted(rounds)))} rounds of "
             f"{', '.join(map(str, sorted(calls)))} calls each, on the thread's CPU clock; the "
             "ratio is the median over the rounds, with its quartiles and extremes. Absolute times "
             "move with the machine's load and with what ran before (docs/performance.md); the "
             "interleaved ratios are what to compare.",
             "", "| ours | MuJoCo | model | ours per call | MuJoCo per call | ratio (median) "
             "| quartiles | min, max | target |", "|---|---|---|---|---|---|---|---|---|"]
    for ours, theirs, model, c in ratios:
        text, _ = verdict(c)
        lines.append(f"| {ours} | {theirs} | {model} | {format_ns(c['ours_ns'])} | "
                     f"{format_ns(c['theirs_ns'])} | {c['ratio']:.3f} | "
                     f"{c['ratio_q1']:.3f}, {c['ratio_q3']:.3f} | "
                     f"{c['ratio_min']:.3f}, {c['ratio_max']:.3f} | {text or '-'} |")
    times = load_times(runs, field + "_time")
    lines += ["", f"Every other benchmark, each timed on its own ({field} time, median):", "",
              "| benchmark | time per call | |", "|---|---|---|"]
    for name in sorted(times):
        extra = ", ".join(f"{k} = {runs[name][k]:.4g}" for k in ("rhs_evaluations", "trials_per_s")
                          if k in runs[name])
        lines.append(f"| {name} | {format_ns(times[name])} | {extra} |")
    lines.append("")
    write_between_markers(readme, "benchmarks", "\n" + "\n".join(lines) + "\n",
                          heading="## Performance")


if __name__ == "__main__":
    sys.exit(main())
