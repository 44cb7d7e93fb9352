"""Small sweeps the sweep tests share: three depth sensors and a gyroscope,
a few milliseconds a design in the local view.  Three depth readings fix
p_z, roll and pitch exactly (three equations, three unknowns), so their σ
scale with the depth noise; the gyroscope reads the rates, which no depth
reading involves, so its grade changes neither."""

from __future__ import annotations

import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

BASE = """\
name = "three depth sensors and a gyroscope"
[[sensors]]
type = "depth"
name = "d1"
position = [0.5, 0.1, -0.1]
noise = 0.005
[[sensors]]
type = "depth"
name = "d2"
position = [-0.5, 0.15, -0.08]
noise = 0.005
[[sensors]]
type = "depth"
name = "d3"
position = [0.1, -0.2, -0.12]
noise = 0.005
[[sensors]]
type = "gyroscope"
name = "gyro"
noise = 0.001
"""

SPEC = """\
base = "base.toml"
targets = ["p_z", "roll"]
view = "local"

[[vary]]
type = "depth"
key = "noise"
values = [0.001, 0.005, 0.02]
cost = [400, 160, 40]

[[vary]]
sensor = "gyro"
key = "noise"
values = [1e-4, 1e-3]
cost = [900, 200]
"""


def write_spec(folder: Path, spec: str = SPEC, base: str = BASE) -> Path:
    (folder / "base.toml").write_text(base, encoding="utf-8")
    path = folder / "trade.toml"
    path.write_text(textwrap.dedent(spec), encoding="utf-8")
    return path
