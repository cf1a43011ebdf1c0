#!/usr/bin/python3
"""Every fenced code block of README.md and docs/*.md is run or checked, on the built tree.

    code_blocks_test.py --source DIR --build DIR [--python DIR] [--list]

How a block is checked comes from a marker on the line before its fence,
`<!-- doc-test: KIND ARGS -->`, or else from its language:

- `sh`: each command line runs with bash, from a scratch folder laid out as the repository's
  root (symbolic links to the source folders, `build` to the build tree), so that nothing is
  written into the source tree. A line of NOT_RUN (below) is not run, with its reason; a line of
  SHORTENED runs with a shorter study appended (the same command, a fraction of the trials and
  the duration). `uvmsbench summarize` runs once the program has that command.
- `python`: compiled; run from the scratch root when the Python package is built (`--python`).
  README's example is also run, and its result checked, by tests/python/test_readme.py.
- `file PATH`: the block is the file PATH, byte for byte (a C++ block of the example plugin,
  which the build compiles and tests/plugins loads).
- `excerpt PATH`: the block is a run of whole lines of PATH.
- `names PATH`: every name the block declares or calls (`name(`) occurs in PATH (a summary of
  a header's interface).
- `synopsis PROGRAM`: every `--option` of the block is in `PROGRAM --help` (a script, or
  `build/...` a program of the build tree).
- `schema SCHEMA`: the JSON block is valid against schemas/SCHEMA (python3-jsonschema).
- `study-fragment`: the JSON members replace those of studies/paper_helix.json, and
  `uvmsbench simulate` runs the study for a second.
- `model-fragment`: the JSON members replace those of plant/models/bluerov2_alpha5.json, and
  `uvmsbench model --urdf` reads the model.
- `cmake-targets`: every `uvmsbench::NAME` of the block is a target the package exports
  (`uvms_install_library` in a CMakeLists.txt).
- `tree`: every folder the block names (`name/` at the start of a line, indented under its
  parent) exists.
- `refusals BASE [key=value ...]`: each line `FILE: /pointer: value: expected ...` is
  reproduced: BASE (a study or tune file) with the value at the pointer ("missing": deleted) is
  written as FILE and `uvmsbench run` (or `tune`) must exit 2 printing the line ("..." in
  the line stands for any text). A line of another form is noted, not reproduced.
- `not-run REASON`: a script that is not run here, with the reason (a campaign, a profile).
- `illustrative REASON`: not code (equations, a sample of messages or of a file's shape); the
  reason is required.

A block with neither marker nor a checkable language fails, naming its file and line, and so
does an indented code block outside a list (it cannot carry a marker). The
pages' relative links are checked too: each names a file of the repository and, after `#`, a
heading of the page it names (GitHub's anchors), so a moved section cannot leave a dead link.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

FENCE = re.compile(r"^( *)```(\S*)\n(.*?)^\1```\n", re.S | re.M)  # at any indentation (in a list)
MARKER = re.compile(r"<!-- doc-test: (\S+)\s*(.*?) -->\n$")
ROOT_ENTRIES = ["benchmarks", "cmake", "controllers", "integrators", "plant", "python", "results",
                "schemas", "scripts", "studies", "tests", "CMakeLists.txt"]

# Commands that are not run here, and why (each is run elsewhere, or writes outside the tree).
NOT_RUN = [
    (r"^scripts/run_studies\.sh", "the main job, 25 minutes; it regenerates every published table"),
    (r"^scripts/test\.sh", "the whole suite, of which this test is one"),
    (r"^(cmake|cd build|cpack)\b", "builds, installs or packages; CTest runs on a built tree, and "
     "`ctest -L install` installs, packages and builds the plugin out of the tree"),
    (r"^/opt/uvmsbench/|^PYTHONPATH=~/uvms", "an installed uvmsbench; `ctest -L install` runs it "
     "from its own prefix"),
    (r"uvmsbench tune ", "a tuning takes minutes; tests/tuning and tests/cli run `tune` on small "
     "tune files"),
    (r"^build/benchmarks/", "the benchmarks take minutes; scripts/run_studies.sh runs them"),
    (r"scripts/(scaling|plot_scaling)\.py", "the scaling campaign, 6 minutes; results_scaling_smoke "
     "runs its --smoke sweep"),
    (r"scripts/plot_results\.py", "rewrites the published figures; results_tools_smoke runs it on "
     "fixtures"),
    (r"scripts/plot_work_precision\.py", "draws the published figure from the work-precision "
     "tables (scripts/run_performance.sh)"),
    (r"^/usr/bin/python3 scripts/validate_results\.py results$", "a minute; the CTest test "
     "results_schema_published runs this very command"),
    (r"^uptime", "advice on the machine's load"),
    (r"^scripts/benchmark_ratios\.py", "reads the benchmark JSON that the line before writes"),
    (r"^(valgrind|callgrind_annotate) ", "a profile, minutes under valgrind"),
]
# (pattern, what is appended): the same command on a shorter study (2 trials of 2 s, the
# metrics' windows fitted to them).
SHORT = ("--set trials=2 --set duration_s=2 --set metrics.transient_s=0.5 "
         "--set metrics.tracking_duration_s=0 --set metrics.robustness_shift_s=0.5")
SHORTENED = [(r"uvmsbench (run|bounds) studies/compare_current\.json", SHORT),
             (r"uvmsbench simulate studies/paper_helix\.json", SHORT)]


def set_pointer(doc, pointer, value, delete=False):
    """Sets (or deletes) the member at a JSON pointer, creating a missing last key."""
    *parents, last = pointer.strip("/").split("/")
    for key in parents:
        doc = doc[int(key)] if isinstance(doc, list) else doc[key]
    key = int(last) if isinstance(doc, list) else last
    if delete:
        del doc[key]
    else:
        doc[key] = value


def blocks(path):
    """[(line, language, marker kind, marker args, text)] of a Markdown file."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    out = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        before = text[:m.start()].splitlines(keepends=True)
        marker = MARKER.search(before[-1]) if before else None
        kind, args = (marker.group(1).rstrip(":"), marker.group(2)) if marker else (None, "")
        indent = len(m.group(1))
        body = "".join(l[indent:] if l.startswith(m.group(1)) else l.lstrip(" ")
                       for l in m.group(3).splitlines(keepends=True))
        out.append((line, m.group(2), kind, args, body))
    return out


class Checker:
    def __init__(self, source, build, python_dir):
        self.source, self.build, self.python_dir = source, build, python_dir
        self.failures, self.notes, self.counts = [], [], {}
        self.root = tempfile.mkdtemp(prefix="uvms_docs_")
        for name in ROOT_ENTRIES:
            if name != "studies" and os.path.exists(os.path.join(source, name)):
                os.symlink(os.path.join(source, name), os.path.join(self.root, name))
        os.makedirs(os.path.join(self.root, "studies"))  # links, and room for a refused file
        for name in os.listdir(os.path.join(source, "studies")):
            os.symlink(os.path.join(source, "studies", name),
                       os.path.join(self.root, "studies", name))
        os.symlink(build, os.path.join(self.root, "build"))
        self.uvmsbench = os.path.join(build, "studies", "uvmsbench")
        try:
            self.commands = subprocess.run([self.uvmsbench, "--help"], capture_output=True,
                                           text=True).stdout
        except OSError as e:
            self.commands = ""
            self.fail(self.uvmsbench, f"cannot run the built program: {e}")

    def env(self):
        env = dict(os.environ)
        if self.python_dir:
            env["PYTHONPATH"] = self.python_dir
        return env

    def fail(self, where, message):
        self.failures.append(f"{where}: {message}")

    def run(self, where, command, timeout=120):
        p = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", command], cwd=self.root,
                           env=self.env(), capture_output=True, text=True, timeout=timeout)
        if p.returncode != 0:
            self.fail(where, f"`{command}` exited {p.returncode}: {p.stderr.strip()[-600:]}")
        return p

    # --- the kinds -------------------------------------------------------------------------

    def check_sh(self, where, text, _args):
        for line in text.replace("\\\n", " ").splitlines():  # a command continued with \
            command = line.split("  #")[0].strip()
            if not command or command.startswith("#"):
                continue
            if command.startswith("PYTHONPATH=build/python") and not self.python_dir:
                self.notes.append(f"{where}: not run, built without the Python package: {command}")
                continue
            reason = next((why for pattern, why in NOT_RUN if re.search(pattern, command)), None)
            if reason:
                self.notes.append(f"{where}: not run ({reason}): {command}")
                continue
            if re.search(r"uvmsbench summarize ", command) and "summarize" not in self.commands:
                self.notes.append(f"{where}: not run, this uvmsbench has no summarize yet: {command}")
                continue
            if command.startswith("mpirun ") and not shutil.which("mpirun"):
                self.notes.append(f"{where}: not run, no mpirun: {command}")
                continue
            for pattern, extra in SHORTENED:
                if re.search(pattern, command):
                    head, sep, tail = command.partition(" > ")
                    command = f"{head} {extra}{sep}{tail}"
            self.run(where, command)

    def check_python(self, where, text, _args):
        try:
            compile(text, where, "exec")
        except SyntaxError as e:
            self.fail(where, f"does not compile: {e}")
            return
        if where.startswith("README.md:"):
            self.notes.append(f"{where}: compiled; tests/python/test_readme.py runs it and checks "
                              "its result")
            return
        if not self.python_dir:
            self.notes.append(f"{where}: compiled, not run (built without the Python package)")
            return
        p = subprocess.run([sys.executable, "-c", text], cwd=self.root, env=self.env(),
                           capture_output=True, text=True, timeout=240)
        if p.returncode != 0:
            self.fail(where, f"exited {p.returncode}: {p.stderr.strip()[-600:]}")

    def read(self, relative):
        with open(os.path.join(self.source, relative), encoding="utf-8") as f:
            return f.read()

    def check_file(self, where, text, args):
        if text != self.read(args):
            self.fail(where, f"differs from {args}: copy the file into the block again")

    def check_excerpt(self, where, text, args):
        lines = self.read(args).splitlines(keepends=True)
        want = text.splitlines(keepends=True)
        if not any(lines[i:i + len(want)] == want for i in range(len(lines) - len(want) + 1)):
            self.fail(where, f"is not a run of whole lines of {args}")

    def check_names(self, where, text, args):
        header = self.read(args)
        names = set(re.findall(r"\b([A-Za-z_]\w*)\(", text))
        names |= set(re.findall(r"\b(?:struct|class)\s+(\w+)", text))
        names -= {"if", "for", "while", "return", "sizeof", "override"}
        missing = sorted(n for n in names if not re.search(rf"\b{re.escape(n)}\b", header))
        if missing:
            self.fail(where, f"names not in {args}: {', '.join(missing)}")

    def check_synopsis(self, where, text, args):
        program = (os.path.join(self.build, args[len("build/"):]) if args.startswith("build/")
                   else os.path.join(self.source, args))
        p = subprocess.run([program, "--help"], capture_output=True,
                           text=True, env=self.env(), timeout=60)
        options = sorted(set(re.findall(r"--[a-z][\w-]*", text)))
        missing = [o for o in options if o not in p.stdout]
        if p.returncode != 0 or missing:
            self.fail(where, f"`{args} --help` exited {p.returncode}, lacks {missing}")

    def check_schema(self, where, text, args):
        import jsonschema  # python3-jsonschema
        with open(os.path.join(self.source, "schemas", args), encoding="utf-8") as f:
            schema = json.load(f)
        try:
            jsonschema.validate(json.loads(text), schema)
        except (ValueError, jsonschema.ValidationError) as e:
            self.fail(where, f"not valid against schemas/{args}: {str(e).splitlines()[0]}")

    def fragment(self, where, text, base):
        try:
            members = json.loads("{" + text + "}")
        except ValueError as e:
            self.fail(where, f"not JSON members: {e}")
            return None
        with open(os.path.join(self.source, base), encoding="utf-8") as f:
            doc = json.load(f)
        doc.update(members)
        return doc

    def check_study_fragment(self, where, text, _args):
        doc = self.fragment(where, text, "studies/paper_helix.json")
        if doc is None:
            return
        doc["model"] = os.path.join(self.source, "plant", "models", "paper_uvms.json")
        path = os.path.join(self.root, f"study_{len(self.counts)}.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(doc, f)
        self.run(where, f"build/studies/uvmsbench simulate {path} --controller pid {SHORT} "
                        "> /dev/null")

    def check_model_fragment(self, where, text, _args):
        doc = self.fragment(where, text, "plant/models/bluerov2_alpha5.json")
        if doc is None:
            return
        path = os.path.join(self.root, "model_fragment.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(doc, f)
        self.run(where, f"build/studies/uvmsbench model --model {path} --urdf > /dev/null")

    def check_tree(self, where, text, _args):
        parent = ""
        for line in text.splitlines():
            m = re.match(r"^(\s*)([\w.-]+/)(\s|$)", line)
            if not m:
                continue
            path = m.group(2) if not m.group(1) else parent + m.group(2)
            if not m.group(1):
                parent = m.group(2)
            if not os.path.isdir(os.path.join(self.source, path)):
                self.fail(where, f"names {path}, which is not a folder of the repository")

    def check_cmake_targets(self, where, text, _args):
        exported = set()
        for folder, folders, files in os.walk(self.source, followlinks=True):
            folders[:] = [f for f in folders if not f.startswith((".", "build"))]
            if "CMakeLists.txt" in files:
                with open(os.path.join(folder, "CMakeLists.txt"), encoding="utf-8") as f:
                    exported |= set(re.findall(r"^uvms_install_library\(\S+ (\w+)\)", f.read(), re.M))
        missing = sorted(set(re.findall(r"uvmsbench::(\w+)", text)) - exported)
        if missing or not exported:
            self.fail(where, f"uvmsbench::{missing} not exported (uvms_install_library)")

    def check_refusals(self, where, text, args):
        base, *sets = args.split()
        reproduced = 0
        for line in text.splitlines():
            parts = line.split(": ", 3)
            if len(parts) < 4 or not parts[1].startswith("/") or parts[1] == "/" \
                    or not parts[3].startswith("expected"):
                self.notes.append(f"{where}: not reproduced (not FILE: /pointer: value): {line}")
                continue
            target, pointer, value = parts[:3]
            doc = json.loads(self.read(base))
            for assignment in sets:
                key, _, v = assignment.partition("=")
                set_pointer(doc, "/" + key.replace(".", "/"), json.loads(v))
            try:
                set_pointer(doc, pointer, None if value == "missing" else json.loads(value),
                            delete=value == "missing")
            except (ValueError, KeyError, IndexError, TypeError):
                self.notes.append(f"{where}: not reproduced (value or path): {line}")
                continue
            if "model" in doc and not os.path.isabs(doc["model"]):
                doc["model"] = os.path.normpath(os.path.join(self.source, os.path.dirname(base),
                                                             doc["model"]))
            path = os.path.join(self.root, target)
            with open(path, "w", encoding="utf-8") as f:
                json.dump(doc, f)
            command = ([self.uvmsbench, "tune", target, "--out", "tuned.json"]
                       if doc.get("schema") == "uvmsbench.tune/1"
                       else [self.uvmsbench, "run", target, "--out", "table.json"])
            p = subprocess.run(command, cwd=self.root, capture_output=True, text=True, timeout=60)
            os.unlink(path)
            pattern = ".*".join(re.escape(piece) for piece in line.split("..."))
            if p.returncode != 2 or not re.search(pattern, p.stderr):
                self.fail(where, f"{' '.join(command[1:])} exited {p.returncode}, printing "
                          f"{p.stderr.strip()!r}, not {line!r}")
            reproduced += 1
        if not reproduced:
            self.fail(where, "no refusal of the block reproduced")

    def check_not_run(self, where, _text, args):
        if not args:
            self.fail(where, "not-run without a reason")
        self.notes.append(f"{where}: not run ({args})")

    def check_illustrative(self, where, _text, args):
        if not args:
            self.fail(where, "illustrative without a reason")

    def check(self, where, language, kind, args, text):
        kind = kind or {"sh": "sh", "python": "python"}.get(language)
        method = getattr(self, f"check_{kind.replace('-', '_')}", None) if kind else None
        if method is None:
            self.fail(where, f"```{language} block with no doc-test marker: say how it is "
                      "checked (see tests/docs/code_blocks_test.py)")
            return
        self.counts[kind] = self.counts.get(kind, 0) + 1
        method(where, text, args)


def slug(heading):
    """GitHub's anchor of a heading."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def content_indent(line):
    """Where a line's text starts: after a list marker for a list item."""
    m = re.match(r"( *)([-*+]|\d+\.) +", line)
    return len(m.group(0)) if m else len(line) - len(line.lstrip(" "))


def indented_blocks(path):
    """Lines that open an indented code block (Markdown's other code block, which cannot carry a
    marker; in a list, 4 columns past the item's text): each must be a fenced block."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    out, fence = [], None
    for i, line in enumerate(lines):
        stripped = line.lstrip(" ")
        if stripped.startswith("```"):
            fence = None if fence is not None else len(line) - len(stripped)
            continue
        if fence is not None or not stripped or i == 0 or lines[i - 1].strip():
            continue
        previous = next((p for p in reversed(lines[:i]) if p.strip()), None)
        if previous is not None and len(line) - len(stripped) >= content_indent(previous) + 4:
            out.append(i + 1)
    return out


def check_links(source, pages):
    """[(page, link, what is wrong)] of the relative links outside code blocks."""
    texts = {}
    for page in pages:
        with open(os.path.join(source, page), encoding="utf-8") as f:
            texts[page] = re.sub(r"^```.*?^```", "", f.read(), flags=re.S | re.M)
    anchors = {page: {slug(m.group(1)) for m in re.finditer(r"^#+ (.*)$", text, re.M)}
               for page, text in texts.items()}
    bad = []
    for page, text in texts.items():
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            if re.match(r"[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            path = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            if not os.path.exists(os.path.join(source, path)):
                bad.append((page, target, "no such file"))
            elif anchor and path in anchors and anchor not in anchors[path]:
                bad.append((page, target, f"no heading #{anchor} in {path}"))
    return bad


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True)
    parser.add_argument("--build", required=True)
    parser.add_argument("--python", help="the built Python package's folder (build/python)")
    parser.add_argument("--list", action="store_true", help="print every block and its kind")
    args = parser.parse_args()
    source = os.path.abspath(args.source)
    pages = ["README.md"] + sorted(os.path.join("docs", n) for n in os.listdir(
        os.path.join(source, "docs")) if n.endswith(".md"))
    checker = Checker(source, os.path.abspath(args.build), args.python)
    start = time.monotonic()
    try:
        total = 0
        for page in pages:
            for line, language, kind, margs, text in blocks(os.path.join(source, page)):
                total += 1
                if args.list:
                    print(f"{page}:{line}: {language or '-'} {kind or ''} {margs}")
                checker.check(f"{page}:{line}", language, kind, margs, text)
    finally:
        shutil.rmtree(checker.root, ignore_errors=True)
    for page in pages:
        for line in indented_blocks(os.path.join(source, page)):
            checker.fail(f"{page}:{line}", "an indented code block: fence it (```) and mark it")
    for page, target, why in check_links(source, pages):
        checker.fail(page, f"link ({target}): {why}")
    for note in checker.notes:
        print(f"note {note}")
    for failure in checker.failures:
        print(f"FAIL {failure}")
    print(f"{total} blocks in {len(pages)} pages, by kind {dict(sorted(checker.counts.items()))}, "
          f"{len(checker.failures)} failing, {time.monotonic() - start:.1f} s")
    return 1 if checker.failures or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
