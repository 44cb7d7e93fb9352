"""observa suggest: quality against exhaustive search, and speed.

Quality: 20 seeded instances (kinds depth, accelerometer, gnss, range; 40
random candidate points in a box; 3 to add: 9,880 sets), the chosen set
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
from observa.analysis.placement.criteria import Problem
from observa.analysis.placement.rows import candidate_rows
from observa.analysis.placement.search import barrier, exhaustive, greedy, relaxation, swaps, value_gradient
from observa.analysis.views import VIEWS
from observa.layout import Mounting, layout_from_dict, load_layout

ROOT = Path(__file__).parents[1]
KINDS = ("depth", "accelerometer", "gnss", "range")


def quality(instances: int = 20) -> None:
    ratios, gaps = [], []
    view = VIEWS["local"]
    for i in range(instances):
        rng = np.random.default_rng(i)
        kind = KINDS[i % len(KINDS)]
        base = layout_from_dict({"sensors": [{"type": "gyroscope"}, {"type": "magnetometer"},
                                             {"type": "accelerometer", "position": [0.1, 0.0, 0.0]}]})
        positions = rng.uniform(-0.5, 0.5, (40, 3))
        options = {"beacon": [8.0, 3.0, -2.0]} if kind == "range" else {}
        pts = operating_points(base, view, i)
        states, W, _, c = candidate_rows(base, kind, options, positions, ((0.0, 0.0, 0.0),) * 40, True, pts, rng)
        targets = ("p_z", "roll", "pitch", "yaw") if kind != "range" else ("p_x", "p_y", "p_z", "yaw")
        problem = Problem.build(states, targets, W, c.rows, "d")
        chosen = swaps(problem, greedy(problem, 3))
        _, best = exhaustive(problem, 3)
        n = len(targets)
        ratios.append(np.exp((problem.of(chosen) - best) / n))
        gaps.append(np.exp((problem.of(chosen) - relaxation(problem, 3).bound) / n))
    print(f"quality: {instances} instances ({', '.join(KINDS)}), 40 points, 3 to add (9,880 sets)")
    print(f"  chosen / exhaustive optimum, n-th root of det: worst {min(ratios):.4f}, median {np.median(ratios):.4f}")
    print(f"  chosen / relaxation bound: worst {min(gaps):.4f}, median {np.median(gaps):.4f}")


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
    print(f"speed: {len(s.candidates)} candidate points, 4 accelerometers on robosub: {took:.2f} s "
          f"({took / baseline:.0f}x one local rank analysis, {baseline * 1e3:.1f} ms); bound gap {s.bound_gap:.4f}")
    # the relaxation alone, on the same problem as suggest builds it
    view = VIEWS["local"]
    rng = np.random.default_rng([0, 7])
    from observa.analysis.placement.candidates import grid

    points = grid(lay.mounting.box, step)
    states, W, _, c = candidate_rows(lay, "accelerometer", {}, points, ((0.0, 0.0, 0.0),) * len(points), True,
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
