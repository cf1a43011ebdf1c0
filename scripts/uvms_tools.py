"""Helpers shared by the Python tools in scripts/ (a module, not a script).

    import uvms_tools   # from a script in scripts/, or with scripts/ on sys.path

- DOF_NAMES, DOF_UNITS, DOF_SYMBOLS, XI_COLUMNS: the 8 degrees of freedom xi = (x, y, z, phi,
  theta, psi, q1, q2) and their trace column stems; TAU_COLUMNS, TAU_UNITS, TAU_TEXT, TAU_TEX:
  the 8 inputs tau = (Fx, Fy, Fz, Wx, Wy, Wz, tau1, tau2), their trace columns and labels.
- read_trace: the columns of a trace CSV (`uvmsbench simulate --trace`).
- splice_markers, write_between_markers, write_atomic: rewrite what lies between
  `<!-- name:begin -->` and `<!-- name:end -->` in a Markdown file, and write any text file
  atomically (a temporary file in the same folder, then os.replace).
- load_json, collect, load_tables: the result and tune tables of a folder.
- with_fallback: a table's columns, an older table's metric in place of one it lacks.

Standard library only; read_trace(path, arrays=True) imports numpy when asked. A script that
imports this module sets sys.dont_write_bytecode first, so that no __pycache__ is written into
the source tree.
"""

import csv
import json
import os
import tempfile

# --- the 8 degrees of freedom and the 8 inputs -------------------------------------------------
#
# The trace columns (the C++ WriteTraceCsv) are built from these: "x_m" ... "q2_rad" (XI_COLUMNS)
# for the state, "d_" + c for the reference, "e_" + c for the error, "s_" + c + "_per_s" for the
# sliding variable; "tau_Fx_N" ... "tau_tau2_N_m" (TAU_COLUMNS) for the inputs.

DOF_NAMES = ["x", "y", "z", "phi", "theta", "psi", "q1", "q2"]
DOF_UNITS = ["m", "m", "m", "rad", "rad", "rad", "rad", "rad"]
DOF_SYMBOLS = ["x", "y", "z", "φ", "θ", "ψ", "q₁", "q₂"]  # in figure labels
XI_COLUMNS = [f"{name}_{unit}" for name, unit in zip(DOF_NAMES, DOF_UNITS)]

TAU_NAMES = ["Fx", "Fy", "Fz", "Wx", "Wy", "Wz", "tau1", "tau2"]
TAU_UNITS = ["N", "N", "N", "N m", "N m", "N m", "N m", "N m"]
TAU_TEXT = ["F_x", "F_y", "F_z", "W_x", "W_y", "W_z", "τ_1", "τ_2"]  # in Markdown
TAU_TEX = ["F_x", "F_y", "F_z", "W_x", "W_y", "W_z", r"\tau_1", r"\tau_2"]  # matplotlib mathtext
TAU_COLUMNS = [f"tau_{name}_{unit.replace(' ', '_')}" for name, unit in zip(TAU_NAMES, TAU_UNITS)]


# --- traces ------------------------------------------------------------------------------------

def read_trace(path, arrays=False):
    """{column: values} of a trace CSV (a header row of column names, then one row of numbers
    per sample, as `uvmsbench simulate --trace` writes it): lists of floats, or with arrays=True
    the columns of one numpy array (numpy.loadtxt, the same values). Raises OSError, or
    ValueError naming the file when it has no header, a row of another length than the header
    or a cell that is not a number."""
    with open(path, encoding="utf-8", newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            raise ValueError(f"{path}: no header row")
        if arrays:
            import numpy  # only here: the README and gain scripts use the standard library alone

            data = numpy.loadtxt(f, delimiter=",", ndmin=2)
            if data.shape[1] != len(header):
                raise ValueError(f"{path}: {data.shape[1]} columns, header names {len(header)}")
            return {name: data[:, i] for i, name in enumerate(header)}
        columns = [[] for _ in header]
        for row in reader:
            if not row:
                continue
            if len(row) != len(header):
                raise ValueError(f"{path}:{reader.line_num}: {len(row)} values, header names "
                                 f"{len(header)}")
            try:
                for column, value in zip(columns, row):
                    column.append(float(value))
            except ValueError as e:
                raise ValueError(f"{path}:{reader.line_num}: {e}") from e
    return dict(zip(header, columns))


# --- writing files -------------------------------------------------------------------------------

class MarkerError(ValueError):
    """A file's begin/end markers are missing, alone or in the wrong order."""


def markers(name):
    """The pair ("<!-- name:begin -->", "<!-- name:end -->")."""
    return f"<!-- {name}:begin -->", f"<!-- {name}:end -->"


def splice_markers(text, name, body, heading=None):
    """`text` with what lies between its first <!-- name:begin --> and the <!-- name:end -->
    after it replaced by `body` (the markers kept: begin + body + end; the rest of the text
    untouched). Without either marker: with a `heading` (e.g. "## Results"), a section holding
    the heading and the markers appended after one blank line; without, MarkerError. One marker
    alone, or the end before the begin: MarkerError."""
    begin, end = markers(name)
    b, e = text.find(begin), text.find(end)
    if b >= 0 and e > b:
        return text[:b] + begin + body + end + text[e + len(end):]
    if b >= 0 or e >= 0:
        raise MarkerError(f"only one of the markers {begin} and {end}, or in the wrong order")
    if heading is None:
        raise MarkerError(f"no {begin} ... {end} markers")
    return text.rstrip("\n") + "\n\n" + heading + "\n\n" + begin + body + end + "\n"


def write_atomic(path, text):
    """Writes `text` (UTF-8, "\\n" line ends) to `path` through a temporary file in the same
    folder, renamed over it with os.replace: a reader sees the old file or the new one, never a
    part of either, and on any failure the temporary file is removed and `path` left as it was.
    An existing file keeps its permissions (a new one gets 0666 less the umask); a symbolic link
    is followed, so that the file it names is replaced."""
    target = os.path.realpath(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(target)}.", suffix=".tmp",
                               dir=os.path.dirname(target))
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, _mode_of(target))
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _mode_of(path):
    """The permission bits `path` has, or those open() would give a new file."""
    try:
        return os.stat(path).st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def write_between_markers(path, name, body, heading=None):
    """Rewrites the file `path` through splice_markers(its text, name, body, heading), atomically
    (write_atomic). MarkerError (its message starting with the path) if the markers are not
    right; the file is then left as it was."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        updated = splice_markers(text, name, body, heading)
    except MarkerError as e:
        raise MarkerError(f"{path}: {e}") from e
    write_atomic(path, updated)


# --- result and tune tables --------------------------------------------------------------------

def reject_constant(name):
    raise ValueError(f"{name} is not JSON (a non-finite number must be written as null)")


def load_json(path):
    """The JSON document in `path`; NaN and Infinity are refused (ValueError)."""
    with open(path, encoding="utf-8") as f:
        return json.load(f, parse_constant=reject_constant)


def collect(paths):
    """The files named by `paths`: a folder gives its *.json files (not *.schema.json, not
    recursive) in sorted order, a file itself; FileNotFoundError for anything else."""
    files = []
    for p in paths:
        if os.path.isdir(p):
            files += [os.path.join(p, n) for n in sorted(os.listdir(p))
                      if n.endswith(".json") and not n.endswith(".schema.json")
                      and os.path.isfile(os.path.join(p, n))]
        elif os.path.isfile(p):
            files.append(p)
        else:
            raise FileNotFoundError(p)
    return files


def load_tables(folder, warn=None):
    """The tables of folder/*.json (not *.schema.json), in sorted order, for the plotting and
    README scripts: ({study name: (path, result table)}, [(path, tune table)]). Files that are
    not JSON or name another schema are skipped, each reported through warn(message)."""
    results, tunes = {}, []
    for path in collect([folder]) if os.path.isdir(folder) else []:
        try:
            doc = load_json(path)
        except (OSError, ValueError) as e:
            if warn:
                warn(f"{path}: skipped, not readable JSON ({e})")
            continue
        table = doc.get("schema") if isinstance(doc, dict) else None
        if table == "uvmsbench.result/1":
            results[doc["study"]["name"]] = (path, doc)
        elif table == "uvmsbench.tune/1":
            tunes.append((path, doc))
        elif warn:
            warn(f"{path}: skipped, schema {table!r}")
    return results, tunes


def iter_rows(doc, path, metrics=None):
    """The rows of result table `doc` (read from `path`), one at a time: its "trials", or the
    lines of the JSON Lines file its "trials_file" names (written by `uvmsbench run --rows`,
    relative to the table's folder), read lazily so that a large campaign is never held whole.
    With `metrics` (names), each row keeps only those of its metrics."""
    keep = None if metrics is None else set(metrics)

    def trimmed(row):
        if keep is not None:
            row["metrics"] = {k: v for k, v in row["metrics"].items() if k in keep}
        return row

    if "trials_file" not in doc:
        for row in doc["trials"]:
            yield trimmed(dict(row)) if keep is not None else row
        return
    rows_path = os.path.join(os.path.dirname(path), doc["trials_file"]["path"])
    with open(rows_path, encoding="utf-8") as f:
        header = json.loads(f.readline(), parse_constant=reject_constant)
        if header.get("schema") != "uvmsbench.rows/1":
            raise ValueError(f"{rows_path}: line 1: not a uvmsbench.rows/1 header")
        for number, line in enumerate(f, start=2):
            try:
                row = json.loads(line, parse_constant=reject_constant)
            except RecursionError:
                # Python's json recurses: a line nested thousands deep is refused, not a traceback.
                raise ValueError(f"{rows_path}: line {number}: nested too deeply: expected at "
                                 "most 64 levels of nested arrays/objects") from None
            yield trimmed(row)


def with_fallback(doc, columns, fallback):
    """columns [(metric, heading)], each metric that no controller of the table has replaced by
    fallback[metric] if there is one (an older table's effort_N2_s for mean_square_input_N2)."""
    out = []
    for metric, head in columns:
        if metric in fallback and not any(metric in c["statistics"] for c in doc["controllers"]):
            metric, head = fallback[metric]
        out.append((metric, head))
    return out
