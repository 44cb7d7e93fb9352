"""The pages in a real browser: headless Chromium through Playwright.

Every request is routed and refused unless it is for a file:, data: or
blob: URL (the page must work offline), the console must stay free of
errors, no dialog may open (a layout named ``<img src=x onerror=alert(1)>``
is text), the 3-D view must be drawn by WebGL, and each verdict table must
say what ``observa rank --json`` says of that view.
"""

from __future__ import annotations

import io
import json
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from helpers import run_cli

#: One worker runs the report's tests: one browser, one review for all of them.
pytestmark = pytest.mark.xdist_group("report")
ROOT = Path(__file__).parents[2]
MARKUP = ROOT / "tests" / "report" / "markup_name.toml"
LOCAL = ("file:", "data:", "blob:")


@dataclass
class Visit:
    page: object
    requests: list = field(default_factory=list)  # every URL the page asked for
    refused: list = field(default_factory=list)  # those not file:, data: or blob:
    errors: list = field(default_factory=list)  # console errors and uncaught exceptions
    dialogs: list = field(default_factory=list)


def visit(browser, path: Path) -> Visit:
    page = browser.new_page()
    seen = Visit(page)

    def route(r):
        url = r.request.url
        seen.requests.append(url)
        if url.startswith(LOCAL):
            r.continue_()
        else:
            seen.refused.append(url)
            r.abort()

    page.route("**/*", route)
    page.on("console", lambda m: seen.errors.append(f"console: {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda e: seen.errors.append(f"page error: {e}"))
    page.on("dialog", lambda d: (seen.dialogs.append(d.message), d.dismiss()))
    page.goto(path.as_uri())
    return seen


def tables(page) -> list:
    """Every ``table.verdicts``: its view, layout and ``[(state, verdict)]``."""
    return page.evaluate("""() => [...document.querySelectorAll('table.verdicts')].map(t => ({
        view: t.dataset.view, layout: t.dataset.layout || null,
        rows: [...t.querySelectorAll('tr[data-state]')].map(r => [r.dataset.state, r.dataset.verdict])}))""")


def rank_verdicts(layout: str, view: str) -> list:
    """``[(state, verdict)]`` from ``observa rank LAYOUT --view VIEW --json``."""
    result = run_cli("rank", layout, "--view", view, "--json")
    assert result.returncode == 0, result.stderr
    r = json.loads(result.stdout)
    confounded = {s for g in r["confounded"] for s in g}
    assert confounded | set(r["observable"]) | set(r["unseen"]) == set(r["states"])
    return [[s, "observable" if s in r["observable"] else "unseen" if s in r["unseen"] else "confounded"]
            for s in r["states"]]  # fmt: skip


def assert_clean(seen: Visit) -> None:
    assert seen.requests and all(u.startswith(LOCAL) for u in seen.requests)
    assert seen.refused == [], seen.refused
    assert seen.errors == [], seen.errors
    assert seen.dialogs == [], seen.dialogs


def colour_pixels(png: bytes, rgb: tuple, tolerance: int = 40) -> int:
    import numpy as np
    from PIL import Image

    pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)
    return int(np.all(np.abs(pixels - np.array(rgb)) <= tolerance, axis=-1).sum())


def test_the_report_page_works_offline_draws_3d_and_agrees_with_rank(browser, review):
    data, path = review
    seen = visit(browser, path)
    page = seen.page
    assert_clean(seen)
    assert seen.requests == [path.as_uri()]  # plotly.js embedded: one file, nothing fetched
    # the markup name is text: the heading reads it, and no element was made of it
    assert page.inner_text("h1") == "<img src=x onerror=alert(1)>"
    assert page.locator("h1 *, header img").count() == 0
    # the 3-D view is WebGL's drawing: hide every SVG layer (legend, labels) and the canvas still
    # shows the body frame's red, green and blue axes and the grey sensors
    page.add_style_tag(content="#layout3d svg { visibility: hidden !important; }")
    shot = page.locator("#layout3d").screenshot()
    for rgb in ((214, 39, 40), (44, 160, 44), (31, 119, 180), (68, 68, 68)):
        assert colour_pixels(shot, rgb) > 30, rgb
    # one verdict table per view, each what observa rank --json says, state by state, in order
    found = {t["view"]: t["rows"] for t in tables(page)}
    assert sorted(found) == ["dynamic", "emission", "local"]
    for view, rows in found.items():
        assert rows == rank_verdicts(str(MARKUP), view), view
    # the requirements' single point of failure is named (losing mag leaves nothing that knows yaw)
    assert page.locator("#check").inner_text().count("Single points of failure: mag") == 1
    assert page.locator("#sigma-plot .main-svg").count() and page.locator("#verify-plot .main-svg").count()
    # the layout's two max_sigma bounds drawn on σ over time (p_z in m, yaw in degrees)
    assert page.locator("#sigma-plot .shapelayer path").count() == 2
    assert page.locator("#sigma-plot .annotation-text", has_text="max_sigma.").count() == 2
    page.close()


def test_the_check_page_of_every_bundled_layout_and_example(browser, tmp_path):
    """``observa check --format html`` over layouts/ (and its urdf/), examples/ci and the
    markup-named layout: one page, a summary linking to a section per layout, each
    section's table what ``rank --json`` says in the view it was checked in."""
    out = tmp_path / "check.html"
    result = run_cli("check", str(ROOT / "layouts"), str(ROOT / "examples" / "ci"), str(MARKUP),
                     "--require", "roll,pitch", "--format", "html", "-o", str(out))  # fmt: skip
    assert result.returncode == 1, result.stderr  # some layouts cannot tell roll and pitch apart
    seen = visit(browser, out)
    page = seen.page
    assert_clean(seen)
    links = page.eval_on_selector_all("#summary a[href^='#layout-']", "as => as.map(a => a.getAttribute('href'))")
    sections = page.eval_on_selector_all("section.layout", "ss => ss.map(s => '#' + s.id)")
    from observa.cli.check import gather

    given = gather((str(ROOT / "layouts"), str(ROOT / "examples" / "ci"), str(MARKUP)))[0]
    assert links == sections and len(links) == len(given) >= 21  # 17 in layouts/, 3 examples, the markup name
    found = tables(page)
    assert [t["layout"] for t in found] == page.eval_on_selector_all("section.layout", "ss => ss.map(s => s.dataset.layout)")
    for t in found:
        assert t["rows"] == rank_verdicts(t["layout"], t["view"]), t["layout"]
    heading = page.locator("section.layout", has_text="onerror").locator("h2").inner_text()
    assert "(<img src=x onerror=alert(1)>)" in heading
    page.close()
