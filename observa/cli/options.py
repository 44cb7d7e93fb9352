"""What every command shares: its options, the layout argument, reading
``KEY=VALUE`` text, and the one place a result leaves as JSON or a table.

Only click is imported at module level, so that ``--help`` stays fast.
"""

from __future__ import annotations

import click

from observa.errors import ObservaError

from observa.vocabulary import CENTRIPETAL_MODELS as CENTRIPETAL
from observa.vocabulary import MOTIONS, VIEWS  # noqa: F401  (the commands' choices)


class UsageError(ObservaError, ValueError):
    """A command-line argument that does not make sense (exit code 2).

    Its message names the option, as the user typed it: ``--at pitch: ...``.
    """


#: The option that carries each input an analysis names in an
#: :class:`~observa.errors.InputError`'s ``about`` (the analyses never speak
#: in flags; the command line alone knows which option it was).
FLAG_OF = {"targets": "--target", "kind": "--add", "options": "--with", "step": "--step", "duration": "--duration",
           "motion": "--motion", "remove": "--remove", "view": "--view", "ref": "--diff", "plot": "--plot",
           "node": "--node"}  # fmt: skip


def flagged(exc, value: str | None = None):
    """``exc`` in the command line's words: a :class:`UsageError` led by the
    option its ``about`` names (and ``value``, as typed), or ``exc`` itself
    when no option carried that input (a layout key, or nothing named).

    >>> from observa.errors import InputError
    >>> str(flagged(InputError("no such ref", about="ref"), "main"))
    '--diff main: no such ref'
    >>> str(flagged(InputError("target 'yw': not a state of this view", about="targets")))
    "--target 'yw': not a state of this view"
    """
    flag = FLAG_OF.get(getattr(exc, "about", None))
    if flag is None:
        return exc
    text = str(exc)
    if value is not None:
        return UsageError(f"{flag} {value}: {text}")
    if text.startswith("target "):  # "target 'yw': ..." names its value already
        return UsageError(f"{flag} {text.removeprefix('target ')}")
    return UsageError(f"{flag}: {text}")


view_option = click.option(
    "--view",
    type=click.Choice(VIEWS),
    default="emission",
    show_default=True,
    help="emission: the linear matrix of the Palouse RoboSub page, readings linear in feature states; "
    "local: the Jacobian of the readings in physical states at one operating point; dynamic: "
    "observability over a window of time under the motion model.",
)
centripetal_option = click.option(
    "--centripetal",
    type=click.Choice(CENTRIPETAL),
    default=None,
    help="Override the layout's [model] centripetal: full (all of w×(w×p)) or diagonal (the squares "
    "w_i² only, as the RoboSub page writes it).",
)
json_option = click.option("--json", "as_json", is_flag=True, help="Machine output on stdout, nothing else.")
quiet_option = click.option("--quiet", is_flag=True, help="One summary line.")
def bundled_or_file(path: str) -> str:
    """``path``, or for a bare name that is not a file the bundled layout of
    that name (``robosub``), said on stderr with the file it read."""
    from pathlib import Path

    if Path(path).exists() or "/" in path or "\\" in path:
        return path
    from observa.layout.bundled import find

    found = find(path)
    if found is None:
        return path
    import sys

    sys.stderr.write(f"observa: note: {path} is the bundled layout {found}\n")
    return str(found)


layout_argument = click.argument("layout", type=click.Path(dir_okay=True, path_type=str),
                                 callback=lambda ctx, param, value: bundled_or_file(value))


def layout_options(command):
    """LAYOUT plus the options every layout analysis takes."""
    for option in (quiet_option, json_option, centripetal_option, view_option, layout_argument):
        command = option(command)
    return command


def emit(result, as_json: bool, command: str, render, *, context: dict | None = None, **render_args) -> int:
    """One result, one renderer: the ``command`` report as JSON on stdout, or
    the rich view.  ``context``: what the result does not carry and both
    need (``units``: ``{state: unit}`` from the layout, which knows its
    biases), passed to the JSON builder and to the renderer."""
    context = context or {}
    if as_json:
        from observa.cli.commands import to_json
        from observa.render.terminal import print_json

        print_json(to_json(command, result, **context))
    else:
        render(result, **context, **render_args)
    return 0


def load_checked(path: str, view: str = "emission", allowed=("emission",)):
    """The layout at ``path``, once ``view`` is known to be one this command takes."""
    from observa.layout import load_layout

    if view not in allowed:
        raise UsageError(f"--view {view}: this command takes {' or '.join(allowed)}")
    layout = load_layout(path)
    warn(layout.warnings)
    note(layout.notes)
    return layout


def note(lines) -> None:
    """How the reader read what it converted (units, a Kalibr file), on stderr."""
    import sys

    from observa.render.terminal import wrapped

    for line in lines:
        sys.stderr.write(wrapped(f"observa: note: {line}") + "\n")


def warn(lines) -> None:
    """The layout's warnings (likely unit slips), once, on stderr: never in
    ``--json`` stdout.  Plain text, like errors: they end up in CI logs."""
    import sys

    for line in lines:
        from observa.render.terminal import wrapped

        sys.stderr.write(wrapped(f"observa: warning: {line}") + "\n")


def view_named(name: str):
    """The analysis's view object for a ``--view`` choice."""
    from observa.analysis.views import VIEWS as REGISTERED

    return REGISTERED[name]


def full_physics(view, centripetal: str | None, subject: str | None = None) -> None:
    """A physical view has no diagonal model: refuse ``--centripetal diagonal`` there."""
    if view.physical and centripetal == "diagonal":
        raise UsageError(f"--centripetal diagonal: {subject or f'the {view.name} view is'} the full physics")


def parse_with(pairs: tuple) -> dict:
    """``KEY=VALUE`` options as layout keys; each VALUE is read as a TOML value
    (``true``, ``0.1``, ``["x", "y"]``), never evaluated, else as a string.

    >>> parse_with(("bias=true", "axes=['x', 'y']", "name=gyro"))
    {'bias': True, 'axes': ['x', 'y'], 'name': 'gyro'}
    """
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


def parse_at(text: str | None, states: tuple) -> dict:
    """``--at roll=10,w_z=0`` -> ``{"roll": 10.0, "w_z": 0.0}`` (angles in
    degrees); the view checks the names and values
    (:func:`observa.analysis.views.physical.check_point`).

    >>> parse_at("roll=10, w_z=0", ("roll", "pitch", "w_z"))
    {'roll': 10.0, 'w_z': 0.0}
    >>> parse_at("rol=10", ("roll", "pitch"))
    Traceback (most recent call last):
    ...
    observa.cli.options.UsageError: --at rol: not a state of this view; did you mean 'roll'?
    """
    from observa.analysis.views.physical import check_point
    from observa.errors import InputError

    out: dict = {}
    for item in text.split(",") if text else ():
        name, sep, value = item.partition("=")
        if not sep:
            raise UsageError(f"--at {item!r}: expected name=value, e.g. --at roll=10,w_z=0")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise UsageError(f"--at {name.strip()}={value}: not a number") from None
    try:
        return check_point(out, states)
    except InputError as exc:
        raise UsageError("--at " + str(exc).removeprefix("operating point ")) from None


def where_option(command):
    """``--workers``, ``--scheduler`` and ``--dashboard``: where the work runs
    (``sweep`` and ``verify --runs``)."""
    for option in (
        click.option("--dashboard", is_flag=True,
                     help="With --workers: serve dask's dashboard on 127.0.0.1 (off by default; needs bokeh)."),
        click.option("--scheduler", default=None, metavar="ADDRESS",
                     help="Join the dask cluster at ADDRESS (tcp://host:8786; default: $DASK_SCHEDULER_ADDRESS). "
                          "Tasks travel pickled: join only a cluster you trust."),
        click.option("--workers", type=click.IntRange(min=1, max=4096), default=None, metavar="N",
                     help="N single-threaded worker processes on this machine (a dask LocalCluster on "
                          "127.0.0.1, or a process pool without dask)  [default: the cores; a job below a second "
                          "runs in this process]"),
    ):
        command = option(command)
    return command


def where_from(workers: int | None, scheduler: str | None, dashboard: bool):
    """The :class:`observa.cluster.Where` the options ask for; the scheduler
    address from the environment only when neither option is given."""
    import os

    from observa.cluster import Where

    if workers is not None and scheduler:
        raise UsageError("--workers and --scheduler: one or the other (a joined cluster has its own workers)")
    if scheduler is None and workers is None:
        scheduler = os.environ.get("DASK_SCHEDULER_ADDRESS") or None
    if dashboard and scheduler:
        raise UsageError("--dashboard: the cluster at --scheduler serves its own dashboard, if any")
    return Where(workers=workers, scheduler=scheduler, dashboard=dashboard)


def made_at() -> str:
    """Now, in UTC, to the second; ``SOURCE_DATE_EPOCH`` when set (a
    reproducible build: the same page byte for byte)."""
    import os
    from datetime import datetime, timezone

    epoch = os.environ.get("SOURCE_DATE_EPOCH", "").strip()
    when = datetime.fromtimestamp(int(epoch), timezone.utc) if epoch.isdigit() else datetime.now(timezone.utc)
    return when.isoformat(timespec="seconds")


def command_text(ctx: click.Context) -> str:
    """The command that made a file, as it could be typed again: the
    arguments given, in the command's own order (a page says what made it)."""
    import shlex

    words = []
    for param in ctx.command.params:
        value = ctx.params.get(param.name)
        if ctx.get_parameter_source(param.name) is click.core.ParameterSource.DEFAULT or value is None:
            continue
        values = [f"{v:g}" if isinstance(v, float) else str(v)
                  for v in (value if isinstance(value, (tuple, list)) else [value])]  # fmt: skip
        if isinstance(param, click.Argument):
            words += values
        elif getattr(param, "is_flag", False):
            words += [param.opts[-1]] if value else []
        else:
            for v in values:
                words += [param.opts[-1], v]
    return shlex.join([*ctx.command_path.split(), *words])


def plot_checked(path: str | None) -> None:
    """``--plot PATH`` before any work: matplotlib and a format it writes
    (:func:`observa.render.plot.check_plot`), said with the option and the
    path as typed, and a file that can be made there (:func:`writable`)."""
    if not path:
        return
    from observa.errors import InputError
    from observa.render.plot import check_plot

    try:
        check_plot(path)
    except InputError as exc:
        raise flagged(exc, path) from None
    writable(path, "--plot")


def writable(path: str, flag: str) -> None:
    """Before any analysis: ``path`` is a file that can be made (its folder
    exists, it is not a folder itself)."""
    from pathlib import Path

    target = Path(path)
    if target.is_dir():
        raise UsageError(f"{flag} {path}: is a folder; give a file name")
    folder = target.resolve().parent
    if not folder.is_dir():
        raise UsageError(f"{flag} {path}: no folder {folder}")


def write_atomically(path: str, flag: str, write) -> None:
    """``write(temporary path)``, then the temporary file renamed onto
    ``path``: a failure leaves no half-written file (and an older one as it
    was)."""
    import os
    import tempfile
    from pathlib import Path

    from observa.errors import InputError

    target = Path(path)
    temporary = None
    try:
        fd, temporary = tempfile.mkstemp(prefix=".observa-", suffix=target.suffix, dir=target.resolve().parent)
        os.close(fd)
        write(temporary)
        os.replace(temporary, target)
    except (OSError, InputError) as exc:
        if temporary is not None and os.path.exists(temporary):
            os.unlink(temporary)
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc).removeprefix(f"{temporary}: ")
        said = reason.startswith("cannot write it")  # a renderer's own (a figure's format)
        raise UsageError(f"{flag} {path}: {reason if said else f'cannot write it ({reason})'}") from None
