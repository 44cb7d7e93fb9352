"""The command line: exit codes, JSON contract, fast --help, colour rules."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import run_cli

ROOT = Path(__file__).parents[2]
ROBOSUB = str(ROOT / "layouts" / "robosub.toml")


def test_rank_json_contract():
    result = run_cli("rank", ROBOSUB, "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    for key in ("view", "states", "measurements", "rank", "generic_rank", "observable",
                "confounded", "unseen", "directions", "combinations"):  # fmt: skip
        assert key in data
    assert (data["view"], data["rank"], data["generic_rank"]) == ("emission", 22, 22)
    assert data["confounded"] == [["w_x", "b_gyro_y"], ["w_y", "b_gyro_x"], ["w_z", "b_gyro_z"]]
    assert data["unseen"] == ["R11", "R12", "R13"]
    assert len(data["directions"]) == 28 - 22
    assert data["groups"][1]["combinations_text"] == ["w_y + b_gyro_x"]


def test_centripetal_override_and_other_model():
    lay = str(ROOT / "layouts" / "accelerometers3_diagonal.toml")
    full = json.loads(run_cli("rank", lay, "--json", "--centripetal", "full").stdout)
    assert (full["centripetal"], full["rank"], len(full["states"])) == ("full", 9, 21)
    assert full["other_model"] == {"centripetal": "diagonal", "states": 18, "rank": 9, "generic_rank": 9}


def test_rank_human_output_names_the_rank_kind():
    result = run_cli("rank", ROBOSUB)
    assert result.returncode == 0
    assert "rank 22 of 28 states at the layout's numbers" in result.stdout
    assert "generic rank 22" in result.stdout
    assert "│ confounded (group 2) │ w_y b_gyro_x" in result.stdout
    assert "group 2 moves unseen along: w_y − b_gyro_x" in result.stdout
    assert "\x1b[" not in result.stdout  # not a terminal: no colour


def test_quiet_and_degenerate_message():
    q = run_cli("rank", str(ROOT / "layouts" / "depth4_coplanar.toml"), "--quiet")
    assert q.stdout == "4 depth sensors, coplanar: rank 3 of 10 states at the layout's numbers; generic rank 4\n"
    full = run_cli("rank", str(ROOT / "layouts" / "depth4_coplanar.toml"))
    assert "degenerate placement: the layout's numbers lose 1 rank against the generic 4" in full.stdout


def test_colour_follows_no_color():
    forced = run_cli("rank", ROBOSUB, env={"FORCE_COLOR": "1", "TERM": "xterm-256color"})
    assert "\x1b[32m" in forced.stdout  # green "observable"
    plain = run_cli("rank", ROBOSUB, env={"FORCE_COLOR": "1", "NO_COLOR": "1", "TERM": "xterm-256color"})
    assert "\x1b[32m" not in plain.stdout


def test_unavailable_view_is_a_usage_error():
    result = run_cli("verify", ROBOSUB, "--view", "local")
    assert result.returncode == 2 and "Invalid value for '--view': 'local' is not 'dynamic'" in result.stderr
    at = run_cli("rank", ROBOSUB, "--at", "roll=3")
    assert (at.returncode, at.stderr) == (2, "observa: error: --at and --ambiguities apply to the local and dynamic views: add --view local\n")


def test_bad_option_is_exit_2():
    result = run_cli("rank", ROBOSUB, "--centripetal", "round")
    assert result.returncode == 2 and "Invalid value for '--centripetal'" in result.stderr


def test_help_and_version_do_not_import_sympy():
    code = (
        "import sys\nfrom observa.cli import main\n"
        "for args in (['--help'], ['--version'], ['rank', '--help']):\n"
        "    try:\n        main(args)\n    except SystemExit as e:\n        assert e.code == 0\n"
        "print('sympy' in sys.modules, 'numpy' in sys.modules)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.stdout.strip().splitlines()[-1] == "False False"


def test_rank_in_the_emission_view_does_not_import_numba():
    code = (
        "import sys\nfrom observa.cli import main\n"
        f"try:\n    main(['rank', {ROBOSUB!r}])\nexcept SystemExit as e:\n    assert e.code == 0\n"
        "print('numba' in sys.modules)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.stdout.strip().splitlines()[-1] == "False"


def test_version_from_one_place():
    from observa import __version__

    assert run_cli("--version").stdout == f"observa, version {__version__}\n"


def test_matrix_formats():
    lay = str(ROOT / "layouts" / "depth3.toml")
    md = run_cli("matrix", lay, "--markdown").stdout.splitlines()
    assert md[0] == "| measurement | R11 | R12 | R13 | R21 | R22 | R23 | R31 | R32 | R33 | p_z |"
    assert md[2] == "| depth1 | 0 | 0 | 0 | 0 | 0 | 0 | 0.5 | 0.1 | -0.1 | 1 |"
    latex = run_cli("matrix", lay, "--latex").stdout
    assert latex.startswith("\\left[\\begin{matrix}") and "p_{z}" in latex
    data = json.loads(run_cli("matrix", str(ROOT / "layouts" / "accelerometers4_diagonal.toml"), "--json").stdout)
    assert data["matrix"][0][:9] == ["1", "0", "0", "0", "pz_acc1", "-py_acc1", "0", "-px_acc1", "-px_acc1"]
    assert data["matrix"][0][15:] == ["9.80665", "0", "0"]  # a_x + g R31


def test_sensors_lists_every_kind():
    data = json.loads(run_cli("sensors", "--json").stdout)
    kinds = {s["type"]: s for s in data["sensors"]}
    assert sorted(kinds) == ["accelerometer", "barometer", "depth", "dvl", "gnss", "gyroscope", "landmark",
                             "magnetometer", "orientation", "pose", "range", "rangefinder", "twist",
                             "zero_rate"]  # fmt: skip
    # the twist has an emission block (linear in u and w); orientation and pose give h(x)
    assert kinds["twist"]["states"]["full"] == ["w_x", "w_y", "w_z", "u_x", "u_y", "u_z"]
    assert kinds["gnss"]["states"]["full"][-3:] == ["p_x", "p_y", "p_z"]
    assert kinds["depth"]["states"]["full"][-1] == "p_z" and kinds["depth"]["position_matters"]
    assert "bias" in kinds["gyroscope"]["parameters"] and "position" not in kinds["gyroscope"]["parameters"]
    assert run_cli("sensors").returncode == 0


@pytest.mark.parametrize("args", [["rank"], ["nosuchcommand"]])
def test_usage_errors(args):
    assert run_cli(*args).returncode == 2


def test_internal_error_is_not_exit_2(monkeypatch):
    """A bug is reported as a bug (exit 70), never as bad input."""
    from observa import cli
    from observa.analysis import rank

    def boom(*a, **k):
        raise ZeroDivisionError("oops")

    monkeypatch.setattr(rank, "rank_report", boom)
    with pytest.raises(SystemExit) as info:
        cli.main(["rank", ROBOSUB])
    assert info.value.code == cli.EXIT_BUG
