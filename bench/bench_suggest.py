"""observa suggest: quality against exhaustive search, and speed.

Quality: 20 seeded instances (kinds depth, accelerometer, gnss, range; 40
random candidate points in a box; 3 to add: 9,880 sets), the chosen set
against the exhaustive optimum as the n-th root of the det ratio (Joshi and
Boyd's measure), and the relaxation's gap.  Speed: 1,000 candidate points,
4 accelerometers added to layouts/robosub.toml, in process, as a ratio to
one `observa rank --view local` analysis of the same layout in the same run.

    python bench/bench_suggest.py
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from observa.analysis.placement import operating_points, suggest
from observa.analysis.placement.criteria import Problem
from observa.analysis.placement.rows import candidate_rows
from observa.analysis.placement.search import exhaustive, greedy, relaxation, swaps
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


def speed() -> None:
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


if __name__ == "__main__":
    quality()
    speed()
