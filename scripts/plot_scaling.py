#!/usr/bin/python3
"""The scaling figure from scripts/scaling.py's table (docs/scaling.md).

    scripts/plot_scaling.py [--in results/benchmarks/scaling.json] [--out results/figures/scaling.png]

Four panels: wall time against trial duration and against trials (the runs kept, and the fitted
line with its slope and R^2); the speed-up at 1 and 2 threads and at 1 and 2 MPI ranks against
the ideal (whole process filled, trial loop alone open); peak resident memory against rows
(log-log) for each rank role, with its fitted line carried to 10^5 rows and issue 14's targets
(300 MB on the writer rank, 50 MB on every other). The load average of the machine is in the
title: timings taken on a loaded machine measure the machine.

Deterministic: no date in the PNG's metadata, so the same table gives the same bytes.
Exit codes: 0 written; 2 bad input (one line naming the file, the value and what was expected).
"""

import argparse
import json
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCHEMA = "uvmsbench.scaling/1"
MB = 1e6
DPI = 110
ROLE_STYLE = {"writer": ("tab:red", "o", "writer rank (rank 0)"),
              "other": ("tab:blue", "s", "other rank"),
              "single": ("tab:gray", "^", "one process")}


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        raise ValueError(f"{path}: unreadable: {e}") from e
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        got = doc.get("schema") if isinstance(doc, dict) else type(doc).__name__
        raise ValueError(f"{path}: /schema: {json.dumps(got)}: expected {json.dumps(SCHEMA)} "
                         "(a table of scripts/scaling.py)")
    return doc


def fit_panel(ax, sweep, key, xlabel, name, unit):
    xs, ys, fit = sweep[key], sweep["wall_time_s"], sweep["fit"]
    ax.plot(xs, ys, "o", color="black", label="fastest run")
    x0, x1 = 0, max(xs) * 1.05
    ax.plot([x0, x1], [fit["a"] + fit["b"] * x0, fit["a"] + fit["b"] * x1], "-", color="tab:green",
            label=f"time = {fit['a']:.3g} s + {fit['b']:.3g} s/{unit} × {name}\nR² = {fit['r2']:.4f}")
    ax.set_xlim(x0, x1)
    ax.set_ylim(0, max(ys + [fit["a"] + fit["b"] * x1]) * 1.15)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("wall time [s]")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)


def speedup_panel(ax, doc):
    ax.plot([1, 2], [1, 2], "--", color="gray", label="ideal")
    target = doc["targets"]["thread_speedup_at_2"]
    if doc["threads"]:
        ax.plot([2], [target], "_", color="tab:red", markersize=24, mew=2,
                label=f"target at 2 threads: > {target}")
    for key, color, name in (("threads", "tab:green", "threads"), ("ranks", "tab:purple", "MPI ranks")):
        s = doc.get(key)
        if not s:
            continue
        ax.plot([1, 2], [1, s["speedup"]], "o-", color=color,
                label=f"{name}: {s['speedup']:.2f}× (whole process)")
        if "trial_loop_speedup" in s:
            ax.plot([1, 2], [1, s["trial_loop_speedup"]], "o:", color=color, mfc="white",
                    label=f"{name}: {s['trial_loop_speedup']:.2f}× (trial loop)")
    values = [v for key in ("threads", "ranks") if doc.get(key)
              for v in (doc[key]["speedup"], doc[key].get("trial_loop_speedup", 1.0))]
    work = doc["threads"] or doc["ranks"]
    ax.set_title(f"{work['trials']} trials × {doc['controllers']} controllers, "
                 f"{work['duration_s']:g} s each", fontsize=9)
    ax.set_xticks([1, 2])
    ax.set_xlim(0.8, 2.2)
    ax.set_ylim(min([0.5] + [v - 0.1 for v in values]), max([2.3] + [v + 0.1 for v in values]))
    ax.set_xlabel("threads or ranks")
    ax.set_ylabel("speed-up T(1) / T(n)")
    ax.legend(loc="upper left", fontsize=7)
    ax.grid(alpha=0.3)


def memory_panel(ax, doc):
    memory, targets = doc["memory"], doc["targets"]
    target_rows = targets["rows"]
    for role, entry in sorted(memory["roles"].items(), key=lambda item: list(ROLE_STYLE).index(item[0])):
        color, marker, name = ROLE_STYLE[role]
        ax.plot(entry["rows"], [b / MB for b in entry["peak_rss_bytes"]], marker, color=color,
                label=f"{name}", linestyle="none")
        fit = entry["fit"]
        if fit and fit["b"] > 0:
            x0, x1 = min(entry["rows"]), max(max(entry["rows"]), target_rows)
            xs = [x0 * (x1 / x0) ** (k / 40) for k in range(41)]
            ax.plot(xs, [(fit["a"] + fit["b"] * x) / MB for x in xs], "--", color=color, lw=1,
                    label=f"  linear fit, {fit['b'] / 1e3:.1f} kB per row")
    for value, role in ((targets["writer_peak_rss_mb"], "writer"),
                        (targets["other_rank_peak_rss_mb"], "other")):
        ax.axhline(value, color=ROLE_STYLE[role][0], lw=2, alpha=0.35)
        ax.text(0.99, value, f"target, {role}: {value:g} MB",
                transform=ax.get_yaxis_transform(), ha="right", va="bottom", fontsize=7,
                color=ROLE_STYLE[role][0])
    ax.axvline(target_rows, color="gray", lw=1, alpha=0.5)
    ax.text(target_rows, 0.01, f"{target_rows:.0e} rows ", rotation=90, ha="right", va="bottom",
            fontsize=7, color="gray", transform=ax.get_xaxis_transform())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("rows (controllers × trials)")
    ax.set_ylabel("peak resident memory [MB]")
    per_row = memory.get("written_bytes_per_row")
    extra = f"; files: {per_row / 1e3:.2f} kB per row" if per_row else ""
    ax.set_title(f"{memory['duration_s']:g} s trials, {memory['ranks']} rank(s){extra}", fontsize=9)
    ax.legend(loc="upper left", fontsize=7)
    ax.grid(alpha=0.3, which="both")


def not_measured(ax, what):
    ax.text(0.5, 0.5, f"{what}:\nnot measured in this run", ha="center", va="center",
            transform=ax.transAxes, fontsize=10, color="gray")
    ax.set_xticks([])
    ax.set_yticks([])


def plot(doc, path):
    # Imported here, so that bad input is refused without waiting for matplotlib.
    import matplotlib  # python3-matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    if doc["duration"]:
        fit_panel(axes[0][0], doc["duration"], "duration_s", "trial duration [s]", "duration", "s")
        axes[0][0].set_title(f"{doc['duration']['trials']} trials × {doc['controllers']} "
                             "controllers, 1 thread", fontsize=9)
    else:
        not_measured(axes[0][0], "time against duration")
    if doc["trials"]:
        fit_panel(axes[0][1], doc["trials"], "trials", "trials (each of every controller)",
                  "trials", "trial")
        axes[0][1].set_title(f"{doc['trials']['duration_s']:g} s trials × {doc['controllers']} "
                             "controllers, 1 thread", fontsize=9)
    else:
        not_measured(axes[0][1], "time against trials")
    if doc["threads"] or doc["ranks"]:
        speedup_panel(axes[1][0], doc)
    else:
        not_measured(axes[1][0], "speed-up")
    if doc["memory"]:
        memory_panel(axes[1][1], doc)
    else:
        not_measured(axes[1][1], "peak resident memory")
    load = doc["machine"]
    start = ", ".join(f"{v:.2f}" for v in load["load_average_start"])
    end = ", ".join(f"{v:.2f}" for v in load["load_average_end"])
    sweeps = doc["sweeps"]
    only = "" if len(sweeps) == 5 else f", {', '.join(sweeps)} only"
    fig.suptitle(f"uvmsbench run {doc['study']}: scaling ({doc['mode']} sweep{only}, "
                 f"{doc['date_utc']})\n"
                 f"{load['cpus']} CPUs, load average {start} at start, {end} at end",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, metadata={"Software": None})
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--in", dest="source",
                        default=os.path.join(ROOT, "results", "benchmarks", "scaling.json"))
    parser.add_argument("--out", default=os.path.join(ROOT, "results", "figures", "scaling.png"))
    args = parser.parse_args(argv)
    try:
        doc = load(args.source)
        if not os.path.isdir(os.path.dirname(os.path.abspath(args.out))):
            raise ValueError(f"--out: {args.out}: expected a file in an existing folder")
    except ValueError as e:
        print(f"plot_scaling.py: {e}", file=sys.stderr)
        return 2
    plot(doc, args.out)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
