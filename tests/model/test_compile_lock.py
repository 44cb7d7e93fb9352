"""Compiling the kernels is one process at a time per numba cache: parallel
test workers, or two commands started at once after an install, would
otherwise compile twice and can save two signatures of one function under
the same data file (numba numbers a new entry without a lock)."""

from __future__ import annotations

import threading

import pytest

from observa.model import compiling, kernels


def test_a_second_holder_of_the_compile_lock_waits_for_the_first():
    pytest.importorskip("fcntl")
    if not hasattr(kernels.h_and_jacobian, "_cache"):
        pytest.skip("NUMBA_DISABLE_JIT: nothing compiles, nothing is locked")
    entered = threading.Event()

    def second():
        with compiling.compile_lock(kernels.h_and_jacobian):
            entered.set()

    with compiling.compile_lock(kernels.h_and_jacobian):
        worker = threading.Thread(target=second)
        worker.start()
        assert not entered.wait(0.2)  # blocked while the first holds it
    assert entered.wait(5)  # and in as soon as it is released
    worker.join()
