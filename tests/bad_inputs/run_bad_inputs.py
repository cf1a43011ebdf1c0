#!/usr/bin/env python3
"""Runs the bad-input corpus (issue 11): each cases/*.case file is one command of `uvmsbench`
with its input files, the exit code it must end with and the exact line it must print.

A case file is plain text:

    # What the case shows (comment lines start with '#').
    args: run {tmp}/study.json --out {tmp}/out.json
    exit: 2
    stderr: uvmsbench: {tmp}/study.json: /: [1,2,3]: expected an object
    --- study.json
    [1, 2, 3]

Keys before the first '---' line:
  args:          the arguments, split like a shell would (shlex)
  exit:          the exit code
  stderr:        the exact line on stderr (without its newline)
  stderr-regex:  instead of stderr, a regular expression the whole line must match, for text
                 the system writes (dlopen's message); placeholders are inserted escaped
  stdout-regex:  a regular expression stdout must contain (cases that must succeed)
  env:           NAME=VALUE added to the environment (repeatable)
  mkdir:         a directory to create under {tmp} (repeatable)
Each '--- NAME' line starts an input file written under {tmp}; its content runs to the next
'---' line or the end, every line ending in a newline. '--- NAME (no newline)' drops the last
newline and '--- NAME (empty)' writes an empty file.

Placeholders, replaced in args, env, expected text and file contents: {tmp} (the case's
temporary directory), {source} (the source tree), {plugin} (the example controller plugin).

Each run is checked for: the exit code; exactly one line on stderr when the exit code is not 0;
that line; and, when refused, that no file appeared under {tmp} (nothing was written).
"""
import argparse
import os
import re
import shlex
import subprocess
import sys
import tempfile

TIMEOUT_S = 60


class Case:
    def __init__(self, path):
        self.path = path
        self.name = os.path.splitext(os.path.basename(path))[0]
        self.fields = {}
        self.env = []
        self.dirs = []
        self.files = []  # (name, text)
        current = None
        lines = []
        with open(path, encoding="utf-8") as f:
            for raw in f.read().splitlines():
                if raw.startswith("---"):
                    self._end_file(current, lines)
                    current, lines = raw[3:].strip(), []
                elif current is not None:
                    lines.append(raw)
                elif raw.startswith("#") or not raw.strip():
                    continue
                else:
                    key, sep, value = raw.partition(":")
                    if not sep:
                        raise ValueError(f"{path}: not 'key: value': {raw!r}")
                    key, value = key.strip(), value.strip()
                    if key == "env":
                        self.env.append(value)
                    elif key == "mkdir":
                        self.dirs.append(value)
                    elif key in ("args", "exit", "stderr", "stderr-regex", "stdout-regex"):
                        self.fields[key] = value
                    else:
                        raise ValueError(f"{path}: unknown key {key!r}")
        self._end_file(current, lines)
        for key in ("args", "exit"):
            if key not in self.fields:
                raise ValueError(f"{path}: no {key}:")
        if self.fields["exit"] != "0" and ("stderr" in self.fields) == ("stderr-regex" in self.fields):
            raise ValueError(f"{path}: exactly one of stderr: and stderr-regex: is needed")

    def _end_file(self, header, lines):
        if header is None:
            return
        name, _, mode = header.partition(" ")
        if mode == "(empty)":
            text = ""
        elif mode == "(no newline)":
            text = "\n".join(lines)
        elif mode == "":
            text = "".join(line + "\n" for line in lines)
        else:
            raise ValueError(f"{self.path}: unknown file mode {mode!r}")
        self.files.append((name, text))


def substitute(text, places, escape=False):
    for key, value in places.items():
        text = text.replace("{" + key + "}", re.escape(value) if escape else value)
    return text


def listing(root):
    out = set()
    for folder, dirs, files in os.walk(root):
        for name in dirs + files:
            out.add(os.path.relpath(os.path.join(folder, name), root))
    return out


def run_case(case, binary, places):
    """Returns the list of problems (empty when the case passes)."""
    with tempfile.TemporaryDirectory(prefix=f"bad_{case.name}_") as tmp:
        places = dict(places, tmp=tmp)
        for d in case.dirs:
            os.makedirs(os.path.join(tmp, substitute(d, places)), exist_ok=True)
        for name, text in case.files:
            path = os.path.join(tmp, name)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(substitute(text, places))
        env = dict(os.environ)
        for assignment in case.env:
            key, _, value = substitute(assignment, places).partition("=")
            env[key] = value
        before = listing(tmp)
        args = [substitute(a, places) for a in shlex.split(case.fields["args"])]
        try:
            proc = subprocess.run([binary, *args], capture_output=True, text=True, env=env,
                                  timeout=TIMEOUT_S, cwd=tmp)
        except subprocess.TimeoutExpired:
            return [f"no answer within {TIMEOUT_S} s"]
        problems = []
        want_exit = int(case.fields["exit"])
        if proc.returncode != want_exit:
            problems.append(f"exit {proc.returncode}, expected {want_exit}")
        lines = proc.stderr.split("\n")
        if want_exit != 0:
            if len(lines) != 2 or lines[1] != "":
                problems.append(f"stderr is {len(proc.stderr.splitlines())} lines, expected one")
            line = lines[0]
            if "stderr" in case.fields:
                want = substitute(case.fields["stderr"], places)
                if line != want:
                    problems.append(f"stderr:\n    got:      {line}\n    expected: {want}")
            else:
                pattern = substitute(case.fields["stderr-regex"], places, escape=True)
                if not re.fullmatch(pattern, line):
                    problems.append(f"stderr:\n    got:     {line}\n    pattern: {pattern}")
            created = listing(tmp) - before
            if created:
                problems.append(f"refused, yet wrote {sorted(created)}")
        if "stdout-regex" in case.fields:
            pattern = substitute(case.fields["stdout-regex"], places, escape=True)
            if not re.search(pattern, proc.stdout):
                problems.append(f"stdout does not match {pattern!r}: {proc.stdout[-500:]!r}")
        if problems and want_exit == 0:
            problems.append(f"stderr: {proc.stderr[-1000:]}")
        return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--plugin", default="",
                        help="the example controller plugin; cases using {plugin} are skipped "
                        "without it")
    parser.add_argument("cases", nargs="+", help="case files, or folders of them")
    a = parser.parse_args()
    paths = []
    for p in a.cases:
        if os.path.isdir(p):
            paths += sorted(os.path.join(p, n) for n in os.listdir(p) if n.endswith(".case"))
        else:
            paths.append(p)
    places = {"source": os.path.abspath(a.source), "plugin": a.plugin}
    failed = skipped = 0
    for path in paths:
        case = Case(path)
        if "{plugin}" in open(path, encoding="utf-8").read() and not a.plugin:
            print(f"SKIP {case.name}: no --plugin")
            skipped += 1
            continue
        problems = run_case(case, os.path.abspath(a.binary), places)
        if problems:
            failed += 1
            print(f"FAIL {case.name} ({path})")
            for p in problems:
                print("  " + p)
        else:
            print(f"ok   {case.name}")
    print(f"{len(paths) - failed - skipped} of {len(paths)} cases pass, {skipped} skipped")
    if failed:
        return 1
    # 77: CTest's SKIP_RETURN_CODE, when nothing ran.
    return 77 if skipped == len(paths) else 0


if __name__ == "__main__":
    sys.exit(main())
