"""What the whole-process benchmarks share: the console command, a timed
run, interleaved medians, and the symbolic layout they time."""

from __future__ import annotations

import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

#: Four accelerometers with string positions and a biased gyroscope: the
#: symbolic layout the import benchmarks time (written to a temporary file).
SYMBOLIC = """\
name = "four symbolic accelerometers and a biased gyroscope"
[[sensors]]
type = "accelerometer"
position = ["x1", "y1", "z1"]
[[sensors]]
type = "accelerometer"
position = ["x2", "y2", "z2"]
[[sensors]]
type = "accelerometer"
position = ["x3", "y3", 0.1]
[[sensors]]
type = "accelerometer"
position = [0.2, "y4", "z4"]
[[sensors]]
type = "gyroscope"
bias = true
"""


def observa_cmd() -> list[str]:
    """The console script beside this interpreter (not a pyenv shim, which
    would add a bash start-up that the baseline does not pay)."""
    exe = Path(sys.executable).parent / "observa"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "observa"]


def wall_and_cpu(cmd: list, cwd, env, ok: tuple | None = (0,)) -> tuple[float, float]:
    """``(wall, CPU)`` seconds of one child process (user + system, from the
    children's resource usage); an exit code outside ``ok`` (None: any) stops
    the benchmark with the child's stderr."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=cwd, env=env)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if ok is not None and done.returncode not in ok:
        raise SystemExit(f"{' '.join(map(str, cmd))}: exit {done.returncode}\n{done.stderr}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def timed(cmd: list[str], cwd, env) -> float:
    """Wall seconds of one child process that must succeed."""
    return wall_and_cpu(cmd, cwd, env)[0]


def interleaved(a: list[str], b: list[str], n: int, cwd, env) -> tuple[float, float]:
    """Medians of ``a`` and ``b`` run alternately (after one warm-up each)."""
    timed(a, cwd, env), timed(b, cwd, env)
    ta, tb = [], []
    for _ in range(n):
        ta.append(timed(a, cwd, env))
        tb.append(timed(b, cwd, env))
    return statistics.median(ta), statistics.median(tb)
