"""The rows of a layout and of candidate sensors, from the model machinery.

Every matrix here is one the views build: the physical model's Jacobian at
the operating point (local view), the dynamic view's jets (each reading's
Taylor coefficients over the start state, with the unknown input jets as
extra nuisance columns: the information with the inputs projected out, as
the view's matrix is), the Jacobians at points along a motion, stacked
(``--duration``: a proxy for the bound over time), or the emission matrix.  Candidates are added to a copy
of the layout as ordinary sensors, and their rows are read off by the
measurement names.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from observa.analysis.placement.candidates import (
    AFFINE_RTOL,
    CHUNK,
    PROBE,
    Candidates,
    sensor_table,
)
from observa.analysis.placement.candidates import article
from observa.analysis.placement.common import PlacementInputError, whiten
from observa.layout import Layout, layout_from_dict
from observa.sensors import REGISTRY


def sensors_of(layout: Layout, tables: list) -> tuple:
    """Sensors read from ``[[sensors]]`` tables by the layout reader, in the
    layout's frame (a kind's defaults, such as a magnetometer's field, follow it)."""
    return layout_from_dict({"frame": layout.frame, "sensors": tables}, source="suggested sensors").sensors


def with_sensors(layout: Layout, sensors: tuple) -> Layout:
    return replace(layout, sensors=tuple(layout.sensors) + tuple(sensors))


#: How a layout's rows are read: the emission matrix, the Jacobians at the
#: operating points stacked, or the dynamic view's window from the first point.
HOWS = ("emission", "points", "window")


def matrix(layout: Layout, how: str, points) -> tuple:
    """``(states, measurements, H, noise)``: the rows of ``layout`` read
    ``how`` (one of :data:`HOWS`) at the operating ``points``."""
    if how == "emission":
        from observa.model.emission import build_emission

        model = build_emission(layout, layout.centripetal)
        return model.states, model.measurements, model.numeric(), model.noise
    from observa.model.physical import PhysicalModel

    model = PhysicalModel.of(layout)
    if how == "window":
        states, H = window_matrix(model, np.asarray(points[0], float))
        steps = H.shape[0] // len(model.measurements)
        return states, model.measurements * steps, H, np.tile(model.noise, steps)
    H = np.vstack([model.jacobian(np.asarray(x, float)) for x in points])
    return model.states, model.measurements * len(points), H, np.tile(model.noise, len(points))


def window_matrix(model, x: np.ndarray) -> tuple:
    """``(states, H)``: the dynamic view's rows at ``x``: each reading's
    Taylor coefficients of orders 0 to K (order-major, as the readings of
    successive samples) over the start state and the input jets
    (:func:`observa.analysis.jets.jet_matrix`, along the constant-input
    path).  With the input jets nuisance without a prior, the information
    on the start state is the view's matrix's (inputs projected out), and it
    adds up over readings, as the search needs."""
    from observa.analysis.jets import input_names, jet_matrix

    Jx, Ju = jet_matrix(model, x)
    H = np.hstack([Jx, Ju])
    m = len(model.measurements)
    H = H.reshape(m, -1, H.shape[1]).transpose(1, 0, 2).reshape(-1, H.shape[1])
    return tuple(model.states) + input_names(), H


def _plain(value):
    """A sensor option as the reader takes it (lists, not tuples)."""
    return [_plain(v) for v in value] if isinstance(value, (list, tuple)) else value


def table_of(sensor) -> dict:
    """The ``[[sensors]]`` table of a sensor the reader has read (its name left out)."""
    kind = REGISTRY[sensor.type]
    table = sensor_table(sensor.type, "", sensor.position, sensor.rotation, {k: _plain(v) for k, v in sensor.options})
    del table["name"]
    if kind.selectable_axes:
        table["axes"] = list(sensor.axes)
    return table


def owner(measurement: str) -> str:
    """The sensor a measurement name belongs to (``acc.x`` -> ``acc``)."""
    return measurement.split(".", 1)[0]


def candidate_rows(layout: Layout, kind: str, options: dict, positions: np.ndarray, rotations: tuple,
                   how: str, points, rng: np.random.Generator) -> tuple:  # fmt: skip
    """``(states, base rows, Candidates)``: the layout's own rows and
    every candidate's, whitened (each row divided by its reading's σ), over
    the states of the layout with one such sensor added.  A candidate whose
    rows are not finite (a rangefinder looking away from the floor) keeps
    them: the caller drops it (:meth:`Candidates.finite`)."""
    distinct = sorted(set(rotations))
    probes = []
    for r in distinct:  # four probes a rotation: the origin and the unit points
        probes += [(p, r) for p in (np.zeros(3), *np.eye(3), rng.uniform(-1, 1, 3))]
    states, base, rows = _rows_of(layout, kind, options, probes, how, points)
    coefficients, affine = {}, REGISTRY[kind].position_required
    for j, r in enumerate(distinct):
        R0, Rx, Ry, Rz, Rc = rows[5 * j : 5 * j + 5]
        A = (R0, Rx - R0, Ry - R0, Rz - R0)
        coefficients[r] = A
        p = probes[5 * j + 4][0]
        guess = A[0] + p[0] * A[1] + p[1] * A[2] + p[2] * A[3]
        if not np.isfinite(np.stack(rows[5 * j : 5 * j + 5])).all() \
                or np.abs(guess - Rc).max() > AFFINE_RTOL * max(np.abs(Rc).max(), 1e-300):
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
            parts.append(_rows_of(layout, kind, options, chunk, how, points)[2])
        out = np.concatenate(parts)
    cands = Candidates(kind, dict(options), np.asarray(positions, float), tuple(rotations), out,
                       affine and REGISTRY[kind].position_required, coefficients if affine else {})  # fmt: skip
    return states, base, cands


def _rows_of(layout, kind, options, placed, how, points):
    tables = [sensor_table(kind, f"{PROBE}{i}", p, r, options) for i, (p, r) in enumerate(placed)]
    added = sensors_of(layout, tables)
    states, names, H, noise = matrix(with_sensors(layout, added), how, points)
    W = whiten(H, noise)
    who = [owner(m) for m in names]
    base = [k for k, w in enumerate(who) if not w.startswith(PROBE)]
    groups = {}
    for k, w in enumerate(who):
        if w.startswith(PROBE):
            groups.setdefault(int(w[len(PROBE):].split("_")[0]), []).append(k)
    missing = [i for i in range(len(placed)) if i not in groups]
    if missing:
        raise PlacementInputError(f"{article(kind)} sensor has no rows in this view (not polynomial in the emission "
                                  "view's feature states); judge it in the local or dynamic view", "view")  # fmt: skip
    rows = np.stack([W[groups[i]] for i in range(len(placed))])
    return states, W[base], rows
