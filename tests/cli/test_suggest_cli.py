"""``observa suggest`` on the command line: the answer, --write, --json, bad input."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import pytest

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
    quiet = run_cli("suggest", BOX, "--add", "depth", "--view", "emission", "--quiet", env={"COLUMNS": "200"})
    assert quiet.stdout == ("Add one depth sensor for R31, R32, R33, p_z: depth_new1 at (0.500, -0.300, 0.200) m; the "
                            "best of the candidates\n")


def test_gyroscopes_are_told_what_helps():
    r = run_cli("suggest", str(ROOT / "layouts" / "gyroscopes_bias.toml"), "--target", "yaw", "--add", "gyroscope",
                env={"COLUMNS": "80"})  # fmt: skip
    assert r.returncode == 0 and all(len(line) <= 80 for line in r.stdout.splitlines()) and "…" not in r.stdout
    assert "yaw: no number of gyroscopes helps" in r.stdout and "magnetometer" in r.stdout
    # any kind: the ones that help all need a position, and there is no [mounting] to put them in
    r = run_cli("suggest", str(ROOT / "layouts" / "gyroscopes_bias.toml"), "--target", "yaw", "--json")
    data = json.loads(r.stdout)
    assert r.returncode == 0 and data["feasible"] and data["needs_mounting"] and data["added"] == []
    assert data["helpful_types"][0] == "landmark"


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


def test_duration_reads_the_bound_over_time_and_the_written_layout_gives_it(tmp_path):
    new = tmp_path / "new.toml"
    answers = {}
    for motion in ("excite", "still"):
        r = run_cli("suggest", BOX, "--add", "depth", "--duration", "2", "--motion", motion, "--json",
                    "--write", str(new))  # fmt: skip
        data = answers[motion] = json.loads(r.stdout)
        assert data["sigma_over"] == "duration" and data["targets"] == ["p_z", "roll", "pitch"]
        # before: what `observa sigma` says of the layout; after: of the written one
        for path, key in ((BOX, "before"), (str(new), "after")):
            bound = json.loads(run_cli("sigma", path, "--duration", "2", "--motion", motion, "--json").stdout)
            for t in data["targets"]:
                assert data[key]["sigma"][t] == pytest.approx(bound["sigma"][t][-1], rel=1e-9), (motion, key, t)
        assert all(data["after"]["sigma"][t] < data["before"]["sigma"][t] for t in data["targets"])
    # the motion is what the bound runs along: at rest, another answer
    assert answers["still"]["before"] != answers["excite"]["before"]
    assert answers["still"]["added"][0]["position"] != answers["excite"]["added"][0]["position"]


def test_each_criterion_wins_on_its_own_measure():
    got = {}
    for criterion in ("d", "a", "e"):
        r = run_cli("suggest", BOX, "--add", "accelerometer", "--criterion", criterion, "--json")
        data = got[criterion] = json.loads(r.stdout)
        assert r.returncode == 0 and len(data["added"]) == 3 and data["criterion"] == criterion
    var = {c: [s * s for s in d["after"]["sigma"].values()] for c, d in got.items()}  # the view's own σ
    assert -got["a"]["criterion_after"] == pytest.approx(sum(var["a"]), rel=1e-4)
    assert -got["e"]["criterion_after"] == pytest.approx(max(var["e"]), rel=1e-4)
    assert sum(var["a"]) < min(sum(var["d"]), sum(var["e"]))
    assert max(var["e"]) < min(max(var["d"]), max(var["a"]))
    assert got["d"]["bound_method"] == "relaxation" and 0 < got["d"]["bound_gap"] <= 1
    assert got["a"]["bound_gap"] is None  # the relaxation bounds log det only


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_progress_bar_on_a_terminal_never_with_json_or_quiet(monkeypatch):
    from observa.cli import main
    from observa.render import suggest as render

    monkeypatch.setattr(render, "AFTER", 0.0)  # draw at once (a real search waits a second)
    for extra, drawn in (((), True), (("--json",), False), (("--quiet",), False)):
        err, out = Terminal(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), pytest.raises(SystemExit) as done:
            main(["suggest", BOX, "--add", "depth", "--view", "emission", *extra])
        assert done.value.code in (0, None)
        assert ("observa suggest: what depth sensors reach" in err.getvalue()) == drawn, extra
        assert "observa suggest:" not in out.getvalue()
    assert render.progress_for(io.StringIO()) is None  # a pipe or a log: no bar
    bar = render.SearchBar(None, after=60.0)
    bar("rows", 0.5)
    assert bar.bar is None  # a short search draws nothing


def test_targets_already_observable_get_nothing_added():
    r = run_cli("suggest", str(ROOT / "layouts" / "depth4.toml"), "--target", "p_z", "--json")
    data = json.loads(r.stdout)
    assert r.returncode == 0 and data["feasible"] and data["added"] == [] and data["after"] is None
    quiet = run_cli("suggest", str(ROOT / "layouts" / "depth4.toml"), "--target", "p_z", "--quiet")
    assert "nothing to add: p_z already observable" in quiet.stdout


def test_a_kind_that_cannot_reach_the_targets_is_said_first():
    gyros = str(ROOT / "layouts" / "gyroscopes_bias.toml")
    r = run_cli("suggest", gyros, "--target", "yaw", "--add", "gyroscope", env={"COLUMNS": "200"})
    first = r.stdout.splitlines()[0]
    assert r.returncode == 0 and "no number of gyroscopes can make yaw observable" in first
