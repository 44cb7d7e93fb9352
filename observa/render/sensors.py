"""``observa sensors``: the sensor types, one block each."""

from __future__ import annotations

import textwrap

from observa.render.terminal import out
from observa.render.text import escape, wrap_items


def render_sensors(kinds) -> None:
    from observa.report import sensors_json

    con = out()
    width = con.width
    kinds = list(kinds)
    by_name = {k.name: k for k in kinds}
    for item in sensors_json(kinds)["sensors"]:
        kind = by_name[item["type"]]
        con.print(f"[bold]{escape(item['type'])}[/bold]: {escape(item['measures'])}")
        where = "its position matters" if item["position_matters"] else "reads the same anywhere on the body"
        linear = "" if kind.linear else "; not linear in the emission view's states (physical views only)"
        unit = "" if kind.unit == "1" else f" {kind.unit}"
        noise = f"default noise {kind.noise:g}{unit}" if kind.row_noise is None else "noise by axis"
        con.print(f"  reading in {escape(kind.unit)}, {noise}; {where}{linear}")
        for line in wrap_items("  keys:", item["parameters"], width, sep=", ", indent=4):
            con.print(escape(line))
        bias = "+ a bias per axis" if kind.rows != ("",) else "+ a bias"
        states = item["states"]["full"] + ([bias] if item["bias_states"] else [])
        if states:
            for line in wrap_items("  states:", states, width, indent=4):
                con.print(escape(line))
    con.print("states: those of the emission view; under centripetal = \"diagonal\" only w_xx w_yy w_zz of the "
              "products; a bias is b_<name>_<axis> (b_<name> for a scalar reading).")  # fmt: skip


def render_explained(kinds, explained) -> None:
    """``--explain LAYOUT``: what each sensor's noise keys are, in SI units."""
    from observa.report import explain_json

    con = out()
    data = explain_json(explained)
    con.print(f"{escape(data['path'])}: the noise every command reads (SI units)")
    for s in data["sensors"]:
        items = []
        if s["noise"] is not None:
            default = f" ({s['type']}'s default)" if s["noise"]["default"] else ""
            items.append(f"noise {s['noise']['value']:.4g} {s['noise']['unit']}{default}")
        items += [f"{k} {v['value']:.4g} {v['unit']}" for k, v in s["keys"].items()]
        for line in wrap_items(f"  {s['name']} ({s['type']}):", items or ["no noise key"], con.width, sep="; ",
                               indent=4):  # fmt: skip
            con.print(escape(line))
    if data["conversions"]:
        con.print("conversions")
        for line in data["conversions"]:
            kept = line.replace("σ ", "σ\xa0")  # a σ and its number on one line
            for part in textwrap.wrap(kept, con.width, initial_indent="  ", subsequent_indent="    ",
                                      break_long_words=False, break_on_hyphens=False):  # fmt: skip
                con.print(escape(part.replace("\xa0", " ")))
