"""``observa rank``: the emission report, and the local and dynamic views' report.

The answer first (the rank, the verdict of every state, what stays hidden),
then what the view assumes and the units of the numbers shown; how the rank
was computed (tolerances, exact arithmetic, the centripetal model) only with
``--verbose``.
"""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape, linear_terms, wrap_items

CENTRIPETAL_TEXT = {
    "full": "full physics: w × (w × p), all six products w_i·w_j",
    "diagonal": "the simplified model of the Palouse RoboSub page: squares w_i² only, cross terms dropped",
}
VIEW_DIFFERENCE = {
    "local": "here R is a rotation and w_i·w_j are products of one w: equations the linear model lacks; "
    "a second solution can remain (the mirror attitude of three depth sensors, the sign of w): "
    "--ambiguities looks for one",
    "dynamic": "here the motion model links the states over time (p' = v, v' = a, R' = R[w]×, w' = alpha)",
}
#: what the emission view's numbers leave out, said once where it is compared
EMISSION_MODEL = "the linear model of the Palouse RoboSub page, R's entries and the rate products free unknowns"
#: the families of states, in the order a units line names them
FAMILIES = (("p", "p"), ("v", "v"), ("a", "a"), ("attitude", "roll pitch yaw"), ("w", "w"), ("alpha", "alpha"),
            ("w_ij", "w_ij"), ("R", "R"), ("b", "biases"))  # fmt: skip


def print_lines(con, head: str, items, sep: str = " ", style: str = "") -> None:
    """``head`` and ``items`` wrapped to the console, no item split."""
    for line in wrap_items(head, list(items), con.width, sep):
        con.print(f"[{style}]{escape(line)}[/{style}]" if style else escape(line))


def family(state: str) -> str:
    from observa.model.units import ANGLES

    if state in ANGLES:
        return "attitude"
    if state.startswith("b_"):
        return "b"
    if state[0] == "R" and state[1:].isdigit():
        return "R"
    prefix, _, axis = state.rpartition("_")
    return "w_ij" if prefix == "w" and len(axis) == 2 else prefix


def units_line(states, angles: str = "rad") -> list:
    """``a in m/s²``, ... for the families of ``states``: what a coefficient multiplies."""
    from observa.model.units import state_unit

    seen = {family(s): s for s in reversed(tuple(states))}
    parts = []
    for key, label in FAMILIES:
        if key not in seen:
            continue
        if key == "b":
            parts.append("biases in their sensor's reading unit")
        elif key == "R":
            parts.append("R's entries without unit")
        elif key == "attitude":
            parts.append(f"roll pitch yaw in {angles}")
        else:
            parts.append(f"{label} in {state_unit(seen[key])}")
    return parts


def render_units(con, states) -> None:
    print_lines(con, "units: coefficients multiply each state in SI units:", units_line(states), sep=", ")


def render_degeneracy(r) -> None:
    con = out()
    con.print(
        f"[yellow]degenerate placement: the layout's numbers lose "
        f"{r.generic_rank - r.rank} rank against the generic {r.generic_rank}[/yellow]"
    )
    if r.lost:
        print_lines(con, "  known better in general position:", r.lost)
    for finding in r.geometry:
        con.print(f"  geometry: {escape(finding)}")
    c = r.condition
    if c is None:
        return
    if c.status == "found":
        con.print("  exact condition (the rank drops wherever one of these vanishes):")
        from rich.padding import Padding

        for d in c.descriptions:
            mark = " ← zero at this layout's numbers" if d in c.vanishing else ""
            con.print(Padding(escape(f"{d}{mark}"), (0, 0, 0, 4)))
    else:
        con.print(f"  exact condition: {c.status} ({escape(c.note)})")


def rank_summary(r) -> str:
    return (
        f"rank {r.rank} of {len(r.states)} states at the layout's numbers; "
        f"generic rank {r.generic_rank}"
    )


def details(con, lines) -> None:
    """The ``--verbose`` block: how the answer was computed (each line
    markup-free text, wrapped with a hanging indent)."""
    from rich.padding import Padding

    con.print()
    con.print("[bold]how this was computed[/bold]")
    for line in lines:
        if isinstance(line, tuple):  # (head, items): a list whose items are never split
            head, items = line
            for text in wrap_items("  " + head, items, con.width, sep=", ", indent=4):
                con.print(escape(text))
        else:
            con.print(Padding(escape(line), (0, 0, 0, 2)))


def render_rank(r, quiet: bool = False, verbose: bool = False) -> None:
    from observa.analysis.views import VIEWS

    con = out()
    if quiet:
        con.print(f"{escape(r.layout)}: {rank_summary(r)}", soft_wrap=True)  # --quiet: one line, for scripts
        return
    view = VIEWS[r.view]
    con.print(f"[bold]{escape(r.layout)}[/bold] · {r.view} view · {len(r.measurements)} readings")
    con.print(f"[bold]{rank_summary(r)}[/bold] (the same sensors in general position)")
    render_verdicts(r)
    if r.degenerate:
        render_degeneracy(r)
    if r.left_out:
        con.print(f"left out (not linear in this view's states; the local and dynamic views read them): "
                  f"{escape(' '.join(r.left_out))}")  # fmt: skip
    if r.symbol_values:
        con.print("positions given as symbols are set to random values for the rank at the layout's numbers")
    con.print(f"{r.view} view: {escape(view.summary)}; it assumes {escape(view.assumption)}")
    if r.centripetal == "diagonal":
        con.print(f"[yellow]centripetal model: {CENTRIPETAL_TEXT['diagonal']}[/yellow]")
    if r.groups:
        render_units(con, r.states)
    if not verbose:
        return
    bound = (
        f"chance it is too low ≤ {r.generic.failure_bound:.1e}"
        if r.generic.failure_bound
        else "certain: it reached min(readings, states)"
    )
    lines = [
        f"centripetal model: {r.centripetal} ({CENTRIPETAL_TEXT[r.centripetal]})",
        f"rank at the layout's numbers: SVD, rows and columns scaled to unit norm; singular values "
        f"below {r.rtol:g}·σmax count as zero",
        f"generic rank: exact, modulo a large prime (GF(p)), positions, rotations and field drawn at random; "
        f"{r.generic.draws} draw(s), {bound}",
    ]
    if r.symbol_values:
        lines.append(("position symbols at:", [f"{k} = {v:.3f} m" for k, v in r.symbol_values.items()]))
    if r.other_model:
        o = r.other_model
        lines.append(
            f"under the {o['centripetal']} centripetal model ({CENTRIPETAL_TEXT[o['centripetal']]}): "
            f"rank {o['rank']} of {o['states']} (generic {o['generic_rank']})"
        )
    details(con, lines)


def render_verdicts(r) -> None:
    """The verdict table and the unobservable directions (every view)."""
    from rich.table import Table

    con = out()
    table = Table(title="verdicts", title_justify="left", show_lines=True)
    table.add_column("verdict", no_wrap=True)
    table.add_column("states", ratio=1)
    table.add_column("what the layout knows of them", ratio=1)
    if r.learnt:
        table.add_row("[green]observable[/]", escape(" ".join(r.learnt)), "each on its own")
    if r.fixed:
        table.add_row("[blue]fixed[/]", escape(" ".join(r.fixed)), escape("held at 0 by [motion], not learnt"))
    for k, g in enumerate(r.groups, 1):
        known = "\n".join(" ".join(linear_terms(c)) for c in g.combinations)
        table.add_row(f"[yellow]confounded[/] (group {k})", escape(" ".join(g.states)), escape(known))
    if r.unseen:
        table.add_row("[red]unseen[/]", escape(" ".join(r.unseen)), "nothing: no reading depends on them")
    con.print(table)
    for k, g in enumerate(r.groups, 1):
        terms = [t for d in g.directions for t in (linear_terms(d) + [";"])][:-1]
        print_lines(con, f"group {k} moves unseen along:", terms)


def point_items(point: dict) -> list:
    """``p = (0.27, −0.46, −0.92) m``, ... : an operating point (angles in degrees) with its units."""
    from observa.model.units import shown_unit

    groups: dict = {}
    for state, value in point.items():
        if state.startswith("b_"):
            continue
        key = family(state)
        groups.setdefault(key, []).append((state, f"{value:.3g}"))
    items = []
    for key, pairs in groups.items():
        states, values = zip(*pairs)
        name = ", ".join(states) if key == "attitude" else key
        if len(values) == 1:
            name, shown = states[0], values[0]
        else:
            shown = f"({', '.join(values)})"
        items.append(f"{name} = {shown} {shown_unit(states[0])}")
    return items


def attitude_reason(r) -> str | None:
    """Why tilt is not observable, when a group ties it to acceleration."""
    for g in r.groups:
        tilt = [s for s in g.states if s in ("roll", "pitch")]
        if tilt and any(s.startswith("a_") for s in g.states):
            free = "a may change in any way (an unknown input)" if r.window else "a is unknown"
            return (f"{' and '.join(tilt)} stay confounded with a: an accelerometer reads acceleration plus "
                    f"gravity, and as {free}, tilt cannot be told from acceleration")  # fmt: skip
    return None


def render_tiers(con, r) -> None:
    """The three tiers over time, each with what it assumes, and the
    symmetries that hide the states no motion reveals."""
    smooth = [s for s, t in r.tier.items() if t == "smooth_motion"]
    never = [s for s, t in r.tier.items() if t == "never"]
    if smooth:
        print_lines(con, "observable along a generic smooth motion only (a path of constant a and alpha "
                         "hides them):", smooth)  # fmt: skip
    if never:
        print_lines(con, "never observable, by any motion:", never)
    for sym in r.symmetries:
        moved = [s for s in sym["states"] if s in never]
        if moved:
            print_lines(con, f"  hidden by {sym['name']}:", moved)
    if r.unexplained:
        print_lines(con, "  hidden by a symmetry observa does not name:", r.unexplained)


def render_view(r, quiet: bool = False, verbose: bool = False) -> None:
    from observa.analysis.views import VIEWS

    con = out()
    summary = f"rank {r.rank} of {len(r.states)} states ({r.view} view); at a generic operating point {r.generic_rank}"
    if quiet:
        con.print(f"{escape(r.layout)}: {summary}", soft_wrap=True)  # --quiet: one line, for scripts
        return
    view = VIEWS[r.view]
    con.print(f"[bold]{escape(r.layout)}[/bold] · {r.view} view · {len(r.measurements)} readings")
    con.print(f"[bold]rank {r.rank} of {len(r.states)} states[/bold] at the operating point "
              f"(-v shows it); {r.generic_rank} at a generic one")  # fmt: skip
    render_verdicts(r)
    if r.window and r.only_over_time:  # a view over time
        print_lines(con, "observable only over time (one instant does not give them):", r.only_over_time)
    if r.tier:
        render_tiers(con, r)
    reason = attitude_reason(r)
    if reason:
        con.print(escape(reason))
    for d in r.rank_drops:
        con.print(f"[yellow]rank drops to {d['rank']} at {escape(d['at'])}[/yellow]: loses {escape(' '.join(d['lost']))}")
    if r.ambiguities is not None:
        if not r.ambiguities:
            con.print("global ambiguities: none found (multi-start search from one true state)")
        for a in r.ambiguities:
            con.print(f"[yellow]global ambiguity[/yellow]: the same readings with a different "
                      f"{escape(', '.join(a.differs_in))}:")  # fmt: skip
            print_lines(con, " ", point_items(a.state), sep=", ")
    if r.emission_differs:
        pairs: dict = {}
        for st, here, em in r.emission_differs:
            pairs.setdefault((here, em), []).append(st)
        said = "; ".join(f"{here} here, {em} there: {' '.join(sts)}" for (here, em), sts in pairs.items())
        con.print(f"[yellow]differs from the emission view[/yellow] ({EMISSION_MODEL}): {escape(said)}")
        from rich.padding import Padding

        con.print(Padding(escape(VIEW_DIFFERENCE[r.view]), (0, 0, 0, 2)))
    text = view.summary.format(**r.window) + " (p' = v, v' = a, R' = R[w]×, w' = alpha)" if r.window else view.summary
    con.print(f"{r.view} view: {escape(text)}; it assumes {escape(view.assumption)}")
    if r.groups:
        render_units(con, r.states)
    if not verbose:
        return
    lines = [
        "centripetal model: full (the physical views always are)",
        f"rank: SVD after equilibration (rows and columns scaled to unit norm); singular values below "
        f"{r.rtol:g}·σmax count as zero",
    ]
    if r.window:
        lines.append(f"the Taylor coefficients of a and alpha (orders 1 to {r.jets['order']}) are unknown inputs: "
                     "a state direction some change of them hides counts as hidden; jets in the time unit "
                     f"{r.jets['time_unit']:.3g} s")  # fmt: skip
    lines.append(("operating point:", point_items(r.operating_point)))
    details(con, lines)
