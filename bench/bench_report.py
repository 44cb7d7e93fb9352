"""``observa report`` of robosub with a 60 s verify, whole process (target
<= 10 s), and the page's size (target <= 5 MB, 5,000,000 bytes), against
``observa verify`` of the same 60 s in the same run: the page costs the
filter run it shows plus the rest.

Both commands run interleaved (after one warm-up each, which also fills
numba's cache); the medians of wall time and of the child's CPU time
(user + system) are printed, with the machine's load average, since the
machine is shared.  The page is measured by part: Plotly's JavaScript, the
figures' data, the rest of the markup.

    python bench/bench_report.py [--runs 3] [--layout layouts/robosub.toml]
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from common import observa_cmd, wall_and_cpu  # noqa: E402

ROOT = Path(__file__).parents[1]
LIMIT_SECONDS, LIMIT_BYTES = 10.0, 5_000_000


def run(cmd: list, env: dict) -> tuple[float, float]:
    """(wall seconds, CPU seconds of the child)."""
    return wall_and_cpu(cmd, ROOT, env, ok=None)


def parts(page: str) -> dict:
    """Bytes of the page by part."""
    scripts = re.findall(r"<script>(.*?)</script>", page, flags=re.S)
    plotly = max(scripts, key=len)
    figures = sum(len(s.encode()) for s in scripts if s is not plotly)
    total = len(page.encode())
    return {"plotly.js": len(plotly.encode()), "figures": figures, "markup": total - len(plotly.encode()) - figures,
            "total": total}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--layout", default="layouts/robosub.toml")
    args = parser.parse_args()
    cmd = observa_cmd()
    env = dict(os.environ, NO_COLOR="1")
    with tempfile.TemporaryDirectory() as tmp:
        page = Path(tmp) / "review.html"
        report = cmd + ["report", args.layout, "-o", str(page), "--duration", "60"]
        verify = cmd + ["verify", args.layout, "--duration", "60", "--json"]
        run(report, env), run(verify, env)  # warm-up: numba's cache, the page written once
        times = {"report": [], "verify": []}
        for _ in range(args.runs):
            times["report"].append(run(report, env))
            times["verify"].append(run(verify, env))
        size = parts(page.read_text(encoding="utf-8"))
    med = {k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v)) for k, v in times.items()}
    print(f"{args.layout}, 60 s at the layout's rate; {args.runs} interleaved runs after a warm-up; "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")  # fmt: skip
    for name, (wall, cpu) in med.items():
        print(f"  observa {name:6s}  wall {wall:6.2f} s   CPU {cpu:6.2f} s")
    r, v = med["report"], med["verify"]
    print(f"  report / verify: wall {r[0] / v[0]:.2f}x, CPU {r[1] / v[1]:.2f}x; report wall {r[0]:.2f} s "
          f"({'within' if r[0] <= LIMIT_SECONDS else 'OVER'} {LIMIT_SECONDS:g} s)")  # fmt: skip
    print("  page: " + ", ".join(f"{k} {v:,} B" for k, v in size.items())
          + f" ({'within' if size['total'] <= LIMIT_BYTES else 'OVER'} {LIMIT_BYTES:,} B)")


if __name__ == "__main__":
    main()
