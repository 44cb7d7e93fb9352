"""The generated modules against their derivations, and the numeric path
that uses them without sympy.

``tools/generate.py`` writes ``observa/model/_features.py`` and
``observa/model/_templates.py``; these tests hold the committed files to a
fresh sympy derivation and check that a layout of numbers is analysed
without importing sympy, while anything the generated file lacks is still
derived at run time.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import observa.sensors as sensors
from observa.model import _templates
from observa.sensors import REGISTRY, template

ROOT = Path(__file__).resolve().parents[2]
LAYOUTS = ROOT / "layouts"


def _load_generator():
    spec = importlib.util.spec_from_file_location("observa_generate", ROOT / "tools" / "generate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


generate = _load_generator()


@pytest.fixture
def fresh_templates():
    """An empty :func:`observa.sensors.template` cache before and after."""
    template.cache_clear()
    yield
    template.cache_clear()


def test_generate_check_passes_on_the_committed_files():
    # this tree's observa, not an installed copy of another version (tools/ is the script's sys.path[0])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))}
    done = subprocess.run([sys.executable, "tools/generate.py", "--check"], cwd=ROOT,
                          capture_output=True, text=True, env=env)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "observa/model/_templates.py" in done.stdout and "observa/model/_features.py" in done.stdout


def test_generate_check_names_a_stale_file(tmp_path, monkeypatch, capsys):
    stale = tmp_path / "_templates.py"
    stale.write_text(generate.template_source().replace("'depth'", "'depht'", 1))
    current = tmp_path / "_features.py"
    current.write_text(generate.feature_source())
    monkeypatch.setattr(generate, "GENERATED", {stale: generate.template_source, current: generate.feature_source})
    assert generate.main(["--check"]) == 1
    err = capsys.readouterr().err
    assert f"{stale} is stale" in err and "run `python tools/generate.py`" in err
    assert str(current) not in err


def test_generated_templates_equal_a_fresh_derivation(fresh_templates):
    derived = generate.derived_templates()
    assert set(_templates.TEMPLATES) == set(derived)
    assert ("accelerometer", "diagonal", True) in derived and ("depth", "full", True) not in derived
    rng = np.random.default_rng(5)
    for (kind, centripetal, bias), want in derived.items():
        got = template(kind, centripetal, bias)
        assert _templates.TEMPLATES[(kind, centripetal, bias)]["derivation"] == sensors.derivation_name(REGISTRY[kind])
        assert got == want, (kind, centripetal, bias)
        values = rng.uniform(-1, 1, (4, len(got.params)))
        assert np.array_equal(got.evaluate(values), want.evaluate(values))  # same order, same bits


def test_ring_elements_are_derived_on_demand(fresh_templates):
    tpl = template("accelerometer", "full", True)
    assert "derived" not in vars(tpl)  # nothing derived until asked
    fresh = REGISTRY["accelerometer"].derive("full", True)
    assert tpl.derived.block == fresh.block and tpl.derived.readings == fresh.readings
    assert tpl.expressions() == fresh.expressions()


def _counting(kind):
    """``kind`` with a ``derive`` that counts its calls (same name, so the
    generated data still applies to it)."""
    calls = []

    @functools.wraps(kind.derive)
    def derive(centripetal, bias):
        calls.append((centripetal, bias))
        return kind.derive(centripetal, bias)

    return dataclasses.replace(kind, derive=derive), calls


def test_a_kind_registered_at_run_time_is_derived(fresh_templates, monkeypatch):
    kind, calls = _counting(dataclasses.replace(REGISTRY["depth"], name="depth_copy"))
    monkeypatch.setitem(REGISTRY, "depth_copy", kind)
    assert ("depth_copy", "full", False) not in _templates.TEMPLATES
    got, want = template("depth_copy", "full", False), template("depth", "full", False)
    assert got == want and calls == [("full", False)]
    assert got.expressions() == want.expressions() and calls == [("full", False)]  # derived once


def test_an_option_set_missing_from_the_generated_data_is_derived(fresh_templates, monkeypatch):
    key = ("gyroscope", "full", True)
    kind, calls = _counting(REGISTRY["gyroscope"])
    monkeypatch.setitem(REGISTRY, "gyroscope", kind)
    want = template(*key)
    assert calls == []  # served from the generated data
    template.cache_clear()
    monkeypatch.delitem(_templates.TEMPLATES, key)
    got = template(*key)
    assert got == want and calls == [("full", True)]


def test_a_kind_replaced_under_the_same_name_is_not_served_the_generated_data(fresh_templates, monkeypatch):
    depth = REGISTRY["depth"]

    def derive(centripetal, bias):  # twice the reading: a different block under the old name
        d = depth.derive(centripetal, bias)
        return dataclasses.replace(d, block=[[2 * c for c in row] for row in d.block])

    monkeypatch.setitem(REGISTRY, "depth", dataclasses.replace(depth, derive=derive))
    got = template("depth", "full", False)
    assert got.evaluate(np.array([[0.5, 0.0, 0.0]])).tolist() == [[[0, 0, 0, 0, 0, 0, 1.0, 0, 0, 2.0]]]


CHILD = """
import contextlib, io, json, sys
from observa.cli import main
codes = []
for path in sys.argv[1:]:
    with contextlib.redirect_stdout(io.StringIO()):
        try:
            main(["rank", path, "--json"])
        except SystemExit as stop:
            codes.append(stop.code)
print(json.dumps({"codes": codes, "sympy": "sympy" in sys.modules}))
"""


def _rank_in_child(*layouts) -> dict:
    done = subprocess.run([sys.executable, "-c", CHILD, *map(str, layouts)], cwd=ROOT,
                          capture_output=True, text=True, check=True)  # fmt: skip
    return json.loads(done.stdout)


def test_rank_of_robosub_does_not_import_sympy():
    assert _rank_in_child("layouts/robosub.toml") == {"codes": [0], "sympy": False}


def test_rank_of_every_bundled_layout_of_numbers_does_not_import_sympy_unless_degenerate():
    """Only a degenerate layout's exact condition needs sympy (of the bundled
    layouts, depth4_coplanar): the factored polynomial is symbolic work."""
    from observa.analysis.rank import analyze_rank
    from observa.layout import load_layout

    paths = sorted(LAYOUTS.glob("*.toml"))
    degenerate = [p.name for p in paths if analyze_rank(load_layout(p), condition_seconds=0).degenerate]
    assert degenerate == ["depth4_coplanar.toml"]
    plain = [p for p in paths if p.name not in degenerate]
    assert _rank_in_child(*plain) == {"codes": [0] * len(plain), "sympy": False}


def test_generated_features_match_the_derivation():
    """observa/model/_features.py (generated) against sympy's own evaluation
    of the derived feature map and Jacobian, at random states."""
    import sympy as sp

    from observa.model.physical import phi_and_jacobian

    x, phi, jac = generate.feature_expressions()
    f = sp.lambdify([x], [phi, jac], modules="numpy")
    rng = np.random.default_rng(11)
    for _ in range(5):
        point = rng.uniform(-2, 2, 18)
        want_phi, want_jac = (np.array(a, float) for a in f(point))
        got_phi, got_jac = phi_and_jacobian(point)
        assert np.allclose(got_phi, want_phi.ravel(), atol=1e-13)
        assert np.allclose(got_jac, want_jac, atol=1e-13)
