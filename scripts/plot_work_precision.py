#!/usr/bin/python3
"""The work-precision diagram: error of the RMS position error against the reference solution
versus the time of one trial, one panel per case, one line per integrator family, each point
labelled with its setting; a horizontal line at the accuracy the metrics need.

  /usr/bin/python3 scripts/plot_work_precision.py [TABLE.json ...] [--out FIGURE.png]
                                                  [--required-relative 1e-5]

Tables (schema results/work_precision.schema.json) default to results/work_precision.json and
results/work_precision_rigid.json, those that exist. The required accuracy is drawn as
required_relative x the reference's RMS position error [m] (docs/integrators.md section 4).
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_TABLES = [os.path.join(ROOT, "results", "work_precision.json"),
                  os.path.join(ROOT, "results", "work_precision_rigid.json")]
METRIC = "rms_position_error_m"
STYLES = {"cvode_adams": ("tab:blue", "o"), "cvode_bdf": ("tab:orange", "s"),
          "rk4": ("tab:green", "^"), "mujoco_rk4": ("tab:red", "v"),
          "mujoco_euler": ("tab:purple", "D")}


def load(paths):
    cases = []
    for path in paths:
        with open(path, encoding="utf-8") as f:
            table = json.load(f)
        if table.get("schema") != "uvmsbench.work_precision/1":
            sys.exit(f"{path}: /schema: {table.get('schema')!r}: expected "
                     "'uvmsbench.work_precision/1'")
        cases.extend(table["cases"])
    return cases


def draw_case(ax, case, required_relative):
    families = {}
    for point in case["points"]:
        if point["status"] != "ok":
            continue
        families.setdefault(point["family"], []).append(point)
    # An exact match with the reference (error 0) cannot sit on a log axis: drawn at the floor.
    positive = [p["error"][METRIC] for ps in families.values() for p in ps if p["error"][METRIC] > 0]
    floor = min(positive) / 3 if positive else 1e-16
    for family, points in families.items():
        color, marker = STYLES.get(family, ("black", "x"))
        x = [p["wall_time_s"] for p in points]
        y = [max(p["error"][METRIC], floor) for p in points]
        ax.plot(x, y, color=color, marker=marker, label=family, linewidth=1.2, markersize=5)
        for p, xi, yi in zip(points, x, y):
            ax.annotate(p["setting"].split("=")[-1], (xi, yi), textcoords="offset points",
                        xytext=(4, 3), fontsize=6.5, color=color)
    reference = case["reference"]["metrics"][METRIC]
    required = required_relative * abs(reference)
    ax.axhline(required, color="gray", linestyle="--", linewidth=1)
    ax.annotate(f"needed: {required_relative:g} x RMS = {required:.1e} m", (0.02, required),
                xycoords=("axes fraction", "data"), textcoords="offset points", xytext=(0, 3),
                fontsize=7, color="gray")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time of one trial [s]")
    ax.set_ylabel(f"|error| of {METRIC} [m]")
    ax.set_title(f"{case['name']} ({case['plant']})\nreference {case['reference']['family']} "
                 f"{case['reference']['setting']}, RMS {reference:.3g} m", fontsize=9)
    ax.grid(True, which="both", linewidth=0.3)
    ax.legend(fontsize=7, loc="upper right")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("tables", nargs="*")
    parser.add_argument("--out", default=os.path.join(ROOT, "results", "figures",
                                                      "work_precision.png"))
    parser.add_argument("--required-relative", type=float, default=1e-5,
                        help="the accuracy the metrics need, relative to the reference [-]")
    args = parser.parse_args()
    paths = args.tables or [p for p in DEFAULT_TABLES if os.path.exists(p)]
    if not paths:
        sys.exit("no work-precision table: run uvms_work_precision first")
    cases = load(paths)
    columns = min(2, len(cases))
    rows = math.ceil(len(cases) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(6.2 * columns, 4.8 * rows), squeeze=False)
    for ax, case in zip(axes.flat, cases):
        draw_case(ax, case, args.required_relative)
    for ax in list(axes.flat)[len(cases):]:
        ax.set_visible(False)
    fig.suptitle("Work-precision: error of the tracking RMS against the reference vs. cost",
                 fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    fig.savefig(args.out, dpi=130)
    print(args.out)


if __name__ == "__main__":
    main()
