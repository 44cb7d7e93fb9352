"""Pure linear algebra: numerical rank with a stated tolerance, elementary
null-space directions, column-matroid components, and exact rank modulo a
prime.  Arrays in, arrays out; nothing here knows about sensors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Singular values below ``RTOL * sigma_max`` of the equilibrated matrix (rows, then columns, at unit norm)
#: count as zero.  Float noise of a layout's own numbers (cos 30 degrees and
#: friends) sits near 1e-16; a real but weak dependence is far above 1e-10.
RTOL = 1e-10
#: Entries of orthonormal bases below this are zero when reading supports.
ZERO = 1e-9


@dataclass(frozen=True)
class Structure:
    """What a matrix's columns know, found numerically.

    Attributes
    ----------
    rank : int
    rtol : float
        The relative tolerance the rank was read with.
    sigma : ndarray
        Singular values of the equilibrated matrix (rows, then columns, at unit norm), descending.
    zero_columns : tuple of int
        Columns no row depends on.
    directions : ndarray ``(k, n)``
        Elementary null-space directions (fundamental circuits of one column
        basis), each with a coefficient 1 on its pivot column.
    pivots : tuple of int
        Pivot column of each direction.
    """

    rank: int
    rtol: float
    sigma: np.ndarray
    zero_columns: tuple
    directions: np.ndarray
    pivots: tuple


def column_scale(H: np.ndarray) -> np.ndarray:
    """Column norms, with 1 for zero columns (rank is blind to column scale;
    scaling to unit columns makes the tolerance mean the same for metres,
    g and tesla)."""
    norms = np.linalg.norm(H, axis=0)
    return np.where(norms > 0, norms, 1.0)


def equilibrate(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(Hs, column_scale)``: rows, then columns, scaled to unit norm.

    Neither scaling changes a rank or which columns depend on which; they
    make the tolerance mean the same for metres, g and tesla, and keep a
    magnetometer's 1e-5-sized rows from drowning in an accelerometer's.
    The null space of ``Hs`` is that of ``H`` in the coordinates
    ``x' = column_scale * x``.
    """
    rows = np.linalg.norm(H, axis=1)
    Hr = H / np.where(rows > 0, rows, 1.0)[:, None]
    scale = column_scale(Hr)
    return Hr / scale, scale


def orthonormal(columns: np.ndarray) -> np.ndarray:
    """An orthonormal basis (columns) of the span of ``columns`` (assumed independent)."""
    q, _ = np.linalg.qr(columns)
    return q


def without_negligible(H: np.ndarray, rtol: float = RTOL) -> tuple[np.ndarray, tuple]:
    """``(H', zero columns)``: ``H`` with its negligible columns and rows set
    to exact zeros, before anything scales them.

    Columns negligible against the whole matrix are zero: scaling them to
    unit norm would blow rounding noise (a 1e-16 residue of an exact
    symmetry) up into a column of its own.  The same for rows that are
    rounding residue.
    """
    col_norm = np.linalg.norm(H, axis=0)
    negligible = col_norm <= rtol * max(col_norm.max(initial=0.0), 1e-300)
    zero = tuple(int(j) for j in np.flatnonzero(negligible))
    row_norm = np.linalg.norm(H, axis=1)
    faint = row_norm <= rtol * max(row_norm.max(initial=0.0), 1e-300)
    if zero or faint.any():
        H = H.copy()
        H[:, negligible] = 0.0
        H[faint] = 0.0
    return H, zero


def right_svd(M: np.ndarray):
    """``(None, singular values, V^T with every right singular vector)``.

    A tall matrix is first reduced to its triangular factor (``M = Q R``:
    the same singular values and right vectors, by an orthogonal change of
    the rows), so that the rows of a long window cost one QR, not an SVD
    that builds their left vectors."""
    m, n = M.shape
    if m > 2 * n:
        M = np.linalg.qr(M, mode="r")
    _, sigma, vt = np.linalg.svd(M, full_matrices=M.shape[0] < n)
    return None, sigma, vt


def structure(H: np.ndarray, rtol: float = RTOL) -> Structure:
    """Rank, null directions and zero columns of ``H`` at a relative tolerance.

    Which entries of a direction count as zero (which states it involves) is
    decided in the equilibrated coordinates, against the noise level the
    conditioning allows (``ZERO`` or ``1e3 * eps * cond * size``, whichever
    is larger).

    >>> s = structure(np.array([[1.0, 2.0, 0.0]]))
    >>> s.rank, s.zero_columns, s.directions.round(6).tolist()
    (1, (2,), [[1.0, -0.5, 0.0], [0.0, 0.0, 1.0]])
    """
    m, n = H.shape
    if m == 0 or n == 0:
        return Structure(0, rtol, np.zeros(0), tuple(range(n)), np.eye(n), tuple(range(n)))
    H, zero = without_negligible(H, rtol)
    Hs, scale = equilibrate(H)
    _, sigma, vt = right_svd(Hs)
    tol = rtol * sigma[0]
    rank = int(np.sum(sigma > tol)) if sigma[0] > 0 else 0
    cond = sigma[0] / sigma[rank - 1] if rank else 1.0
    zero_tol = max(ZERO, 1e3 * np.finfo(float).eps * cond * max(m, n))
    directions, pivots = rref(vt[rank:], zero_tol)  # rows of vt[rank:] span the null space
    negligible = np.abs(directions) <= zero_tol * np.abs(directions).max(axis=1, keepdims=True)
    negligible[np.arange(len(pivots)), list(pivots)] = False  # a pivot (1) is never negligible: it is divided by
    directions[negligible] = 0.0
    # Back to the caller's coordinates: x = x' / scale, pivot coefficient 1.
    directions = directions / scale
    for k, p in enumerate(pivots):
        directions[k] /= directions[k, p]
    return Structure(rank, rtol, sigma, zero, directions, pivots)


def removal_drops(s: Structure) -> tuple[np.ndarray, list]:
    """Rank drops when removing each column, and each pair of columns that
    drop nothing alone, from one factorization.

    With ``N`` any basis of the null space, removing a set ``S`` of columns
    lowers the rank by ``|S| - rank(N[:, S])`` (matroid duality:
    ``r(E - S) = |E - S| - r*(E) + r*(S)``).  So a single column drops 1
    exactly when its column of ``N`` is zero (it is observable), and two
    columns that drop nothing alone drop 1 together exactly when their
    columns of ``N`` are parallel.  The reduced directions have exact zeros,
    so "parallel" is: the same support and proportional entries.

    Returns ``(single, pairs)``: ``single[j]`` in {0, 1}; ``pairs`` the list
    of ``(i, j)``, ``i < j``, whose joint removal drops the rank by 1.

    >>> s = structure(np.array([[1.0, 2.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]))
    >>> removal_drops(s)
    (array([0, 0, 1, 0]), [(0, 1)])
    """
    D = s.directions
    n = D.shape[1]
    single = np.array([0 if np.any(D[:, j]) else 1 for j in range(n)])
    by_support: dict = {}
    for j in np.flatnonzero(single == 0):
        rows = tuple(np.flatnonzero(D[:, j]))
        by_support.setdefault(rows, []).append(int(j))
    pairs = []
    for rows, cols in by_support.items():
        if len(cols) < 2:
            continue
        shape = D[list(rows)][:, cols]
        shape = shape / shape[0]  # each column scaled by its first entry
        for a in range(len(cols)):
            for b in range(a + 1, len(cols)):
                if np.allclose(shape[:, a], shape[:, b], rtol=1e-6, atol=0.0):
                    pairs.append((cols[a], cols[b]))
    return single, sorted(pairs)


def removal_drops_naive(H: np.ndarray, rtol: float = RTOL) -> tuple[np.ndarray, list]:
    """The seed page's method, literally: re-rank after every removal.

    The reference for :func:`removal_drops` (tests and benchmark): one rank
    computation per column and per candidate pair.
    """
    n = H.shape[1]
    full = structure(H, rtol).rank
    rank_without = lambda cols: structure(np.delete(H, cols, axis=1), rtol).rank  # noqa: E731
    single = np.array([full - rank_without([j]) for j in range(n)])
    quiet = [j for j in range(n) if single[j] == 0]
    pairs = [
        (i, j) for a, i in enumerate(quiet) for j in quiet[a + 1 :] if full - rank_without([i, j]) > 0
    ]
    return single, pairs


def rref(A: np.ndarray, tol: float) -> tuple[np.ndarray, tuple]:
    """Reduced row echelon form with partial pivoting; returns ``(R, pivots)``.

    Rows of ``R`` are the nonzero rows only.

    >>> R, piv = rref(np.array([[2.0, 4.0, 2.0], [1.0, 2.0, 3.0]]), 1e-12)
    >>> R.tolist(), piv
    ([[1.0, 2.0, 0.0], [0.0, 0.0, 1.0]], (0, 2))
    """
    R = np.array(A, dtype=float, copy=True)
    rows, cols = R.shape
    pivots = []
    r = 0
    for c in range(cols):
        if r == rows:
            break
        k = r + int(np.argmax(np.abs(R[r:, c])))
        if abs(R[k, c]) <= tol:
            R[r:, c] = 0.0
            continue
        R[[r, k]] = R[[k, r]]
        R[r] /= R[r, c]
        factors = R[:, c].copy()
        factors[r] = 0.0
        R -= factors[:, None] * R[r]
        pivots.append(c)
        r += 1
    R = R[:r]
    R[np.abs(R) <= tol] = 0.0
    return R, tuple(pivots)


def components(n: int, supports) -> list[list[int]]:
    """Connected components of the sets in ``supports`` over ``range(n)``.

    The fundamental circuits of any column basis determine the connected
    components of a column matroid; this is the union-find over them.

    >>> components(5, [{0, 1}, {1, 3}])
    [[0, 1, 3], [2], [4]]
    """
    parent = list(range(n))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for support in supports:
        items = sorted(support)
        for j in items[1:]:
            parent[find(j)] = find(items[0])
    groups: dict = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    return sorted(groups.values())


def combinations(directions: np.ndarray, pivots, columns) -> np.ndarray:
    """Elementary observable combinations of the states in ``columns``.

    ``directions`` are the reduced null directions of :func:`structure` (row
    ``k`` has 1 on ``pivots[k]`` and 0 on every other pivot).  The non-pivot
    columns form a column basis ``B``; for each ``b`` in ``B`` the functional
    ``e_b - sum_k d_k[b] e_{p_k}`` annihilates every direction, so it lies in
    the row space: these are the fundamental cocircuits of ``B``, one per
    rank the group carries.  Each is scaled so that its first nonzero
    coefficient is 1.  Costs ``O(k |B|)``, no factorization.

    >>> d = np.array([[1.0, -0.5, 0.0]])   # x0 - 0.5 x1 is unobservable
    >>> combinations(d, (0,), [0, 1]).tolist()
    [[1.0, 2.0, 0.0]]
    """
    columns = set(columns)
    rows = [k for k, p in enumerate(pivots) if p in columns]
    inside = {pivots[k] for k in rows}
    basis = sorted(columns - inside)
    n = directions.shape[1]
    out = np.zeros((len(basis), n))
    for i, b in enumerate(basis):
        out[i, b] = 1.0
        for k in rows:
            out[i, pivots[k]] = -directions[k, b]
        first = out[i, np.flatnonzero(out[i])[0]]
        out[i] /= first
    return out


# --------------------------------------------------------------------------
# Exact rank over a prime field


def pivot_columns_mod_p(A: np.ndarray, prime: int) -> list:
    """Pivot columns of Gaussian elimination over GF(prime), left to right.

    Residues stay below ``prime < 2**31``, so their products stay below
    2**62 and int64 never overflows.

    >>> pivot_columns_mod_p(np.array([[0, 1, 2], [0, 2, 4]]), 7)
    [1]
    """
    if prime >= 2**31:
        raise ValueError("prime must be below 2**31 for int64 elimination")
    M = np.array(A, dtype=np.int64) % prime
    rows = M.shape[0]
    pivots: list = []
    r = 0
    for c in range(M.shape[1]):
        if r == rows:
            break
        nz = np.flatnonzero(M[r:, c])
        if nz.size == 0:
            continue
        k = r + int(nz[0])
        if k != r:
            M[[r, k]] = M[[k, r]]
        M[r] = (M[r] * pow(int(M[r, c]), prime - 2, prime)) % prime
        below = r + 1 + np.flatnonzero(M[r + 1 :, c])
        if below.size:
            M[below] = (M[below] - (M[below, c, None] * M[r]) % prime) % prime
        pivots.append(c)
        r += 1
    return pivots


def rank_mod_p(A: np.ndarray, prime: int) -> int:
    """Rank of an integer matrix over GF(prime), eliminating along the shorter side.

    >>> rank_mod_p(np.array([[1, 2], [2, 4]]), 7), rank_mod_p(np.array([[1, 2], [2, 5]]), 7)
    (1, 2)
    """
    A = np.asarray(A)
    return len(pivot_columns_mod_p(A.T if A.shape[0] < A.shape[1] else A, prime))
