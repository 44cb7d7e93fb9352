"""The conformance suite of a sensor kind, run on the kind's ``example``
(:attr:`observa.sensors.kind.SensorKind.example`):

- its model against the independent finite-difference simulator
  (:mod:`observa.filter.simulate`) along a tumbling motion (at rest for a
  kind true only at rest), to 1e-6 relative, and ``valid`` false exactly
  where the simulator has no reading (both ways);
- the Jacobian of the model against central finite differences;
- for a kind with an emission block: the emission view's rows, times its
  feature states computed from the simulated truth by their definitions
  (``a`` is ``R^T a_world``, ``u`` is ``R^T v``, ...), against the
  simulator's readings;
- ``observa rank --json`` (the emission and local views) against the rank
  schema, and the text at 80 columns: no line wider.

``tests/sensors/test_conformance.py`` runs it over the registry; a kind
defined in a test runs it by being registered.
"""

from __future__ import annotations

import copy
import json
from functools import lru_cache

import numpy as np

from observa.filter.simulate import Motion, record
from observa.layout import layout_from_dict
from observa.layout.writing import toml_text
from observa.model.emission import build_emission
from observa.model.kinematics import rotation_zyx_array
from observa.model.physical import PhysicalModel, random_state
from observa.sensors import REGISTRY

#: The motion, length and rate every kind is simulated along (short: the suite's time is shared).
MOTION, SECONDS, RATE = "tumble", 3.0, 20.0
TOLERANCE = 1e-6  # relative to the largest reading
WIDTH = 80


def frames(kind: str) -> tuple:
    """The body frames the example runs in: its own, or both."""
    own = REGISTRY[kind].example.get("frame")
    return (own,) if own else ("FLU", "FRD")


def example(kind: str, frame: str | None = None, noiseless: bool = False) -> dict:
    """The kind's example table (a copy), in ``frame``; without noise for the simulator."""
    table = copy.deepcopy(REGISTRY[kind].example)
    if frame:
        table["frame"] = frame
    if noiseless:
        for sensor in table["sensors"]:
            sensor.pop("noise_density", None)
            sensor.pop("rate", None)
            sensor["noise"] = 0.0
    return table


@lru_cache(maxsize=64)
def _run(kind: str, frame: str):
    lay = layout_from_dict(example(kind, frame, noiseless=True), f"{kind} example")
    motion = "still" if REGISTRY[kind].needs_rest else MOTION  # a reading true only at rest
    return lay, record(lay, Motion.named(motion, 2), SECONDS, RATE, seed=2)


def check_simulator(kind: str, frame: str) -> None:
    lay, rec = _run(kind, frame)
    model = PhysicalModel.of(lay)
    assert any(s.type == kind for s in lay.sensors), "the example has no sensor of its kind"
    predicted = np.array([model.h(x) for x in rec.truth])
    read = np.isfinite(rec.readings)
    assert read.mean() >= 0.5, f"the simulator has readings at {read.mean():.0%} of the samples only"
    scale = np.abs(rec.readings[read]).max()
    worst = np.abs(predicted - rec.readings)[read].max() / scale
    assert worst <= TOLERANCE, f"model and simulator differ by {worst:.2e} of the largest reading"
    rows = 0
    for s in (s for s in model.emission.layout.sensors if not REGISTRY[s.type].linear):
        rows = model.measurements.index(f"{s.name}.{s.axes[0]}" if s.axes[0] else s.name)
        valid = REGISTRY[s.type].valid
        if valid is not None:  # where the simulator has no reading, valid() says so, row by row
            said = np.array([np.asarray(valid(s, lay, x[:18]), bool)[REGISTRY[s.type].columns(s)] for x in rec.truth])
            missing = ~read[:, rows : rows + len(s.axes)]
            assert not (said & missing).any(), f"{s.name}: valid() where the simulator has no reading"
            assert not (~said & ~missing).any(), f"{s.name}: the simulator reads where valid() says there is none"


def check_jacobian(kind: str, frame: str, step: float = 1e-6) -> None:
    lay, _ = _run(kind, frame)
    model = PhysicalModel.of(lay)
    x = random_state(model, 3)
    h, J = model.h_and_jacobian(x)
    numeric = np.stack([(model.h(x + step * e) - model.h(x - step * e)) / (2 * step) for e in np.eye(len(x))], axis=1)
    scale = max(1.0, np.abs(numeric).max())
    assert np.abs(J - numeric).max() <= 1e-6 * scale, f"Jacobian off by {np.abs(J - numeric).max():.2e}"


def features(states: tuple, truth: np.ndarray, biases: tuple) -> np.ndarray:
    """The emission view's states at each simulated true state, each from
    its definition (never the compiled feature map)."""
    R = rotation_zyx_array(truth[:, 9], truth[:, 10], truth[:, 11])
    body = {"a": np.einsum("tji,tj->ti", R, truth[:, 6:9]), "alpha": truth[:, 15:18], "w": truth[:, 12:15],
            "u": np.einsum("tji,tj->ti", R, truth[:, 3:6]), "p": truth[:, 0:3]}  # fmt: skip
    axis = {"x": 0, "y": 1, "z": 2}
    columns = []
    for s in states:
        group, _, rest = s.partition("_")
        if s.startswith("b_"):
            columns.append(truth[:, 18 + biases.index(s)])
        elif group in body and rest in axis:
            columns.append(body[group][:, axis[rest]])
        elif group == "w" and len(rest) == 2:  # the rate products w_xx, w_xy, ...
            columns.append(body["w"][:, axis[rest[0]]] * body["w"][:, axis[rest[1]]])
        elif len(s) == 3 and s[0] == "R":
            columns.append(R[:, int(s[1]) - 1, int(s[2]) - 1])
        else:
            raise AssertionError(f"emission state {s!r}: the conformance suite does not know its definition")
    return np.stack(columns, axis=1)


def check_emission(kind: str, frame: str) -> None:
    lay, rec = _run(kind, frame)
    emission = build_emission(lay, "full")
    model = PhysicalModel.of(lay)
    F = features(emission.states, rec.truth, model.biases)
    predicted = F @ emission.numeric().T
    got = rec.readings[:, : predicted.shape[1]]  # the linear kinds' readings come first
    worst = np.abs(predicted - got).max() / np.abs(got).max()
    assert worst <= TOLERANCE, f"emission rows and simulator differ by {worst:.2e} of the largest reading"


def check_cli(kind: str, folder) -> None:
    """``observa rank`` on the example: JSON that its schema takes, text within 80 columns."""
    from helpers import run_cli, validator

    path = folder / f"{kind}.toml"
    path.write_text(toml_text(example(kind)), encoding="utf-8")
    views = ("emission", "local") if REGISTRY[kind].linear else ("local",)
    for view in views:
        args = ("rank", str(path), "--view", view, "--condition-time", "0")
        done = run_cli(*args, "--json")
        assert done.returncode == 0, done.stderr
        errors = [e.message[:120] for e in validator("rank").iter_errors(json.loads(done.stdout))]
        assert errors == [], errors
        text = run_cli(*args, env={"COLUMNS": str(WIDTH)})
        assert text.returncode == 0, text.stderr
        wide = [line for line in (text.stdout + text.stderr).splitlines() if len(line) > WIDTH]
        assert wide == [], f"{' '.join(args[2:])}: lines wider than {WIDTH} columns"
    listed = json.loads(run_cli("sensors", "--json").stdout)["sensors"]
    assert kind in [k["type"] for k in listed]


def check_all(kind: str, folder) -> None:
    """Every check of a kind (what a kind defined in a test calls)."""
    assert REGISTRY[kind].example, f"sensor kind {kind!r} has no example"
    for frame in frames(kind):
        check_simulator(kind, frame)
        check_jacobian(kind, frame)
        if REGISTRY[kind].linear:
            check_emission(kind, frame)
    check_cli(kind, folder)
