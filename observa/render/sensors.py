"""``observa sensors``: the sensor types."""

from __future__ import annotations

from observa.render.terminal import out


def render_sensors(kinds) -> None:
    from rich.table import Table

    from observa.report import sensors_json

    table = Table(title="sensor types", title_justify="left", show_lines=True)
    for col in ("type", "measures", "position", "parameters", "states it brings"):
        table.add_column(col, no_wrap=col in ("type", "position"), ratio=None if col in ("type", "position") else 1)
    for item in sensors_json(kinds)["sensors"]:
        states = " ".join(item["states"]["full"]) + (" + a bias per axis" if item["bias_states"] else "")
        table.add_row(
            item["type"],
            item["measures"],
            "matters" if item["position_matters"] else "no",
            ", ".join(item["parameters"]),
            states,
        )
    out().print(table)
    out().print("states: those of the emission view; under centripetal = \"diagonal\" only w_xx w_yy w_zz of the "
                "products; a bias is b_<name>_<axis>. position: whether the sensor's position enters its reading")
