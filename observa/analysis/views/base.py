"""The interface every view implements."""

from __future__ import annotations

from observa.errors import InputError
from observa.vocabulary import CONDITION_SECONDS


class View:
    """One view of a layout.

    Attributes
    ----------
    name : str
        What ``--view`` and JSON ``view`` call it.
    summary : str
        What its matrix is, in one line.
    assumption : str
        What its answer assumes, in one line.
    physical : bool
        Its states are the physical ones an estimator carries (position,
        velocity, attitude, rates, ...), full physics; otherwise they are the
        emission view's feature states and the centripetal model matters.
    over_time : bool
        Its matrix spans a window of samples under the motion model.
    """

    name: str = ""
    summary: str = ""
    assumption: str = ""
    physical: bool = True
    over_time: bool = False

    def centripetal(self, layout, centripetal: str | None = None) -> str:
        """The centripetal model this view reads ``layout`` with."""
        if self.physical:
            if centripetal == "diagonal":
                raise InputError(f"the diagonal centripetal model: the {self.name} view is the full physics")
            return "full"
        return centripetal or layout.centripetal

    def states(self, layout, centripetal: str | None = None) -> tuple:
        """Column names of this view's matrix for ``layout``."""
        raise NotImplementedError

    def analyze(self, layout, *, centripetal: str | None = None, at: dict | None = None, x=None,
                seed: int = 0, condition_seconds: float = CONDITION_SECONDS,
                ambiguities: bool = False, compare: bool = True, sigma: bool = False):  # fmt: skip
        """``(report, structure)``: the view's report of ``layout`` at its
        numbers (and operating point) and the factorization it was read from;
        ``sigma`` adds the snapshot Cramér–Rao bound
        (:mod:`observa.analysis.bounds`) where the view is one instant."""
        raise NotImplementedError

    def generic_rank(self, layout, centripetal: str | None = None) -> int:
        """The rank this sensor mix reaches in general position."""
        raise NotImplementedError

    def rank_and_observable(self, layout, seed: int = 0) -> tuple:
        """``(rank, observable states)`` at the seeded operating point, as
        :meth:`analyze` reads them, without the rest of its report: what a
        search over many layouts asks (``suggest``'s feasibility)."""
        report = self.analyze(layout, seed=seed, compare=False, condition_seconds=0)[0]
        return report.rank, report.observable

    def deficiency(self, layout, centripetal: str | None = None) -> int:
        """States minus :meth:`generic_rank`: what stays undetermined."""
        return len(self.states(layout, centripetal)) - self.generic_rank(layout, centripetal)

    def general_structure(self, layout, centripetal: str | None = None):
        """``(states, structure)`` with every placement parameter generic:
        the directions no placement of these sensors resolves."""
        raise NotImplementedError

    def placement_condition(self, layout, centripetal: str | None, target: int) -> str:
        """The weakest tested placement of ``layout``'s sensors (all of one
        type) that keeps the generic rank ``target``."""
        return "derived in the emission view only"
