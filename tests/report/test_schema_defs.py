"""The schemas share their definitions through one file,
``observa/report/schemas/defs.json`` (as pyhf's schemas share
``defs.json``): a state name, a unit, a verdict, a tier, a view, the
centripetal model and a σ are defined there once, and every command's
schema refers to them (``urn:observa:schema:defs#/$defs/NAME``), never
writes them out again.  ``observa schema COMMAND`` bundles them, so the
printed schema stands alone (the contract tests validate with it)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from jsonschema import Draft202012Validator

from observa.cli.commands import schema_names
from observa.report import DEFS, schema

FOLDER = Path(__file__).parents[2] / "observa" / "report" / "schemas"
SHARED = json.loads((FOLDER / "defs.json").read_text(encoding="utf-8"))["$defs"]
FILES = {p.stem: json.loads(p.read_text(encoding="utf-8")) for p in sorted(FOLDER.glob("*.json")) if p.stem != "defs"}

#: A property of these names means the shared definition of that name.
NAMED = {"state": "state", "unit": "unit", "units": "units", "tier": "tier", "view": "view",
         "centripetal": "centripetal", "verdict": "verdict", "layout": "layout"}  # fmt: skip
#: ... except where the word means something else, and why.
OTHER = {("check", "/$defs/layout/properties/layout"): "the layout file, as given (an entry per file)",
         ("resolve", "/properties/layout"): "the layout file, as given on the command line",
         ("sensors", "/properties/layout"): "an object: --explain's report of one layout",
         ("ros", "/properties/nodes/items/properties/variables/additionalProperties/properties/verdict"):
             "a robot_localization variable's verdict (ros_verdict)",
         **{("rank", f"/oneOf[{i}]/properties/ambiguities/items/properties/state"): "an ambiguity's whole state, "
            "{state: value}" for i in (1, 2)}}  # fmt: skip


def subschemas(node, path=""):
    """``(path, subschema, property name or None)`` of every object in a schema."""
    if isinstance(node, dict):
        yield path, node, None
        for key, value in node.items():
            if key == "properties" and isinstance(value, dict):
                for name, sub in value.items():
                    for p, s, n in subschemas(sub, f"{path}/properties/{name}"):
                        yield p, s, (name if p == f"{path}/properties/{name}" else n)
            else:
                yield from subschemas(value, f"{path}/{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from subschemas(value, f"{path}[{i}]")


def bare(node):
    return {k: v for k, v in node.items() if k != "description"}


def test_no_schema_writes_out_a_shared_enum():
    """A verdict, a tier, a view or a centripetal model spelt out again
    (two or more of its values in an enum) is a second definition."""
    enums = {name: set(d["enum"]) for name, d in SHARED.items() if "enum" in d}
    again = [f"{command}.json{path}: {name}" for command, data in FILES.items()
             for path, node, _ in subschemas(data) if isinstance(node.get("enum"), list)
             for name, values in enums.items() if len(values & set(node["enum"])) >= 2]  # fmt: skip
    assert again == []


def test_no_schema_defines_again_what_defs_json_defines():
    """(A plain string is a plain string: a sensor type is not a state name.)"""
    shared = [bare(d) for d in SHARED.values() if not set(bare(d)) <= {"type", "minLength"}]
    again = [f"{command}.json#/$defs/{name}" for command, data in FILES.items()
             for name, d in data.get("$defs", {}).items() if bare(d) in shared]  # fmt: skip
    assert again == []


def test_a_property_of_a_shared_name_refers_to_the_shared_definition():
    loose = []
    for command, data in FILES.items():
        for path, node, name in subschemas(data):
            if name not in NAMED or (command, path) in OTHER or "const" in node:
                continue
            if f"{DEFS}#/$defs/{NAMED[name]}" not in json.dumps(node):
                loose.append(f"{command}.json{path}")
    assert loose == []


def test_every_shared_definition_is_used_and_every_reference_resolves():
    text = {command: json.dumps(data) for command, data in FILES.items()}
    refs = {r.split('"')[0] for t in text.values() for r in t.split(f'"{DEFS}#/$defs/')[1:]}
    assert refs <= set(SHARED), refs - set(SHARED)
    assert set(SHARED) - refs == set(), "defined in defs.json and used by no schema"
    assert [c for c in schema_names() if DEFS not in text[c]] == ["examples", "resolve"]  # nothing they share


@pytest.mark.parametrize("command", schema_names())
def test_a_printed_schema_stands_alone(command):
    """The shared definitions bundled under ``$defs.observa`` with their
    ``$id``: a validator resolves every reference from the printed schema
    alone (a wrong state name is refused by the shared definition)."""
    s = schema(command)
    Draft202012Validator.check_schema(s)
    if DEFS in json.dumps(FILES[command]):
        assert s["$defs"]["observa"]["$id"] == DEFS
    state = Draft202012Validator({"$ref": f"{DEFS}#/$defs/states", "$defs": {"observa": schema("rank")["$defs"]["observa"]}})
    assert state.is_valid(["p_z", "roll"]) and not state.is_valid(["p_z", ""])
