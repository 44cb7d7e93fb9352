"""``observa matrix``: the symbolic emission matrix."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import matrix_json

from observa.cli.options import UsageError, emit, load_checked, centripetal_option, json_option, layout_argument

#: Entries of a symbolic matrix this command prints: about 160 biased
#: accelerometers, a few seconds of sympy; past it, time and memory explode.
MAX_ENTRIES = 250_000


@click.command()
@layout_argument
@centripetal_option
@click.option("--latex", is_flag=True, help="LaTeX: the matrix times the state vector.")
@click.option("--markdown", is_flag=True, help="A Markdown table, one row per reading.")
@click.option("--csv", "as_csv", is_flag=True, help="CSV: a header row of states, one row per reading.")
@json_option
def matrix(layout: str, centripetal: str | None, latex: bool, markdown: bool, as_csv: bool, as_json: bool) -> int:
    """The symbolic emission matrix: each reading as the sum of its nonzero
    entries (coefficient·state), or as LaTeX, Markdown or CSV.

    \b
    Examples:
        observa matrix layouts/robosub.toml
        observa matrix layouts/accelerometers4_diagonal.toml --markdown
    """
    chosen = [flag for flag, on in (("--latex", latex), ("--markdown", markdown), ("--csv", as_csv),
                                    ("--json", as_json)) if on]  # fmt: skip
    if len(chosen) > 1:
        raise UsageError(f"{' and '.join(chosen)}: choose one output format")
    fmt = "latex" if latex else "markdown" if markdown else "csv" if as_csv else "table"
    from observa.model.emission import build_emission
    from observa.render.matrix import render_matrix

    model = build_emission(load_checked(layout), centripetal)
    rows, columns = model.shape
    if rows * columns > MAX_ENTRIES:
        raise UsageError(f"{layout}: the symbolic matrix would be {rows} × {columns} = {rows * columns:,} entries; "
                         f"observa matrix prints at most {MAX_ENTRIES:,} (observa rank handles the layout)")  # fmt: skip
    return emit(model, as_json, "matrix", render_matrix, fmt=fmt)


SPEC = Command(
    matrix,
    matrix_json,
    contract=("states", "measurements", "matrix"),
    examples=(("layouts/depth3.toml",),),
)
