"""``observa verify``: the filter's judgement of each state."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape


def render_verify(v, quiet: bool = False) -> None:
    from rich.table import Table

    con = out()
    summary = f"{sum(c.agrees for c in v.checks)} of {len(v.checks)} states agree with the dynamic view"
    if quiet:
        con.print(f"{escape(v.layout)}: {summary}", soft_wrap=True)  # --quiet: one line, for scripts
        return
    con.print(
        f"[bold]{escape(v.layout)}[/bold] · verify: simulator ({v.motion}, {v.duration:g} s at {v.rate:g} Hz, "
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
            f"{escape(' '.join(v.false_confidence))}, which the layout cannot observe[/yellow]"
        )
