"""``observa verify``: a filter on simulated data checks every dynamic verdict."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report.runs import verify_or_runs_json

from observa.cli.options import (
    MOTIONS,
    UsageError,
    centripetal_option,
    emit,
    flagged,
    full_physics,
    json_option,
    layout_argument,
    load_checked,
    plot_checked,
    quiet_option,
    view_named,
    where_from,
    where_option,
)  # fmt: skip


@click.command()
@layout_argument
@click.option("--view", type=click.Choice(("dynamic",)), default="dynamic", show_default=True,
              help="The view whose verdicts the filter checks.")
@centripetal_option
@json_option
@quiet_option
@click.option("--motion", type=click.Choice(MOTIONS), default="excite",
              show_default=True, help="The simulated trajectory.")
@click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=60.0, show_default=True,
              help="Seconds of motion.")
@click.option("--rate", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Samples per second  [default: the layout's [model] rate, 100 Hz unless set].")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of motion, noise and start.")
@click.option("--plot", "plot_path", default=None, metavar="FILE.png", help="Error and ±3σ per state.")
@click.option("-v", "--verbose", is_flag=True, help="Also how each state was judged (priors, a 10× wider prior).")
@click.option("--runs", type=click.IntRange(min=2, max=100_000), default=None, metavar="N",
              help="Monte Carlo: N seeded runs, the ANEES of every state against its 95 % χ² bounds, for the "
                   "standard EKF and the invariant EKF beside it; exit 1 if the standard EKF is overconfident.")
@where_option
def verify(layout: str, view: str, centripetal: str | None, as_json: bool, quiet: bool, motion: str,
           duration: float, rate: float, seed: int, plot_path: str | None, verbose: bool, runs: int | None,
           workers: int | None, scheduler: str | None, dashboard: bool) -> int:  # fmt: skip
    """Run a filter on simulated data: does it learn what the bound predicts? Exit 1 if not.

    With --runs N: is it consistent? N seeded runs (on --workers or a dask
    --scheduler, as observa sweep), each state's average NEES against its
    χ² bounds, the standard EKF beside the invariant EKF (docs/filter.md).

    \b
    Examples:
        observa verify layouts/robosub.toml --duration 20
        observa verify layouts/gyroscope_magnetometer.toml --duration 10 --plot run.png
        observa verify layouts/gyroscope_magnetometer.toml --runs 8 --duration 5 --rate 50
    """
    from observa.filter.verify import verify as run_verify
    from observa.render.verify import render_verify

    lay = load_checked(layout, view, ("dynamic",))
    full_physics(view_named(view), centripetal, "the simulator and the filter are")
    if runs is None and (workers is not None or scheduler or dashboard):
        raise UsageError("--workers, --scheduler and --dashboard spread the runs of --runs N: add --runs")
    if runs is not None:
        return _monte_carlo(lay, motion, duration, rate or lay.rate, seed, runs, where_from(workers, scheduler, dashboard),
                            plot_path, as_json, quiet)  # fmt: skip
    plot_checked(plot_path)
    import math

    from observa.errors import ResourceError

    rate = rate or lay.rate
    for flag, value in (("--duration", duration), ("--rate", rate)):
        if not math.isfinite(value):
            raise UsageError(f"{flag} {value}: not a finite number")
    try:
        report = run_verify(lay, motion, duration, rate, seed)
    except ResourceError as exc:
        raise UsageError(f"--duration {duration:g} × --rate {rate:g} = {exc}; lower --duration or --rate") from None
    from observa.model.units import state_units

    units = state_units([c.state for c in report.checks], lay)  # a bias is in its sensor's reading unit
    if plot_path:
        from observa.errors import InputError
        from observa.render.plot import plot

        try:
            plot(report, report.checks, plot_path, units)
        except InputError as exc:
            raise flagged(exc, plot_path) from None
        import sys

        sys.stderr.write(f"observa: plot written to {plot_path}\n")  # stderr: --json stdout stays JSON
    emit(report, as_json, "verify", render_verify, context={"units": units}, quiet=quiet, verbose=verbose)
    return 0 if report.passed else 1


def _monte_carlo(lay, motion, duration, rate, seed, runs, where, plot_path, as_json, quiet) -> int:
    import math
    import sys

    from observa.errors import InputError, ResourceError
    from observa.filter.runs import monte_carlo
    from observa.render.runs import render_runs
    from observa.render.sweep import SweepBar

    if plot_path:
        raise UsageError("--plot draws one run: leave out --runs")
    for flag, value in (("--duration", duration), ("--rate", rate)):
        if not math.isfinite(value):
            raise UsageError(f"--duration {value}: not a finite number" if flag == "--duration" else
                             f"--rate {value}: not a finite number")  # fmt: skip
    bar = None if as_json or quiet else SweepBar.on(sys.stderr, "observa verify", "runs")
    try:
        report = monte_carlo(lay, motion, duration, rate, seed, runs, where, progress=bar)
    except ResourceError as exc:
        raise UsageError(f"--duration {duration:g} × --rate {rate:g} = {exc}; lower --duration or --rate") from None
    except InputError as exc:
        raise UsageError(str(exc)) from None
    finally:
        if bar:
            bar.close()
    emit(report, as_json, "verify", render_runs, quiet=quiet)
    return 1 if report.overconfident else 0


SPEC = Command(
    verify,
    verify_or_runs_json,
    contract=("view", "states", "agreement"),
    contract_in="single",  # --runs N has keys of its own
    examples=(("layouts/depth4.toml", "--duration", "5", "--rate", "20"),
              ("layouts/gyroscope_magnetometer.toml", "--runs", "4", "--duration", "2", "--rate", "20")),
    values={"--duration": "1", "--rate": "20", "--seed": "1", "--plot": "{tmp}/verify.png", "--runs": "2",
            "--scheduler": "tcp://127.0.0.1:9",  # without --runs: refused at once
            "--workers": "1"},
    quick=("--duration", "1", "--rate", "20"),
)
