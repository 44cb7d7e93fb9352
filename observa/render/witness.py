"""``observa witness``: the answer first (does a witness exist, and which
symmetry it follows), then how far the two simulated motions' readings
agree and where their start states differ, in named units (angles in
degrees)."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape

#: A start state that moves less than this fraction of the largest move is not listed.
SHOWN = 1e-6


def render_witness(w, quiet: bool = False, units: dict | None = None) -> None:
    from rich.table import Table

    from observa.model.units import shown_unit, shown_value

    con = out()
    if w.observable:
        said = {"any_motion": f"{w.state} is observable whatever the motion (any_motion): no two motions that "
                              "differ in it give the same readings",
                "smooth_motion": f"{w.state} is observable along a generic smooth motion (smooth_motion): only "
                                 f"special motions hide it, such as {w.special}"}[w.tier]  # fmt: skip
        con.print(f"{escape(w.layout)}: {escape(said)}" if quiet else escape(said), soft_wrap=quiet)
        return
    agree = w.indistinguishable
    head = (f"{w.state} is never observable: two motions that differ in it give the same readings"
            if agree else f"{w.state}: no witness found (the readings differ by {w.max_reading_difference:.3g} σ)")
    if quiet:
        con.print(f"{escape(w.layout)}: {escape(head)}", soft_wrap=True)  # --quiet: one line, for scripts
        return
    con.print(f"[bold]{escape(w.layout)}[/bold] · witness for {escape(w.state)}")
    con.print(f"[bold]{escape(head)}[/bold]" if agree else f"[yellow]{escape(head)}[/yellow]")
    if w.symmetry:
        con.print(f"hidden by {escape(w.symmetry)}")
    if w.max_reading_difference is not None:
        how = (f"agrees to {w.max_reading_difference:.2g} σ of its noise at most ({escape(w.worst_reading)})"
               if w.max_reading_difference > 0 else "agrees exactly")
        con.print(f"both motions through the simulator ({w.duration:g} s at {w.rate:g} Hz, finite differences of "
                  f"each trajectory, no model): every reading {how}")  # fmt: skip
    if not w.state_difference:
        return
    units = units or {}
    scale = max((abs(shown_value(s, v)) for s, v in w.state_difference.items()), default=0.0)
    table = Table(title="at the start, b − a", title_justify="left")
    table.add_column("state", no_wrap=True)
    table.add_column("b − a", justify="right", no_wrap=True)
    table.add_column("unit", no_wrap=True)
    for s, v in w.state_difference.items():
        shown = shown_value(s, v)
        if abs(shown) > SHOWN * scale:
            table.add_row(escape(s), f"{shown:+.3g}", escape(shown_unit(s) if s in ("roll", "pitch", "yaw")
                                                             else units.get(s, "")))  # fmt: skip
    con.print(table)
    con.print("--json gives both motions: their start states and inputs (a, alpha) along the way")
