"""``observa check``: the verdict first, then each layout's requirements
(text for a terminal or a CI log; markdown for a pull-request comment)."""

from __future__ import annotations

import textwrap

from observa.analysis.check import NEW

MARK = {"passed": "✓", "failed": "✗", "skipped": "–"}
STYLE = {"passed": "green", "failed": "red", "skipped": "yellow"}
#: Changes that say what was compared, neither better nor worse.
NOTES = ("new", "renamed")
MD_MARK = {"passed": "✅ passed", "failed": "❌ failed", "skipped": "⏭️ skipped"}


def headline(run) -> str:
    """The answer in one line.

    >>> from observa.analysis.check import CheckRun
    >>> headline(CheckRun(()))
    'PASS: no layout to check'
    """
    n = len(run.checks)
    if not n:
        return "PASS: no layout to check" + (f" ({len(run.unchanged)} unchanged since the ref)" if run.unchanged else "")
    failed = len(run.failed)
    layouts = f"{n} layout{'s' if n > 1 else ''}"
    if failed:
        return f"FAIL: {failed} of {layouts} {'fails its' if failed == 1 else 'fail their'} requirements"
    return f"PASS: {'the' if n == 1 else 'all'} {layouts} {'meets its' if n == 1 else 'meet their'} requirements"


def _ref(run) -> str:
    return run.against.removeprefix("git ref ")


def _title(c) -> str:
    name = f" ({c.name})" if c.name else ""
    return f"{c.source}{name} · {c.view} view" + (f" · requirements from {c.stated_in}" if c.stated_in else "")


def text_lines(run, quiet: bool = False) -> list:
    """``[(indent, status or None, text)]``: what the text report says, line by line."""
    lines = [(0, None if run.passed else "failed", headline(run))]
    for c in run.checks:
        if quiet and c.passed:
            continue
        lines.append((0, "passed" if c.passed else "failed", _title(c)))
        for o in c.outcomes:
            if quiet and o.status != "failed":
                continue
            lines.append((2, o.status, f"{o.requirement}: {o.summary}"))
            lines += [(6, None, f.text) for f in o.failures if f.text != o.summary]
        changes = run.changes.get(c.source, ()) if run.against else ()
        # regressions are the regression outcome's failures, above
        better = [x for x in changes if x.kind not in NOTES and not x.regression]
        notes = [x for x in changes if x.kind in NOTES]
        if not quiet and notes:
            lines.append((2, None, f"against {run.against}:"))
            lines += [(6, None, x.text) for x in notes]
        if better and not quiet:
            lines.append((2, None, f"better than {run.against}:"))
            lines += [(6, None, x.text) for x in better]
    if run.deleted:
        n = len(run.deleted)
        lines.append((0, None, f"{n} layout{'s' if n > 1 else ''} deleted since {_ref(run)}: "
                               + ", ".join(run.deleted)))  # fmt: skip
    if run.unchanged:
        n = len(run.unchanged)
        lines.append((0, None, f"{n} layout{'s' if n > 1 else ''} unchanged since {run.against.removeprefix('git ref ')}"
                               ": not checked"))  # fmt: skip
    spofs = [c for c in run.checks if c.single_points_of_failure]
    if not quiet and spofs:  # from the finding to a fix
        lines.append((0, None, f"a second sensor where one is a single point of failure: observa suggest "
                               f"{spofs[0].source} --add TYPE says where"))  # fmt: skip
    if not quiet and any(o.requirement.startswith("max_sigma") for c in run.checks for o in c.outcomes):
        lines.append((0, None, "σ: the Cramér–Rao bound (units SI, angles in degrees); a bound is no promise "
                               "about one estimator"))  # fmt: skip
    return lines


def render_text(run, quiet: bool = False, file=None) -> None:
    """The text report on the result console, or into ``file`` (plain, 80 columns)."""
    from rich.console import Console
    from rich.markup import escape

    from observa.render.terminal import out

    con = out() if file is None else Console(file=file, width=80, color_system=None, highlight=False)
    width = max(40, con.width)
    for indent, status, text in text_lines(run, quiet):
        mark = f"{MARK[status]} " if status and indent else ""
        lead = " " * indent
        wrapped = textwrap.wrap(mark + text, width - indent, subsequent_indent="  " + " " * len(mark),
                                break_long_words=True, break_on_hyphens=False) or [""]  # fmt: skip
        for k, line in enumerate(wrapped):
            body = escape(line)
            if k == 0 and status:
                style = STYLE[status]
                body = f"[{style}]{escape(mark.strip())}[/{style}] {escape(line[len(mark):])}" if mark else \
                    f"[bold {style}]{body}[/bold {style}]"
            con.print(lead + body, soft_wrap=True)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_markdown(run, texts: dict | None = None) -> str:
    """A pull-request comment: the verdict, then one table row per
    layout and requirement, and the changes when compared."""
    lines = [f"### observa check: {headline(run)}", ""]
    if run.checks:
        lines += ["| layout | requirement | result | details |", "| --- | --- | --- | --- |"]
        for c in run.checks:
            for o in c.outcomes:
                details = o.summary
                more = [f.text for f in o.failures if f.text != o.summary]
                if more:
                    details += "<br>" + "<br>".join(more)
                lines.append(f"| `{_cell(c.source)}` | {_cell(o.requirement)} | {MD_MARK[o.status]} | {_cell(details)} |")
    for c in run.checks:
        changes = [x for x in run.changes.get(c.source, ()) if x.text != NEW] if run.against else []
        if changes:
            lines += ["", f"**Changes in `{c.source}` against {_cell(run.against)}:**", ""]
            lines += [f"- {'**regression**: ' if x.regression else ''}{x.text}" for x in changes]
    if run.deleted:
        lines += ["", f"Deleted since {_cell(_ref(run))}: " + ", ".join(f"`{_cell(p)}`" for p in run.deleted)]
    if run.unchanged:
        lines += ["", f"{len(run.unchanged)} layout(s) unchanged since {run.against.removeprefix('git ref ')}: "
                      "not checked."]  # fmt: skip
    return "\n".join(lines) + "\n"
