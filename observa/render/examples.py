"""``observa examples``: the bundled layouts, one row each."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape


def render_examples(found) -> None:
    from rich.table import Table

    con = out()
    con.print(f"{len(found)} layouts ship with observa: observa rank NAME runs one from any folder")
    table = Table(box=None, pad_edge=False)
    table.add_column("name", no_wrap=True)
    table.add_column("sensors", justify="right", no_wrap=True)
    table.add_column("layout", overflow="fold")
    for e in found:
        table.add_row(escape(e.name), str(e.sensors), escape(e.title or e.about))
    con.print(table)
