"""``observa rank``: rank, a verdict per state, groups and their combinations."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import rank_or_view_json

from observa.vocabulary import CONDITION_SECONDS

from observa.cli.options import VIEWS, UsageError, emit, full_physics, load_checked, view_named, layout_options, parse_at


@click.command()
@layout_options
@click.option("--condition-time", type=click.FloatRange(0, 3600), default=CONDITION_SECONDS, show_default=True,
              metavar="SECONDS", help="Time for the exact degeneracy condition (0: skip it).")
@click.option("--at", "at", default=None, metavar="NAME=VALUE,...",
              help="local/dynamic: the operating point (angles in degrees), e.g. roll=10,w_z=0.")
@click.option("--ambiguities", is_flag=True,
              help="local/dynamic: search for other states that give the same readings.")
@click.option("--sigma", "with_sigma", is_flag=True,
              help="each state's predicted σ from the sensors' noise (Cramér–Rao): of one set of "
                   "readings (emission, local), or after the window from the filter's prior (dynamic).")
@click.option("-v", "--verbose", is_flag=True, help="Also how the rank was computed (tolerances, exact arithmetic).")
def rank(layout: str, view: str, centripetal: str | None, as_json: bool, quiet: bool,
         condition_time: float, at: str | None, ambiguities: bool, with_sigma: bool, verbose: bool) -> int:  # fmt: skip
    """Rank, a verdict per state, confounded groups and their combinations.

    \b
    Examples:
        observa rank layouts/robosub.toml
        observa rank layouts/accelerometers4_full.toml --centripetal diagonal --json
        observa rank layouts/robosub.toml --view dynamic
        observa rank layouts/robosub.toml --view local --at w_x=0,w_y=0,w_z=0
        observa rank layouts/robosub.toml --view local --sigma
    """
    if click.get_current_context().get_parameter_source("condition_time") is click.core.ParameterSource.DEFAULT:
        from observa import vocabulary

        condition_time = vocabulary.CONDITION_SECONDS  # read now: tools/docs.py lifts the budget
    lay = load_checked(layout, view, VIEWS)
    chosen = view_named(view)
    if not chosen.physical and (at or ambiguities):
        raise UsageError("--at and --ambiguities apply to the local and dynamic views: add --view local")
    full_physics(chosen, centripetal)
    from observa.render.rank import render_rank, render_view

    point = parse_at(at, chosen.states(lay)) if at else None
    report, _ = chosen.analyze(lay, centripetal=centripetal, at=point, condition_seconds=condition_time,
                               ambiguities=ambiguities, sigma=with_sigma)  # fmt: skip
    render = render_view if chosen.physical else render_rank
    if not with_sigma:
        return emit(report, as_json, "rank", render, quiet=quiet, verbose=verbose)
    from observa.render.sigma import render_snapshot
    from observa.model.units import state_units

    prior = None
    if chosen.physical:  # what "in name only" is measured against: the filter's prior
        from observa.filter.stochastic import prior_sigma
        from observa.model.physical import PhysicalModel

        model = PhysicalModel.of(lay)
        prior = dict(zip(model.states, map(float, prior_sigma(model))))

    def with_bound(r, units, **args):
        render(r, **args)
        if not quiet:
            render_snapshot(r, units, prior)

    units = state_units(report.states, lay)  # a bias is in its sensor's reading unit
    return emit(report, as_json, "rank", with_bound, context={"units": units}, quiet=quiet, verbose=verbose)

SPEC = Command(
    rank,
    rank_or_view_json,
    contract=("view", "states", "measurements", "rank", "generic_rank", "observable", "confounded", "unseen",
              "directions", "combinations"),
    examples=(("layouts/robosub.toml",), ("layouts/robosub.toml", "--view", "dynamic"),
              ("layouts/depth3.toml", "--view", "local", "--ambiguities")),
    values={"--at": "roll=10", "--condition-time": "0.5"},
)
