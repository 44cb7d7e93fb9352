"""``observa sensors``: the sensor types."""

from __future__ import annotations

from observa.render.terminal import out


def render_sensors(kinds) -> None:
    from rich.table import Table

    from observa.report import sensors_json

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
