"""Comparing two runs of a layout's check: a stored baseline's snapshot,
or the layout's version at a git ref, against this run."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from observa.analysis.check.judging import Failure, LayoutCheck, Outcome
from observa.vocabulary import CHECK_TOLERANCE

#: What a layout without an earlier result is told.
NEW = "new: no earlier result to compare with"
#: A σ worse than the baseline's by more than this fraction is a regression.
TOLERANCE = CHECK_TOLERANCE


def snapshot(c: LayoutCheck) -> dict:
    """What a baseline keeps of a layout's check (plain data, JSON)."""
    return {
        "view": c.view,
        "passed": c.passed,
        "requirements": {o.requirement: o.status for o in c.outcomes},
        "observable": list(c.held),
        "tier": dict(c.tier),
        "sigma": {s: v for s, v in c.sigma.items() if v is not None},
        "sigma_basis": c.sigma_basis,
        "sigma_kind": dict(c.sigma_kind),
        "single_points_of_failure": list(c.single_points_of_failure),
    }


@dataclass(frozen=True)
class Change:
    """One difference between a layout's earlier run and this one."""

    kind: str  # lost | gained | worse | better | failing | fixed | spof | new
    text: str
    regression: bool
    where: tuple = ()


def compare(before: dict | None, c: LayoutCheck, tolerance: float = TOLERANCE, all_states: bool = False) -> tuple:
    """The changes from ``before`` (a :func:`snapshot`, or None when the
    layout is new) to ``c``: a state that was observable and is not, a σ worse
    by more than ``tolerance`` (relative), a requirement that passed and
    fails (when nothing above explains it), a new single point of failure,
    and their improvements.  Only the states the requirements name
    (``observable`` and ``max_sigma``) count, unless ``all_states``.

    >>> from observa.analysis.check import check_layout
    >>> from observa.layout import layout_from_dict
    >>> lay = layout_from_dict({"sensors": [{"type": "gyroscope"}],
    ...                         "requirements": {"observable": ["w_x", "w_y"]}})
    >>> c = check_layout(lay)
    >>> old = snapshot(c)
    >>> old["observable"] = ["w_x"]  # as if w_y had not been observable
    >>> [(x.kind, x.regression) for x in compare(old, c)]
    [('gained', False)]
    """
    from observa.model.units import shown_value

    if before is None:
        return (Change("new", NEW, False),)
    if before.get("view") != c.view:
        return (Change("new", f"judged in the {c.view} view, before in the {before.get('view')} view", False),)
    req = c.requirements
    named = set(req.observable) | {s for s, _ in req.max_sigma}

    def counted(s):
        return all_states or s in named

    out = []
    stated = ("requirements",) if not c.stated_in else ()
    now, then = set(c.held), before.get("observable", [])
    for s in then:
        if s not in now and counted(s):
            out.append(Change("lost", f"{s} was observable and is not ({_verdict_word(c, s)})", True,
                              stated + ("observable",) if stated and s in req.observable else stated))  # fmt: skip
    lost = {x.text.split()[0] for x in out}
    out += [Change("gained", f"{s} is observable, and was not", False) for s in c.held if s not in then and counted(s)]
    if "sigma_kind" in before:
        same_bound = before["sigma_kind"] == c.sigma_kind
    else:  # a baseline written before the kind was kept: its words
        same_bound = before.get("sigma_basis") == c.sigma_basis
    if same_bound:
        old_sigma = before.get("sigma", {})
    else:
        old_sigma = {}
        if before.get("sigma") and c.sigma:
            out.append(Change("new", f"σ not compared: before, the {before.get('sigma_basis', 'another bound')}", False))
    for s, old in sorted(old_sigma.items()):
        new = c.sigma.get(s)
        if s not in c.sigma or not counted(s):
            continue
        unit = f" {c.shown_units.get(s, '')}".rstrip()
        where = stated + ("max_sigma", s) if stated and s in dict(req.max_sigma) else stated
        was = f"{shown_value(s, old):.3g}"
        if new is None:
            if s not in lost:  # else said once, as lost
                out.append(Change("worse", f"σ {s} had a bound ({was}{unit}) and has none", True, where))
        elif new > old * (1 + tolerance):
            out.append(Change("worse", f"σ {s} worse: {was} -> {shown_value(s, new):.3g}{unit} "
                                       f"(+{100 * (new / old - 1):.0f} %, tolerance {100 * tolerance:g} %)", True,
                              where))  # fmt: skip
        elif new < old * (1 - tolerance):
            out.append(Change("better", f"σ {s} better: {was} -> {shown_value(s, new):.3g}{unit}", False))
    old_spofs = set(before.get("single_points_of_failure", []))
    redundancy = next((o for o in c.outcomes if o.requirement == "redundancy"), None)
    spof_where = {names[0]: f.where for (names, _), f in zip(c.breaking_sets, redundancy.failures if redundancy
                                                               else ()) if len(names) == 1}  # fmt: skip
    for name in c.single_points_of_failure:
        if name not in old_spofs:
            out.append(Change("spof", f"{name} is a new single point of failure", True, spof_where.get(name, ())))
    # a requirement that now fails is a regression of its own only when no change above is its cause
    explained = {"observable": any(x.kind == "lost" for x in out), "redundancy": any(x.kind == "spof" for x in out)}
    explained |= {f"max_sigma.{x.text.split()[1]}": True for x in out if x.kind == "worse"}
    explained |= {f"max_sigma.{s}": True for s in lost}
    statuses = before.get("requirements", {})
    for o in c.outcomes:
        was = statuses.get(o.requirement)
        if was == "passed" and o.status == "failed" and not explained.get(o.requirement):
            out.append(Change("failing", f"{o.requirement} passed and now fails", True, o.where))
        elif was == "failed" and o.status == "passed":
            out.append(Change("fixed", f"{o.requirement} failed and now passes", False, o.where))
    return tuple(out)


def _verdict_word(c: LayoutCheck, s: str) -> str:
    if s not in c.verdicts:
        return "gone with its sensor"
    if c.tier:
        return c.tier[s].replace("_", " ")
    return c.verdicts[s]


def with_changes(c: LayoutCheck, changes: tuple, against: str) -> LayoutCheck:
    """``c`` with one more outcome: ``regression`` against ``against``
    (failed when a change is a regression)."""
    bad = tuple(x for x in changes if x.regression)
    if bad:
        o = Outcome("regression", "failed", f"{len(bad)} regression{'s' if len(bad) > 1 else ''} against {against}",
                    (), tuple(Failure(x.text, x.where) for x in bad))  # fmt: skip
    else:
        o = Outcome("regression", "passed", f"no regression against {against}", ())
    return replace(c, outcomes=c.outcomes + (o,))


@dataclass(frozen=True)
class CheckRun:
    """Every layout of one ``observa check``, judged, and what they were
    compared with."""

    checks: tuple  # LayoutCheck, in the order the layouts were given
    changes: dict = field(default_factory=dict)  # {source: (Change, ...)} against a baseline or a ref
    against: str = ""  # what the changes are against ("baseline.json", "git ref main")
    unchanged: tuple = ()  # sources the comparison skipped: the same text at the ref
    tolerance: float = TOLERANCE
    deleted: tuple = ()  # layouts the ref has and the working tree does not

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    @property
    def failed(self) -> tuple:
        return tuple(c for c in self.checks if not c.passed)
