"""Benchmarks of the core issue: start-up, the main job, a large layout.

Run from the repository root after installing:  python bench/bench_core.py

These machines are noisy, so every figure is a ratio against a baseline
measured in the same run, interleaved with the measured command (median of
N runs each).  Targets:

- ``observa rank layouts/robosub.toml`` (whole process) <= 1.3x
  ``python -c "import numpy, sympy"``;
- ``observa --help`` and ``observa --version`` <= 0.5x ``python -c "import sympy"``;
- build + rank of a 200-sensor layout (600 rows), in process, < 1 s;
- peak memory (max RSS) of the robosub run, against the imports alone.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import common  # bench/common.py: bench/ is on the path of a script run from it
from common import observa_cmd  # noqa: F401

ROOT = Path(__file__).resolve().parent.parent
# one BLAS thread, as observa sets for itself (the in-process figures import numpy first)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
N = 11
# Users' interpreters cache bytecode; this workplace sets PYTHONDONTWRITEBYTECODE,
# which would make an editable checkout recompile observa on every start.
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def timed(cmd: list[str]) -> float:
    return common.timed(cmd, ROOT, ENV)


def interleaved(a: list[str], b: list[str], n: int = N) -> tuple[float, float]:
    return common.interleaved(a, b, n, ROOT, ENV)


def peak_rss_mb(code: str) -> float:
    probe = f"import resource\n{code}\nprint(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT, check=True, env=ENV)
    return int(out.stdout.strip().splitlines()[-1]) / 1024


def large_layout(n: int, bias: bool):
    import numpy as np

    from observa.layout import layout_from_dict

    rng = np.random.default_rng(0)
    sensors = [
        {
            "type": "accelerometer",
            "name": f"acc{i}",
            "position": [round(float(v), 4) for v in rng.uniform(-1, 1, 3)],
            "rotation": [round(float(v), 2) for v in rng.uniform(-180, 180, 3)],
            "bias": bias,
        }
        for i in range(n)
    ]
    return layout_from_dict({"sensors": sensors}, "bench-200.toml")


def in_process_large(bias: bool) -> tuple[float, int, int]:
    from observa.analysis.rank import analyze_rank

    lay = large_layout(200, bias)
    times = []
    for _ in range(N):
        start = time.perf_counter()
        r = analyze_rank(lay)
        times.append(time.perf_counter() - start)
    return statistics.median(times), len(r.measurements), len(r.states)


def in_process_reference() -> tuple[float, float]:
    import numpy as np

    from observa.layout import load_layout
    from observa.analysis.rank import analyze_rank

    lay = load_layout(ROOT / "layouts" / "robosub.toml")
    analyze_rank(lay)  # one-time derivation of the templates
    t_rank, t_svd = [], []
    H = np.random.default_rng(0).normal(size=(600, 621))
    for _ in range(N):
        start = time.perf_counter()
        analyze_rank(lay)
        t_rank.append(time.perf_counter() - start)
        start = time.perf_counter()
        np.linalg.svd(H)
        t_svd.append(time.perf_counter() - start)
    return statistics.median(t_rank), statistics.median(t_svd)


def main() -> int:
    obs = observa_cmd()
    rows = []
    base, rank = interleaved([sys.executable, "-c", "import numpy, sympy"], obs + ["rank", "layouts/robosub.toml"])
    rows.append(("observa rank robosub / import numpy,sympy", rank, base, rank / base, 1.3))
    sym, helpt = interleaved([sys.executable, "-c", "import sympy"], obs + ["--help"])
    rows.append(("observa --help / import sympy", helpt, sym, helpt / sym, 0.5))
    sym2, vers = interleaved([sys.executable, "-c", "import sympy"], obs + ["--version"])
    rows.append(("observa --version / import sympy", vers, sym2, vers / sym2, 0.5))

    # In process: the first call pays the one-time derivation of the templates.
    # The baselines for the in-process figures: the robosub analysis and one
    # SVD of the large matrix, in this same process.
    robosub, svd = in_process_reference()
    large, m, n = in_process_large(bias=False)
    large_b, mb, nb = in_process_large(bias=True)

    mem_import = peak_rss_mb("import numpy, sympy")
    mem_rank = peak_rss_mb(
        "from observa.cli import main\ntry:\n    main(['rank', 'layouts/robosub.toml', '--quiet'])\n"
        "except SystemExit:\n    pass"
    )

    print(f"{'measure':45s} {'time s':>8s} {'base s':>8s} {'ratio':>7s} {'target':>7s}")
    for name, t, b, ratio, target in rows:
        flag = "ok" if ratio <= target else "MISS"
        print(f"{name:45s} {t:8.3f} {b:8.3f} {ratio:7.2f} {target:7.2f} {flag}")
    print(f"{'robosub analyze_rank, in process (warm)':45s} {robosub:8.4f}")
    print(f"{'200 accelerometers: analyze_rank, in process':45s} {large:8.3f}   ({m} rows x {n} states; "
          f"{large / robosub:.1f}x robosub, {large / svd:.1f}x one 600x621 SVD; target < 1 s)")
    print(f"{'200 biased accelerometers: analyze_rank':45s} {large_b:8.3f}   ({mb} rows x {nb} states; "
          f"{large_b / svd:.1f}x one 600x621 SVD)")
    print(f"{'peak RSS: observa rank robosub':45s} {mem_rank:8.1f} MB (import numpy, sympy alone: {mem_import:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
