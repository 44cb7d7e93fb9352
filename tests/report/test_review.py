"""``observa report`` without a browser: its JSON and each part's schema,
the parts equal to the commands that own them, the geometry's physics, what
each sensor brings, bad input, a missing extra, the picture."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import layout, run_cli, validator

#: The tests of the review fixture run with the browser tests on one worker: it is made once.
#: The others run on any worker (a group is one worker's serial floor of the suite's time).
with_the_browser = pytest.mark.xdist_group("report")
ROOT = Path(__file__).parents[2]
MARKUP = ROOT / "tests" / "report" / "markup_name.toml"
DEPTH3_BOX = str(ROOT / "layouts" / "depth3_box.toml")


def valid(command: str, data: dict) -> None:
    errors = [f"{list(e.absolute_path)}: {e.message[:160]}" for e in validator(command).iter_errors(data)]
    assert not errors, errors[:5]


def rank_json(*args: str) -> dict:
    result = run_cli("rank", *args, "--json")
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


@with_the_browser
def test_the_report_json_is_each_commands_json(review):
    """By construction: the views are ``rank --sigma --json``, key for key;
    every part follows its own command's schema."""
    data, _ = review
    valid("report", data)
    assert data["layout"] == "<img src=x onerror=alert(1)>" and len(data["made"]["sha256"]) == 64
    assert data["made"]["date"] == "2023-11-14T22:13:20+00:00"  # SOURCE_DATE_EPOCH 1700000000
    assert data["made"]["command"].startswith("observa report ") and "--suggest depth" in data["made"]["command"]
    for view in ("emission", "local", "dynamic"):
        assert data["views"][view] == rank_json(str(MARKUP), "--view", view, "--sigma"), view
        valid("rank", data["views"][view])
    for part, command in (("spare", "minimum"), ("deps", "deps"), ("sigma", "sigma"), ("verify", "verify"),
                          ("suggestion", "suggest")):  # fmt: skip
        valid(command, data[part])
    valid("check", {"passed": data["check"]["passed"], "layouts": [data["check"]], "against": None, "unchanged": [],
                    "deleted": [], "tolerance": 0.1})  # fmt: skip
    assert data["check"]["single_points_of_failure"] == ["mag"]  # nothing else knows yaw
    assert len(data["sigma"]["times"]) <= 100 and data["sigma"]["times"][-1] == data["sigma"]["duration"]
    assert len(data["verify_series"]["times"]) <= 120
    assert data["suggestion"]["asked"] == "depth" and [s["type"] for s in data["geometry"]["added"]] == ["depth"]


@with_the_browser
def test_the_geometry_is_where_the_sensors_read(review):
    """A DVL looking down (rolled 180°) with four Janus beams at 30°: each
    beam points 30° off straight down, the four at azimuths 90° apart, so
    that they sum to 4 cos 30° straight down; a range's beacon is a world point."""
    data, _ = review
    parts = {s["name"]: s for s in data["geometry"]["sensors"]}
    beams = np.array([parts[f"dvl_b{k}"]["axes"][0]["direction"] for k in range(1, 5)])
    assert {parts[f"dvl_b{k}"]["table"] for k in range(1, 5)} == {"dvl"}
    np.testing.assert_allclose(beams[:, 2], -np.cos(np.radians(30)), atol=1e-12)
    np.testing.assert_allclose(beams.sum(axis=0), [0, 0, -4 * np.cos(np.radians(30))], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(beams[:, :2], axis=1), np.sin(np.radians(30)), atol=1e-12)
    assert parts["modem"]["world"] == [{"key": "beacon", "point": [1.0, 0.5, -2.0]}]
    assert not parts["mag"]["placed"] and parts["mag"]["position"] == [0.0, 0.0, 0.0]
    assert data["geometry"]["box"] == {"min": [-0.5, -0.2, -0.15], "max": [0.5, 0.2, 0.15]}


def test_what_each_sensor_brings_agrees_with_check():
    """A gyroscope, a magnetometer and three depth sensors not on one line.
    Three heights fix a plane: p_z, roll and pitch; the field's direction in
    the body then fixes yaw; the gyroscope alone reads the rates.  Losing one
    depth sensor loses nothing in the local view (two heights and the
    field's two directions still make four equations for p_z and the three
    angles); losing the magnetometer loses yaw: the one single point of
    failure check names."""
    from observa.analysis.review import review

    depths = [{"type": "depth", "name": f"d{k}", "position": p} for k, p in
              enumerate(([0.5, 0, 0], [-0.5, 0.3, 0], [-0.5, -0.3, 0]), 1)]  # fmt: skip
    lay = layout({"type": "gyroscope", "name": "g"}, {"type": "magnetometer", "name": "m"}, *depths,
                 requirements={"observable": ["p_z", "yaw"], "redundancy": 1})  # fmt: skip
    r = review(lay, duration=0)
    assert r.views["local"].observable == ("p_z", "roll", "pitch", "yaw", "w_x", "w_y", "w_z")
    lost = {b.name: b.lost["local"] for b in r.brought}
    assert lost == {"g": ("w_x", "w_y", "w_z"), "m": ("yaw",), "d1": (), "d2": (), "d3": ()}
    assert r.check.single_points_of_failure == ("m",)
    assert r.bound is None and r.verify is None  # no duration, no simulation


def test_bad_input_exits_2_naming_it_and_writes_nothing(tmp_path):
    out = tmp_path / "page.html"
    cases = [
        (("report", str(MARKUP), "-o", str(tmp_path / "no" / "page.html")), "-o "),
        (("report", str(MARKUP), "-o", str(tmp_path)), "is a folder"),
        (("report", str(ROOT / "tests" / "bad_layouts" / "many_problems.toml"), "-o", str(out)), "gravty: unknown key"),
        (("report", str(MARKUP), "-o", str(out), "--duration", "0.05"), "--duration 0.05 at --rate 100"),
        (("report", str(ROOT / "layouts" / "gyroscope_zero_rate.toml"), "-o", str(out), "--motion", "excite"),
         "--motion excite: sensor calibration holds only at rest"),
        (("report", str(ROOT / "layouts" / "robosub.toml"), "-o", str(out), "--suggest", "depth"),
         "/robosub.toml: [mounting]: placing a depth needs a box"),
        (("report", str(MARKUP)), "give -o FILE.html"),
        (("report", str(MARKUP), "--png", str(tmp_path / "no" / "p.png")), "--png "),
        (("report", str(MARKUP), "--png", str(tmp_path / "p.png"), "--duration", "5"),
         "--duration: the page's simulation; --png alone draws the layout"),
        (("report", str(MARKUP), "-o", str(out), "--duration", "0", "--motion", "tumble"),
         "--motion: the trajectory of a simulation, and --duration 0 runs none"),
    ]
    for args, words in cases:
        result = run_cli(*args)
        assert (result.returncode, result.stdout) == (2, ""), (args, result.stderr)
        assert words in result.stderr and "Traceback" not in result.stderr, (args, result.stderr)
    assert list(tmp_path.iterdir()) == []


def test_a_write_that_fails_midway_leaves_no_file(tmp_path, monkeypatch):
    """Written through a temporary file renamed onto the target: a disk that
    fills up halfway leaves neither a half page nor the temporary file, and
    an older page as it was."""
    out = tmp_path / "page.html"
    out.write_text("the page of yesterday")

    def full_disk(self, text, *args, **kwargs):
        with open(self, "w") as fh:
            fh.write(text[:1000])
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "write_text", full_disk)
    result = run_cli("report", DEPTH3_BOX, "-o", str(out), "--duration", "0")
    assert result.returncode == 2
    assert result.stderr == f"observa: error: -o {out}: cannot write it (No space left on device)\n"
    assert [p.name for p in tmp_path.iterdir()] == ["page.html"] and out.read_text() == "the page of yesterday"


def test_a_missing_extra_is_named(tmp_path, monkeypatch):
    """plotly hidden: the page cannot be made, and the message names the
    extra; check's page needs only Jinja2, so it is still made."""
    monkeypatch.setitem(sys.modules, "plotly", None)
    result = run_cli("report", DEPTH3_BOX, "-o", str(tmp_path / "page.html"))
    assert result.returncode == 2 and "observa-sensors[report]" in result.stderr and "plotly is missing" in result.stderr
    page = tmp_path / "check.html"
    assert run_cli("check", DEPTH3_BOX, "--require", "p_z", "--format", "html", "-o", str(page)).returncode == 0
    assert "<table class=\"verdicts\" data-view=\"local\"" in page.read_text()
    monkeypatch.setitem(sys.modules, "jinja2", None)
    result = run_cli("check", DEPTH3_BOX, "--require", "p_z", "--format", "html")
    assert (result.returncode, result.stdout) == (2, "")
    assert result.stderr.startswith("observa: error: --format html needs jinja2") and "[report]" in result.stderr
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    result = run_cli("report", DEPTH3_BOX, "--png", str(tmp_path / "p.png"))
    assert result.returncode == 2 and f"--png {tmp_path / 'p.png'}: needs matplotlib" in result.stderr


def test_the_picture_and_open(tmp_path, monkeypatch):
    """``--png``: the three views as a PNG; ``--open``: the written page in
    the browser, by its file URL; the same inputs and date, the same bytes."""
    import webbrowser

    opened = []
    monkeypatch.setattr(webbrowser, "open", opened.append)
    picture, page = tmp_path / "layout.png", tmp_path / "page.html"
    env = {"SOURCE_DATE_EPOCH": "1700000000"}
    result = run_cli("report", DEPTH3_BOX, "--png", str(picture), "-o", str(page), "--duration", "0", "--open", env=env)
    assert result.returncode == 0, result.stderr
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and picture.stat().st_size > 10_000
    assert opened == [page.resolve().as_uri()]
    first = page.read_bytes()
    assert run_cli("report", DEPTH3_BOX, "-o", str(page), "--duration", "0", env=env).returncode == 0
    assert page.read_bytes() == first.replace(b" --png " + str(picture).encode(), b"").replace(b" --open", b"")
    assert first.count(b"<script>") == 2  # plotly.js once, and the 3-D view's own call
    assert len(first) <= 5_000_000
