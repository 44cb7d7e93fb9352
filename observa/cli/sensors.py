"""``observa sensors``: the sensor types."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import sensors_json

from observa.cli.options import emit, json_option, warn


@click.command()
@click.option("--explain", "explain", default=None, metavar="LAYOUT",
              help="LAYOUT's sensors instead: each noise key in the SI units every command reads, and the "
                   "conversion of each value given with units or taken from noise_from.")  # fmt: skip
@json_option
def sensors(explain: str | None, as_json: bool) -> int:
    """The sensor types, their layout keys and the states they bring.

    \b
    Examples:
        observa sensors
        observa sensors --explain layouts/robosub.toml
    """
    from observa.render.sensors import render_explained, render_sensors
    from observa.sensors import REGISTRY

    if explain is None:
        return emit(tuple(REGISTRY.values()), as_json, "sensors", render_sensors)
    from observa.layout import load_layout

    layout = load_layout(explain)
    warn(layout.warnings)  # the notes are this answer
    return emit(tuple(REGISTRY.values()), as_json, "sensors", render_explained, context={"explained": layout})


SPEC = Command(sensors, sensors_json, contract=("sensors",), examples=((), ("--explain", "layouts/robosub.toml")), layout=False)
