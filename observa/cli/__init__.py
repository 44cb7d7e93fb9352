"""The command line: each command gathers its arguments, calls one analysis
function and hands the result to one renderer.  Heavy imports (numpy, sympy,
rich) happen inside the commands so that ``--help`` and ``--version`` stay
fast.

Exit codes: 0 success, 1 a check or verification did not hold, 2 bad input
or usage (message on stderr, no traceback unless ``--debug``); anything else
is a bug.
"""

from __future__ import annotations

import sys

import click

from observa import __version__

from observa.errors import ObservaError

EXIT_BUG = 70  # EX_SOFTWARE: anything we did not mean to raise

VIEWS = ("emission", "local", "dynamic")  # the keys of observa.analysis.views.VIEWS (a test checks)


class UsageError(ObservaError, ValueError):
    """A command-line argument that does not make sense."""


def parse_at(text: str | None) -> dict:
    """``roll=10,w_z=0`` -> ``{"roll": 10.0, "w_z": 0.0}``; the view checks the names."""
    out: dict = {}
    for item in (text or "").split(",") if text else ():
        name, sep, value = item.partition("=")
        if not sep:
            raise UsageError(f"--at {item!r}: expected name=value, e.g. --at roll=10,w_z=0")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise UsageError(f"--at {name.strip()}={value}: not a number") from None
    return out

view_option = click.option(
    "--view",
    type=click.Choice(VIEWS),
    default="emission",
    show_default=True,
    help="emission: the seed page's linear matrix in feature states.",
)
centripetal_option = click.option(
    "--centripetal",
    type=click.Choice(("full", "diagonal")),
    default=None,
    help="Override the layout's [model] centripetal (full physics, or the page's diagonal model).",
)
json_option = click.option("--json", "as_json", is_flag=True, help="Machine output on stdout, nothing else.")
quiet_option = click.option("--quiet", is_flag=True, help="One summary line.")
layout_argument = click.argument("layout", type=click.Path(dir_okay=True, path_type=str))


def layout_options(command):
    """LAYOUT plus the options every layout analysis takes."""
    for option in (quiet_option, json_option, centripetal_option, view_option, layout_argument):
        command = option(command)
    return command


def _emit(report, as_json: bool, to_json, render, **render_args) -> int:
    """One result, one renderer: JSON on stdout, or the rich view."""
    if as_json:
        from observa.render.terminal import print_json

        print_json(to_json(report))
    else:
        render(report, **render_args)
    return 0


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="observa")
@click.option("--debug", is_flag=True, help="Show a traceback on errors.")
def cli(debug: bool) -> None:
    """What a sensor layout can and cannot know, before you build it.

    \b
    Example:
        observa rank layouts/robosub.toml
    """


def _load(path: str, view: str = "emission", allowed=("emission",)):
    from observa.layout import load_layout

    if view not in allowed:
        raise UsageError(f"--view {view}: this command takes {' or '.join(allowed)}")
    return load_layout(path)


@cli.command()
@layout_options
@click.option("--condition-time", type=click.FloatRange(0), default=1.0, show_default=True,
              metavar="SECONDS", help="Time for the exact degeneracy condition (0: skip it).")
@click.option("--at", "at", default=None, metavar="NAME=VALUE,...",
              help="local/dynamic: the operating point (angles in degrees), e.g. roll=10,w_z=0.")
@click.option("--ambiguities", is_flag=True,
              help="local/dynamic: search for other states that give the same readings.")
def rank(layout: str, view: str, centripetal: str | None, as_json: bool, quiet: bool,
         condition_time: float, at: str | None, ambiguities: bool) -> int:  # fmt: skip
    """Rank, a verdict per state, confounded groups and their combinations.

    \b
    Examples:
        observa rank layouts/robosub.toml
        observa rank layouts/accelerometers4_full.toml --centripetal diagonal --json
        observa rank layouts/robosub.toml --view dynamic
        observa rank layouts/robosub.toml --view local --at w_x=0,w_y=0,w_z=0
    """
    from observa import render

    from observa.analysis.views import VIEWS as REGISTERED

    lay = _load(layout, view, VIEWS)
    chosen = REGISTERED[view]
    if not chosen.physical and (at or ambiguities):
        raise UsageError("--at and --ambiguities apply to the local and dynamic views")
    if chosen.physical and centripetal == "diagonal":
        raise UsageError(f"--centripetal diagonal: the {view} view is the full physics")
    report, _ = chosen.analyze(lay, centripetal=centripetal, at=parse_at(at), condition_seconds=condition_time,
                               ambiguities=ambiguities)  # fmt: skip
    if chosen.physical:
        return _emit(report, as_json, render.view_json, render.render_view, quiet=quiet)
    return _emit(report, as_json, render.rank_json, render.render_rank, quiet=quiet)


@cli.command()
@layout_options
def deps(layout: str, view: str, centripetal: str | None, as_json: bool, quiet: bool) -> int:
    """The seed page's column removal: the rank drop for each column and pair.

    \b
    Example:
        observa deps layouts/accelerometers4_diagonal.toml
    """
    from observa import render
    from observa.analysis.deps import analyze_deps

    if view != "emission" and centripetal == "diagonal":
        raise UsageError(f"--centripetal diagonal: the {view} view is the full physics")
    from observa.analysis.views import VIEWS as REGISTERED

    report = analyze_deps(_load(layout, view, VIEWS), centripetal, REGISTERED[view])
    return _emit(report, as_json, render.deps_json, render.render_deps, quiet=quiet)


@cli.command()
@layout_argument
@click.option("--view", type=click.Choice(("dynamic",)), default="dynamic", show_default=True,
              help="The view whose verdicts the filter checks.")
@centripetal_option
@json_option
@quiet_option
@click.option("--motion", type=click.Choice(("excite", "still", "cruise", "tumble")), default="excite",
              show_default=True, help="The simulated trajectory.")
@click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=60.0, show_default=True,
              help="Seconds of motion.")
@click.option("--rate", type=click.FloatRange(min=0, min_open=True), default=100.0, show_default=True,
              help="Samples per second.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of motion, noise and start.")
@click.option("--plot", "plot_path", default=None, metavar="FILE.png", help="Error and ±3σ per state.")
def verify(layout: str, view: str, centripetal: str | None, as_json: bool, quiet: bool, motion: str,
           duration: float, rate: float, seed: int, plot_path: str | None) -> int:  # fmt: skip
    """Run a filter on simulated data and check every dynamic verdict; exit 1 on a disagreement.

    \b
    Example:
        observa verify layouts/robosub.toml
        observa verify layouts/gyroscope_magnetometer.toml --duration 30 --plot run.png
    """
    from observa import render
    from observa.filter.verify import plot, verify as run_verify

    lay = _load(layout, view, ("dynamic",))
    if centripetal == "diagonal":
        raise UsageError("--centripetal diagonal: the simulator and the filter are the full physics")
    if plot_path:
        import importlib.util

        from pathlib import Path

        if importlib.util.find_spec("matplotlib") is None:
            raise UsageError("--plot needs matplotlib: pip install 'observa-sensors[plot]'")
        folder = Path(plot_path).resolve().parent
        if not folder.is_dir():
            raise UsageError(f"--plot {plot_path}: no folder {folder}")
    report = run_verify(lay, motion, duration, rate, seed)
    if plot_path:
        plot(report, report.checks, plot_path)
    _emit(report, as_json, render.verify_json, render.render_verify, quiet=quiet)
    return 0 if report.passed else 1


def _parse_with(pairs: tuple) -> dict:
    """``KEY=VALUE`` options as layout keys; each VALUE is read as a TOML value
    (``true``, ``0.1``, ``["x", "y"]``), never evaluated, else as a string."""
    import tomllib


    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"--with {pair!r}: expected KEY=VALUE, e.g. --with bias=true")
        try:
            out[key.strip()] = tomllib.loads(f"v = {value}")["v"]
        except tomllib.TOMLDecodeError:
            out[key.strip()] = value
    return out


@cli.command()
@click.argument("target")
@view_option
@centripetal_option
@click.option("--with", "with_", multiple=True, metavar="KEY=VALUE", help="A layout key for the sensors of TYPE.")
@click.option("--max", "max_count", type=click.IntRange(2, 64), default=12, show_default=True,
              help="Largest count tried for a TYPE.")
@json_option
def minimum(target: str, view: str, centripetal: str | None, with_: tuple, max_count: int, as_json: bool) -> int:
    """Minimum sensor counts: for a sensor TYPE, or which sensors of a LAYOUT are spare.

    \b
    Examples:
        observa minimum depth
        observa minimum accelerometer --centripetal diagonal
        observa minimum gyroscope --with bias=true
        observa minimum layouts/robosub.toml
        observa minimum layouts/depth4.toml --view local
    """
    import difflib
    from pathlib import Path

    from observa import render
    from observa.analysis.minimum import minimum_for_layout, minimum_for_type
    from observa.analysis.views import VIEWS as REGISTERED
    from observa.sensors import REGISTRY

    if target in REGISTRY:
        if view != "emission" and centripetal == "diagonal":
            raise UsageError(f"--centripetal diagonal: the {view} view is the full physics")
        report = minimum_for_type(target, _parse_with(with_), centripetal or "full", max_count, REGISTERED[view])
        return _emit(report, as_json, render.minimum_json, render.render_minimum)
    if not Path(target).exists():
        hint = difflib.get_close_matches(target, list(REGISTRY), n=1, cutoff=0.5)
        extra = f"; did you mean {hint[0]!r}?" if hint else f" (types: {', '.join(REGISTRY)})"
        raise UsageError(f"{target!r} is neither a sensor type nor a layout file{extra}")
    if with_:
        raise UsageError("--with applies to a sensor TYPE, not to a layout")
    if view != "emission" and centripetal == "diagonal":
        raise UsageError(f"--centripetal diagonal: the {view} view is the full physics")
    report = minimum_for_layout(_load(target, view, VIEWS), centripetal, REGISTERED[view])
    return _emit(report, as_json, render.spare_json, render.render_spare)


@cli.command()
@layout_argument
@centripetal_option
@click.option("--latex", "fmt", flag_value="latex", help="LaTeX bmatrix times the state vector.")
@click.option("--markdown", "fmt", flag_value="markdown", help="A Markdown table.")
@json_option
def matrix(layout: str, centripetal: str | None, fmt: str | None, as_json: bool) -> int:
    """The symbolic emission matrix: rows are readings, columns are states.

    \b
    Example:
        observa matrix layouts/accelerometers4.toml --markdown
    """
    from observa import render
    from observa.model.emission import build_emission

    model = build_emission(_load(layout), centripetal)
    H = model.symbolic()
    return _emit((model, H), as_json, lambda mh: render.matrix_json(*mh),
                 lambda mh: render.render_matrix(*mh, fmt or "table"))  # fmt: skip


@cli.command()
@json_option
def sensors(as_json: bool) -> int:
    """The sensor types, their layout keys and the states they bring.

    \b
    Example:
        observa sensors
    """
    from observa import render
    from observa.sensors import REGISTRY

    return _emit(REGISTRY.values(), as_json, render.sensors_json, render.render_sensors)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI and map every outcome to an exit code."""
    from observa.errors import ObservaError

    args = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in args
    try:
        code = cli.main(args=args, prog_name="observa", standalone_mode=False)
    except click.exceptions.Exit as exc:
        code = exc.exit_code
    except click.ClickException as exc:
        exc.show()
        code = exc.exit_code
    except click.exceptions.Abort:
        sys.stderr.write("observa: aborted\n")
        code = 1
    except ObservaError as exc:
        if debug:
            raise
        from observa.render.terminal import error

        error(str(exc))
        code = 2
    except KeyboardInterrupt:
        code = 130
    except Exception as exc:  # a bug: say so plainly, keep the traceback for --debug
        if debug:
            raise
        sys.stderr.write(
            f"observa: internal error ({type(exc).__name__}: {exc}); this is a bug, "
            "run again with --debug for the traceback\n"
        )
        code = EXIT_BUG
    sys.exit(code or 0)
