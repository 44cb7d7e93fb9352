"""Every command's human output fits an 80-column terminal: no line wider
than 80 and no ``…`` (a cut number or name), on every bundled layout.

Markdown and CSV are the exceptions by definition: a table row or a record is
one line, meant for a file (their content is checked whole instead).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from helpers import run_cli

ROOT = Path(__file__).parents[2]
LAYOUTS = sorted(str(p) for p in (ROOT / "layouts").glob("*.toml"))
VERIFIED = [str(ROOT / "layouts" / f"{name}.toml") for name in ("robosub", "gyroscopes_bias")]
WIDTH = 80


def fits(*args, code=(0,)) -> str:
    result = run_cli(*args, env={"COLUMNS": str(WIDTH)})
    assert result.returncode in code, result.stderr
    lines = result.stdout.splitlines()
    assert lines, args
    wide = [(len(line), line) for line in lines if len(line) > WIDTH]
    assert not wide, (args, wide[:3])
    assert "…" not in result.stdout, (args, [line for line in lines if "…" in line][:3])
    return result.stdout


@pytest.mark.parametrize("layout", LAYOUTS, ids=lambda p: Path(p).stem)
def test_every_layout_command_fits(layout):
    for view in ("emission", "local", "dynamic"):
        fits("rank", layout, "--view", view)
        fits("rank", layout, "--view", view, "-v")
        fits("deps", layout, "--view", view, "-v")
    fits("minimum", layout)
    fits("minimum", layout, "--view", "dynamic", "-v")
    fits("matrix", layout)
    fits("matrix", layout, "--latex")


@pytest.mark.parametrize("layout", LAYOUTS, ids=lambda p: Path(p).stem)
def test_markdown_and_csv_keep_every_entry(layout):
    md = run_cli("matrix", layout, "--markdown", env={"COLUMNS": str(WIDTH)}).stdout.splitlines()
    csv = run_cli("matrix", layout, "--csv", env={"COLUMNS": str(WIDTH)}).stdout.splitlines()
    assert len(md) == len(csv) + 1  # the Markdown rule under the header
    states = csv[0].split(",")[1:]
    assert md[0] == "| measurement | " + " | ".join(states) + " |"
    assert "…" not in "".join(md + csv)


def test_types_sensors_and_schema_fit():
    for kind in ("accelerometer", "depth", "gyroscope"):
        fits("minimum", kind, "-v")
    fits("minimum", "gyroscope", "--with", "bias=true")
    fits("sensors")
    fits("schema", "--list")
    for command in ("rank", "verify"):
        out = run_cli("schema", command, env={"COLUMNS": str(WIDTH)}).stdout
        assert out.startswith("{") and "…" not in out  # JSON: one string a line, never cut


@pytest.mark.parametrize("layout", VERIFIED, ids=lambda p: Path(p).stem)
def test_verify_fits(layout):
    out = fits("verify", layout, "--duration", "1", "--rate", "50", "-v", code=(0, 1))
    assert "unit" in out and ("deg" in out)  # angles shown in degrees, with their unit


def test_check_fits():
    fits("check", str(ROOT / "examples" / "ci"), code=(1,))
    for view in ("local", "dynamic"):  # every bundled layout, held to an attitude
        fits("check", str(ROOT / "layouts"), "--require", "p_z,roll,pitch,yaw", "--view", view, code=(1,))


MOUNTED = [p for p in LAYOUTS if "[mounting]" in Path(p).read_text(encoding="utf-8")]


@pytest.mark.parametrize("layout", MOUNTED, ids=lambda p: Path(p).stem)
def test_suggest_fits(layout):
    # single-axis parts: the widest table (positions and mounting rotations)
    fits("suggest", layout, "--add", "accelerometer=9", "--with", "axes=['x']", "--step", "0.25")
    fits("suggest", layout, "--remove", "1")


def test_suggest_removals_fit():  # the sentences: tests/cli/test_suggest_cli.py, at 80 columns
    fits("suggest", str(ROOT / "layouts" / "robosub.toml"), "--remove", "2")

def test_matrix_formats_refuse_each_other():
    result = run_cli("matrix", LAYOUTS[0], "--latex", "--markdown")
    assert result.returncode == 2 and "--latex and --markdown: choose one output format" in result.stderr
