"""The figures that exist in results/figures, in a fixed order per study, with their
captions."""

import os

from .inputs import rel

FIGURES = [  # (file suffix, caption); per study, in this order
    ("trajectory_3d", "desired and actual 3-D trajectory (the paper's Fig. 4)"),
    ("inputs_position", "position control inputs F_x, F_y, F_z (Fig. 5)"),
    ("inputs_attitude", "attitude control inputs W_x, W_y, W_z (Fig. 6)"),
    ("inputs_joints", "joint control inputs τ_1, τ_2 (Fig. 7)"),
    ("tracking_errors", "tracking error norms over time, the phases marked"),
    ("sliding_surface", "sliding variables |s(t)| of the sliding-mode controllers"),
    ("boxplots", "per-trial tracking-phase RMS errors, chattering and mean-square input"),
    ("tracking_vs_chattering", "tracking against chattering, one point per controller, 95 % CI"),
    ("thrusts", "thrust of each thruster over time, smc_eal against smc_bl, with a zoom; the "
                "thruster limits dashed"),
    ("thruster_metrics", "thruster metrics across controllers: thrust variation, reversals, time "
                         "at a limit, wrench error and mean power"),
]


def figures_section(folder, studies, readme_dir):
    if not os.path.isdir(folder):
        return []
    present = sorted(n for n in os.listdir(folder) if n.endswith(".png"))
    listed, lines = set(), []
    for study in studies:
        for suffix, caption in FIGURES:
            name = f"{study}_{suffix}.png"
            if name in present:
                listed.add(name)
                lines.append(f"**{study}: {caption}**")
                lines += ["", f"![{study}: {caption}]({rel(os.path.join(folder, name), readme_dir)})", ""]
    if "tune_pareto.png" in present:
        listed.add("tune_pareto.png")
        lines.append("**Tuning: Pareto fronts of tracking error against chattering**")
        lines += ["", f"![Pareto fronts]({rel(os.path.join(folder, 'tune_pareto.png'), readme_dir)})", ""]
    for name in present:
        if name not in listed:
            lines.append(f"- [{name}]({rel(os.path.join(folder, name), readme_dir)})")
    if lines and lines[-1].startswith("- "):
        lines.append("")
    return (["### Figures", "", "Made by `/usr/bin/python3 scripts/plot_results.py` from the tables "
             "and traces.", ""] + lines) if lines else []
