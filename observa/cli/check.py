"""``observa check``: a CI gate on layouts' ``[requirements]``."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.report import check_json

from observa.cli.options import VIEWS, UsageError, bundled_or_file, flagged
from observa.vocabulary import CHECK_TOLERANCE

FORMATS = ("text", "json", "junit", "github", "markdown", "sarif", "html")
GLOB = set("*?[")


def gather(arguments: tuple) -> tuple[list, list]:
    """``(paths, problems)``: the layout files that LAYOUT... names, in
    order, once each.  A directory gives its ``*.toml`` files, recursively,
    sorted, skipping hidden folders (``.git``, ``.venv``) and TOML files
    without a ``sensors`` array (named once on stderr); an argument with
    ``* ? [`` that is not a file is expanded as a glob (``**`` recursive),
    for shells and CI runners that pass it on unexpanded.  A ``.yaml`` or
    ``.yml`` file is a robot_localization parameter file: named, or matched
    by a glob when it names an input (a directory's YAML is left alone: a
    ROS package holds many other parameter files)."""
    import glob
    import os
    from pathlib import Path

    paths, problems, skipped = [], [], []
    for arg in arguments:
        p = Path(arg)
        if p.is_dir():
            found = sorted(q for q in p.rglob("*.toml")
                           if q.is_file() and not any(part.startswith(".") for part in q.relative_to(p).parts[:-1]))  # fmt: skip
            layouts = _layouts_only(found, skipped)
            if not layouts:
                problems.append(f"{arg}: a directory without .toml layout files (TOML with a sensors array)")
            paths += layouts
        elif p.exists() or not GLOB & set(arg):
            paths.append(Path(bundled_or_file(arg)))
        else:
            matches = sorted(Path(m) for m in glob.glob(arg, recursive=True) if Path(m).is_file())
            if not matches:
                problems.append(f"{arg}: no file matches")
            paths += _layouts_only([m for m in matches if not is_parameter_file(m)], skipped)
            paths += [m for m in matches if is_parameter_file(m) and _names_inputs(m)]  # a glob's other YAML: not ours
    seen, out = set(), []
    for p in paths:
        key = os.path.normpath(p).replace(os.sep, "/")
        if key not in seen:
            seen.add(key)
            out.append(key)
    if skipped:
        import sys

        names = sorted({os.path.normpath(p).replace(os.sep, "/") for p in skipped})
        sys.stderr.write(f"observa: note: not layouts (no sensors array), skipped: {', '.join(names)}\n")
    return out, problems


def is_parameter_file(path) -> bool:
    """A YAML file: read as robot_localization parameters."""
    return str(path).endswith((".yaml", ".yml"))


def _names_inputs(path) -> bool:
    """Whether a YAML file found in a directory is robot_localization's: it
    names an input (``odom0:``, ``imu1:``) at the start of a line."""
    import re

    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return False
    return re.search(r"^\s*(odom|pose|twist|imu)[0-9]+\s*:", text, re.MULTILINE) is not None


def _layouts_only(found: list, skipped: list) -> list:
    """The files of ``found`` that are layouts: a TOML file that parses and
    has no ``sensors`` array (a pyproject.toml) goes to ``skipped``; one
    that does not parse stays, for the reader to report."""
    import tomllib

    out = []
    for p in found:
        try:
            with open(p, "rb") as fh:
                data = tomllib.load(fh)
        except (OSError, ValueError):
            out.append(p)
            continue
        (out if isinstance(data.get("sensors"), list) else skipped).append(p)
    return out


def parse_states(text: str) -> tuple:
    """``--require "p_z, roll pitch"`` -> ``("p_z", "roll", "pitch")``."""
    states = tuple(s for s in text.replace(",", " ").split() if s)
    if not states:
        raise UsageError("--require: give state names, e.g. --require p_z,roll,pitch")
    return states


def load(paths: list, require: tuple | None, view: str | None):
    """``(jobs, texts, problems)``: each layout with the requirements it is
    judged by, its text, and every problem of every file (all reported at once)."""
    from observa.analysis.check import Job, state_problems
    from observa.cli.options import warn
    from observa.errors import LayoutError
    from observa.layout import Requirements
    from observa.layout.reading import layout_from_dict, read_table

    jobs, texts, problems, own = [], {}, [], []
    for path in paths:
        if is_parameter_file(path):
            found, more = _ros_jobs(path, require)
            jobs += found
            problems += more
            if found:
                from pathlib import Path

                texts[path] = Path(path).read_text(encoding="utf-8-sig")
            continue
        try:
            table = read_table(path)
            lay = layout_from_dict(table, path)
        except LayoutError as exc:
            problems += exc.problems
            continue
        warn(lay.warnings)
        stated_in = ""
        req = lay.requirements
        if req is None:
            if require is None:
                problems.append(f"{path}: no [requirements] table: add one (docs/ci.md) or give --require STATES")
                continue
            req, stated_in = Requirements(view=view or "local", observable=require), "--require"
        elif require is not None:
            own.append(path)
        found = state_problems(lay, req, stated_in)
        if found:
            problems += found
            continue
        sensors = table.get("sensors") if isinstance(table.get("sensors"), list) else None
        jobs.append(Job(lay, req, sensors, stated_in))
        from pathlib import Path

        texts[path] = Path(path).read_text(encoding="utf-8-sig")
    if own:  # --require fills in; a layout's own table wins, and the user should know
        shown = ", ".join(str(p) for p in own[:3]) + (f" and {len(own) - 3} more" if len(own) > 3 else "")
        warn((f"--require not used for {shown}: {'each has' if len(own) > 1 else 'it has'} its own "
              "[requirements]",))  # fmt: skip
    return jobs, texts, problems


def _ros_jobs(path: str, require: tuple | None) -> tuple[list, list]:
    """A robot_localization file's nodes, each with the requirements it is judged by."""
    from observa.analysis.check.ros import RosJob, read_requirements, sidecar_of, variable_problems
    from observa.cli.options import warn
    from observa.errors import LayoutError
    from observa.layout import Requirements
    from observa.layout.ros import describe_problem, read_ros

    try:
        config = read_ros(path)
    except LayoutError as exc:
        return [], exc.problems
    warn(tuple(describe_problem(path, p) for p in config.warnings))
    req, nodes, problems = read_requirements(path)
    if problems:
        return [], problems
    stated = ""
    if req is None:
        if require is None:
            return [], [f"{path}: no requirements: give --require VARIABLES (x,y,yaw) or a sidecar "
                        f"{sidecar_of(path).name} with [requirements] (docs/ros.md)"]  # fmt: skip
        problems = variable_problems(require, f"{path}: --require")
        if problems:
            return [], problems
        req, stated = Requirements(view="ros", observable=require), "--require"
    names = [n.name for n in config.nodes]
    chosen = nodes or names
    unknown = [n for n in chosen if n not in names]
    if unknown:
        from observa.vocabulary import did_you_mean

        return [], [f"{sidecar_of(path)}: requirements.node: {n!r} is not a filter node of {path}"
                    f"{did_you_mean(n, names)}" for n in unknown]  # fmt: skip
    return [RosJob(path, config, n, req, stated) for n in chosen], []


@click.command()
@click.argument("layouts", nargs=-1, required=True, metavar="LAYOUT...")
@click.option("--require", default=None, metavar="STATES",
              help="For layouts without [requirements]: these states must be observable (p_z,roll,pitch).")
@click.option("--view", type=click.Choice(VIEWS), default=None,
              help="The view of --require's states (a [requirements] table names its own)  [default: local]. "
                   "emission: the linear matrix in feature states; local: the Jacobian at one operating point; "
                   "dynamic: over a window of time under the motion model.")
@click.option("--format", "fmt", type=click.Choice(FORMATS), default="text", show_default=True,
              help="text; json (the contract keys); junit (a testcase per layout and requirement); github "
                   "(workflow annotations at the TOML line); markdown (a pull-request comment); sarif; html (one "
                   "page, a section per layout: a CI artefact).")
@click.option("--json", "as_json", is_flag=True, help="The same as --format json.")
@click.option("-o", "--output", "output", default=None, metavar="FILE", help="Write the report to FILE, not stdout.")
@click.option("--baseline", default=None, metavar="FILE",
              help="Compare with a stored result; a regression fails (a state observable before and not now, "
                   "a σ worse by more than --tolerance).")
@click.option("--update-baseline", is_flag=True, help="Write this run's results to --baseline FILE.")
@click.option("--tolerance", type=click.FloatRange(0, 10), default=CHECK_TOLERANCE, show_default=True,
              help="How much worse (relative) a σ may get against the baseline or --diff REF.")
@click.option("--all-states", is_flag=True,
              help="Regressions on every state of the view, not only those the requirements name.")
@click.option("--diff", "ref", default=None, metavar="REF",
              help="Only layouts changed since git REF, each compared with its version there.")
@click.option("--jobs", type=click.IntRange(min=1), default=None,
              help="Processes for a large batch  [default: one per core, when the work pays for it].")
@click.option("--quiet", is_flag=True, help="Text: only the summary and the failures.")
def check(layouts: tuple, require: str | None, view: str | None, fmt: str, as_json: bool, output: str | None,
          baseline: str | None, update_baseline: bool, tolerance: float, all_states: bool, ref: str | None,
          jobs: int | None, quiet: bool) -> int:  # fmt: skip
    """Judge layouts against their [requirements]: exit 0 when all pass, 1
    when one fails, 2 on bad input.

    LAYOUT... are files, directories (their .toml files, recursively) and
    globs; a .yaml file is a robot_localization parameter file, each filter
    node judged on its variables (docs/ros.md).

    \b
    Examples:
        observa check layouts/robosub.toml --require p_z,roll,pitch,yaw
        observa check layouts --require roll,pitch --format github
        observa check layouts --require p_z --baseline base.json --update-baseline
        observa check layouts --require p_z --format markdown --output comment.md
        observa check layouts --require roll,pitch --format html -o report.html
    (--diff origin/main: only what a pull request changed; docs/ci.md)
    """
    from observa.errors import LayoutError

    if as_json:
        fmt = "json"
    if view is not None and require is None:
        raise UsageError("--view: the view of --require's states; a [requirements] table names its own view")
    if update_baseline and not baseline:
        raise UsageError("--update-baseline: give --baseline FILE to write")
    if ref is not None and baseline:
        raise UsageError("--diff and --baseline: compare with one of them")
    if fmt == "html":  # before any work: the page needs Jinja2
        from observa.errors import InputError
        from observa.render import html

        try:
            html.require(plotly=False)
        except InputError as exc:
            raise UsageError(f"--format html {exc}") from None
    paths, problems = gather(layouts)
    jobs_, texts, more = load(paths, parse_states(require) if require is not None else None, view)
    problems += more
    if (baseline or ref) and any(is_parameter_file(p) for p in paths):
        raise UsageError(f"--{'baseline' if baseline else 'diff'}: compares layouts; a robot_localization file "
                         "is judged on its own (give layouts only)")  # fmt: skip
    stored = _read_baseline(baseline, must_exist=not update_baseline) if baseline else None
    if problems:
        raise LayoutError(problems)
    from dataclasses import replace

    from observa.analysis.check import CheckRun, check_all, snapshot

    compare_sigma = baseline is not None or ref is not None
    jobs_ = [replace(j, with_sigma=compare_sigma) for j in jobs_]
    unchanged, deleted, notes = (), (), {}
    if ref is not None:
        from observa.analysis.check.history import changed_since, deleted_layouts
        from observa.errors import InputError

        try:
            jobs_, unchanged, olds, notes = changed_since(jobs_, texts, ref)
            deleted = deleted_layouts(layouts, ref)
        except InputError as exc:
            raise flagged(exc, ref) from None
    checks = check_all(jobs_, jobs)
    changes, against = {}, ""
    if baseline is not None:
        from observa.report import baseline as stored_file

        keys = {c.source: stored_file.key(c.source, baseline) for c in checks}
        if not update_baseline:
            _warn_unmatched(baseline, stored, keys)
            before = {c.source: stored.get(keys[c.source]) for c in checks}
            checks, changes, against = _compared(checks, before, tolerance, baseline, all_states)
        else:
            snapshots = {keys[c.source]: snapshot(c) for c in checks}
            _write_baseline(baseline, stored_file.content(snapshots, stored), len(checks))
    elif ref is not None:
        checks, changes, against = _compared(checks, olds, tolerance, f"git ref {ref}", all_states)
        for source, extra in notes.items():
            changes[source] = extra + tuple(x for x in changes[source] if not (extra and x.kind == "new"))
    run = CheckRun(tuple(checks), changes, against, unchanged, tolerance, deleted)
    _emit(run, fmt, output, texts, quiet)
    return 0 if run.passed else 1


def _read_baseline(path: str, must_exist: bool) -> dict:
    """The baseline's layouts; ``{}`` for a file not written yet when
    ``must_exist`` is false (--update-baseline writes it)."""
    from pathlib import Path

    from observa.cli.options import warn
    from observa.errors import InputError
    from observa.report import baseline as stored_file

    if not must_exist and not Path(path).exists():
        return {}
    try:
        return stored_file.read(path)
    except InputError as exc:
        if not must_exist:  # rewritten whole
            warn([f"{exc}: its entries are not kept"])
            return {}
        raise InputError(f"{exc}; write one with --update-baseline") from None


def _warn_unmatched(path: str, stored: dict, keys: dict) -> None:
    """On stderr: baseline entries no layout given matches, and layouts the
    baseline lacks (keys are relative to the baseline's folder)."""
    from observa.cli.options import warn

    given = set(keys.values())
    extra = sorted(k for k in stored if k not in given)
    missing = [source for source, k in keys.items() if k not in stored]
    if extra:
        warn([f"{path}: {len(extra)} entr{'ies' if len(extra) > 1 else 'y'} no layout given matches: "
              f"{', '.join(extra[:5])}{' ...' if len(extra) > 5 else ''} (names are relative to the baseline's "
              "folder)"])  # fmt: skip
    if missing:
        warn([f"{path}: no entry for {', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}: new, "
              "nothing to compare with"])  # fmt: skip


def _write_baseline(path: str, data: dict, judged: int) -> None:
    import sys

    from observa.report import baseline as stored_file

    stored_file.write(path, data)
    n, kept = judged, len(data["layouts"]) - judged
    more = f"; {kept} other entr{'ies' if kept > 1 else 'y'} kept" if kept else ""
    sys.stderr.write(f"observa: baseline written to {path} ({n} layout{'s' if n != 1 else ''}{more})\n")


def _compared(checks: list, before: dict, tolerance: float, against: str, all_states: bool):
    from observa.analysis.check import compare, with_changes

    out, changes = [], {}
    for c in checks:
        found = compare(before.get(c.source), c, tolerance, all_states)
        changes[c.source] = found
        out.append(with_changes(c, found, against))
    return out, changes, against


def _emit(run, fmt: str, output: str | None, texts: dict, quiet: bool) -> None:
    import sys

    if fmt == "text":
        from observa.render.check import render_text

        if output is None:
            render_text(run, quiet=quiet)
            return
        from io import StringIO

        buffer = StringIO()
        render_text(run, quiet=quiet, file=buffer)
        text = buffer.getvalue()
    elif fmt == "json":
        import json

        from observa.cli.commands import to_json

        # the report holds no NaN or infinity (a σ without a bound is null): strict JSON
        text = json.dumps(to_json("check", run), sort_keys=True, indent=2, allow_nan=False) + "\n"
    else:
        from observa.render import ci
        from observa.render.check import render_markdown

        renderer = {"junit": ci.junit, "github": ci.github, "sarif": ci.sarif, "markdown": render_markdown,
                    "html": _html}[fmt]  # fmt: skip
        text = renderer(run, texts)
    if output is None:
        sys.stdout.write(text)
    else:
        _write(output, text)
        sys.stderr.write(f"observa: {fmt} report written to {output}\n")


def _html(run, texts: dict) -> str:
    from observa.cli.options import command_text, made_at
    from observa.render.check import headline
    from observa.render.html import check_page

    return check_page(check_json(run), headline(run), command_text(click.get_current_context()), made_at())


def _write(path: str, text: str) -> None:
    from observa.errors import InputError

    try:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as exc:
        raise InputError(f"--output {path}: cannot write: {exc.strerror or exc}") from None


SPEC = Command(
    check,
    check_json,
    contract=("layouts", "passed"),
    examples=(("layouts/robosub.toml", "--require", "p_z,roll"), ("examples/ci",)),
    values={"--require": "p_z,roll", "--output": "{tmp}/check.out", "--baseline": "{tmp}/baseline.json",
            "--tolerance": "0.2", "--diff": "HEAD", "--jobs": "1"},
)
