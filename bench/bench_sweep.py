"""``observa sweep`` and ``verify --runs`` on one worker against two, in the same run.

1. 512 designs of robosub (8 magnetometer × 8 gyroscope × 8 depth grades,
   ``analysis = "rank"``, local view): the bare analysis of the 512 layouts
   in this process (the baseline), the sweep in this process (per-design
   overhead over the baseline, target <= 5 ms), and on a LocalCluster of one
   and of two worker processes, each started before the clock (the sweep's
   own time), and whole (start and stop included).  Target: two >= 1.6x one.
2. 10^4 designs in one call (``--designs``), in a child process: its peak
   memory against a sweep of 10^3 (flat: the rows stream to the journal).
3. ``verify --runs 40`` on robosub, 20 s each, on one worker and on two.

    python bench/bench_sweep.py [--skip-memory] [--skip-runs] [--runs 40]

Print the machine's load with the figures: the machine is shared.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).parents[1]
sys.path.insert(0, str(ROOT))

GRADES = """\
base = "{base}"
targets = ["yaw", "roll", "p_z"]
analysis = "rank"
view = "local"

[[vary]]
sensor = "mag"
key = "noise"
values = {mag}
cost = {cost}

[[vary]]
sensor = "gyro"
key = "noise"
values = {gyro}
cost = {cost}

[[vary]]
type = "depth"
key = "noise"
values = {depth}
cost = {cost}
"""


def spec_text(n: int) -> str:
    """``n`` grades of each of the three parts: ``n**3`` designs."""
    def grades(low, high):
        return "[" + ", ".join(f"{low * (high / low) ** (k / max(1, n - 1)):.4g}" for k in range(n)) + "]"

    cost = "[" + ", ".join(str(100 * (n - k)) for k in range(n)) + "]"
    return GRADES.format(base=ROOT / "layouts" / "robosub.toml", mag=grades(1e-7, 1e-6), gyro=grades(1e-4, 1e-2),
                         depth=grades(1e-3, 5e-2), cost=cost)  # fmt: skip


def load() -> str:
    return "load %.2f %.2f %.2f" % os.getloadavg()


def bench_designs(folder: Path) -> None:
    from observa.analysis.sweep import open_store, read_spec, run_sweep
    from observa.analysis.sweep.designs import design_layout
    from observa.analysis.views import VIEWS, physical
    from observa.cluster import Where, runner
    from observa.model import kernels

    path = folder / "grades.toml"
    path.write_text(spec_text(8))
    spec = read_spec(str(path))
    assert spec.designs == 512
    layouts = [design_layout(spec, d) for d in range(spec.designs)]
    VIEWS["local"].analyze(layouts[0], sigma=True, condition_seconds=0, compare=False)  # warm
    print(f"512 designs ({load()})")
    physical.forget()
    start = time.perf_counter()
    for lay in layouts:
        VIEWS["local"].analyze(lay, sigma=True, condition_seconds=0, compare=False)
    bare = time.perf_counter() - start
    print(f"  bare analysis in this process: {bare:.2f} s ({1e3 * bare / 512:.2f} ms a design)")

    def sweep(where, name):
        out = folder / f"{name}.csv"
        out.unlink(missing_ok=True)
        physical.forget()  # the bare loop's reports kept would make this process's sweep look cheaper
        t = time.perf_counter()
        run_sweep(spec, open_store(str(out), spec, resume=False), where)
        return time.perf_counter() - t

    serial = sweep(Where(workers=0), "serial")
    print(f"  sweep in this process: {serial:.2f} s, overhead {1e3 * (serial - bare) / 512:.2f} ms a design "
          f"(target <= 5)")  # fmt: skip
    times = {}
    for workers in (1, 2):
        t = time.perf_counter()
        with runner(Where(workers=workers), (kernels.ready,)) as run:
            started = time.perf_counter() - t
            times[workers] = sweep(run, f"w{workers}")
        whole = time.perf_counter() - t
        print(f"  {workers} worker(s): sweep {times[workers]:.2f} s; start {started:.2f} s; whole {whole:.2f} s")
    print(f"  two workers / one: {times[1] / times[2]:.2f}x (target >= 1.6), {load()}")
    same = (folder / "serial.csv").read_bytes() == (folder / "w1.csv").read_bytes() == (folder / "w2.csv").read_bytes()
    print(f"  results byte for byte the same in process, on one and on two workers: {same}")


CHILD = textwrap.dedent("""\
    import resource, sys, time
    sys.path.insert(0, {root!r})
    from observa.analysis.sweep import open_store, read_spec, run_sweep
    from observa.cluster import Where
    spec = read_spec({spec!r})
    t = time.perf_counter()
    run_sweep(spec, open_store({out!r}, spec, resume=False), Where(workers=0))
    print(spec.designs, time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
""")


def bench_memory(folder: Path, big: int) -> None:
    print(f"memory, one call in this process ({load()})")
    for n in (10, round(big ** (1 / 3))):
        path = folder / f"m{n}.toml"
        path.write_text(spec_text(n))
        code = CHILD.format(root=str(ROOT), spec=str(path), out=str(folder / f"m{n}.csv"))
        got = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
        designs, seconds, rss = int(got[0]), float(got[1]), int(got[2])
        print(f"  {designs:,} designs: {seconds:.1f} s, peak {rss / 1024:.0f} MB")


def bench_runs(runs: int) -> None:
    from observa.cluster import Where
    from observa.filter.runs import monte_carlo
    from observa.layout import load_layout

    lay = load_layout(ROOT / "layouts" / "robosub.toml")
    print(f"verify --runs {runs} on robosub, 20 s each ({load()})")
    times = {}
    for workers in (1, 2):
        t = time.perf_counter()
        report = monte_carlo(lay, "excite", 20.0, 100.0, 0, runs, Where(workers=workers))
        times[workers] = time.perf_counter() - t
        print(f"  {workers} worker(s): {times[workers]:.1f} s whole ({report.where}); overconfident: "
              f"{' '.join(report.overconfident) or 'none'}")  # fmt: skip
    print(f"  two workers / one: {times[1] / times[2]:.2f}x (target >= 1.6), {load()}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-memory", action="store_true")
    parser.add_argument("--skip-runs", action="store_true")
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--designs", type=int, default=10_648, help="the big sweep of the memory test (a cube)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bench_designs(Path(tmp))
        if not args.skip_memory:
            bench_memory(Path(tmp), args.designs)
    if not args.skip_runs:
        bench_runs(args.runs)


if __name__ == "__main__":
    main()
