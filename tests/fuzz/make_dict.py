#!/usr/bin/env python3
"""Writes the libFuzzer dictionaries (-dict) of the three fuzz targets: study.dict, tune.dict and
model.dict beside this script.

Each holds the words of its format, quoted as JSON strings: the key and enum literals of the
parsers' sources (the JsonReader key tables, the parameter, integrator and metric names) and
every key and short string value of the target's seed corpus, plus the JSON tokens that reach
the reader's edge cases (numbers out of double range, lone surrogates). With them libFuzzer's
byte mutations insert a whole valid key instead of guessing it a character at a time.

  tests/fuzz/make_dict.py            rewrite the committed dictionaries
  tests/fuzz/make_dict.py --out DIR  write them to DIR (scripts/fuzz.sh, always current)
  tests/fuzz/make_dict.py --check    exit 1 when a committed dictionary is not current
"""

import argparse
import json
import pathlib
import re
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent

# The sources whose string literals are the vocabulary of each format. A tune file names a study
# and overrides its keys, so it takes the study's words as well.
STUDY_SOURCES = [
    "studies/simulation/study.cc",
    "studies/reference/trajectory.cc",
    "integrators/plant_integrator.cc",
    "plant/ocean_current.cc",
    "studies/analysis/metrics.cc",
    "controllers/*.cc",
    "controllers/*.h",
]
SOURCES = {
    "model": ["plant/model_parameters.cc"],
    "study": STUDY_SOURCES,
    "tune": ["studies/tuning/*.cc", "studies/analysis/metric_names.cc"] + STUDY_SOURCES,
}

# Tokens no document written back by the structure-aware mutator holds.
JSON_TOKENS = [
    "{", "}", "[", "]", ":", ",", "null", "true", "false", "-0", "0.0", "1e999", "-1e999",
    "1e-400", "18446744073709551616", "-9223372036854775809", "NaN", "Infinity", "\"\\u0000\"",
    "\"\\ud800\"", "\"\\uDFFF\"", "/*", "//",
]
# Runs of nesting (issue 28: 100,000 nested arrays crashed the program; the readers refuse more
# than kMaxJsonDepth = 64 levels, common/json_reader.h). libFuzzer keeps dictionary words of at
# most 64 bytes, so one insertion into any array or object passes the limit, and a few reach the
# depths at which a reader without it would overflow the stack.
NESTING_TOKENS = ["[" * 64, "]" * 64, "{\"a\":" * 12, "}" * 64, "[{\"a\":" * 9, "[[[[[[[[", "]]]]]]]]"]

STRING_LITERAL = re.compile(r'"((?:[^"\\\n]|\\.)*)"')
# A key, an enum value or a unit: identifier-like words, at most three of them.
WORD = re.compile(r"[A-Za-z0-9_./^|+-]+(?: [A-Za-z0-9_./^|+-]+){0,2}")


def source_words(patterns):
    words = set()
    for pattern in patterns:
        for path in sorted(ROOT.glob(pattern)):
            for literal in STRING_LITERAL.findall(path.read_text(encoding="utf-8")):
                # JSON pointers and command-line flags are message text, not words of a file.
                if 1 <= len(literal) <= 40 and WORD.fullmatch(literal) and literal[0] not in "/-":
                    words.add(literal)
    return words


def corpus_words(target):
    words = set()

    def walk(node):
        if isinstance(node, dict):
            for key, value in node.items():
                words.add(key)
                walk(value)
        elif isinstance(node, list):
            for element in node:
                walk(element)
        elif isinstance(node, str) and len(node) <= 40:
            words.add(node)

    for path in sorted((HERE / "corpus" / target).iterdir()):
        try:
            walk(json.loads(path.read_text(encoding="utf-8")))
        except (ValueError, UnicodeDecodeError):
            pass  # the malformed seeds add no words
    return words


def escape(token):
    """A libFuzzer dictionary value: printable ASCII, with \\, " and the rest as \\xNN."""
    out = []
    for byte in token.encode("utf-8"):
        ch = chr(byte)
        if ch in '\\"':
            out.append("\\" + ch)
        elif 0x20 <= byte < 0x7F:
            out.append(ch)
        else:
            out.append(f"\\x{byte:02X}")
    return "".join(out)


def dictionary(target):
    words = sorted(source_words(SOURCES[target]) | corpus_words(target))
    lines = [f"# libFuzzer dictionary of the {target} fuzz target: made by tests/fuzz/make_dict.py,"
             " do not edit."]
    lines += [f'"{escape(token)}"' for token in JSON_TOKENS + NESTING_TOKENS]
    lines += [f'"{escape(json.dumps(word))}"' for word in words]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=HERE)
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    stale = []
    for target in SOURCES:
        text = dictionary(target)
        path = args.out / f"{target}.dict"
        if args.check:
            if not path.exists() or path.read_text(encoding="utf-8") != text:
                stale.append(str(path))
        else:
            args.out.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
    if stale:
        print("not current (run tests/fuzz/make_dict.py): " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
