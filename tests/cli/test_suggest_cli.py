"""``observa suggest`` on the command line: the answer, --write, --json, bad input."""

from __future__ import annotations

import json
from pathlib import Path

from helpers import run_cli
from observa.layout import load_layout

ROOT = Path(__file__).parents[2]
BOX = str(ROOT / "layouts" / "depth3_box.toml")


def test_write_round_trips_and_keeps_comments(tmp_path):
    new = tmp_path / "new.toml"
    r = run_cli("suggest", BOX, "--add", "depth", "--view", "emission", "--json", "--write", str(new))
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["feasible"] and len(data["added"]) == 1 and data["after"]["rank"] == 4
    text = new.read_text()
    assert "# Three depth sensors lie in a plane" in text and "[mounting]" in text
    lay = load_layout(new)
    assert lay.sensors[-1].name == data["added"][0]["name"]
    assert list(lay.sensors[-1].position) == data["added"][0]["position"]
    again = json.loads(run_cli("rank", str(new), "--json").stdout)
    assert again["rank"] == data["after"]["rank"] and set(data["targets"]) <= set(again["observable"])


def test_the_answer_comes_first_and_fits():
    r = run_cli("suggest", BOX, "--add", "depth", "--view", "emission", env={"COLUMNS": "80"})
    lines = r.stdout.splitlines()
    assert r.returncode == 0 and lines[0].startswith("Add one depth sensor")
    assert all(len(line) <= 80 for line in lines)
    assert "the best one of the candidates: every one of the 350 candidates tried" in r.stdout


def test_gyroscopes_are_told_what_helps():
    r = run_cli("suggest", str(ROOT / "layouts" / "gyroscopes_bias.toml"), "--target", "yaw", "--add", "gyroscope")
    assert r.returncode == 0
    assert "yaw: no number of gyroscopes helps" in r.stdout and "magnetometer" in r.stdout


def test_bad_input_exits_2_with_the_option_named():
    cases = [
        (("--target", "yaww"), "--target 'yaww': not a state of this view; did you mean 'yaw'?"),
        (("--add", "dept"), "--add: unknown sensor type 'dept'; did you mean 'depth'?"),
        (("--add", "depth=0"), "--add depth=0: add at least 1 sensor"),
    ]
    for args, message in cases:
        r = run_cli("suggest", BOX, *args)
        assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    r = run_cli("suggest", str(ROOT / "layouts" / "depth3.toml"), "--add", "depth", "--view", "emission")
    assert r.returncode == 2 and "depth3.toml: [mounting]" in r.stderr
