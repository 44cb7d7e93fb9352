"""``observa sweep``: the front first (cost against σ), then where the rows are."""

from __future__ import annotations

from observa.render.terminal import out
from observa.render.text import escape

#: Front designs the table shows (the rest are in the results file).
SHOWN = 12


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.3g}"
    if isinstance(v, (list, tuple)):
        return ",".join(_value(x) for x in v)
    return str(v)


def _sigma(state: str, value) -> str:
    from observa.report.units import shown_value

    return "—" if value is None else f"{shown_value(state, value):.3g}"


def objective_words(spec) -> str:
    """What the front weighs cost against, in words."""
    from observa.report.units import shown_unit

    bounds = dict(spec.max_sigma)
    parts = []
    if bounds:
        req = ", ".join(f"{t} {b:g} {shown_unit(t) if t in ('roll', 'pitch', 'yaw') else _unit(spec, t)}".rstrip()
                        for t, b in spec.max_sigma)  # fmt: skip
        parts.append(f"the worst σ relative to its requirement ({req})")
    rest = [t for t in spec.targets if t not in bounds]
    if rest:
        parts.append("σ " + ", ".join(rest))
    return "cost against " + " and ".join(parts)


def _unit(spec, state: str) -> str:
    from observa.report.sweep import target_units

    return target_units(spec).get(state, "")


def render_sweep(r, quiet: bool = False) -> None:
    from rich import box
    from rich.table import Table

    from observa.report.units import shown_unit

    con = out()
    spec = r.spec
    where = f"results in {r.output}" if r.output else "no results file (-o keeps one)"
    if quiet:
        con.print(f"{escape(spec.source)}: {r.designs:,} designs, {len(r.front)} on the front; {escape(where)}",
                  soft_wrap=True)  # fmt: skip
        return
    sizes = " × ".join(f"{len(v.values)} {v.column}" for v in spec.vary)
    what = (f"{spec.view} view, σ of one set of readings" if spec.analysis == "rank"
            else f"bound after {spec.duration:g} s of {spec.motion} motion")  # fmt: skip
    con.print(f"[bold]{escape(spec.source)}[/bold] · sweep of {escape(spec.base_source)} · {r.designs:,} designs "
              f"({escape(sizes)}); {what}")  # fmt: skip
    unreached = r.designs - r.feasible
    reach = f"{r.feasible:,} of {r.designs:,} designs reach every target" if unreached else "every design reaches every target"
    con.print(f"[bold]{len(r.front)} on the front[/bold] of {escape(objective_words(spec))}; {reach}")
    if spec.max_sigma:
        best = r.meeting
        n = len(spec.vary)
        con.print(f"[bold]cheapest meeting every requirement: design {best[0]}, cost {best[n + 1]:g}[/bold]"
                  if best is not None else "[bold]no design meets every requirement[/bold]")  # fmt: skip
    if r.front:
        table = Table(box=box.SIMPLE_HEAD, padding=(0, 0, 0, 1), pad_edge=False, show_edge=False)
        table.add_column("design", justify="right", no_wrap=True)
        table.add_column("cost", justify="right", no_wrap=True)
        for v in spec.vary:
            table.add_column(escape(v.column), justify="right", no_wrap=True)
        units = {}
        for t in spec.targets:
            unit = shown_unit(t) if t in ("roll", "pitch", "yaw") else _unit(spec, t)
            units[t] = unit
            table.add_column(escape(f"σ {t}\n{unit}"), justify="right", no_wrap=True)
        n = len(spec.vary)
        k = len(spec.targets)
        shown = sorted(r.front, key=lambda row: (row[n + 1], row[0]))
        lines = []
        for row in shown[:SHOWN]:
            values = [escape(_value(v)) for v in row[1: 1 + n]]
            sigma = [_sigma(t, s) for t, s in zip(spec.targets, row[2 + n: 2 + n + k])]
            table.add_row(str(row[0]), f"{row[n + 1]:g}", *values, *sigma)
            lines.append(" · ".join([f"design {row[0]}", f"cost {row[n + 1]:g}"]
                                    + [f"{escape(v.column)} {x}" for v, x in zip(spec.vary, values)]
                                    + [f"σ {t} {x} {units[t]}".rstrip() for t, x in zip(spec.targets, sigma)]))
        if _natural_width(table) <= con.width:
            con.print(table)
        else:  # too many columns for the terminal: one design a line, wrapped between its items
            for line in lines:
                con.print(line)
        if len(shown) > SHOWN:
            con.print(f"... and {len(shown) - SHOWN} more on the front (pareto = true in the results)")
    done = f"{r.computed:,} designs computed" + (f", {r.kept:,} kept from the interrupted run" if r.kept else "")
    if not r.computed and not r.kept:
        done = "nothing to compute"
    con.print(f"{done} {escape(r.where)}; {escape(where)}" if r.computed else f"{done}; {escape(where)}")  # fmt: skip


def _natural_width(table) -> int:
    """The widest line of ``table`` drawn without a width limit."""
    import io

    from rich.console import Console

    wide = Console(width=10_000, file=io.StringIO(), color_system=None)
    wide.print(table)
    return max((len(line.rstrip()) for line in wide.file.getvalue().splitlines()), default=0)


class SweepBar:
    """A rich progress bar with the time left, on a terminal's stderr:
    the ``progress(kept, total)`` callback of
    :func:`observa.analysis.sweep.run_sweep`."""

    def __init__(self, console, title: str = "observa sweep", unit: str = "designs"):
        self.console, self.title, self.unit = console, title, unit
        self.bar = self.task = None

    @classmethod
    def on(cls, stream, title: str = "observa sweep", unit: str = "designs"):
        """A bar on ``stream``, or ``None`` when it is not a terminal (a log gets no bar)."""
        if not stream.isatty():
            return None
        from rich.console import Console

        return cls(Console(file=stream, highlight=False), title, unit)

    def __call__(self, kept: int, total: int) -> None:
        if self.bar is None:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn(self.title), BarColumn(), MofNCompleteColumn(),
                                TextColumn(f"{self.unit}, ETA"), TimeRemainingColumn(), console=self.console,
                                transient=True)  # fmt: skip
            self.task = self.bar.add_task(self.unit, total=total, completed=kept)
            self.bar.start()
        self.bar.update(self.task, completed=kept)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None


def plot_front(r, results: str, path: str) -> None:
    """Every design's cost against its worst objective, the front joined."""
    from observa.analysis.sweep.front import objectives
    from observa.analysis.sweep.store import read_results
    from observa.render.plot import pyplot, save

    spec = r.spec
    n, k = len(spec.vary), len(spec.targets)
    xs, ys, fx, fy = [], [], [], []
    for row in read_results(results, spec):
        goal = objectives(spec, row[2 + n: 2 + n + k])
        if goal is None or not all(row[2 + n + k: -1]):
            continue
        xs.append(float(row[1 + n]))
        ys.append(max(goal))
        if row[-1]:
            fx.append(xs[-1])
            fy.append(ys[-1])
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.scatter(xs, ys, s=8, c="0.6", label="designs")
    order = sorted(range(len(fx)), key=lambda i: fx[i])
    ax.plot([fx[i] for i in order], [fy[i] for i in order], "o-", c="tab:red", ms=4, label="front")
    ax.set_xlabel("cost")
    ax.set_ylabel("worst σ / requirement" if spec.max_sigma else "worst σ (SI)")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title(f"{spec.source}: {spec.designs:,} designs")
    save(fig, path)


__all__ = ["SweepBar", "objective_words", "plot_front", "render_sweep"]
