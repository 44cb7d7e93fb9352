"""verify on every bundled layout over several motions and seeds, with margins.

Run from the repository root:  python bench/verify_sweep.py [motion:seed ...]

Not a timing: it shows how far each judgement sits from its line.  For a
state the dynamic view calls observable, the "learnt" ratio (final sigma over
min(prior, uninformed sigma); the line is 0.3) and the "prior" ratio (sigma
with a 10x wider prior over sigma; the line is sqrt(10)) should both sit
well inside; for every other state, judged along the hidden direction the
view names through it, at least one should sit well outside.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from observa.layout import load_layout  # noqa: E402
from observa.verify import SHRINK, WIDEN, verify  # noqa: E402

DEFAULT = ("excite:0", "excite:1", "tumble:3", "cruise:0")


def ratios(c) -> tuple[float, float]:
    j = c.judged  # the state's own sigmas, or those along the hidden direction judged
    return j.sigma / min(j.prior, j.uninformed), j.sigma_wide / j.sigma


def closeness(c) -> float:
    """1 on the line; below 1 inside (converged), above 1 outside."""
    learnt, prior = ratios(c)
    return max(learnt / SHRINK, prior / np.sqrt(WIDEN))


def main(configs) -> int:
    failures = 0
    for config in configs:
        motion, seed = config.split(":")
        for path in sorted((ROOT / "layouts").glob("*.toml")):
            zero_rate = "zero_rate" in path.stem
            if zero_rate and motion != "excite":
                continue
            r = verify(load_layout(path), motion="still" if zero_rate else motion, seed=int(seed))
            obs = [c for c in r.checks if c.predicted == "observable"]
            other = [c for c in r.checks if c.predicted != "observable"]
            worst = max(obs, key=closeness, default=None)
            nearest = min(other, key=closeness, default=None)
            show = lambda c: f"{c.state} {closeness(c):.2f}" if c else "-"  # noqa: E731
            wrong = [c.state for c in r.checks if not c.agrees]
            failures += bool(wrong)
            print(f"{config:10s} {path.stem:28s} {'agree' if not wrong else 'DISAGREE'}  "
                  f"observable, nearest the line: {show(worst):16s} others, nearest: {show(nearest):16s} "
                  f"{' '.join(wrong)}", flush=True)  # fmt: skip
    print(f"{failures} disagreement(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or DEFAULT))
