"""``observa verify``: the filter's judgement of each state.

The answer first (how many states agree, and each state's verdict against
what the filter learnt, its final error and sigma in a named unit, angles in
degrees); how the judgement reads the sigmas, and the wider-prior and
emission columns, only with ``--verbose``.
"""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape


def number(x) -> str:
    """At most 8 characters, never cut: ``-0.00064``, ``-1.4e-05``, ``nan``."""
    if x is None:
        return "—"
    return f"{x:.2g}"


def render_verify(v, quiet: bool = False, verbose: bool = False, units: dict | None = None) -> None:
    from rich import box
    from rich.table import Table

    from observa.report.units import shown_unit, shown_value

    con = out()
    summary = f"{sum(c.agrees for c in v.checks)} of {len(v.checks)} states agree with the dynamic view"
    if quiet:
        con.print(f"{escape(v.layout)}: {summary}", soft_wrap=True)  # --quiet: one line, for scripts
        return
    units = units or {}

    def unit(state: str) -> str:
        return "deg" if state in ("roll", "pitch", "yaw") else units.get(state) or shown_unit(state)

    con.print(f"[bold]{escape(v.layout)}[/bold] · verify · {v.duration:g} s of {v.motion} motion at {v.rate:g} Hz, "
              f"seed {v.seed}")  # fmt: skip
    con.print(f"[bold]{summary}[/bold] ({v.agreement:.0%})")
    table = Table(box=box.SIMPLE_HEAD, padding=(0, 1), pad_edge=False)
    table.add_column("state", no_wrap=True)
    table.add_column("view says", no_wrap=True)
    table.add_column("learnt", no_wrap=True)
    table.add_column("agrees", no_wrap=True)
    for col in ("error", "σ"):
        table.add_column(col, no_wrap=True, justify="right")
    table.add_column("unit", no_wrap=True)
    for c in v.checks:
        table.add_row(
            c.state, c.predicted,
            ("yes" if c.converged else "no") + ("" if c.hidden is None else "*"),
            "[green]yes[/]" if c.agrees else "[red]NO[/]",
            number(shown_value(c.state, c.final_error)), number(shown_value(c.state, c.sigma)), escape(unit(c.state)),
        )  # fmt: skip
    con.print(table)
    con.print(
        "learnt: the filter's σ fell well below its prior's; *: judged along the hidden direction the view "
        "names through the state. error, σ: the state's own at the end of the run."
    )
    if v.false_confidence:
        con.print(
            f"[yellow]a standard EKF (linearised at its own estimates) grows confident about "
            f"{escape(' '.join(v.false_confidence))}, which the layout cannot observe[/yellow]"
        )
    con.print("dynamic view: a and alpha may change in any way (unknown inputs); biases are constant")
    if not verbose:
        return
    short = {"observable": "observable", "confounded": "confounded", "unseen": "unseen", None: "—"}
    table = Table(box=box.SIMPLE_HEAD, padding=(0, 1), pad_edge=False, title="how each state was judged",
                  title_justify="left")  # fmt: skip
    table.add_column("state", no_wrap=True)
    table.add_column("emission", no_wrap=True)
    for col in ("prior", "σ₁₀", "σ blind", "start err"):
        table.add_column(col, no_wrap=True, justify="right")
    table.add_column("unit", no_wrap=True)
    for c in v.checks:
        table.add_row(
            c.state, short[c.emission],
            *(number(shown_value(c.state, x)) for x in (c.judged.prior, c.judged.sigma_wide, c.judged.uninformed,
                                                         c.initial_error)),
            escape(unit(c.state)),
        )  # fmt: skip
    con.print(table)
    con.print(
        "A state is learnt when the filter's σ (along the judged direction) fell well below the prior's and "
        "below σ blind (a filter that reads nothing: prior and process noise only), and stayed there with a "
        "10× wider prior (σ₁₀). emission: the verdict of the emission view, where the state is one of its states."
    )
