"""``observa ros``: per filter node, what it can and cannot estimate (the
verdict of each variable, in a line), then the table (σ after the run, how
a drifting one grows, which inputs read it), then its inputs, the noise it
assumed and robot_localization's own rules as warnings at their line."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape, wrap_items

ANGULAR = ("roll", "pitch", "yaw")
SHOWN_UNITS = {"m": "m", "rad": "deg", "m/s": "m/s", "rad/s": "deg/s", "m/s²": "m/s²"}
VERDICT_STYLE = {"bounded": "green", "with_motion": "yellow", "drifting": "red", "fixed": "blue"}
VERDICT_TEXT = {"bounded": "bounded", "with_motion": "with motion", "drifting": "drifting", "fixed": "fixed"}


def shown(variable: str, value: float | None) -> str:
    """σ as a person reads it: angles and rates in degrees."""
    import math

    from observa.layout.ros.params import UNITS

    if value is None or not math.isfinite(value):
        return "—"
    unit = UNITS[variable]
    if unit in ("rad", "rad/s"):
        value = math.degrees(value)
    return f"{value:.2g} {SHOWN_UNITS[unit]}"


def render_ros(r) -> None:
    from observa.layout.ros import describe_problem

    con = out()
    plural = "s" if len(r.nodes) != 1 else ""
    duration = r.nodes[0].duration if r.nodes else 0
    con.print(f"[bold]{escape(r.source)}[/bold] · ROS {r.ros} · {len(r.nodes)} filter node{plural} · "
              f"σ after {duration:g} s of motion")  # fmt: skip
    for n in r.nodes:
        _node(con, n, r.source, describe_problem)
    for s in r.skipped:
        for line in wrap_items(f"skipped {s.name} (line {s.line}):", s.why.split(), con.width):
            con.print(escape(line))
    given = any(not p.rate_assumed for n in r.nodes for p in n.plan.parts)
    when = "at its --noise rate, else the node's frequency" if given else "at the node's frequency"
    con.print(f"σ: the Cramér–Rao bound, the best any filter does with these inputs (each read {when}) from its "
              "initial_estimate_covariance; not robot_localization's own covariance")  # fmt: skip


def _node(con, n, source: str, describe) -> None:
    from rich.table import Table

    node = n.node
    con.print()
    role = "" if node.world_frame == node.frame_role else f" (its {node.frame_role} frame)"
    con.print(f"[bold]{escape(node.name)}[/bold] ({node.kind}) · world_frame {escape(node.world_frame)}{role} · "
              f"{node.frequency:g} Hz" + (" · two_d_mode" if node.two_d_mode else ""))  # fmt: skip
    by_verdict: dict = {}
    for v in n.variables.values():
        by_verdict.setdefault(v.verdict, []).append(v.name)
    for verdict in ("drifting", "with_motion", "bounded", "fixed"):
        if verdict in by_verdict:
            style = VERDICT_STYLE[verdict]
            for k, line in enumerate(wrap_items(f"{VERDICT_TEXT[verdict]}:", by_verdict[verdict], con.width)):
                head, _, rest = line.partition(":") if k == 0 else ("", "", line)
                con.print(f"[{style}]{escape(head)}[/{style}]:{escape(rest)}" if k == 0 else escape(line))
    table = Table(title_justify="left", box=None, pad_edge=False)
    table.add_column("variable", no_wrap=True)
    table.add_column("verdict", no_wrap=True)
    table.add_column(f"σ after {n.duration:g} s", justify="right", no_wrap=True)
    table.add_column("grows as", no_wrap=True)
    table.add_column("read by")
    for v in n.variables.values():
        style = VERDICT_STYLE[v.verdict]
        growth = f"t^{v.growth['power']:.2f}" if v.growth else ""
        sigma = "held at 0" if v.verdict == "fixed" else shown(v.name, v.sigma)
        table.add_row(escape(v.name), f"[{style}]{VERDICT_TEXT[v.verdict]}[/{style}]", sigma, growth,
                      escape(" ".join(v.sources) or "—"))  # fmt: skip
    con.print(table)
    items = [f"{i.name} ({i.topic}): {' '.join(i.carried) or 'nothing'};" for i in node.inputs]
    for line in wrap_items("inputs:", items, con.width):
        con.print(escape(line))
    assumed = sorted({p.input for p in n.plan.assumed})
    if assumed:
        for line in wrap_items("noise assumed for", assumed + ["(a message carries its covariance at run time;",
                                                                "--noise FILE gives it)"], con.width):  # fmt: skip
            con.print(escape(line))
    if n.warnings:
        con.print(f"[yellow]{len(n.warnings)} warning{'s' if len(n.warnings) != 1 else ''}[/yellow] "
                  "(robot_localization's own rules; what the node ignores):")  # fmt: skip
        for p in n.warnings:
            text = describe(source, p).replace(": warning: ", ": ", 1)
            for line in wrap_items("", text.split(), con.width):
                con.print(escape(line))
