"""observa suggest in the dynamic view against the local view, same run.

A six-sensor AUV (layouts/auv.toml plus an IMU accelerometer and a
barometer) with a [mounting] box: two depth sensors placed among the box's
grid points (``--step``, 0.2 m: 54 points; 0.15 m: 90).  Each view runs in a
child process of its own, three rounds interleaved, so that peak memory
(``ru_maxrss``) is that view's alone; printed: seconds, the ratio to the
local view of the same round, peak MB.  Targets (issue 18): within 3x of
the local view, under 300 MB.

    python bench/bench_suggest_dynamic.py [--step 0.15] [--rounds 3] [--before TREE]

``--before TREE``: also the dynamic view of another checkout (the tree
before a change), interleaved, as a ratio to this tree's.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, resource, sys, time
from observa.analysis.placement import suggest
from observa.analysis.views import VIEWS
from observa.layout import layout_from_dict
from observa.layout.reading import read_table

table = read_table("layouts/auv.toml")
table["sensors"] += [{"type": "accelerometer", "name": "imu_acc", "position": [0.0, 0.0, 0.0]},
                     {"type": "barometer", "name": "baro", "position": [0.1, 0.0, -0.2]}]
table["mounting"] = {"box": {"min": [-0.5, -0.2, -0.2], "max": [0.5, 0.2, 0.2]}}
lay = layout_from_dict(table, "auv6.toml")
start = time.perf_counter()
s = suggest(lay, VIEWS[sys.argv[1]], add="depth", count=2, step=float(sys.argv[2]))
print(json.dumps({"seconds": time.perf_counter() - start, "candidates": s.candidate_count,
                  "mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "added": [a.position for a in s.added]}))
"""


def child(view: str, step: float, tree: Path = ROOT) -> dict:
    env = {**os.environ, "PYTHONPATH": str(tree), "OPENBLAS_NUM_THREADS": "1"}
    done = subprocess.run([sys.executable, "-c", CHILD, view, str(step)], cwd=tree, env=env, capture_output=True,
                          text=True, check=True)  # fmt: skip
    return json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--step", type=float, default=0.2)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--before", type=Path, default=None)
    args = parser.parse_args()
    child("local", args.step)  # the numba cache and the OS's file cache warm, not timed
    ratios, rows = [], []
    for _ in range(args.rounds):
        local, dynamic = child("local", args.step), child("dynamic", args.step)
        ratios.append(dynamic["seconds"] / local["seconds"])
        rows.append((local, dynamic))
        line = (f"local {local['seconds']:.1f} s {local['mb']:.0f} MB | dynamic {dynamic['seconds']:.1f} s "
                f"{dynamic['mb']:.0f} MB | ratio {ratios[-1]:.1f} | {dynamic['candidates']} candidates")  # fmt: skip
        if args.before is not None:
            old = child("dynamic", args.step, args.before)
            same = "same" if old["added"] == dynamic["added"] else "DIFFERENT"
            line += (f" | before: {old['seconds']:.1f} s {old['mb']:.0f} MB, {old['seconds'] / dynamic['seconds']:.1f}x "
                     f"slower, {same} placement")  # fmt: skip
        print(line, flush=True)
    print(f"dynamic / local: median {statistics.median(ratios):.1f} ({min(ratios):.1f}-{max(ratios):.1f}); "
          f"dynamic peak {max(d['mb'] for _, d in rows):.0f} MB")  # fmt: skip


if __name__ == "__main__":
    main()
