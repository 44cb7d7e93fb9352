"""The pure linear algebra against independent references."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from observa.analysis.linalg import components, rank_mod_p, rref, structure

P = 2_147_483_647


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 8), st.integers(1, 8), st.integers(0, 8), st.integers(0, 2**32 - 1))
def test_rank_mod_p_matches_float_rank_of_small_integer_products(m, n, r, seed):
    rng = np.random.default_rng(seed)
    r = min(r, m, n)
    A = rng.integers(-3, 4, (m, r)) @ rng.integers(-3, 4, (r, n)) if r else np.zeros((m, n), int)
    assert rank_mod_p(A % P, P) == np.linalg.matrix_rank(A.astype(float))


def test_rank_mod_p_sees_what_the_prime_hides():
    # [[1, 2], [2, 4 + p]] has rank 2 over Q but rank 1 mod p: why observa
    # draws with two different primes.
    A = np.array([[1, 2], [2, 4 + 7]])
    assert (rank_mod_p(A, 7), rank_mod_p(A, 11)) == (1, 2)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 7), st.integers(2, 9), st.integers(0, 2**32 - 1))
def test_structure_directions_are_null_and_elementary(m, n, seed):
    rng = np.random.default_rng(seed)
    H = rng.normal(size=(m, n))
    H[:, rng.integers(0, n)] = 0.0  # an unseen column
    if n > 2:
        H[:, 1] = 2.5 * H[:, 0]  # a confounded pair
    s = structure(H)
    assert s.rank == np.linalg.matrix_rank(H)
    assert s.directions.shape == (n - s.rank, n)
    assert np.abs(H @ s.directions.T).max(initial=0.0) < 1e-9
    for d, p in zip(s.directions, s.pivots):
        assert d[p] == 1.0
        # elementary: dropping any one column of its support leaves it independent
        support = np.flatnonzero(d)
        for j in support:
            rest = [k for k in support if k != j]
            assert np.linalg.matrix_rank(H[:, rest]) == len(rest) if rest else True


def test_rref_and_components_by_hand():
    R, piv = rref(np.array([[0.0, 2.0, 4.0], [0.0, 1.0, 3.0]]), 1e-12)
    assert R.tolist() == [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] and piv == (1, 2)
    assert components(6, [{0, 2}, {2, 5}, {3, 4}]) == [[0, 2, 5], [1], [3, 4]]


def test_a_pivot_is_never_dropped_as_negligible():
    """An ill-conditioned null space (pivot_case.npy: an 18x18 matrix of suggest's
    dynamic rows for a landmark camera on depth3_box) has rref rows whose other entries
    dwarf the pivot's 1: zeroing entries below the row's tolerance must not zero the
    pivot, which every direction is divided by (it gave inf and NaN directions, and NaN
    σ along them)."""
    from pathlib import Path

    H = np.load(Path(__file__).parent / "pivot_case.npy")
    s = structure(H)
    assert np.isfinite(s.directions).all() and len(s.directions) == H.shape[1] - s.rank
    for k, p in enumerate(s.pivots):
        assert s.directions[k, p] == 1.0
