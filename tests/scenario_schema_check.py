#!/usr/bin/python3
"""The JSON Schema of the scenario format (data/scenario.schema.json) against the reader (hvs::loadScenario).

Every scenario the reader takes must pass the schema (data/*.json among them, which must be good); every scenario it
refuses for a reason the schema can judge (an unknown key, a wrong type, a value out of its range, a name not among
the allowed, points and circle together) must fail it. The reasons the schema cannot judge are the relations between
keys (a point behind the camera, collinear points, overlapping dots, a circle with depth pose) and what JSON loading
resolves before a schema sees it (invalid JSON, a key given twice). Run by ctest (scenario.schema_validates):

    scenario_schema_check.py SCHEMA READER SCENARIO_OR_FOLDER_OR_CPP...

READER is hvs-scenario-reference (its `check` gives the reader's verdict); a .cpp argument contributes its raw-string
JSON literals (R"({...})"), the inline scenarios of the C++ tests.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import jsonschema

# Refusals the schema cannot judge: relations between keys, and what json.loads resolves first.
NOT_JUDGEABLE = ("invalid JSON", "given twice", "nests arrays and objects", "collinear", "behind the camera",
                 "outside the image", "overlap", "needs a point target", "not an ellipse", "non-zero vector",
                 "cannot read", "the target has")
# A seed is an integer the reader takes only as one (2, not 2.0 or -0): JSON Schema's integer is a number without a
# fractional part, so it cannot tell them apart.
NOT_JUDGEABLE_RE = re.compile(r"noise\.seed: (expected an integer|must be an integer >= 0), got -?[0-9]+(\.0*)?$")


def files_of(args, tmp):
    out = []
    for a in args:
        if os.path.isdir(a):
            out += sorted(os.path.join(a, f) for f in os.listdir(a))
        elif a.endswith(".cpp"):
            with open(a, encoding="utf-8") as f:
                text = f.read()
            for i, m in enumerate(re.finditer(r'R"\((\{.*?)\)"', text, re.S)):
                path = os.path.join(tmp, "%s-%03d.json" % (os.path.basename(a), i))
                with open(path, "w", encoding="utf-8") as g:
                    g.write(m.group(1))
                out.append(path)
        else:
            out.append(a)
    return out


def main():
    schema_path, reader, inputs = sys.argv[1], sys.argv[2], sys.argv[3:]
    with open(schema_path, encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    with tempfile.TemporaryDirectory() as tmp:
        files = files_of(inputs, tmp)
        verdicts = subprocess.run([reader, "check"] + files, check=True, capture_output=True,
                                  text=True).stdout.splitlines()
        assert len(verdicts) == len(files), (len(verdicts), len(files))
        counts = {"good": 0, "bad judged": 0, "bad not judgeable": 0}
        failures = []
        for path, verdict in zip(files, verdicts):
            name = os.path.basename(path)
            try:
                with open(path, "rb") as f:
                    doc = json.loads(f.read().decode("utf-8"))
            except (ValueError, UnicodeDecodeError, RecursionError):
                doc = None
            errors = [] if doc is None else list(validator.iter_errors(doc))
            if verdict == "ok":
                counts["good"] += 1
                if doc is None or errors:
                    failures.append("%s: the reader takes it, the schema refuses it: %s" %
                                    (name, errors[0].message if errors else "not JSON"))
                continue
            message = verdict.split("\t", 1)[1]
            if doc is None or any(s in message for s in NOT_JUDGEABLE) or NOT_JUDGEABLE_RE.search(message):
                counts["bad not judgeable"] += 1
                continue
            counts["bad judged"] += 1
            if not errors:
                failures.append("%s: the reader refuses it (%s), the schema takes it" % (name, message))
        if "/data/" in " ".join(inputs):
            for path, verdict in zip(files, verdicts):
                if os.path.dirname(path).endswith("data") and path.endswith(".json") and verdict != "ok":
                    failures.append("%s: a shipped scenario the reader refuses: %s" % (path, verdict))
    print(", ".join("%d %s" % (n, k) for k, n in counts.items()))
    for f in failures:
        print(f)
    if failures:
        sys.exit(1)
    if counts["good"] == 0 or counts["bad judged"] == 0:
        sys.exit("nothing judged: %s" % counts)


if __name__ == "__main__":
    main()
