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
           "motion": "--motion", "remove": "--remove", "view": "--view", "ref": "--diff"}  # fmt: skip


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
layout_argument = click.argument("layout", type=click.Path(dir_okay=True, path_type=str))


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
    return layout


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
