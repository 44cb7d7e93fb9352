"""``observa matrix``: the symbolic emission matrix."""

from __future__ import annotations

import click

from observa.cli.options import UsageError, emit, load_checked, centripetal_option, json_option, layout_argument

#: Entries of a symbolic matrix this command prints: about 160 biased
#: accelerometers, a few seconds of sympy; past it, time and memory explode.
MAX_ENTRIES = 250_000


@click.command()
@layout_argument
@centripetal_option
@click.option("--latex", "fmt", flag_value="latex", help="LaTeX bmatrix times the state vector.")
@click.option("--markdown", "fmt", flag_value="markdown", help="A Markdown table.")
@json_option
def matrix(layout: str, centripetal: str | None, fmt: str | None, as_json: bool) -> int:
    """The symbolic emission matrix: rows are readings, columns are states.

    \b
    Example:
        observa matrix layouts/accelerometers4_diagonal.toml --markdown
    """
    from observa.model.emission import build_emission
    from observa.render.matrix import render_matrix

    model = build_emission(load_checked(layout), centripetal)
    rows, columns = model.shape
    if rows * columns > MAX_ENTRIES:
        raise UsageError(f"{layout}: the symbolic matrix would be {rows} × {columns} = {rows * columns:,} entries; "
                         f"observa matrix prints at most {MAX_ENTRIES:,} (observa rank handles the layout)")  # fmt: skip
    return emit(model, as_json, "matrix", render_matrix, fmt=fmt or "table")
