"""Bad input, kindly: one error style, resource limits, warnings on stderr only."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from helpers import run_cli

ROOT = Path(__file__).parents[2]
ROBOSUB = str(ROOT / "layouts" / "robosub.toml")


@pytest.mark.parametrize("args, expected", [
    (["rank"], "observa: error: Missing argument 'LAYOUT'.\nTry 'observa rank --help' for help.\n"),
    (["nosuchcommand"], "observa: error: No such command 'nosuchcommand'.\nTry 'observa --help' for help.\n"),
    (["rank", ROBOSUB, "--centripetal", "round"],
     "observa: error: Invalid value for '--centripetal': 'round' is not one of 'full', 'diagonal'.\n"
     "Try 'observa rank --help' for help.\n"),
    (["verify", ROBOSUB, "--duration", "0"],
     "observa: error: Invalid value for '--duration': 0.0 is not in the range x>0.\n"
     "Try 'observa verify --help' for help.\n"),
])  # fmt: skip
def test_usage_errors_in_observa_style(args, expected):
    result = run_cli(*args)
    assert (result.returncode, result.stdout, result.stderr) == (2, "", expected)


def test_every_usage_error_is_observa_style():
    for args in (["rank", ROBOSUB, "--bogus"], ["minimum"], ["schema", "--list", "x"], ["sensors", "extra"]):
        result = run_cli(*args)
        assert result.returncode == 2 and result.stderr.startswith("observa: error: "), args
        assert "Error:" not in result.stderr and "Usage:" not in result.stderr


def test_debug_after_the_command_shows_the_traceback():
    result = run_cli("rank", "nope.toml", "--debug")
    assert result.returncode == 2  # still bad input, not a failed check
    assert "Traceback" in result.stderr and "observa: error: nope.toml: no such file" in result.stderr


def test_samples_beyond_memory_are_exit_2():
    result = run_cli("verify", ROBOSUB, "--duration", "1e6", "--rate", "1e6")
    assert (result.returncode, result.stderr) == (2, (
        "observa: error: --duration 1e+06 × --rate 1e+06 = 1e+12 samples; a run holds at most 1,000,000 samples "
        "in memory; lower --duration or --rate\n"))  # fmt: skip


def test_states_times_samples_beyond_memory_are_exit_2(tmp_path):
    path = tmp_path / "biased.toml"
    path.write_text("".join(f'[[sensors]]\ntype = "accelerometer"\nposition = [0.{i}, 0.0{i % 3}, 0.0{i % 4}]\n'
                            "bias = true\n" for i in range(1, 10)) + '[[sensors]]\ntype = "gyroscope"\n')  # fmt: skip
    result = run_cli("verify", str(path), "--duration", "9000", "--rate", "100")
    assert (result.returncode, result.stderr) == (2, (
        "observa: error: --duration 9000 × --rate 100 = 900000 samples of 45 states; a run holds at most "
        "30,000,000 state-samples in memory (666,666 samples of 45 states); lower --duration or --rate\n"))


def test_non_finite_duration_is_exit_2():
    result = run_cli("verify", ROBOSUB, "--duration", "nan")
    assert (result.returncode, result.stderr) == (2, "observa: error: --duration nan: not a finite number\n")


def test_resource_limit_from_a_fresh_interpreter():
    """The original failure was a 7 TiB allocation ending in exit 70: the
    installed entry point now refuses before it allocates."""
    result = run_cli("verify", ROBOSUB, "--duration", "1e6", "--rate", "1e6", isolated=True)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "a run holds at most 1,000,000 samples in memory" in result.stderr


def test_symbolic_matrix_too_large(tmp_path):
    path = tmp_path / "array.toml"
    path.write_text('[[sensors]]\ntype = "accelerometer"\nposition = "generic"\nbias = true\n' * 300)
    result = run_cli("matrix", str(path))
    assert (result.returncode, result.stdout, result.stderr) == (2, "", (
        f"observa: error: {path}: the symbolic matrix would be 900 × 921 = 828,900 entries; observa matrix "
        "prints at most 250,000 (observa rank handles the layout)\n"))  # fmt: skip


def test_plot_hint_names_an_install_that_works(monkeypatch, tmp_path):
    import sys

    monkeypatch.chdir(tmp_path)  # were the check to miss, the figure would land here, not in the clone
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib fails, as without the extra
    result = run_cli("verify", ROBOSUB, "--plot", "run.png")
    assert (result.returncode, result.stderr) == (2, (
        "observa: error: --plot run.png: needs matplotlib: pip install matplotlib (or, in a clone of observa, "
        "pip install '.[plot]')\n"))  # fmt: skip


SLIPS = """\
[[sensors]]
type = "magnetometer"
field = [0, 20, -45]
rotation = [0, 0, 1.5708]

[[sensors]]
type = "depth"
position = [450, 100, -100]

[[sensors]]
type = "depth"
position = [-450, 100, -100]
"""


def test_warnings_on_stderr_once_and_never_in_json(tmp_path):
    path = tmp_path / "slips.toml"
    path.write_text(SLIPS)
    result = run_cli("rank", str(path), "--json")
    assert result.returncode == 0
    assert json.loads(result.stdout)["view"] == "emission"
    silence = "(units_checked = true at the top of the file silences this)"
    assert result.stderr.splitlines() == [
        f"observa: warning: {path}: sensors[0].field: magnitude 49.2 looks like microtesla; field is in tesla: "
        f"[0, 2e-05, -4.5e-05] {silence}",
        f"observa: warning: {path}: sensors[0].rotation: [0, 0, 1.5708] looks like radians; rotation is in degrees: "
        f"[0, 0, 90] {silence}",
        f"observa: warning: {path}: sensors[1].position, sensors[2].position: coordinates up to 450 look like "
        f"millimetres; positions are in metres (450 mm = 0.45 m) {silence}",
    ]
    path.write_text("units_checked = true\n" + SLIPS)
    quiet = run_cli("rank", str(path), "--quiet")
    assert (quiet.returncode, quiet.stderr) == (0, "")


@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "layouts").glob("*.toml")))
def test_bundled_layouts_do_not_warn(name):
    from observa.layout import load_layout

    assert load_layout(ROOT / "layouts" / name).warnings == ()


@pytest.mark.parametrize("command", [("sigma", ROBOSUB, "--duration", "600"), ("verify", ROBOSUB),
                                     ("suggest", ROBOSUB, "--add", "depth")])  # fmt: skip
def test_a_plot_that_cannot_be_written_is_refused_before_any_work(command, monkeypatch, tmp_path):
    import observa.analysis.placement.suggesting as suggesting
    import observa.filter.bound as bound
    import observa.filter.verify as verify

    def never(*a, **k):
        raise AssertionError("the work started")

    for module, name in ((bound, "bound_over_time"), (verify, "verify"), (suggesting, "suggest")):
        monkeypatch.setattr(module, name, never)
    missing = tmp_path / "no" / "such.png"
    result = run_cli(*command, "--plot", str(missing))
    assert result.returncode == 2 and result.stderr == f"observa: error: --plot {missing}: no folder {missing.parent}\n"
