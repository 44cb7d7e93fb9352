"""Issue 18's "every documented path works": each path a newcomer takes
that failed before, with what it must do now."""

from __future__ import annotations

from pathlib import Path

import pytest

from helpers import run_cli

ROOT = Path(__file__).parents[2]
LAYOUTS = ROOT / "layouts"


def test_rank_sigma_in_the_default_view_answers():
    """The first σ command anyone types exited 70 (the emission report has no window)."""
    done = run_cli("rank", str(LAYOUTS / "robosub.toml"), "--sigma", env={"COLUMNS": "80"})
    assert done.returncode == 0, done.stderr
    assert "predicted σ from one set of readings" in done.stdout


def sigma_cells(text: str) -> list:
    """The σ column of rank --sigma's table (its second cell, each row)."""
    table = text[text.index("predicted σ"):]
    rows = [line for line in table.splitlines() if line.startswith("│") and line.count("│") == 4]
    return [row.split("│")[2].strip() for row in rows]


@pytest.mark.parametrize("view", ["emission", "local"])
def test_rank_sigma_never_cuts_the_number_at_80_columns(view):
    """ground_robot's combinations are longer than the terminal: the state
    column wraps, the σ column keeps every digit (it showed '…')."""
    done = run_cli("rank", str(LAYOUTS / "ground_robot.toml"), "--view", view, "--sigma", env={"COLUMNS": "80"})
    assert done.returncode == 0
    cells = [c for c in sigma_cells(done.stdout) if c not in ("", "σ")]
    assert cells and all("…" not in c and float(c) > 0 for c in cells), cells
    assert max(len(line) for line in done.stdout.splitlines()) <= 80


def test_a_state_observable_in_name_only_is_said_to_be(tmp_path):
    """Three depth sensors half a millimetre apart (1 cm noise): roll and
    pitch are observable, with σ ≈ 0.01 / 5e-4 rad ≈ 1,100°."""
    path = tmp_path / "close.toml"
    path.write_text("".join(f'[[sensors]]\ntype = "depth"\nname = "d{i}"\nposition = {p}\nnoise = 0.01\n'
                            for i, p in enumerate(([0, 0, 0], [5e-4, 0, 0], [0, 5e-4, 0]))), encoding="utf-8")  # fmt: skip
    done = run_cli("rank", str(path), "--view", "local", "--sigma", env={"COLUMNS": "80"})
    assert done.returncode == 0, done.stderr
    said = " ".join(done.stdout.split())
    assert "observable in name only" in said and "roll, pitch" in said
    plain = run_cli("rank", str(LAYOUTS / "depth4.toml"), "--view", "local", "--sigma")
    assert "in name only" not in plain.stdout  # 0.5 m apart: roll and pitch to about a degree
