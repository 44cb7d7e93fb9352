"""``observa ros`` on a node with 5 inputs, whole process (target <= 2 s), and
``observa check`` on 50 robot_localization files in one call against 50
separate calls (target >= 10x), in the same run.

The node is robot_localization's own template (params/ekf.yaml: odom0,
odom1, pose0, twist0, imu0), analysed with the default 60 s bound; its
baseline, interleaved, is ``observa rank layouts/robosub.toml --view
dynamic``.  The 50 files are copies of tests/ros/configs (each under its own
name), judged with ``--require roll,pitch`` (the verdicts, no σ); the
baseline is what a CI script would do without a batch: ``observa check FILE
--require roll,pitch`` once per file.  Wall and CPU (user + system of the
child processes) are printed; the machine is shared, so both matter.

    python bench/bench_ros.py [--count 50] [--runs 5]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from common import observa_cmd, wall_and_cpu  # noqa: E402

ROOT = Path(__file__).parents[1]
CONFIGS = ROOT / "tests" / "ros" / "configs"


def run(cmd: list, cwd, env) -> tuple[float, float]:
    """``(wall, cpu)`` seconds of one whole process (exit 0 or 1)."""
    return wall_and_cpu(cmd, cwd, env, ok=(0, 1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=50)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    cmd = observa_cmd()
    env = dict(os.environ, NO_COLOR="1", OPENBLAS_NUM_THREADS="1")
    node = cmd + ["ros", str(CONFIGS / "rl_ekf.yaml"), "--json"]
    base = cmd + ["rank", str(ROOT / "layouts" / "robosub.toml"), "--view", "dynamic", "--json"]
    run(node, ROOT, env), run(base, ROOT, env)  # warm the compile caches
    nodes, bases = [], []
    for _ in range(args.runs):
        nodes.append(run(node, ROOT, env))
        bases.append(run(base, ROOT, env))
    wall, cpu = statistics.median(w for w, _ in nodes), statistics.median(c for _, c in nodes)
    bwall, bcpu = statistics.median(w for w, _ in bases), statistics.median(c for _, c in bases)
    print(f"observa ros params/ekf.yaml (5 inputs, 60 s bound), whole process, median of {args.runs}: "
          f"{wall:.2f} s wall, {cpu:.2f} s CPU (target <= 2 s)")
    print(f"  beside observa rank robosub --view dynamic: {bwall:.2f} s wall, {bcpu:.2f} s CPU "
          f"(ratio {wall / bwall:.2f} wall, {cpu / bcpu:.2f} CPU)")
    sources = sorted(CONFIGS.glob("*.yaml"))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        paths = []
        for k in range(args.count):
            path = folder / f"config_{k:02d}_{sources[k % len(sources)].name}"
            shutil.copy(sources[k % len(sources)], path)
            paths.append(path)
        separate_wall, separate_cpu = 0.0, 0.0
        for p in paths:
            w, c = run(cmd + ["check", str(p), "--require", "roll,pitch", "--format", "json"], folder, env)
            separate_wall, separate_cpu = separate_wall + w, separate_cpu + c
        one_wall, one_cpu = run(cmd + ["check", *map(str, paths), "--require", "roll,pitch", "--format", "json"],
                                folder, env)  # fmt: skip
    print(f"{args.count} parameter files: {args.count} x observa check FILE: {separate_wall:.1f} s wall, "
          f"{separate_cpu:.1f} s CPU; one observa check of all: {one_wall:.1f} s wall, {one_cpu:.1f} s CPU")
    print(f"ratio: {separate_wall / one_wall:.1f}x wall, {separate_cpu / one_cpu:.1f}x CPU (target >= 10x)")


if __name__ == "__main__":
    main()
