"""Where a new sensor may go, and what its readings would be there.

Candidate points come from the layout's ``[mounting]``: a ``box`` sampled
on a grid, or explicit ``points``.  A part that reads fewer axes than its
kind has (``axes = ["x"]``) also gets candidate mounting directions: its
first axis pointed along each of :data:`DIRECTIONS`.

A candidate's rows are never derived here: they are the rows the model
machinery gives a sensor of that kind in a layout that holds it
(:class:`observa.model.physical.PhysicalModel` for the physical views, the
emission model for the emission view).  For a kind whose rows are affine in
its position (every kind linear in the feature states: an accelerometer's
``alpha x p`` and ``w x (w x p)``, a depth sensor's ``R p``, a GNSS
antenna's lever arm), four probes give the rows at every point:
``rows(p) = A0 + p_x A1 + p_y A2 + p_z A3``; a fifth probe at a random
point checks that they are affine, and a kind that fails the check (a range
to a beacon, a camera) is evaluated at every candidate, in layouts of up
to :data:`CHUNK` candidates at a time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from observa.errors import InputError
from observa.sensors import REGISTRY

#: Most candidate points one search takes (a grid finer than this is refused).
MAX_CANDIDATES = 20000
#: Grid points along the box's longest side when no step is given.
DEFAULT_POINTS = 10
#: Candidate directions of a partial-axis part's first axis (body frame):
#: the three axes, the six face diagonals and the four body diagonals (a
#: direction and its opposite give the same information).
DIRECTIONS = tuple(np.array(d, float) / np.linalg.norm(d) for d in (
    (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1),
    (1, 1, 1), (1, 1, -1), (1, -1, 1), (-1, 1, 1)))  # fmt: skip
#: Candidates per probe layout when a kind's rows must be evaluated one by one.
CHUNK = 400
#: Rows affine in position when the fifth probe agrees to this (relative).
AFFINE_RTOL = 1e-9
PROBE = "suggest_probe"


def grid(box: tuple, step: float | None) -> np.ndarray:
    """Points of the box ``(min, max)`` on a grid at most ``step`` metres
    apart, its faces included (the extremes of a box are where lever arms
    are longest; default: :data:`DEFAULT_POINTS` along the longest side).

    >>> grid(((0, 0, 0), (1, 1, 0.5)), 0.5).shape
    (18, 3)
    >>> float(grid(((0, 0, 0), (1, 0.6, 0)), 0.25)[:, 1].max())
    0.6
    """
    lo, hi = np.array(box[0], float), np.array(box[1], float)
    if step is None:
        step = float((hi - lo).max()) / (DEFAULT_POINTS - 1)
    if not (math.isfinite(step) and step > 0):
        raise InputError(f"grid step {step}: a positive number of metres")
    counts = np.ceil((hi - lo) / step - 1e-9).astype(int) + 1
    total = int(np.prod(counts.astype(float)))
    if total > MAX_CANDIDATES:
        raise InputError(f"a grid step of {step:g} m gives {total} points in the box; at most {MAX_CANDIDATES}: "
                         "take a coarser step")  # fmt: skip
    axes = [np.linspace(lo[k], hi[k], counts[k]) if counts[k] > 1 else lo[k:k + 1] for k in range(3)]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


def rotation_for(direction: np.ndarray) -> tuple:
    """``(roll, pitch, yaw)`` degrees that turn the sensor's x axis onto
    ``direction`` (roll 0): ``R e_x = (cos p cos y, cos p sin y, -sin p)``."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    pitch = -math.asin(max(-1.0, min(1.0, d[2])))
    yaw = math.atan2(d[1], d[0])
    return (0.0, round(math.degrees(pitch), 9) + 0.0, round(math.degrees(yaw), 9) + 0.0)


def article(word: str) -> str:
    """``word`` with its indefinite article (``an accelerometer``)."""
    return ("an " if word[:1].lower() in "aeiou" else "a ") + word


def usual_options(kind_name: str, rng: np.random.Generator) -> dict:
    """The options a sensor of a kind is tried with: its defaults, and for a
    required key without one (a range's beacon, a camera's landmarks) a
    seeded value in general position: a point 5 to 20 m away, or four."""
    kind = REGISTRY[kind_name]
    out = {}
    for key in kind.keys:
        if key.name == "position" or not key.required:
            continue
        if key.form == "triple":
            out[key.name] = _far_point(rng).tolist()
        elif key.form == "points":
            out[key.name] = [_far_point(rng).tolist() for _ in range(4)]
        else:
            raise InputError(f"{article(kind_name)} needs {key.name}: give it as an option")
    return out


def _far_point(rng: np.random.Generator) -> np.ndarray:
    d = rng.normal(size=3)
    d[0] = abs(d[0]) + 0.5  # ahead of the body: a camera facing forward sees it
    return np.round(d / np.linalg.norm(d) * rng.uniform(5.0, 20.0), 3)


@dataclass(frozen=True)
class Candidates:
    """Candidate placements of one kind and their rows.

    Attributes
    ----------
    kind : str
    options : dict
        The layout keys every candidate carries (besides position, rotation).
    positions : ndarray ``(C, 3)``
        Metres, body frame (zeros for a kind without a position).
    rotations : tuple
        ``(roll, pitch, yaw)`` degrees of each candidate.
    rows : ndarray ``(C, r, n)``
        Each candidate's rows over the problem's states, whitened (divided
        by the readings' σ), stacked over the operating points.
    affine : bool
        The rows were found affine in position (and were interpolated).
    coefficients : dict
        ``{rotation: (A0, A1, A2, A3)}`` when affine: the rows at any point.
    """

    kind: str
    options: dict
    positions: np.ndarray
    rotations: tuple
    rows: np.ndarray
    affine: bool
    coefficients: dict

    def __len__(self) -> int:
        return len(self.positions)

    def subset(self, keep) -> Candidates:
        """The candidates at the indices ``keep``."""
        keep = list(keep)
        return Candidates(self.kind, self.options, self.positions[keep], tuple(self.rotations[i] for i in keep),
                          self.rows[keep], self.affine, self.coefficients)  # fmt: skip

    def rows_at(self, position, rotation) -> np.ndarray:
        """Whitened rows of a sensor at ``position`` (affine kinds only)."""
        A0, A1, A2, A3 = self.coefficients[tuple(rotation)]
        p = np.asarray(position, float)
        return A0 + p[0] * A1 + p[1] * A2 + p[2] * A3


def sensor_table(kind: str, name: str, position, rotation, options: dict) -> dict:
    """A ``[[sensors]]`` table for a candidate (what the layout reader checks)."""
    table = {"type": kind, "name": name, **options}
    if REGISTRY[kind].position_required:
        table["position"] = [float(v) for v in position]
    if REGISTRY[kind].mounted and any(rotation):
        table["rotation"] = [float(v) for v in rotation]
    return table
