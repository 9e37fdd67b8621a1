"""Figures of a run (matplotlib, installed with the ``plots`` extra): the horizontal
track with the obstacles and the desired path, the depth and altitude profile, and the
sonar ranges over time with the active behaviour."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .run import Trace
    from .scenario import Scenario


def plot_trace(trace: Trace, path: str | Path | None = None,
               scenario: Scenario | None = None) -> Any:
    try:
        import matplotlib

        if path is not None:
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        from des_auv.errors import DesError

        raise DesError("plots need matplotlib: pip install 'des-auv[plots]'") from None
    from .figures import draw_obstacles

    fig, axes = plt.subplots(3, 1, figsize=(8, 9))
    ax = axes[0]
    if scenario is not None:
        draw_obstacles(ax, scenario)
        px, py = zip(*scenario.path, strict=True)
        ax.plot(px, py, "r--", lw=1, label="desired path")
        ax.plot(*scenario.goal[:2], "r*", ms=10, label="goal")
    ax.plot(trace.x, trace.y, "b-", lw=1.2, label="trajectory")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"{trace.meta.get('scenario', '')}: {trace.outcome}")
    ax = axes[1]
    ax.plot(trace.t, trace.depth, label="depth")
    ax.plot(trace.t, trace.altitude, label="altitude")
    ax.plot(trace.t, trace.water_depth, label="water depth")
    ax.invert_yaxis()
    ax.set_ylabel("m")
    ax.legend(fontsize=8)
    ax = axes[2]
    for j, n in enumerate(("FL", "F", "FR", "FD", "D")):
        ax.plot(trace.t, trace.ranges[:, j], lw=0.8, label=n)
    ax.set_ylim(0, 105)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("sonar range (m)")
    ax.legend(fontsize=8, ncol=5)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=90)
        plt.close(fig)
        return None
    return fig
