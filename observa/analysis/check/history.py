"""A check against a git ref (``observa check --diff REF``): which layouts
changed since the ref, each one's version there judged by today's
requirements, and the layouts the ref has that the working tree lost.

Problems with the ref itself (not a git repository, an unknown ref) are
:class:`~observa.errors.InputError` with ``about="ref"``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from observa.analysis.check.comparing import Change, snapshot
from observa.analysis.check.judging import check_layout
from observa.analysis.check.names import judgeable
from observa.errors import InputError, ObservaError


def urdf_name(text: str | None) -> str | None:
    """The ``urdf`` a layout's text names, or None (none, or not TOML)."""
    try:
        name = tomllib.loads(text).get("urdf") if text is not None else None
    except tomllib.TOMLDecodeError:
        return None
    return name if isinstance(name, str) and name else None


def changed_since(jobs: list, texts: dict, ref: str):
    """``(jobs, unchanged, olds, notes)``: the jobs whose file, or whose
    URDF, differs at ``ref`` (or is new), the sources that do not,
    ``{source: the old version's snapshot or None}`` (the old TOML with the
    old URDF), and ``{source: (Change, ...)}`` saying what was not compared."""
    from observa.layout.history import version_at

    kept, same, olds, notes = [], [], {}, {}
    for job in jobs:
        source = job.layout.source
        try:
            old = version_at(source, ref)
            urdf_now = urdf_then = None
            if urdf_name(texts[source]) is not None:
                path = Path(source).parent / urdf_name(texts[source])
                urdf_now = path.read_text(encoding="utf-8", errors="replace") if path.is_file() else None
            if urdf_name(old.text) is not None:
                urdf_then = version_at(Path(old.path).parent / urdf_name(old.text), ref, follow=False).text
        except ObservaError as exc:
            raise InputError(str(exc), about="ref") from None
        if old.text is not None and old.text == texts[source] and urdf_now == urdf_then and not old.renamed:
            same.append(source)
            continue
        kept.append(job)
        olds[source], notes[source] = judged_then(job, old, urdf_then, ref)
    return kept, tuple(same), olds, notes


def judged_then(job, old, urdf, ref: str):
    """The snapshot of ``old`` (a :class:`~observa.layout.history.Version`)
    judged by today's requirements, on the states it has, and what was not
    compared (Change, ...)."""
    from observa.layout import layout_from_dict

    notes = (Change("renamed", f"renamed from {old.path}", False),) if old.renamed else ()
    if old.text is None:
        return None, notes
    try:
        data = tomllib.loads(old.text)
        if urdf_name(old.text) is not None and urdf is None:
            return None, notes + (Change("new", f"its URDF is not in {ref}: nothing to compare with", False),)
        lay = layout_from_dict(data, old.path, urdf=urdf.encode("utf-8") if urdf is not None else None)
        req, missing = judgeable(lay, job.requirements)
        if missing:
            notes += (Change("new", f"not states of the version at {ref}, not compared: {' '.join(missing)}",
                             False),)  # fmt: skip
        snap = snapshot(check_layout(lay, req, None, job.stated_in, job.with_sigma))
        if len(req.observable) < len(job.requirements.observable):  # judged on fewer states: no pass/fail to compare
            snap["requirements"] = {k: v for k, v in snap["requirements"].items() if k not in ("observable", "redundancy")}
        return snap, notes
    except (ObservaError, tomllib.TOMLDecodeError, ValueError):
        return None, notes + (Change("new", f"not a layout at {ref}: nothing to compare with", False),)


def deleted_layouts(arguments: tuple, ref: str) -> tuple:
    """The layouts under the directories given that ``ref`` has and the
    working tree does not (a file there with a ``sensors`` array)."""
    from observa.layout.history import deleted_under

    out = []
    for arg in arguments:
        if not Path(arg).is_dir():
            continue
        try:
            found = deleted_under(arg, ref)
        except ObservaError as exc:
            raise InputError(str(exc), about="ref") from None
        for path, text in found:
            try:
                if isinstance(tomllib.loads(text or "").get("sensors"), list) and path not in out:
                    out.append(path)
            except tomllib.TOMLDecodeError:
                continue
    return tuple(out)
