"""``observa sensors``: the sensor types."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import sensors_json

from observa.cli.options import emit, json_option


@click.command()
@json_option
def sensors(as_json: bool) -> int:
    """The sensor types, their layout keys and the states they bring.

    \b
    Example:
        observa sensors
    """
    from observa.render.sensors import render_sensors
    from observa.sensors import REGISTRY

    return emit(tuple(REGISTRY.values()), as_json, "sensors", render_sensors)


SPEC = Command(sensors, sensors_json, contract=("sensors",), examples=((),), layout=False)
