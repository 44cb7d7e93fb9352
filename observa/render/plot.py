"""``observa verify --plot``: error and ±3σ per state over time (matplotlib,
the optional ``plot`` extra)."""

from __future__ import annotations

from observa.errors import InputError


def pyplot():
    """matplotlib's pyplot on the file-only backend, or an input error that
    says how to install it (the optional ``plot`` extra)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        from observa.render.terminal import PLOT_HINT

        raise InputError(PLOT_HINT, about="plot") from None
    return plt


def check_plot(path: str) -> None:
    """Before any work: matplotlib is there and writes ``path``'s format (an
    input error about ``plot`` otherwise)."""
    from pathlib import Path

    plt = pyplot()
    formats = plt.figure().canvas.get_supported_filetypes()
    plt.close("all")
    suffix = Path(path).suffix.lstrip(".").lower()
    if suffix not in formats:
        raise InputError(f"an image format matplotlib writes: {', '.join(sorted(formats))}", about="plot")


def save(fig, path: str, rect: tuple = (0, 0, 1, 1)) -> None:
    """Write ``fig`` to ``path`` and close it; an unwritable path or an
    unknown image format is an input error about ``plot`` (the command names
    the file).  ``rect``: the
    part of the figure the panels fill (a legend below takes the rest)."""
    import matplotlib.pyplot as plt

    fig.tight_layout(rect=rect)
    try:
        fig.savefig(path, dpi=90)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot write it ({exc})", about="plot") from None
    finally:
        plt.close(fig)


def plot(report, states: tuple, path: str, units: dict | None = None) -> None:
    """Error and +-3 sigma per state over time, one panel each, saved to
    ``path``; each panel's axis names its unit (``units``, {state: SI
    unit}), angles in degrees."""
    import numpy as np

    from observa.model.units import ANGLES, shown_unit
    plt = pyplot()
    n = len(states)
    cols = 3
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(12, 2.2 * rows), sharex=True, squeeze=False)
    for j, (ax, check) in enumerate(zip(axes.ravel(), report.checks)):
        scale = np.degrees(1.0) if check.state in ANGLES else 1.0  # people read angles in degrees
        sigma, error = scale * report.sigmas[:, j], scale * report.errors[:, j]
        ax.fill_between(report.times, -3 * sigma, 3 * sigma, color="0.85")
        ax.plot(report.times, error, lw=0.8)
        ax.set_title(f"{check.state}: {check.predicted}, {'converged' if check.converged else 'not converged'}",
                     fontsize=8)  # fmt: skip
        unit = "deg" if check.state in ANGLES else (units or {}).get(check.state) or shown_unit(check.state)
        ax.set_ylabel(f"error ({unit})", fontsize=7)
        bound = max(3 * sigma[len(report.times) // 10 :].max(), 1e-12)
        ax.set_ylim(-1.5 * bound, 1.5 * bound)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=7)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    fig.suptitle(f"{report.layout}: error and ±3σ ({report.motion}, {report.duration:g} s at {report.rate:g} Hz)")
    save(fig, path)
