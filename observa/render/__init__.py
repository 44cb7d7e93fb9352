"""Turning result objects into rich tables or JSON.  No analysis happens here."""

from __future__ import annotations

from observa.render.terminal import out


def _esc(text: str) -> str:
    """Dynamic text (layout names, conditions) must not be read as rich markup."""
    from rich.markup import escape

    return escape(str(text))

CENTRIPETAL_TEXT = {
    "full": "full physics: w x (w x p), all six products w_i*w_j",
    "diagonal": "the seed page's diagonal model: squares w_i^2 only, cross terms dropped",
}


def linear_text(coefficients: dict, digits: int = 4) -> str:
    """``{a_x: 1, R31: 9.80665}`` -> ``a_x + 9.807·R31``.

    >>> linear_text({"a_x": 1.0, "R31": -0.1019716213})
    'a_x − 0.102·R31'
    """
    parts = []
    for k, (state, c) in enumerate(coefficients.items()):
        sign = "−" if c < 0 else "+"
        mag = abs(c)
        term = state if abs(mag - 1.0) < 1e-12 else f"{mag:.{digits}g}·{state}"
        if k == 0:
            parts.append(term if sign == "+" else f"−{term}")
        else:
            parts.append(f"{sign} {term}")
    return " ".join(parts) or "0"


# --------------------------------------------------------------------------
# rank


def verdict_json(r) -> dict:
    """The contract keys every view shares (SPEC section 4, ``rank``)."""
    return {
        "view": r.view,
        "layout": r.layout,
        "states": list(r.states),
        "measurements": list(r.measurements),
        "rank": r.rank,
        "rank_tolerance": r.rtol,
        "generic_rank": r.generic_rank,
        "observable": list(r.observable),
        "confounded": [list(g) for g in r.confounded],
        "unseen": list(r.unseen),
        "directions": [dict(d) for d in r.directions],
        "combinations": [dict(c) for c in r.combinations],
        "groups": [
            {
                "states": list(g.states),
                "directions": [dict(d) for d in g.directions],
                "combinations": [dict(c) for c in g.combinations],
                "combinations_text": [linear_text(c) for c in g.combinations],
            }
            for g in r.groups
        ],
    }


def rank_json(r) -> dict:
    return {
        **verdict_json(r),
        "centripetal": r.centripetal,
        "generic_draws": r.generic.draws,
        "generic_failure_bound": r.generic.failure_bound,
        "degenerate": r.degenerate,
        "symbol_values": dict(r.symbol_values),
        "other_model": r.other_model,
        "lost": list(r.lost),
        "geometry": list(r.geometry),
        "condition": condition_json(r.condition),
    }


def condition_json(c) -> dict | None:
    if c is None:
        return None
    return {
        "status": c.status,
        "factors": list(c.factors),
        "descriptions": list(c.descriptions),
        "vanishing": list(c.vanishing),
        "note": c.note,
    }


def render_degeneracy(r) -> None:
    con = out()
    con.print(
        f"[yellow]degenerate placement: the layout's numbers lose "
        f"{r.generic_rank - r.rank} rank against the generic {r.generic_rank}[/yellow]"
    )
    if r.lost:
        con.print(f"  known better in general position: {_esc(' '.join(r.lost))}")
    for finding in r.geometry:
        con.print(f"  geometry: {_esc(finding)}")
    c = r.condition
    if c is None:
        return
    if c.status == "found":
        con.print("  exact condition (the rank drops wherever one of these vanishes):")
        for d in c.descriptions:
            mark = "  ← zero at this layout's numbers" if d in c.vanishing else ""
            con.print(f"    {_esc(d)}{mark}")
    else:
        con.print(f"  exact condition: {c.status} ({_esc(c.note)})")


def rank_summary(r) -> str:
    return (
        f"rank {r.rank} of {len(r.states)} states at the layout's numbers; "
        f"generic rank {r.generic_rank}"
    )


def render_rank(r, quiet: bool = False) -> None:

    con = out()
    if quiet:
        con.print(f"{_esc(r.layout)}: {rank_summary(r)}")
        return
    con.print(f"[bold]{_esc(r.layout)}[/bold] · {r.view} view · {len(r.measurements)} measurements")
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
        con.print(f"position symbols evaluated at seeded values: {_esc(vals)}")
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
        table.add_row("[green]observable[/]", _esc(" ".join(r.observable)), "each on its own")
    for k, g in enumerate(r.groups, 1):
        known = "\n".join(linear_text(c) for c in g.combinations)
        table.add_row(f"[yellow]confounded[/] (group {k})", _esc(" ".join(g.states)), _esc(known))
    if r.unseen:
        table.add_row("[red]unseen[/]", _esc(" ".join(r.unseen)), "nothing: no reading depends on them")
    con.print(table)
    for k, g in enumerate(r.groups, 1):
        dirs = "; ".join(linear_text(d) for d in g.directions)
        con.print(f"group {k} moves unseen along: {_esc(dirs)}")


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


def view_json(r) -> dict:
    return {
        **verdict_json(r),
        "operating_point": dict(r.operating_point),
        "rank_drops": [dict(d) for d in r.rank_drops],
        "emission_differs": [{"state": st, "here": here, "emission": em} for st, here, em in r.emission_differs],
        **(
            {"only_over_time": list(r.only_over_time), "never": list(r.never), "window": dict(r.window)}
            if r.view == "dynamic"
            else {}
        ),
        **(
            {"ambiguities": [{"state": a.state, "differs_in": list(a.differs_in)} for a in r.ambiguities]}
            if r.ambiguities is not None
            else {}
        ),
    }


def render_view(r, quiet: bool = False) -> None:
    con = out()
    summary = f"rank {r.rank} of {len(r.states)} states ({r.view} view); at a generic operating point {r.generic_rank}"
    if quiet:
        con.print(f"{_esc(r.layout)}: {summary}")
        return
    text = VIEW_TEXT[r.view].format(**r.window) if r.window else VIEW_TEXT[r.view]
    con.print(f"[bold]{_esc(r.layout)}[/bold] · {r.view} view: {text}")
    point = " ".join(f"{k}={v:.3g}" for k, v in r.operating_point.items() if not k.startswith("b_"))
    con.print(f"operating point (angles in degrees): {_esc(point)}")
    con.print(f"[bold]{summary}[/bold] (tolerance {r.rtol:g}·σmax after equilibration)")
    for d in r.rank_drops:
        con.print(f"[yellow]rank drops to {d['rank']} at {_esc(d['at'])}[/yellow]: loses {_esc(' '.join(d['lost']))}")
    if r.emission_differs:
        pairs: dict = {}
        for st, here, em in r.emission_differs:
            pairs.setdefault((here, em), []).append(st)
        said = "; ".join(f"{here} here, {em} there: {' '.join(sts)}" for (here, em), sts in pairs.items())
        con.print(f"[yellow]differs from the emission view[/yellow] (the source page's linear model, R's entries "
                  f"and the rate products w_i·w_j free unknowns): {_esc(said)}")  # fmt: skip
        con.print("  " + _esc(VIEW_DIFFERENCE[r.view]))
    if r.view == "dynamic":
        con.print(f"observable only over time: {_esc(' '.join(r.only_over_time)) or 'nothing'}")
        con.print(f"never observable: {_esc(' '.join(r.never)) or 'nothing'}")
    if r.ambiguities is not None:
        if not r.ambiguities:
            con.print("global ambiguities: none found (multi-start search from one true state)")
        for a in r.ambiguities:
            values = " ".join(f"{k}={v:.3g}" for k, v in a.state.items())
            con.print(
                f"[yellow]global ambiguity[/yellow]: the same readings with a different "
                f"{_esc(', '.join(a.differs_in))}: {_esc(values)}"
            )
    render_verdicts(r)


# --------------------------------------------------------------------------
# deps


def deps_json(d) -> dict:
    return {
        "layout": d.ranking.layout,
        "view": d.ranking.view,
        "centripetal": getattr(d.ranking, "centripetal", "full"),
        "states": list(d.states),
        "rank": d.rank,
        "single": dict(d.single),
        "independent": list(d.independent),
        "codependent_pairs": [list(p) for p in d.codependent_pairs],
        "groups": [list(g) for g in d.groups],
        "unseen": list(d.ranking.unseen),
    }


def render_deps(d, quiet: bool = False) -> None:
    from rich.table import Table

    con = out()
    r = d.ranking
    summary = (
        f"{len(d.independent)} independent columns, {len(d.codependent_pairs)} co-dependent pairs, "
        f"rank {d.rank} of {len(d.states)}"
    )
    if quiet:
        con.print(f"{_esc(r.layout)}: {summary}")
        return
    model = getattr(r, "centripetal", "full")
    con.print(f"[bold]{_esc(r.layout)}[/bold] · column removal · {r.view} view · centripetal model: {model}")
    con.print(f"{summary}; every removal read from one factorization")
    table = Table(title="removing one column", title_justify="left")
    table.add_column("rank drop")
    table.add_column("states", overflow="fold")
    table.add_column("meaning", overflow="fold")
    table.add_row("1", _esc(" ".join(d.independent)), "independent: tied to no other state")
    quiet_states = [s for s in d.states if not d.single[s] and s not in r.unseen]
    if quiet_states:
        table.add_row("0", _esc(" ".join(quiet_states)), "dependent: another column can stand in")
    if r.unseen:
        table.add_row("0", _esc(" ".join(r.unseen)), "unseen: a zero column")
    con.print(table)
    if d.codependent_pairs:
        pairs = Table(title="co-dependent pairs (removing both drops the rank by 1)", title_justify="left")
        pairs.add_column("pair")
        pairs.add_column("group")
        for a, b in d.codependent_pairs:
            pairs.add_row(_esc(f"{a} – {b}"), str(d.group_of(a)))
        con.print(pairs)
    for k, g in enumerate(d.groups, 1):
        con.print(f"group {k}: {_esc(' '.join(g))}")


# --------------------------------------------------------------------------
# verify


def verify_json(v) -> dict:
    return {
        "view": v.view,
        "layout": v.layout,
        "motion": v.motion,
        "duration": v.duration,
        "rate": v.rate,
        "seed": v.seed,
        "states": [
            {"state": c.state, "predicted": c.predicted, "emission": c.emission, "converged": c.converged,
             "agrees": c.agrees, "initial_error": c.initial_error, "final_error": c.final_error,
             "sigma": c.sigma, "sigma_wide_prior": c.sigma_wide, "prior": c.prior,
             "sigma_uninformed": c.sigma_uninformed, "within_3_sigma": c.within_3_sigma,
             "judged_on": "state" if c.hidden is None else "hidden direction", "hidden_direction": c.hidden,
             "judged": {"sigma": c.judged.sigma, "sigma_wide_prior": c.judged.sigma_wide,
                        "prior": c.judged.prior, "sigma_uninformed": c.judged.uninformed}}
            for c in v.checks
        ],  # fmt: skip
        "agreement": v.agreement,
        "passed": v.passed,
        "false_confidence": list(v.false_confidence),
    }


def render_verify(v, quiet: bool = False) -> None:
    from rich.table import Table

    con = out()
    summary = f"{sum(c.agrees for c in v.checks)} of {len(v.checks)} states agree with the dynamic view"
    if quiet:
        con.print(f"{_esc(v.layout)}: {summary}")
        return
    con.print(
        f"[bold]{_esc(v.layout)}[/bold] · verify: simulator ({v.motion}, {v.duration:g} s at {v.rate:g} Hz, "
        f"seed {v.seed}) → filter, judged against the dynamic view"
    )
    from rich import box

    short = {"observable": "obs", "confounded": "conf", "unseen": "unseen", None: ""}
    table = Table(title_justify="left", box=box.SIMPLE_HEAD, padding=(0, 1))
    for col in ("state", "dynamic", "emission", "learnt", "agrees", "error", "σ", "σ₁₀"):
        table.add_column(col, no_wrap=True, justify="right" if col in ("error", "σ", "σ₁₀") else "left")
    for c in v.checks:
        table.add_row(
            c.state, short[c.predicted], short[c.emission],
            ("yes" if c.converged else "no") + ("" if c.hidden is None else "*"),
            "[green]yes[/]" if c.agrees else "[red]NO[/]",
            f"{c.final_error:.2g}", f"{c.sigma:.2g}", f"{c.sigma_wide:.2g}",
        )  # fmt: skip
    con.print(table)
    con.print(
        "obs/conf: observable/confounded. learnt: the filter's sigma fell well below the prior's and an "
        "uninformed filter's and ignored a 10× wider prior; *: judged along the hidden direction the view "
        "names through the state. error, σ, σ₁₀: the state's own, at the end (σ₁₀: with a 10× prior)."
    )
    con.print(f"[bold]{summary}[/bold] (agreement {v.agreement:.0%})")
    if v.false_confidence:
        con.print(
            f"[yellow]a standard EKF (linearised at its own estimates) grows confident about "
            f"{_esc(' '.join(v.false_confidence))}, which the layout cannot observe[/yellow]"
        )


# --------------------------------------------------------------------------
# minimum


def minimum_json(m) -> dict:
    return {
        "sensor": m.sensor,
        "view": m.view,
        "centripetal": m.centripetal,
        "options": m.options,
        "counts": [dict(c) for c in m.counts],
        "minimum": m.minimum,
        "max_rank": m.max_rank,
        "residual": [dict(d) for d in m.residual],
        "residual_states": list(m.residual_states),
        "condition": m.condition,
    }


def render_minimum(m) -> None:
    from rich.table import Table

    con = out()
    import json

    opts = ", ".join(f"{k}={json.dumps(v)}" for k, v in m.options.items())
    con.print(
        f"[bold]{m.sensor}[/bold]{_esc(' (' + opts + ')') if opts else ''} · {m.view} view · "
        f"centripetal model: {m.centripetal} · generic placement"
    )
    table = Table(title_justify="left")
    for col in ("sensors", "generic rank", "states", "unresolved"):
        table.add_column(col, justify="right")
    for c in m.counts:
        table.add_row(str(c["n"]), str(c["rank"]), str(c["states"]), str(c["states"] - c["rank"]))
    con.print(table)
    con.print(f"[bold]minimum: {m.minimum}[/bold] (rank {m.max_rank}); placement needed: {m.condition}")
    if m.residual:
        con.print(
            f"no number of {m.sensor} sensors resolves {len(m.residual)} direction(s), in: "
            f"{_esc(' '.join(m.residual_states))}"
        )


def spare_json(s) -> dict:
    return {
        "layout": s.layout,
        "view": s.view,
        "centripetal": s.centripetal,
        "generic_rank": s.generic_rank,
        "deficiency": s.deficiency,
        "types": [dict(t) for t in s.types],
    }


def render_spare(s) -> None:
    from rich.table import Table

    con = out()
    con.print(f"[bold]{_esc(s.layout)}[/bold] · {s.view} view · generic rank {s.generic_rank} · "
              f"{s.deficiency} unresolved")  # fmt: skip
    table = Table(title="fewest of each type that keep what the layout knows (others kept)", title_justify="left")
    for col in ("type", "in layout", "needed", "spare"):
        table.add_column(col)
    for t in s.types:
        table.add_row(t["sensor"], str(t["count"]), str(t["minimum"]), _esc(" ".join(t["spare"]) or "none"))
    con.print(table)
    if s.view != "emission":
        con.print(
            f"[yellow]{s.view} rank only: a global ambiguity (the mirror attitude of three depth sensors) "
            f"is not counted; look for one with observa rank --view local --ambiguities[/yellow]"
        )


# --------------------------------------------------------------------------
# matrix


def matrix_json(model, H) -> dict:
    import sympy as sp

    return {
        "layout": model.layout.name or model.layout.source,
        "centripetal": model.centripetal,
        "states": list(model.states),
        "measurements": list(model.measurements),
        "matrix": [[sp.sstr(e, full_prec=False) for e in H.row(i)] for i in range(H.rows)],
    }


def render_matrix(model, H, fmt: str) -> None:
    import sympy as sp

    con = out()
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
        table.add_row(_esc(m), *(_esc(c) for c in row))
    con.print(table)


# --------------------------------------------------------------------------
# sensors


def sensors_json(kinds) -> dict:
    from observa.model.symbols import group_states

    return {
        "sensors": [
            {
                "type": k.name,
                "measures": k.measures,
                "position_matters": k.position_required,
                "parameters": [p for p in k.allowed_keys if p != "type"],
                "states": {c: [s for g in k.brings for s in group_states(g, c)] for c in ("full", "diagonal")},
                "bias_states": "bias" in k.keys,
            }
            for k in kinds
        ]
    }


def render_sensors(kinds) -> None:
    from rich.table import Table

    table = Table(title="sensor types", title_justify="left")
    for col in ("type", "measures", "position", "parameters", "states it brings"):
        table.add_column(col, overflow="fold")
    for item in sensors_json(kinds)["sensors"]:
        states = ", ".join(item["states"]["full"]) + (", b_<name>_<axis>" if item["bias_states"] else "")
        table.add_row(
            item["type"],
            item["measures"],
            "matters" if item["position_matters"] else "no",
            ", ".join(item["parameters"]),
            states,
        )
    out().print(table)
    out().print("states: the emission view; under centripetal = \"diagonal\" only w_xx w_yy w_zz of the products")
