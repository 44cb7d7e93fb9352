"""``observa sigma``: σ(t) of every state, a table at a few times."""

from __future__ import annotations

from observa.filter.bound import learnt
from observa.render.terminal import out
from observa.render.text import escape
from observa.model.units import ANGLES, shown_unit, shown_value
from observa.numbers import compact


_number = compact  # a σ column in 8 characters: six fit 80 columns beside the state's


def render_sigma(b) -> None:
    from rich import box
    from rich.table import Table

    con = out()
    con.print(f"[bold]{escape(b.layout)}[/bold] · Cramér–Rao σ along the {b.motion} motion "
              f"({b.duration:g} s at {b.rate:g} Hz, seed {b.seed})")  # fmt: skip
    own = [_when(name, r, w) for name, (r, w) in b.sensors.items() if r != b.rate or w]
    if own:
        con.print("reading on their own: " + ", ".join(own))
    picks = b.shown_times()
    table = Table(title_justify="left", box=box.SIMPLE_HEAD, padding=(0, 1), pad_edge=False)
    table.add_column("state", no_wrap=True)
    table.add_column("unit", no_wrap=True)
    table.add_column("prior", justify="right", no_wrap=True)
    for k in picks:
        table.add_column(f"{b.times[k]:g} s", justify="right", no_wrap=True)
    table.add_column("steady", justify="right", no_wrap=True)
    for j, s in enumerate(b.states):
        unit = b.units.get(s, "")
        unit = shown_unit(s) if s in ANGLES else unit
        cells = [_number(shown_value(s, float(b.prior[j])))]
        cells += [_number(shown_value(s, float(b.sigma[k, j]))) for k in picks]
        steady = b.steady_state[s]
        if steady is None:
            cells.append("—")
        else:  # steady at the prior's level: nothing learnt, nothing lost
            cells.append(_number(shown_value(s, steady)) + ("" if learnt(steady, b.prior[j]) else "°"))
        table.add_row(escape(s), escape(unit), *cells)
    con.print(table)
    con.print("steady: σ where, over the last half of the run, it changes slower than t^0.05 (° at the "
              "prior's level: held, not learnt); — while it still grows or shrinks")
    for name, t in b.reached.items():
        target = _number(shown_value(name, b.targets[name]))
        when = f"after {t:g} s" if t is not None else f"not within {b.duration:g} s"
        unit = shown_unit(name) if name in ANGLES else b.units.get(name, "")
        con.print(f"{escape(name)} reaches σ = {target} {escape(unit)} {when}")
    if b.drift:
        con.print("drift, σ ≈ rate·t^power over the last half (what the readings do not hold):")
        for name, d in b.drift.items():
            unit = shown_unit(name) if name in ANGLES else b.units.get(name, "")
            share = "" if d.percent_of_distance is None else f", {d.percent_of_distance:.3g} % of the distance travelled"
            con.print(f"  {escape(name)}: {_number(shown_value(name, d.rate))} {escape(unit)} · t^{d.power:.2f}{share}")
    if b.ended is not None:
        con.print(f"[bold]the run ended at {b.ended[0]:g} s[/bold]: {escape(b.ended[1])}; σ is not known after")
    con.print("The bound assumes the filter's motion model (random-walk a and alpha), white reading errors (or "
              "Gauss-Markov, where a sensor gives correlation_time), the prior shown and this one trajectory.")


def _when(name: str, rate: float, windows: tuple) -> str:
    """``gnss 1 Hz in 0-60, 540-600 s``."""
    inside = f" in {', '.join(f'{t0:g}–{t1:g}' for t0, t1 in windows)} s" if windows else ""
    return f"{escape(name)} {rate:g} Hz{inside}"


#: A σ this many times its prior, or an angle's above NOMINAL_DEGREES, is a
#: state observable in name only: the readings hardly pin it down.
NOMINAL_RATIO = 1e4
NOMINAL_DEGREES = 1000.0


def nominal(r, prior: dict | None = None) -> list:
    """The states of ``r.sigma`` observable in name only: σ above
    :data:`NOMINAL_RATIO` times its prior (``prior``: ``{state: σ}``, SI),
    or an angle's above :data:`NOMINAL_DEGREES`."""
    out_ = []
    for s in r.states:
        v = r.sigma.get(s)
        if v is None:
            continue
        if (s in ANGLES and shown_value(s, v) > NOMINAL_DEGREES) or (prior and s in prior and v > NOMINAL_RATIO * prior[s]):
            out_.append(s)
    return out_


def render_snapshot(r, units: dict, prior: dict | None = None) -> None:
    """The snapshot bound of a rank report: σ of each observable state and
    combination, the number never cut (the state column wraps instead)."""
    from rich.table import Table

    from observa.render.text import linear_text

    con = out()
    if getattr(r, "window", None):  # the emission view's report has no window
        con.print(f"predicted σ after the window ({r.window['steps']} samples {r.window['dt']:g} s apart), from the "
                  "filter's prior: the Cramér–Rao bound of its motion model (a and alpha random walks)")  # fmt: skip
    else:
        con.print("predicted σ from one set of readings (Cramér–Rao bound; the other states unknown too)")
    rows = [(s, _number(shown_value(s, r.sigma[s])), shown_unit(s) if s in ANGLES else units.get(s, ""))
            for s in r.states if r.sigma.get(s) is not None]  # fmt: skip
    rows += [(linear_text(c), _number(value), "") for c, value in zip(r.combinations, r.combination_sigma)]
    table = Table()
    table.add_column("state", overflow="fold")
    for name, column in (("σ", 1), ("unit", 2)):  # as wide as their widest entry: a number is never cut
        table.add_column(name, justify="right" if column == 1 else "left", no_wrap=True,
                         min_width=max([len(name)] + [len(row[column]) for row in rows]))  # fmt: skip
    for state, value, unit in rows:
        table.add_row(escape(state), value, escape(unit))
    if table.row_count:
        con.print(table)
    weak = nominal(r, prior)
    if weak:
        con.print(f"observable in name only (σ above {NOMINAL_RATIO:.0e} times its prior, or "
                  f"{NOMINAL_DEGREES:g}°): {', '.join(weak)}; the readings hardly pin them down")  # fmt: skip
    if not getattr(r, "window", None):
        con.print("Confounded and unseen states have no σ: no number of readings bounds them.")


def plot_sigma(b, path: str) -> None:
    """σ(t) on log axes, one line per state, angles in degrees."""
    from observa.render.plot import pyplot, save

    plt = pyplot()
    groups = {}
    for j, s in enumerate(b.states):
        groups.setdefault(shown_unit(s) if s in ANGLES else b.units.get(s, ""), []).append((j, s))
    fig, axes = plt.subplots(len(groups), 1, figsize=(8, 2.6 * len(groups)), sharex=True, squeeze=False)
    for ax, (unit, members) in zip(axes[:, 0], groups.items()):
        for j, s in members:
            ax.loglog(b.times[1:], [shown_value(s, v) for v in b.sigma[1:, j]], label=s, lw=1)
        ax.set_ylabel(f"σ ({unit})")
        ax.legend(fontsize=7, ncol=4)
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(f"{b.layout}: Cramér–Rao σ ({b.motion}, {b.duration:g} s at {b.rate:g} Hz)")
    save(fig, path)
