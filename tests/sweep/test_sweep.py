"""observa sweep in this process: the spec read whole, designs as the
product of the vary tables, the physics of each row, the front, and the
results file kept, refused, resumed."""

from __future__ import annotations

import csv
import itertools
import json
import os
import stat

import pytest
from sweep_specs import SPEC, write_spec
from helpers import run_cli, validator

from observa.analysis.sweep import SpecError, StoreError, open_store, read_spec, run_sweep
from observa.analysis.sweep.designs import rows
from observa.cluster import Where


@pytest.fixture
def spec_path(tmp_path) -> Path:
    return write_spec(tmp_path)


def sweep_to(spec_path, out, **where):
    spec = read_spec(str(spec_path))
    return run_sweep(spec, open_store(str(out), spec, resume=where.pop("resume", False)), Where(**where))


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


# -- designs and their rows ----------------------------------------------------


def test_designs_are_the_product_of_the_vary_tables_first_table_slowest(spec_path):
    spec = read_spec(str(spec_path))
    assert spec.designs == 6
    assert [spec.values(d) for d in range(6)] == list(itertools.product((0.001, 0.005, 0.02), (1e-4, 1e-3)))
    assert [spec.cost(d) for d in range(6)] == [3 * 400 + 900, 3 * 400 + 200, 3 * 160 + 900, 3 * 160 + 200,
                                                 3 * 40 + 900, 3 * 40 + 200]  # type = "depth": each of 3 sensors
    assert spec.columns == ("design", "depth.noise", "gyro.noise", "cost", "sigma.p_z", "sigma.roll",
                            "observable.p_z", "observable.roll", "pareto")


def test_sigma_scales_with_the_depth_noise_and_ignores_the_gyroscope(spec_path):
    # three depth readings, three unknowns (p_z, roll, pitch): σ = noise · |row of H⁻¹|, linear in the noise;
    # the gyroscope reads w, which no depth reading involves
    spec = read_spec(str(spec_path))
    got = {tuple(r[1:3]): r for r in rows(spec, range(spec.designs))}
    for k in (4, 5):  # sigma.p_z, sigma.roll
        assert got[(0.02, 1e-4)][k] == pytest.approx(4 * got[(0.005, 1e-4)][k], rel=1e-9)
        assert got[(0.001, 1e-3)][k] == pytest.approx(got[(0.001, 1e-4)][k], rel=1e-9)
    assert all(r[6] and r[7] for r in got.values())  # observable


def test_the_front_keeps_the_cheapest_gyroscope_and_every_depth_grade(spec_path, tmp_path):
    # the gyroscope's grade buys nothing: its dearer grade is dominated; cheaper depth sensors
    # are worse, so every depth grade is on the front
    report = sweep_to(spec_path, tmp_path / "r.csv")
    table = read_csv(tmp_path / "r.csv")
    assert [r["design"] for r in table] == [str(d) for d in range(6)]
    assert {(r["depth.noise"], r["gyro.noise"]) for r in table if r["pareto"] == "true"} == {
        ("0.001", "0.001"), ("0.005", "0.001"), ("0.02", "0.001")}
    assert [row[0] for row in report.front] == [1, 3, 5]
    assert report.computed == 6 and report.feasible == 6 and not (tmp_path / "r.csv.part").exists()


def test_a_requirement_makes_the_front_one_objective(tmp_path):
    # σ relative to max_sigma: p_z needs 0.004 m; roll (no requirement) counts by its σ
    spec = read_spec(str(write_spec(tmp_path, SPEC.replace('view = "local"',
                                                         'view = "local"\nmax_sigma = { p_z = 0.004 }'))))
    assert spec.max_sigma == (("p_z", 0.004),)
    report = sweep_to(spec.source, tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["columns"] == list(spec.columns) and len(data["rows"]) == 6
    assert [r["design"] for r in data["rows"] if r["pareto"]] == [row[0] for row in report.front] == [1, 3, 5]


# -- the spec, read whole ------------------------------------------------------


def test_every_problem_of_a_spec_at_once(tmp_path):
    bad = write_spec(tmp_path, """\
        base = "base.toml"
        targets = ["p_z", "rol"]
        anlysis = "rank"
        [[vary]]
        sensor = "magnet"
        key = "noise"
        values = [1e-7]
        [[vary]]
        sensor = "gyro"
        key = "nosie"
        values = [1e-3]
        [[vary]]
        type = "depth"
        key = "noise"
        values = [0.001, 0.005, -1.0]
        cost = [1, 2]
        """)
    with pytest.raises(SpecError) as caught:
        read_spec(str(bad))
    text = "\n".join(caught.value.problems)
    for expected in ("anlysis: unknown key; did you mean 'analysis'?",
                     "vary[0].sensor: 'magnet' is no sensor of",
                     "vary[1].key: 'nosie' is not a key of gyro",
                     "did you mean 'noise'?",
                     "vary[2].cost: 2 costs for 3 values",
                     "vary[2].values[2]: noise = -1.0:",
                     "targets: 'rol' is not a state of the local view; did you mean 'roll'?"):
        assert expected in text, text
    assert all(p.startswith(f"{bad}: ") for p in caught.value.problems)


def test_a_missing_base_is_named(tmp_path):
    bad = tmp_path / "trade.toml"
    bad.write_text(SPEC.replace('"base.toml"', '"nowhere.toml"'))
    with pytest.raises(SpecError, match=r"trade.toml: base: .*nowhere.toml: no such file"):
        read_spec(str(bad))


def test_more_than_a_million_designs_needs_force(tmp_path):
    positions = ", ".join(f"[{x / 100}, 0.1, -0.1]" for x in range(101))
    spec = SPEC + "".join(f'\n[[vary]]\nsensor = "d{i}"\nkey = "position"\nvalues = [{positions}]\n' for i in (1, 2, 3))
    path = write_spec(tmp_path, spec)
    with pytest.raises(SpecError, match=r"6,181,806 designs .* more than 1,000,000: ask for them with force"):
        read_spec(str(path))
    assert read_spec(str(path), force=True).designs == 6 * 101**3


def test_bad_spec_exits_2_before_any_work(tmp_path):
    bad = write_spec(tmp_path, SPEC.replace('key = "noise"\nvalues = [1e-4', 'key = "noise"\nvalues = [-1e-4'))
    out = tmp_path / "r.csv"
    r = run_cli("sweep", str(bad), "-o", str(out))
    assert r.returncode == 2 and "vary[1].values[0]" in r.stderr and "Traceback" not in r.stderr
    assert not out.exists() and not (tmp_path / "r.csv.part").exists()


# -- the results file: kept, refused, resumed ----------------------------------


def test_a_foreign_file_is_refused_and_left_as_it_was(spec_path, tmp_path):
    out = tmp_path / "r.csv"
    out.write_text("name,score\nalice,3\n")
    with pytest.raises(StoreError, match="not an observa sweep's results; not overwritten"):
        open_store(str(out), read_spec(str(spec_path)), resume=False)
    with pytest.raises(StoreError, match="not the whole results of this spec"):
        open_store(str(out), read_spec(str(spec_path)), resume=True)
    assert out.read_text() == "name,score\nalice,3\n"


def test_a_symbolic_link_is_not_followed(spec_path, tmp_path):
    target = tmp_path / "elsewhere.csv"
    target.write_text("keep me\n")
    (tmp_path / "r.csv").symlink_to(target)
    r = run_cli("sweep", str(spec_path), "-o", str(tmp_path / "r.csv"))
    assert r.returncode == 2 and "a symbolic link; observa does not write through one" in r.stderr
    (tmp_path / "r.csv").unlink()
    (tmp_path / "r.csv.part").symlink_to(target)  # nor the journal beside it
    r = run_cli("sweep", str(spec_path), "-o", str(tmp_path / "r.csv"))
    assert r.returncode == 2 and target.read_text() == "keep me\n"


def test_results_take_the_users_permissions(spec_path, tmp_path):
    old = os.umask(0o027)
    try:
        sweep_to(spec_path, tmp_path / "r.csv")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "r.csv").stat().st_mode) == 0o640  # 0o666 less the umask


def test_interrupted_then_resumed_gives_the_same_file(spec_path, tmp_path, monkeypatch):
    import observa.analysis.sweep as sweep

    whole = tmp_path / "whole.csv"
    sweep_to(spec_path, whole)
    calls = []
    real = sweep._compute

    def stopped(spec, chunk):  # Ctrl-C during the fourth design
        calls.append(chunk)
        if len(calls) == 4:
            raise KeyboardInterrupt
        return real(spec, chunk)

    monkeypatch.setattr(sweep, "_compute", stopped)
    out = tmp_path / "r.csv"
    r = run_cli("sweep", str(spec_path), "-o", str(out))  # in this process: a sweep this small
    assert r.returncode == 130 and "interrupted; 3 of 6 designs are kept in" in r.stderr and "--resume" in r.stderr
    assert not out.exists() and (tmp_path / "r.csv.part").exists()
    r = run_cli("sweep", str(spec_path), "-o", str(out))
    assert r.returncode == 2 and "an interrupted sweep is kept there (3 designs); add --resume" in r.stderr
    monkeypatch.setattr(sweep, "_compute", real)
    r = run_cli("sweep", str(spec_path), "-o", str(out), "--resume", "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert (data["computed"], data["kept"]) == (3, 3)
    assert out.read_bytes() == whole.read_bytes()
    assert not (tmp_path / "r.csv.part").exists()
    r = run_cli("sweep", str(spec_path), "-o", str(out), "--resume", "--json")  # finished: nothing to compute
    assert r.returncode == 0 and json.loads(r.stdout)["computed"] == 0
    assert json.loads(r.stdout)["front"] == data["front"]


def test_a_torn_last_line_is_dropped_a_corrupt_one_refused(spec_path, tmp_path):
    spec = read_spec(str(spec_path))
    whole = tmp_path / "whole.csv"
    sweep_to(spec_path, whole)
    out = tmp_path / "r.csv"
    store = open_store(str(out), spec, resume=False)
    store.start()
    store.append(0, rows(spec, range(0, 2)))
    store.close()
    journal = tmp_path / "r.csv.part"
    with open(journal, "ab") as f:
        f.write(b'{"first":2,"rows":[[2,0.005')  # the machine stopped mid-write
    report = sweep_to(spec_path, out, resume=True)
    assert report.kept == 2 and any("torn last line" in n for n in report.notes)
    assert out.read_bytes() == whole.read_bytes()

    out.unlink()
    store = open_store(str(out), spec, resume=False)
    store.start()
    store.append(0, rows(spec, range(0, 1)))
    store.close()
    lines = journal.read_bytes().splitlines(keepends=True)
    journal.write_bytes(lines[0] + b"not json\n" + lines[1])
    with pytest.raises(StoreError, match=r"line 2 is not a chunk of this sweep \(corrupt\)"):
        open_store(str(out), spec, resume=True)


def test_another_specs_journal_is_not_resumed(spec_path, tmp_path):
    spec = read_spec(str(spec_path))
    out = tmp_path / "r.csv"
    store = open_store(str(out), spec, resume=False)
    store.start()
    store.close()
    other = read_spec(str(write_spec(tmp_path, SPEC.replace("0.02]", "0.03]"))))
    with pytest.raises(StoreError, match="a sweep of another spec, base layout or observa version; not resumed"):
        open_store(str(out), other, resume=True)


def test_parquet_is_refused_with_the_way_to_get_it(spec_path, tmp_path):
    r = run_cli("sweep", str(spec_path), "-o", str(tmp_path / "r.parquet"))
    assert r.returncode == 2 and "pyarrow" in r.stderr and "to_parquet" in r.stderr
    assert list(tmp_path.glob("r.*")) == []


def test_the_bound_over_time_as_the_analysis(tmp_path):
    # analysis = "sigma": each design's σ after the motion; a depth reading never tells yaw, which
    # stays held at its prior (not observable), while p_z is learnt and follows the depth noise
    spec = read_spec(str(write_spec(tmp_path, SPEC.replace('targets = ["p_z", "roll"]\nview = "local"',
                                                         'targets = ["p_z", "yaw"]\nanalysis = "sigma"\n'
                                                         'duration = 2\nrate = 20\nmotion = "cruise"'))))
    got = rows(spec, range(spec.designs))
    assert all(r[6] and not r[7] for r in got)  # observable.p_z, not observable.yaw
    by = {tuple(r[1:3]): r for r in got}
    assert by[(0.02, 1e-4)][4] > 2 * by[(0.001, 1e-4)][4]  # noisier depth sensors, a worse p_z
    report = sweep_to(spec.source, tmp_path / "r.csv")
    assert report.front == () and report.feasible == 0  # yaw is reached by no design: no front


def test_a_rank_spec_takes_no_motion(tmp_path):
    bad = write_spec(tmp_path, SPEC.replace('view = "local"', 'view = "local"\nduration = 5\nmotion = "cruise"'))
    with pytest.raises(SpecError) as caught:
        read_spec(str(bad))
    assert sum('is for analysis = "sigma"' in p for p in caught.value.problems) == 2


def test_the_front_is_drawn(spec_path, tmp_path):
    pytest.importorskip("matplotlib")
    r = run_cli("sweep", str(spec_path), "-o", str(tmp_path / "r.json"), "--plot", str(tmp_path / "front.png"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "front.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "plot written" in r.stderr
    r = run_cli("sweep", str(spec_path), "--plot", str(tmp_path / "front.xyz"))
    assert r.returncode == 2 and "an image format matplotlib writes" in r.stderr


def test_the_json_summary_follows_its_schema(spec_path):
    r = run_cli("sweep", str(spec_path), "--json")
    data = json.loads(r.stdout)
    validator("sweep").validate(data)
    assert data["output"] is None and data["designs"] == 6 and [f["design"] for f in data["front"]] == [1, 3, 5]
    assert data["meeting"] is None  # no requirement
