"""The report's Plotly figures, from its JSON data (:mod:`observa.report.review`).

Each figure is written as one Plotly specification (traces and layout, the
form Plotly's documentation gives) and validated once by
``plotly.graph_objects.Figure``: building it piece by piece through
Plotly's subplot helpers cost half a second a page.  Plotly reads text as
its own small markup (``<b>``, ``<br>``): every text from a layout is
escaped first, so that a layout named ``<img ...>`` reads as itself.
Series go in as float32 arrays, which Plotly writes as base64 (about 5
bytes a number instead of 20 as decimal text): the page stays small.
"""

from __future__ import annotations

from html import escape

import numpy as np

#: The body frame's axes, and each sensor's mounting axes, in these colours.
AXIS_COLOURS = {"x": "#d62728", "y": "#2ca02c", "z": "#1f77b4"}
SENSOR_COLOUR = "#444444"
#: Each sensor type its own colour, in the order the layout first names them (the axes' red, green
#: and blue, the world points' purple and the suggestion's orange left out).
TYPE_COLOURS = ("#444444", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#c49c94", "#aec7e8")
ADDED_COLOUR = "#ff7f0e"
FAILURE_COLOUR = "#d62728"
WORLD_COLOUR = "#9467bd"
#: Far world points (beacons, landmarks) start hidden (click them in the legend): past this many body sizes.
FAR = 5.0
FONT = {"family": "system-ui, sans-serif", "size": 12}
#: Plotly's default template adds 10 kB to every figure; this one says once what every line trace
#: shares (its hover text names the trace; the panel's title gives the unit).
TEMPLATE = {"data": {"scatter": [{"mode": "lines", "hovertemplate": "%{fullData.name}: %{y:.3g} at %{x:.3g} s"
                                                                   "<extra></extra>"}]}}
#: Lengths in body sizes: the body frame's axes, and the axes each sensor reads along.
BODY_AXIS, SENSOR_AXIS = 0.45, 0.18


def frame_words(frame: str) -> dict:
    return ({"x": "x forward", "y": "y right", "z": "z down"} if frame == "FRD"
            else {"x": "x forward", "y": "y left", "z": "z up"})  # fmt: skip


def failing(data: dict) -> set:
    """The sensors that are single points of failure of the requirements
    (every sensor of a failing ``[[sensors]]`` table: a DVL's beams)."""
    tables = set((data.get("check") or {}).get("single_points_of_failure", ()))
    return {s["name"] for s in data["geometry"]["sensors"] if s["table"] in tables}


def type_colour(k: int) -> str:
    """The colour of the layout's k-th sensor type."""
    return TYPE_COLOURS[k % len(TYPE_COLOURS)]


def _figure(data: list, layout: dict):
    import plotly.graph_objects as go

    return go.Figure({"data": data, "layout": {"template": TEMPLATE, "font": FONT, **layout}})


def _f32(values) -> np.ndarray:
    return np.array([np.nan if v is None else v for v in values], dtype=float).astype(np.float32)


def _lines(pairs, **style) -> dict:
    """Line segments ``[(a, b), ...]`` as one trace, separated by gaps."""
    xs, ys, zs = [], [], []
    for a, b in pairs:
        for v, out in zip(zip(a, b), (xs, ys, zs)):
            out.extend((float(v[0]), float(v[1]), None))
    return {"type": "scatter3d", "x": xs, "y": ys, "z": zs, "mode": "lines", "hoverinfo": "skip", **style}


def _points(parts, **style) -> dict:
    p = np.array([s["position"] for s in parts], dtype=float).reshape(-1, 3)
    return {"type": "scatter3d", "x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "mode": "markers", **style}


def _box_edges(lo, hi) -> list:
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    return [(a, b) for i, a in enumerate(corners) for b in corners[i + 1 :]
            if sum(u != v for u, v in zip(a, b)) == 1]  # fmt: skip


def _xyz_text(p) -> str:
    return ", ".join(f"{v:.3g}" for v in p)


def _hover(s: dict, down: set) -> str:
    where = f"({_xyz_text(s['position'])}) m" if s["placed"] else "anywhere: its position does not enter its reading"
    text = f"<b>{escape(s['name'])}</b><br>{escape(s['type'])} at {where}"
    if s["axes"]:
        text += "<br>reads along " + " ".join(a["axis"] for a in s["axes"])
    return text + ("<br>single point of failure" if s["name"] in down else "")


def _reads(parts, reach: float, axis: str | None = None) -> list:
    return [(s["position"], np.add(s["position"], reach * np.array(a["direction"])))
            for s in parts for a in s["axes"] if axis is None or a["axis"] == axis]  # fmt: skip


def layout_figure(data: dict):
    """The layout in 3-D: the body frame, each sensor with the axes it reads
    along and its lever arm, world points with sight lines, the
    ``[mounting]`` box or points, the suggested sensors, the single points
    of failure ringed."""
    g = data["geometry"]
    scale, words, down = g["extent"], frame_words(g["frame"]), failing(data)
    sensors, added = g["sensors"], g["added"]
    traces, labels = [], []
    for axis, colour in AXIS_COLOURS.items():
        end = [BODY_AXIS * scale if axis == a else 0.0 for a in "xyz"]
        traces.append(_lines([((0, 0, 0), end)], name="body frame", legendgroup="body", showlegend=axis == "x",
                             line={"color": colour, "width": 7}))  # fmt: skip
        # labels as scene annotations: page text, not WebGL glyphs
        labels.append({"x": end[0], "y": end[1], "z": end[2], "text": words[axis], "showarrow": False,
                       "xanchor": "left", "font": {"color": colour, "size": 12}})  # fmt: skip
    arms = [((0, 0, 0), s["position"]) for s in sensors if s["placed"]]
    if arms:
        traces.append(_lines(arms, name="lever arms", line={"color": "#bbbbbb", "width": 2, "dash": "dot"}))
    for axis, colour in AXIS_COLOURS.items():
        pairs = _reads(sensors, SENSOR_AXIS * scale, axis)
        if pairs:
            traces.append(_lines(pairs, name=f"reads along {axis}", line={"color": colour, "width": 3}))
    for k, kind in enumerate(dict.fromkeys(s["type"] for s in sensors)):
        group = [s for s in sensors if s["type"] == kind]
        traces.append(_points(group, name=escape(kind), marker={"size": 6, "color": type_colour(k)},
                              hovertext=[_hover(s, down) for s in group], hoverinfo="text"))  # fmt: skip
    ringed = [s for s in sensors if s["name"] in down]
    if ringed:
        traces.append(_points(ringed, name="single point of failure", hoverinfo="text",
                              hovertext=[f"{escape(s['name'])}: single point of failure" for s in ringed],
                              marker={"size": 14, "color": FAILURE_COLOUR, "symbol": "circle-open",
                                      "line": {"width": 3}}))  # fmt: skip
    if added:
        traces.append(_points(added, name="suggested", marker={"size": 7, "color": ADDED_COLOUR, "symbol": "diamond"},
                              hovertext=[_hover(s, set()) for s in added], hoverinfo="text"))  # fmt: skip
        if _reads(added, 1.0):
            traces.append(_lines(_reads(added, SENSOR_AXIS * scale), name="suggested axes",
                                 line={"color": ADDED_COLOUR, "width": 3}))  # fmt: skip
    world = [(s, w) for s in sensors + added for w in s["world"]]
    if world:
        shown = "legendonly" if max(np.linalg.norm(w["point"]) for _, w in world) > FAR * scale else True
        p = np.array([w["point"] for _, w in world], dtype=float)
        traces.append({"type": "scatter3d", "x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "mode": "markers",
                       "name": "world points", "visible": shown, "hoverinfo": "text",
                       "marker": {"size": 6, "color": WORLD_COLOUR, "symbol": "square"},
                       "hovertext": [f"{escape(w['key'])} of {escape(s['name'])}<br>world ({_xyz_text(w['point'])}) m"
                                     for s, w in world]})  # fmt: skip
        traces.append(_lines([(s["position"], w["point"]) for s, w in world], name="sight lines", visible=shown,
                             line={"color": WORLD_COLOUR, "width": 2, "dash": "dash"}))  # fmt: skip
    if g["box"] is not None:
        traces.append(_lines(_box_edges(g["box"]["min"], g["box"]["max"]), name="[mounting] box",
                             line={"color": "#888888", "width": 2}))  # fmt: skip
    if g["points"]:
        p = np.array(g["points"], dtype=float)
        traces.append({"type": "scatter3d", "x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "mode": "markers",
                       "name": "[mounting] points", "hoverinfo": "skip",
                       "marker": {"size": 3, "color": "#888888", "symbol": "cross"}})  # fmt: skip
    flip = "reversed" if g["frame"] == "FRD" else True  # FRD drawn upright: y and z turned half a turn about x
    axis = {"showbackground": False, "gridcolor": "#dddddd", "zerolinecolor": "#bbbbbb"}
    return _figure(traces, {
        "height": 560, "margin": {"l": 0, "r": 0, "t": 10, "b": 0},
        "legend": {"x": 0, "y": 1, "bgcolor": "rgba(255,255,255,0.8)"},
        "scene": {"aspectmode": "data", "annotations": labels, "camera": {"eye": {"x": -1.4, "y": -1.6, "z": 0.9}},
                  "xaxis": {"title": {"text": "x (m)"}, **axis},
                  "yaxis": {"title": {"text": "y (m)"}, "autorange": flip, **axis},
                  "zaxis": {"title": {"text": "z (m)"}, "autorange": flip, **axis}},
    })  # fmt: skip


def grid(rows: int, cols: int, titles: list, height: float, gap: float = 60.0) -> tuple:
    """The layout of ``rows × cols`` panels sharing one time axis: axis
    entries and title annotations, and the ``(xaxis, yaxis)`` names of each
    panel, row by row; ``height`` and ``gap`` in pixels."""
    layout, cells = {}, []
    top = 30.0
    total = top + rows * height + (rows - 1) * gap + 50.0
    for k in range(rows * cols):
        row, col = divmod(k, cols)
        n = "" if k == 0 else str(k + 1)
        y1 = 1 - (top + row * (height + gap)) / total
        y0 = y1 - height / total
        x0, x1 = col / cols + (0.04 if col else 0.0), (col + 1) / cols - (0.04 if col < cols - 1 else 0.0)
        layout[f"xaxis{n}"] = {"domain": [x0, x1], "anchor": f"y{n}", **({"matches": "x"} if k else {}),
                               "showticklabels": row == rows - 1 or k + cols >= len(titles)}  # fmt: skip
        if row == rows - 1 or k + cols >= len(titles):
            layout[f"xaxis{n}"]["title"] = {"text": "time (s)"}
        layout[f"yaxis{n}"] = {"domain": [y0, y1], "anchor": f"x{n}"}
        cells.append((f"x{n}", f"y{n}"))
        if k < len(titles):
            layout.setdefault("annotations", []).append({
                "text": titles[k], "x": (x0 + x1) / 2, "y": y1, "xref": "paper", "yref": "paper",
                "xanchor": "center", "yanchor": "bottom", "showarrow": False, "font": {"size": 12}})  # fmt: skip
    layout["height"] = total
    return layout, cells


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
    b = data["sigma"]
    times = np.array(b["times"], dtype=float)
    keep = times > 0  # a log axis has no t = 0
    groups: dict = {}
    for s in b["states"]:
        groups.setdefault(_shown(s, [], b["units"])[1], []).append(s)
    bounds = dict((data.get("requirements") or {}).get("max_sigma") or {})
    layout, cells = grid(len(groups), 1, [f"σ ({escape(u)})" for u in groups], 150.0, 40.0)
    traces, shapes = [], []
    for (xa, ya), (unit, states) in zip(cells, groups.items()):
        for s in states:
            values, _ = _shown(s, b["sigma"][s], b["units"])
            traces.append({"type": "scatter", "x": times[keep].astype(np.float32), "y": values[keep].astype(np.float32),
                           "xaxis": xa, "yaxis": ya, "name": escape(s), "legendgroup": unit,
                           "legendgrouptitle": {"text": escape(unit)} if s == states[0] else None})  # fmt: skip
            if s in bounds:  # as the file writes it: SI, angles in degrees, the unit drawn
                shapes.append({"type": "line", "xref": f"{xa} domain", "yref": ya, "x0": 0, "x1": 1, "y0": bounds[s],
                               "y1": bounds[s], "line": {"dash": "dash", "color": FAILURE_COLOUR, "width": 1}})  # fmt: skip
                layout["annotations"].append({"text": f"max_sigma.{escape(s)} = {bounds[s]:g}", "xref": f"{xa} domain",
                                              "yref": ya, "x": 1, "y": float(np.log10(bounds[s])), "xanchor": "right",
                                              "yanchor": "bottom", "showarrow": False,
                                              "font": {"size": 10, "color": FAILURE_COLOUR}})  # fmt: skip
        layout[f"yaxis{ya[1:]}"].update(type="log", exponentformat="power")
        layout[f"xaxis{xa[1:]}"].update(type="log")
    layout.update(shapes=shapes, margin={"l": 60, "r": 20, "t": 10, "b": 10})
    return _figure(traces, layout)


def triads(states) -> dict:
    """States by what they are: ``{"p": [p_x, p_y, p_z], "attitude": [roll,
    pitch, yaw], "b_gyro": [...]}``, in order.

    >>> triads(["p_x", "p_y", "roll", "b_gyro_z"])
    {'p': ['p_x', 'p_y'], 'attitude': ['roll'], 'b_gyro': ['b_gyro_z']}
    """
    from observa.report.units import ANGLES

    out: dict = {}
    for s in states:
        out.setdefault("attitude" if s in ANGLES else (s.rpartition("_")[0] or s), []).append(s)
    return out


def verify_figure(data: dict):
    """The filter's error in units of its own σ, one panel per triad of
    states, against the ±3σ band: a consistent filter stays inside it (the
    error and σ in the state's unit are in the table beside)."""
    v, series = data["verify"], data["verify_series"]
    times = series["times"]
    # the samples are evenly spaced: a first time and a step instead of an array of times per trace
    step = {"x0": times[0], "dx": times[1] - times[0] if len(times) > 1 else 1.0}
    groups = triads([c["state"] for c in v["states"]])
    cols = 2
    layout, cells = grid((len(groups) + cols - 1) // cols, cols, [f"{escape(g)}: error / σ" for g in groups], 150.0)
    traces, shapes = [], []
    colours = list(AXIS_COLOURS.values())
    for (xa, ya), states in zip(cells, groups.values()):
        for j, s in enumerate(states):
            error, sigma = _f32(series["error"][s]), _f32(series["sigma"][s])
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(sigma > 0, error / sigma, np.nan).astype(np.float32)
            traces.append({"type": "scatter", "y": ratio, **step, "xaxis": xa, "yaxis": ya, "name": escape(s),
                           "line": {"width": 1, "color": colours[j % len(colours)]}})  # fmt: skip
        shapes.append({"type": "rect", "xref": f"{xa} domain", "yref": ya, "x0": 0, "x1": 1, "y0": -3, "y1": 3,
                       "fillcolor": "rgba(31,119,180,0.12)", "line": {"width": 0}, "layer": "below"})  # fmt: skip
        layout[f"yaxis{ya[1:]}"].update(autorangeoptions={"include": [-4, 4]}, zeroline=False)
    layout.update(shapes=shapes, showlegend=False, margin={"l": 40, "r": 20, "t": 10, "b": 10})
    return _figure(traces, layout)


def html_of(fig, div_id: str) -> str:
    """The figure as a ``<div>`` and the script that draws it (Plotly's own
    output; its JavaScript is embedded once in the page, not here)."""
    import plotly.io as pio

    return pio.to_html(fig, include_plotlyjs=False, full_html=False, div_id=div_id, default_height=None,
                       config={"displaylogo": False, "responsive": True})  # fmt: skip
