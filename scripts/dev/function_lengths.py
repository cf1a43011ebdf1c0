#!/usr/bin/env python3
"""Lists every function over 80 lines that has no written reason (issue 28).

A function may stay long with a reason on the line right above it (above its first line: the
template line, the first decorator):

    // Long: a table of 40 cases, one per line; splitting it would scatter them.
    # Long: ...

C++: every tracked *.cc, *.h, *.cpp, *.hpp (outside a git clone: every one). A function is a
brace block at namespace or class scope whose header has a parameter list (functions,
constructors, TEST bodies, PYBIND11_MODULE); comments, string and character literals and
preprocessor lines are blanked first, so a brace in a string does not count. Its length runs
from the header's first line to the closing brace.
Python: every tracked *.py under scripts/, schemas/, tests/ and python/; a function's length is
end_lineno - lineno + 1 of its def (nested functions count on their own as well).

Functions being split on another branch may be listed in function_lengths_pending.txt beside
this file, one "path: name" a line (a moved file matches by its base name).

    scripts/dev/function_lengths.py [--root DIR] [--limit N]

Prints "path:line: name: N lines" for each and exits 1 if there is any, else 0.
"""

import argparse
import ast
import pathlib
import re
import subprocess
import sys

LIMIT = 80
PYTHON_FOLDERS = ("scripts/", "schemas/", "tests/", "python/")
CONTROL = {"if", "for", "while", "switch", "catch", "return", "sizeof", "decltype", "alignof"}
SCOPES = ("namespace", "class", "struct", "union", "enum", "extern")
ACCESS = re.compile(r"^\s*(public|private|protected)\s*:(?!:)")


def blank(text):
    """`text` with comments, literals and preprocessor lines turned into spaces (newlines kept)."""
    out = list(text)
    i, n = 0, len(text)

    def wipe(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            j = i
            while j < n and (text[j] != "\n" or text[j - 1] == "\\"):
                j += 1
            wipe(i, j)
            i = j
            continue
        if c == "\n":
            line_start = True
            i += 1
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            wipe(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            wipe(i, j)
            i = j
        elif text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            open_paren = text.find("(", i + 2)
            delimiter = ")" + text[i + 2 : open_paren] + '"'
            j = text.find(delimiter, open_paren)
            j = n if j < 0 else j + len(delimiter)
            wipe(i + 1, j)
            i = j
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            wipe(i + 1, min(j, n))
            i = j + 1
        else:
            i += 1
    return "".join(out)


def is_code(header):
    """Whether a block with this header is a function body rather than data (`= {`, `x{`)."""
    return "(" in header and not header.endswith("=") and "=" not in header.split("(")[0]


def is_name_end(c):
    return c.isalnum() or c in "_>"


def cxx_functions(text):
    """(first line, last line, name) of every function body at namespace or class scope."""
    code = blank(text)
    line_of = [0] * (len(code) + 1)
    line = 1
    for k, c in enumerate(code):
        line_of[k] = line
        if c == "\n":
            line += 1
    found = []

    def previous_char(k):
        k -= 1
        while k >= 0 and code[k].isspace():
            k -= 1
        return code[k] if k >= 0 else ""

    def matching(k):
        depth = 0
        for j in range(k, len(code)):
            if code[j] == "{":
                depth += 1
            elif code[j] == "}":
                depth -= 1
                if depth == 0:
                    return j
        return len(code) - 1

    def scan(begin, end):
        header_start = begin
        k = begin
        while k < end:
            c = code[k]
            if c in ";}":
                header_start = k + 1
            elif c == "{":
                header = code[header_start:k]
                offset = header_start
                access = ACCESS.match(header)
                if access:
                    offset += access.end()
                    header = header[access.end() :]
                stripped = header.strip()
                words = re.findall(r"[A-Za-z_]\w*", stripped)
                close = matching(k)
                if words and words[0] == "template":
                    words = re.findall(r"[A-Za-z_]\w*", re.sub(r"<[^<>]*>", "", stripped, count=1))
                if not stripped or (words and words[0] in SCOPES and "(" not in stripped):
                    scan(k + 1, close)  # a namespace, class or extern block: look inside
                elif is_code(stripped):
                    if re.search(r"\)\s*:(?!:)", stripped) and is_name_end(previous_char(k)):
                        # A constructor's member initialised with braces: the body comes later.
                        while True:
                            close = matching(k)
                            k = code.find("{", close + 1)
                            if k < 0 or k >= end or previous_char(k) in ")}":
                                break
                        if k < 0 or k >= end:
                            return
                        close = matching(k)
                    first = offset + (len(header) - len(header.lstrip()))
                    name_part = stripped.split("(")[0].split()
                    name = name_part[-1] if name_part else stripped[:40]
                    if name in {"TEST", "TEST_F", "TEST_P", "TYPED_TEST"}:
                        args = stripped.split("(", 1)[1].split(")")[0]
                        name = ".".join(a.strip() for a in args.split(","))
                    if name not in CONTROL:
                        found.append((line_of[first], line_of[close], name))
                # else: an initialiser of data (a table), not code
                k = close
                header_start = k + 1
            k += 1

    scan(0, len(code))
    return found


def python_functions(text, path):
    tree = ast.parse(text, filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            first = min([node.lineno] + [d.lineno for d in node.decorator_list])
            yield first, node.lineno, node.end_lineno, node.name


def tracked(root, patterns):
    """The files git tracks under `root` that match `patterns`; outside a clone, every match."""
    try:
        out = subprocess.run(["git", "ls-files", "--", *patterns], cwd=root, capture_output=True,
                             text=True, check=True).stdout
        return [p for p in out.split("\n") if p]
    except (OSError, subprocess.CalledProcessError):
        found = set()
        for pattern in patterns:
            for path in root.rglob(pattern):
                relative = path.relative_to(root).as_posix()
                if not relative.startswith(("build", ".")):
                    found.add(relative)
        return sorted(found)


def pending(root):
    path = pathlib.Path(__file__).with_name("function_lengths_pending.txt")
    entries = set()
    if path.exists():
        for raw in path.read_text().split("\n"):
            entry = raw.split("#")[0].strip()
            if entry:
                where, _, name = entry.partition(":")
                entries.add((pathlib.PurePosixPath(where.strip()).name, name.strip()))
    return entries


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--root", default=pathlib.Path(__file__).resolve().parents[2])
    parser.add_argument("--limit", type=int, default=LIMIT)
    args = parser.parse_args()
    root = pathlib.Path(args.root)
    allowed = pending(root)
    long_ones = []

    def reasoned(lines, first, marker):
        return first >= 2 and lines[first - 2].strip().startswith(marker + " Long:")

    for path in tracked(root, ["*.cc", "*.h", "*.cpp", "*.hpp"]):
        text = (root / path).read_text()
        lines = text.split("\n")
        for first, last, name in cxx_functions(text):
            length = last - first + 1
            if length > args.limit and not reasoned(lines, first, "//"):
                long_ones.append((path, first, name, length))
    for path in tracked(root, ["*.py"]):
        if not path.startswith(PYTHON_FOLDERS):
            continue
        text = (root / path).read_text()
        lines = text.split("\n")
        for first, def_line, last, name in python_functions(text, path):
            length = last - def_line + 1
            if length > args.limit and not reasoned(lines, first, "#"):
                long_ones.append((path, def_line, name, length))
    status = 0
    for path, line, name, length in sorted(long_ones):
        if (pathlib.PurePosixPath(path).name, name) in allowed:
            print(f"{path}:{line}: {name}: {length} lines (pending, function_lengths_pending.txt)")
            continue
        print(f"{path}:{line}: {name}: {length} lines, over {args.limit} without a '// Long:' "
              "or '# Long:' reason on the line above")
        status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
