"""The report's Plotly figures, from its JSON data (:mod:`observa.report.review`).

Plotly reads text as its own small markup (``<b>``, ``<br>``): every text
from a layout is escaped first, so that a sensor named ``<img ...>`` reads
as itself.  Series go in as float32 arrays, which Plotly writes as base64
(4 bytes a number, not 20 as decimal text): the page stays small.
"""

from __future__ import annotations

from html import escape

import numpy as np

#: The body frame's axes, and each sensor's mounting axes, in these colours.
AXIS_COLOURS = {"x": "#d62728", "y": "#2ca02c", "z": "#1f77b4"}
SENSOR_COLOUR = "#444444"
ADDED_COLOUR = "#ff7f0e"
FAILURE_COLOUR = "#d62728"
WORLD_COLOUR = "#9467bd"
#: Far world points (beacons, landmarks) start hidden (click them in the legend): past this many body sizes.
FAR = 5.0
FONT = dict(family="system-ui, sans-serif", size=12)
TEMPLATE = "none"  # Plotly's default template adds 10 kB to every figure


def _frame_words(frame: str) -> dict:
    return ({"x": "x forward", "y": "y right", "z": "z down"} if frame == "FRD"
            else {"x": "x forward", "y": "y left", "z": "z up"})  # fmt: skip


def failing(data: dict) -> set:
    """The sensors that are single points of failure of the requirements
    (every sensor of a failing ``[[sensors]]`` table: a DVL's beams)."""
    tables = set((data.get("check") or {}).get("single_points_of_failure", ()))
    return {s["name"] for s in data["geometry"]["sensors"] if s["table"] in tables}


def _lines(pairs, **style):
    """Line segments ``[(a, b), ...]`` as one trace, separated by gaps."""
    import plotly.graph_objects as go

    xs, ys, zs = [], [], []
    for a, b in pairs:
        for v, out in zip(zip(a, b), (xs, ys, zs)):
            out.extend((float(v[0]), float(v[1]), None))
    return go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", hoverinfo="skip", **style)


def _box_edges(lo, hi) -> list:
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    return [(a, b) for i, a in enumerate(corners) for b in corners[i + 1 :]
            if sum(u != v for u, v in zip(a, b)) == 1]  # fmt: skip


def layout_figure(data: dict):
    """The layout in 3-D: body axes, sensors with their mounting axes and
    lever arms, world points with sight lines, the ``[mounting]`` box, the
    suggested sensors and the single points of failure."""
    import plotly.graph_objects as go

    g = data["geometry"]
    scale = g["extent"]
    words = _frame_words(g["frame"])
    down = failing(data)
    fig = go.Figure()
    tip = 0.45 * scale
    for axis, colour in AXIS_COLOURS.items():
        end = [tip if axis == a else 0.0 for a in "xyz"]
        fig.add_trace(go.Scatter3d(x=[0, end[0]], y=[0, end[1]], z=[0, end[2]], mode="lines+text",
                                   text=["", words[axis]], line=dict(color=colour, width=7),
                                   textfont=dict(color=colour), name=f"body {axis}", legendgroup="body",
                                   hoverinfo="skip", showlegend=axis == "x"))  # fmt: skip
    fig.data[0].name = "body frame"
    sensors = g["sensors"]
    arms = [((0, 0, 0), s["position"]) for s in sensors if s["placed"]]
    if arms:
        fig.add_trace(_lines(arms, name="lever arms", line=dict(color="#bbbbbb", width=2, dash="dot")))
    reach = 0.18 * scale
    for axis, colour in AXIS_COLOURS.items():
        pairs = [(s["position"], np.add(s["position"], reach * np.array(a["direction"])))
                 for s in sensors for a in s["axes"] if a["axis"] == axis]  # fmt: skip
        if pairs:
            fig.add_trace(_lines(pairs, name=f"reads along {axis}", line=dict(color=colour, width=3)))
    fig.add_trace(_markers(sensors, "sensors", SENSOR_COLOUR, "circle", down))
    if down:
        ringed = [s for s in sensors if s["name"] in down]
        fig.add_trace(go.Scatter3d(x=[s["position"][0] for s in ringed], y=[s["position"][1] for s in ringed],
                                   z=[s["position"][2] for s in ringed], mode="markers", name="single point of failure",
                                   marker=dict(size=14, color=FAILURE_COLOUR, symbol="circle-open", line=dict(width=3)),
                                   hovertext=[escape(s["name"]) for s in ringed], hoverinfo="text"))  # fmt: skip
    if g["added"]:
        fig.add_trace(_markers(g["added"], "suggested", ADDED_COLOUR, "diamond", set()))
        pairs = [(s["position"], np.add(s["position"], reach * np.array(a["direction"])))
                 for s in g["added"] for a in s["axes"]]  # fmt: skip
        if pairs:
            fig.add_trace(_lines(pairs, name="suggested axes", line=dict(color=ADDED_COLOUR, width=3)))
    world = [(s, w) for s in sensors + g["added"] for w in s["world"]]
    if world:
        far = max(float(np.linalg.norm(w["point"])) for _, w in world) > FAR * scale
        shown = "legendonly" if far else True
        fig.add_trace(go.Scatter3d(x=[w["point"][0] for _, w in world], y=[w["point"][1] for _, w in world],
                                   z=[w["point"][2] for _, w in world], mode="markers", name="world points",
                                   marker=dict(size=6, color=WORLD_COLOUR, symbol="square"), visible=shown,
                                   hovertext=[f"{escape(w['key'])} of {escape(s['name'])}<br>world "
                                              f"({_xyz_text(w['point'])}) m" for s, w in world],
                                   hoverinfo="text"))  # fmt: skip
        fig.add_trace(_lines([(s["position"], w["point"]) for s, w in world], name="sight lines", visible=shown,
                             line=dict(color=WORLD_COLOUR, width=1, dash="dash")))  # fmt: skip
    if g["box"] is not None:
        fig.add_trace(_lines(_box_edges(g["box"]["min"], g["box"]["max"]), name="[mounting] box",
                             line=dict(color="#888888", width=2)))  # fmt: skip
    if g["points"]:
        p = np.array(g["points"])
        fig.add_trace(go.Scatter3d(x=p[:, 0], y=p[:, 1], z=p[:, 2], mode="markers", name="[mounting] points",
                                   marker=dict(size=3, color="#888888", symbol="cross"), hoverinfo="skip"))  # fmt: skip
    flip = "reversed" if g["frame"] == "FRD" else None  # FRD drawn upright: y and z turned half a turn about x
    axis = dict(showbackground=False, gridcolor="#dddddd", zerolinecolor="#bbbbbb")
    fig.update_layout(
        template=TEMPLATE, font=FONT, margin=dict(l=0, r=0, t=10, b=0), height=560,
        legend=dict(x=0, y=1, bgcolor="rgba(255,255,255,0.8)"),
        scene=dict(aspectmode="data", xaxis=dict(title=dict(text="x (m)"), **axis),
                   yaxis=dict(title=dict(text="y (m)"), autorange=flip, **axis),
                   zaxis=dict(title=dict(text="z (m)"), autorange=flip, **axis),
                   camera=dict(eye=dict(x=-1.4, y=-1.6, z=0.9))),
    )  # fmt: skip
    return fig


def _xyz_text(p) -> str:
    return ", ".join(f"{v:.3g}" for v in p)


def _markers(sensors, name, colour, symbol, failing):
    import plotly.graph_objects as go

    hover = []
    for s in sensors:
        where = f"({_xyz_text(s['position'])}) m" if s["placed"] else "anywhere: its position does not enter its reading"
        axes = " ".join(a["axis"] for a in s["axes"])
        line = f"<b>{escape(s['name'])}</b><br>{escape(s['type'])} at {where}"
        if axes:
            line += f"<br>reads along {axes}"
        if s["name"] in failing:
            line += "<br>single point of failure"
        hover.append(line)
    return go.Scatter3d(x=[s["position"][0] for s in sensors], y=[s["position"][1] for s in sensors],
                        z=[s["position"][2] for s in sensors], mode="markers", name=name,
                        marker=dict(size=6, color=colour, symbol=symbol), hovertext=hover, hoverinfo="text")  # fmt: skip


def _shown(state: str, values, units: dict) -> tuple:
    """``(values, unit)`` as people read them: angles in degrees."""
    from observa.report.units import ANGLES

    array = np.array([np.nan if v is None else v for v in values], dtype=float)
    if state in ANGLES:
        return np.degrees(array), "deg"
    return array, units.get(state, "")


def sigma_figure(data: dict):
    """σ(t) of every state on log axes, one panel per unit, with the
    ``[requirements]`` ``max_sigma`` bounds as dashed lines."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    b = data["sigma"]
    times = np.array(b["times"], dtype=float)
    keep = times > 0
    groups: dict = {}
    for s in b["states"]:
        groups.setdefault(_shown(s, [], b["units"])[1], []).append(s)
    bounds = dict((data.get("requirements") or {}).get("max_sigma") or {})
    fig = make_subplots(rows=len(groups), cols=1, shared_xaxes=True, vertical_spacing=0.04,
                        subplot_titles=[f"σ ({escape(u)})" for u in groups])  # fmt: skip
    for row, (unit, states) in enumerate(groups.items(), 1):
        for s in states:
            values, _ = _shown(s, b["sigma"][s], b["units"])
            fig.add_trace(go.Scatter(x=times[keep].astype(np.float32), y=values[keep].astype(np.float32),
                                     mode="lines", name=escape(s), legendgroup=unit,
                                     hovertemplate=f"{escape(s)}: %{{y:.3g}} {escape(unit)} at %{{x:.3g}} s"
                                                   "<extra></extra>"), row=row, col=1)  # fmt: skip
            if s in bounds:
                fig.add_hline(y=bounds[s], line=dict(dash="dash", color="#d62728", width=1), row=row, col=1,
                              annotation_text=f"max_sigma.{escape(s)} = {bounds[s]:g}",
                              annotation_font=dict(size=10, color="#d62728"))  # fmt: skip
        fig.update_yaxes(type="log", row=row, col=1, exponentformat="power")
    fig.update_xaxes(type="log", title_text="time (s)", row=len(groups), col=1)
    fig.update_layout(template=TEMPLATE, font=FONT, height=170 + 190 * len(groups),
                      margin=dict(l=60, r=20, t=30, b=40))  # fmt: skip
    return fig


def verify_figure(data: dict):
    """The filter's error against ±3σ, one panel per state."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    v, series = data["verify"], data["verify_series"]
    times = series["times"]
    # the samples are evenly spaced: a first time and a step instead of an array of times per trace
    grid = dict(x0=times[0], dx=times[1] - times[0] if len(times) > 1 else 1.0)
    checks = v["states"]
    cols = 3
    rows = (len(checks) + cols - 1) // cols
    fig = make_subplots(rows=rows, cols=cols, shared_xaxes=True, vertical_spacing=min(0.3 / rows, 0.08),
                        horizontal_spacing=0.07, subplot_titles=[
                            f"{escape(c['state'])}: {c['predicted']}" for c in checks])  # fmt: skip
    band = dict(mode="lines", line=dict(width=0, color="rgba(31,119,180,0.3)"), hoverinfo="skip", legendgroup="band")
    for k, c in enumerate(checks):
        s = c["state"]
        error, unit = _shown(s, series["error"][s], v["units"])
        sigma, _ = _shown(s, series["sigma"][s], v["units"])
        row, col = k // cols + 1, k % cols + 1
        fig.add_trace(go.Scatter(y=(3 * sigma).astype(np.float32), showlegend=False, **grid, **band), row=row, col=col)
        fig.add_trace(go.Scatter(y=(-3 * sigma).astype(np.float32), fill="tonexty", fillcolor="rgba(31,119,180,0.18)",
                                 name="±3σ", showlegend=k == 0, **grid, **band), row=row, col=col)  # fmt: skip
        fig.add_trace(go.Scatter(y=error.astype(np.float32), mode="lines", line=dict(width=1, color="#333"),
                                 name="error", legendgroup="error", showlegend=k == 0, **grid,
                                 hovertemplate=f"{escape(s)}: %{{y:.3g}} {escape(unit)} at %{{x:.3g}} s"
                                               "<extra></extra>"), row=row, col=col)  # fmt: skip
        tail = sigma[len(sigma) // 10 :]
        top = 3 * np.nanmax(tail) if np.isfinite(tail).any() else 1.0
        if np.isfinite(top) and top > 0:
            fig.update_yaxes(range=[-1.5 * top, 1.5 * top], row=row, col=col)
        fig.update_yaxes(title_text=escape(unit), title_standoff=2, row=row, col=col)
    for col in range(1, cols + 1):
        fig.update_xaxes(title_text="time (s)", row=rows, col=col)
    fig.update_annotations(font_size=11)
    fig.update_layout(template=TEMPLATE, font=FONT, height=120 + 170 * rows, margin=dict(l=50, r=20, t=40, b=40),
                      legend=dict(orientation="h", x=0, y=1.0, yanchor="bottom"))  # fmt: skip
    return fig


def html_of(fig, div_id: str) -> str:
    """The figure as a ``<div>`` and the script that draws it (Plotly's own
    output; its JavaScript is embedded once in the page, not here)."""
    import plotly.io as pio

    return pio.to_html(fig, include_plotlyjs=False, full_html=False, div_id=div_id, default_height=None,
                       config={"displaylogo": False, "responsive": True})  # fmt: skip
