"""The tier test against today's dynamic view, and the witness.

Run from the repository root:  python bench/bench_tiers.py [repeats]

The baseline is the dynamic view as it was before the jets (a 30-sample,
0.1 s forward-Euler window; its module is read from git at
``BASELINE``), timed in the same run on the same layouts: ``observa rank
--view dynamic``'s analysis (verdicts, tiers, symmetries, the special
points), warm (numba compiled, each layout analysed once first).
"""

from __future__ import annotations

import subprocess
import sys
import time
import types
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import observa  # noqa: E402,F401  (one BLAS thread)
from observa.analysis.views import VIEWS  # noqa: E402
from observa.layout import load_layout  # noqa: E402

#: The last commit of main with the Euler-window dynamic view.
BASELINE = "040fef5"
VEHICLES = ("robosub", "auv", "quadrotor", "ground_robot")


def baseline_view():
    """The dynamic view of ``BASELINE``, loaded as a module of its own."""
    source = subprocess.run(["git", "-C", str(ROOT), "show", f"{BASELINE}:observa/analysis/views/physical.py"],
                            capture_output=True, text=True, check=True).stdout  # fmt: skip
    module = types.ModuleType("baseline_physical")
    sys.modules["baseline_physical"] = module  # dataclasses look their module up
    exec(compile(source, "baseline_physical.py", "exec"), module.__dict__)
    return module.DynamicView()


def best(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main(repeats: int = 5) -> None:
    old, new = baseline_view(), VIEWS["dynamic"]
    print(f"tier test (rank --view dynamic's analysis), best of {repeats}, warm")
    print(f"{'layout':<28}{'baseline s':>12}{'jets s':>10}{'ratio':>8}")
    for name in VEHICLES + ("depth4", "gyroscope_magnetometer", "accelerometers4_full"):
        lay = load_layout(ROOT / f"layouts/{name}.toml")
        for view in (old, new):
            view.analyze(lay, compare=False)
        t_old = best(lambda: old.analyze(lay, compare=False), repeats)
        t_new = best(lambda: new.analyze(lay, compare=False), repeats)
        print(f"{name:<28}{t_old:>12.3f}{t_new:>10.3f}{t_new / t_old:>8.2f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
