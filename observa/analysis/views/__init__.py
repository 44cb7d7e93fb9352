"""The views: one interface, one registry.

A view is a way of asking "what do these readings determine?": it names
its states, builds its matrix at an operating point, and reads its rank
and verdicts.  Commands and analyses take a view object from
:data:`VIEWS` and call its methods; no module compares view names.

Adding a view is one module with a :class:`View` subclass and one line in
:data:`VIEWS`.

>>> from observa.layout import layout_from_dict
>>> lay = layout_from_dict({"sensors": [{"type": "depth", "position": [1, 0, 0]}]})
>>> [(name, len(v.states(lay))) for name, v in VIEWS.items()]
[('emission', 10), ('local', 18), ('dynamic', 18)]
>>> VIEWS["emission"].deficiency(lay)
9
"""

from __future__ import annotations

from observa.analysis.views.base import View
from observa.analysis.views.emission import EmissionView
from observa.analysis.views.physical import DynamicView, LocalView
from observa import vocabulary
from observa.vocabulary import did_you_mean
from observa.errors import InputError

VIEWS: dict[str, View] = {v.name: v for v in (EmissionView(), LocalView(), DynamicView())}
if tuple(VIEWS) != vocabulary.VIEWS:  # the command line's choices come from the vocabulary
    raise ImportError(f"views {tuple(VIEWS)} differ from observa.vocabulary.VIEWS {vocabulary.VIEWS}")


def get_view(name: str) -> View:
    """The view called ``name``; an :class:`~observa.errors.InputError` with
    the near miss otherwise."""
    if name not in VIEWS:
        extra = did_you_mean(name, VIEWS, 0.5, f"; views: {', '.join(VIEWS)}")
        raise InputError(f"unknown view {name!r}{extra}")
    return VIEWS[name]


def as_view(view: str | View | None) -> View:
    """A view object from a name, a view, or ``None`` (the emission view)."""
    if view is None:
        return VIEWS["emission"]
    return get_view(view) if isinstance(view, str) else view


def analyze(layout, view: str | View = "emission", **options):
    """The report of ``layout`` in ``view`` (a name or a view object);
    ``options`` as :meth:`View.analyze` takes them.

    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [{"type": "gyroscope", "bias": True},
    ...                                      {"type": "magnetometer"}]})
    >>> r = analyze(lay, "dynamic")
    >>> "b_gyroscope1_x" in r.observable, "b_gyroscope1_x" in r.local_observable
    (True, False)
    """
    report, _ = as_view(view).analyze(layout, **options)
    return report


__all__ = ["VIEWS", "View", "analyze", "as_view", "get_view"]
