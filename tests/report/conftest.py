"""What the report tests share: one review of the markup-named layout (page
and JSON from one run), and one headless Chromium per test session."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from helpers import run_cli

ROOT = Path(__file__).parents[2]
MARKUP = ROOT / "tests" / "report" / "markup_name.toml"
#: A short filter run keeps the review within a second; the page's parts are all there.
RUN = ("--duration", "2", "--rate", "20", "--suggest", "depth")


def _tool():
    """tools/report_screenshot.py, which drives the same browser the same way (its CHROMIUM_FLAGS)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("observa_report_screenshot", ROOT / "tools" / "report_screenshot.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


CHROMIUM_FLAGS = _tool().CHROMIUM_FLAGS


@pytest.fixture(scope="session")
def review(tmp_path_factory):
    """``(data, page)``: ``observa report`` of the markup-named layout, its
    ``--json`` and the path of its page, made by one run."""
    page = tmp_path_factory.mktemp("review") / "review.html"
    result = run_cli("report", str(MARKUP), "-o", str(page), "--json", *RUN, env={"SOURCE_DATE_EPOCH": "1700000000"})
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout), page


def chromium_path() -> str | None:
    """Debian's chromium (.ci/run installs it where missing), else one on PATH."""
    if Path("/usr/bin/chromium").is_file():
        return "/usr/bin/chromium"
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="session")
def browser(tmp_path_factory):
    """A headless Chromium driven by Playwright, with a fresh profile; one per
    test session (a worker of the parallel suite), closed at its end."""
    path = chromium_path()
    if path is None:
        pytest.skip("no Chromium to test the report in: install Debian's chromium (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(str(tmp_path_factory.mktemp("chromium-profile")),
                                                       executable_path=path, headless=True, args=list(CHROMIUM_FLAGS),
                                                       viewport={"width": 1200, "height": 900})  # fmt: skip
        # a page with Plotly's 3-D takes about a second of browser time; on a machine shared with other
        # work it can take a minute of wall time: not a timed test
        context.set_default_timeout(180_000)
        try:
            yield context
        finally:
            context.close()
