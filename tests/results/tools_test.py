#!/usr/bin/python3
"""Smoke test of the figure and README tooling on synthetic tables and traces.

    tools_test.py SOURCE_ROOT

plot_results.py must write every expected PNG, byte-identical on a second run and without a
software tag; update_readme.py must rewrite only the marked section, byte-identically on a
second run, append a section when the markers are missing, and --check must notice a stale
README.
"""

import filecmp
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fixtures  # noqa: E402

ROOT = os.path.abspath(sys.argv[1] if __name__ == "__main__" and len(sys.argv) > 1
                       else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PLOT = os.path.join(ROOT, "scripts", "plot_results.py")
README = os.path.join(ROOT, "scripts", "update_readme.py")
failures = []


def check(name, condition, detail=""):
    if condition:
        print(f"ok   {name}")
    else:
        failures.append(f"{name} {detail}")


def run(*command):
    p = subprocess.run([sys.executable, *command], capture_output=True, text=True, timeout=300)
    if p.returncode not in (0, 1):
        failures.append(f"{' '.join(command)}: exit {p.returncode}\n{p.stderr}")
    return p.returncode, p.stderr


def main():
    tmp = tempfile.mkdtemp(prefix="uvms_tools_")
    try:
        results = os.path.join(tmp, "results")
        traces = os.path.join(results, "traces")
        os.makedirs(traces)
        fixtures.write_json(os.path.join(results, "paper_helix.json"), fixtures.result_table("paper_helix"))
        fixtures.write_json(os.path.join(results, "compare_current.json"),
                            fixtures.result_table("compare_current", disturbed=True))
        tuned = [(n + "_tuned", n, p) for n, p in fixtures.CONTROLLERS]
        fixtures.write_json(os.path.join(results, "compare_tuned.json"),
                            fixtures.result_table("compare_tuned", controllers=tuned, fail=None,
                                                  disturbed=True, first_trial=1000))
        fixtures.write_json(os.path.join(results, "tune_smc_eal.json"), fixtures.tune_table())
        fixtures.write_trace(os.path.join(traces, "paper_helix_smc_eal.csv"), sliding=True)
        fixtures.write_trace(os.path.join(traces, "paper_helix_pid.csv"), sliding=False)

        figures = []
        for out in ("figures", "figures_again"):
            code, err = run(PLOT, "--results", results, "--traces", traces,
                            "--out", os.path.join(results, out), "--overlay", "pid", "--zoom", "1", "1.2")
            check(f"plot_results exit 0 ({out})", code == 0, err)
            figures.append(sorted(os.listdir(os.path.join(results, out))))
        expected = sorted([f"paper_helix_{s}.png" for s in (
            "trajectory_3d", "inputs_position", "inputs_attitude", "inputs_joints", "tracking_errors",
            "sliding_surface", "boxplots", "tracking_vs_chattering")]
            + [f"{study}_{s}.png" for study in ("compare_current", "compare_tuned")
               for s in ("boxplots", "tracking_vs_chattering")] + ["tune_pareto.png"])
        check("every figure written", figures[0] == expected, f"{figures[0]} != {expected}")
        same = [f for f in figures[0] if filecmp.cmp(os.path.join(results, "figures", f),
                                                     os.path.join(results, "figures_again", f), shallow=False)]
        check("figures byte-identical on a second run", same == figures[0], f"differ: {set(figures[0]) - set(same)}")
        tagged = []
        for f in figures[0]:
            with open(os.path.join(results, "figures", f), "rb") as png:
                if b"Software" in png.read():
                    tagged.append(f)
        check("no software tag in the PNGs", not tagged, str(tagged))
        shutil.rmtree(os.path.join(results, "figures_again"))

        readme = os.path.join(tmp, "README.md")
        before, after = "# Project\n\nIntro.\n\n## Results\n\n", "\n\n## Later\n\nKept.\n"
        with open(readme, "w", encoding="utf-8") as f:
            f.write(before + "<!-- results:begin -->\nold text\n<!-- results:end -->" + after)
        args = ["--readme", readme, "--results", results, "--traces", traces,
                "--figures", os.path.join(results, "figures")]
        code, err = run(README, *args)
        check("update_readme exit 0", code == 0, err)
        with open(readme, encoding="utf-8") as f:
            first = f.read()
        check("text outside the markers kept", first.startswith(before) and first.endswith(after))
        check("old section replaced", "old text" not in first)
        for needle in ("### paper_helix", "| `smc_eal` |", "| `pid` |", "| `ctc` |", "1/3 |",
                       "### The paper's claims, tested", "| (a) accurate tracking |",
                       "| (e) better accuracy than the alternatives under disturbances |",
                       "Tracking phase (transient t < 0.5 s; tracking t ≥ 0.5 s; robustness check: "
                       "window from 1.5 s):", "Transient phase (transient t < 0.5 s;",
                       "| mean-square input (1/T)∫‖τ‖²dt [N²]¹ | failed |", "| `pid` | — |",
                       "moves each of the 15 tracking means by less than its 95 % CI half-width",
                       "3 trials (1000–1002)", "| `smc_eal_tuned` (smc_eal) |",
                       "Paired differences `smc_eal_tuned` − rival",
                       "### Chattering of `smc_eal` on paper_helix", "| F_x |",
                       "### Tuning: default against tuned", "| 0–1 / 100–101 |",
                       "| [`smc_eal`](results/tune_smc_eal.json) |",
                       "No tune table yet for `smc_cr`, `smc_bl`, `smc_pr`, `smc_sta`, `pid` and `ctc`.",
                       "`paper_helix_1khz.json`, `compare_current_noise.json`",
                       "Paired differences `smc_eal` − rival",
                       "(results/figures/paper_helix_trajectory_3d.png)", "(results/paper_helix.json)",
                       "scripts/update_readme.py"):
            check(f"README has {needle!r}", needle in first)
        order = [first.find(h) for h in ("### The paper's claims, tested", "### Under disturbance",
                                         "#### compare_tuned", "#### compare_current",
                                         "### Without disturbance", "#### paper_helix",
                                         "### Tuning: default against tuned")]
        check("sections in order: claims, under disturbance (compare_tuned first), no disturbance",
              -1 not in order and order == sorted(order), str(order))
        code, _ = run(README, *args)
        with open(readme, encoding="utf-8") as f:
            check("README byte-identical on a second run", f.read() == first)
        code, _ = run(README, *args, "--check")
        check("--check passes when up to date", code == 0)
        with open(readme, "a", encoding="utf-8") as f:
            f.write("x")
        with open(readme, encoding="utf-8") as f:
            text = f.read()
        with open(readme, "w", encoding="utf-8") as f:
            f.write(text.replace("| `pid` |", "| `PID` |"))
        code, _ = run(README, *args, "--check")
        check("--check fails when stale", code == 1)

        bare = os.path.join(tmp, "BARE.md")
        with open(bare, "w", encoding="utf-8") as f:
            f.write("# Bare\n")
        run(README, "--readme", bare, "--results", results, "--traces", traces,
            "--figures", os.path.join(results, "figures"))
        with open(bare, encoding="utf-8") as f:
            text = f.read()
        check("markers appended under ## Results when missing",
              text.startswith("# Bare\n\n## Results\n\n<!-- results:begin -->") and
              text.rstrip().endswith("<!-- results:end -->"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return fixtures.report(failures)



def test_main():
    """The same checks under pytest (/usr/bin/python3 -m pytest tests/results)."""
    failures.clear()
    assert main() == 0, "\n".join(failures)


if __name__ == "__main__":
    sys.exit(main())
