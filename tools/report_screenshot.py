"""The screenshots of ``observa report`` in the docs, made in a real browser.

    python tools/report_screenshot.py            # docs/report.png and docs/report-small.png
    python tools/report_screenshot.py --layout layouts/auv.toml --out /tmp/shot.png

Runs ``observa report`` on the layout (a 20 s filter run, the date fixed so
that the page is the same each time), opens the page in headless Chromium
through Playwright (Debian's ``/usr/bin/chromium``, the flags below: the
suite drives it the same way), and saves the top of the page, the header
and the 3-D view, as ``docs/report.png``, and the 3-D view alone, 640
pixels wide, as ``docs/report-small.png`` for the README.  Not part of the
installed package.
"""

from __future__ import annotations

import argparse
import io
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: Flags that let Debian's chromium run headless on a closed network: no sandbox (containers), no
#: GPU (WebGL in software), nothing that phones home (QUIC, sync, component updates, first run).
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync")  # fmt: skip
CHROMIUM = "/usr/bin/chromium"


def page_of(layout: str, folder: Path) -> Path:
    page = folder / "review.html"
    subprocess.run([sys.executable, "-m", "observa", "report", layout, "-o", str(page), "--duration", "20"],
                   cwd=ROOT, check=True, env={"SOURCE_DATE_EPOCH": "1765000000", "PATH": "/usr/bin:/bin",
                                              "PYTHONPATH": str(ROOT)})  # fmt: skip
    return page


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--layout", default="layouts/robosub.toml")
    parser.add_argument("--out", default=str(ROOT / "docs" / "report.png"))
    parser.add_argument("--small", default=str(ROOT / "docs" / "report-small.png"))
    args = parser.parse_args()
    from PIL import Image
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        page_path = page_of(args.layout, Path(tmp))
        with sync_playwright() as p:
            browser = p.chromium.launch_persistent_context(str(Path(tmp) / "profile"), executable_path=CHROMIUM,
                                                           headless=True, args=list(CHROMIUM_FLAGS),
                                                           viewport={"width": 1100, "height": 900})  # fmt: skip
            page = browser.new_page()
            page.route("**/*", lambda r: r.continue_() if r.request.url.startswith("file:") else r.abort())
            page.goto(page_path.as_uri())
            box = page.locator("#layout3d").bounding_box()
            top = page.screenshot(clip={"x": 0, "y": 0, "width": 1100, "height": box["y"] + box["height"] + 10})
            scene = page.locator("#layout3d").screenshot()
            browser.close()
    Image.open(io.BytesIO(top)).save(args.out, optimize=True)
    small = Image.open(io.BytesIO(scene)).convert("RGB")
    small = small.resize((640, round(small.height * 640 / small.width)), Image.LANCZOS)
    small.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(args.small, optimize=True)
    for path in (args.out, args.small):
        print(f"{path}: {Path(path).stat().st_size:,} bytes")


if __name__ == "__main__":
    main()
