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
    from observa.sensors import REGISTRY

    tables = [dict(t) for name, kind in REGISTRY.items() if not kind.needs_rest and kind.example
              for t in kind.example["sensors"] if t["type"] == name]  # fmt: skip
    rng = np.random.default_rng(seed)
    for trial in range(count):
        sensors = []
        for i in range(int(rng.integers(1, most + 1))):
            table = dict(tables[int(rng.integers(len(tables)))])
            kind = REGISTRY[table["type"]]
            table["name"] = f"s{i}"
            if "position" in table:
                table["position"] = [float(v) for v in rng.uniform(-0.5, 0.5, 3)]
            if "rotation" in [k.name for k in kind.keys] and "link" not in table and rng.random() < 0.4:
                table["rotation"] = [float(v) for v in rng.uniform(-90, 90, 3)]
            if kind.selectable_axes and "beams" not in table and rng.random() < 0.3:
                keep = rng.choice(len(kind.rows), int(rng.integers(1, len(kind.rows) + 1)), replace=False)
                table["axes"] = [kind.rows[k] for k in sorted(keep)]
            if any(k.name == "bias" for k in kind.keys):
                table["bias"] = bool(rng.random() < 0.4)
                if not table["bias"]:  # what describes a bias goes with it
                    table = {k: v for k, v in table.items() if not k.startswith("bias_")}
            if "landmarks" in table:
                keep = rng.choice(len(table["landmarks"]), int(rng.integers(1, len(table["landmarks"]) + 1)),
                                  replace=False)  # fmt: skip
                table["landmarks"] = [table["landmarks"][k] for k in sorted(keep)]
            sensors.append(table)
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
              f"{' '.join(wrong)}", flush=True)  # fmt: skip
    print(f"{failures} of {total} run(s) with a disagreement")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or DEFAULT))
