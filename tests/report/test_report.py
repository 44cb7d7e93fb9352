"""The JSON contract as data: every command's ``--json`` output on every
bundled layout validates against the schema ``observa schema`` prints, and a
schema rejects an output that lacks a contract key."""

from __future__ import annotations

import copy
import io
import json
from contextlib import redirect_stderr, redirect_stdout
from functools import lru_cache
from pathlib import Path

import pytest
from jsonschema import Draft202012Validator

from observa.cli import main
from observa.cli.commands import SPECS, schema_names
from observa.report import schema

from helpers import validator

ROOT = Path(__file__).parents[2]
LAYOUTS = sorted(p.stem for p in (ROOT / "layouts").glob("*.toml"))
TYPES = ("accelerometer", "gyroscope", "magnetometer", "depth", "zero_rate")

COMMANDS = schema_names()
# SPEC section 4: the keys a consumer may rely on, as each command declares them
CONTRACT = {name: SPECS[name].contract for name in COMMANDS}


def run(*args: str) -> tuple[int, str, str]:
    """``observa ARGS`` in this process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            main(list(args))
            code = 0
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


@lru_cache(maxsize=None)
def output(*args: str) -> dict:
    """The parsed ``--json`` output of ``observa ARGS --json`` (computed once per test session)."""
    code, out, err = run(*args, "--json")
    assert code in (0, 1), err
    return json.loads(out)


def assert_valid(command: str, data: dict) -> None:
    errors = sorted(validator(command).iter_errors(data), key=lambda e: list(e.absolute_path))
    assert not errors, [f"{list(e.absolute_path)}: {e.message[:200]}" for e in errors[:5]]


def layout(name: str) -> str:
    return str(ROOT / "layouts" / f"{name}.toml")


@pytest.mark.parametrize("command", COMMANDS)
def test_schemas_are_valid_draft_2020_12(command):
    s = schema(command)
    Draft202012Validator.check_schema(s)
    assert s["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    # minimum's contract keys are those of its TYPE report; its LAYOUT report has its own
    where = SPECS[command].contract_in
    required = s["$defs"][where]["required"] if where else s["required"]
    assert set(CONTRACT[command]) <= set(required)


def test_every_schema_file_belongs_to_a_command():
    """One schema a command, and ``defs.json``: what they share."""
    shipped = sorted(p.stem for p in (ROOT / "observa" / "report" / "schemas").glob("*.json"))
    assert shipped == sorted([*COMMANDS, "defs"])


@pytest.mark.parametrize("name", LAYOUTS)
@pytest.mark.parametrize("options", [("--view", "emission"), ("--view", "local"), ("--view", "dynamic"),
                                     ("--centripetal", "diagonal")])  # fmt: skip
def test_rank_output_follows_its_schema(name, options):
    data = output("rank", layout(name), *options)
    assert_valid("rank", data)
    assert data["view"] == (options[1] if options[0] == "--view" else "emission")


@pytest.mark.parametrize("name", LAYOUTS)
@pytest.mark.parametrize("view", ["emission", "local", "dynamic"])
def test_deps_output_follows_its_schema(name, view):
    assert_valid("deps", output("deps", layout(name), "--view", view))


@pytest.mark.parametrize("kind", TYPES)
def test_minimum_of_a_type_follows_its_schema(kind):
    assert_valid("minimum", output("minimum", kind))


@pytest.mark.parametrize("name", LAYOUTS)
def test_minimum_of_a_layout_follows_its_schema(name):
    assert_valid("minimum", output("minimum", layout(name)))


@pytest.mark.parametrize("name", LAYOUTS)
def test_matrix_output_follows_its_schema(name):
    assert_valid("matrix", output("matrix", layout(name)))


@pytest.mark.parametrize("name", LAYOUTS + ["urdf/imu_dvl"])
def test_resolve_output_follows_its_schema(name):
    data = output("resolve", layout(name))
    assert_valid("resolve", data)
    assert not validator("resolve").is_valid({**data, "sensors": [{**data["sensors"][0], "position": [1, 2]}]})


def test_check_output_follows_its_schema():
    data = output("check", str(ROOT / "examples" / "ci"))
    assert_valid("check", data)
    assert not validator("check").is_valid({**data, "layouts": [{**data["layouts"][0], "passed": "yes"}]})
    assert_valid("check", output("check", str(ROOT / "layouts"), "--require", "roll,pitch", "--view", "dynamic"))


def test_sensors_output_follows_its_schema():
    assert_valid("sensors", output("sensors"))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["robosub", "depth4", "gyroscope_magnetometer"])
def test_verify_output_follows_its_schema(name):
    assert_valid("verify", output("verify", layout(name), "--duration", "5", "--rate", "20"))


def test_the_rank_schema_tells_the_views_apart():
    emission = output("rank", layout("robosub"))
    dynamic = output("rank", layout("robosub"), "--view", "dynamic")
    local = output("rank", layout("depth3"), "--view", "local", "--ambiguities")
    for data in (emission, dynamic, local):
        assert_valid("rank", data)
    assert local["ambiguities"]  # the mirror attitude: the optional key is covered, not just absent
    # an emission report calling itself local, or a local one without its operating point, is not a rank report
    assert not validator("rank").is_valid({**emission, "view": "local"})
    assert not validator("rank").is_valid({k: v for k, v in local.items() if k != "operating_point"})
    assert not validator("rank").is_valid({**dynamic, "view": "local"})  # window, never: dynamic only


def test_verify_numbers_may_be_null_and_verdicts_are_an_enum():
    data = copy.deepcopy(output("verify", layout("depth4"), "--duration", "5", "--rate", "20"))
    data["states"][0]["sigma"] = None  # a diverged run: print_json writes inf as null
    assert_valid("verify", data)
    data["states"][0]["predicted"] = "observed"
    assert not validator("verify").is_valid(data)


EXAMPLES = [(name, args) for name in COMMANDS for args in SPECS[name].examples]


@pytest.mark.parametrize(("command", "args"), EXAMPLES, ids=[f"{n} {' '.join(a)}" for n, a in EXAMPLES])
def test_every_declared_example_follows_its_schema(command, args, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert_valid(command, output(command, *args))


@pytest.mark.parametrize("command", COMMANDS)
def test_a_schema_rejects_an_output_without_a_contract_key(command, monkeypatch):
    monkeypatch.chdir(ROOT)
    data = output(command, *SPECS[command].examples[0])
    assert_valid(command, data)
    for key in CONTRACT[command]:
        assert not validator(command).is_valid({k: v for k, v in data.items() if k != key}), key


def test_a_schema_rejects_an_undescribed_key():
    for command, data in (("rank", output("rank", layout("robosub"))), ("deps", output("deps", layout("robosub")))):
        assert not validator(command).is_valid({**data, "ranks": 3})


def test_minimum_for_a_layout_lacks_the_type_keys():
    spare = output("minimum", layout("robosub"))
    assert "sensor" not in spare and spare["types"]
    assert not validator("minimum").is_valid({k: v for k, v in spare.items() if k != "types"})


@pytest.mark.parametrize("command", COMMANDS)
def test_observa_schema_prints_the_shipped_schema(command):
    code, out, err = run("schema", command)
    assert (code, err) == (0, "")
    printed = json.loads(out)
    assert printed == schema(command)
    Draft202012Validator.check_schema(printed)


def test_observa_schema_list_and_unknown_command():
    assert run("schema", "--list") == (0, "".join(f"{c}\n" for c in COMMANDS), "")
    assert run("schema", "rnak") == (2, "", "observa: error: no schema for 'rnak'; did you mean 'rank'?\n")
    code, _, err = run("schema")
    assert code == 2 and "observa schema --list" in err


def test_view_choices_are_the_registered_views():
    """``--view`` lists its choices without importing the analysis (fast --help): one tuple, kept equal."""
    from observa.analysis.views import VIEWS as REGISTERED
    from observa.cli.options import VIEWS

    assert VIEWS == tuple(REGISTERED)


def test_usage_errors_name_the_option_and_exit_2():
    from observa.cli.options import UsageError, parse_at
    from observa.errors import ObservaError

    assert issubclass(UsageError, ObservaError)
    with pytest.raises(UsageError, match=r"^--at pitch: within ±89 degrees"):
        parse_at("pitch=90", ("roll", "pitch"))
    code, out, err = run("rank", layout("robosub"), "--view", "local", "--centripetal", "diagonal")
    assert (code, out, err) == (2, "", "observa: error: --centripetal diagonal: the local view is the full physics\n")
