"""The criteria a placement is chosen by: the targets' information with
every other state a nuisance.

With ``F`` the Fisher information of all the states (whitened rows,
``F = Σ Hᵀ Σ⁻¹ H``), the information the readings carry about the targets
``t`` when the others ``n`` are unknown too is the Schur complement

    S = F_tt − F_tn F_nn⁻¹ F_nt,

whose inverse is the targets' block of ``F⁻¹`` (the Cramér–Rao bound of
the targets).  ``F`` is positive semi-definite, so a nuisance direction no
reading sees (``F_nn d = 0``) has ``F_tn d = 0`` as well and carries no
cross information; a weak prior, :data:`RIDGE` times the identity in
columns scaled to unit norm, keeps ``F_nn`` invertible without moving the
answer (it is the information of about 10⁻⁹ of one reading of each state).

- ``d``: ``log det S`` (nats; the volume of the targets' uncertainty ellipsoid).
- ``a``: the sum of the targets' variances, each in its own SI unit.
- ``e``: the worst target's variance (the largest diagonal entry of
  ``S⁻¹``, each in its own SI unit: an eigenvalue would mix metres and
  radians).

Every criterion is returned as a value to maximise (``a`` and ``e``
negated).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CRITERIA = {"d": "log det of the targets' information (nats)", "a": "sum of the targets' variances",
            "e": "the worst target's variance"}  # fmt: skip
#: Weak prior in scaled columns: keeps the nuisance block invertible.
RIDGE = 1e-9


@dataclass(frozen=True)
class Problem:
    """One placement problem in scaled coordinates (``x' = scale · x``).

    Attributes
    ----------
    states : tuple of str
        The problem's states (states no reading of the layout or of any
        candidate sees are left out: they have no information to share).
    targets : tuple of int
        Indices of the targets among ``states``.
    base : ndarray ``(n, n)``
        Information of the layout's own readings.
    rows : ndarray ``(C, r, n)``
        Whitened rows of each candidate.
    info : ndarray ``(C, n, n)``
        Each candidate's information ``rowsᵀ rows``.
    scale : ndarray ``(n,)``
    criterion : str
    """

    states: tuple
    targets: tuple
    base: np.ndarray
    rows: np.ndarray
    info: np.ndarray
    scale: np.ndarray
    criterion: str

    @classmethod
    def build(cls, states, targets, base_rows, cand_rows, criterion: str) -> Problem:
        norms = np.sqrt((base_rows**2).sum(axis=0) + (cand_rows**2).sum(axis=(0, 1)))
        keep = [j for j, s in enumerate(states) if norms[j] > 0 or s in targets]
        scale = np.where(norms[keep] > 0, norms[keep], 1.0)
        B = base_rows[:, keep] / scale
        G = cand_rows[:, :, keep] / scale
        kept = tuple(states[j] for j in keep)
        return cls(kept, tuple(kept.index(t) for t in targets), B.T @ B, G, np.einsum("cri,crj->cij", G, G),
                   scale, criterion)  # fmt: skip

    @property
    def nuisance(self) -> list:
        return [j for j in range(len(self.states)) if j not in self.targets]

    def schur(self, F: np.ndarray) -> np.ndarray:
        """``S`` for a stack of informations ``(..., n, n)`` (scaled, with the ridge)."""
        t, n = list(self.targets), self.nuisance
        F = F + RIDGE * np.eye(F.shape[-1])
        Ftt = F[..., t, :][..., :, t]
        if not n:
            return Ftt
        Fnn = F[..., n, :][..., :, n]
        Fnt = F[..., n, :][..., :, t]
        return Ftt - np.swapaxes(Fnt, -1, -2) @ np.linalg.solve(Fnn, Fnt)

    def variances(self, F: np.ndarray) -> np.ndarray:
        """The targets' Cramér–Rao variances, SI units, ``(..., k)``."""
        S = self.schur(F)
        inv = np.linalg.inv(S)
        s = self.scale[list(self.targets)]
        return np.diagonal(inv, axis1=-2, axis2=-1) / s**2

    def value(self, F: np.ndarray) -> np.ndarray:
        """The criterion (to maximise) of a stack of informations."""
        if self.criterion == "d":
            sign, logdet = np.linalg.slogdet(self.schur(F))
            return np.where(sign > 0, logdet + 2 * np.log(self.scale[list(self.targets)]).sum(), -np.inf)
        var = self.variances(F)
        return -(var.sum(axis=-1) if self.criterion == "a" else var.max(axis=-1))

    def of(self, chosen) -> float:
        """The criterion of the layout with the candidates ``chosen`` (indices, repeats allowed)."""
        return float(self.value(self.base + self.info[list(chosen)].sum(axis=0)))
