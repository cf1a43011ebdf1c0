#!/usr/bin/python3
"""Ratios of our dynamics to MuJoCo's, from the JSON of uvms_benchmarks.

    build/benchmarks/uvms_benchmarks --benchmark_format=json > bench.json
    scripts/benchmark_ratios.py bench.json          # or: ... | scripts/benchmark_ratios.py -

Targets (issue 2): our inverse dynamics at most 1/4 of mj_inverse, our forward dynamics below
1/2 of mj_forward, hydrodynamics included. With --check the exit status is 1 when a target is
missed. With repetitions, the median aggregate of each benchmark is used.
"""

import argparse
import json
import sys

# (ours, MuJoCo's, target ratio, strict): ours / MuJoCo must be <= target (< if strict).
PAIRS = [
    ("HydrodynamicPlant/InverseDynamics", "MuJoCo/mj_inverse", 0.25, False),
    ("HydrodynamicPlant/ForwardDynamics", "MuJoCo/mj_forward", 0.5, True),
    ("RigidPlant/InverseDynamics", "MuJoCo/mj_inverse", 0.25, False),
    ("RigidPlant/ForwardDynamics", "MuJoCo/mj_forward", 0.5, True),
]

TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def load_times(document, field):
    """Maps each benchmark's name to its time [ns], the median aggregate when there is one."""
    iterations, medians = {}, {}
    for b in document.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        time_ns = b[field] * TO_NS[b.get("time_unit", "ns")]
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = time_ns
        else:
            iterations.setdefault(name, []).append(time_ns)
    times = {name: sorted(v)[len(v) // 2] for name, v in iterations.items()}
    times.update(medians)
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", help="benchmark JSON file, or - for standard input")
    parser.add_argument("--time", choices=["cpu", "real"], default="cpu",
                        help="cpu_time (default; robust on a shared machine) or real_time")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args()

    with (sys.stdin if args.json == "-" else open(args.json)) as f:
        document = json.load(f)
    times = load_times(document, args.time + "_time")

    missed = 0
    print(f"{'ours':36s} {'ns':>8s}  {'MuJoCo':18s} {'ns':>8s}  {'ratio':>6s}  target")
    for ours, theirs, target, strict in PAIRS:
        if ours not in times or theirs not in times:
            print(f"{ours:36s} missing from the JSON (or {theirs})")
            missed += 1
            continue
        ratio = times[ours] / times[theirs]
        met = ratio < target if strict else ratio <= target
        missed += not met
        print(f"{ours:36s} {times[ours]:8.1f}  {theirs:18s} {times[theirs]:8.1f}  "
              f"{ratio:6.3f}  {'<' if strict else '<='} {target:g} {'met' if met else 'MISSED'}")
    return 1 if args.check and missed else 0


if __name__ == "__main__":
    sys.exit(main())
