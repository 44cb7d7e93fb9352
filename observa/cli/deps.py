"""``observa deps``: the rank drop when each state's column is removed."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import deps_json

from observa.cli.options import VIEWS, emit, full_physics, load_checked, view_named, layout_options


@click.command()
@layout_options
@click.option("-v", "--verbose", is_flag=True, help="Also how the rank drops were computed.")
def deps(layout: str, view: str, centripetal: str | None, as_json: bool, quiet: bool, verbose: bool) -> int:
    """Column removal, as on the Palouse RoboSub page: the rank drop for each state and pair.

    \b
    Example:
        observa deps layouts/accelerometers4_diagonal.toml
    """
    from observa.analysis.deps import analyze_deps
    from observa.render.deps import render_deps

    chosen = view_named(view)
    full_physics(chosen, centripetal)
    report = analyze_deps(load_checked(layout, view, VIEWS), centripetal, chosen)
    return emit(report, as_json, "deps", render_deps, quiet=quiet, verbose=verbose)


SPEC = Command(
    deps,
    deps_json,
    contract=("states", "rank", "single", "codependent_pairs", "groups"),
    examples=(("layouts/robosub.toml",), ("layouts/robosub.toml", "--view", "local")),
)
