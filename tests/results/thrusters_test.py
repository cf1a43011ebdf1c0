#!/usr/bin/python3
"""The thruster level in the figure and README scripts (docs/actuation.md), on fixture tables
and traces in each test's own temporary folder.

    /usr/bin/python3 -m pytest tests/results/thrusters_test.py

plot_results.py: the thrust limits read from a model file (a thruster's own, else its type's;
anything malformed left out), and <study>_thrusts.png and <study>_thruster_metrics.png written
for a thruster-level table only. update_readme.py: the thruster studies grouped under
"### At the thruster level" (not among the generalised ones, disturbed or not), their thruster
metrics, and the comparison of <s>_thrusters with <s>, whose sentence is computed from the
tables.
"""

import argparse
import json
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True
sys.path[:0] = [HERE, os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts")]
import fixtures  # noqa: E402
import plot_results as pr  # noqa: E402
from readme import figures, formatting, inputs, splicing  # noqa: E402
from readme.thrusters import times_text  # noqa: E402

SMC = {"c": [1.0] * 8, "eps": [0.05] * 8, "k": 20.0}
CONTROLLERS = [("smc_eal", SMC), ("smc_bl", dict(SMC, phi=0.01)), ("pid", {})]


def test_the_fixture_is_a_valid_result_table(tmp_path):
    """The fixtures below have the shape the schema gives the thruster level."""
    import validate_results
    validators = validate_results.load_schemas(os.path.join(os.path.dirname(os.path.dirname(HERE)),
                                                            "results"))
    for trials, power in ((1, False), (3, True)):
        path = str(tmp_path / f"t{trials}.json")
        fixtures.write_json(path, fixtures.thruster_table("t", trials=trials, power=power,
                                                          controllers=CONTROLLERS))
        assert validate_results.validate_file(path, validators) == []


# --- plot_results.py ------------------------------------------------------------------------------

def model_file(tmp_path, thrusters, types=None):
    """A model file at tmp/plant/models/m.json and the study echo naming it from tmp/studies."""
    folder = tmp_path / "plant" / "models"
    folder.mkdir(parents=True)
    model = {"thrusters": thrusters}
    if types is not None:
        model["thruster_types"] = types
    (folder / "m.json").write_text(json.dumps(model), encoding="utf-8")
    return {"study": {"model": "../plant/models/m.json"}}


def test_thrust_limits_own_then_type_and_malformed_left_out(tmp_path, monkeypatch):
    monkeypatch.setattr(pr, "STUDIES", str(tmp_path / "studies"))
    limits = {"value": [-40.0, 50.0], "unit": "N"}
    doc = model_file(tmp_path, [
        {"name": "own", "type": "T", "thrust_limits": {"value": [-1.0, 2.0], "unit": "N"}},
        {"name": "typed", "type": "T"},
        {"name": "plain", "thrust_limits": [-3, 4]},
        {"name": "short", "thrust_limits": {"value": [1.0]}},
        {"name": "text", "thrust_limits": {"value": ["a", "b"]}},
        {"name": "untyped"},
        {"type": "T"},
        "not an object",
    ], types={"T": {"thrust_limits": limits}})
    assert pr.thrust_limits(doc) == {"own": (-1.0, 2.0), "typed": (-40.0, 50.0),
                                     "plain": (-3.0, 4.0)}


def test_thrust_limits_without_a_readable_model(tmp_path, monkeypatch):
    monkeypatch.setattr(pr, "STUDIES", str(tmp_path / "studies"))
    assert pr.thrust_limits({"study": {"model": "../nowhere.json"}}) == {}
    assert pr.thrust_limits({"study": {}}) == {}
    (tmp_path / "bad.json").write_text("{", encoding="utf-8")
    assert pr.thrust_limits({"study": {"model": "../bad.json"}}) == {}
    doc = model_file(tmp_path, [{"name": "t1", "type": "T"}], types=["not", "an", "object"])
    assert pr.thrust_limits(doc) == {}


def test_thrust_columns_in_trace_order(tmp_path):
    path = str(tmp_path / "s_smc_eal.csv")
    fixtures.write_trace(path, thrusters=["b", "a"])
    trace = pr.read_trace(path, arrays=True)
    assert pr.thrust_columns(trace) == [("b", "thrust_b_N"), ("a", "thrust_a_N")]
    assert "power_b_W" in trace and "wrench_error_N" in trace


def test_thrust_pair_needs_thrust_columns(tmp_path):
    for name, thrusters in (("smc_eal", ["t1"]), ("smc_bl", None), ("pid", ["t1"])):
        fixtures.write_trace(str(tmp_path / f"{name}.csv"), thrusters=thrusters)
    traces = {n: pr.read_trace(str(tmp_path / f"{n}.csv"), arrays=True)
              for n in ("smc_eal", "smc_bl", "pid")}
    assert pr.thrust_pair(traces) == ["smc_eal"]
    fixtures.write_trace(str(tmp_path / "smc_bl.csv"), thrusters=["t1"])
    traces["smc_bl"] = pr.read_trace(str(tmp_path / "smc_bl.csv"), arrays=True)
    assert pr.thrust_pair(traces) == ["smc_eal", "smc_bl"]
    assert pr.thrust_pair({"pid": traces["pid"]}) == []


def test_thruster_figures_only_for_thruster_tables(tmp_path):
    """One run of the script: the two figures for the thruster table (3 trials), none for the
    generalised one."""
    results, traces = tmp_path / "results", tmp_path / "results" / "traces"
    traces.mkdir(parents=True)
    fixtures.write_json(str(results / "paper_helix.json"),
                        fixtures.result_table("paper_helix", trials=1, fail=None,
                                              controllers=CONTROLLERS))
    fixtures.write_json(str(results / "bluerov2_helix.json"),
                        fixtures.thruster_table("bluerov2_helix", trials=3,
                                                controllers=CONTROLLERS, disturbed=True,
                                                fail=None, scales={"smc_bl": 2.0, "pid": 0.5}))
    for label in ("smc_eal", "smc_bl"):
        fixtures.write_trace(str(traces / f"bluerov2_helix_{label}.csv"), samples=101,
                             thrusters=fixtures.THRUSTERS)
    out = str(tmp_path / "figures")
    assert pr.main(["--results", str(results), "--traces", str(traces), "--out", out, "--quiet",
                    "--zoom", "0.5", "0.7"]) == 0
    written = sorted(os.listdir(out))
    assert "bluerov2_helix_thrusts.png" in written
    assert "bluerov2_helix_thruster_metrics.png" in written
    assert not [f for f in written if f.startswith("paper_helix_thrust")]


@pytest.mark.parametrize("trials,power", [(1, False), (3, True)])
def test_thruster_metrics_figure(tmp_path, trials, power):
    doc = fixtures.thruster_table("s", trials=trials, controllers=CONTROLLERS, power=power,
                                  fail=None)
    pr.plt.rcdefaults()
    pr.plt.rcParams.update(pr.STYLE)
    written = []
    pr.fig_thruster_metrics("s", doc, str(tmp_path), written)
    assert written == [str(tmp_path / "s_thruster_metrics.png")]
    without = fixtures.result_table("s", trials=trials, controllers=CONTROLLERS, fail=None)
    pr.fig_thruster_metrics("s", without, str(tmp_path), written)  # nothing to draw
    assert len(written) == 1


def test_thrusts_figure_with_and_without_limits(tmp_path, monkeypatch):
    monkeypatch.setattr(pr, "STUDIES", str(tmp_path / "studies"))
    doc = model_file(tmp_path, [{"name": "t1", "thrust_limits": [-60.0, 60.0]}])
    for label in ("smc_eal", "smc_bl"):
        fixtures.write_trace(str(tmp_path / f"{label}.csv"), samples=101, thrusters=["t1", "t2"])
    traces = {l: pr.read_trace(str(tmp_path / f"{l}.csv"), arrays=True) for l in ("smc_eal", "smc_bl")}
    pr.plt.rcdefaults()
    pr.plt.rcParams.update(pr.STYLE)
    written = []
    pr.fig_thrusts("a", traces, ["smc_eal", "smc_bl"], pr.thrust_limits(doc), [0.5, 0.7], 0.2,
                   str(tmp_path), written)
    pr.fig_thrusts("b", traces, ["smc_eal"], {}, [0.5, 0.7], 0.2, str(tmp_path), written)
    assert written == [str(tmp_path / "a_thrusts.png"), str(tmp_path / "b_thrusts.png")]


# --- update_readme.py -----------------------------------------------------------------------------

GENERALISED_RMS = {"smc_eal": 1e-3, "smc_bl": 2e-3, "pid": 3e-3}
THRUSTER_RMS = {"smc_eal": 1.5e-3, "smc_bl": 2.2e-3, "pid": 2.7e-3}
SCALES = {"smc_eal": 1.0 / 3.0, "smc_bl": 2.5 / 3.0, "pid": 2.0}  # thrust TV 1000, 2500, 6000 N/s


def readme_inputs(tmp_path, thruster_rms=THRUSTER_RMS, scales=SCALES, with_twin=True):
    results = tmp_path / "results"
    results.mkdir()
    rms = lambda values: {l: {"rms_position_error_m": v} for l, v in values.items()}  # noqa: E731
    if with_twin:
        fixtures.write_json(str(results / "paper_helix.json"),
                            fixtures.result_table("paper_helix", trials=1, fail=None,
                                                  controllers=CONTROLLERS,
                                                  values=rms(GENERALISED_RMS)))
    fixtures.write_json(str(results / "compare_current.json"),
                        fixtures.result_table("compare_current", fail=None, disturbed=True,
                                              controllers=CONTROLLERS))
    fixtures.write_json(str(results / "paper_helix_thrusters.json"),
                        fixtures.thruster_table("paper_helix_thrusters", trials=1, fail=None,
                                                controllers=CONTROLLERS, scales=scales,
                                                power=False, values=rms(thruster_rms)))
    fixtures.write_json(str(results / "bluerov2_helix.json"),
                        fixtures.thruster_table("bluerov2_helix", trials=3, fail=None,
                                                controllers=CONTROLLERS, disturbed=True,
                                                model="../plant/models/bluerov2_heavy.json"))
    return argparse.Namespace(readme=str(tmp_path / "README.md"),
                              page=str(tmp_path / "docs" / "results.md"), results=str(results),
                              traces=str(tmp_path / "no_traces"),
                              figures=str(tmp_path / "no_figures"),
                              benchmarks=str(tmp_path / "no_benchmarks.json"), reference="smc_eal")


def page_text(args):
    """The results page's generated section (the per-study tables are there, not in README)."""
    return splicing.build_sections(args)[1]


def test_thruster_studies_grouped_apart(tmp_path):
    text = page_text(readme_inputs(tmp_path))
    heads = ["### Under disturbance", "#### compare_current", "### Without disturbance",
             "#### paper_helix\n", "### At the thruster level", "#### paper_helix_thrusters",
             "#### paper_helix against paper_helix_thrusters", "#### bluerov2_helix"]
    where = [text.find(h) for h in heads]
    assert -1 not in where and where == sorted(where), dict(zip(heads, where))
    assert text.count("#### bluerov2_helix") == 1  # not also among the disturbed studies
    assert text.count("#### paper_helix_thrusters") == 1


def test_thruster_metrics_table_power_only_when_present(tmp_path):
    text = page_text(readme_inputs(tmp_path))
    own = text[text.find("#### paper_helix_thrusters"):text.find("#### paper_helix against")]
    blue = text[text.find("#### bluerov2_helix"):text.find("### Published files")]
    assert "| controller | thrust TV/s [N/s]³ | thrust reversals [1/s]³ | time at a limit [-]⁴ |" in own
    assert "mean power" not in own  # no thrust curve: every power null
    assert "| mean power [W]³ |" in blue
    assert "| `smc_eal` | 1000 | 2.67 | 0.00333 |" in own


def test_comparison_table_and_sentence(tmp_path):
    text = page_text(readme_inputs(tmp_path))
    assert ("| controller | RMS position error [m], forces → thrusters | TV(τ)/s [N/s], forces → "
            "thrusters | high-frequency fraction, forces → thrusters | thrust TV/s [N/s] | "
            "thrust reversals [1/s] | time at a limit [-] |") in text
    assert "| `smc_eal` | 0.00100 → 0.00150 (+50 %) |" in text
    assert "| `pid` | 0.00300 → 0.00270 (−10 %) |" in text
    assert ("From paper_helix (generalised forces) to paper_helix_thrusters (thrusters), the RMS "
            "position error rose for 2 of the 3 controllers, by 10 % (`smc_bl`) to 50 % "
            "(`smc_eal`) and fell for `pid` (10 %); `smc_eal`'s thrusts vary 2.5 times less than "
            "`smc_bl`'s (thrust TV 1000 against 2500 N/s, 1st and 2nd lowest of the 3 "
            "controllers) and reverse 2.5 times less often (2.67 against 6.67 reversals per s).") \
        in text


def test_sentence_all_rising_unchanged_and_more(tmp_path):
    rms = {"smc_eal": 1.001e-3, "smc_bl": 2.4e-3, "pid": 3.9e-3}
    scales = {"smc_eal": 3.0, "smc_bl": 1.0, "pid": 3.0}
    text = page_text(readme_inputs(tmp_path, thruster_rms=rms, scales=scales))
    assert "| `smc_eal` | 0.00100 → 0.00100 (+0.10 %) |" in text
    assert ("the RMS position error rose for 2 of the 3 controllers, by 20 % (`smc_bl`) to 30 % "
            "(`pid`) and stayed within 0.5 % for `smc_eal`; `smc_eal`'s thrusts vary 3.0 times "
            "more than `smc_bl`'s (thrust TV 9000 against 3000 N/s, 2nd and 1st lowest of the 3 "
            "controllers) and reverse 3.0 times more often") in text


def test_no_comparison_without_the_twin(tmp_path, capsys):
    text = page_text(readme_inputs(tmp_path, with_twin=False))
    assert "### At the thruster level" in text
    assert "against paper_helix_thrusters" not in text
    assert "From paper_helix" not in text
    assert "no table of paper_helix at the generalised level" in capsys.readouterr().err


def test_times_text_and_change_text():
    assert times_text(1.0, 2.0, "vary", "vary as much") == "vary 2.0 times less"
    assert times_text(3.0, 2.0, "vary", "vary as much") == "vary 1.5 times more"
    assert times_text(2.0, 2.001, "vary", "vary as much") == "vary as much"
    assert times_text(None, 2.0, "vary", "vary as much") is None
    assert times_text(0.0, 2.0, "vary", "vary as much") is None
    assert times_text(1.0, 9.99, "vary", "vary as much") == "vary 10 times less"
    assert formatting.change_text(0.0) == "0 %" and formatting.change_text(-0.25) == "−25 %"
    assert formatting.change_text(-0.0999999) == "−10 %" and formatting.change_text(0.000999) == "+0.10 %"


def test_orders_and_figures_list_the_thruster_studies(tmp_path):
    assert inputs.STUDY_ORDER[-2:] == ["paper_helix_thrusters", "bluerov2_helix"]
    suffixes = [s for s, _ in figures.FIGURES]
    assert suffixes[-2:] == ["thrusts", "thruster_metrics"]
    folder = tmp_path / "figures"
    folder.mkdir()
    for name in ("bluerov2_helix_thrusts.png", "bluerov2_helix_thruster_metrics.png"):
        (folder / name).write_bytes(b"")
    lines = figures.figures_section(str(folder), ["bluerov2_helix"], str(tmp_path))
    assert "**bluerov2_helix: thrust of each thruster over time, smc_eal against smc_bl, with a " \
           "zoom; the thruster limits dashed**" in lines
    assert "![bluerov2_helix: thruster metrics across controllers: thrust variation, reversals, " \
           "time at a limit, wrench error and mean power](figures/bluerov2_helix_thruster_metrics.png)" \
        in lines


def test_readme_check_with_thruster_tables(tmp_path):
    args = readme_inputs(tmp_path)
    argv = ["--readme", args.readme, "--results", args.results, "--traces", args.traces,
            "--figures", args.figures]
    assert splicing.main(argv) == 0  # README and, beside it, docs/results.md
    assert splicing.main(argv + ["--check"]) == 0
    with open(args.page, encoding="utf-8") as f:
        text = f.read()
    assert "(+50 %)" in text
    with open(args.page, "w", encoding="utf-8") as f:
        f.write(text.replace("(+50 %)", "(+51 %)"))
    assert splicing.main(argv + ["--check"]) == 1  # a stale page is noticed
    assert splicing.main(argv) == 0
    assert splicing.main(argv + ["--check"]) == 0
