"""``observa check`` on 50 layouts in one call against 50 separate
``observa rank`` calls, whole process each, in the same run (target >= 10x).

The 50 layouts are copies of the bundled layouts and examples/ci, each with
its own name and a [requirements] table (local view: roll and pitch
observable, redundancy 1; the examples keep their own), written to a
temporary folder.  The baseline is what a CI script would do without
``check``: ``observa rank FILE --view local --json`` once per layout.

    python bench/bench_check.py [--count 50]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from common import observa_cmd, timed  # noqa: E402

ROOT = Path(__file__).parents[1]
REQUIREMENTS = '\n[requirements]\nview = "local"\nobservable = ["roll", "pitch"]\nredundancy = 1\n'


def write_layouts(folder: Path, count: int) -> list[Path]:
    sources = sorted((ROOT / "layouts").glob("*.toml")) + sorted((ROOT / "examples" / "ci").glob("*.toml"))
    sources = [s for s in sources if "urdf" not in s.read_text()]  # a URDF is found beside its layout
    out = []
    for k in range(count):
        src = sources[k % len(sources)]
        text = src.read_text()
        if "[requirements]" not in text:
            text += REQUIREMENTS
        head, sep, rest = text.partition("\n[")  # the top-level keys come before the first table
        head = "\n".join(line for line in head.splitlines() if not line.startswith("name ="))
        path = folder / f"layout_{k:02d}.toml"
        path.write_text(f'name = "variant {k} of {src.stem}"\n{head}{sep}{rest}')
        out.append(path)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=50)
    args = parser.parse_args()
    cmd = observa_cmd()
    env = dict(os.environ, NO_COLOR="1")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        paths = write_layouts(folder, args.count)
        timed(cmd + ["rank", str(paths[0]), "--view", "local"], folder, env)  # warm the compile caches
        start = time.perf_counter()
        for p in paths:
            timed(cmd + ["rank", str(p), "--view", "local", "--json"], folder, env)
        separate = time.perf_counter() - start
        import subprocess

        start = time.perf_counter()
        done = subprocess.run(cmd + ["check", str(folder), "--format", "json"], capture_output=True, text=True,
                              cwd=folder, env=env)  # fmt: skip
        one = time.perf_counter() - start
        assert done.returncode in (0, 1), done.stderr
        import json

        data = json.loads(done.stdout)
        judged = len(data["layouts"])
        failed = sum(not d["passed"] for d in data["layouts"])
    print(f"{args.count} layouts: {args.count} x observa rank --view local: {separate:.2f} s; "
          f"one observa check: {one:.2f} s ({judged} judged, {failed} failing, redundancy 1 on each)")
    print(f"ratio: {separate / one:.1f}x (target >= 10x)")


if __name__ == "__main__":
    main()
