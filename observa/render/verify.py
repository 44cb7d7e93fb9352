"""``observa verify``: the filter's judgement of each state.

The answer first (how many states agree, and each state's verdict against
what the filter learnt, its final error and sigma in a named unit, angles in
degrees); how the judgement reads the sigmas, and the wider-prior and
emission columns, only with ``--verbose``.
"""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape
from observa.numbers import shown


def number(x) -> str:
    """At most 8 characters, never cut: ``-0.00064``, ``-1.4e-05``, ``nan``."""
    return shown(x, 2, nonfinite=None)


def print_lines_plain(con, head: str, items) -> None:
    from observa.render.text import wrap_items

    for line in wrap_items(head, list(items), con.width):
        con.print(escape(line))


def render_verify(v, quiet: bool = False, verbose: bool = False, units: dict | None = None) -> None:
    from rich import box
    from rich.table import Table

    from observa.model.units import shown_unit, shown_value

    con = out()
    summary = f"{sum(c.agrees for c in v.checks)} of {len(v.checks)} states: the filter learns what the bound predicts"
    if not v.checked:
        summary = f"0 of {len(v.checks)} states checked: a filter run stopped at {v.stopped_at:.2f} s"
    if quiet:
        con.print(f"{escape(v.layout)}: {summary}", soft_wrap=True)  # --quiet: one line, for scripts
        return
    units = units or {}

    def unit(state: str) -> str:
        return "deg" if state in ("roll", "pitch", "yaw") else units.get(state) or shown_unit(state)

    con.print(f"[bold]{escape(v.layout)}[/bold] · verify · {v.duration:g} s of {v.motion} motion at {v.rate:g} Hz, "
              f"seed {v.seed}")  # fmt: skip
    con.print(f"[bold]{summary}[/bold] ({v.agreement:.0%})")
    if v.diverged:
        runs = ", ".join(f"{name} at {t:.2f} s ({v.reasons.get(name, 'not finite')})" for name, t in v.diverged.items())
        con.print(f"{'' if v.checked else 'nothing checked: '}a filter run could not go on or ran away: {escape(runs)}")
    if v.restarted:
        again = f"; from there too in {', '.join(v.lost_lock_again)}" if v.lost_lock_again else ""
        con.print(escape(f"the standard EKF lost lock from the drawn start in {', '.join(v.lost_lock)} (far off, sure "
                         "of itself, where the bound learns): its runs are from a start ten times nearer the truth, "
                         f"same prior{again}"))  # fmt: skip
    table = Table(box=box.SIMPLE_HEAD, padding=(0, 1), pad_edge=False)
    tiers = {"any_motion": "any", "smooth_motion": "smooth", "never": "never", "": "—"}
    table.add_column("state", no_wrap=True)
    table.add_column("tier", no_wrap=True)
    table.add_column("bound", no_wrap=True)
    table.add_column("EKF", no_wrap=True)
    table.add_column("ok", no_wrap=True)
    for col in ("σ bound", "σ EKF"):
        table.add_column(col, no_wrap=True, justify="right")
    table.add_column("unit", no_wrap=True)
    for c in v.checks:
        star = "" if c.hidden is None else "*"
        std = c.standard.sigma if c.standard is not None else float("nan")
        table.add_row(
            c.state, tiers.get(c.tier, c.tier),
            ("learns" if c.expected else "not") + star,
            "learnt" if c.converged else "not",
            "[green]yes[/]" if c.agrees else "[red]NO[/]",
            number(shown_value(c.state, c.judged.sigma)), number(shown_value(c.state, std)), escape(unit(c.state)),
        )  # fmt: skip
    con.print(table)
    con.print(
        "tier: the dynamic view's (any motion, smooth motion only, never). bound: whether the Cramér–Rao σ "
        "at the end falls well below the prior's; EKF: whether a standard EKF, linearised at its own "
        "estimates, learnt it without being more confident than the bound allows (σ at most 3× below it). "
        "*: along the hidden direction the view names through the state."
    )
    slow = [c.state for c in v.checks if c.slow]
    if slow:
        print_lines_plain(con, "observable, but too slowly for this run:", slow)
    if v.false_confidence:
        con.print(
            f"[yellow]a standard EKF (linearised at its own estimates) grows confident about "
            f"{escape(' '.join(v.false_confidence))}, which the bound says no estimator learns in this run[/yellow]"
        )
    if v.overconfident_learnt:
        con.print(
            f"[yellow]the standard EKF learnt {escape(' '.join(v.overconfident_learnt))} as the bound says, but claims a σ "
            "3-10× below the bound (its error is within 3 of the bound's σ): its σ there is too small[/yellow]"
        )
    con.print("The bound assumes the filter's motion model (random-walk a and alpha) along this trajectory; "
              "the tiers: revealed even by constant a and alpha (any), by a generic smooth motion (smooth), "
              "by none (never).")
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
