"""``des-auv campaign report DIR``: the statistics of a campaign folder, as Markdown
(printed, and written to ``DIR/report/report.md``) and PNG figures beside it.

* a BARN-style summary per mode, clean and noisy: success, collision and timeout
  rates with Wilson 95 % intervals and the mean time score
  (:func:`sim.experiment.campaign.time_score`);
* outcome rates per family and mode, clean and noisy, with Wilson 95 % intervals
  (:mod:`sim.experiment.statistics`);
* the failures, classified: collision, envelope, livelock of G, loop of M, surfaced (M
  gave up), time limit, clearance (the goal, but nearer an obstacle than the safety
  radius), error — each with example runs;
* success per parameter bin of every family, and the figures: success against U depth,
  sonar noise and clutter density (one line per mode, interval bars);
* a gallery of the failing runs' tracks (from ``DIR/traces/``);
* the cost: wall time, simulated time, × real time per worker.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from des_auv.errors import UsageError

from .campaign import MANIFEST, MODES, read_rows
from .statistics import CLASSES, Rate, bins, group, in_bin, rate, success

__all__ = ["build_report", "PLOTS"]

Row = Mapping[str, Any]
# (template, parameter, axis label) of the headline figures
PLOTS = (("u_trap", "p_depth", "U depth (m)"),
         ("*", "p_noise", "sonar noise σ (m)"),
         ("clutter", "p_density", "clutter density (pillars per km²)"))
MODE_NAMES = {"supervised": "Gc+M", "G": "G alone"}


def _table(head: Sequence[str], rows: Sequence[Sequence[Any]]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out


def _pct(r: Rate) -> str:
    return "—" if not r.n else f"{100 * r.p:.1f} %"


def _outcome_rows(rows: Sequence[Row]) -> list[list[Any]]:
    out: list[list[Any]] = []
    fams = list(dict.fromkeys(r["family"] for r in rows))
    groups: list[tuple[str, list[Row]]] = [
        *((f, [r for r in rows if r["family"] == f]) for f in fams),
        ("**all clean**", [r for r in rows if not r.get("noisy")]),
        ("**all noisy**", [r for r in rows if r.get("noisy")])]
    for label, sel in groups:
        for mode in MODES:
            rs = [r for r in sel if r["mode"] == mode]
            if not rs:
                continue
            cells = [label, MODE_NAMES[mode], len(rs), str(rate(rs, success))]
            cells += [_pct(Rate(sum(1 for r in rs if r["outcome"] == c), len(rs)))
                      for c in CLASSES]
            out.append(cells)
    return out


TIMEOUTS = ("time", "livelock", "surfaced")  # BARN's "timeout": no goal, no collision


def _barn_rows(rows: Sequence[Row]) -> list[list[Any]]:
    """Per mode, clean and noisy: runs, success, collision (or envelope), timeout, mean
    time score."""
    out: list[list[Any]] = []
    for mode in MODES:
        for label, noisy in (("clean", False), ("noisy", True), ("all", None)):
            rs = [r for r in rows if r["mode"] == mode and r.get("outcome") != "error"
                  and (noisy is None or bool(r.get("noisy")) == noisy)]
            if not rs:
                continue
            scores = [float(r["time_score"]) for r in rs
                      if isinstance(r.get("time_score"), (int, float))]
            coll = rate(rs, lambda r: r["outcome"] in ("collision", "envelope"))
            tout = rate(rs, lambda r: r["outcome"] in TIMEOUTS)
            out.append([MODE_NAMES[mode], label, len(rs), str(rate(rs, success)),
                        str(coll), str(tout),
                        f"{sum(scores) / len(scores):.3f}" if scores else "—"])
    return out


def _failures(rows: Sequence[Row]) -> list[list[Any]]:
    out = []
    for (mode, fail), rs in sorted(group([r for r in rows if r.get("failure")],
                                         "mode", "failure").items(),
                                   key=lambda kv: (MODES.index(kv[0][0]), kv[0][1])):
        fams = ", ".join(f"{f} {n}" for f, n in sorted(
            {r["family"]: sum(1 for q in rs if q["family"] == r["family"])
             for r in rs}.items()))
        ex = ", ".join(f"`{r['key']}`" for r in rs[:3])
        out.append([MODE_NAMES.get(mode, mode), fail, len(rs), fams, ex])
    return out


def _numeric(rows: Sequence[Row], col: str) -> list[float]:
    out = []
    for r in rows:
        v = r.get(col)
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out.append(float(v))
    return out


def _binned(rows: Sequence[Row], col: str, n: int = 4
            ) -> list[tuple[tuple[float, float], dict[str, Rate]]]:
    vals = _numeric(rows, col)
    bs = bins(vals, n)
    out = []
    for i, b in enumerate(bs):
        inb = [r for r in rows if isinstance(r.get(col), (int, float))
               and in_bin(float(r[col]), b, i == len(bs) - 1)]
        out.append((b, {m: rate([r for r in inb if r["mode"] == m], success)
                        for m in MODES}))
    return out


def _param_sections(rows: Sequence[Row]) -> list[str]:
    out: list[str] = []
    for (fam,), rs in group(rows, "family").items():
        cols = sorted({k for r in rs for k in r if k.startswith("p_")})
        for col in cols:
            if len(set(_numeric(rs, col))) < 2:
                continue
            modes = [m for m in MODES if any(r["mode"] == m for r in rs)]
            body = []
            for (lo, hi), by_mode in _binned(rs, col):
                body.append([f"{lo:.3g} – {hi:.3g}",
                             *(f"{by_mode[m]} (n = {by_mode[m].n})" for m in modes)])
            out += [f"**{fam}, {col[2:]}** — success", "",
                    *_table([col[2:], *(MODE_NAMES[m] for m in modes)], body), ""]
    return out


def _plot(rows: Sequence[Row], template: str, col: str, label: str, path: Path) -> bool:
    rs = [r for r in rows if (template == "*" or r.get("template") == template)]
    if template == "*":  # noise: a clean run has σ 0
        rs = [{**r, col: r.get(col) if isinstance(r.get(col), (int, float)) else 0.0}
              for r in rs if r.get("outcome") != "error"]
    if len(set(_numeric(rs, col))) < 2:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for mode in MODES:
        pts = [((lo + hi) / 2, by[mode]) for (lo, hi), by in _binned(rs, col, 5)
               if by[mode].n]
        if not pts:
            continue
        xs = [x for x, _ in pts]
        ps = [100 * r.p for _, r in pts]
        err = [[100 * (r.p - r.interval[0]) for _, r in pts],
               [100 * (r.interval[1] - r.p) for _, r in pts]]
        ax.errorbar(xs, ps, yerr=err, marker="o", capsize=3,
                    label=MODE_NAMES[mode])
    ax.set_xlabel(label)
    ax.set_ylabel("success (%)")
    ax.set_ylim(-3, 103)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"success against {label} (Wilson 95 %)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def _gallery(folder: Path, rows: Sequence[Row], path: Path, limit: int = 24) -> int:
    from ..output.figures import draw_obstacles
    from .scenario import parse_scenario

    failing = [r for r in rows if r.get("failure") and r.get("outcome") != "error"]
    failing.sort(key=lambda r: (MODES.index(r["mode"]) if r["mode"] in MODES else 9,
                                r.get("order", 0)))
    shown = []
    for r in failing:
        d = folder / "traces" / r["key"].replace("/", "_")
        if (d / "track.csv").exists() and (d / "scene.yaml").exists():
            shown.append((r, d))
        if len(shown) >= limit:
            break
    if not shown:
        return 0
    import csv

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = min(4, len(shown))
    nrow = math.ceil(len(shown) / cols)
    fig, axes = plt.subplots(nrow, cols, figsize=(3.4 * cols, 3.0 * nrow), squeeze=False)
    for ax in axes.flat[len(shown):]:
        ax.axis("off")
    for ax, (r, d) in zip(axes.flat, shown, strict=False):
        sc = parse_scenario((d / "scene.yaml").read_text(encoding="utf-8"), str(d))
        draw_obstacles(ax, sc)
        with (d / "track.csv").open(encoding="utf-8") as f:
            pts = [(float(q["x"]), float(q["y"])) for q in csv.DictReader(f)]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=0.8,
                color="C0" if r["mode"] == "supervised" else "C3")
        ax.plot(*sc.goal[:2], marker="*", color="gold", ms=9, mec="k")
        x0, x1, y0, y1 = sc.world.bounds
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=5)
        ax.set_title(f"{r['scene']} {MODE_NAMES.get(r['mode'], r['mode'])}\n"
                     f"{r['failure']}", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return len(shown)


def _livelocks(rows: Sequence[Row]) -> list[str]:
    g = [r for r in rows if r["mode"] == "G" and r.get("failure") == "livelock of G"]
    if not g:
        return ["G alone had no livelock in this campaign."]
    paper = [r for r in g if "s12 s24 s41 s12 s24 s41" in (r.get("events") or "")]
    out = [f"G alone livelocked in {len(g)} runs; in {len(paper)} of them the events "
           "repeat the paper's cycle Σ12 Σ24 Σ41 (at least twice in a row)."]
    for (fam,), rs in group(g, "family").items():
        k = sum(1 for r in rs if r in paper)
        out.append(f"- {fam}: {len(rs)} livelocks, {k} with the paper's cycle")
    return out


def build_report(folder: str | Path, out: str | Path | None = None,
                 figures: bool = True) -> str:
    """Write ``report.md`` (and the PNGs) into ``out`` (default ``DIR/report``); return
    the Markdown."""
    folder = Path(folder)
    if not (folder / MANIFEST).exists():
        raise UsageError(f"{folder}: not a campaign folder (no {MANIFEST})")
    manifest = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    rows = read_rows(folder)
    dest = Path(out) if out is not None else folder / "report"
    dest.mkdir(parents=True, exist_ok=True)
    jobs = _expected_runs(manifest)
    lines = [f"# Campaign {manifest['name']}: {len(rows)} runs of {jobs} "
             f"({manifest['runs']} scenes, seed {manifest['seed']})", ""]
    if len(rows) < jobs:
        lines += [f"**Incomplete**: {jobs - len(rows)} runs have no row yet "
                  f"(`des-auv campaign resume {folder}` finishes it).", ""]
    if not rows:
        text = "\n".join([*lines, "No runs yet."]) + "\n"
        (dest / "report.md").write_text(text, encoding="utf-8")
        return text
    lines += ["Success = the goal reached with no collision, inside the depth envelope and "
              "never nearer an obstacle than the vehicle's safety radius.  Rates with "
              "Wilson 95 % intervals.", "", "## Summary (BARN-style)", "",
              "Collision counts a breach of the depth envelope too; timeout is every run "
              "that ended without the goal and without a collision (the time limit, a "
              "livelock, M's surfacing).  The time score is BARN's: 0 for a failure, else "
              "OT / clip(AT, OT, 8 OT), OT the reference path on the true map at the "
              "nominal speed.", ""]
    lines += _table(["run", "scenes", "runs", "success [95 % CI]", "collision [95 % CI]",
                     "timeout [95 % CI]", "time score"], _barn_rows(rows))
    lines += ["", "## Outcomes", ""]
    lines += _table(["family", "run", "runs", "success [95 % CI]", *CLASSES],
                    _outcome_rows(rows))
    lines += ["", "## Failures, classified", ""]
    fails = _failures(rows)
    lines += _table(["run", "class", "runs", "by family", "examples"], fails) if fails \
        else ["No failures."]
    lines += ["", "## G alone's livelocks", "", *_livelocks(rows), ""]
    lines += ["## Success per parameter bin", "", *_param_sections(rows)]
    if figures:
        lines += ["## Figures", ""]
        for template, col, label in PLOTS:
            name = f"success_vs_{col[2:]}.png"
            if _plot(rows, template, col, label, dest / name):
                lines += [f"![success against {label}]({name})", ""]
        n = _gallery(folder, rows, dest / "gallery.png")
        if n:
            lines += [f"Failing runs ({n} shown; blue Gc+M, red G alone; traces in "
                      f"`traces/`):", "", "![failing runs](gallery.png)", ""]
    wall = sum(float(r.get("wall_time") or 0) for r in rows)
    sim_t = sum(float(r.get("time") or 0) for r in rows)
    lines += ["## Cost", "",
              f"{len(rows)} runs, {sim_t / 3600:.1f} h simulated in {wall / 60:.1f} "
              f"worker-minutes: {sim_t / wall if wall else 0:.0f}× real time per worker.",
              ""]
    text = "\n".join(lines)
    (dest / "report.md").write_text(text, encoding="utf-8")
    return text


def _expected_runs(manifest: Mapping[str, Any]) -> int:
    from .campaign import Campaign

    return len(Campaign.from_manifest(manifest).jobs(int(manifest["runs"])))
