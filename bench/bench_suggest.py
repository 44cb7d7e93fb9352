"""observa suggest: quality against exhaustive search, and speed.

Quality: 20 seeded instances (kinds depth, accelerometer, gnss, range, each
with targets it reaches, the optimum checked to be well conditioned, range
sensors over four beacons; 40 random candidate points in a box; 3 to add:
9,880 sets), the chosen set
against the exhaustive optimum as the n-th root of the det ratio (Joshi and
Boyd's measure), and the relaxation's gap.  Speed: 1,000 candidate points,
4 accelerometers added to layouts/robosub.toml, in process, as a ratio to
one `observa rank --view local` analysis of the same layout in the same run;
with --full, also the relaxation solved by Newton's method over every
candidate (the method before column generation, about a minute) against the
column generation's certified bound.

    python bench/bench_suggest.py [--full]
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from observa.analysis.placement import operating_points, suggest
from observa.analysis.placement.criteria import RIDGE, Problem
from observa.analysis.placement.rows import candidate_rows
from observa.analysis.placement.search import barrier, choose, exhaustive, greedy, relaxation, swaps, value_gradient
from observa.analysis.views import VIEWS
from observa.layout import Mounting, layout_from_dict, load_layout

ROOT = Path(__file__).parents[1]
KINDS = ("depth", "accelerometer", "gnss", "range")


#: Each kind with targets it reaches from the base layout (gyroscope,
#: magnetometer, one accelerometer), so that the optimum is well conditioned
#: and the figures measure the search, not the ridge.
TARGETS = {"depth": ("p_z", "roll", "pitch"), "accelerometer": ("alpha_x", "alpha_y", "alpha_z"),
           "gnss": ("p_x", "p_y", "p_z", "yaw"), "range": ("p_x", "p_y", "p_z")}  # fmt: skip
#: The optimum's smallest eigenvalue of S (scaled columns) must be this many
#: times the ridge: the ridge then moves its log det by under 1e-3 nats a target.
CONDITIONED = 1e3
#: Range sensors: each candidate point tried with one of this many beacons.
BEACONS = 4


def instance(i: int):
    """The ``i``-th quality instance: ``(kind, Problem)``."""
    rng = np.random.default_rng(i)
    kind = KINDS[i % len(KINDS)]
    view = VIEWS["local"]
    base = layout_from_dict({"sensors": [{"type": "gyroscope"}, {"type": "magnetometer"},
                                         {"type": "accelerometer", "position": [0.1, 0.0, 0.0]}]})
    positions = rng.uniform(-0.5, 0.5, (40, 3))
    pts = operating_points(base, view, i)
    still = ((0.0, 0.0, 0.0),) * 40
    if kind == "range":  # each sensor its own beacon, as suggest gives them: 40 points over 4 beacons
        rows = []
        for b in range(BEACONS):
            d = rng.normal(size=3)
            beacon = (d / np.linalg.norm(d) * 10.0).round(3).tolist()  # 10 m away, any direction
            part = slice(b * 40 // BEACONS, (b + 1) * 40 // BEACONS)
            states, W, c = candidate_rows(base, kind, {"beacon": beacon}, positions[part], still[part], "points",
                                             pts, rng)  # fmt: skip
            rows.append(c.rows)
        rows = np.concatenate(rows)
    else:
        states, W, c = candidate_rows(base, kind, {}, positions, still, "points", pts, rng)
        rows = c.rows
    return kind, Problem.build(states, TARGETS[kind], W, rows, "d")


def quality(instances: int = 20) -> None:
    ratios, gaps, worst_condition = [], [], np.inf
    for i in range(instances):
        kind, problem = instance(i)
        chosen, relaxed = choose(problem, 3)  # what suggest itself does
        best_set, best = exhaustive(problem, 3)
        smallest = np.linalg.eigvalsh(problem.schur(problem.base + problem.info[list(best_set)].sum(axis=0))).min()
        assert smallest > CONDITIONED * RIDGE, (i, kind, smallest)  # the optimum is not the ridge's
        worst_condition = min(worst_condition, smallest / RIDGE)
        n = len(problem.targets)
        ratios.append(np.exp((problem.of(chosen) - best) / n))
        gaps.append(np.exp((problem.of(chosen) - relaxed.bound) / n))
    print(f"quality: {instances} instances ({', '.join(KINDS)}; targets each reaches), 40 points, 3 to add "
          "(9,880 sets)")
    print(f"  the optimum's smallest eigenvalue of S: at least {worst_condition:.2g} times the ridge")
    print(f"  chosen / exhaustive optimum, n-th root of det: worst {min(ratios):.4f}, median {np.median(ratios):.4f}")
    print(f"  chosen / relaxation bound: worst {min(gaps):.4f}, median {np.median(gaps):.4f}")
    for k in KINDS:
        mine = [j for j in range(instances) if KINDS[j % len(KINDS)] == k]
        print(f"  {k:13s} chosen / optimum worst {min(ratios[j] for j in mine):.6f}; "
              f"chosen / bound worst {min(gaps[j] for j in mine):.4f}, median {np.median([gaps[j] for j in mine]):.4f}")


def speed(full: bool = False) -> None:
    lay = load_layout(ROOT / "layouts" / "robosub.toml")
    lay = replace(lay, mounting=Mounting(box=((-0.5, -0.3, -0.2), (0.5, 0.3, 0.2))))
    VIEWS["local"].analyze(lay)  # warm the compiled kernels
    t = time.perf_counter()
    VIEWS["local"].analyze(lay)
    baseline = time.perf_counter() - t
    step = 0.6 / 9.0  # 16 x 10 x 7 points: about 1,000
    t = time.perf_counter()
    s = suggest(lay, VIEWS["local"], add="accelerometer", count=4, step=step)
    took = time.perf_counter() - t
    print(f"speed: {s.candidate_count} candidate points, 4 accelerometers on robosub: {took:.2f} s "
          f"({took / baseline:.0f}x one local rank analysis, {baseline * 1e3:.1f} ms); bound gap {s.bound_gap:.4f}")
    # the relaxation alone, on the same problem as suggest builds it
    view = VIEWS["local"]
    rng = np.random.default_rng([0, 7])
    from observa.analysis.placement.candidates import grid

    points = grid(lay.mounting.box, step)
    states, W, c = candidate_rows(lay, "accelerometer", {}, points, ((0.0, 0.0, 0.0),) * len(points), "points",
                                     operating_points(lay, view, 0), rng)  # fmt: skip
    problem = Problem.build(states, s.targets, W, c.rows, "d")
    chosen = swaps(problem, greedy(problem, 4))
    t = time.perf_counter()
    relaxed = relaxation(problem, 4, start=chosen)
    cg = time.perf_counter() - t
    print(f"  relaxation by column generation: {cg:.3f} s, {relaxed.rounds} rounds, support {relaxed.support} "
          f"of {len(points)}, {relaxed.newton_steps} Newton steps; bound - value {relaxed.bound - relaxed.value:.2e} "
          f"nats (tolerance {relaxed.tol:.1e})")
    if full:
        t = time.perf_counter()
        z, gap, steps = barrier(problem, 4, 1.0, np.arange(len(points)), 1e-6)
        whole = time.perf_counter() - t
        value = value_gradient(problem, z)[0] + 2 * np.log(problem.scale[list(problem.targets)]).sum()
        print(f"  relaxation by Newton over every candidate: {whole:.1f} s ({whole / cg:.0f}x), {steps} steps; "
              f"its bound {value + gap:.7f}, column generation's {relaxed.bound:.7f} nats")


if __name__ == "__main__":
    quality()
    speed(full="--full" in sys.argv[1:])
