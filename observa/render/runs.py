"""``observa verify --runs N``: the answer first (is the standard EKF
overconfident, and is the invariant EKF?), then each state's ANEES."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape
from observa.numbers import shown


_number = shown


def render_runs(r, quiet: bool = False) -> None:
    from rich import box
    from rich.table import Table

    from observa.report.units import shown_unit, shown_value

    con = out()
    std, inv = r.filters[0], r.filters[1]
    low, high = std.bounds
    over = r.overconfident
    inv_over = [s for s in over if inv.anees[s] > inv.bounds[1]]
    if over:
        answer = (f"the standard EKF is overconfident on {' '.join(over)} (ANEES above {high:.3g}); the invariant "
                  + ("EKF is not" if not inv_over else f"EKF still on {' '.join(inv_over)}"))  # fmt: skip
    else:
        answer = f"the standard EKF is not overconfident on any state (every ANEES at most {high:.3g})"
    if quiet:
        con.print(f"{escape(r.layout)}: {answer}", soft_wrap=True)
        return
    con.print(f"[bold]{escape(r.layout)}[/bold] · verify · {r.runs} runs of {r.duration:g} s of {r.motion} motion "
              f"at {r.rate:g} Hz, seed {r.seed}; {escape(r.where)}")  # fmt: skip
    con.print(f"[bold]{answer}[/bold]")
    diverged = [f"{f.name} in {f.diverged}" for f in r.filters if f.diverged]
    if diverged:
        con.print(f"diverged, left out: {', '.join(diverged)} of {r.runs} runs")
    table = Table(box=box.SIMPLE_HEAD, padding=(0, 0, 0, 1), pad_edge=False, show_edge=False)
    for name, justify in (("state", "left"), ("ANEES\nEKF", "right"), ("ANEES\ninvariant", "right"),
                          ("ANEES\nbound", "right"), ("RMSE\nEKF", "right"), ("σ\nbound", "right"),
                          ("\nunit", "left")):  # fmt: skip
        table.add_column(name, justify=justify, no_wrap=True)
    ideal = r.filters[2] if len(r.filters) > 2 else None

    def mark(f, s) -> str:
        v = f.anees[s]
        flag = "" if f.consistent[s] else ("↑" if v > f.bounds[1] else "↓")
        return _number(v) + flag

    for s in r.states:
        unit = shown_unit(s) if s in ("roll", "pitch", "yaw") else r.units.get(s, "")
        table.add_row(escape(s), mark(std, s), mark(inv, s), mark(ideal, s) if ideal else "—",
                      _number(shown_value(s, std.rmse[s])), _number(shown_value(s, r.sigma_bound[s])), escape(unit))
    con.print(table)
    con.print(f"ANEES: the average over the runs of each state's e²/σ² at the end, its own σ; a consistent "
              f"filter's lies within {low:.3g}–{high:.3g} (χ² with {r.runs} degrees of freedom, two-sided 95 %). "
              "↑ overconfident (σ too small for its errors), ↓ pessimistic. The bound: the filter linearised about "
              "the truth, whose σ is the Cramér–Rao bound; RMSE of the standard EKF beside that bound's σ (RMS "
              "over the runs).")  # fmt: skip
