"""``observa sweep``: a trade study over the product of a spec's ``[[vary]]`` tables."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.cli.options import UsageError, emit, flagged, json_option, plot_checked, quiet_option, where_from, where_option
from observa.report.sweep import sweep_json


@click.command()
@click.argument("spec", type=click.Path(dir_okay=False, path_type=str))
@click.option("-o", "--output", default=None, metavar="RESULTS.csv|.json",
              help="The results, one row per design, written as chunks complete (RESULTS.part) and renamed "
                   "into place at the end  [default: none kept; only the front is shown]")
@click.option("--resume", is_flag=True, help="Compute only the designs -o's interrupted sweep lacks.")
@click.option("--force", is_flag=True, help="Allow more than a million designs.")
@where_option
@click.option("--plot", "plot_path", default=None, metavar="FILE.png", help="Cost against the worst σ; the front marked.")
@json_option
@quiet_option
def sweep(spec: str, output: str | None, resume: bool, force: bool, workers: int | None, scheduler: str | None,
          dashboard: bool, plot_path: str | None, as_json: bool, quiet: bool) -> int:  # fmt: skip
    """A trade study: every design of SPEC's [[vary]] tables, its cost and σ, and the Pareto front.

    Designs run in chunks on --workers N processes of this machine, or on
    the dask cluster at --scheduler ADDRESS (docs/scale.md); each chunk is
    kept in RESULTS.part as it completes, and --resume computes the rest.

    \b
    Examples:
        observa sweep layouts/sweeps/robosub_grades.toml
        observa sweep layouts/sweeps/robosub_grades.toml -o grades.csv --json
        observa sweep layouts/sweeps/robosub_grades.toml -o grades.csv --resume
    """
    import sys
    import tempfile

    from observa.analysis.sweep import open_store, read_spec, run_sweep
    from observa.errors import InputError
    from observa.render.sweep import SweepBar, plot_front, render_sweep

    if resume and not output:
        raise UsageError("--resume: give the -o of the interrupted sweep")
    where = where_from(workers, scheduler, dashboard)
    spec_ = read_spec(spec, force=force)
    plot_checked(plot_path)
    scratch = None
    if output is None:  # nothing kept: the rows stream through a folder of our own, removed after
        scratch = tempfile.TemporaryDirectory(prefix="observa-sweep-")
        path = f"{scratch.name}/results.csv"
    else:
        path = output
    try:
        store = open_store(path, spec_, resume)
        bar = None if as_json or quiet else SweepBar.on(sys.stderr)

        def show(line: str) -> None:
            sys.stderr.write(f"observa: {line}\n")

        try:
            report = run_sweep(spec_, store, where, progress=bar, show=show)
        except KeyboardInterrupt:
            if bar:
                bar.close()
            if output:
                sys.stderr.write(f"observa: interrupted; {store.count:,} of {spec_.designs:,} designs are kept in "
                                 f"{store.journal}: the same command with --resume computes the rest\n")  # fmt: skip
            else:
                sys.stderr.write("observa: interrupted (without -o nothing was kept)\n")
            raise click.exceptions.Exit(130) from None  # the shell's code for Ctrl-C, without click's "aborted"
        finally:
            if bar:
                bar.close()
        for note in report.notes:
            show(note)
        if plot_path:
            try:
                plot_front(report, path, plot_path)
            except InputError as exc:
                raise flagged(exc, plot_path) from None
            show(f"plot written to {plot_path}")
    finally:
        if scratch is not None:
            scratch.cleanup()
    if output is None:
        from dataclasses import replace

        report = replace(report, output="")
    return emit(report, as_json, "sweep", render_sweep, quiet=quiet)


SPEC = Command(
    sweep,
    sweep_json,
    contract=("designs", "columns", "front"),
    examples=(("layouts/sweeps/robosub_grades.toml",),),
    values={"--output": "{tmp}/sweep.csv", "--workers": "1", "--plot": "{tmp}/front.png"},
    layout=False,
)
