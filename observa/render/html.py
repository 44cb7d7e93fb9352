"""HTML pages from JSON data: ``observa report`` (one layout) and ``observa
check --format html`` (many).

The markup is in Jinja2 templates (``observa/render/templates/``, shipped
with the package) with autoescape on: every text from a layout reaches the
page as text, never as markup.  Figures are Plotly's (:mod:`observa.render.figures`),
its JavaScript embedded once per page, so that the file works offline from
a ``file://`` URL and asks no network for anything.  This module only
shapes the data into rows the templates print.
"""

from __future__ import annotations

import functools

from observa.errors import InputError
from observa.report.units import ANGLES
from observa.numbers import shown as shown_number

#: What to install when jinja2 or plotly is missing.
EXTRA_HINT = ("needs jinja2 and plotly, the report extra: pip install 'observa-sensors[report]' "
              "(in a clone of observa: pip install '.[report]')")  # fmt: skip


def require(plotly: bool = True) -> None:
    """Jinja2 (and Plotly) importable, or an input error naming the extra."""
    try:
        import jinja2  # noqa: F401

        if plotly:
            import plotly  # noqa: F401
    except ImportError as exc:
        raise InputError(f"{EXTRA_HINT} ({exc.name or 'a module'} is missing)") from None


@functools.lru_cache(maxsize=1)
def environment():
    import jinja2

    env = jinja2.Environment(loader=jinja2.PackageLoader("observa.render", "templates"), autoescape=True,
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)  # fmt: skip
    env.filters["num"] = number
    return env


def number(value, digits: int = 3) -> str:
    """``0.00123`` -> ``0.00123``; ``None`` or not finite -> ``—``.

    >>> number(0.0012345), number(None), number(float("inf")), number(12345.0)
    ('0.00123', '—', '—', '1.23e+04')
    """
    return shown_number(value, digits)


def shown(state: str, value, unit: str) -> tuple:
    """``(value, unit)`` as a person reads them: an angle in degrees."""
    import math

    if state in ANGLES:
        return (None if value is None else math.degrees(value)), "deg"
    return value, unit


def verdict_rows(view: dict) -> list:
    """One row per state of a ``rank --json`` report: its verdict, group,
    σ (shown unit) and, in the dynamic view, its tier."""
    group_of = {s: k for k, g in enumerate(view["groups"], 1) for s in g["states"]}
    observable, unseen = set(view["observable"]), set(view["unseen"])
    sigma, units, tier = view.get("sigma") or {}, view.get("sigma_units") or {}, view.get("tier") or {}
    rows = []
    for s in view["states"]:
        value, unit = shown(s, sigma.get(s), units.get(s, ""))
        rows.append({"state": s, "verdict": "observable" if s in observable else "unseen" if s in unseen else "confounded",
                     "group": group_of.get(s), "sigma": value, "unit": unit, "tier": tier.get(s),
                     "required": False})  # fmt: skip
    return rows


def check_rows(c: dict) -> list:
    """One row per state of a layout of ``check --json``: its verdict in the
    checked view, its tier, σ (shown unit) and whether a requirement names it."""
    required = set(c["required"])
    rows = []
    for s, verdict in c["verdicts"].items():
        value, unit = shown(s, c["sigma"].get(s), c["units"].get(s, ""))
        rows.append({"state": s, "verdict": verdict, "group": None, "sigma": value, "unit": unit,
                     "tier": c["tier"].get(s), "required": s in required})  # fmt: skip
    return rows


def _figures(data: dict) -> dict:
    from markupsafe import Markup

    from observa.render import figures

    out = {"layout3d": Markup(figures.html_of(figures.layout_figure(data), "layout3d"))}
    if data["sigma"] is not None:
        out["sigma"] = Markup(figures.html_of(figures.sigma_figure(data), "sigma-plot"))
    if data["verify"] is not None:
        out["verify"] = Markup(figures.html_of(figures.verify_figure(data), "verify-plot"))
    return out


def _plotly_js():
    from markupsafe import Markup
    from plotly.offline import get_plotlyjs

    js = get_plotlyjs()
    if "</script" in js.lower():  # it would end the page's <script> early: a plotly.js this page cannot embed
        raise RuntimeError("plotly.js holds '</script>': it cannot be embedded in the page as it is")
    return Markup(js)


def report_page(data: dict) -> str:
    """The page of ``observa report`` from its JSON data (:func:`observa.report.review.review_json`)."""
    require()
    views = {name: verdict_rows(v) for name, v in data["views"].items()}
    return environment().get_template("report.html.j2").render(
        d=data, views=views, figures=_figures(data), plotly_js=_plotly_js(), shown=shown)  # fmt: skip


def check_page(data: dict, headline: str, command: str = "", date: str = "") -> str:
    """The page of ``observa check --format html`` from ``check --json``: a
    summary table linking to a section per layout."""
    require(plotly=False)
    from observa import __version__

    rows = [check_rows(c) for c in data["layouts"]]
    return environment().get_template("check.html.j2").render(
        d=data, rows=rows, headline=headline, made={"command": command, "date": date, "version": __version__})  # fmt: skip
