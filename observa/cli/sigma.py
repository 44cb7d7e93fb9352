"""``observa sigma``: the posterior Cramér–Rao σ of every state over time."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import sigma_json

from observa.cli.options import (MOTIONS, UsageError, emit, flagged, json_option, layout_argument, load_checked,
                                 plot_checked)


def parse_targets(pairs: tuple) -> dict:
    """``STATE=VALUE`` targets (SI units; angles in degrees, as people read them)."""
    import math

    from observa.model.units import ANGLES

    out = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        try:
            number = float(value) if sep else math.nan
        except ValueError:
            number = math.nan
        if not sep or not name.strip() or not math.isfinite(number):
            raise UsageError(f"--target {pair!r}: expected STATE=VALUE, e.g. --target yaw=0.5")
        if not number > 0:
            raise UsageError(f"--target {pair}: a standard deviation above zero")
        out[name.strip()] = math.radians(number) if name.strip() in ANGLES else number
    return out


@click.command()
@layout_argument
@click.option("--motion", type=click.Choice(MOTIONS), default="excite", show_default=True,
              help="The simulated trajectory the bound is taken along.")
@click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=60.0, show_default=True,
              help="Seconds of motion.")
@click.option("--rate", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Samples per second  [default: the layout's [model] rate, 100 Hz unless set].")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the motion.")
@click.option("--target", "targets", multiple=True, metavar="STATE=VALUE",
              help="Report when STATE's σ first reaches VALUE (SI; angles in degrees).")
@click.option("--plot", "plot_path", default=None, metavar="FILE.png", help="σ(t) per state, log axes.")
@json_option
def sigma(layout: str, motion: str, duration: float, rate: float, seed: int, targets: tuple,
          plot_path: str | None, as_json: bool) -> int:  # fmt: skip
    """How well over time: each state's Cramér–Rao σ along a simulated motion.

    \b
    Examples:
        observa sigma layouts/gyroscope_magnetometer.toml --duration 30
        observa sigma layouts/robosub.toml --target yaw=0.5 --json
    """
    from observa.errors import InputError
    from observa.filter.bound import bound_over_time
    from observa.render.sigma import render_sigma

    lay = load_checked(layout)
    plot_checked(plot_path)  # before the run
    rate = rate or lay.rate
    try:
        report = bound_over_time(lay, motion, duration, rate, seed, parse_targets(targets))
    except InputError as exc:
        # the run's size is the product of two options: name both, with their values
        raise (UsageError(f"--duration {duration:g}, --rate {rate:g}: {exc}") if exc.about == "run" else flagged(exc)) from None
    if plot_path:
        from observa.render.sigma import plot_sigma

        try:
            plot_sigma(report, plot_path)
        except InputError as exc:
            raise flagged(exc, plot_path) from None
        import sys

        sys.stderr.write(f"observa: plot written to {plot_path}\n")  # stderr: --json stdout stays JSON
    return emit(report, as_json, "sigma", render_sigma)


SPEC = Command(
    sigma,
    sigma_json,
    contract=("states", "times", "sigma", "steady_state", "units"),
    examples=(("layouts/depth4.toml", "--duration", "2", "--rate", "20"),),
    values={"--duration": "1", "--rate": "20", "--seed": "1", "--target": "roll=5", "--plot": "{tmp}/sigma.png"},
    quick=("--duration", "1", "--rate", "20"),
)
