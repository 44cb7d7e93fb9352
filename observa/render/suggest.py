"""``observa suggest``: what to add and where first, then before and after."""

from __future__ import annotations

import math
import time
from math import comb

from observa.render.terminal import out
from observa.render.text import escape
from observa.model.units import ANGLES, shown_unit, shown_value
from observa.sensors import REGISTRY
from observa.numbers import shown

#: A search shows its progress bar once it has run this long (seconds).
AFTER = 1.0
WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve")
#: How people name a part of each kind (singular, plural); others: the type name.
def noun(kind: str, n: int) -> str:
    from observa.sensors import REGISTRY

    return REGISTRY[kind].called(n) if kind in REGISTRY else (kind if n == 1 else kind + "s")


def counted(kind: str, n: int) -> str:
    return f"{WORDS[n] if n < len(WORDS) else n} {noun(kind, n)}"


_number = shown


def sentences(s) -> list:
    """``yaw: no number of gyroscopes helps; one landmark camera does, or ...``,
    one line for the targets that share a sentence, in target order."""
    said: dict = {}
    asked = s.reaches[0] if s.asked else None
    for t in s.targets:
        first = ""
        if asked is not None:
            n = asked.per_target.get(t)
            if n is None:
                first = f"no number of {noun(s.asked, 2)} helps"
            elif s.count is not None and s.count < n:
                first = f"{counted(s.asked, s.count)} not enough, it takes {WORDS[n] if n < 13 else n}"
            else:
                continue
        others = sorted(((r.per_target.get(t), i, r.kind) for i, r in enumerate(s.reaches)
                         if r.kind != s.asked and r.per_target.get(t) is not None))  # fmt: skip
        does = [f"{counted(k, n)} {'does' if n == 1 else 'do'}" for n, _, k in others[:3]]
        text = "; ".join(x for x in (first, ", or ".join(does)) if x)
        said.setdefault(text or "no single kind helps", []).append(t)
    lines = [f"{', '.join(ts)}: {text}" for text, ts in said.items()]
    for a, na, b, nb in s.pairs[:3]:
        lines.append(f"together: {counted(a, na)} with {counted(b, nb)}")
    return lines


def summary(s) -> str:
    """The answer in one line (``--quiet``)."""
    targets = ", ".join(s.targets)
    if s.reason:
        return f"{s.layout}: {s.reason}"
    if s.added:
        placed = REGISTRY[s.added[0].type].position_required
        where = "; ".join(a.name + (f" at ({', '.join(f'{v:.3f}' for v in a.position)}) m" if placed else "")
                          for a in s.added)  # fmt: skip
        gap = f"; bound gap {s.bound_gap:.4f}" if s.bound_gap is not None else ""
        if s.bound_method == "exhaustive":
            gap = "; the best of the candidates"
        return f"Add {counted(s.added[0].type, len(s.added))} for {targets}: {where}{gap}"
    if s.removals:
        drop = f"; drop {', '.join(s.drop)}" if s.drop else ""
        return f"removable (no target lost): {', '.join(s.removable) or 'none'}{drop}"
    counts = {r.kind: r.count for r in s.reaches}
    helps = ""
    if s.helpful_types:
        helps = f"; {counted(s.helpful_types[0], counts[s.helpful_types[0]])} would"
    elif s.pairs:
        a, na, b, nb = s.pairs[0]
        helps = f"; together, {counted(a, na)} with {counted(b, nb)} would"
    return f"{s.layout}: {lead(s)}{helps if not s.feasible or s.needs_mounting else ''}"


def lead(s) -> str:
    """What the answer is when nothing is placed, as a clause about the targets."""
    targets = ", ".join(s.targets)
    if not s.feasible:
        if s.asked:
            who = (f"{counted(s.asked, s.count)} cannot" if s.count is not None
                   else f"no number of {noun(s.asked, 2)} can")  # fmt: skip
        else:
            who = "no single kind can"
        return f"{who} make {targets} observable"
    if s.needs_mounting:
        return f"{targets} can be reached, by kinds that need a position; the layout has no [mounting]"
    if s.target_rule == "determined" and not s.removals:
        return f"nothing to add: {targets} already observable; --add TYPE places more to sharpen them"
    return f"nothing to add for {targets}"


def render_suggest(s, quiet: bool = False) -> None:
    from rich.table import Table

    con = out()
    if quiet:
        con.print(escape(summary(s)), soft_wrap=True)  # --quiet: one line, for scripts
        return
    targets = ", ".join(s.targets)
    if s.reason:
        con.print(f"[bold]{escape(s.layout)}[/bold]: {escape(s.reason)} ({s.view} view)")
    if s.added:
        what = counted(s.added[0].type, len(s.added))
        if s.reason:
            con.print(f"the best placement of {what} found, for {escape(targets)}:")
        else:
            con.print(f"[bold]Add {what}[/bold] to {escape(s.layout)} for {escape(targets)} ({s.view} view):")
        table = Table()
        table.add_column("name", no_wrap=True)
        placed = REGISTRY[s.added[0].type].position_required
        for c in ("x m", "y m", "z m") if placed else ():
            table.add_column(c, justify="right", no_wrap=True)
        rotated = any(any(a.rotation) for a in s.added)
        if rotated:
            for c in ("roll°", "pitch°", "yaw°"):
                table.add_column(c, justify="right", no_wrap=True)
        for a in s.added:
            cells = ([f"{v:.3f}" for v in a.position] if placed else []) \
                + ([f"{v:.1f}" for v in a.rotation] if rotated else [])
            table.add_row(escape(a.name), *cells)
        con.print(table)
        for a in s.added:
            for key in a.invented:
                con.print(f"{escape(a.name)} {escape(key)}: {escape(_option(a.options[key]))} m (seeded)")
        if any(a.invented for a in s.added):
            con.print("seeded: chosen in general position; write the real ones into the layout")
    elif not s.reason and (s.asked or not s.removals):
        con.print(f"[bold]{escape(s.layout)}[/bold]: {escape(lead(s))} ({s.view} view, general position)")
    for line in sentences(s) if (not s.feasible and not s.reason) or s.needs_mounting else ():
        con.print(escape(line))
    if s.needs_mounting:
        con.print("each needs a position: give the layout a [mounting] box or points to place them, "
                  "e.g. [mounting] box = { min = [-0.5, -0.3, -0.2], max = [0.5, 0.3, 0.2] }", markup=False)
    if s.added or not s.removals:
        _sigmas(con, s)
        _removals(con, s)
    else:
        _removals(con, s)
        _sigmas(con, s)
    _notes(con, s)


def _sigmas(con, s) -> None:
    from rich.table import Table

    if s.after is None:
        return
    table = Table()
    table.add_column("target", no_wrap=True)
    table.add_column("unit", no_wrap=True)
    table.add_column("σ before", justify="right", no_wrap=True)
    table.add_column("σ after", justify="right", no_wrap=True)
    for t in s.targets:
        unit = shown_unit(t) if t in ANGLES else s.units.get(t, "")
        table.add_row(escape(t), escape(unit), _number(shown_value(t, s.before.sigma.get(t))),
                      _number(shown_value(t, s.after.sigma.get(t))))  # fmt: skip
    con.print(f"rank {s.before.rank} → {s.after.rank}; Cramér–Rao σ ({_over(s)}; — : not observable)")
    con.print(table)
    n = len(s.targets)
    if s.bound_method == "exhaustive":
        sets = comb(s.candidate_count, len(s.added))
        con.print(f"the best {'set' if len(s.added) > 1 else 'one'} of the candidates: every one of the "
                  f"{sets:,} {'sets' if len(s.added) > 1 else 'candidates'} tried")
    elif s.bound_gap is not None:
        con.print(f"bound gap {s.bound_gap:.4f}: the chosen candidates reach at least this fraction of the "
                  f"best set of them (n-th root of det S over the Joshi–Boyd relaxation's bound, n = {n})")
    refined = ""
    if s.refined is not None and (s.criterion != "d" or math.exp(s.refined / n) >= 1.00005):
        gain = f"det S × {math.exp(s.refined / n):.4f}^n" if s.criterion == "d" else f"+{s.refined:.3g}"
        refined = f"; then moved inside the box, {gain}"
    if not s.added:
        return
    if s.candidate_count == 1 and not REGISTRY[s.added[0].type].position_required:
        con.print(f"nothing to choose: {noun(s.added[0].type, 2)} read the same wherever they sit")
        return
    con.print(f"{len(s.candidates)} candidate points"
              + (f" × {s.rotations_tried} directions" if s.rotations_tried > 1 else "")
              + f"; criterion {s.criterion}{refined}.")


def _removals(con, s) -> None:
    from rich.table import Table

    targets = ", ".join(s.targets)
    if not s.removals:
        return
    table = Table(title="what taking each sensor off costs", title_justify="left")
    table.add_column("sensor", no_wrap=True)
    table.add_column("loses", no_wrap=False)
    table.add_column("cost", justify="right", no_wrap=True)
    for r in s.removals:
        table.add_row(escape(r.name), escape(", ".join(r.loses) or "nothing"), _number(r.criterion_loss))
    if s.added:
        con.print(table)
        con.print(f"removable (no target lost): {escape(', '.join(s.removable) or 'none')}")
        if s.drop:
            con.print(f"[bold]drop {escape(', '.join(s.drop))}[/bold]")
    else:  # the answer first
        if s.drop:
            con.print(f"[bold]drop {escape(', '.join(s.drop))}[/bold]")
        con.print(f"removable (no target lost): {escape(', '.join(s.removable) or 'none')}")
        con.print(table)
    con.print(f"cost: the criterion {s.criterion} lost (d: nats of log det); targets: {escape(targets)}")


def _option(value) -> str:
    if isinstance(value, (list, tuple)) and value and isinstance(value[0], (list, tuple)):
        return " ".join(_option(v) for v in value)
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(f"{v:.3g}" for v in value) + ")"
    return str(value)


def _notes(con, s) -> None:
    if s.proxy and (s.added or s.removals):
        con.print("note: the search and the costs read the Jacobians at points along the motion, a proxy for the "
                  "bound over time; the σ are the bound over time")  # fmt: skip
    for w in s.warnings:
        if w != s.reason:
            con.print(f"note: {escape(w)}")


def _over(s) -> str:
    return {"snapshot": "one set of readings", "window": "the dynamic view's window",
            "duration": "the bound over time along the motion"}[s.over]  # fmt: skip


class SearchBar:
    """A transient progress bar (rich.progress) for a search, drawn once the
    search has run ``after`` seconds and erased when it ends: the callback
    :func:`observa.analysis.placement.suggest` takes."""

    def __init__(self, console, after: float | None = None, clock=time.perf_counter):
        self.console, self.after, self.clock = console, AFTER if after is None else after, clock
        self.started = clock()
        self.bar = self.task = None

    def __call__(self, stage: str, fraction: float) -> None:
        if self.bar is None:
            if self.clock() - self.started < self.after:
                return
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            self.bar = Progress(TextColumn("observa suggest: {task.description}"), BarColumn(),
                                TextColumn("{task.percentage:>3.0f}%"), TimeElapsedColumn(), console=self.console,
                                transient=True)  # fmt: skip
            self.task = self.bar.add_task(stage, total=1.0)
            self.bar.start()
        self.bar.update(self.task, description=stage, completed=fraction)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None


def progress_for(stream, after: float | None = None):
    """A :class:`SearchBar` drawn on ``stream``, or ``None`` when ``stream`` is
    not a terminal (a log or a pipe gets no bar)."""
    if not stream.isatty():
        return None
    from rich.console import Console

    return SearchBar(Console(file=stream, highlight=False), after)




def plot_suggest(s, path: str) -> None:
    """Top (x-y) and side (x-z) views of the box, candidates and chosen points."""
    from observa.render.plot import pyplot, save

    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, (i, j, title) in zip(axes, ((0, 1, "top (x, y)"), (0, 2, "side (x, z)"))):
        if s.box is not None:
            lo, hi = s.box
            ax.add_patch(plt.Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j], fill=False, ls="--"))
        if len(s.candidates):
            ax.scatter(s.candidates[:, i], s.candidates[:, j], s=6, c="0.7", label="candidates")
        chosen = [a.position for a in s.added]
        if chosen:
            ax.scatter([p[i] for p in chosen], [p[j] for p in chosen], s=60, c="tab:red", marker="*", label="chosen")
        ax.set_xlabel(f"{'xyz'[i]} (m)")
        ax.set_ylabel(f"{'xyz'[j]} (m)")
        ax.set_title(title)
        ax.set_aspect("equal", adjustable="datalim")
    if axes[0].get_legend_handles_labels()[1]:  # nothing to name when there were no candidates
        axes[0].legend(fontsize=7)
    fig.suptitle(f"{s.layout}: suggested {s.added[0].type if s.added else 'sensors'}")
    save(fig, path)
