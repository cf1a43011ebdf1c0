#!/usr/bin/python3
"""Unit tests of scripts/uvms_tools.py, the helpers the results scripts share: the marker splicer
and the atomic write, the trace reader, the DOF and input label tables.

    /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/results/uvms_tools_test.py
"""

import os
import stat
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path[:0] = [HERE, os.path.join(ROOT, "scripts")]
import fixtures  # noqa: E402
import uvms_tools as ut  # noqa: E402

BEGIN, END = "<!-- demo:begin -->", "<!-- demo:end -->"


# --- markers -------------------------------------------------------------------------------------

def test_splice_replaces_only_between_the_markers():
    text = f"# Title\n\nbefore\n{BEGIN}\nold\n{END}\nafter\n"
    assert ut.splice_markers(text, "demo", "\nnew\n") == \
        f"# Title\n\nbefore\n{BEGIN}\nnew\n{END}\nafter\n"


def test_splice_replaces_the_first_section_only():
    text = f"{BEGIN}a{END} {BEGIN}b{END}"
    assert ut.splice_markers(text, "demo", "x") == f"{BEGIN}x{END} {BEGIN}b{END}"


def test_splice_appends_under_a_heading_without_markers():
    assert ut.splice_markers("# Bare\n\n\n", "demo", "\nnew\n", heading="## Demo") == \
        f"# Bare\n\n## Demo\n\n{BEGIN}\nnew\n{END}\n"
    assert ut.splice_markers("", "demo", "x", heading="## Demo") == \
        f"\n\n## Demo\n\n{BEGIN}x{END}\n"


@pytest.mark.parametrize("text, why", [
    ("no markers at all\n", f"no {BEGIN} ... {END} markers"),
    (f"a\n{BEGIN}\nb\n", f"only one of the markers {BEGIN} and {END}, or in the wrong order"),
    (f"a\n{END}\nb\n", f"only one of the markers {BEGIN} and {END}, or in the wrong order"),
    (f"{END}\nb\n{BEGIN}\n", f"only one of the markers {BEGIN} and {END}, or in the wrong order"),
])
def test_splice_refuses_missing_or_misplaced_markers(text, why):
    with pytest.raises(ut.MarkerError) as e:
        ut.splice_markers(text, "demo", "new")
    assert str(e.value) == why
    if BEGIN in text or END in text:  # a heading does not excuse a lone marker
        with pytest.raises(ut.MarkerError):
            ut.splice_markers(text, "demo", "new", heading="## Demo")


def test_write_between_markers_rewrites_the_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "README.md"
    path.write_text(f"τ head\n{BEGIN}\nold\n{END}\ntail\n", encoding="utf-8")
    path.chmod(0o640)
    ut.write_between_markers(str(path), "demo", "\n‖τ‖ new\n")
    assert path.read_text(encoding="utf-8") == f"τ head\n{BEGIN}\n‖τ‖ new\n{END}\ntail\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert sorted(os.listdir(tmp_path)) == ["README.md"]


def test_write_between_markers_leaves_the_file_alone_on_bad_markers(tmp_path):
    path = tmp_path / "README.md"
    text = f"head\n{BEGIN}\nold\n"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ut.MarkerError) as e:
        ut.write_between_markers(str(path), "demo", "new")
    assert str(e.value) == \
        f"{path}: only one of the markers {BEGIN} and {END}, or in the wrong order"
    assert path.read_text(encoding="utf-8") == text
    assert sorted(os.listdir(tmp_path)) == ["README.md"]


def test_write_atomic_new_file_and_failure_cleanup(tmp_path):
    path = tmp_path / "out.json"
    ut.write_atomic(str(path), "{}\n")
    assert path.read_bytes() == b"{}\n"
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    with pytest.raises(TypeError):
        ut.write_atomic(str(path), None)  # fails while writing the temporary file
    assert path.read_bytes() == b"{}\n"
    assert sorted(os.listdir(tmp_path)) == ["out.json"]


def test_write_atomic_follows_a_link(tmp_path):
    target = tmp_path / "target.md"
    target.write_text("old", encoding="utf-8")
    link = tmp_path / "link.md"
    link.symlink_to(target)
    ut.write_atomic(str(link), "new")
    assert link.is_symlink() and target.read_text(encoding="utf-8") == "new"


# --- traces --------------------------------------------------------------------------------------

def test_read_trace_columns(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("t_s,x_m,tau_Fx_N\n0,1.5,-2e-3\n\n0.01,1.25,4\n", encoding="utf-8")
    assert ut.read_trace(str(path)) == {"t_s": [0.0, 0.01], "x_m": [1.5, 1.25],
                                        "tau_Fx_N": [-0.002, 4.0]}
    arrays = ut.read_trace(str(path), arrays=True)
    assert sorted(arrays) == ["t_s", "tau_Fx_N", "x_m"]
    assert [list(arrays[k]) for k in ("t_s", "x_m", "tau_Fx_N")] == [[0.0, 0.01], [1.5, 1.25],
                                                                       [-0.002, 4.0]]


def test_read_trace_fixture_same_values_both_ways(tmp_path):
    path = str(tmp_path / "paper_helix_smc_eal.csv")
    fixtures.write_trace(path, sliding=True, samples=21)
    lists, arrays = ut.read_trace(path), ut.read_trace(path, arrays=True)
    assert list(lists) == list(arrays) and len(lists["t_s"]) == 21
    assert all(list(arrays[k]) == v for k, v in lists.items())


@pytest.mark.parametrize("content, why", [
    ("", "no header row"),
    ("a,b\n1,2\n3\n", "t.csv:3: 1 values, header names 2"),
    ("a,b\n1,x\n", "t.csv:2: could not convert string to float: 'x'"),
])
def test_read_trace_refuses_malformed_files(tmp_path, content, why):
    path = tmp_path / "t.csv"
    path.write_text(content, encoding="utf-8")
    with pytest.raises(ValueError) as e:
        ut.read_trace(str(path))
    assert why in str(e.value)


# --- labels --------------------------------------------------------------------------------------

def test_dof_and_input_tables():
    assert ut.XI_COLUMNS == ["x_m", "y_m", "z_m", "phi_rad", "theta_rad", "psi_rad", "q1_rad",
                             "q2_rad"]
    assert ut.DOF_NAMES == ["x", "y", "z", "phi", "theta", "psi", "q1", "q2"]
    assert ut.DOF_SYMBOLS == ["x", "y", "z", "φ", "θ", "ψ", "q₁", "q₂"]
    assert ut.TAU_COLUMNS == ["tau_Fx_N", "tau_Fy_N", "tau_Fz_N", "tau_Wx_N_m", "tau_Wy_N_m",
                              "tau_Wz_N_m", "tau_tau1_N_m", "tau_tau2_N_m"]
    assert ut.TAU_UNITS == ["N"] * 3 + ["N m"] * 5
    assert ut.TAU_TEXT == ["F_x", "F_y", "F_z", "W_x", "W_y", "W_z", "τ_1", "τ_2"]
    assert ut.TAU_TEX[6:] == [r"\tau_1", r"\tau_2"]
    # The columns the C++ trace writer names (as the fixtures copy them).
    assert ut.XI_COLUMNS == fixtures.XI
    assert ut.TAU_COLUMNS == ["tau_" + c for c in fixtures.TAU]


def test_the_scripts_labels_are_unchanged():
    import plot_results
    from readme import tuning
    assert plot_results.TAU_LABEL == ["$F_x$ [N]", "$F_y$ [N]", "$F_z$ [N]", "$W_x$ [N m]",
                                      "$W_y$ [N m]", "$W_z$ [N m]", r"$\tau_1$ [N m]",
                                      r"$\tau_2$ [N m]"]
    assert plot_results.S_UNIT == ["m/s"] * 3 + ["rad/s"] * 5
    assert tuning.TAU[0] == ("tau_Fx_N", "F_x", "N")
    assert tuning.TAU[3] == ("tau_Wx_N_m", "W_x", "N m")
    assert tuning.TAU[7] == ("tau_tau2_N_m", "τ_2", "N m")


# --- tables --------------------------------------------------------------------------------------

def test_load_tables_and_fallback(tmp_path):
    fixtures.write_json(str(tmp_path / "a.json"), fixtures.result_table("a"))
    fixtures.write_json(str(tmp_path / "tune_smc_eal.json"), fixtures.tune_table())
    (tmp_path / "nan.json").write_text('{"x": NaN}', encoding="utf-8")
    (tmp_path / "other.json").write_text('{"schema": "other/1"}', encoding="utf-8")
    warnings = []
    results, tunes = ut.load_tables(str(tmp_path), warnings.append)
    assert list(results) == ["a"]
    assert [os.path.basename(p) for p, _ in tunes] == ["tune_smc_eal.json"]
    assert len(warnings) == 2 and "NaN is not JSON" in warnings[0] and "'other/1'" in warnings[1]
    doc = results["a"][1]
    columns = [("mean_square_input_N2", "ms"), ("rms_position_error_m", "rms")]
    fallback = {"mean_square_input_N2": ("effort_N2_s", "effort")}
    assert ut.with_fallback(doc, columns, fallback) == columns
    for c in doc["controllers"]:
        del c["statistics"]["mean_square_input_N2"]
    assert ut.with_fallback(doc, columns, fallback) == [("effort_N2_s", "effort"),
                                                        ("rms_position_error_m", "rms")]


def test_iter_rows_refuses_a_line_nested_too_deeply(tmp_path):
    # Python's json recurses: 100,000 nested arrays were a RecursionError traceback (issue 28).
    rows = tmp_path / "t.rows.jsonl"
    rows.write_text('{"schema":"uvmsbench.rows/1","study":"s"}\n' + "[" * 100000 + "]" * 100000
                    + "\n")
    doc = {"trials_file": {"path": rows.name}}
    with pytest.raises(ValueError, match=r"t\.rows\.jsonl: line 2: nested too deeply"):
        list(ut.iter_rows(doc, str(tmp_path / "t.json")))
