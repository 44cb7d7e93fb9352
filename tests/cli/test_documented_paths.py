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


@pytest.mark.parametrize("command", ["verify", "sigma"])
def test_noise_zero_is_refused_by_the_filter_with_its_reason(command, tmp_path):
    """A gyroscope of noise = 0 is an exact reading: the views take it as a
    constraint, a filter cannot weigh it (verify called w_y not learnt, or
    the filter 'diverged at 0.00 s')."""
    path = tmp_path / "exact.toml"
    path.write_text('[[sensors]]\ntype = "gyroscope"\nnoise = 0\n[[sensors]]\ntype = "magnetometer"\n', encoding="utf-8")
    done = run_cli(command, str(path), "--duration", "2", "--rate", "20")
    assert done.returncode == 2
    assert done.stderr.startswith(f"observa: error: {path}: gyroscope1: noise = 0 is an exact reading")
    assert run_cli("rank", str(path), "--view", "local", "--sigma").returncode == 0  # a constraint there


JANUS = ('[[sensors]]\ntype = "dvl"\nname = "dvl"\nposition = [0.3, 0.0, -0.2]\nbeams = { count = 4, janus = 30 }\n'
         '[[sensors]]\ntype = "gyroscope"\nname = "gyro"\n[[sensors]]\ntype = "depth"\nname = "depth"\nposition = [0, 0, 0]\n')


def test_a_dvl_with_beams_is_one_instrument_everywhere(tmp_path):
    """Four beams leave one instrument: no 'sitting at one point' (they
    must), minimum and suggest --remove count, keep or drop it whole (they
    named dvl_b4 spare and the beams one by one)."""
    path = tmp_path / "janus.toml"
    path.write_text(JANUS, encoding="utf-8")
    rank = run_cli("rank", str(path), "--view", "local", "--condition-time", "0")
    assert "sit at one point" not in rank.stdout
    spare = run_cli("minimum", str(path), "--quiet")
    assert "dvl_b" not in spare.stdout and spare.returncode == 0
    removal = run_cli("suggest", str(path), "--remove", "--json")
    names = [r["name"] for r in __import__("json").loads(removal.stdout)["removals"]]
    assert names.count("dvl") == 1 and not any(n.startswith("dvl_b") for n in names)
    two = tmp_path / "two.toml"
    two.write_text(JANUS.split("[[sensors]]\ntype = \"gyroscope\"")[0] + '[[sensors]]\ntype = "dvl"\nname = "dvl2"\n'
                   'position = [0.3, 0.0, -0.2]\n', encoding="utf-8")  # fmt: skip
    both = run_cli("rank", str(two), "--condition-time", "0", env={"COLUMNS": "200"})
    assert "the dvl sensors dvl, dvl2 sit at one point" in both.stdout  # two instruments at one point: said


def test_requirement_mistakes_all_at_once_with_the_near_miss_that_fits(tmp_path):
    """'depth' is a sensor type: the state it reads is p_z (the spelling's
    near miss was 'pitch'); check and suggest say every mistake, at its key."""
    path = tmp_path / "req.toml"
    path.write_text('[[sensors]]\ntype = "depth"\nposition = [0, 0, 0]\n[[sensors]]\ntype = "gyroscope"\n'
                    '[requirements]\nobservable = ["depth", "rol"]\nmax_sigma = { yaww = 1 }\n', encoding="utf-8")  # fmt: skip
    expected = [f"{path}: requirements.observable: 'depth' is not a state of the local view; did you mean 'p_z'? "
                "(a depth sensor reads it)",
                f"{path}: requirements.observable: 'rol' is not a state of the local view; did you mean 'roll'?"]  # fmt: skip
    check = run_cli("check", str(path))
    assert check.returncode == 2 and check.stderr.splitlines()[1:] == [
        *expected, f"{path}: requirements.max_sigma.yaww: not a state of the local view; did you mean 'yaw'?"]
    suggest = run_cli("suggest", str(path))  # it said "--target 'depth'", naming an option nobody gave
    assert suggest.returncode == 2 and suggest.stderr.splitlines()[1:] == expected
    view = tmp_path / "view.toml"
    view.write_text('[[sensors]]\ntype = "depth"\nposition = [0, 0, 0]\n[requirements]\nobservable = ["p_z"]\n'
                    'view = "dynamc"\ntier = "smooth_motion"\n', encoding="utf-8")  # fmt: skip
    refused = run_cli("check", str(view))
    assert "did you mean 'dynamic'" in refused.stderr and 'give view = "dynamic" too' not in refused.stderr


def test_suggest_judges_in_the_requirements_view(tmp_path):
    """Dead reckoning on a DVL: v_x, v_y observable over time (the dynamic
    view the requirements name), not at one instant.  suggest reads the
    requirements whole: it judges in their view, as check does."""
    path = tmp_path / "dvl.toml"
    path.write_text('[[sensors]]\ntype = "dvl"\nposition = [0.3, 0.0, -0.2]\n[[sensors]]\ntype = "gyroscope"\n'
                    '[[sensors]]\ntype = "magnetometer"\n[[sensors]]\ntype = "accelerometer"\nposition = [0, 0, 0]\n'
                    '[requirements]\nview = "dynamic"\nobservable = ["v_x", "v_y"]\nredundancy = 1\n', encoding="utf-8")  # fmt: skip
    import json

    data = json.loads(run_cli("suggest", str(path), "--remove", "--json").stdout)
    assert data["view"] == "dynamic" and data["targets"] == ["v_x", "v_y"]
    check = json.loads(run_cli("check", str(path), "--json").stdout)["layouts"][0]
    spofs = {f.split("losing ")[1].split()[0] for f in check["failures"] if "single point of failure" in f}
    assert spofs and not spofs & set(data["removable"])  # nothing check calls a single point of failure


def test_bundled_layouts_by_bare_name_from_any_folder(tmp_path, monkeypatch):
    """observa examples lists what ships; observa rank robosub reads the
    bundled file from a folder that has none, and says which file."""
    import json

    monkeypatch.chdir(tmp_path)
    listed = json.loads(run_cli("examples", "--json").stdout)["examples"]
    assert {"robosub", "auv", "urdf/imu_dvl"} <= {e["name"] for e in listed}
    assert all("sweeps" not in e["name"] for e in listed)  # a sweep spec is not a layout
    done = run_cli("rank", "robosub", "--quiet")
    assert done.returncode == 0 and done.stdout.startswith("Palouse RoboSub: rank 22 of 28")
    assert done.stderr == f"observa: note: robosub is the bundled layout {LAYOUTS / 'robosub.toml'}\n"
    assert run_cli("minimum", "depth4", "--quiet").returncode == 0
    assert run_cli("check", "robosub", "--require", "p_z").returncode == 0
    assert run_cli("rank", "robosubb").stderr == "observa: error: robosubb: no such file\n"
    (tmp_path / "robosub").write_text('[[sensors]]\ntype = "gyroscope"\n', encoding="utf-8")
    mine = run_cli("rank", "robosub", "--quiet")  # a file of that name is the user's: read, no note
    assert mine.stderr == "" and "rank 3 of 3" in mine.stdout  # its gyroscope, not the submarine


def test_the_package_ships_its_layouts(tmp_path):
    """setup.py's build puts layouts/ into the package as observa/layouts,
    where an installed observa finds them."""
    import subprocess
    import sys

    subprocess.run([sys.executable, "setup.py", "-q", "build_py", "-d", str(tmp_path), "egg_info", "-e", str(tmp_path)],
                   cwd=ROOT, check=True, capture_output=True)  # fmt: skip
    shipped = tmp_path / "observa" / "layouts"
    assert (shipped / "robosub.toml").read_bytes() == (LAYOUTS / "robosub.toml").read_bytes()
    assert (shipped / "urdf" / "robot.urdf").is_file() and (tmp_path / "observa" / "report" / "schemas").is_dir()
