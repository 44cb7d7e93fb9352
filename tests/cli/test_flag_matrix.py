"""The flag matrix: every command with every view and every documented
option, and on every bundled layout, in process: an answer or a clean
refusal (exit 0, 1 or 2), never an internal error (exit 70) or a traceback.

The rows come from the commands' declarations (:data:`observa.cli.commands.SPECS`):
a command that takes a layout, added later, joins the matrix by existing
(a command of another input, ``sweep``'s spec file, is its own tests').
A spec's ``quick`` arguments keep simulated runs short; ``values`` gives
the argument of each option that takes one.

The suite's matrix (the time is shared): for each command, each option in
the default view and each view, the bundled layouts taken in turn, and
each layout the rows did not reach with the defaults.  ``OBSERVA_MATRIX=full``
runs the whole product instead, every option in every view on every
layout (3,744 runs today; issue 18's first matrix had 629).
"""

from __future__ import annotations

import itertools
import os
from pathlib import Path

import click
import pytest

from observa.cli.commands import SPECS

from helpers import run_cli

ROOT = Path(__file__).resolve().parents[2]
LAYOUTS = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "layouts").rglob("*.toml"))


def documented_options(spec) -> list:
    """``(flag, value or None)`` for every option of the command but ``--view``:
    a flag on its own, a choice at each value other than its default, any
    other option at the value its spec declares."""
    out = []
    for p in spec.click.params:
        if not isinstance(p, click.Option) or p.name == "view" or p.hidden:
            continue
        flag = max(p.opts, key=len)
        if p.is_flag:
            out.append((flag, None))
        elif isinstance(p.type, click.Choice):
            out += [(flag, c) for c in p.type.choices if c != p.default]
        else:
            out.append((flag, (spec.values or {}).get(flag)))
    return out


def views(spec) -> list:
    view = next((p for p in spec.click.params if isinstance(p, click.Option) and p.name == "view"), None)
    return [None] if view is None else list(view.type.choices)


def rows(full: bool = False) -> list:
    out = []
    for name, spec in SPECS.items():
        if not spec.layout:
            continue
        options, shown = [None, *documented_options(spec)], views(spec)
        if full:
            out += [(name, lay, v, o) for lay in LAYOUTS for v in shown for o in options]
            continue
        turn = itertools.cycle(LAYOUTS)  # each command meets the layouts in turn
        mine = [(name, next(turn), None, o) for o in options]
        mine += [(name, next(turn), v, None) for v in shown if v is not None]
        reached = {lay for _, lay, _, _ in mine}
        out += mine + [(name, lay, None, None) for lay in LAYOUTS if lay not in reached]
    return out


ROWS = rows(full=os.environ.get("OBSERVA_MATRIX") == "full")


def test_every_option_that_takes_a_value_declares_one():
    missing = [f"{name} {flag}" for name, spec in SPECS.items() if spec.layout
               for flag, value in documented_options(spec)
               if value is None and not next(p for p in spec.click.params if flag in p.opts).is_flag]  # fmt: skip
    assert missing == [], "give each a value in its command's SPEC (values=...)"


@pytest.mark.parametrize(("command", "layout", "view", "option"), ROWS,
                         ids=[f"{c}-{Path(lay).stem}-{v or ''}-{o[0] if o else ''}{'=' + o[1] if o and o[1] else ''}"
                              for c, lay, v, o in ROWS])  # fmt: skip
def test_no_internal_error(command, layout, view, option, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    spec = SPECS[command]
    given = () if option is None else (option[0],) + (() if option[1] is None else (option[1].replace("{tmp}", str(tmp_path)),))
    quick = list(spec.quick)
    if option is not None and option[0] in quick:  # the option's own value instead of the quick one
        i = quick.index(option[0])
        del quick[i : i + 2]
    args = [command, layout, *(("--view", view) if view else ()), *given, *quick]
    done = run_cli(*args, env={"COLUMNS": "80"})
    assert done.returncode in (0, 1, 2), f"observa {' '.join(args)}: exit {done.returncode}\n{done.stderr[-2000:]}"
    assert "Traceback" not in done.stderr + done.stdout
