"""``observa deps``: the seed page's column removal."""

from __future__ import annotations

import click

from observa.cli.options import VIEWS, emit, full_physics, load_checked, view_named, layout_options


@click.command()
@layout_options
def deps(layout: str, view: str, centripetal: str | None, as_json: bool, quiet: bool) -> int:
    """The seed page's column removal: the rank drop for each column and pair.

    \b
    Example:
        observa deps layouts/accelerometers4_diagonal.toml
    """
    from observa.analysis.deps import analyze_deps
    from observa.render.deps import render_deps

    chosen = view_named(view)
    full_physics(chosen, centripetal)
    report = analyze_deps(load_checked(layout, view, VIEWS), centripetal, chosen)
    return emit(report, as_json, "deps", render_deps, quiet=quiet)
