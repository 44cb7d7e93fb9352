"""Pieces the placement modules share: the answer's records, the error that
says which input was wrong, whitening, and a layout's σ and operating
points."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from observa.analysis.placement.candidates import sensor_table
from observa.errors import InputError

#: Names given to added sensors: ``<type>_new<k>``.
NEW_NAME = "{kind}_new{k}"
#: Operating points along the motion the search's information is summed over.
TRACK_POINTS = 10


class PlacementInputError(InputError):
    """An input of :func:`observa.analysis.placement.suggest` that does not
    make sense.  ``about`` (the second argument) names the input:
    ``"targets"``, ``"kind"``, ``"options"``, ``"step"``, ``"duration"``,
    ``"motion"``, ``"remove"`` or ``"view"`` (the command line turns it
    into its option: ``observa.cli.options.FLAG_OF``)."""


@dataclass(frozen=True)
class Snapshot:
    """Rank and the targets' σ (SI; radians) of one layout."""

    rank: int
    sigma: dict
    observable: tuple


@dataclass(frozen=True)
class Added:
    type: str
    name: str
    position: tuple  # metres, body frame
    rotation: tuple  # degrees, sensor to body
    options: dict = field(default_factory=dict)
    #: option keys invented for it (a range's beacon, a camera's landmarks)
    invented: tuple = ()

    def table(self) -> dict:
        """The ``[[sensors]]`` table of this sensor."""
        return sensor_table(self.type, self.name, self.position, self.rotation, self.options)


@dataclass(frozen=True)
class Removal:
    """What taking one sensor off costs."""

    name: str
    type: str
    loses: tuple  # targets observable with it and not without it
    criterion_loss: float  # criterion before minus after (inf when a target is lost)
    sigma: dict  # the targets' σ without it


def whiten(H: np.ndarray, noise: np.ndarray) -> np.ndarray:
    """Each row divided by its reading's σ (a zero σ, an exact constraint,
    taken as a thousandth of the smallest positive one)."""
    return H / np.where(noise > 0, noise, 1e-3 * noise[noise > 0].min(initial=1.0))[:, None]


def snapshot(layout, view, targets, seed, duration=None, motion="excite", rate=None) -> Snapshot:
    """The view's rank and verdicts; the targets' σ from the view's bound,
    or with ``duration`` from the bound over time along ``motion``."""
    report = view.analyze(layout, seed=seed, compare=False, condition_seconds=0, sigma=duration is None)[0]
    if duration is None:
        sigma = {t: report.sigma.get(t) for t in targets}
    else:
        from observa.filter.bound import bound_over_time

        b = bound_over_time(layout, motion, duration, rate or layout.rate, seed)
        sigma = {t: float(b.sigma[-1, b.states.index(t)]) for t in targets}
    return Snapshot(report.rank, sigma, tuple(t for t in targets if t in report.observable))


def operating_points(layout, view, seed, duration=None, motion="excite", rate=None) -> list:
    """Where the search reads the rows: the view's point (for the dynamic
    view, the start of its window), or points along the motion (none for
    the emission view)."""
    if not view.physical:
        return []
    from observa.model.physical import PhysicalModel, random_state

    model = PhysicalModel.of(layout)
    if duration is not None:
        from observa.filter.simulate import Motion, record

        rec = record(layout, Motion.named(motion, seed), duration, rate or layout.rate, seed)
        picks = np.linspace(0, len(rec.times) - 1, TRACK_POINTS).astype(int)
        return [rec.truth[k] for k in picks]
    return [random_state(model, seed)]
