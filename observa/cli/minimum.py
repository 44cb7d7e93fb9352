"""``observa minimum``: minimum sensor counts for a TYPE, or the spare sensors of a LAYOUT."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import minimum_or_spare_json

from observa.cli.options import (VIEWS, UsageError, bundled_or_file, emit, full_physics, load_checked, parse_with, view_named,
                                 centripetal_option, json_option, quiet_option, view_option)  # fmt: skip


@click.command()
@click.argument("target")
@view_option
@centripetal_option
@click.option("--with", "with_", multiple=True, metavar="KEY=VALUE",
              help="A layout key for the sensors of TYPE, e.g. bias=true (repeatable).")
@click.option("--max", "max_count", type=click.IntRange(2, 64), default=12, show_default=True,
              help="Largest count tried for a TYPE.")
@json_option
@quiet_option
@click.option("-v", "--verbose", is_flag=True, help="Also how the generic ranks were computed.")
def minimum(target: str, view: str, centripetal: str | None, with_: tuple, max_count: int, as_json: bool,
            quiet: bool, verbose: bool) -> int:  # fmt: skip
    """Minimum sensor counts: for a sensor TYPE, or which sensors of a LAYOUT are spare.

    \b
    Examples:
        observa minimum depth
        observa minimum accelerometer --centripetal diagonal
        observa minimum gyroscope --with bias=true
        observa minimum layouts/robosub.toml
        observa minimum layouts/depth4.toml --view local
    """
    from pathlib import Path

    from observa.sensors import REGISTRY
    from observa.vocabulary import did_you_mean

    if target in REGISTRY:
        from observa.analysis.minimum import minimum_for_type
        from observa.render.minimum import render_minimum

        chosen = view_named(view)
        full_physics(chosen, centripetal)
        options = parse_with(with_)
        if {"type", "name"} & set(options):
            raise UsageError("--with type=... and --with name=...: minimum TYPE sets each sensor's type and name")
        report = minimum_for_type(target, options, centripetal or "full", max_count, chosen)
        return emit(report, as_json, "minimum", render_minimum, quiet=quiet, verbose=verbose)
    target = bundled_or_file(target)
    if not Path(target).exists():
        extra = did_you_mean(target, REGISTRY, 0.5, f" (types: {', '.join(REGISTRY)})")
        raise UsageError(f"{target!r} is neither a sensor type nor a layout file{extra}")
    if with_:
        raise UsageError("--with applies to a sensor TYPE, not to a layout")
    from observa.analysis.minimum import minimum_for_layout
    from observa.render.minimum import render_spare

    chosen = view_named(view)
    full_physics(chosen, centripetal)
    report = minimum_for_layout(load_checked(target, view, VIEWS), centripetal, chosen)
    return emit(report, as_json, "minimum", render_spare, quiet=quiet, verbose=verbose)


SPEC = Command(
    minimum,
    minimum_or_spare_json,
    contract=("sensor", "view", "counts", "minimum", "max_rank", "residual", "condition"),
    contract_in="for_type",  # a LAYOUT's report has keys of its own
    examples=(("depth",), ("layouts/robosub.toml",)),
    values={"--with": "bias=true", "--max": "4"},
)
