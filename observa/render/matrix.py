"""``observa matrix``: the symbolic emission matrix as a table, Markdown or LaTeX."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape


def render_matrix(model, fmt: str = "table") -> None:
    """``fmt``: ``table`` (rich), ``markdown`` or ``latex``."""
    import sympy as sp

    con = out()
    H = model.symbolic()
    if fmt == "latex":
        states = " \\\\ ".join(sp.latex(sp.Symbol(s)) for s in model.states)
        body = sp.latex(H, full_prec=False, mat_delim="[")
        con.print(f"{body} \\begin{{bmatrix}} {states} \\end{{bmatrix}}", markup=False, soft_wrap=True)
        return
    cells = [[sp.sstr(e, full_prec=False) for e in H.row(i)] for i in range(H.rows)]
    if fmt == "markdown":
        lines = ["| measurement | " + " | ".join(model.states) + " |"]
        lines.append("|---" * (len(model.states) + 1) + "|")
        lines += [f"| {m} | " + " | ".join(row) + " |" for m, row in zip(model.measurements, cells)]
        con.print("\n".join(lines), markup=False, soft_wrap=True)
        return
    from rich.table import Table

    table = Table(title=f"emission matrix ({model.centripetal} centripetal model)", title_justify="left")
    table.add_column("")
    for s in model.states:
        table.add_column(s, overflow="fold")
    for m, row in zip(model.measurements, cells):
        table.add_row(escape(m), *(escape(c) for c in row))
    con.print(table)
