"""Placement: which sensors to add, where, and which to take off.

:func:`suggest` answers in three steps.

1. **Feasibility** (:mod:`.feasibility`): in general position, can ``N``
   sensors of the asked kind make the targets observable in the view?  If
   not, which kinds can, and how many of each (or which pair of kinds, one
   sensor each).
2. **Placement** (:mod:`.candidates`, :mod:`.criteria`, :mod:`.search`):
   candidate points from ``[mounting]``, the criterion on the targets'
   information with every other state a nuisance, greedy selection with
   lazy evaluation, swaps, continuous refinement inside a box, and for
   ``d`` the convex relaxation's upper bound.
3. **Removal** (:mod:`.removal`): what losing each sensor costs.

Default targets: ``[requirements].observable`` when the layout has it;
else the view's states the layout does not determine yet, bias states left
out; with a kind asked for, those of them that kind can determine, and when
it can determine none, the states the layout with the additions determines
(the placement then sharpens them).  For removal alone the default is every
state the layout determines, bias states left out.
"""

from observa.analysis.placement.common import (TRACK_POINTS, Added, PlacementInputError, Removal, Snapshot,
                                               operating_points, whiten)
from observa.analysis.placement.criteria import CRITERIA, RIDGE
from observa.analysis.placement.feasibility import MAX_COUNT, Reach
from observa.analysis.placement.placing import MIN_SPACING
from observa.analysis.placement.suggesting import Suggestion, check_targets, suggest

__all__ = ["CRITERIA", "MAX_COUNT", "MIN_SPACING", "RIDGE", "TRACK_POINTS", "Added", "PlacementInputError", "Reach",
           "Removal", "Snapshot", "Suggestion", "check_targets", "operating_points", "suggest", "whiten"]
