"""Figures of a closed-loop run in the manner of Xu & Feng (2009), §5 (matplotlib, the
``plots`` extra):

* ``track.png`` — horizontal projection: obstacles, desired path, planned paths and the
  trajectory with the points where the state changed (Fig. 11, Fig. 14);
* ``states.png`` — the state marker over time above the five sonar ranges (Fig. 12);
* ``motion.png`` — speed, heading, pitch, depth with altitude and water depth (Fig. 13);
* ``grid.png`` — the online occupancy grid and the planned path(s) (Fig. 15);
* ``view3d.png`` — a 3-D view of obstacles and trajectory;

and, for a run of one behaviour or a schedule (:func:`plot_trace`), the track, the depth
profile and the sonar ranges.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..control.loop import Trace
    from ..physics.scene import Scenario
    from ..supervision.closed_loop import AutomatonRun

__all__ = ["write_figures", "FIGURES", "plot_trace", "draw_obstacles"]

FIGURES = ("track", "states", "motion", "grid", "view3d")
GREEN = "#7fbf7f"


def _plt() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        from des_auv.errors import DesError

        raise DesError("figures need matplotlib: pip install 'des-auv[plots]'") from None
    return plt


def draw_obstacles(ax: Any, sc: Scenario) -> None:
    from matplotlib.patches import Circle

    from ..physics.world import Cylinder, Prism

    for ob in sc.world.obstacles:
        shade = GREEN if ob.top <= sc.goal[2] else "#c9e6c9"  # pale: below the mission depth
        if isinstance(ob, Prism):
            v = np.vstack([ob.xy, ob.xy[:1]])
            ax.fill(v[:, 0], v[:, 1], color=shade, alpha=0.9, lw=0)
        elif isinstance(ob, Cylinder):
            ax.add_patch(Circle((ob.cx, ob.cy), ob.radius, color=shade))


def _plan_view(ax: Any, sc: Scenario) -> None:
    """The horizontal projection's frame: the scene's bounds, metres east and north."""
    x0, x1, y0, y1 = sc.world.bounds
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.legend(loc="best", fontsize=7)


def track(run: AutomatonRun, sc: Scenario, ax: Any) -> None:
    tr = run.trace
    draw_obstacles(ax, sc)
    px, py = zip(*sc.path, strict=True)
    ax.plot(px, py, "r-", lw=1.2, label="desired path A→B")
    for k, p in enumerate(run.plans):
        if p["path"]:
            qx, qy = zip(*p["path"], strict=True)
            ax.plot(qx, qy, "m--", lw=1.2, label="planned path" if k == 0 else None)
            ax.annotate("C", p["start"], textcoords="offset points", xytext=(-10, 6),
                        color="m")
    ax.plot(tr.x, tr.y, "b-", lw=1.0, label="trajectory")
    st = tr.state
    idx = [i for i in range(1, len(st)) if st[i] != st[i - 1]]
    if idx:
        ax.plot(tr.x[idx], tr.y[idx], "k.", ms=4, label="state change")
    ax.plot(px[0], py[0], "ko", ms=5)
    ax.annotate("A", (px[0], py[0]), textcoords="offset points", xytext=(-12, -12))
    ax.plot(*sc.goal[:2], "r*", ms=10)
    ax.annotate("B", sc.goal[:2], textcoords="offset points", xytext=(6, -12))
    _plan_view(ax, sc)
    who = "Gc under M" if run.supervised else "G alone"
    ax.set_title(f"{sc.name} — {who}: {tr.outcome} at {tr.t[-1]:.0f} s", fontsize=9)


def states(run: AutomatonRun, sc: Scenario, fig: Any) -> None:
    tr = run.trace
    axes = fig.subplots(6, 1, sharex=True)
    present = sorted(set(tr.state)) or ["—"]
    level = {s: i for i, s in enumerate(present)}
    axes[0].step(tr.t, [level[s] for s in tr.state], where="post", color="k", lw=1)
    axes[0].set_yticks(range(len(present)), present, fontsize=7)
    axes[0].set_ylabel("state")
    axes[0].set_title(f"{sc.name}: state marker and sonar ranges", fontsize=9)
    for j, n in enumerate(("FL", "F", "FR", "FD", "D")):
        axes[j + 1].plot(tr.t, tr.ranges[:, j], lw=0.8)
        axes[j + 1].set_ylim(0, 105)
        axes[j + 1].set_ylabel(f"{n} (m)", fontsize=8)
    axes[-1].set_xlabel("time (s)")


def motion(run: AutomatonRun, sc: Scenario, fig: Any) -> None:
    tr = run.trace
    axes = fig.subplots(4, 1, sharex=True)
    axes[0].plot(tr.t, tr.speed, lw=1)
    axes[0].set_ylabel("speed (m/s)", fontsize=8)
    axes[1].plot(tr.t, np.degrees(np.mod(tr.heading, 2 * math.pi)), lw=1)
    axes[1].set_ylabel("heading (°)", fontsize=8)
    axes[2].plot(tr.t, np.degrees(tr.pitch), lw=1)
    axes[2].set_ylabel("pitch (°)", fontsize=8)
    axes[3].plot(tr.t, tr.depth, lw=1, label="depth")
    axes[3].plot(tr.t, tr.altitude, lw=1, label="altitude")
    axes[3].plot(tr.t, tr.water_depth, lw=1, label="water depth")
    axes[3].invert_yaxis()
    axes[3].set_ylabel("m", fontsize=8)
    axes[3].legend(fontsize=7, ncol=3)
    axes[3].set_xlabel("time (s)")
    axes[0].set_title(f"{sc.name}: motion", fontsize=9)


def grid(run: AutomatonRun, sc: Scenario, ax: Any) -> None:
    """The online map as the planner saw it at the last plan (free white, unknown grey,
    occupied black), that plan in bold, earlier ones thin."""
    g = run.grid
    last = run.plans[-1] if run.plans else None
    when = f"at t = {last['time']:.0f} s, the last plan" if last else "at the end"
    if g is not None:
        lo = last["logodds"] if last is not None and "logodds" in last else g.logodds
        occ = 1.0 / (1.0 + np.exp(-np.asarray(lo, dtype=float)))
        ext = (g.x0, g.x0 + g.nx * g.cell, g.y0, g.y0 + g.ny * g.cell)
        ax.imshow(occ, origin="lower", extent=ext, cmap="Greys", vmin=0, vmax=1,
                  interpolation="nearest")
    for k, p in enumerate(run.plans):
        if p["path"]:
            qx, qy = zip(*p["path"], strict=True)
            bold = p is last
            ax.plot(qx, qy, "m-", lw=1.8 if bold else 0.8, alpha=1.0 if bold else 0.5,
                    label="planned path" if bold else ("earlier plans" if k == 0 else None))
        ax.plot(*p["start"], "mo" if p["path"] else "rx", ms=4)
    ax.plot(run.trace.x, run.trace.y, "b-", lw=0.6, alpha=0.6, label="trajectory")
    ax.plot(*sc.goal[:2], "r*", ms=10)
    _plan_view(ax, sc)
    n = len(run.plans)
    ax.set_title(f"{sc.name}: online map {when} ({n} plan{'' if n == 1 else 's'})",
                 fontsize=9)


def view3d(run: AutomatonRun, sc: Scenario, fig: Any) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from ..physics.world import Cylinder, Prism

    ax = fig.add_subplot(projection="3d")
    tr = run.trace
    for ob in sc.world.obstacles:
        bottom = min(ob.bottom if isinstance(ob, Prism) else math.inf,
                     float(sc.world.seabed_depth(float(tr.x[0]), float(tr.y[0]))))
        if isinstance(ob, Prism):
            v = ob.xy
        elif isinstance(ob, Cylinder):
            a = np.linspace(0, 2 * np.pi, 24)
            v = np.column_stack([ob.cx + ob.radius * np.sin(a), ob.cy + ob.radius * np.cos(a)])
        else:  # pragma: no cover - every obstacle is one of the two
            continue
        faces = []
        for i in range(len(v)):
            j = (i + 1) % len(v)
            faces.append([(v[i, 0], v[i, 1], ob.top), (v[j, 0], v[j, 1], ob.top),
                          (v[j, 0], v[j, 1], bottom), (v[i, 0], v[i, 1], bottom)])
        faces.append([(x, y, ob.top) for x, y in v])
        ax.add_collection3d(Poly3DCollection(faces, facecolor=GREEN, alpha=0.35,
                                             edgecolor="none"))
        ax.plot(np.append(v[:, 0], v[0, 0]), np.append(v[:, 1], v[0, 1]),
                np.full(len(v) + 1, ob.top), color="g", lw=0.8)
    ax.plot(tr.x, tr.y, tr.depth, "b-", lw=1.2)
    ax.invert_zaxis()
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_zlabel("depth (m)")
    ax.set_title(f"{sc.name}: 3-D view", fontsize=9)


def write_figures(run: AutomatonRun, sc: Scenario, out: Path,
                  which: tuple[str, ...] = FIGURES, prefix: str = "") -> list[Path]:
    """Write the figures to ``out``; their paths."""
    plt = _plt()
    written: list[Path] = []
    for name in which:
        if name == "grid" and not run.plans and run.grid is None:
            continue
        if name in ("track", "grid"):
            fig, ax = plt.subplots(figsize=(7, 6))
            (track if name == "track" else grid)(run, sc, ax)
        else:
            fig = plt.figure(figsize=(8, 8 if name == "states" else 6.5))
            {"states": states, "motion": motion, "view3d": view3d}[name](run, sc, fig)
        fig.tight_layout()
        p = out / f"{prefix}{name}.png"
        fig.savefig(p, dpi=90)
        plt.close(fig)
        written.append(p)
    return written


def plot_trace(trace: Trace, path: str | Path | None = None,
               scenario: Scenario | None = None) -> Any:
    """The track, depth profile and sonar ranges of a plain run (no automaton): three
    panels, written to ``path`` or returned as a figure."""
    plt = _plt()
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
