"""``observa examples``: the layouts that ship with observa."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.cli.options import emit, json_option
from observa.report import examples_json


@click.command()
@json_option
def examples(as_json: bool) -> int:
    """The layouts that ship with observa: run one by its bare name from
    any folder.

    \b
    Example:
        observa examples
        observa rank robosub
    """
    from observa.layout.catalogue import examples as found
    from observa.render.examples import render_examples

    return emit(found(), as_json, "examples", render_examples)


SPEC = Command(examples, examples_json, contract=("examples",), examples=((),), layout=False)
