"""Where each sensor sits and which way it reads, in numbers: what a drawing
of the layout shows.

Everything is read from what a kind declares (:mod:`observa.sensors.kind`),
never from its type's name:

- its point: the ``position`` (body frame, metres; a symbol at the value
  the layout's numbers give it, :func:`observa.layout.symbol_value`) when
  the kind takes one, else the body origin (``placed`` false: the reading
  does not depend on where it is);
- its axes in the body frame: the measured axes turned by the mounting
  rotation (``M e_i``), for a kind that takes ``axes``; a mounted kind
  with one reading (a rangefinder, a camera) reads along its own x; the
  world's axes for a kind without a mounting (a GNSS fix);
- the world points it reads: a key of three numbers or of points in metres
  (declared with the position's limit) other than the position itself, as
  a range's ``beacon`` and a camera's ``landmarks``.  They are drawn with
  the body at the world's origin, level, where body and world axes agree
  (FLU in ENU, FRD in NED).

>>> from observa.layout import layout_from_dict
>>> g = geometry_of(layout_from_dict({"sensors": [
...     {"type": "accelerometer", "name": "a", "position": [0.5, 0, 0], "rotation": [0, 0, 90], "axes": ["x"]},
...     {"type": "range", "name": "r", "position": [0, 0, 0.1], "beacon": [10, 0, 0]}]}))
>>> [(p.name, p.position, p.axes) for p in g.parts][0]
('a', (0.5, 0.0, 0.0), (('x', (0.0, 1.0, 0.0)),))
>>> g.parts[1].world
(('beacon', (10.0, 0.0, 0.0)),)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from observa.layout import Layout
from observa.model.kinematics import rotation_zyx
from observa.sensors import REGISTRY
from observa.sensors.keys import POSITION, POSITION_LIMIT

UNIT = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class Part:
    """One sensor as drawn: its point, its axes, the world points it reads."""

    name: str
    type: str
    position: tuple  # metres, body frame
    placed: bool  # its position enters its reading
    axes: tuple  # ((label, (x, y, z)), ...): unit directions in the body frame
    world: tuple  # ((key, (x, y, z)), ...): world points, metres
    mounted: bool  # its axes turn with a mounting rotation
    table: str = ""  # the [[sensors]] table it was written in (a DVL's beams: the DVL's name)


@dataclass(frozen=True)
class Geometry:
    frame: str
    parts: tuple
    box: tuple | None  # [mounting] box: (min xyz, max xyz)
    points: tuple  # [mounting] points

    @property
    def extent(self) -> float:
        """The body's size: the largest distance of a sensor or mounting
        point from the origin (metres; at least 0.1).  World points are left
        out: a beacon 50 m away does not make the vehicle bigger."""
        corners = [p.position for p in self.parts] + list(self.points)
        if self.box is not None:
            corners += [tuple(self.box[0]), tuple(self.box[1])]
        size = max((float(np.linalg.norm(c)) for c in corners), default=0.0)
        return max(size, 0.1)


def part_of(sensor, table: str = "") -> Part:
    """The drawing of one sensor, written in the ``[[sensors]]`` table called ``table``."""
    kind = REGISTRY[sensor.type]
    placed = kind.position_required
    position = tuple(float(c) for c in sensor.numeric_position()) if placed else (0.0, 0.0, 0.0)
    if kind.mounted:
        M = rotation_zyx(*sensor.rotation)
        labels = sensor.axes if kind.selectable_axes else ("x",)
        axes = tuple((a, tuple(float(v) for v in M[:, UNIT[a]])) for a in labels)
    elif kind.selectable_axes:
        axes = tuple((a, tuple(float(v) for v in np.eye(3)[UNIT[a]])) for a in sensor.axes)
    else:
        axes = ()
    world = []
    for key in kind.keys:
        if key is POSITION or key.limit != POSITION_LIMIT or key.form not in ("triple", "points"):
            continue
        value = sensor.option(key.name)
        if value is None:
            continue
        for point in ([value] if key.form == "triple" else value):
            world.append((key.name, tuple(float(c) for c in point)))
    return Part(sensor.name, sensor.type, position, placed, axes, tuple(world), kind.mounted, table or sensor.name)


def geometry_of(layout: Layout) -> Geometry:
    """Every sensor of ``layout`` as drawn, and its ``[mounting]``."""
    from observa.analysis.check import instruments

    table = {name: unit.name for unit in instruments(layout) for name in unit.sensors}
    m = layout.mounting
    box = None if m is None or m.box is None else (tuple(map(float, m.box[0])), tuple(map(float, m.box[1])))
    points = () if m is None else tuple(tuple(map(float, p)) for p in m.points)
    return Geometry(layout.frame, tuple(part_of(s, table[s.name]) for s in layout.sensors), box, points)
