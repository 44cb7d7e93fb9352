"""Benchmarks of the filter and verify (ratios in one run).

Run from the repository root:  pip install filterpy && python bench/bench_verify.py

FilterPy is installed for this benchmark only; it is not a dependency.
Targets:
- EKF steps per second on robosub: at least 2x FilterPy's
  ``ExtendedKalmanFilter`` stepping the same model on the same data;
- ``observa verify layouts/robosub.toml`` with defaults (60 s at 100 Hz): < 30 s;
- the ``dynamic`` view of robosub: < 5 s.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from observa.ekf import process_noise, run_filter  # noqa: E402
from observa.layout import load_layout  # noqa: E402
from observa.physical import PhysicalModel  # noqa: E402
from observa.simulate import Motion, record  # noqa: E402
from observa.verify import prior_sigma  # noqa: E402
from observa.views import analyze_view  # noqa: E402


def filterpy_steps(model, rec, x0, P0) -> float:
    from filterpy.kalman import ExtendedKalmanFilter

    class Stepped(ExtendedKalmanFilter):
        """The same motion model as observa's filter, stepped once per sample:
        ``F`` and the propagated state come from one call."""

        def predict_x(self, u=0):
            self.x = self.x_next.reshape(-1, 1)

    n, m = len(x0), len(rec.noise)
    ekf = Stepped(dim_x=n, dim_z=m)
    ekf.x = x0.reshape(-1, 1).copy()
    ekf.P = P0.copy()
    ekf.R = np.diag(rec.noise**2)
    ekf.dt = rec.times[1] - rec.times[0]
    ekf.Q = process_noise(model.states, ekf.dt)
    start = time.perf_counter()
    for k in range(len(rec.times)):
        if k:
            ekf.x_next, ekf.F = model.step(ekf.x.ravel(), ekf.dt)
            ekf.predict()
        ekf.update(rec.readings[k].reshape(-1, 1), lambda x: model.jacobian(x.ravel()),
                   lambda x: model.h(x.ravel()).reshape(-1, 1))  # fmt: skip
    return len(rec.times) / (time.perf_counter() - start)


def main() -> int:
    lay = load_layout(ROOT / "layouts" / "robosub.toml")
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", 0), 20.0, 100.0)
    sigma0 = prior_sigma(model)
    x0, P0 = rec.truth[0] + 0.5 * sigma0, np.diag(sigma0**2)
    ours, theirs = [], []
    for _ in range(3):
        start = time.perf_counter()
        run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, x0, P0)
        ours.append(len(rec.times) / (time.perf_counter() - start))
        theirs.append(filterpy_steps(model, rec, x0, P0))
    o, t = statistics.median(ours), statistics.median(theirs)
    print(f"EKF steps/s on robosub: observa {o:,.0f}, FilterPy {t:,.0f}: {o / t:.2f}x (target >= 2x)")

    start = time.perf_counter()
    analyze_view(lay, "dynamic")
    print(f"dynamic view of robosub (first call, includes deriving the model): "
          f"{time.perf_counter() - start:.2f} s (target < 5 s)")

    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "observa", "verify", "layouts/robosub.toml", "--quiet"],
                         cwd=ROOT, capture_output=True, text=True)  # fmt: skip
    print(f"observa verify layouts/robosub.toml (60 s at 100 Hz): {time.perf_counter() - start:.1f} s "
          f"(target < 30 s); exit {out.returncode}: {out.stdout.strip()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
