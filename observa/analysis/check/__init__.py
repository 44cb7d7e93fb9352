"""``observa check``: judging a layout against its ``[requirements]``.

Each requirement becomes one outcome (passed, failed or skipped), with the
key path of the file that states it, so that a CI annotation can point at
the line:

- ``observable``: every listed state observable in the requirement's view,
  read by the view's own matrices at the seeded generic operating point
  (seed 0, as ``observa rank``), the same rank tolerance; in the dynamic
  view at least at the required tier (``any_motion`` by default, or
  ``smooth_motion``).
- ``redundancy = k``: the ``observable`` list still holds after losing any
  ``j <= k`` sensors.  Every *minimal* set whose loss breaks it is
  reported (a set no smaller breaking set is part of; every larger set
  that contains one breaks too, since losing readings never makes a state
  observable).  Sets of one are the single points of failure.  A reduced
  layout is the Layout without those sensors, judged at the same operating
  point (the remaining states keep their values).
- ``max_sigma``: each bound against the Cramér–Rao σ: the view's bound of
  one set of readings (emission, local), the bound the dynamic view's window
  reaches from the filter's prior, or, with ``duration``, the posterior
  bound at the end of that many seconds of ``motion``
  (:func:`observa.filter.bound.bound_over_time`, seed 0).  Angles are
  compared in degrees, as the file writes them.

A run also keeps each layout's verdicts and σ, so that two runs compare
(:func:`compare`): a stored baseline, or the layout's version at a git ref.
"""

from observa.analysis.check.comparing import NEW, TOLERANCE, Change, CheckRun, compare, snapshot, with_changes
from observa.analysis.check.judging import MAX_SUBSETS, Failure, LayoutCheck, Outcome, check_layout
from observa.analysis.check.names import Instrument, instruments, judgeable, sensor_paths, state_problems, view_vocabulary
from observa.analysis.check.pool import PARALLEL_SECONDS, Job, check_all

__all__ = ["MAX_SUBSETS", "NEW", "PARALLEL_SECONDS", "TOLERANCE", "Change", "CheckRun", "Failure", "Instrument", "Job",
           "LayoutCheck", "Outcome", "check_all", "check_layout", "compare", "instruments", "judgeable",
           "sensor_paths", "snapshot", "state_problems", "view_vocabulary", "with_changes"]
