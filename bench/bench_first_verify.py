"""The first ``observa verify`` of an installation (an empty numba cache:
every kernel it uses compiles) against the same command on the warm cache
it leaves, and against ``python -c "import numpy, sympy"``, alternated in
one run.  Target: the cold run within 8 s wall on an idle 2-core machine.

Run from the repository root:  python bench/bench_first_verify.py [ROUNDS] [TREE ...]

Each round gives every tree (default: this one) a fresh ``NUMBA_CACHE_DIR``,
runs ``verify layouts/robosub.toml`` cold, then warm, with ``PYTHONPATH``
set to the tree; the trees' order flips every round.  Wall and CPU
(user + system of the child) are reported, as medians; with two trees, the
second's over the first's.
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from common import wall_and_cpu  # noqa: E402

LAYOUT = str(ROOT / "layouts" / "robosub.toml")


def run(cmd: list[str], env: dict, cwd) -> tuple[float, float]:
    """Wall and CPU seconds of one child process."""
    return wall_and_cpu(cmd, cwd, env)


def main() -> None:
    args = sys.argv[1:]
    rounds = int(args.pop(0)) if args and args[0].isdigit() else 5
    trees = [Path(t).resolve() for t in args] or [ROOT]
    env0 = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    verify = [sys.executable, "-m", "observa", "verify", LAYOUT]
    baseline = [sys.executable, "-c", "import numpy, sympy"]
    runs = {tree: {"cold": [], "warm": []} for tree in trees}
    base = []
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    for r in range(rounds):
        base.append(run(baseline, env0, ROOT))
        for tree in trees if r % 2 == 0 else trees[::-1]:
            with tempfile.TemporaryDirectory(prefix="numba-cold-") as cache:
                env = {**env0, "PYTHONPATH": str(tree), "NUMBA_CACHE_DIR": cache}
                runs[tree]["cold"].append(run(verify, env, tree))
                runs[tree]["warm"].append(run(verify, env, tree))
    print(f"load average after: {os.getloadavg()[0]:.2f}  ({rounds} rounds)")

    def med(pairs):
        return statistics.median(p[0] for p in pairs), statistics.median(p[1] for p in pairs)

    bw, bc = med(base)
    print(f"{'import numpy, sympy':34s} {bw:6.2f} s wall {bc:6.2f} s CPU")
    for tree in trees:
        (cw, cc), (ww, wc) = med(runs[tree]["cold"]), med(runs[tree]["warm"])
        print(f"{str(tree)[-34:]:34s} cold {cw:6.2f} s wall {cc:6.2f} s CPU (range {min(p[0] for p in runs[tree]['cold']):.2f}-"
              f"{max(p[0] for p in runs[tree]['cold']):.2f} s wall); warm {ww:5.2f} s wall {wc:5.2f} s CPU; "
              f"cold / warm {cw / ww:4.2f}, cold / baseline {cw / bw:5.2f}")  # fmt: skip
    if len(trees) == 2:
        (aw, ac), (zw, zc) = med(runs[trees[0]]["cold"]), med(runs[trees[1]]["cold"])
        print(f"second / first tree, cold: {zw / aw:.3f} wall, {zc / ac:.3f} CPU")


if __name__ == "__main__":
    main()
