"""scripts/dev/function_lengths.py on fixtures: what it counts as a function, and how long."""

import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts" / "dev"))
import function_lengths  # noqa: E402


def lengths(text):
    return {name: last - first + 1 for first, last, name in function_lengths.cxx_functions(text)}


def test_counts_from_the_header_to_the_closing_brace():
    text = "namespace a {\n\nint F(int x,\n      int y) {\n  if (x) {\n    return y;\n  }\n" \
           "  return 0;\n}\n\n}  // namespace a\n"
    assert lengths(text) == {"F": 7}


def test_braces_in_strings_comments_and_characters_do_not_count():
    text = ('TEST(S, T) {\n  f("{\\"a\\": [");\n  // {\n  char c = \'{\';\n'
            '  g(R"({{{)");\n  /* { */\n}\n\nvoid G() {\n}\n')
    assert lengths(text) == {"S.T": 7, "G": 2}


def test_members_constructors_and_tables():
    text = ("class C {\n public:\n  int M() const {\n    return 1;\n  }\n};\n"
            "C::C() : a_{1}, b_(2) {\n  x();\n}\n"
            "const int kTable[] = {\n  1,\n  2,\n};\n")
    assert lengths(text) == {"M": 3, "C::C": 3}


def run_on(tmp_path, files):
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    subprocess.run(["git", "-C", str(tmp_path), "add", "."], check=True)
    return subprocess.run([sys.executable, function_lengths.__file__, "--root", str(tmp_path)],
                          capture_output=True, text=True)


def long_body(n, indent="  "):
    return "".join(f"{indent}x = {i}\n" for i in range(n))


def test_a_long_function_fails_until_it_has_a_reason(tmp_path):
    body = "".join(f"  f({i});\n" for i in range(80))
    python = "def g():\n" + long_body(80, "    ")
    result = run_on(tmp_path, {"a.cc": "void F() {\n" + body + "}\n",
                               "tests/b.py": python, "other/c.py": python})
    assert result.returncode == 1
    assert "a.cc:1: F: 82 lines" in result.stdout
    assert "tests/b.py:1: g: 81 lines" in result.stdout
    assert "other/c.py" not in result.stdout
    result = run_on(tmp_path, {"a.cc": "// Long: a table.\nvoid F() {\n" + body + "}\n",
                               "tests/b.py": "# Long: a table.\n" + python})
    assert result.returncode == 0, result.stdout
    assert result.stdout == ""


def test_eighty_lines_pass(tmp_path):
    body = "".join(f"  f({i});\n" for i in range(78))
    result = run_on(tmp_path, {"a.cc": "void F() {\n" + body + "}\n",
                               "tests/b.py": "def g():\n" + long_body(79, "    ")})
    assert result.returncode == 0, result.stdout
