"""``observa minimum``: counts for a sensor TYPE, or the spare sensors of a LAYOUT."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape



def window() -> dict:
    """The dynamic view's window, as its summary names it."""
    from observa.analysis.views.physical import WINDOW_DT, WINDOW_STEPS

    return {"steps": WINDOW_STEPS, "dt": WINDOW_DT}


def render_minimum(m, quiet: bool = False, verbose: bool = False) -> None:
    import json

    from rich.table import Table

    con = out()
    if quiet:
        con.print(f"{m.sensor}: minimum {m.minimum} (rank {m.max_rank}) in the {m.view} view; "
                  f"placement needed: {m.condition}", markup=False, highlight=False, soft_wrap=True)  # fmt: skip
        return
    from observa.analysis.views import VIEWS

    opts = ", ".join(f"{k}={json.dumps(v)}" for k, v in m.options.items())
    con.print(f"[bold]{m.sensor}[/bold]{escape(' (' + opts + ')') if opts else ''} · {m.view} view · "
              f"generic placement")  # fmt: skip
    # the states of the minimum count itself (biased kinds bring more with each sensor)
    at_minimum = next((c for c in m.counts if c["n"] == m.minimum), m.counts[-1] if m.counts else None)
    rank, states = (at_minimum["rank"], at_minimum["states"]) if at_minimum else (m.max_rank, 0)
    con.print(f"[bold]minimum: {m.minimum}[/bold] (rank {rank} of {states} states); "
              f"placement needed: {escape(m.condition)}")  # fmt: skip
    table = Table(title_justify="left")
    for col in ("sensors", "generic rank", "states", "unresolved"):
        table.add_column(col, justify="right", no_wrap=True)
    for c in m.counts:
        table.add_row(str(c["n"]), str(c["rank"]), str(c["states"]), str(c["states"] - c["rank"]))
    con.print(table)
    if m.residual:
        from observa.render.rank import print_lines

        print_lines(con, f"no number of {m.sensor} sensors resolves {len(m.residual)} direction(s), in:",
                    m.residual_states)  # fmt: skip
    view = VIEWS[m.view]
    con.print(f"generic placement: positions and rotations in general position, no two alike; {m.view} view: "
              f"{escape(view.summary.format(**window()))}; it assumes {escape(view.assumption)}")  # fmt: skip
    if m.centripetal == "diagonal":
        con.print("[yellow]centripetal model: diagonal (squares w_i² only, cross terms dropped)[/yellow]")
    if verbose:
        from observa.render.rank import CENTRIPETAL_TEXT, details

        details(con, [f"centripetal model: {m.centripetal} ({CENTRIPETAL_TEXT[m.centripetal]})",
                      "generic rank: at random positions and rotations, " + (
                          "at one random operating point (the same every run)" if view.physical
                          else "exactly, modulo a large prime (GF(p))")])  # fmt: skip


def render_spare(s, quiet: bool = False, verbose: bool = False) -> None:
    from rich.table import Table

    con = out()
    if quiet:
        spare = [n for t in s.types for n in t["spare"]]
        con.print(f"{s.layout}: generic rank {s.generic_rank} in the {s.view} view; "
                  f"spare: {' '.join(spare) or 'none'}", markup=False, highlight=False, soft_wrap=True)  # fmt: skip
        return
    from observa.analysis.views import VIEWS

    spare = [n for t in s.types for n in t["spare"]]
    con.print(f"[bold]{escape(s.layout)}[/bold] · {s.view} view · generic rank {s.generic_rank}, "
              f"{s.deficiency} unresolved")  # fmt: skip
    con.print(f"[bold]spare: {escape(' '.join(spare)) or 'none'}[/bold] (each type cut to its fewest, the "
              f"others kept, the generic rank stays {s.generic_rank})")  # fmt: skip
    table = Table()
    for col in ("type", "in layout", "needed", "spare"):
        table.add_column(col, no_wrap=col != "spare", ratio=1 if col == "spare" else None)
    for t in s.types:
        table.add_row(t["sensor"], str(t["count"]), str(t["minimum"]), escape(" ".join(t["spare"]) or "none"))
    con.print(table)
    view = VIEWS[s.view]
    con.print(f"{s.view} view: {escape(view.summary.format(**window()))}; it assumes {escape(view.assumption)}")
    if view.physical:
        con.print("[yellow]counted by rank only: a global ambiguity (a second state with the same readings) is "
                  "not counted; observa rank LAYOUT --view local --ambiguities looks for one[/yellow]")  # fmt: skip
        from observa.sensors import REGISTRY

        for t in s.types:
            note = REGISTRY[t["sensor"]].count_note(t["minimum"]) if REGISTRY[t["sensor"]].count_note else None
            if note:
                con.print(f"[yellow]{escape(note)}[/yellow]")
    if s.centripetal == "diagonal" and not view.physical:
        con.print("[yellow]centripetal model: diagonal (squares w_i² only, cross terms dropped)[/yellow]")
