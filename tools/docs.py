"""Run the shell examples in README.md and docs/*.md; check or rewrite their output.

    python tools/docs.py --check    # exit 1 naming every stale block
    python tools/docs.py --update   # write what the program prints today
    python tools/docs.py --check docs/views.md   # only some files

The convention: a fenced block whose info string is ``console``, made of
commands (lines starting with ``$ observa``) each followed by its output::

    ```console
    $ observa rank layouts/depth4.toml --quiet
    ...the output, exactly as printed...
    ```

Each command runs in this process (``observa.cli.main``) from the
repository root with ``COLUMNS=80`` and no colour; stdout and stderr are
shown together, as a terminal shows them.  Two shell endings are
understood: ``| head -n N`` keeps the first N lines, and ``; echo $?``
prints the exit code after the output.  A command whose exit code is not
0 must end in ``; echo $?``, so that a failing example cannot pass for a
working one.  Trailing spaces and trailing blank lines do not count
(editors strip them).

The other fenced blocks are not run; a ``$ observa`` line in one of them
is an error (it would be a command nobody checks).  Commands quoted in
the prose (`` `observa rank LAYOUT --view local` ``) are checked only for
existing: the command and its options must parse (``--help`` is appended,
so nothing is computed); a span with ``…`` is left alone.
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import io
import os
import re
import shlex
import sys
from dataclasses import dataclass, field
from pathlib import Path
from unittest import mock

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # the checkout's observa, installed or not
ENV = {"COLUMNS": "80", "LINES": "50", "NO_COLOR": "1"}
UNSET = ("FORCE_COLOR", "CLICOLOR_FORCE", "TTY_COMPATIBLE", "JUPYTER_COLUMNS")
FENCE = re.compile(r"^(\s*)(`{3,}|~{3,})\s*([\w+-]*)")
HEAD = re.compile(r"\|\s*head\s+(?:-n\s*|-)(\d+)\s*$")
ECHO = re.compile(r";\s*echo\s+\$\?\s*$")
INLINE = re.compile(r"(?<!`)`(observa [^`]+)`(?!`)")


def doc_files() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


@dataclass
class Command:
    line: str  # as written after "$ "
    argv: list
    head: int | None
    echo: bool
    shown: list = field(default_factory=list)  # the output lines in the file


@dataclass
class Block:
    path: Path
    start: int  # index of the opening fence line
    end: int  # index of the closing fence line
    commands: list

    @property
    def where(self) -> str:
        return f"{_name(self.path)}:{self.start + 1}"


def _name(path: Path) -> str:
    """A path as the messages show it: from the repository root when inside it."""
    try:
        return str(path.resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def parse_command(line: str) -> Command:
    """``observa ARGS [| head -n N] [; echo $?]`` into its parts."""
    rest, echo = ECHO.sub("", line), bool(ECHO.search(line))
    head = None
    m = HEAD.search(rest)
    if m:
        head, rest = int(m.group(1)), rest[: m.start()]
    argv = shlex.split(rest)
    if not argv or argv[0] != "observa" or any(t in ("|", ";", "&&", ">", "<") for t in argv):
        raise ValueError(f"not a plain observa command: {line!r}")
    return Command(line, argv[1:], head, echo)


def find_blocks(path: Path) -> tuple[list, list]:
    """The console blocks of one file, and its problems (stray commands)."""
    lines = path.read_text(encoding="utf-8").split("\n")
    blocks, problems = [], []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, info = m.groups()
        j = i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        body = lines[i + 1 : j]
        where = f"{_name(path)}:{i + 1}"
        if info == "console":
            commands = []
            for k, text in enumerate(body):
                stripped = text[len(indent):] if text.startswith(indent) else text
                if stripped.startswith("$ "):
                    try:
                        commands.append(parse_command(stripped[2:]))
                    except ValueError as exc:
                        problems.append(f"{where}: {exc}")
                elif commands:
                    commands[-1].shown.append(stripped)
                elif stripped.strip():
                    problems.append(f"{where}: output before the first '$ observa' line")
            if commands:
                blocks.append(Block(path, i, j, commands))
            else:
                problems.append(f"{where}: a console block without a '$ observa' command")
        elif any(t.lstrip().startswith("$ observa") for t in body):
            problems.append(f"{where}: a '$ observa' line outside a console block is never run; "
                            "fence it as ```console")  # fmt: skip
        i = j + 1
    return blocks, problems


@contextlib.contextmanager
def _at_root():
    """The repository root, the fixed environment, fresh consoles."""
    before = os.getcwd()
    env = {k: v for k, v in os.environ.items() if k not in UNSET}
    env.update(ENV)
    # what a doc shows is what the program finds given the time, never what
    # a busy machine's time budget cut short (rank's exact condition)
    with mock.patch.dict(os.environ, env, clear=True), mock.patch("observa.vocabulary.CONDITION_SECONDS", 600.0):
        os.chdir(ROOT)
        try:
            _clear_consoles()
            yield
        finally:
            _clear_consoles()
            os.chdir(before)


def _clear_consoles() -> None:
    """Consoles read the environment when made: drop any cached one.  Every
    cached function of the terminal module counts, whatever it is called."""
    try:
        from observa.render import terminal
    except ImportError:
        return
    for value in vars(terminal).values():
        if callable(getattr(value, "cache_clear", None)) and hasattr(value, "cache_info"):
            value.cache_clear()


def run(command: Command) -> tuple[list, int]:
    """The output lines ``observa ARGS`` prints today, and its exit code."""
    from observa.cli import main

    buffer = io.StringIO()
    code = 0
    with _at_root(), contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(buffer):
        try:
            main(list(command.argv))
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    lines = _tidy(buffer.getvalue().split("\n"))
    if command.head is not None:
        lines = lines[: command.head]
    if command.echo:
        lines.append(str(code))
    return lines, code


def _tidy(lines: list) -> list:
    lines = [line.rstrip() for line in lines]
    while lines and not lines[-1]:
        lines.pop()
    return lines


def check_inline(path: Path) -> list:
    """Commands quoted in the prose: the command and its options must exist."""
    from observa.cli import main

    problems = []
    text = path.read_text(encoding="utf-8")
    # fenced blocks are not prose
    prose = re.sub(r"^(`{3,}|~{3,}).*?^\1", "", text, flags=re.S | re.M)
    for span in dict.fromkeys(INLINE.findall(prose)):
        if "…" in span or "..." in span:
            continue
        try:
            argv = shlex.split(span.replace("\\|", "|"))[1:]
        except ValueError:
            continue
        argv = [a for a in argv if a != "|"]
        buffer = io.StringIO()
        code = 0
        with _at_root(), contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(buffer):
            try:
                main([*argv, "--help"])
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else 1
        if code != 0:
            message = [m for m in buffer.getvalue().splitlines() if m.strip()]
            said = next((m for m in message if m.startswith("Error")), message[-1] if message else f"exit {code}")
            problems.append(f"{_name(path)}: `{span}` does not parse: {said}")
    return problems


def process(paths: list, update: bool) -> list:
    """Check (or rewrite) the given files; the problems found."""
    problems = []
    for path in paths:
        blocks, found = find_blocks(path)
        problems += found
        problems += check_inline(path)
        lines = path.read_text(encoding="utf-8").split("\n")
        replacements = []
        for block in blocks:
            new_body, stale, failed = [], [], False
            indent = FENCE.match(lines[block.start]).group(1)
            for command in block.commands:
                output, code = run(command)
                if code != 0 and not command.echo:
                    problems.append(f"{block.where}: `observa {shlex.join(command.argv)}` exits {code}; "
                                    f"show it with '; echo $?' or fix the command:\n    "
                                    + "\n    ".join(output[-5:]))  # fmt: skip
                    failed = True
                if _tidy(command.shown) != output:
                    stale.append((command, output))
                new_body += [indent + "$ " + command.line] + [indent + o if o else o for o in output]
            if failed:
                continue
            for command, output in stale:
                if update:
                    continue
                diff = difflib.unified_diff(_tidy(command.shown), output, "shown", "printed today", lineterm="", n=1)
                shown = list(diff)
                more = f"\n    ... {len(shown) - 40} more diff lines" if len(shown) > 40 else ""
                problems.append(f"{block.where}: stale output of `$ {command.line}` "
                                f"(python tools/docs.py --update rewrites it)\n    "
                                + "\n    ".join(shown[:40]) + more)  # fmt: skip
            if update and stale:
                replacements.append((block.start + 1, block.end, new_body))
                print(f"updated {block.where}")
        if replacements:
            for start, end, body in reversed(replacements):
                lines[start:end] = body
            path.write_text("\n".join(lines), encoding="utf-8")
    return problems


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="exit 1 when a shown output is stale")
    mode.add_argument("--update", action="store_true", help="rewrite the shown outputs")
    parser.add_argument("files", nargs="*", type=Path, help="default: README.md and docs/*.md")
    args = parser.parse_args(argv)
    paths = [p.resolve() for p in args.files] or doc_files()
    problems = process(paths, update=args.update)
    for problem in problems:
        print(problem, file=sys.stderr)
    count = sum(len(find_blocks(p)[0]) for p in paths)
    if problems:
        print(f"{len(problems)} problem(s) in {len(paths)} file(s)", file=sys.stderr)
        return 1
    print(f"{count} console block(s) in {len(paths)} file(s): " + ("up to date" if args.check else "written"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
