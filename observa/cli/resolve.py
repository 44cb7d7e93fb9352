"""``observa resolve``: the layout with every pose resolved."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import resolve_json

from observa.cli.options import emit, json_option, layout_argument, warn


@click.command()
@layout_argument
@json_option
def resolve(layout: str, as_json: bool) -> int:
    """The layout with every pose resolved: each URDF link as the position
    (metres) and rotation (degrees, roll, pitch, yaw, sensor to body) its
    fixed joints give, position = "generic" as its symbols.  Printed as TOML
    that loads into the same layout, without urdf and base_link.

    \b
    Examples:
        observa resolve layouts/urdf/imu_dvl.toml
        observa resolve layouts/urdf/imu_dvl.toml --json
    """
    from observa.layout.resolving import resolve_file
    from observa.render.resolve import render_resolve

    resolved = resolve_file(layout)
    warn(resolved.layout.warnings)
    return emit(resolved, as_json, "resolve", render_resolve)


SPEC = Command(
    resolve,
    resolve_json,
    contract=("sensors",),
    examples=(("layouts/robosub.toml",), ("layouts/urdf/imu_dvl.toml",)),
)
