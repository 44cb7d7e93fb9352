"""Benchmarks of deps, generic rank and minimum (ratios against baselines run
in this same script).

Run from the repository root:  python bench/bench_why.py [--sympy-cap SECONDS]

Targets:
- generic rank of three symbolic accelerometers (9 x 21): < 0.2 s in
  process, and its ratio against sympy's ``Matrix.rank()`` on the same
  symbolic matrix, capped at 60 s (a lower bound when sympy does not finish);
- generic rank of a 64-sensor symbolic layout: < 2 s in process;
- ``deps`` on robosub: every single and pair removal at least 20x faster
  than the naive loop of full rank computations, with the same answers.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from observa.model.emission import build_emission  # noqa: E402
from observa.layout import layout_from_dict, load_layout  # noqa: E402
from observa.analysis.linalg import removal_drops, removal_drops_naive, structure  # noqa: E402
from observa.analysis.rank import generic_rank  # noqa: E402

N = 7


def median_time(fn, n: int = N) -> float:
    times = []
    for _ in range(n):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def symbolic_sensors(n: int, kinds=("accelerometer",), bias_every: int = 0):
    """``n`` sensors cycling through ``kinds``, positions symbolic, mounting
    rotations varied, a bias on every ``bias_every``-th biasable one."""
    sensors = []
    for i in range(n):
        kind = kinds[i % len(kinds)]
        table = {"type": kind, "name": f"s{i}"}
        if kind in ("accelerometer", "depth"):
            table["position"] = "generic"
        if kind in ("accelerometer", "gyroscope"):
            table["rotation"] = [17.0 * i % 360, 5.0 * i % 90, 31.0 * i % 360]
            table["bias"] = bool(bias_every) and i % bias_every == 0
        sensors.append(table)
    return layout_from_dict({"sensors": sensors}, f"bench-{n}.toml")


def sympy_rank_seconds(cap: float) -> tuple[float, bool]:
    """sympy's Matrix.rank() of the symbolic 3-accelerometer matrix, in a child
    process killed at ``cap`` seconds."""
    code = textwrap.dedent(
        f"""
        import sys, time
        sys.path.insert(0, {str(ROOT)!r})
        from observa.model.emission import build_emission
        from observa.layout import layout_from_dict
        sensors = [{{"type": "accelerometer", "name": f"a{{i}}", "position": "generic"}} for i in range(3)]
        M = build_emission(layout_from_dict({{"sensors": sensors}})).symbolic()
        start = time.perf_counter()
        r = M.rank()
        print(time.perf_counter() - start, r)
        """
    )
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=cap)
        return float(out.stdout.split()[0]), True
    except subprocess.TimeoutExpired:
        return cap, False


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--sympy-cap", type=float, default=60.0)
    args = parser.parse_args()

    three = symbolic_sensors(3)
    build_emission(three)  # derive the templates once
    t_three = median_time(lambda: generic_rank(build_emission(three)))
    r_three = generic_rank(build_emission(three)).rank
    t_sympy, finished = sympy_rank_seconds(args.sympy_cap)

    many = symbolic_sensors(64, ("accelerometer", "accelerometer", "gyroscope", "depth"), bias_every=3)
    t_many = median_time(lambda: generic_rank(build_emission(many)), n=3)
    m_many = build_emission(many)
    r_many = generic_rank(m_many).rank

    H = build_emission(load_layout(ROOT / "layouts" / "robosub.toml")).numeric()
    fast = removal_drops(structure(H))
    slow = removal_drops_naive(H)
    same = fast[0].tolist() == slow[0].tolist() and fast[1] == slow[1]
    t_fast = median_time(lambda: removal_drops(structure(H)))
    t_slow = median_time(lambda: removal_drops_naive(H), n=3)

    bound = "" if finished else " (sympy did not finish: a lower bound)"
    print(f"generic rank, 3 symbolic accelerometers (9x21): {t_three * 1e3:.1f} ms, rank {r_three} (target < 200 ms)")
    print(f"  sympy Matrix.rank() on the same matrix: {t_sympy:.1f} s; ratio {t_sympy / t_three:,.0f}x{bound}")
    print(f"generic rank, 64 symbolic sensors ({m_many.shape[0]}x{m_many.shape[1]}): "
          f"{t_many:.3f} s, rank {r_many} (target < 2 s)")
    print(f"deps robosub: one factorization {t_fast * 1e3:.2f} ms vs naive loop {t_slow * 1e3:.1f} ms: "
          f"{t_slow / t_fast:.0f}x faster (target >= 20x); same answers: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
