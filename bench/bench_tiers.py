"""The tier test against today's dynamic view, and the witness.

Run from the repository root:  python bench/bench_tiers.py [repeats]

Witness: ``observa witness LAYOUT --state S``'s analysis for every never
state of every bundled layout (wall and CPU seconds, warm, the slowest
state of each layout), and the whole command as a process for the
slowest of all (import and compiled caches included).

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
    from observa.analysis.views import physical

    times = []
    for _ in range(repeats):
        physical.forget()  # each repeat as a new process makes it: no report kept from the last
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


def witnesses() -> None:
    from observa.analysis.views import analyze
    from observa.analysis.witness import witness

    print("witness, every never state of every bundled layout (warm), the slowest state of each")
    print(f"{'layout':<34}{'states':>7}{'slowest':>10}{'wall s':>9}{'CPU s':>8}{'agree σ':>10}")
    worst = (0.0, None, None)
    paths = sorted((ROOT / "layouts").glob("*.toml")) + [ROOT / "layouts/urdf/imu_dvl.toml"]
    paths += sorted((ROOT / "examples/ci").glob("*.toml"))
    for path in paths:
        lay = load_layout(path)
        never = analyze(lay, "dynamic", compare=False).never
        slow = (0.0, 0.0, "-", 0.0)
        for state in never:
            wall, cpu = time.perf_counter(), time.process_time()
            w = witness(lay, state)
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            if wall > slow[0]:
                slow = (wall, cpu, state, w.max_reading_difference)
        print(f"{path.stem:<34}{len(never):>7}{slow[2]:>10}{slow[0]:>9.2f}{slow[1]:>8.2f}"
              f"{slow[3]:>10.1e}")  # fmt: skip
        if slow[0] > worst[0]:
            worst = (slow[0], path, slow[2])
    if worst[1] is not None:
        import resource

        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "observa", "witness", str(worst[1]), "--state", worst[2]],
                              capture_output=True, text=True, cwd=ROOT)  # fmt: skip
        wall = time.perf_counter() - wall
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        load = open("/proc/loadavg").read().split()[0] if Path("/proc/loadavg").exists() else "?"
        print(f"whole process, observa witness {worst[1].relative_to(ROOT)} --state {worst[2]}: "
              f"{wall:.2f} s wall, {cpu:.2f} s CPU, exit {done.returncode} (load {load})")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
    witnesses()
