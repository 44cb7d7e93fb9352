"""``observa matrix``: the symbolic emission matrix, readable at a terminal
(each reading as the sum of its nonzero entries), or as Markdown, LaTeX or CSV.

The terminal listing and LaTeX wrap to the console's width (LaTeX breaks
between entries, where a line break changes nothing); a Markdown table row
and a CSV record are one line by definition, for a file, not a terminal.
"""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape, wrap_items

FORMATS = ("table", "markdown", "latex", "csv")


def coefficient(expr) -> tuple:
    """``(sign, text)`` of one entry: ``('−', '0.45')``, ``('+', 'pz_acc1')``, ``('+', '(px + py)')``."""
    import sympy as sp

    negative = expr.could_extract_minus_sign()
    mag = -expr if negative else expr
    text = sp.sstr(mag, full_prec=False).replace("**", "^").replace("*", "·")
    if isinstance(mag, sp.Add):
        text = f"({text})"
    return ("−" if negative else "+"), text


def reading_terms(states, row) -> list:
    """The nonzero entries of one row as terms: ``['a_x', '+ 0.02·alpha_y', '− 9.807·R31']``."""
    terms = []
    for state, e in zip(states, row):
        if e == 0:
            continue
        sign, text = coefficient(e)
        term = state if text == "1" else f"{text}·{state}"
        terms.append((f"−{term}" if sign == "−" else term) if not terms else f"{sign} {term}")
    return terms or ["0"]


def render_matrix(model, fmt: str = "table") -> None:
    """``fmt``: one of :data:`FORMATS`."""
    import sympy as sp

    con = out()
    H = model.symbolic()
    if fmt == "latex":
        con.print("\n".join(latex_lines(model, H, con.width)), markup=False, soft_wrap=True)
        return
    cells = [[sp.sstr(e, full_prec=False) for e in H.row(i)] for i in range(H.rows)]
    if fmt == "markdown":
        lines = ["| measurement | " + " | ".join(model.states) + " |"]
        lines.append("|---" * (len(model.states) + 1) + "|")
        lines += [f"| {m} | " + " | ".join(row) + " |" for m, row in zip(model.measurements, cells)]
        con.print("\n".join(lines), markup=False, soft_wrap=True)
        return
    if fmt == "csv":
        import csv
        import io

        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(["reading", *model.states])
        writer.writerows([m, *row] for m, row in zip(model.measurements, cells))
        con.print(buffer.getvalue().rstrip("\n"), markup=False, soft_wrap=True)
        return
    name = model.layout.name or model.layout.source
    con.print(f"[bold]{escape(name)}[/bold] · emission matrix · {len(model.measurements)} readings × "
              f"{len(model.states)} states · {model.centripetal} centripetal model")  # fmt: skip
    con.print("each reading (SI units) as the sum of coefficient·state over the states it depends on; "
              "a coefficient is a position in m, g in m/s², or a position symbol of the layout")  # fmt: skip
    width = max(len(m) for m in model.measurements)
    for i, m in enumerate(model.measurements):
        head = f"{m:<{width}} ="
        for line in wrap_items(head, reading_terms(model.states, H.row(i)), con.width, indent=width + 3):
            con.print(escape(line))
    zero = [s for j, s in enumerate(model.states) if all(H[i, j] == 0 for i in range(H.rows))]
    if zero:
        for line in wrap_items("no reading depends on:", zero, con.width):
            con.print(escape(line))


def latex_lines(model, H, width: int) -> list:
    """The matrix times the state vector, broken between entries to ``width``."""
    import sympy as sp

    columns = H.cols
    begin = "\\begin{matrix}" if columns <= 10 else "\\begin{array}{" + "c" * columns + "}"
    end = "\\end{matrix}" if columns <= 10 else "\\end{array}"
    lines = ["\\left[" + begin]
    for i in range(H.rows):
        entries = [sp.latex(e, full_prec=False) for e in H.row(i)]
        items = [e + " &" for e in entries[:-1]] + [entries[-1] + (" \\\\" if i < H.rows - 1 else "")]
        lines += wrap_items("", items, width, indent=0)
    lines.append(end + "\\right]")
    states = [sp.latex(sp.Symbol(s)) for s in model.states]
    lines.append("\\begin{bmatrix}")
    lines += wrap_items("", [s + " \\\\" for s in states[:-1]] + [states[-1]], width, indent=0)
    lines.append("\\end{bmatrix}")
    return lines
