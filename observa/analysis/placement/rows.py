"""The rows of a layout and of candidate sensors, from the model machinery.

Every matrix here is one the views build: the physical model's Jacobian at
each operating point (local view: one point; over time: points along the
motion, stacked), or the emission matrix.  Candidates are added to a copy
of the layout as ordinary sensors, and their rows are read off by the
measurement names.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from observa.analysis.placement.candidates import AFFINE_RTOL, CHUNK, PROBE, Candidates, sensor_table
from observa.layout import Layout, layout_from_dict
from observa.sensors import REGISTRY


def sensors_of(layout: Layout, tables: list) -> tuple:
    """Sensors read from ``[[sensors]]`` tables by the layout reader, in the
    layout's frame (a kind's defaults, such as a magnetometer's field, follow it)."""
    return layout_from_dict({"frame": layout.frame, "sensors": tables}, source="suggested sensors").sensors


def with_sensors(layout: Layout, sensors: tuple) -> Layout:
    return replace(layout, sensors=tuple(layout.sensors) + tuple(sensors))


def matrix(layout: Layout, physical: bool, points) -> tuple:
    """``(states, measurements, H, noise)``: the view's rows of ``layout``,
    stacked over the operating ``points`` (physical) or the emission matrix."""
    if physical:
        from observa.model.physical import PhysicalModel

        model = PhysicalModel.of(layout)
        H = np.vstack([model.jacobian(np.asarray(x, float)) for x in points])
        return model.states, model.measurements * len(points), H, np.tile(model.noise, len(points))
    from observa.model.emission import build_emission

    model = build_emission(layout, layout.centripetal)
    return model.states, model.measurements, model.numeric(), model.noise


def owner(measurement: str) -> str:
    """The sensor a measurement name belongs to (``acc.x`` -> ``acc``)."""
    return measurement.split(".", 1)[0]


def candidate_rows(layout: Layout, kind: str, options: dict, positions: np.ndarray, rotations: tuple,
                   physical: bool, points, rng: np.random.Generator) -> tuple:  # fmt: skip
    """``(states, base rows, base noise, Candidates)``: the layout's own rows and
    every candidate's, whitened (each row divided by its reading's σ), over
    the states of the layout with one such sensor added."""
    distinct = sorted(set(rotations))
    probes = []
    for r in distinct:  # four probes a rotation: the origin and the unit points
        probes += [(p, r) for p in (np.zeros(3), *np.eye(3), rng.uniform(-1, 1, 3))]
    states, base, base_noise, rows = _rows_of(layout, kind, options, probes, physical, points)
    coefficients, affine = {}, REGISTRY[kind].position_required
    for j, r in enumerate(distinct):
        R0, Rx, Ry, Rz, Rc = rows[5 * j : 5 * j + 5]
        A = (R0, Rx - R0, Ry - R0, Rz - R0)
        coefficients[r] = A
        p = probes[5 * j + 4][0]
        guess = A[0] + p[0] * A[1] + p[1] * A[2] + p[2] * A[3]
        if np.abs(guess - Rc).max() > AFFINE_RTOL * max(np.abs(Rc).max(), 1e-300):
            affine = False
    if not REGISTRY[kind].position_required:
        out = np.stack([coefficients[r][0] for r in rotations])
    elif affine:
        index = {r: j for j, r in enumerate(distinct)}
        A = np.stack([np.stack(coefficients[r]) for r in distinct])  # (R, 4, rows, n)
        k = np.array([index[r] for r in rotations])
        out = A[k, 0] + np.einsum("c,cij->cij", positions[:, 0], A[k, 1]) \
            + np.einsum("c,cij->cij", positions[:, 1], A[k, 2]) + np.einsum("c,cij->cij", positions[:, 2], A[k, 3])
    else:
        parts = []
        for start in range(0, len(positions), CHUNK):
            chunk = list(zip(positions[start : start + CHUNK], rotations[start : start + CHUNK]))
            parts.append(_rows_of(layout, kind, options, chunk, physical, points)[3])
        out = np.concatenate(parts)
    cands = Candidates(kind, dict(options), np.asarray(positions, float), tuple(rotations), out,
                       affine and REGISTRY[kind].position_required, coefficients if affine else {})  # fmt: skip
    return states, base, base_noise, cands


def _rows_of(layout, kind, options, placed, physical, points):
    tables = [sensor_table(kind, f"{PROBE}{i}", p, r, options) for i, (p, r) in enumerate(placed)]
    added = sensors_of(layout, tables)
    states, names, H, noise = matrix(with_sensors(layout, added), physical, points)
    W = H / np.where(noise > 0, noise, 1e-3 * noise[noise > 0].min(initial=1.0))[:, None]
    who = [owner(m) for m in names]
    base = [k for k, w in enumerate(who) if not w.startswith(PROBE)]
    groups = {}
    for k, w in enumerate(who):
        if w.startswith(PROBE):
            groups.setdefault(int(w[len(PROBE):].split("_")[0]), []).append(k)
    rows = np.stack([W[groups[i]] for i in range(len(placed))])
    return states, W[base], noise[base], rows
