"""``observa matrix``: the symbolic emission matrix."""

from __future__ import annotations

import click

from observa.cli.options import emit, load_checked, centripetal_option, json_option, layout_argument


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
        observa matrix layouts/accelerometers4.toml --markdown
    """
    from observa.model.emission import build_emission
    from observa.render.matrix import render_matrix

    return emit(build_emission(load_checked(layout), centripetal), as_json, "matrix", render_matrix, fmt=fmt or "table")
