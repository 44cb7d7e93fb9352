"""``observa suggest``: which sensors to add, where, and which to take off."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import suggest_json

from observa.cli.options import (
    MOTIONS,
    VIEWS,
    UsageError,
    emit,
    flagged,
    json_option,
    layout_argument,
    load_checked,
    parse_with,
    plot_checked,
    quiet_option,
)


def parse_add(text: str | None) -> tuple:
    """``TYPE[=N]`` -> ``(type, N or None)``.

    >>> parse_add("depth=2"), parse_add("gnss")
    (('depth', 2), ('gnss', None))
    """
    if text is None:
        return None, None
    kind, sep, n = text.partition("=")
    if not sep:
        return kind.strip(), None
    try:
        count = int(n)
    except ValueError:
        raise UsageError(f"--add {text}: expected TYPE or TYPE=N with N a whole number, e.g. --add depth=2") from None
    if count < 1:
        raise UsageError(f"--add {text}: add at least 1 sensor")
    return kind.strip(), count


@click.command()
@layout_argument
@click.option("--add", "add", default=None, metavar="TYPE[=N]",
              help="The sensor type to add, and how many [default: the cheapest type, as many as needed].")
@click.option("--with", "with_", multiple=True, metavar="KEY=VALUE",
              help="A layout key of the added sensors, e.g. --with noise=0.002 or --with axes=['x'].")
@click.option("--target", "targets", multiple=True, metavar="STATES",
              help="States to make observable, comma-separated [default: [requirements].observable, else the "
                   "states not determined yet, biases left out].")
@click.option("--view", type=click.Choice(VIEWS), default=None,
              help="The view the targets are judged in  [default: the layout's [requirements].view, else local]. "
                   "emission: the linear matrix in feature states; local: the Jacobian at one operating point; "
                   "dynamic: over a window of time under the motion model.")
@click.option("--criterion", type=click.Choice(("d", "a", "e")), default="d", show_default=True,
              help="d: log det of the targets' information; a: the sum of their variances; e: the worst one.")
@click.option("--step", type=click.FloatRange(min=0, min_open=True), default=None, metavar="METRES",
              help="Grid step of the [mounting] box [default: 10 points along its longest side].")
@click.option("--remove", "remove", is_flag=False, flag_value=0, default=None, type=click.IntRange(min=0),
              metavar="[N]", help="Rank the sensors by what losing each costs; with N, the best N to drop.")
@click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=None,
              help="σ from the bound over time along --motion, this many seconds.")
@click.option("--motion", type=click.Choice(MOTIONS), default="excite", show_default=True,
              help="The trajectory of --duration.")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of the operating point, the generic sensors and the motion (the answer depends on it "
                   "near a singular point; there is no --at).")
@click.option("--write", "write_path", default=None, metavar="NEW.toml",
              help="Write the layout with the changes (comments and order kept).")
@click.option("--plot", "plot_path", default=None, metavar="FILE.png",
              help="Top and side views of the box, the candidates and the chosen points.")
@json_option
@quiet_option
def suggest(layout: str, add: str | None, with_: tuple, targets: tuple, view: str, criterion: str,
            step: float | None, remove: int | None, duration: float | None, motion: str, seed: int,
            write_path: str | None, plot_path: str | None, as_json: bool, quiet: bool) -> int:  # fmt: skip
    """Where to put the next sensor, which kind to buy, which to take off.

    \b
    Examples:
        observa suggest layouts/depth3_box.toml --add depth --view emission
        observa suggest layouts/gyroscopes_bias.toml --target yaw
        observa suggest layouts/robosub.toml --remove 2 --json
    """
    import sys

    from observa.analysis.placement import suggest as run
    from observa.analysis.views import VIEWS as REGISTERED
    from observa.errors import InputError
    from observa.render.suggest import progress_for, render_suggest

    kind, count = parse_add(add)
    names = tuple(t.strip() for group in targets for t in group.split(",") if t.strip())
    if targets and not names:
        raise UsageError("--target: name at least one state, e.g. --target yaw")
    ctx = click.get_current_context()
    if duration is None and ctx.get_parameter_source("motion") is not click.core.ParameterSource.DEFAULT:
        raise UsageError("--motion: the trajectory of a bound over time; give --duration too")
    lay = load_checked(layout, view or "local", VIEWS)
    if view is None:  # [requirements] whole: its view, as observa check judges the layout
        view = lay.requirements.view if lay.requirements is not None else "local"
    plot_checked(plot_path)  # before the search: a missing matplotlib, format or folder is said at once
    if write_path:
        from observa.layout.editing import edited_text

        try:
            edited_text(layout, (), (), write_path)  # an inline sensors array is refused before the search
        except InputError as exc:
            raise UsageError(f"--write {exc}") from None
    bar = None if as_json or quiet else progress_for(sys.stderr)
    try:
        result = run(lay, REGISTERED[view], targets=names or None, add=kind, count=count,
                     options=parse_with(with_) or None, criterion=criterion, step=step, remove=remove,
                     duration=duration, motion=motion, seed=seed, progress=bar)  # fmt: skip
    except InputError as exc:
        raise flagged(exc) from None
    finally:
        if bar is not None:
            bar.close()
    if write_path:
        from observa.layout.editing import write_edited

        try:
            write_edited(layout, write_path, tuple(a.table() for a in result.added), result.drop)
        except InputError as exc:
            raise UsageError(f"--write {exc}") from None
        sys.stderr.write(f"observa: layout written to {write_path}\n")  # stderr: --json stdout stays JSON
    if plot_path:
        from observa.render.suggest import plot_suggest

        try:
            plot_suggest(result, plot_path)
        except InputError as exc:
            raise flagged(exc, plot_path) from None
        sys.stderr.write(f"observa: plot written to {plot_path}\n")
    return emit(result, as_json, "suggest", render_suggest, quiet=quiet)


SPEC = Command(
    suggest,
    suggest_json,
    contract=("feasible", "helpful_types", "added", "removable", "before", "after", "criterion", "bound_gap"),
    examples=(("layouts/depth3_box.toml", "--add", "depth", "--view", "emission"),),
    values={"--add": "depth", "--with": "noise=0.01", "--target": "p_z", "--step": "0.2", "--remove": "0",
            "--duration": "1", "--seed": "1", "--write": "{tmp}/new.toml", "--plot": "{tmp}/suggest.png"},
)
