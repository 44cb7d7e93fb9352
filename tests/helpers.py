"""Shared test helpers: building layouts from plain data, running the CLI."""

from __future__ import annotations

import contextlib
import functools
import io
import os
import subprocess
import sys
from dataclasses import dataclass
from unittest import mock

from observa.layout import layout_from_dict


def layout(*sensors, **top):
    """A layout from sensor tables, e.g. ``layout({"type": "depth", "position": [1, 0, 0]})``."""
    return layout_from_dict({**top, "sensors": list(sensors)}, source="test.toml")


@functools.lru_cache(maxsize=None)
def validator(command: str):
    """A JSON Schema validator of ``command``'s ``--json`` output, with its
    references crawled once: a validator left to crawl the bundled
    definitions itself does so again at every ``$ref`` (8x slower; it was a
    sixth of the suite's time)."""
    from jsonschema import Draft202012Validator
    from referencing import Registry, Resource

    from observa.report import schema

    s = schema(command)
    registry = Registry().with_resource(s["$id"], Resource.from_contents(s)).crawl()
    return Draft202012Validator(s, registry=registry)


@dataclass
class Result:
    returncode: int
    stdout: str
    stderr: str


def run_cli(*args, env=None, isolated=False) -> Result:
    """``observa ARGS``, output captured.

    In this process by default (``observa.cli.main``, exit code from its
    ``SystemExit``): the suite stays fast.  ``isolated`` runs
    ``python -m observa`` in a child process, for what only a fresh
    interpreter shows (imports, colour detection of a real stream).
    """
    if isolated:
        done = subprocess.run([sys.executable, "-m", "observa", *args], capture_output=True, text=True,
                              env={**os.environ, **(env or {})})  # fmt: skip
        return Result(done.returncode, done.stdout, done.stderr)
    from observa.cli import main
    from observa.render import terminal

    out, err = io.StringIO(), io.StringIO()
    code = 0
    with mock.patch.dict(os.environ, env or {}), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        for console in (terminal.out, terminal.err):  # consoles read the environment when made
            console.cache_clear()
        try:
            main(list(args))
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        finally:
            for console in (terminal.out, terminal.err):
                console.cache_clear()
    return Result(code, out.getvalue(), err.getvalue())
