"""``observa check`` on the command line, in process: exit codes on files,
directories and globs, every format parsed back, baselines, ``--diff`` in
a git repository made here, and one end-to-end run as pre-commit does it."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from helpers import run_cli

ROOT = Path(__file__).parents[2]
CI = ROOT / "examples" / "ci"
PASS, FAIL, SPOF = (str(CI / f"{n}.toml") for n in ("pass", "fail", "spof"))


def line_with(path: str, text: str) -> int:
    return next(i for i, line in enumerate(Path(path).read_text().splitlines(), 1) if line.startswith(text))


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A working folder holding copies of the examples (paths relative to it)."""
    for name in ("pass", "fail", "spof"):
        shutil.copy(CI / f"{name}.toml", tmp_path / f"{name}.toml")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_exit_codes_on_files():
    assert run_cli("check", PASS).returncode == 0
    result = run_cli("check", PASS, FAIL)
    assert result.returncode == 1
    assert result.stdout.startswith("FAIL: 1 of 2 layouts fails its requirements")


def test_exit_codes_on_directories_and_globs(folder):
    (folder / "sub").mkdir()
    shutil.copy("spof.toml", "sub/spof.toml")
    Path("sub/pyproject.toml").write_text('[project]\nname = "robot"\n')  # not a layout: skipped, named once
    result = run_cli("check", ".")
    assert result.returncode == 1
    assert result.stderr == "observa: note: not layouts (no sensors array), skipped: sub/pyproject.toml\n"
    assert run_cli("check", "sub/pyproject.toml").returncode == 2  # named explicitly: read as a layout
    assert [line.split()[0] for line in result.stdout.splitlines() if line.endswith("· local view")] == [
        "fail.toml", "pass.toml", "spof.toml", "sub/spof.toml"]  # fmt: skip
    assert run_cli("check", "p*.toml").returncode == 0  # a glob the shell left alone
    assert run_cli("check", "**/s*.toml", "--quiet").stdout.count("single point of failure: losing mag") == 2
    result = run_cli("check", "nothing*.toml")
    assert result.returncode == 2 and "nothing*.toml: no file matches" in result.stderr


def test_bad_input_exits_2_naming_every_bad_file(folder):
    Path("typo.toml").write_text(Path("pass.toml").read_text().replace('"pitch"', '"pich"'))
    Path("bare.toml").write_text('[[sensors]]\ntype = "gyroscope"\n')
    Path("broken.toml").write_text("[[sensors]\n")
    result = run_cli("check", "pass.toml", "typo.toml", "bare.toml", "broken.toml")
    assert result.returncode == 2 and result.stdout == "" and "Traceback" not in result.stderr
    assert "typo.toml: requirements.observable: 'pich' is not a state of the local view; did you mean 'pitch'?" \
        in result.stderr
    assert "bare.toml: no [requirements] table: add one (docs/ci.md) or give --require STATES" in result.stderr
    assert "broken.toml: TOML syntax error" in result.stderr
    # --require stands in for a missing table, and its typo is named too
    assert run_cli("check", "bare.toml", "--require", "w_x,w_y").returncode == 0
    result = run_cli("check", "bare.toml", "--require", "w_q")
    assert result.returncode == 2 and "bare.toml: --require: 'w_q' is not a state of the local view" in result.stderr


def test_junit_has_a_testcase_per_requirement_and_a_failure_per_failed_one():
    result = run_cli("check", PASS, FAIL, SPOF, "--format", "junit")
    assert result.returncode == 1
    root = ET.fromstring(result.stdout)
    cases = root.findall(".//testcase")
    # pass: observable, redundancy, 2 bounds; fail: observable, 2 bounds; spof: observable, redundancy
    assert len(cases) == 9
    failed = [(c.get("classname"), c.get("name")) for c in cases if c.find("failure") is not None]
    assert [(Path(f).name, n) for f, n in failed] == [
        ("fail.toml", "observable"), ("fail.toml", "max_sigma.p_z"), ("fail.toml", "max_sigma.pitch"),
        ("spof.toml", "redundancy")]  # fmt: skip
    assert root.get("failures") == "4" and root.get("tests") == "9"
    from junitparser import JUnitXml

    assert sum(len(list(s)) for s in JUnitXml.fromstring(result.stdout.split("\n", 1)[1])) == 9


def test_github_annotations_name_the_file_and_the_line(folder):
    result = run_cli("check", "fail.toml", "spof.toml", "--format", "github")
    errors = [line for line in result.stdout.splitlines() if line.startswith("::error ")]
    observable = line_with("fail.toml", "observable = [")
    assert errors[0] == (f"::error file=fail.toml,line={observable},title=observa check%3A observable::"
                         "roll confounded with a_x a_y a_z ... in the local view")  # fmt: skip
    assert f"file=fail.toml,line={line_with('fail.toml', 'p_z = 0.01')},title=observa check%3A max_sigma.p_z" \
        in errors[3]
    # the sensor whose loss breaks it: its name line in its [[sensors]] table
    mag = line_with("spof.toml", 'name = "mag"')
    assert errors[-1].startswith(f"::error file=spof.toml,line={mag},")
    assert "single point of failure: losing mag" in errors[-1]
    assert len(errors) == 6 and result.stdout.endswith("observa check: FAIL: 2 of 2 layouts fail their requirements\n")


def test_sarif_structure(folder):
    log = json.loads(run_cli("check", "fail.toml", "spof.toml", "--format", "sarif").stdout)
    assert log["version"] == "2.1.0" and "sarif-2.1.0" in log["$schema"]
    run = log["runs"][0]
    rules = {r["id"] for r in run["tool"]["driver"]["rules"]}
    assert {r["ruleId"] for r in run["results"]} == {"observable", "max_sigma", "redundancy"} <= rules
    spof = run["results"][-1]
    where = spof["locations"][0]["physicalLocation"]
    assert where["artifactLocation"] == {"uri": "spof.toml", "uriBaseId": "%SRCROOT%"} and spof["level"] == "error"
    assert run["originalUriBaseIds"]["%SRCROOT%"]["uri"] == folder.resolve().as_uri() + "/"
    shutil.copy("spof.toml", "sp of%,.toml")
    log = json.loads(run_cli("check", str(folder / "sp of%,.toml"), "--format", "sarif").stdout)
    assert log["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] == \
        "sp%20of%25%2C.toml"  # RFC 3986, relative to the base
    assert where["region"]["startLine"] == line_with("spof.toml", 'name = "mag"')


def test_markdown_table_and_output_file(folder):
    result = run_cli("check", ".", "--format", "markdown", "--output", "comment.md")
    assert result.returncode == 1 and result.stdout == "" and "comment.md" in result.stderr
    rows = [line for line in Path("comment.md").read_text().splitlines() if line.startswith("| `")]
    assert len(rows) == 9 and sum("❌ failed" in r for r in rows) == 4
    assert "| `spof.toml` | redundancy | ❌ failed |" in Path("comment.md").read_text()
    run_cli("check", "pass.toml", "--output", "report.txt")
    assert Path("report.txt").read_text().startswith("PASS: the 1 layout meets its requirements")


def test_json_has_the_contract_keys():
    data = json.loads(run_cli("check", PASS, SPOF, "--json").stdout)
    assert data["passed"] is False
    assert [(Path(d["layout"]).name, d["passed"]) for d in data["layouts"]] == [("pass.toml", True),
                                                                              ("spof.toml", False)]  # fmt: skip
    assert data["layouts"][1]["single_points_of_failure"] == ["mag"]
    assert data["layouts"][1]["failures"] == ["single point of failure: losing mag breaks observable (yaw confounded "
                                              "with a_x a_y)"]  # fmt: skip


DEPTH3 = """
[[sensors]]
type = "depth"
name = "d_fwd"
position = [0.5, 0.0, 0.0]

[[sensors]]
type = "depth"
name = "d_aft"
position = [-0.5, 0.0, 0.0]

[[sensors]]
type = "depth"
name = "d_side"
position = [0.0, 0.3, 0.0]

[requirements]
observable = ["p_z", "roll", "pitch"]
"""


def test_the_baseline_catches_a_moved_sensor(folder):
    Path("depth3.toml").write_text(DEPTH3)
    assert run_cli("check", "depth3.toml", "--baseline", "base.json", "--update-baseline").returncode == 0
    stored = json.loads(Path("base.json").read_text())
    assert stored["version"] == 1 and stored["layouts"]["depth3.toml"]["observable"] == ["p_z", "roll", "pitch"]
    assert run_cli("check", "depth3.toml", "--baseline", "base.json").returncode == 0
    # the side sensor moved onto the line of the other two: nothing sees a roll any more
    Path("depth3.toml").write_text(DEPTH3.replace("[0.0, 0.3, 0.0]", "[0.2, 0.0, 0.0]"))
    result = run_cli("check", "depth3.toml", "--baseline", "base.json")
    assert result.returncode == 1
    # one cause, said once: not again as "observable passed and now fails" or "σ roll has no bound"
    assert "✗ regression: 1 regression against base.json\n      roll was observable and is not (unseen)\n" \
        in result.stdout
    data = json.loads(run_cli("check", "depth3.toml", "--baseline", "base.json", "--json").stdout)
    changes = {(c["kind"], c["regression"]) for c in data["layouts"][0]["changes"]}
    assert ("lost", True) in changes and ("failing", True) not in changes and data["passed"] is False
    Path("base.json").write_text('{"layouts": {}}')
    result = run_cli("check", "depth3.toml", "--baseline", "base.json")
    assert result.returncode == 2 and "base.json: not an observa check baseline (no version key)" in result.stderr


def git(*args, cwd):
    subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True)


def test_diff_against_a_git_ref(folder):
    git("init", "-q", cwd=folder)
    git("config", "user.name", "observa test", cwd=folder)
    git("config", "user.email", "test@example.invalid", cwd=folder)
    git("add", "pass.toml", "spof.toml", cwd=folder)
    git("commit", "-q", "-m", "layouts", cwd=folder)
    # the pull request: a magnetometer removed from pass.toml, spof.toml untouched, fail.toml new
    text = Path("pass.toml").read_text()
    start = text.index("[[sensors]]\ntype = \"magnetometer\"\nname = \"mag_aft\"")
    Path("pass.toml").write_text(text[:start] + text[text.index("[[sensors]]", start + 5):])
    result = run_cli("check", "pass.toml", "spof.toml", "fail.toml", "--diff", "HEAD")
    assert result.returncode == 1
    out = result.stdout
    assert "pass.toml (AUV, redundant)" in out and "spof.toml (AUV, one" not in out
    assert re.search(r"✗ regression: \d+ regressions against git ref HEAD", out)
    assert "σ yaw worse: 1.91 -> 2.27 deg" in out  # one compass left: a noisier heading
    assert "      mag_fwd is a new single point of failure\n" in out
    assert "redundancy passed and now fails" not in out  # the new single point of failure says it
    assert "against git ref HEAD:\n      new: no earlier result to compare with\n" in out
    assert "1 layout unchanged since HEAD: not checked" in out
    result = run_cli("check", "pass.toml", "--diff", "no-such-ref")
    assert result.returncode == 2 and "--diff no-such-ref: 'no-such-ref' is not a commit" in result.stderr


def test_usage_errors():
    assert "--update-baseline: give --baseline FILE" in run_cli("check", PASS, "--update-baseline").stderr
    result = run_cli("check", PASS, "--view", "dynamic")
    assert result.returncode == 2 and "--view: the view of --require's states" in result.stderr


def test_end_to_end_as_pre_commit_runs_it():
    """The one child process: the console entry point as a hook calls it."""
    done = subprocess.run([sys.executable, "-m", "observa", "check", PASS, SPOF, "--format", "github"],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 1, done.stderr
    assert done.stdout.count("::error ") == 1 and "spof.toml" in done.stdout


URDF = """<robot name="r"><link name="base"/><link name="fwd"/><link name="aft"/><link name="side"/>
<joint name="j1" type="fixed"><parent link="base"/><child link="fwd"/><origin xyz="0.5 0 0"/></joint>
<joint name="j2" type="fixed"><parent link="base"/><child link="aft"/><origin xyz="-0.5 0 0"/></joint>
<joint name="j3" type="fixed"><parent link="base"/><child link="side"/><origin xyz="SIDE"/></joint></robot>
"""
LINKED = """urdf = "urdf/robot.urdf"
base_link = "base"
[[sensors]]
type = "depth"
link = "fwd"
[[sensors]]
type = "depth"
link = "aft"
[[sensors]]
type = "depth"
link = "side"
[requirements]
observable = ["p_z", "roll", "pitch"]
"""
EMISSION = """[[sensors]]
type = "gyroscope"
[requirements]
view = "emission"
observable = ["w_x"]
"""


def test_diff_follows_urdfs_renames_deletions_and_new_states(folder):
    Path("layouts/urdf").mkdir(parents=True)
    Path("layouts/urdf/robot.urdf").write_text(URDF.replace("SIDE", "0 0.3 0"))
    Path("layouts/linked.toml").write_text(LINKED)
    Path("layouts/emission.toml").write_text(EMISSION)
    shutil.move("spof.toml", "layouts/spof.toml")
    shutil.move("pass.toml", "layouts/pass.toml")
    git("init", "-q", cwd=folder)
    git("config", "user.name", "observa test", cwd=folder)
    git("config", "user.email", "test@example.invalid", cwd=folder)
    git("add", "layouts", cwd=folder)
    git("commit", "-q", "-m", "layouts", cwd=folder)
    # the URDF alone moves the side sensor onto the line of the other two: roll is lost
    Path("layouts/urdf/robot.urdf").write_text(URDF.replace("SIDE", "0.2 0 0"))
    git("mv", "layouts/spof.toml", "layouts/spof_renamed.toml", cwd=folder)
    git("rm", "-q", "layouts/pass.toml", cwd=folder)
    # a depth sensor brings p_z, a state the emission view did not have before
    Path("layouts/emission.toml").write_text(EMISSION.replace('["w_x"]', '["w_x", "p_z"]')
                                             + '[[sensors]]\ntype = "depth"\nposition = [0, 0, 0]\n')
    data = json.loads(run_cli("check", "layouts", "--diff", "HEAD", "--json").stdout)
    by = {Path(d["layout"]).name: d for d in data["layouts"]}
    assert set(by) == {"linked.toml", "emission.toml", "spof_renamed.toml"} and data["unchanged"] == []
    assert ("lost", "roll was observable and is not (unseen)") in {(c["kind"], c["text"]) for c in by["linked.toml"]["changes"]}
    assert [c["text"] for c in by["spof_renamed.toml"]["changes"]] == ["renamed from layouts/spof.toml"]
    texts = [c["text"] for c in by["emission.toml"]["changes"]]
    assert "not states of the version at HEAD, not compared: p_z" in texts
    assert not any(c["regression"] for c in by["emission.toml"]["changes"])
    assert data["deleted"] == ["layouts/pass.toml"]
    text = run_cli("check", "layouts", "--diff", "HEAD").stdout
    assert "1 layout deleted since HEAD: layouts/pass.toml\n" in text


def test_unwritable_outputs_and_malformed_baselines_exit_2(folder):
    Path("depth3.toml").write_text(DEPTH3)
    for args in (("--output", "no/such/dir/report.txt"), ("--baseline", "no/dir/base.json", "--update-baseline")):
        result = run_cli("check", "depth3.toml", *args)
        assert result.returncode == 2 and "cannot write" in result.stderr and "Traceback" not in result.stderr
        assert args[1] in result.stderr
    entries = {'"observable": 5': "layouts.depth3.toml.observable: not what observa writes there (a int)",
               '"sigma": {"p_z": "x"}': "layouts.depth3.toml.sigma.p_z: expected a σ above zero, got 'x'",
               '"sigma": {"p_z": 0}': "layouts.depth3.toml.sigma.p_z: expected a σ above zero, got 0"}  # fmt: skip
    for entry, message in entries.items():
        Path("base.json").write_text('{"version": 1, "layouts": {"depth3.toml": {%s}}}' % entry)
        result = run_cli("check", "depth3.toml", "--baseline", "base.json")
        assert result.returncode == 2 and f"base.json: {message}" in result.stderr, result.stderr


def test_baseline_keys_are_relative_to_its_folder_and_a_subset_update_merges(folder):
    Path("depth3.toml").write_text(DEPTH3)
    Path("ci").mkdir()
    assert run_cli("check", "depth3.toml", "spof.toml", "--baseline", "ci/base.json", "--update-baseline").returncode == 1
    assert set(json.loads(Path("ci/base.json").read_text())["layouts"]) == {"../depth3.toml", "../spof.toml"}
    Path("depth3.toml").write_text(DEPTH3.replace("[0.0, 0.3, 0.0]", "[0.2, 0.0, 0.0]"))  # roll lost
    for path in ("depth3.toml", str(folder / "depth3.toml")):  # relative and absolute: the same entry
        result = run_cli("check", path, "--baseline", "ci/base.json")
        assert result.returncode == 1 and "roll was observable and is not" in result.stdout
        assert "ci/base.json: 1 entry no layout given matches: ../spof.toml" in result.stderr
    (folder / "ci" / "sub").mkdir()
    with pytest.MonkeyPatch.context() as mp:  # from another folder
        mp.chdir(folder / "ci" / "sub")
        assert "roll was observable" in run_cli("check", "../../depth3.toml", "--baseline", "../base.json").stdout
    result = run_cli("check", "pass.toml", "--baseline", "ci/base.json")
    assert "ci/base.json: no entry for pass.toml: new" in result.stderr
    assert run_cli("check", "pass.toml", "--baseline", "ci/base.json", "--update-baseline").returncode == 0
    assert set(json.loads(Path("ci/base.json").read_text())["layouts"]) == {"../depth3.toml", "../spof.toml",
                                                                             "../pass.toml"}  # fmt: skip


def test_require_is_said_to_be_unused_where_a_layout_has_its_own_table():
    r = run_cli("check", str(ROOT / "examples" / "ci" / "pass.toml"), "--require", "yaw")
    assert r.returncode == 0
    assert "--require not used for" in r.stderr and "pass.toml: it has its own [requirements]" in r.stderr


def test_a_duration_too_short_is_named_with_its_file_beside_other_bad_files(folder):
    Path("short.toml").write_text(Path("pass.toml").read_text() + "duration = 0.001\n")
    Path("typo.toml").write_text(Path("pass.toml").read_text().replace('"yaw"]', '"yawn"]'))
    r = run_cli("check", "short.toml", "typo.toml")
    assert r.returncode == 2
    assert "short.toml: requirements.duration: 0.001 s at 100 Hz is 0.1 samples" in r.stderr
    assert "typo.toml: requirements.observable: 'yawn'" in r.stderr


def test_a_single_point_of_failure_points_to_suggest():
    r = run_cli("check", SPOF, env={"COLUMNS": "200"})
    assert r.returncode == 1
    assert f"a second sensor where one is a single point of failure: observa suggest {SPOF} --add TYPE" in r.stdout
    assert "observa suggest" not in run_cli("check", PASS, env={"COLUMNS": "200"}).stdout
