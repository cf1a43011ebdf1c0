#!/usr/bin/python3
"""Validates uvmsbench result files against the JSON Schema their "schema" field names.

    validate_results.py [--schemas DIR] [--quiet] PATH [PATH ...]

Each PATH is a folder (every *.json in it, not recursive, except *.schema.json) or a file. The
schemas are the *.schema.json files of --schemas (default: the results/ folder next to this
script); each declares the table it describes through properties.schema.const, e.g.
"uvmsbench.result/1" -> result.schema.json, "uvmsbench.tune/1" -> tune.schema.json.

Besides the schema (structure and types), a result table is checked for consistency the schema
cannot express: one row per (controller, trial), rows in controller then trial order, labels
that exist, failure counts that agree with the rows, statistics for every metric in the rows,
paired differences between known controllers. A tune table's evaluations and indices are
checked likewise.

Exit codes: 0 every file valid, 1 some file invalid (each error on stderr as
"FILE: /json/pointer: message"), 2 bad usage or a broken schema. Deterministic: files in sorted
order, errors in document order. Standard library only (python3 from Debian).

The schema language is the subset of JSON Schema draft 2020-12 below; a schema using any other
keyword is refused (exit 2) rather than silently half-checked.
"""

import argparse
import json
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from uvms_tools import collect, load_json  # noqa: E402

MAX_ERRORS_PER_FILE = 25

SUPPORTED_KEYWORDS = {
    # annotations
    "$schema", "$id", "$comment", "title", "description", "examples", "default",
    # structure
    "$defs", "$ref",
    # any instance
    "type", "enum", "const", "anyOf", "oneOf", "allOf", "not", "if", "then", "else",
    # objects
    "properties", "required", "additionalProperties", "patternProperties", "propertyNames",
    "minProperties",
    # arrays
    "items", "prefixItems", "minItems", "maxItems", "uniqueItems",
    # numbers
    "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum",
    # strings
    "minLength", "maxLength", "pattern",
}

TYPE_NAMES = ("null", "boolean", "object", "array", "number", "integer", "string")


class SchemaError(Exception):
    """The schema itself is broken (unknown keyword, bad $ref)."""


def pointer(path):
    """JSON Pointer (RFC 6901) of a path given as a tuple of keys and indices."""
    if not path:
        return "/"
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in path)


# Python type -> JSON Schema type, bool before int (a bool is an int in Python).
JSON_TYPES = ((type(None), "null"), (bool, "boolean"), (dict, "object"), (list, "array"),
              (int, "integer"), (float, "number"), (str, "string"))


def json_type(value):
    for python_type, name in JSON_TYPES:
        if isinstance(value, python_type):
            return name
    return type(value).__name__


def is_type(value, name):
    actual = json_type(value)
    if name == "number":
        return actual in ("number", "integer")
    if name == "integer":
        return actual == "integer" or (actual == "number" and value.is_integer())
    return actual == name


def describe(value):
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= 60 else text[:57] + "..."


def json_equal(a, b):
    """Equality as JSON means it: 1 == 1.0, but true != 1."""
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a == b
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(json_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(json_equal(a[k], b[k]) for k in a)
    return type(a) is type(b) and a == b


class Validator:
    """Validates instances against one schema document (its $defs reachable through $ref)."""

    def __init__(self, schema, name, documents=None):
        """`documents`: {file name: schema} of the folder, for references "other.schema.json#/..."."""
        self.root = schema
        self.name = name
        self.documents = dict(documents or {})
        self.documents.setdefault(os.path.basename(name), schema)
        self._patterns = {}
        self._resolved = {}
        self._checked = set()
        self.check_schema(schema, (), schema)

    # --- the schema ------------------------------------------------------------------------

    def check_schema(self, schema, path, doc):
        if isinstance(schema, bool):
            return
        if id(schema) in self._checked:
            return
        self._checked.add(id(schema))
        if not isinstance(schema, dict):
            raise SchemaError(f"{self.name}: {pointer(path)}: a schema must be an object or a boolean")
        unknown = sorted(set(schema) - SUPPORTED_KEYWORDS)
        if unknown:
            raise SchemaError(f"{self.name}: {pointer(path)}: unsupported keyword(s) {', '.join(unknown)}")
        types = schema.get("type")
        if types is not None:
            for t in types if isinstance(types, list) else [types]:
                if t not in TYPE_NAMES:
                    raise SchemaError(f"{self.name}: {pointer(path + ('type',))}: unknown type {t!r}")
        if "$ref" in schema:
            target, target_doc = self.resolve(schema["$ref"], doc, path)
            self.check_schema(target, ("$ref", schema["$ref"]), target_doc)
        for key in ("properties", "patternProperties", "$defs"):
            for name, sub in schema.get(key, {}).items():
                if key == "patternProperties":
                    self.regex(name)
                self.check_schema(sub, path + (key, name), doc)
        for key in ("additionalProperties", "items", "propertyNames", "not", "if", "then", "else"):
            if key in schema:
                self.check_schema(schema[key], path + (key,), doc)
        for key in ("anyOf", "oneOf", "allOf", "prefixItems"):
            for i, sub in enumerate(schema.get(key, [])):
                self.check_schema(sub, path + (key, i), doc)
        if "pattern" in schema:
            self.regex(schema["pattern"])

    def resolve(self, ref, doc, path=()):
        """(sub-schema, its document) of "#/json/pointer" or "file.schema.json#/json/pointer"."""
        key = (ref, id(doc))
        if key not in self._resolved:
            self._resolved[key] = self._resolve(ref, doc, path)
        return self._resolved[key]

    def _resolve(self, ref, doc, path):
        file_part, _, fragment = ref.partition("#")
        if file_part:
            if file_part not in self.documents:
                raise SchemaError(f"{self.name}: {pointer(path)}: $ref {ref!r}: no schema file "
                                  f"{file_part!r} beside this one")
            doc = self.documents[file_part]
        if fragment and not fragment.startswith("/"):
            raise SchemaError(f"{self.name}: {pointer(path)}: $ref {ref!r}: only JSON-pointer fragments are supported")
        node = doc
        for part in fragment[1:].split("/") if fragment else []:
            part = part.replace("~1", "/").replace("~0", "~")
            if not isinstance(node, dict) or part not in node:
                raise SchemaError(f"{self.name}: {pointer(path)}: $ref {ref!r} points nowhere")
            node = node[part]
        return node, doc

    def regex(self, pattern):
        compiled = self._patterns.get(pattern)
        if compiled is None:
            compiled = self._patterns[pattern] = re.compile(pattern)
        return compiled

    # --- instances --------------------------------------------------------------------------

    def errors(self, instance, schema=None, path=(), doc=None):
        """Every error as (path tuple, message), in document order."""
        out = []
        if schema is None:
            schema, doc = self.root, self.root
        self._validate(instance, schema, doc, path, out)
        return out

    def _validate(self, value, schema, doc, path, out):
        if schema is True:
            return
        if schema is False:
            out.append((path, "is not allowed here"))
            return
        if "$ref" in schema:
            target, target_doc = self.resolve(schema["$ref"], doc)
            self._validate(value, target, target_doc, path, out)
        types = schema.get("type")
        if types is not None:
            names = types if isinstance(types, list) else [types]
            if not any(is_type(value, t) for t in names):
                out.append((path, f"expected {' or '.join(names)}, got {json_type(value)} {describe(value)}"))
                return
        if "const" in schema and not json_equal(value, schema["const"]):
            out.append((path, f"expected {describe(schema['const'])}, got {describe(value)}"))
        if "enum" in schema and not any(json_equal(value, e) for e in schema["enum"]):
            choices = ", ".join(describe(e) for e in schema["enum"])
            out.append((path, f"expected one of {choices}, got {describe(value)}"))
        for sub in schema.get("allOf", []):
            self._validate(value, sub, doc, path, out)
        if "anyOf" in schema:
            branches = [self.errors(value, sub, path, doc) for sub in schema["anyOf"]]
            if all(branches):
                out.append((path, "matches none of the alternatives: "
                            + " | ".join(self._summary(b) for b in branches)))
        if "oneOf" in schema:
            branches = [self.errors(value, sub, path, doc) for sub in schema["oneOf"]]
            matched = sum(1 for b in branches if not b)
            if matched == 0:
                out.append((path, "matches none of the alternatives: "
                            + " | ".join(self._summary(b) for b in branches)))
            elif matched > 1:
                out.append((path, f"matches {matched} alternatives of oneOf, exactly one expected"))
        if "not" in schema and not self.errors(value, schema["not"], path, doc):
            out.append((path, "matches a schema it must not match"))
        if "if" in schema:
            branch = "then" if not self.errors(value, schema["if"], path, doc) else "else"
            if branch in schema:
                self._validate(value, schema[branch], doc, path, out)

        if isinstance(value, dict):
            self._object(value, schema, doc, path, out)
        elif isinstance(value, list):
            self._array(value, schema, doc, path, out)
        elif isinstance(value, str):
            if "minLength" in schema and len(value) < schema["minLength"]:
                out.append((path, f"string shorter than {schema['minLength']} characters"))
            if "maxLength" in schema and len(value) > schema["maxLength"]:
                out.append((path, f"string longer than {schema['maxLength']} characters"))
            if "pattern" in schema and not self.regex(schema["pattern"]).search(value):
                out.append((path, f"{describe(value)} does not match /{schema['pattern']}/"))
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            if "minimum" in schema and value < schema["minimum"]:
                out.append((path, f"{value!r} is below the minimum {schema['minimum']!r}"))
            if "maximum" in schema and value > schema["maximum"]:
                out.append((path, f"{value!r} is above the maximum {schema['maximum']!r}"))
            if "exclusiveMinimum" in schema and value <= schema["exclusiveMinimum"]:
                out.append((path, f"{value!r} is not above {schema['exclusiveMinimum']!r}"))
            if "exclusiveMaximum" in schema and value >= schema["exclusiveMaximum"]:
                out.append((path, f"{value!r} is not below {schema['exclusiveMaximum']!r}"))

    @staticmethod
    def _summary(errors):
        path, message = errors[0]
        return f"{pointer(path)}: {message}"

    def _object(self, value, schema, doc, path, out):
        for name in schema.get("required", []):
            if name not in value:
                out.append((path, f"missing required key {name!r}"))
        if "minProperties" in schema and len(value) < schema["minProperties"]:
            out.append((path, f"fewer than {schema['minProperties']} keys"))
        properties = schema.get("properties", {})
        patterns = schema.get("patternProperties", {})
        additional = schema.get("additionalProperties", True)
        names = schema.get("propertyNames")
        for key, item in value.items():
            child = path + (key,)
            if names is not None:
                for _, message in self.errors(key, names, child, doc):
                    out.append((child, f"key {key!r}: {message}"))
            matched = False
            if key in properties:
                matched = True
                self._validate(item, properties[key], doc, child, out)
            for pattern, sub in patterns.items():
                if self.regex(pattern).search(key):
                    matched = True
                    self._validate(item, sub, doc, child, out)
            if not matched:
                if additional is False:
                    out.append((child, "unexpected key (not in the schema)"))
                elif additional is not True:
                    self._validate(item, additional, doc, child, out)

    def _array(self, value, schema, doc, path, out):
        if "minItems" in schema and len(value) < schema["minItems"]:
            out.append((path, f"expected at least {schema['minItems']} items, got {len(value)}"))
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            out.append((path, f"expected at most {schema['maxItems']} items, got {len(value)}"))
        prefix = schema.get("prefixItems", [])
        for i, sub in enumerate(prefix[: len(value)]):
            self._validate(value[i], sub, doc, path + (i,), out)
        if "items" in schema:
            for i in range(len(prefix), len(value)):
                self._validate(value[i], schema["items"], doc, path + (i,), out)
        if schema.get("uniqueItems"):
            seen = set()
            for i, item in enumerate(value):
                key = json.dumps(item, sort_keys=True)
                if key in seen:
                    out.append((path + (i,), "repeats an earlier item (items must be unique)"))
                seen.add(key)


# --- consistency checks the schema cannot express ------------------------------------------------

def check_incomplete_result(doc):
    """An interrupted run's table: its rows are distinct (controller, trial) pairs of the study, in
    table order, as many as its progress says."""
    out = []
    study = doc["study"]
    labels = [c["label"] for c in study["controllers"]]
    first, trials = study.get("first_trial", 0), study["trials"]
    keys = []
    for i, row in enumerate(doc["trials"]):
        if row["controller"] not in labels or not first <= row["trial"] < first + trials:
            out.append((("trials", i), f"({row['controller']!r}, trial {row['trial']}) is not a "
                        "trial of the study"))
            return out
        keys.append((labels.index(row["controller"]), row["trial"]))
    if keys != sorted(set(keys)):
        out.append((("trials",), "rows repeat or are not in controller, then trial order"))
    progress = doc["progress"]
    if progress["trials_finished"] != len(keys):
        out.append((("progress", "trials_finished"),
                    f"{progress['trials_finished']}, but the table has {len(keys)} rows"))
    if progress["trials_total"] != len(labels) * trials:
        out.append((("progress", "trials_total"), f"{progress['trials_total']}, the study has "
                    f"{len(labels)} controllers x {trials} trials"))
    return out


def check_result_consistency(doc):
    """Cross-checks of a uvmsbench.result/1 table; (path, message) pairs."""
    if doc.get("complete") is False:
        return check_incomplete_result(doc)
    out = []
    study = doc["study"]
    labels = [c["label"] for c in doc["controllers"]]
    study_labels = [c["label"] for c in study["controllers"]]
    if labels != study_labels:
        out.append((("controllers",), f"labels {labels} differ from the study's {study_labels}"))
    if len(set(labels)) != len(labels):
        out.append((("controllers",), "controller labels repeat"))
    trials = study["trials"]
    rows = doc["trials"]
    expected = len(labels) * trials
    if len(rows) != expected:
        out.append((("trials",), f"expected {len(labels)} controllers x {trials} trials = "
                    f"{expected} rows, got {len(rows)}"))
    for i, row in enumerate(rows):
        if i >= expected:
            break
        want_label = labels[i // trials]
        want_trial = study.get("first_trial", 0) + i % trials
        if row["controller"] != want_label or row["trial"] != want_trial:
            out.append((("trials", i), f"expected the row of ({want_label!r}, trial {want_trial}) "
                        f"here (controller, then trial order), got ({row['controller']!r}, "
                        f"trial {row['trial']})"))
            break
    for i, row in enumerate(rows):
        failed = row["status"] == "failed"
        if failed != (row["failure_time_s"] is not None) or failed != bool(row["failure_reason"]):
            out.append((("trials", i), "status, failure_time_s and failure_reason disagree"))
    for c, entry in enumerate(doc["controllers"]):
        mine = [r for r in rows if r["controller"] == entry["label"]]
        failed_rows = [r["trial"] for r in mine if r["status"] == "failed"]
        listed = [f["trial"] for f in entry["failures"]]
        if entry["trials"] != trials:
            out.append((("controllers", c, "trials"), f"{entry['trials']} differs from the study's {trials}"))
        if entry["failed"] != len(entry["failures"]):
            out.append((("controllers", c, "failed"),
                        f"{entry['failed']} but {len(entry['failures'])} failures listed"))
        if mine and listed != failed_rows:
            out.append((("controllers", c, "failures"),
                        f"lists trials {listed}, the rows say {failed_rows}"))
        names = set()
        for r in mine:
            names.update(r["metrics"])
        missing = sorted(names - set(entry["statistics"]))
        if missing:
            out.append((("controllers", c, "statistics"), f"no statistics for {', '.join(missing[:5])}"
                        + (" ..." if len(missing) > 5 else "")))
        for name, stats in sorted(entry["statistics"].items()):
            p = ("controllers", c, "statistics", name)
            if stats["count"] + stats["excluded"] != trials:
                out.append((p, f"count {stats['count']} + excluded {stats['excluded']} != {trials} trials"))
            lo, mean, hi = stats["ci_low"], stats["mean"], stats["ci_high"]
            if None not in (lo, mean, hi) and not (lo <= mean <= hi):
                out.append((p, f"mean {mean} outside its interval [{lo}, {hi}]"))
    # Every per-DOF vector of the study has the model's 6 + n entries: the initial state's length
    # is the reference.
    num_dof = len(study["initial_state"]["xi"])
    realism = study.get("realism", {})
    vectors = [(("study", "initial_state", "zeta"), study["initial_state"]["zeta"]),
               (("study", "realism", "saturation", "tau_max"),
                realism.get("saturation", {}).get("tau_max")),
               (("study", "realism", "measurement_noise", "xi_std"),
                realism.get("measurement_noise", {}).get("xi_std")),
               (("study", "realism", "measurement_noise", "zeta_std"),
                realism.get("measurement_noise", {}).get("zeta_std"))]
    for c, entry in enumerate(doc["controllers"]):
        for key, value in sorted(entry["params"].items()):
            if isinstance(value, list):
                vectors.append((("controllers", c, "params", key), value))
    for p, value in vectors:
        if value is not None and len(value) != num_dof:
            out.append((p, f"{len(value)} entries, but the initial state has {num_dof} (6 + n)"))
    for i, pair in enumerate(doc["paired_differences"]):
        for side in ("a", "b"):
            if pair[side] not in labels:
                out.append((("paired_differences", i, side), f"unknown controller {pair[side]!r}"))
    return out


def check_tune_consistency(doc):
    """Cross-checks of a uvmsbench.tune/1 table; (path, message) pairs."""
    out = []
    tunings = doc["controllers"]
    names = [t["controller"] for t in tunings]
    expected = doc["settings"]["controllers"]
    if doc.get("complete") is False:
        # An interrupted tuning holds the controllers it tuned to the end, in the settings' order.
        expected = expected[: len(names)]
    if names != expected:
        out.append((("controllers",), f"tunes {names}, the settings name {doc['settings']['controllers']}"))
    total = 0
    for c, tuning in enumerate(tunings):
        here = ("controllers", c)
        evaluations = tuning["evaluations"]
        total += len(evaluations)
        for i, e in enumerate(evaluations):
            if e["index"] != i:
                out.append((here + ("evaluations", i, "index"), f"{e['index']}, expected {i}"))
                break
        if evaluations and evaluations[0]["phase"] != "default":
            out.append((here + ("evaluations", 0, "phase"), "evaluation 0 must be the default"))
        indices = [(here + ("best", "evaluation"), tuning["best"]["evaluation"])]
        pareto = tuning.get("pareto")
        if doc["pareto_sweep"] and pareto is None:
            out.append((here, "pareto_sweep is true but this tuning has no pareto"))
        if pareto is not None:
            indices += [(here + ("pareto", "points", k, "evaluation"), p["evaluation"])
                        for k, p in enumerate(pareto["points"])]
            indices += [(here + ("pareto", "front", k, "evaluation"), p["evaluation"])
                        for k, p in enumerate(pareto["front"])]
        for path, index in indices:
            if not 0 <= index < len(evaluations):
                out.append((path, f"index {index} outside the {len(evaluations)} evaluations"))
        best = tuning["best"]["evaluation"]
        if 0 <= best < len(evaluations) and evaluations[best]["cost"] > evaluations[0]["cost"] \
                and evaluations[best]["feasible"] == evaluations[0]["feasible"]:
            out.append((here + ("best",), "the best evaluation costs more than the default"))
        entries = doc.get("study_controllers", [])
        if c < len(entries) and entries[c] != tuning["tuned_controller"]:
            out.append((("study_controllers", c), "differs from controllers/%d/tuned_controller" % c))
    # An interrupted tuning has no study entries yet (the schema requires them otherwise).
    if "study_controllers" in doc and len(doc["study_controllers"]) != len(tunings):
        out.append((("study_controllers",), f"{len(doc['study_controllers'])} entries for {len(tunings)} tunings"))
    if doc["evaluations_used"] != total:
        out.append((("evaluations_used",), f"{doc['evaluations_used']}, but the tunings list {total} evaluations"))
    return out


CONSISTENCY = {
    "uvmsbench.result/1": check_result_consistency,
    "uvmsbench.tune/1": check_tune_consistency,
}


# --- files -------------------------------------------------------------------------------------

def load_schemas(folder):
    """{schema id: Validator} from the *.schema.json files of `folder`."""
    if not os.path.isdir(folder):
        raise SchemaError(f"{folder}: no such folder of schemas")
    documents = {}
    for name in sorted(os.listdir(folder)):
        if name.endswith(".schema.json"):
            path = os.path.join(folder, name)
            try:
                documents[name] = load_json(path)
            except (OSError, ValueError) as e:
                raise SchemaError(f"{path}: not a readable JSON file: {e}") from e
    validators = {}
    for name, schema in documents.items():
        path = os.path.join(folder, name)
        try:
            table = schema["properties"]["schema"]["const"]
        except (KeyError, TypeError) as e:
            raise SchemaError(f"{path}: /properties/schema/const: missing (names the table it describes)") from e
        if table in validators:
            raise SchemaError(f"{path}: a second schema for {table!r}")
        validators[table] = Validator(schema, path, documents)
    return validators


def validate_file(path, validators):
    """Error lines for one file; empty if it is valid."""
    try:
        doc = load_json(path)
    except OSError as e:
        return [f"{path}: unreadable: {e.strerror}"]
    except ValueError as e:
        return [f"{path}: not valid JSON: {e}"]
    if not isinstance(doc, dict):
        return [f"{path}: /: expected an object with a \"schema\" key, got {json_type(doc)}"]
    table = doc.get("schema")
    if table not in validators:
        known = ", ".join(sorted(validators)) or "none"
        return [f"{path}: /schema: {describe(table)} names no known schema (known: {known})"]
    errors = validators[table].errors(doc)
    if not errors and table in CONSISTENCY:
        errors = CONSISTENCY[table](doc)
    lines = [f"{path}: {pointer(p)}: {m}" for p, m in errors[:MAX_ERRORS_PER_FILE]]
    if len(errors) > MAX_ERRORS_PER_FILE:
        lines.append(f"{path}: ... and {len(errors) - MAX_ERRORS_PER_FILE} more errors")
    return lines


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="+", metavar="PATH", help="result folders or files")
    parser.add_argument("--schemas", default=os.path.join(here, "..", "results"),
                        help="folder of *.schema.json (default: the repository's results/)")
    parser.add_argument("--quiet", action="store_true", help="print nothing when valid")
    args = parser.parse_args(argv)
    try:
        validators = load_schemas(os.path.normpath(args.schemas))
        files = collect(args.paths)
    except SchemaError as e:
        print(f"validate_results: broken schema: {e}", file=sys.stderr)
        return 2
    except FileNotFoundError as e:
        print(f"validate_results: {e}: no such file or folder", file=sys.stderr)
        return 2
    bad = 0
    for path in files:
        lines = validate_file(path, validators)
        if lines:
            bad += 1
            for line in lines:
                print(line, file=sys.stderr)
        elif not args.quiet:
            print(f"{path}: valid")
    if not args.quiet or bad:
        print(f"validate_results: {len(files) - bad} of {len(files)} file(s) valid", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
