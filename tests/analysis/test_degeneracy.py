"""The exact condition's time limit: it holds, it leaves nothing behind, and
it works from any thread (the search runs in a worker process)."""

from __future__ import annotations

import multiprocessing
import signal
import threading
import time
from pathlib import Path

import pytest

from observa.analysis.degeneracy import _within, exact_condition
from observa.layout import load_layout

LAYOUTS = Path(__file__).parents[2] / "layouts"
# A 12x12 symbolic minor: unbounded, the search takes minutes.
SLOW = LAYOUTS / "accelerometers4_full.toml"
# Generous for a loaded machine; the limit itself is met within ~30 ms.
MARGIN = 1.0


def timed_condition(path: Path, seconds: float):
    start = time.perf_counter()
    condition = exact_condition(load_layout(path), seconds=seconds)
    return condition, time.perf_counter() - start


def test_the_limit_holds_and_leaves_no_timer_handler_or_process():
    handler = signal.getsignal(signal.SIGALRM)
    condition, elapsed = timed_condition(SLOW, 0.3)
    assert condition.status == "gave up" and condition.note == "no exact condition within 0.3 s"
    assert 0.3 <= elapsed < 0.3 + MARGIN
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGALRM) is handler
    assert multiprocessing.active_children() == []


def test_the_limit_holds_from_a_thread_that_is_not_main():
    out = {}

    def run():
        out["slow"] = timed_condition(SLOW, 0.2)
        out["found"] = exact_condition(load_layout(LAYOUTS / "depth4_coplanar.toml"), seconds=30)

    worker = threading.Thread(target=run)
    worker.start()
    worker.join(60)
    condition, elapsed = out["slow"]
    assert condition.status == "gave up" and 0.2 <= elapsed < 0.2 + MARGIN
    assert out["found"].status == "found"
    assert out["found"].vanishing == ("det[p_i 1] of depth1, depth2, depth3, depth4: zero when they are coplanar",)


def swallow_everything():
    # what a signal-raised timeout cannot get past: a broad except in a loop
    while True:
        try:
            time.sleep(0.01)
        except BaseException:
            pass


def test_a_search_that_swallows_exceptions_is_still_stopped():
    start = time.perf_counter()
    assert _within(0.3, swallow_everything) is None
    assert time.perf_counter() - start < 0.3 + MARGIN
    assert multiprocessing.active_children() == []


def fail():
    raise ZeroDivisionError("in the worker")


def test_an_error_in_the_search_reaches_the_caller():
    with pytest.raises(ZeroDivisionError, match="in the worker"):
        _within(30, fail)


def test_no_time_is_no_search():
    assert exact_condition(load_layout(LAYOUTS / "depth4.toml"), seconds=0).status == "gave up"


def test_a_condition_found_is_not_searched_again_unless_the_model_differs(monkeypatch):
    """The centripetal model changes only an accelerometer's columns (the
    rate products w_x w_y... or their diagonal): depth sensors alone read
    the same matrix either way, so the second ask reuses the first search;
    an accelerometer layout's two models are two searches (which may
    disagree: accelerometers3_diagonal has no condition under the full
    model, 21 columns, and one under the diagonal, 18)."""
    import observa.analysis.degeneracy as degeneracy

    monkeypatch.setattr(degeneracy, "_FOUND", {})
    searched = []
    real = degeneracy._within
    monkeypatch.setattr(degeneracy, "_within", lambda *a: searched.append(a[2:]) or real(*a))
    depth = load_layout(LAYOUTS / "depth4_coplanar.toml")
    full, diagonal = exact_condition(depth, "full", seconds=30), exact_condition(depth, "diagonal", seconds=30)
    assert len(searched) == 1 and full.status == "found"
    assert (full.factors, full.vanishing) == (diagonal.factors, diagonal.vanishing)
    quadrotor = load_layout(LAYOUTS / "quadrotor.toml")  # accelerometers; its searches end in a fifth of a second
    for centripetal in ("full", "diagonal"):
        assert exact_condition(quadrotor, centripetal, seconds=30).status == "none"
    assert [c for _, c in searched[1:]] == ["full", "diagonal"]
