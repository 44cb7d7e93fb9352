"""``observa verify --plot``: error and ±3σ per state over time (matplotlib,
the optional ``plot`` extra)."""

from __future__ import annotations

from observa.errors import InputError


def plot(report, states: tuple, path: str) -> None:
    """Error and +-3 sigma per state over time, one panel each, saved to ``path``."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise InputError("the plot needs matplotlib: pip install 'observa-sensors[plot]'") from None
    n = len(states)
    cols = 3
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(12, 2.2 * rows), sharex=True, squeeze=False)
    for j, (ax, check) in enumerate(zip(axes.ravel(), report.checks)):
        ax.fill_between(report.times, -3 * report.sigmas[:, j], 3 * report.sigmas[:, j], color="0.85")
        ax.plot(report.times, report.errors[:, j], lw=0.8)
        ax.set_title(f"{check.state}: {check.predicted}, {'converged' if check.converged else 'not converged'}",
                     fontsize=8)  # fmt: skip
        bound = max(3 * report.sigmas[len(report.times) // 10 :, j].max(), 1e-12)
        ax.set_ylim(-1.5 * bound, 1.5 * bound)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    fig.suptitle(f"{report.layout}: error and ±3σ ({report.motion}, {report.duration:g} s at {report.rate:g} Hz)")
    fig.tight_layout()
    try:
        fig.savefig(path, dpi=90)
    except (OSError, ValueError) as exc:  # unwritable path, unknown image format
        raise InputError(f"{path}: cannot write it ({exc})") from None
    finally:
        plt.close(fig)
