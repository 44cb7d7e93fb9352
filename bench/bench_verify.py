"""Benchmarks of the filter and verify (ratios in one run).

Run from the repository root:  pip install filterpy && python bench/bench_verify.py

FilterPy steps the same model: observa's compiled ``step``, ``h`` and
``jacobian``, called from Python once per sample as its API asks.

FilterPy is installed for this benchmark only; it is not a dependency.
Targets:
- EKF steps per second on robosub: at least 2x FilterPy's
  ``ExtendedKalmanFilter`` stepping the same model on the same data;
- ``observa verify layouts/robosub.toml`` with defaults (60 s at 100 Hz): < 30 s;
- the ``dynamic`` view of robosub: < 5 s.
"""

from __future__ import annotations

import statistics
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from observa.filter.ekf import ekf_predict, ekf_update, process_noise, run_filter  # noqa: E402
from observa.layout import load_layout  # noqa: E402
from observa.model.physical import PhysicalModel  # noqa: E402
from observa.filter.simulate import Motion, record  # noqa: E402
from observa.filter.stochastic import prior_sigma  # noqa: E402
from observa.analysis.views import analyze as analyze_view  # noqa: E402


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


def numpy_steps(model, rec, x0, P0) -> float:
    """The same filter as a Python loop over the numpy reference functions."""
    x, P = x0, P0
    Rn, dt = np.diag(rec.noise**2), rec.times[1] - rec.times[0]
    Q = process_noise(model.states, dt)
    start = time.perf_counter()
    for k in range(len(rec.times)):
        if k:
            x, P = ekf_predict(x, P, dt, Q, model)
        x, P, _ = ekf_update(x, P, rec.readings[k], Rn, model)
    return len(rec.times) / (time.perf_counter() - start)


def verify_seconds(env=None) -> tuple[float, str]:
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "observa", "verify", "layouts/robosub.toml", "--quiet"],
                         cwd=ROOT, capture_output=True, text=True, env=env)  # fmt: skip
    return time.perf_counter() - start, f"exit {out.returncode}: {out.stdout.strip()}"


def main() -> int:
    lay = load_layout(ROOT / "layouts" / "robosub.toml")
    model = PhysicalModel.of(lay)
    rec = record(lay, Motion.named("excite", 0), 20.0, 100.0)
    sigma0 = prior_sigma(model)
    x0, P0 = rec.truth[0] + 0.5 * sigma0, np.diag(sigma0**2)
    run_filter(model, rec.times[:3], rec.readings[:3], rec.noise, rec.truth[:3], x0, P0)  # compiled or loaded
    ours, theirs, plain = [], [], []
    for _ in range(3):
        start = time.perf_counter()
        run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, x0, P0)
        ours.append(len(rec.times) / (time.perf_counter() - start))
        theirs.append(filterpy_steps(model, rec, x0, P0))
        plain.append(numpy_steps(model, rec, x0, P0))
    o, t, p = statistics.median(ours), statistics.median(theirs), statistics.median(plain)
    print(f"EKF steps/s on robosub: observa {o:,.0f}, FilterPy {t:,.0f}: {o / t:.2f}x (target >= 2x); "
          f"numpy reference loop {p:,.0f}: {o / p:.1f}x")

    start = time.perf_counter()
    analyze_view(lay, "dynamic")
    print(f"dynamic view of robosub (first call, includes deriving the model): "
          f"{time.perf_counter() - start:.2f} s (target < 5 s)")

    with tempfile.TemporaryDirectory() as cold:  # an empty numba cache: the first run of an installation
        first, _ = verify_seconds({**os.environ, "NUMBA_CACHE_DIR": cold})
        warm, said = verify_seconds({**os.environ, "NUMBA_CACHE_DIR": cold})
    print(f"observa verify layouts/robosub.toml (60 s at 100 Hz): {warm:.1f} s; first run of an installation "
          f"(compiling) {first:.1f} s (target < 30 s); {said}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
