"""``observa resolve``: the resolved layout as TOML, plain text (it is a file to save)."""

from __future__ import annotations

import sys


def render_resolve(resolved) -> None:
    from observa.layout.writing import toml_text

    header = f"{resolved.layout.source}, resolved by observa resolve"
    if resolved.urdf:
        header += f"\nposes: the fixed joints of {resolved.urdf}, in the frame of base_link {resolved.base_link!r}"
    sys.stdout.write(toml_text(resolved.table, header=header))
