"""``observa sigma`` with each sensor at its own rate (issue 17), whole
process, against the same command on the layout as bundled (every sensor
at the [model] rate) and against ``python -c "import numpy"``, interleaved
in one run.

Run from the repository root:  python bench/bench_rates.py [ROUNDS]

Targets: robosub, 60 s, with per-sensor rates (its IMU at 100 Hz, the
magnetometer at 50 Hz, the depth sensors at 20 Hz): <= 1.2 s; the AUV with
a GNSS at 1 Hz while surfaced (0-60 s and 540-600 s), 600 s: <= 3 s.  Wall
and CPU (user + system of the child), medians; numba's cache warmed first.
"""

from __future__ import annotations

import os
import re
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from common import observa_cmd, wall_and_cpu  # noqa: E402


def with_rates(text: str) -> str:
    """robosub with its magnetometer at 50 Hz and its depth sensors at 20 Hz."""
    text = re.sub(r'(type = "magnetometer"\n)', r'\1rate = 50\n', text)
    return re.sub(r'(type = "depth"\n)', r'\1rate = 20\n', text)


GNSS = """
[[sensors]]
type = "gnss"
name = "gnss"
position = [0.0, 0.0, -0.3]
rate = 1
available = [[0, 60], [540, 600]]
"""


def run(cmd, env) -> tuple[float, float]:
    return wall_and_cpu(cmd, ROOT, env)


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    # users' interpreters cache bytecode; this workplace sets PYTHONDONTWRITEBYTECODE
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env.update(OPENBLAS_NUM_THREADS="1", PYTHONPATH=str(ROOT))
    observa = observa_cmd()
    with tempfile.TemporaryDirectory() as tmp:
        rates = Path(tmp) / "robosub_rates.toml"
        rates.write_text(with_rates((ROOT / "layouts" / "robosub.toml").read_text()))
        auv = Path(tmp) / "auv_gnss.toml"
        auv.write_text((ROOT / "layouts" / "auv.toml").read_text() + GNSS)
        cases = {
            "import numpy": [sys.executable, "-c", "import numpy"],
            "sigma robosub 60 s, as bundled": [*observa, "sigma", "layouts/robosub.toml"],
            "sigma robosub 60 s, per-sensor rates": [*observa, "sigma", str(rates)],
            "sigma AUV 600 s, as bundled": [*observa, "sigma", "layouts/auv.toml", "--duration", "600"],
            "sigma AUV + GNSS 1 Hz surfaced, 600 s": [*observa, "sigma", str(auv), "--duration", "600"],
        }
        for cmd in cases.values():  # warm numba's cache and the file system
            run(cmd, env)
        print(f"load average before: {os.getloadavg()[0]:.2f}")
        times = {name: [] for name in cases}
        for r in range(rounds):
            for name in cases if r % 2 == 0 else list(cases)[::-1]:
                times[name].append(run(cases[name], env))
        print(f"load average after: {os.getloadavg()[0]:.2f}  ({rounds} rounds)")
    base = statistics.median(t[0] for t in times["import numpy"])
    for name, ts in times.items():
        wall, cpu = statistics.median(t[0] for t in ts), statistics.median(t[1] for t in ts)
        print(f"{name:40s} {wall:6.2f} s wall {cpu:6.2f} s CPU  ({wall / base:5.1f}x import numpy)")
    pairs = (("sigma robosub 60 s, per-sensor rates", "sigma robosub 60 s, as bundled"),
             ("sigma AUV + GNSS 1 Hz surfaced, 600 s", "sigma AUV 600 s, as bundled"))  # fmt: skip
    for a, b in pairs:
        ratio = statistics.median(x[0] / y[0] for x, y in zip(times[a], times[b]))
        print(f"{a} / as bundled, paired: {ratio:.2f}")


if __name__ == "__main__":
    main()
