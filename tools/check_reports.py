"""The suite's browser test over the report of every bundled layout and example.

    python tools/check_reports.py                # the layouts under layouts/ and examples/ci
    python tools/check_reports.py layouts/auv.toml

For each layout: ``observa report LAYOUT -o PAGE --duration 5 --rate 20``
(``--motion still`` where a sensor holds only at rest is the command's own
default), then the assertions of ``tests/report/test_browser.py`` on the
page in headless Chromium: every request refused unless file:, data: or
blob:, no console or page error, no dialog, the 3-D canvas drawn (the
body frame's red, green and blue with every SVG layer hidden), one verdict
table per view equal to ``observa rank --view V --json``.  One line per
layout; exit 1 when one fails.  The suite runs the same test on one
layout with every part of the page (``tests/report/markup_name.toml``) and
the check page of all of these; this runs the whole set (a page with
Plotly's 3-D costs about a second of browser time, too long for the
suite's budget twenty times over).
"""

from __future__ import annotations

import importlib.util
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))


def _load(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def main(argv: list) -> int:
    from playwright.sync_api import Error as PlaywrightError
    from playwright.sync_api import sync_playwright

    from helpers import run_cli

    test = _load("observa_browser_test", ROOT / "tests" / "report" / "test_browser.py")
    flags = _load("observa_report_screenshot", ROOT / "tools" / "report_screenshot.py").CHROMIUM_FLAGS
    from observa.cli.check import gather  # files with a sensors array, as observa check reads folders

    layouts = [Path(a) for a in gather(tuple(argv) or (str(ROOT / "layouts"), str(ROOT / "examples" / "ci")))[0]]
    failed = 0
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        browser = p.chromium.launch_persistent_context(str(Path(tmp) / "profile"), executable_path="/usr/bin/chromium",
                                                       headless=True, args=list(flags),
                                                       viewport={"width": 1200, "height": 900})  # fmt: skip
        browser.set_default_timeout(180_000)  # wall time on a shared machine, not a timed check
        for k, path in enumerate(layouts):
            name = path.relative_to(ROOT) if path.is_absolute() else path
            page_path = Path(tmp) / f"review{k}.html"
            start = time.perf_counter()
            try:
                made = run_cli("report", str(path), "-o", str(page_path), "--duration", "5", "--rate", "20")
                assert made.returncode == 0, made.stderr
                seen = test.visit(browser, page_path)
                test.assert_clean(seen)
                seen.page.add_style_tag(content="#layout3d svg { visibility: hidden !important; }")
                shot = seen.page.locator("#layout3d").screenshot()
                for rgb in ((214, 39, 40), (44, 160, 44), (31, 119, 180)):
                    assert test.colour_pixels(shot, rgb) > 30, f"the 3-D view lacks {rgb}"
                found = {t["view"]: t["rows"] for t in test.tables(seen.page)}
                assert sorted(found) == ["dynamic", "emission", "local"], sorted(found)
                for view, rows in found.items():
                    assert rows == test.rank_verdicts(str(path), view), f"{view} view differs from rank --json"
                seen.page.close()
                size = page_path.stat().st_size
                print(f"pass  {name}  ({time.perf_counter() - start:.1f} s, {size:,} B)")
            except (AssertionError, PlaywrightError) as exc:
                failed += 1
                print(f"FAIL  {name}: {str(exc).splitlines()[0] if str(exc) else 'assertion'}")
        browser.close()
    print(f"{len(layouts) - failed} of {len(layouts)} reports pass the browser test")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
