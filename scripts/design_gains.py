#!/usr/bin/env python3
"""Writes the designed-gain controller entries of the disturbance studies from `uvmsbench bounds`.

Every designed number is computed here from the study, by a rule stated in docs/controllers.md
("Designed gains"), never typed. For each study given:

  D_i      = p99 over the study's trials and samples of |d_i|, d = J Mhat^-1 (tau_true - tau_nom)
             along the reference (`uvmsbench bounds`, docs/bounds.md)             [m/s^2 | rad/s^2]
  sigma_i  = the largest noise standard deviation of s_i along the reference (0 without noise)
  s0_i     = c e_i(0) + e_dot_i(0), the sliding variable at t = 0 (noise off)         [m/s | rad/s]
  m_i      = M_xi,ii, the nominal task-space inertia at the reference's start       [kg | kg m^2]
  T        = 1 / control_rate_hz                                                               [s]

  smc_eal_designed: c = 1, k = 20 (the paper's), eps_i = 1.2 D_i
  smc_bl_designed:  smc_eal_designed's c, k, eps; phi_i = max(3 sigma_i, 2 Delta_i), where
                    Delta_i = 2 eps_i T / (1 - k T) is smc_eal's quasi-sliding band
  smc_cr_designed:  c = 1, eps_i = 1.2 D_i + |s0_i| / t_r,i, t_r,i = ln(1 + k |s0_i| / eps_i) / k
                    the exponential law's reaching time, so it reaches as fast against D_i
                    (|s0_i| / t_r,i -> eps_i as s0_i -> 0)
  ctc_designed:     kp = k c, kd = k + c (the sliding-mode laws' linear part, e_ddot + (k + c) e_dot
                    + k c e = 0)
  pid_designed:     kp_i = m_i k c, kd_i = m_i (k + c), ki_i = m_i k c^2 / 2 (the same bandwidth in
                    force units; the integral turns the slow pole c into a pair decaying at about
                    c / 2 with damping ratio 0.7: s^3 + (k + c) s^2 + k c s + k c^2 / 2)

Numbers are rounded up to three significant digits, so a rounded eps never falls below its rule.
The entries replace those whose label ends in "_designed"; the rest of each file is kept.

Usage: design_gains.py [--uvmsbench build/studies/uvmsbench] [--trials N]
                       [--docs docs/controllers.md [--marker designed]]
                       --noise-free studies/compare_current.json studies/*.json ...
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from uvms_tools import (DOF_NAMES, XI_COLUMNS, MarkerError, read_trace,  # noqa: E402
                        write_atomic, write_between_markers)

DOFS = DOF_NAMES  # "x" ... "q2", the columns of the docs table
C = 1.0  # sliding-surface slope of every designed law [1/s]
K = 20.0  # the paper's exponential reaching rate [1/s]


def fail(message):
    print(f"design_gains.py: {message}", file=sys.stderr)
    sys.exit(2)


def ceil3(x):
    """x rounded up to three significant digits."""
    if x <= 0.0:
        return 0.0
    scale = 10.0 ** (math.floor(math.log10(x)) - 2)
    return math.ceil(x / scale - 1e-9) * scale


def rounded(values):
    return [float(f"{ceil3(v):.3g}") for v in values]


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        fail(f"{' '.join(command)} failed ({result.returncode}): {result.stderr.strip()}")
    return result.stdout


def bounds(uvmsbench, study, trials):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bounds.json")
        command = [uvmsbench, "bounds", study, "--out", out]
        if trials:
            command += ["--trials", str(trials)]
        run(command)
        with open(out) as f:
            return json.load(f)


def first_trace_row(uvmsbench, study, *overrides):
    """The t = 0 row of a 5-sample `uvmsbench simulate` trace of the study, as {column: float}."""
    with tempfile.TemporaryDirectory() as tmp:
        trace = os.path.join(tmp, "trace.csv")
        sets = ["duration_s=0.05", "metrics.transient_s=0", "metrics.tracking_duration_s=0",
                *overrides]
        run([uvmsbench, "simulate", study, *[a for v in sets for a in ("--set", v)],
             "--trace", trace])
        try:
            columns = read_trace(trace)
        except (OSError, ValueError) as e:
            fail(f"{study}: the trace of `uvmsbench simulate`: {e}")
        if not all(columns.values()):
            fail(f"{study}: the trace of `uvmsbench simulate` has no samples")
        return {k: v[0] for k, v in columns.items()}


def initial_sliding_variable(uvmsbench, study):
    """s(0) from the trace of one noise-free smc_eal trial with c = 1."""
    row = first_trace_row(uvmsbench, study, "realism.measurement_noise.enabled=false",
                          f'controllers=[{{"name": "smc_eal", "params": {{"c": {C}}}}}]')
    return [row[f"s_{c}_per_s"] for c in XI_COLUMNS]


def task_space_inertia(uvmsbench, study_path, document):
    """diag M_xi at the reference's start: J = I at zero attitude, so M_xi = M there."""
    row = first_trace_row(uvmsbench, study_path)
    xi_d = [row[f"d_{c}"] for c in XI_COLUMNS]
    if any(abs(a) > 1e-12 for a in xi_d[3:6]):
        fail(f"{study_path}: the reference starts at attitude {xi_d[3:6]}, expected zero "
             "(M_xi = M needs J = I)")
    model = os.path.join(os.path.dirname(study_path), document["model"])
    state = json.dumps({"xi": xi_d, "zeta": [0.0] * 8})
    M = json.loads(run([uvmsbench, "model", "--model", model, "--state", state]))["M"]
    return [M[i][i] for i in range(8)]


def designed_entries(b, s0, inertia, sample_period_s):
    D = b["d_abs"]["p99"]
    sigma = b["sigma_s"].get("c=1", {}).get("max", [0.0] * 8)
    eps = rounded([1.2 * d for d in D])
    band = [2.0 * e * sample_period_s / (1.0 - K * sample_period_s) for e in eps]
    phi = rounded([max(3.0 * s, 2.0 * d) for s, d in zip(sigma, band)])
    # |s0| / t_r, the mean rate at which smc_eal reaches; its limit at s0 = 0 is eps.
    rate = [K * abs(s) / math.log1p(K * abs(s) / e) if s != 0.0 else e for s, e in zip(s0, eps)]
    eps_cr = rounded([1.2 * d + r for d, r in zip(D, rate)])
    kp = K * C
    kd = K + C
    return [
        {"name": "smc_eal", "label": "smc_eal_designed",
         "params": {"c": [C] * 8, "eps": eps, "k": K}},
        {"name": "smc_bl", "label": "smc_bl_designed",
         "params": {"c": [C] * 8, "eps": eps, "k": K, "phi": phi}},
        {"name": "smc_cr", "label": "smc_cr_designed", "params": {"c": [C] * 8, "eps": eps_cr}},
        {"name": "pid", "label": "pid_designed",
         "params": {"kp": rounded([m * kp for m in inertia]),
                    "kd": rounded([m * kd for m in inertia]),
                    "ki": rounded([m * kp * C / 2.0 for m in inertia])}},
        {"name": "ctc", "label": "ctc_designed", "params": {"kp": [kp] * 8, "kd": [kd] * 8}},
    ]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--uvmsbench", default="build/studies/uvmsbench")
    parser.add_argument("--trials", type=int, default=0, help="trials for the bound (default: the study's)")
    parser.add_argument("--noise-free", required=True,
                        help="the study without measurement noise that s(0) is read from")
    parser.add_argument("--docs", help="a markdown file whose MARKER:begin/end markers get the table")
    parser.add_argument("--marker", default="designed",
                        help="the name of those markers (default: designed)")
    parser.add_argument("studies", nargs="+")
    args = parser.parse_args()
    s0 = initial_sliding_variable(args.uvmsbench, args.noise_free)
    tables = []
    for path in args.studies:
        try:
            with open(path) as f:
                document = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            fail(f"{path}: {e}")
        b = bounds(args.uvmsbench, path, args.trials)
        inertia = task_space_inertia(args.uvmsbench, path, document)
        period = 1.0 / document.get("control_rate_hz", 100.0)
        kept = [c for c in document["controllers"]
                if not (isinstance(c, dict) and c.get("label", "").endswith("_designed"))]
        document["controllers"] = kept + designed_entries(b, s0, inertia, period)
        write_atomic(path, json.dumps(document, indent=2) + "\n")
        tables.append(markdown_table(path, b, s0, document["controllers"][len(kept):]))
        print(f"{path}: D = p99|d| = {[f'{d:.3g}' for d in b['d_abs']['p99']]} over "
              f"{b['trials']} trials; designed entries written", file=sys.stderr)
    if args.docs:
        try:
            write_between_markers(args.docs, args.marker, "\n" + "\n".join(tables))
        except (OSError, MarkerError) as e:
            fail(str(e))


def fmt(x):
    return f"{x:.3g}"


def markdown_table(path, b, s0, entries):
    lines = [f"`{path}` ({b['trials']} trials, bound `uvmsbench bounds`):", "",
             "| | " + " | ".join(DOFS) + " |", "|---|" + "---:|" * len(DOFS)]
    lines.append("| D = p99 \\|d\\| | " + " | ".join(fmt(v) for v in b["d_abs"]["p99"]) + " |")
    sigma = b["sigma_s"].get("c=1", {}).get("max", [0.0] * 8)
    lines.append("| sigma_s (c = 1) | " + " | ".join(fmt(v) for v in sigma) + " |")
    lines.append("| s0 | " + " | ".join(fmt(v) for v in s0) + " |")
    for entry in entries:
        for key, value in entry["params"].items():
            values = value if isinstance(value, list) else [value] * 8
            lines.append(f"| `{entry['label']}` {key} | " + " | ".join(fmt(v) for v in values) + " |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
