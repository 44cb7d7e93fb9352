"""``observa report --png``: the layout from three sides (matplotlib, the
``plot`` extra), for READMEs and papers: the same drawing as the page's
3-D view, from the same data (:mod:`observa.report.review`)."""

from __future__ import annotations

import numpy as np

from observa.render.figures import (
    ADDED_COLOUR,
    AXIS_COLOURS,
    BODY_AXIS,
    FAILURE_COLOUR,
    FAR,
    SENSOR_AXIS,
    WORLD_COLOUR,
    failing,
    frame_words,
    type_colour,
)  # fmt: skip

#: (title, horizontal axis, vertical axis) of each panel, in body axes.
SIDES = (("from above", 0, 1), ("from the right side", 0, 2), ("from the front", 1, 2))


def picture(data: dict, path: str) -> None:
    """The layout of ``data`` (``observa report --json``) seen from above,
    the side and the front, saved to ``path``."""
    from observa.render.plot import pyplot, save

    plt = pyplot()
    g = data["geometry"]
    scale, frd = g["extent"], g["frame"] == "FRD"
    names = "xyz"
    words = frame_words(g["frame"])
    down = failing(data)
    near = [(s, w) for s in g["sensors"] + g["added"] for w in s["world"]
            if np.linalg.norm(w["point"]) <= FAR * scale]  # fmt: skip
    kinds = list(dict.fromkeys(s["type"] for s in g["sensors"]))
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.6))
    for ax, (title, i, j) in zip(axes, SIDES):
        for axis, colour in AXIS_COLOURS.items():  # the body frame
            k = names.index(axis)
            if k in (i, j):
                end = np.zeros(3)
                end[k] = BODY_AXIS * scale
                ax.annotate("", xy=(end[i], end[j]), xytext=(0, 0),
                            arrowprops=dict(arrowstyle="-|>", color=colour, lw=2))  # fmt: skip
                ax.text(end[i], end[j], f" {words[axis]}", color=colour, fontsize=8)
        for s in g["sensors"] + g["added"]:
            added = s in g["added"]
            p = np.array(s["position"])
            for a in s["axes"]:
                tip = p + SENSOR_AXIS * scale * np.array(a["direction"])
                ax.plot([p[i], tip[i]], [p[j], tip[j]], color=ADDED_COLOUR if added else AXIS_COLOURS[a["axis"]], lw=1.2)
            colour = ADDED_COLOUR if added else type_colour(kinds.index(s["type"]))
            ax.plot(p[i], p[j], "D" if added else "o", color=colour, ms=6, zorder=3)
            if s["name"] in down:
                ax.plot(p[i], p[j], "o", mfc="none", mec=FAILURE_COLOUR, ms=13, mew=2, zorder=4)
        for s, w in near:
            ax.plot(w["point"][i], w["point"][j], "s", color=WORLD_COLOUR, ms=5)
            ax.plot([s["position"][i], w["point"][i]], [s["position"][j], w["point"][j]], "--", color=WORLD_COLOUR,
                    lw=0.6)  # fmt: skip
        if g["box"] is not None:
            lo, hi = g["box"]["min"], g["box"]["max"]
            ax.add_patch(plt.Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j], fill=False, ec="0.55", lw=1))
        for q in g["points"]:
            ax.plot(q[i], q[j], "+", color="0.55", ms=5)
        # the panel holds the body frame's arrows (annotations, which autoscaling ignores) and all drawn
        drawn = [np.eye(3)[k] * BODY_AXIS * scale for k in range(3)] + [np.zeros(3)]
        drawn += [np.array(s["position"]) + SENSOR_AXIS * scale * np.array(a["direction"]) * t
                  for s in g["sensors"] + g["added"] for a in s["axes"] or [{"direction": (0, 0, 0)}] for t in (0, 1)]
        drawn += [np.array(w["point"]) for _, w in near]
        drawn += [np.array(c) for c in (g["box"]["min"], g["box"]["max"])] if g["box"] is not None else []
        drawn += [np.array(q) for q in g["points"]]
        lo, hi = np.min(drawn, axis=0), np.max(drawn, axis=0)
        pad = 0.12 * max(hi[i] - lo[i], hi[j] - lo[j], scale)
        ax.set_xlim(lo[i] - pad, hi[i] + pad)
        ax.set_ylim(lo[j] - pad, hi[j] + pad)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(f"{names[i]} (m)")
        ax.set_ylabel(f"{names[j]} (m)")
        ax.grid(True, lw=0.4, color="0.9")
        if frd:  # drawn upright, as an FLU body: y (right) and z (down) run the other way
            ax.invert_yaxis()
            if i == 1:
                ax.invert_xaxis()
    from matplotlib.lines import Line2D

    keys = [Line2D([], [], ls="", marker="o", color=type_colour(k), label=kind) for k, kind in enumerate(kinds)]
    if g["added"]:
        keys.append(Line2D([], [], ls="", marker="D", color=ADDED_COLOUR, label="suggested"))
    if down:
        keys.append(Line2D([], [], ls="", marker="o", mfc="none", mec=FAILURE_COLOUR, mew=2,
                           label="single point of failure"))  # fmt: skip
    if near:
        keys.append(Line2D([], [], ls="", marker="s", color=WORLD_COLOUR, label="world points"))
    fig.legend(handles=keys, loc="lower center", ncol=min(len(keys), 6), fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 0.0))  # fmt: skip
    far = sum(len(s["world"]) for s in g["sensors"] + g["added"]) - len(near)
    if far:
        fig.text(0.99, 0.01, f"{far} world point{'s' if far > 1 else ''} farther than {FAR:g} body sizes not drawn",
                 ha="right", fontsize=7, color="0.4")  # fmt: skip
    fig.suptitle(f"{data['layout']} ({g['frame']})", fontsize=11)
    save(fig, path, rect=(0, 0.1, 1, 1))
