"""Tiers over time: observable whatever the motion, only through smooth
motion, or never, with the symmetry that hides it named."""

from __future__ import annotations

from pathlib import Path

import pytest

from observa.analysis.views import analyze
from observa.layout import load_layout

LAYOUTS = Path(__file__).parents[2] / "layouts"


def tiers(name: str) -> tuple[dict, dict]:
    r = analyze(load_layout(LAYOUTS / f"{name}.toml"), "dynamic")
    by_tier: dict = {}
    for state, tier in r.tier.items():
        by_tier.setdefault(tier, set()).add(state)
    assert by_tier.get("any_motion", set()) == set(r.observable)  # observable keeps its meaning
    return by_tier, {d["name"]: set(d["states"]) for d in r.symmetries}


def test_four_depth_sensors_never_learn_the_rates():
    """Depth sensors read only the heights of their points: turning the body
    about the vertical at any rate ψ(t) changes no height, so the rate about
    the vertical (w along Rᵀe_z, every w_i at a generic attitude) and its
    angular acceleration are hidden along every motion, not only along one
    of constant angular acceleration (which an Euler window held constant
    and so called them smooth_motion)."""
    by_tier, symmetries = tiers("depth4")
    assert by_tier["any_motion"] == {"p_z", "v_z", "a_z", "roll", "pitch"}
    assert "smooth_motion" not in by_tier
    assert by_tier["never"] == {"p_x", "p_y", "v_x", "v_y", "a_x", "a_y", "yaw",
                                "w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z"}  # fmt: skip
    assert "yaw" in symmetries["turning about the vertical"]
    assert {"w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z"} <= \
        symmetries["turning the body about the vertical at any rate, about the body origin"]
    assert symmetries["moving the whole path horizontally"] == {"p_x", "p_y"}
    assert "moving the whole path vertically" not in symmetries  # depth sees it


def test_accelerometers_cannot_tell_tilt_from_acceleration():
    by_tier, symmetries = tiers("accelerometers4_full")
    assert {"roll", "pitch", "a_x", "a_y"} <= by_tier["never"]
    assert {"roll", "pitch"} <= symmetries["tilting, with an acceleration standing in for gravity"]
    assert "turning about a horizontal axis" not in symmetries  # gravity alone would break that


def test_a_magnetometer_leaves_the_turn_about_its_field():
    by_tier, symmetries = tiers("gyroscope_magnetometer")
    assert {"b_gyro_x", "b_gyro_y", "b_gyro_z"} <= by_tier["any_motion"]
    assert {"roll", "pitch", "yaw"} <= symmetries["turning about the magnetic field"]
    assert "turning about the vertical" not in symmetries


ROOT = LAYOUTS.parent
BUNDLED = sorted(LAYOUTS.glob("*.toml")) + [LAYOUTS / "urdf/imu_dvl.toml"] + sorted((ROOT / "examples/ci").glob("*.toml"))


def table_rows(doc: Path) -> dict:
    """``{file: (rank, smooth rank, states, smooth-only, never)}`` of a doc's table over time."""
    rows = {}
    for line in doc.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 6 and cells[0].startswith("`") and cells[1].isdigit():
            words = lambda c: frozenset(() if c == "—" else c.split())  # noqa: E731
            rows[cells[0].strip("`")] = (int(cells[1]), int(cells[2]), int(cells[3]), words(cells[4]), words(cells[5]))
    return rows


VIEWS_TABLE = table_rows(ROOT / "docs/views.md")
LAYOUTS_TABLE = table_rows(LAYOUTS / "README.md")


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_every_bundled_layout_is_as_its_tables_say_and_every_never_is_named(path):
    """The tables of docs/views.md and layouts/README.md are the program's
    answer; and the named symmetries' hidden parts span the whole hidden
    subspace of the smooth-motion test: no direction is left without a name."""
    r = analyze(load_layout(path), "dynamic", compare=False)
    name = str(path.relative_to(LAYOUTS if path.is_relative_to(LAYOUTS) else ROOT))
    want = (r.rank, r.smooth_rank, len(r.states), frozenset(s for s, t in r.tier.items() if t == "smooth_motion"),
            frozenset(r.never))  # fmt: skip
    assert VIEWS_TABLE[name] == want
    if path.is_relative_to(LAYOUTS):
        assert LAYOUTS_TABLE[name] == want
    named = {s for d in r.symmetries for s in d["states"]}
    assert r.unexplained == ()
    assert set(r.never) <= named


def test_symmetries_hold_at_a_heading_of_180_degrees():
    lay = load_layout(LAYOUTS / "accelerometers4_full.toml")
    names = {d["name"] for d in analyze(lay, "dynamic", at={"yaw": 180.0}).symmetries}
    assert {"turning about the vertical", "tilting, with an acceleration standing in for gravity"} <= names


def test_json_never_is_the_never_tier():
    import json

    from helpers import run_cli

    data = json.loads(run_cli("rank", str(LAYOUTS / "depth4.toml"), "--view", "dynamic", "--json").stdout)
    assert data["never"] == [s for s in data["states"] if data["tier"][s] == "never"]
    assert "w_x" in data["never"] and data["tier"]["p_z"] == "any_motion"
