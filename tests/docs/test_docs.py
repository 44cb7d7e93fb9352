"""The README's and docs/'s examples are the program's real output
(tools/docs.py), and the tool itself notices what it should."""

from __future__ import annotations

import importlib.util
import re
import sys
import tomllib
from pathlib import Path

import pytest

from observa.layout import layout_from_dict

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("observa_docs_tool", ROOT / "tools" / "docs.py")
docs = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = docs  # dataclasses look their module up there
_spec.loader.exec_module(docs)


def test_every_shown_output_is_todays():
    problems = docs.process(docs.doc_files(), update=False)
    assert not problems, "\n".join(problems) + "\nrun: python tools/docs.py --update"


def test_readme_at_most_15_kb():
    assert (ROOT / "README.md").stat().st_size <= 15 * 1024


def test_readme_layout_example_is_a_valid_layout():
    """The TOML block that lists every key, [requirements] and [mounting] included."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"^```toml\n(.*?)^```", text, flags=re.S | re.M)
    assert len(blocks) == 1
    lay = layout_from_dict(tomllib.loads(blocks[0]), "README.md")
    assert lay.requirements.redundancy == 1 and lay.requirements.max_sigma == (("p_z", 0.01),)
    assert lay.mounting.box == ((-0.5, -0.3, -0.2), (0.5, 0.3, 0.2))
    assert {s.type for s in lay.sensors} == {"accelerometer", "magnetometer"}


def test_the_docs_have_examples():
    counts = {p.name: len(docs.find_blocks(p)[0]) for p in docs.doc_files()}
    assert counts["README.md"] >= 5
    assert sum(counts.values()) >= 10


# -- the tool ------------------------------------------------------------------


def page(tmp_path, body: str) -> Path:
    path = tmp_path / "page.md"
    path.write_text(body, encoding="utf-8")
    return path


QUIET = "$ observa rank layouts/depth4.toml --quiet"


def test_stale_output_is_named_and_update_rewrites_it(tmp_path):
    path = page(tmp_path, f"# A page\n\n```console\n{QUIET}\nrank 99 of 10\n```\n\nafter\n")
    problems = docs.process([path], update=False)
    assert len(problems) == 1 and "page.md:3: stale output of `$ observa rank" in problems[0]
    assert "-rank 99 of 10" in problems[0]
    assert docs.process([path], update=True) == []
    text = path.read_text(encoding="utf-8")
    assert "rank 99" not in text and "rank 4 of 10 states" in text and text.endswith("```\n\nafter\n")
    assert docs.process([path], update=False) == []


def test_trailing_spaces_do_not_count(tmp_path):
    path = page(tmp_path, f"```console\n{QUIET}\n```\n")
    docs.process([path], update=True)
    text = path.read_text(encoding="utf-8").replace("\n```", "   \n\n```")
    path.write_text(text, encoding="utf-8")
    assert docs.process([path], update=False) == []


def test_a_failing_command_must_show_its_exit_code(tmp_path):
    bad = "$ observa rank tests/bad_layouts/nan.toml"
    path = page(tmp_path, f"```console\n{bad}\n```\n")
    problems = docs.process([path], update=True)
    assert len(problems) == 1 and "exits 2" in problems[0]
    assert path.read_text(encoding="utf-8") == f"```console\n{bad}\n```\n"  # not rewritten
    path = page(tmp_path, f"```console\n{bad}; echo $?\n```\n")
    assert docs.process([path], update=True) == []
    lines = path.read_text(encoding="utf-8").splitlines()
    assert lines[2].startswith("observa: error") and lines[-2] == "2"


def test_head_keeps_the_first_lines(tmp_path):
    path = page(tmp_path, "```console\n$ observa rank layouts/depth4.toml --json | head -n 3\n```\n")
    docs.process([path], update=True)
    assert path.read_text(encoding="utf-8").splitlines()[2:5] == ["{", '  "centripetal": "full",', '  "combinations": [],']


def test_commands_nobody_runs_are_refused(tmp_path):
    path = page(tmp_path, "```sh\n$ observa rank layouts/depth4.toml\n```\n\n```console\n$ ls\n```\n")
    problems = docs.process([path], update=False)
    assert any("outside a console block" in p for p in problems)
    assert any("not a plain observa command" in p for p in problems)


def test_inline_commands_must_exist(tmp_path):
    path = page(tmp_path, "Try `observa rank LAYOUT --view local` or `observa rnak x` or `observa rank x --sigmas`.\n")
    problems = docs.process([path], update=False)
    assert len(problems) == 2
    assert "`observa rnak x` does not parse" in problems[0] and "--sigmas" in problems[1]


@pytest.mark.parametrize("line, argv, head, echo", [
    ("observa rank a.toml", ["rank", "a.toml"], None, False),
    ("observa rank a.toml --json | head -n 7", ["rank", "a.toml", "--json"], 7, False),
    ("observa rank 'my file.toml'; echo $?", ["rank", "my file.toml"], None, True),
])  # fmt: skip
def test_parse_command(line, argv, head, echo):
    c = docs.parse_command(line)
    assert (c.argv, c.head, c.echo) == (argv, head, echo)


def test_json_md_names_every_command_and_its_contract_keys():
    """docs/json.md's list is the commands' declarations (observa.cli.commands):
    each command with a --json output, and each key of its contract."""
    import re

    from observa.cli.commands import SPECS, schema_names

    text = (ROOT / "docs" / "json.md").read_text(encoding="utf-8")
    missing = [name for name in schema_names() if f"observa {name}" not in text]
    assert missing == []
    for name in schema_names():
        for key in SPECS[name].contract:
            assert re.search(rf"\b{key}\b", text), f"docs/json.md: {name}'s contract key {key!r}"
