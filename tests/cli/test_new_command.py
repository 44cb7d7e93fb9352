"""The recipe of docs/architecture.md ("Adding a command"), followed once: a
command written in this file (an analysis, a renderer, a JSON builder and
its spec), registered with one line, and found by everything that lists
the commands: ``observa --help``, ``observa schema``, ``--json`` and the
suite's contract check."""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import click
import pytest
from jsonschema import Draft202012Validator

from observa.cli.commands import SPECS, Command, schema, schema_names
from observa.cli.options import emit, json_option, layout_argument, load_checked

from helpers import run_cli

ROOT = Path(__file__).parents[2]

# -- the analysis: plain data in, a frozen result out (observa/analysis/<name>.py)


@dataclass(frozen=True)
class KindCount:
    layout: str
    counts: tuple  # ((kind, count), ...), most first


def count_kinds(layout) -> KindCount:
    found = Counter(s.type for s in layout.sensors)
    return KindCount(layout.name or layout.source, tuple(sorted(found.items(), key=lambda kc: (-kc[1], kc[0]))))


# -- the renderer (observa/render/<name>.py) and the JSON builder (observa/report/)


def render_kinds(result: KindCount) -> None:
    click.echo(f"{result.layout}: " + ", ".join(f"{n} {kind}" for kind, n in result.counts))


def kinds_json(result: KindCount) -> dict:
    return {"layout": result.layout, "counts": {kind: n for kind, n in result.counts}}


# -- the command and its spec (observa/cli/<name>.py)


@click.command()
@layout_argument
@json_option
def kinds(layout: str, as_json: bool) -> int:
    """How many sensors of each kind a layout has.

    \b
    Example:
        observa kinds layouts/robosub.toml
    """
    return emit(count_kinds(load_checked(layout)), as_json, "kinds", render_kinds)


SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "type": "object",
    "required": ["layout", "counts"],
    "additionalProperties": False,
    "properties": {"layout": {"type": "string"},
                   "counts": {"type": "object", "additionalProperties": {"type": "integer", "minimum": 1}}},
}  # fmt: skip
SPEC = Command(kinds, kinds_json, contract=("layout", "counts"), examples=(("layouts/robosub.toml",),),
               schema=SCHEMA)  # fmt: skip


@pytest.fixture
def registered(monkeypatch):
    monkeypatch.setitem(SPECS, "kinds", SPEC)  # the one registry line (a module's SPEC is found by itself)


def test_the_command_runs_and_is_listed(registered, monkeypatch):
    monkeypatch.chdir(ROOT)
    done = run_cli("kinds", "layouts/robosub.toml")
    # robosub.toml: four accelerometers, four depth sensors, a gyroscope and a magnetometer
    assert done.returncode == 0
    assert done.stdout == "Palouse RoboSub: 4 accelerometer, 4 depth, 1 gyroscope, 1 magnetometer\n"
    assert "kinds " in run_cli("--help").stdout
    assert "kinds" in schema_names() and "kinds\n" in run_cli("schema", "--list").stdout


def test_its_json_follows_the_schema_observa_schema_prints(registered, monkeypatch):
    monkeypatch.chdir(ROOT)
    data = json.loads(run_cli("kinds", *SPEC.examples[0], "--json").stdout)
    assert data["counts"]["accelerometer"] == 4
    printed = json.loads(run_cli("schema", "kinds").stdout)
    assert printed == schema("kinds") == SCHEMA
    validator = Draft202012Validator(printed)
    assert validator.is_valid(data)
    for key in SPEC.contract:  # what tests/report/test_report.py checks of every declared command
        assert not validator.is_valid({k: v for k, v in data.items() if k != key})


def test_a_spec_with_json_needs_its_contract_and_an_example():
    with pytest.raises(ValueError, match="contract keys and an example"):
        Command(kinds, kinds_json)
