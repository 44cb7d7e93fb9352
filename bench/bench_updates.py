"""The filter's cost per step against the number of readings (10, 100,
1,000), verify on 100 accelerometers (60 s at 100 Hz, target < 10 s) and
``observa sigma`` on robosub (60 s at 100 Hz, target < 3 s warm).

Run from the repository root:  python bench/bench_updates.py

The readings enter one at a time (observa.filter.loop._sequential_into),
so a step should cost in proportion to their number at a fixed state
count; the baseline in the same run is the batch Joseph update
(observa.filter.loop.joseph_update: one m x m Cholesky per step), timed
on the same matrices.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from observa.filter.ekf import run_filter  # noqa: E402
from observa.filter.simulate import Motion, record  # noqa: E402
from observa.filter.stochastic import prior_sigma  # noqa: E402
from observa.filter.verify import verify  # noqa: E402
from observa.layout import layout_from_dict  # noqa: E402
from observa.filter import loop  # noqa: E402
from observa.model.physical import PhysicalModel  # noqa: E402


def accelerometers(readings: int):
    rng = np.random.default_rng(0)
    sensors = [{"type": "accelerometer", "name": f"a{i}", "position": list(rng.uniform(-0.5, 0.5, 3)),
                "axes": ["x", "y", "z"][: min(3, readings - 3 * i)]} for i in range((readings + 2) // 3)]  # fmt: skip
    return layout_from_dict({"sensors": sensors})


def per_step(readings: int, samples: int = 400) -> tuple[float, float]:
    """(sequential filter step, batch Joseph update alone), microseconds."""
    lay = accelerometers(readings)
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", 1), (samples - 1) / 100.0, 100.0, seed=1)
    sigma0 = prior_sigma(model)
    P0 = np.diag(sigma0**2)
    run_filter(model, rec.times[:5], rec.readings[:5], rec.noise, rec.truth[:5], rec.truth[0], P0)  # compile
    times = []
    for _ in range(3):
        t = time.perf_counter()
        run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, rec.truth[0], P0)
        times.append((time.perf_counter() - t) / samples * 1e6)
    x = np.ascontiguousarray(rec.truth[10])
    hx, H = model.h_and_jacobian(x)
    y, r = np.ascontiguousarray(rec.readings[10] - hx), np.ascontiguousarray(rec.noise**2)
    loop.joseph_update(x, P0, y, r, H)
    batch = []
    for _ in range(3):
        t = time.perf_counter()
        for _ in range(20):
            loop.joseph_update(x, P0, y, r, H)
        batch.append((time.perf_counter() - t) / 20 * 1e6)
    return statistics.median(times), statistics.median(batch)


def main() -> None:
    print(f"load: {os.getloadavg()[0]:.1f}")
    print("readings  filter step (us)  batch Joseph update alone (us)  ratio batch/step")
    base = None
    for m in (10, 100, 1000):
        step, batch = per_step(m)
        base = base or step
        print(f"{m:8d}  {step:16.1f}  {batch:30.1f}  {batch / step:8.1f}   (step x{step / base:.1f} of 10 readings)")
    lay = layout_from_dict({"sensors": [{"type": "accelerometer", "position": list(p)}
                                        for p in np.random.default_rng(0).uniform(-0.5, 0.5, (100, 3))]})  # fmt: skip
    verify(lay, "excite", 1.0, 100.0, 0)  # compile and warm
    t = time.perf_counter()
    report = verify(lay, "excite", 60.0, 100.0, 0)
    print(f"verify, 100 accelerometers, 60 s at 100 Hz: {time.perf_counter() - t:.1f} s (target < 10 s), "
          f"{'all agree' if report.passed else 'DISAGREES'}")
    import subprocess

    from observa.filter.bound import bound_over_time
    from observa.layout import load_layout

    robosub = load_layout(ROOT / "layouts" / "robosub.toml")
    bound_over_time(robosub, duration=1.0)  # warm
    t = time.perf_counter()
    bound_over_time(robosub, duration=60.0, rate=100.0)
    warm = time.perf_counter() - t
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "observa", "sigma", "layouts/robosub.toml"], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)  # fmt: skip
    print(f"observa sigma robosub, 60 s at 100 Hz: {warm:.2f} s in process, {time.perf_counter() - t:.2f} s "
          "whole process (target < 3 s warm)")


if __name__ == "__main__":
    main()
