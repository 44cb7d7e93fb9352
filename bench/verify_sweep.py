"""verify on every bundled layout over several motions and seeds, with margins.

Run from the repository root:  python bench/verify_sweep.py [motion:seed ... | random:seed:count ...]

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
sys.path.insert(0, str(ROOT / "tests"))  # random_layouts.py

from observa.layout import load_layout  # noqa: E402
from observa.filter.verify import SHRINK, WIDEN, verify  # noqa: E402

DEFAULT = ("excite:0", "excite:1", "tumble:3", "cruise:0")


def random_layouts(seed: int, count: int, most: int = 5):
    """``count`` seeded random layouts of 1 to ``most`` sensors drawn from
    every kind (each kind's own example tables, ``SensorKind.example``;
    no kind is named here, so a new kind with an example joins): moved to a
    random point and mounting, a random subset of their axes, a random bias
    where the kind takes one, a random subset of a camera's landmarks; each
    under a random motion and seed.  Layouts nobody designed, to see where
    the judgement, the bound and the view part."""
    from observa.layout import layout_from_dict
    from random_layouts import random_table  # tests/random_layouts.py: the suite's draws of every kind

    rng = np.random.default_rng(seed)
    for trial in range(count):
        sensors = [random_table(rng, i, digits=None, mount=True, axes_chance=0.3)
                   for i in range(int(rng.integers(1, most + 1)))]  # fmt: skip
        name = f"random {seed}:{trial} " + "+".join(t["type"][:4] + ("/b" if t.get("bias") else "") for t in sensors)
        yield layout_from_dict({"name": name, "sensors": sensors}, name), str(rng.choice(MOTIONS)), int(rng.integers(100))


MOTIONS = ("excite", "tumble", "cruise", "flip")


def ratios(c) -> tuple[float, float]:
    j = c.judged  # the state's own sigmas, or those along the hidden direction judged
    return j.sigma / min(j.prior, j.uninformed), j.sigma_wide / j.sigma


def closeness(c) -> float:
    """1 on the line; below 1 inside (converged), above 1 outside."""
    learnt, prior = ratios(c)
    return max(learnt / SHRINK, prior / np.sqrt(WIDEN))


def why(r) -> str:
    """What the standard EKF did on a run with a disagreement: ran away,
    lost lock (from the drawn start, and again from the nearer one)."""
    said = [f"{name}: {reason}" for name, reason in r.reasons.items() if name == "standard EKF"]
    if r.lost_lock_again:
        said.append(f"lost lock again in {' '.join(r.lost_lock_again)}")
    elif r.restarted:
        said.append(f"restarted ({' '.join(r.lost_lock)})")
    return f"  [{'; '.join(said)}]" if said else ""


def runs(configs):
    """``(label, layout, motion, seed)``: ``motion:seed`` over the bundled
    layouts, or ``random:seed:count``."""
    for config in configs:
        if config.startswith("random:"):
            _, seed, count = config.split(":")
            for lay, motion, run_seed in random_layouts(int(seed), int(count)):
                yield f"{motion}:{run_seed}", lay, motion, run_seed
            continue
        motion, seed = config.split(":")
        for path in sorted((ROOT / "layouts").glob("*.toml")):
            zero_rate = "zero_rate" in path.stem
            if zero_rate and motion != "excite":
                continue
            yield config, load_layout(path), "still" if zero_rate else motion, int(seed)


def main(configs) -> int:
    failures = total = 0
    for config, lay, motion, seed in runs(configs):
        r = verify(lay, motion=motion, seed=seed)
        obs = [c for c in r.checks if c.predicted == "observable"]
        other = [c for c in r.checks if c.predicted != "observable"]
        worst = max(obs, key=closeness, default=None)
        nearest = min(other, key=closeness, default=None)
        show = lambda c: f"{c.state} {closeness(c):.2f}" if c else "-"  # noqa: E731
        wrong = [c.state for c in r.checks if not c.agrees]
        failures += bool(wrong)
        total += 1
        print(f"{config:10s} {r.layout[:34]:34s} {'agree' if not wrong else 'DISAGREE'}  "
              f"observable, nearest the line: {show(worst):16s} others, nearest: {show(nearest):16s} "
              f"{' '.join(wrong)}{why(r) if wrong else ''}", flush=True)  # fmt: skip
    print(f"{failures} of {total} run(s) with a disagreement")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or DEFAULT))
