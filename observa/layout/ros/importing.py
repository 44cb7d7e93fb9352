"""``observa ros import``: a filter node written as an observa layout, each
table with a comment citing the parameter file's lines it comes from."""

from __future__ import annotations

from observa.layout.writing import toml_text


def layout_text(node, plan, source: str) -> str:
    """The TOML of ``plan`` (:func:`observa.layout.ros.mapping.plan` of ``node``), commented."""
    lines = [f"# {node.name} ({node.kind}), {source} line {node.line}, by observa ros import:",
             "# what each input fuses, as the sensor that reads it; poses at the body origin unless",
             "# a link was given; noise a kind's default where --noise gave no σ (a message's",
             "# covariance exists only at run time).", ""]  # fmt: skip
    lines.append(f"name = {_quoted(node.name)}")
    if "model" in plan.table:
        where = (f"process_noise_covariance (line {node.line_of('process_noise_covariance')})"
                 if node.process_noise is not None else "robot_localization's default process noise")
        lines += ["", f"# {where}: its ax ay az as the acceleration's random walk"]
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
        lines += _section({"sensors": [part.table]})
    return "\n".join(lines).rstrip() + "\n"


def _section(table: dict) -> list:
    return toml_text(table).rstrip().splitlines()


def _quoted(text: str) -> str:
    import json

    return json.dumps(text, ensure_ascii=False)
