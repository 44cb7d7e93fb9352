"""``observa minimum``: counts for a sensor TYPE, or the spare sensors of a LAYOUT."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape


def render_minimum(m, quiet: bool = False) -> None:
    import json

    from rich.table import Table

    con = out()
    if quiet:
        con.print(f"{m.sensor}: minimum {m.minimum} (rank {m.max_rank}) in the {m.view} view; "
                  f"placement needed: {m.condition}", markup=False, highlight=False, soft_wrap=True)  # fmt: skip
        return
    opts = ", ".join(f"{k}={json.dumps(v)}" for k, v in m.options.items())
    con.print(
        f"[bold]{m.sensor}[/bold]{escape(' (' + opts + ')') if opts else ''} · {m.view} view · "
        f"centripetal model: {m.centripetal} · generic placement"
    )
    table = Table(title_justify="left")
    for col in ("sensors", "generic rank", "states", "unresolved"):
        table.add_column(col, justify="right")
    for c in m.counts:
        table.add_row(str(c["n"]), str(c["rank"]), str(c["states"]), str(c["states"] - c["rank"]))
    con.print(table)
    con.print(f"[bold]minimum: {m.minimum}[/bold] (rank {m.max_rank}); placement needed: {m.condition}")
    if m.residual:
        con.print(
            f"no number of {m.sensor} sensors resolves {len(m.residual)} direction(s), in: "
            f"{escape(' '.join(m.residual_states))}"
        )


def render_spare(s, quiet: bool = False) -> None:
    from rich.table import Table

    con = out()
    if quiet:
        spare = [n for t in s.types for n in t["spare"]]
        con.print(f"{s.layout}: generic rank {s.generic_rank} in the {s.view} view; "
                  f"spare: {' '.join(spare) or 'none'}", markup=False, highlight=False, soft_wrap=True)  # fmt: skip
        return
    con.print(f"[bold]{escape(s.layout)}[/bold] · {s.view} view · generic rank {s.generic_rank} · "
              f"{s.deficiency} unresolved")  # fmt: skip
    table = Table(title="fewest of each type that keep what the layout knows (others kept)", title_justify="left")
    for col in ("type", "in layout", "needed", "spare"):
        table.add_column(col)
    for t in s.types:
        table.add_row(t["sensor"], str(t["count"]), str(t["minimum"]), escape(" ".join(t["spare"]) or "none"))
    con.print(table)
    from observa.analysis.views import VIEWS

    if VIEWS[s.view].physical:
        con.print(
            f"[yellow]{s.view} rank only: a global ambiguity (the mirror attitude of three depth sensors) "
            f"is not counted; look for one with observa rank --view local --ambiguities[/yellow]"
        )
