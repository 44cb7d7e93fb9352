"""``observa rank``: the emission report, and the local and dynamic views' report."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape, linear_text

CENTRIPETAL_TEXT = {
    "full": "full physics: w x (w x p), all six products w_i*w_j",
    "diagonal": "the seed page's diagonal model: squares w_i^2 only, cross terms dropped",
}

VIEW_TEXT = {
    "local": "the Jacobian of the readings at one operating point",
    "dynamic": "the observability matrix over {steps} samples {dt} s apart, under the motion model",
}

VIEW_DIFFERENCE = {
    "local": "here R is a rotation and w_i·w_j are products of one w: equations the linear model lacks; "
    "a second solution can remain (the mirror attitude of three depth sensors, the sign of w): "
    "--ambiguities looks for one",
    "dynamic": "here the motion model links the states over time (p' = v, v' = a, R' = R[w]x, w' = alpha)",
}


def render_degeneracy(r) -> None:
    con = out()
    con.print(
        f"[yellow]degenerate placement: the layout's numbers lose "
        f"{r.generic_rank - r.rank} rank against the generic {r.generic_rank}[/yellow]"
    )
    if r.lost:
        con.print(f"  known better in general position: {escape(' '.join(r.lost))}")
    for finding in r.geometry:
        con.print(f"  geometry: {escape(finding)}")
    c = r.condition
    if c is None:
        return
    if c.status == "found":
        con.print("  exact condition (the rank drops wherever one of these vanishes):")
        for d in c.descriptions:
            mark = "  ← zero at this layout's numbers" if d in c.vanishing else ""
            con.print(f"    {escape(d)}{mark}")
    else:
        con.print(f"  exact condition: {c.status} ({escape(c.note)})")


def rank_summary(r) -> str:
    return (
        f"rank {r.rank} of {len(r.states)} states at the layout's numbers; "
        f"generic rank {r.generic_rank}"
    )


def render_rank(r, quiet: bool = False) -> None:
    con = out()
    if quiet:
        con.print(f"{escape(r.layout)}: {rank_summary(r)}")
        return
    con.print(f"[bold]{escape(r.layout)}[/bold] · {r.view} view · {len(r.measurements)} measurements")
    con.print(f"centripetal model: {r.centripetal} ({CENTRIPETAL_TEXT[r.centripetal]})")
    con.print(
        f"[bold]rank {r.rank}[/bold] of {len(r.states)} states at the layout's numbers "
        f"(SVD with rows and columns scaled to unit norm; singular values below {r.rtol:g}·σmax count as zero)"
    )
    bound = (
        f"P(too low) ≤ {r.generic.failure_bound:.1e}"
        if r.generic.failure_bound
        else "certain: it reached min(rows, states)"
    )
    con.print(
        f"generic rank {r.generic_rank} (same sensor mix, positions/rotations/field in general "
        f"position; exact over GF(p), {r.generic.draws} random draw(s), {bound})"
    )
    if r.degenerate:
        render_degeneracy(r)
    if r.symbol_values:
        vals = ", ".join(f"{k}={v:.3f}" for k, v in r.symbol_values.items())
        con.print(f"position symbols evaluated at seeded values: {escape(vals)}")
    if r.other_model:
        o = r.other_model
        con.print(
            f"under the {o['centripetal']} model ({CENTRIPETAL_TEXT[o['centripetal']]}): "
            f"rank {o['rank']} of {o['states']} (generic {o['generic_rank']})"
        )
    render_verdicts(r)


def render_verdicts(r) -> None:
    """The verdict table and the unobservable directions (every view)."""
    from rich.table import Table

    con = out()
    table = Table(title="verdicts", title_justify="left", show_lines=True)
    table.add_column("verdict")
    table.add_column("states", overflow="fold")
    table.add_column("what the layout knows of them", overflow="fold")
    if r.observable:
        table.add_row("[green]observable[/]", escape(" ".join(r.observable)), "each on its own")
    for k, g in enumerate(r.groups, 1):
        known = "\n".join(linear_text(c) for c in g.combinations)
        table.add_row(f"[yellow]confounded[/] (group {k})", escape(" ".join(g.states)), escape(known))
    if r.unseen:
        table.add_row("[red]unseen[/]", escape(" ".join(r.unseen)), "nothing: no reading depends on them")
    con.print(table)
    for k, g in enumerate(r.groups, 1):
        dirs = "; ".join(linear_text(d) for d in g.directions)
        con.print(f"group {k} moves unseen along: {escape(dirs)}")


def render_view(r, quiet: bool = False) -> None:
    con = out()
    summary = f"rank {r.rank} of {len(r.states)} states ({r.view} view); at a generic operating point {r.generic_rank}"
    if quiet:
        con.print(f"{escape(r.layout)}: {summary}")
        return
    text = VIEW_TEXT[r.view].format(**r.window) if r.window else VIEW_TEXT[r.view]
    con.print(f"[bold]{escape(r.layout)}[/bold] · {r.view} view: {text}")
    point = " ".join(f"{k}={v:.3g}" for k, v in r.operating_point.items() if not k.startswith("b_"))
    con.print(f"operating point (angles in degrees): {escape(point)}")
    con.print(f"[bold]{summary}[/bold] (tolerance {r.rtol:g}·σmax after equilibration)")
    for d in r.rank_drops:
        con.print(f"[yellow]rank drops to {d['rank']} at {escape(d['at'])}[/yellow]: loses {escape(' '.join(d['lost']))}")
    if r.emission_differs:
        pairs: dict = {}
        for st, here, em in r.emission_differs:
            pairs.setdefault((here, em), []).append(st)
        said = "; ".join(f"{here} here, {em} there: {' '.join(sts)}" for (here, em), sts in pairs.items())
        con.print(f"[yellow]differs from the emission view[/yellow] (the source page's linear model, R's entries "
                  f"and the rate products w_i·w_j free unknowns): {escape(said)}")  # fmt: skip
        con.print("  " + escape(VIEW_DIFFERENCE[r.view]))
    if r.window:  # a view over time
        con.print(f"observable only over time: {escape(' '.join(r.only_over_time)) or 'nothing'}")
        con.print(f"never observable: {escape(' '.join(r.never)) or 'nothing'}")
    if r.ambiguities is not None:
        if not r.ambiguities:
            con.print("global ambiguities: none found (multi-start search from one true state)")
        for a in r.ambiguities:
            values = " ".join(f"{k}={v:.3g}" for k, v in a.state.items())
            con.print(
                f"[yellow]global ambiguity[/yellow]: the same readings with a different "
                f"{escape(', '.join(a.differs_in))}: {escape(values)}"
            )
    render_verdicts(r)
