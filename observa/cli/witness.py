"""``observa witness``: two simulated motions whose readings agree while a state differs."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.cli.options import UsageError, emit, json_option, layout_argument, load_checked, quiet_option
from observa.report.witness import witness_json


@click.command()
@layout_argument
@click.option("--state", required=True, metavar="STATE", help="The state to find a witness for (e.g. yaw).")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of motion a and of the generic point.")
@json_option
@quiet_option
def witness(layout: str, state: str, seed: int, as_json: bool, quiet: bool) -> int:
    """Show that no motion reveals STATE: two motions, run through the simulator, read the same. Exit 1 if STATE is observable.

    \b
    Example:
        observa witness layouts/depth4.toml --state yaw
    """
    from observa.analysis.witness import witness as find
    from observa.errors import InputError
    from observa.model.units import state_units
    from observa.render.witness import render_witness

    lay = load_checked(layout)
    try:
        result = find(lay, state.strip(), seed)
    except InputError as exc:
        raise UsageError(f"--state {exc}" if exc.about == "state" else str(exc)) from None
    units = state_units(list(result.state_difference or {}), lay)
    emit(result, as_json, "witness", render_witness, context={"units": units}, quiet=quiet)
    return 0 if result.indistinguishable else 1


SPEC = Command(
    witness,
    witness_json,
    contract=("state", "tier", "a", "b", "max_reading_difference", "state_difference"),
    examples=(("layouts/depth4.toml", "--state", "yaw"), ("layouts/robosub.toml", "--state", "yaw")),
    values={"--state": "p_x", "--seed": "1"},
)
