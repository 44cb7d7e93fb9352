"""Help that works: every example in every ``--help`` runs, every option says what it does."""

from __future__ import annotations

import shlex
from pathlib import Path

import click
import pytest

from helpers import run_cli
from observa.cli import cli
from observa.vocabulary import VIEWS

ROOT = Path(__file__).parents[2]
#: Commands whose exit code 1 is a documented outcome (a check that did not hold), not a failure.
MAY_FAIL = ("verify", "check")


def _helps() -> dict:
    """``{command path: its --help text}`` for the group and every command."""
    out = {"observa": run_cli("--help").stdout}
    for name in cli.commands:
        out[f"observa {name}"] = run_cli(name, "--help").stdout
    return out


HELPS = _helps()
EXAMPLES = list(dict.fromkeys(line.strip() for text in HELPS.values() for line in text.splitlines()
                                if line.strip().startswith("observa ")))  # fmt: skip


def test_help_pages_and_examples_were_found():
    assert all(HELPS.values()) and len(HELPS) == 1 + len(cli.commands)
    assert {shlex.split(e)[1] for e in EXAMPLES} >= set(cli.commands)  # every command shows an example


@pytest.mark.parametrize("example", EXAMPLES)
def test_every_example_names_files_that_exist(example):
    for word in shlex.split(example):
        if word.endswith(".toml"):
            assert (ROOT / word).is_file(), f"{example}: no file {word}"


@pytest.mark.parametrize("example", EXAMPLES)
def test_every_example_runs(example, tmp_path, monkeypatch):
    """From a folder holding the bundled layouts, so that an example's output
    file (``--plot run.png``) lands in the test's own folder."""
    (tmp_path / "layouts").symlink_to(ROOT / "layouts")
    monkeypatch.chdir(tmp_path)
    args = shlex.split(example)[1:]
    result = run_cli(*args)
    allowed = (0, 1) if args[0] in MAY_FAIL else (0,)
    assert result.returncode in allowed, f"{example}: exit {result.returncode}\n{result.stderr}"
    assert "observa: error" not in result.stderr and "observa: warning" not in result.stderr


def _options():
    for name, command in sorted(cli.commands.items()):
        for param in command.params:
            if isinstance(param, click.Option):
                yield f"{name} {param.opts[-1]}", param
    for param in cli.params:
        if isinstance(param, click.Option):
            yield f"observa {param.opts[-1]}", param


@pytest.mark.parametrize("where, option", list(_options()), ids=[w for w, _ in _options()])
def test_every_option_says_what_it_does(where, option):
    assert option.help and len(option.help.split()) >= 3, f"{where}: no help worth the name ({option.help!r})"


@pytest.mark.parametrize("command", [name for name, c in cli.commands.items()
                                     if any(p.name == "view" for p in c.params)])  # fmt: skip
def test_view_help_explains_each_view_it_offers(command):
    option = next(p for p in cli.commands[command].params if p.name == "view")
    for view in option.type.choices:
        assert f"{view}:" in option.help or len(option.type.choices) == 1, f"{command} --view: {view} unexplained"
    if len(option.type.choices) > 1:
        assert tuple(option.type.choices) == VIEWS


def test_minimum_is_quiet_too():
    result = run_cli("minimum", "depth", "--quiet")
    assert (result.returncode, result.stdout) == (
        0, "depth: minimum 4 (rank 4) in the emission view; placement needed: non-coplanar positions\n"
    )  # fmt: skip
    spare = run_cli("minimum", str(ROOT / "layouts" / "depth4.toml"), "--quiet")
    assert spare.returncode == 0 and len(spare.stdout.splitlines()) == 1 and "spare:" in spare.stdout
