"""Whole-process cost of the numeric path, against importing numpy and sympy.

Run from the repository root after installing:

    OPENBLAS_NUM_THREADS=1 python bench/bench_import.py

Prints, in one run, the median of 5 whole-process timings (interleaved, one
warm-up each) of

- ``observa rank layouts/robosub.toml`` (a layout of numbers: no sympy
  import, the templates come from the generated ``observa/model/_templates.py``),
  target <= 0.6x ``python -c "import numpy, sympy"``;
- ``observa rank`` of a symbolic layout (string positions, written to a
  temporary file) and ``observa minimum depth``, target <= 1.3x;

then where the robosub run's import time goes (``-X importtime``, cumulative
microseconds of the top-level imports).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import common  # bench/common.py: bench/ is on the path of a script run from it
from common import observa_cmd  # noqa: F401

ROOT = Path(__file__).resolve().parent.parent
N = 5
# Users' interpreters cache bytecode; this workplace sets PYTHONDONTWRITEBYTECODE,
# which would make an editable checkout recompile observa on every start.
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
ENV.setdefault("OPENBLAS_NUM_THREADS", "1")
BASELINE = [sys.executable, "-c", "import numpy, sympy"]

SYMBOLIC = common.SYMBOLIC


def timed(cmd: list[str]) -> float:
    return common.timed(cmd, ROOT, ENV)


def interleaved(a: list[str], b: list[str], n: int = N) -> tuple[float, float]:
    return common.interleaved(a, b, n, ROOT, ENV)


#: Packages whose import cost is reported on its own (wherever imported).
HEAVY = ("numpy", "sympy", "click", "rich", "numba", "tomllib")


def import_breakdown(cmd: list[str]) -> dict[str, float]:
    """Import milliseconds of ``cmd``: each of :data:`HEAVY` (cumulative,
    wherever it is first imported), ``total`` (every top-level import) and
    ``rest`` (the total less those: observa itself, site, the stdlib)."""
    env = {**ENV, "PYTHONPROFILEIMPORTTIME": "1"}
    err = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, check=True).stderr
    rows = []  # (depth, name, cumulative us), children before their parent
    for line in err.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+(\d+) \| ( *)(\S+)", line)
        if m:
            rows.append((len(m.group(2)) // 2, m.group(3), int(m.group(1))))
    parts: dict = {}
    total = sum(us for depth, _, us in rows if depth == 0)
    for k, (depth, name, us) in enumerate(rows):
        package = name.split(".")[0]
        parent = next((n for d, n, _ in rows[k + 1:] if d < depth), "")
        if package in HEAVY and parent.split(".")[0] != package:  # the package's outermost imports
            parts[package] = parts.get(package, 0) + us / 1000
    parts = dict(sorted(parts.items(), key=lambda kv: -kv[1]))
    return {**parts, "rest": total / 1000 - sum(parts.values()), "total": total / 1000}


def main() -> int:
    obs = observa_cmd()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        symbolic = Path(tmp) / "symbolic.toml"
        symbolic.write_text(SYMBOLIC)
        for name, cmd, target in (
            ("observa rank robosub", obs + ["rank", "layouts/robosub.toml"], 0.6),
            ("observa rank symbolic layout", obs + ["rank", str(symbolic)], 1.3),
            ("observa minimum depth", obs + ["minimum", "depth"], 1.3),
        ):
            base, t = interleaved(BASELINE, cmd)
            rows.append((name, t, base, t / base, target))
    print(f"{'measure (median of 5, whole process)':40s} {'time s':>8s} {'numpy+sympy s':>14s} {'ratio':>7s} {'target':>7s}")
    for name, t, b, ratio, target in rows:
        flag = "ok" if ratio <= target else "MISS"
        print(f"{name:40s} {t:8.3f} {b:14.3f} {ratio:7.2f} {target:7.2f} {flag}")
    print("\nwhere `observa rank robosub` spends its import time (-X importtime, ms):")
    parts = import_breakdown([sys.executable, "-m", "observa", "rank", "layouts/robosub.toml"])
    print("  " + ", ".join(f"{k} {v:.0f}" for k, v in parts.items()) + f"; sympy imported: {'sympy' in parts}")
    base = import_breakdown(BASELINE)
    print("  `import numpy, sympy` for comparison: " + ", ".join(f"{k} {v:.0f}" for k, v in base.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
