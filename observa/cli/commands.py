"""Every command, declared once.

A command is a module ``observa/cli/<name>.py`` that ends in
``SPEC = Command(...)``: its click command, the function that turns its
result into the ``--json`` data, the contract's keys and the arguments of
an example run.  Everything that lists the commands reads :data:`SPECS`:
the click group (``observa --help``), :func:`to_json` (the report
registry), ``observa schema --list``, the suite's contract cases and flag
matrix, and the check that docs/json.md names every command and key.

>>> SPECS["deps"].contract[:3]
('states', 'rank', 'single')
>>> "deps" in schema_names()
True
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from typing import Callable

import click


@dataclass(frozen=True)
class Command:
    """One command of the command line.

    ``click``: the command (its name is the command's name); ``json``:
    ``json(result, **context)`` gives the ``--json`` data, None for a
    command without JSON output (``schema``); ``contract``: the keys a
    consumer may rely on (SPEC section 4), each required by the JSON
    Schema ``observa/report/schemas/<name>.json`` (under ``$defs``
    ``contract_in`` when the output has several shapes); ``examples``:
    argument lists (after the command name) the suite runs with
    ``--json``, each output validated against the schema and the first
    one stripped of each contract key in turn; ``values``: an argument
    for each option that takes one, for the flag matrix (the suite runs
    every option of every view, and every bundled layout; ``{tmp}`` is a
    fresh folder); ``quick``: arguments the flag matrix adds to every run
    to keep it short (``--duration 1 --rate 20``); ``layout``: whether the
    first argument is a layout file; ``schema``: the schema itself, for a
    command defined outside the package (a test); by default the shipped
    file.
    """

    click: "click.Command"
    json: Callable | None
    contract: tuple = ()
    examples: tuple = ()
    values: dict | None = None
    quick: tuple = ()
    layout: bool = True
    contract_in: str | None = None
    schema: dict | None = None

    @property
    def name(self) -> str:
        return self.click.name

    def __post_init__(self):
        if self.json is not None and not (self.contract and self.examples):
            raise ValueError(f"command {self.name}: a --json output needs its contract keys and an example")


def _discover() -> dict:
    """``{name: Command}`` of every module of this package with a ``SPEC``, by name."""
    import observa.cli as package

    found = {}
    for info in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        spec = getattr(module, "SPEC", None)
        if isinstance(spec, Command):
            if spec.name in found:
                raise ImportError(f"two commands named {spec.name!r}")
            found[spec.name] = spec
    return dict(sorted(found.items()))


#: Every command, by name.
SPECS: dict = _discover()


def schema_names() -> tuple:
    """The commands with a ``--json`` output, each with a schema (``observa schema --list``)."""
    return tuple(name for name, spec in SPECS.items() if spec.json is not None)


def schema(command: str) -> dict:
    """The JSON Schema of ``command``'s ``--json`` output (a KeyError for a
    command without one)."""
    spec = SPECS.get(command)
    if spec is None or spec.json is None:
        raise KeyError(command)
    if spec.schema is not None:
        return spec.schema
    from observa.report import schema as shipped

    return shipped(command)


class CommandGroup(click.Group):
    """The ``observa`` group: its commands are :data:`SPECS`, read at each
    call, so that a registered spec is a command (no list to keep in step)."""

    def list_commands(self, ctx) -> list:
        return list(SPECS)

    def get_command(self, ctx, name: str):
        spec = SPECS.get(name)
        return spec.click if spec is not None else None


def to_json(command: str, result, **context) -> dict:
    """The ``--json`` data of ``command`` for the result it computed.

    ``rank``: a rank report of any view; ``minimum``: the report for a
    sensor TYPE or for a LAYOUT; ``matrix``: the emission model; ``sensors``:
    the sensor kinds.  ``context``: what the result does not carry
    (``units``, ``{state: unit}`` from the layout's sensors).
    """
    spec = SPECS.get(command)
    if spec is None or spec.json is None:
        raise KeyError(command)
    return spec.json(result, **context)
