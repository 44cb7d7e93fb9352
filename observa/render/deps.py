"""``observa deps``: the rank drop for each removed column and pair."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape


def render_deps(d, quiet: bool = False, verbose: bool = False) -> None:
    from rich.table import Table

    con = out()
    r = d.ranking
    summary = (
        f"{len(d.independent)} independent columns, {len(d.codependent_pairs)} co-dependent pairs, "
        f"rank {d.rank} of {len(d.states)}"
    )
    if quiet:
        con.print(f"{escape(r.layout)}: {summary}", soft_wrap=True)  # --quiet: one line, for scripts
        return
    model = getattr(r, "centripetal", "full")
    con.print(f"[bold]{escape(r.layout)}[/bold] · column removal · {r.view} view")
    con.print(f"[bold]{summary}[/bold]")
    table = Table(title="removing one state's column from the matrix", title_justify="left")
    table.add_column("rank drop", no_wrap=True)
    table.add_column("states", ratio=1)
    table.add_column("meaning", ratio=1)
    table.add_row("1", escape(" ".join(d.independent)), "independent: tied to no other state")
    quiet_states = [s for s in d.states if not d.single[s] and s not in r.unseen]
    if quiet_states:
        table.add_row("0", escape(" ".join(quiet_states)), "dependent: another column can stand in")
    if r.unseen:
        table.add_row("0", escape(" ".join(r.unseen)), "unseen: a zero column")
    con.print(table)
    if d.codependent_pairs:
        con.print("co-dependent pairs (removing both drops the rank by 1)")
        pairs = Table()
        pairs.add_column("pair")
        pairs.add_column("group")
        for a, b in d.codependent_pairs:
            pairs.add_row(escape(f"{a} – {b}"), str(d.group_of(a)))
        con.print(pairs)
    from observa.render.rank import print_lines

    for k, g in enumerate(d.groups, 1):
        print_lines(con, f"group {k}:", g)
    if model == "diagonal":
        con.print("[yellow]centripetal model: diagonal (squares w_i² only, cross terms dropped)[/yellow]")
    if verbose:
        from observa.render.rank import CENTRIPETAL_TEXT, details

        details(con, [f"centripetal model: {model} ({CENTRIPETAL_TEXT[model]})",
                      "every removal is read from one factorization of the matrix: a column's rank drop is "
                      "whether it lies outside the span of the others",
                      f"rank tolerance: singular values below {r.rtol:g}·σmax count as zero"])  # fmt: skip
