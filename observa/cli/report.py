"""``observa report``: one self-contained HTML page for a design review."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report.review import review_json

from observa.cli.options import (
    MOTIONS,
    UsageError,
    command_text,
    json_option,
    layout_argument,
    load_checked,
    made_at,
    writable,
    write_atomically,
)  # fmt: skip


@click.command()
@layout_argument
@click.option("-o", "--output", default=None, metavar="FILE.html", help="Write the page to FILE.html.")
@click.option("--png", "png", default=None, metavar="FILE.png",
              help="Write the layout from three sides to FILE.png (matplotlib).")
@click.option("--duration", type=click.FloatRange(min=0), default=60.0, show_default=True,
              help="Seconds of simulated motion for σ over time and the filter run (0: neither).")
@click.option("--motion", type=click.Choice(MOTIONS), default=None,
              help="The simulated trajectory  [default: [requirements].motion, else still for a sensor that "
                   "holds only at rest, else excite].")
@click.option("--rate", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Samples per second  [default: the layout's [model] rate, 100 Hz unless set].")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the operating point and the motion.")
@click.option("--suggest", "kind", default=None, metavar="TYPE",
              help="Also where observa suggest --add TYPE would put sensors of TYPE (local view; needs [mounting]).")
@click.option("--open", "open_page", is_flag=True, help="Open the page in the web browser once written.")
@json_option
def report(layout: str, output: str | None, png: str | None, duration: float, motion: str | None,
           rate: float | None, seed: int, kind: str | None, open_page: bool, as_json: bool) -> int:  # fmt: skip
    """One self-contained HTML page for a design review: the layout in 3-D,
    the verdicts of every view, σ over time, a filter run, the requirements
    and what each sensor brings.  It works offline, from a file.

    \b
    Examples:
        observa report layouts/robosub.toml -o review.html --duration 10
        observa report layouts/depth3_box.toml --png layout.png --suggest depth
    """
    import math
    import sys

    from observa.errors import InputError

    if not (output or png or as_json):
        raise UsageError("give -o FILE.html (the page), --png FILE.png (the picture) or --json")
    if open_page and not output:
        raise UsageError("--open: opens the page of -o FILE.html; give -o too")
    if not math.isfinite(duration):
        raise UsageError(f"--duration {duration}: not a finite number")
    ctx = click.get_current_context()
    given = [f for f, name in (("--duration", "duration"), ("--motion", "motion"), ("--rate", "rate"))
             if ctx.get_parameter_source(name) is not click.core.ParameterSource.DEFAULT]  # fmt: skip
    if given and not (output or as_json):  # an option that would change nothing is refused, not ignored
        raise UsageError(f"{given[0]}: the page's simulation; --png alone draws the layout, simulating nothing")
    if duration == 0 and any(f != "--duration" for f in given):
        raise UsageError(f"{next(f for f in given if f != '--duration')}: the trajectory of a simulation, and "
                         "--duration 0 runs none")  # fmt: skip
    if output:
        from observa.render.html import require

        try:
            require()
        except InputError as exc:
            raise UsageError(f"observa report -o {exc}") from None
        writable(output, "-o")
    if png:  # what --plot is checked for: matplotlib, a format it writes, a file that can be made
        from observa.render.plot import check_plot

        try:
            check_plot(png)
        except InputError as exc:
            raise UsageError(f"--png {png}: {exc}") from None
        writable(png, "--png")
    lay = load_checked(layout)
    from observa.analysis.review import ReviewInputError, default_motion, review

    motion = motion or default_motion(lay)
    rate = rate or lay.rate
    try:
        r = review(lay, duration=duration, motion=motion, rate=rate, seed=seed, suggest=kind,
                   simulate=bool(output or as_json))  # fmt: skip
    except ReviewInputError as exc:
        flags = {"run": f"--duration {duration:g} at --rate {rate:g}, --motion {motion}", "suggest": f"--suggest {kind}"}
        raise UsageError(f"{flags[exc.about]}: {exc}") from None
    import hashlib
    from pathlib import Path

    data = review_json(r, invocation=command_text(ctx), date=made_at(),
                       sha256=hashlib.sha256(Path(layout).read_bytes()).hexdigest())  # fmt: skip
    if output:
        from observa.render.html import report_page

        page = report_page(data)
        write_atomically(output, "-o", lambda path: Path(path).write_text(page, encoding="utf-8"))
        sys.stderr.write(f"observa: report written to {output} ({len(page.encode()) / 1e6:.1f} MB)\n")
    if png:
        from observa.render.picture import picture

        write_atomically(png, "--png", lambda path: picture(data, path))
        sys.stderr.write(f"observa: picture written to {png}\n")
    if as_json:
        from observa.render.terminal import print_json

        print_json(data)
    if open_page:
        import webbrowser

        webbrowser.open(Path(output).resolve().as_uri())
    return 0


SPEC = Command(
    report,
    review_json,
    contract=("layout", "views", "geometry"),  # SPEC names the page's parts; the data's keys are these
    examples=(("layouts/depth3_box.toml", "--duration", "0"), ("layouts/depth4.toml", "--duration", "1", "--rate", "20")),
    values={"--output": "{tmp}/review.html", "--png": "{tmp}/layout.png", "--duration": "1", "--rate": "20",
            "--seed": "1", "--suggest": "depth", "--motion": "still"},
    quick=("--duration", "1", "--rate", "20"),
)
