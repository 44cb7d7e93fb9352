"""``observa ros import``: a filter node written as an observa layout, each
table with a comment citing the parameter file's lines it comes from."""

from __future__ import annotations

from observa.layout.writing import toml_text


def layout_text(node, plan, source: str) -> str:
    """The TOML of ``plan`` (:func:`observa.layout.ros.mapping.plan` of ``node``), commented."""
    lines = [f"# {node.name} ({node.kind}), {source} line {node.line}, by observa ros import:",
             "# what each input fuses, as the sensor that reads it; poses at the body origin unless",
             "# a link was given; noise a kind's default where --noise gave no σ (a message's",
             "# covariance exists only at run time), rate the node's frequency where it gave none.", ""]  # fmt: skip
    lines.append(f"name = {_quoted(node.name)}")
    prior_notes = [n for n in plan.notes if n.startswith("initial_estimate_covariance")]
    where = (f"initial_estimate_covariance (line {node.line_of('initial_estimate_covariance')})"
             if node.initial_covariance is not None else "robot_localization's default initial covariance (1e-9)")
    lines += ["", f"# {where}: σ at the start (angles in degrees); v and a in the world frame"]
    lines += [c for n in prior_notes for c in _comment(n)]
    lines += _section({"prior": plan.table["prior"]})
    frequency = (f"frequency (line {node.line_of('frequency')})" if "frequency" in node.lines
                 else "robot_localization's default frequency")
    lines += ["", f"# {frequency}: the steps' rate, and every input's without a rate in --noise"]
    lines += [c for n in plan.notes if n not in prior_notes and not n.startswith("no input") for c in _comment(n)]
    lines += _section({"model": plan.table["model"]})
    if node.two_d_mode:
        lines += ["", f"# two_d_mode: true (line {node.line_of('two_d_mode')}): z, roll, pitch and their rates "
                      "held at zero"]  # fmt: skip
        lines += _section({"motion": {"planar": True}})
    for part in plan.parts:
        i = next(x for x in node.inputs if x.name == part.input)
        lines += ["", f"# {part.input} ({part.topic}, {i.message}), line {part.line}: {' '.join(part.variables)}"
                      + (" (differential: read as rates)" if i.differential else "")]
        if part.assumed:
            lines.append(f"# noise assumed: the {part.type} kind's default for {' '.join(part.assumed)}")
        lines += [c for d in part.derived for c in _comment(d)]
        if part.rate_assumed:
            lines.append(f"# rate assumed: the node's {part.rate:g} Hz (the node takes each message when it comes)")
        lines += _section({"sensors": [part.table]})
    return "\n".join(lines).rstrip() + "\n"


def _comment(text: str) -> list:
    import textwrap

    return textwrap.wrap(text, 96, initial_indent="# ", subsequent_indent="#   ")


def _section(table: dict) -> list:
    return toml_text(table).rstrip().splitlines()


def _quoted(text: str) -> str:
    import json

    return json.dumps(text, ensure_ascii=False)
