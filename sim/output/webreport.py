"""The simulator's parts of the HTML report (des_auv.webreport): a run — its track over
the scene's obstacles, depth and behaviour timeline, and a time slider that moves the
vehicle and shows its sonar ranges, the automaton's and the supervisor's state — and a
campaign — success, collision, livelock and surfacing rates per family with Wilson 95 %
intervals, and a gallery of the failing runs' tracks.

Drawings are SVG written here (no plotting library): a polyline per track, decimated to
what a screen shows, so that the report of a thousand-scene campaign stays small.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from des_auv.errors import UsageError
from des_auv.webreport import Section, esc

from ..experiment.campaign import MANIFEST, read_rows
from ..experiment.report import MODE_NAMES
from ..experiment.scenario import SCENARIO_DIR, load_scenario, parse_scenario
from ..experiment.statistics import success, wilson
from ..physics.scene import Scenario
from ..physics.sonar import PAPER_SONARS, SONAR_NAMES
from ..physics.world import Cylinder, Prism

__all__ = ["run_section", "campaign_section", "scene_svg"]

BEHAVIOUR_COLOURS = ("#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948",
                     "#b07aa1", "#ff9da7")
RATES = (("success", "success", "#1a7f37"), ("collision", "collision", "#c62828"),
         ("livelock", "livelock", "#6a3d9a"), ("surfaced", "surfaced", "#b26a00"))
MAX_TRACK_POINTS = 400  # a gallery thumbnail's polyline


def _f(v: float) -> str:
    return f"{v:.1f}"


def _decimate(points: Sequence[tuple[float, float]], n: int) -> list[tuple[float, float]]:
    if len(points) <= n:
        return list(points)
    step = (len(points) - 1) / (n - 1)
    return [points[round(i * step)] for i in range(n)]


def scene_svg(sc: Scenario, cls: str = "scene", inner: str = "") -> str:
    """The scene in plan view (east right, north up): obstacles, the desired path, the
    goal; ``inner`` is drawn on top, in world coordinates."""
    x0, x1, y0, y1 = sc.world.bounds
    w, h = x1 - x0, y1 - y0
    parts = []
    for ob in sc.world.obstacles:
        shade = "#7fbf7f" if ob.top <= sc.goal[2] else "#c9e6c9"  # pale: below the mission
        if isinstance(ob, Prism):
            pts = " ".join(f"{_f(x)},{_f(y)}" for x, y in ob.xy)
            parts.append(f'<polygon points="{pts}" fill="{shade}"/>')
        elif isinstance(ob, Cylinder):
            parts.append(f'<circle cx="{_f(ob.cx)}" cy="{_f(ob.cy)}" r="{_f(ob.radius)}" '
                         f'fill="{shade}"/>')
    path = " ".join(f"{_f(x)},{_f(y)}" for x, y in sc.path)
    stroke = max(w, h) / 400
    parts.append(f'<polyline points="{path}" fill="none" stroke="#d62728" '
                 f'stroke-width="{stroke:.2f}" stroke-dasharray="{4 * stroke:.1f}"/>')
    gx, gy = sc.goal[0], sc.goal[1]
    parts.append(f'<circle cx="{_f(gx)}" cy="{_f(gy)}" r="{_f(max(w, h) / 80)}" '
                 f'fill="gold" stroke="#333" stroke-width="{stroke:.2f}"/>')
    # world y up: flip inside the drawing, so the numbers stay metres east and north
    return (f'<svg class="{cls}" viewBox="{_f(x0)} {_f(-y1)} {_f(w)} {_f(h)}" '
            f'xmlns="http://www.w3.org/2000/svg" role="img" aria-label="{esc(sc.name)}">'
            f'<g transform="scale(1,-1)">{"".join(parts)}{inner}</g></svg>')


# ------------------------------------------------------------------------------- runs
def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise UsageError(f"--run {path.parent}: no {path.name} there (des-auv simulate "
                         f"SCENE -o {path.parent} writes a run folder)") from None
    except ValueError as exc:
        raise UsageError(f"{path}: not JSON ({exc})") from None


def _scene_of(folder: Path, name: str | None) -> Scenario:
    if (folder / "scene.yaml").exists():
        return load_scenario(folder / "scene.yaml")
    if name and (SCENARIO_DIR / f"{name}.yaml").exists():
        return load_scenario(SCENARIO_DIR / f"{name}.yaml")
    raise UsageError(f"--run {folder}: no scene.yaml there and {name!r} is not a scene of "
                     f"the library: the track has nothing to be drawn over")


def _supervisor_states(folder: Path, times: Sequence[float]) -> list[str]:
    """The closed loop's state at each sample: its components after the plant's (the
    supervisor's and the detectors'), from events_closed_loop.csv."""
    path = folder / "events_closed_loop.csv"
    if not path.exists():
        return [""] * len(times)
    with path.open(encoding="utf-8") as f:
        log = [(float(r["time"]), r["source"], r["target"]) for r in csv.DictReader(f)]
    out, k = [], 0
    current = log[0][1] if log else ""
    for t in times:
        while k < len(log) and log[k][0] <= t:
            current = log[k][2]
            k += 1
        out.append(current.split(".", 1)[1] if "." in current else current)
    return out


def _strip(values: Sequence[float], times: Sequence[float], label: str, width: int = 1000,
           height: int = 120, invert: bool = False) -> str:
    """A line plot against time with a cursor the slider moves."""
    t0, t1 = times[0], times[-1]
    lo, hi = min(values), max(values)
    span = (hi - lo) or 1.0
    pad = 40

    def px(t: float) -> float:
        return pad + (t - t0) / ((t1 - t0) or 1) * (width - pad - 10)

    def py(v: float) -> float:
        frac = (v - lo) / span
        return 10 + (frac if invert else 1 - frac) * (height - 30)

    pts = _decimate([(px(t), py(v)) for t, v in zip(times, values, strict=True)], 1500)
    line = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
    return (f'<svg class="strip" viewBox="0 0 {width} {height}" '
            f'xmlns="http://www.w3.org/2000/svg" role="img" aria-label="{esc(label)}">'
            f'<text x="2" y="12" font-size="11">{esc(label)}</text>'
            f'<text x="2" y="{height - 22}" font-size="10">{hi if invert else lo:.0f}</text>'
            f'<text x="2" y="24" font-size="10">{lo if invert else hi:.0f}</text>'
            f'<polyline points="{line}" fill="none" stroke="#0b5cad" stroke-width="1.2"/>'
            f'<text x="{pad}" y="{height - 4}" font-size="10">{t0:.0f} s</text>'
            f'<text x="{width - 60}" y="{height - 4}" font-size="10">{t1:.0f} s</text>'
            f'<line class="cursor" data-x0="{pad}" data-w="{width - pad - 10}" x1="{pad}" '
            f'x2="{pad}" y1="0" y2="{height - 18}" stroke="#d62728" stroke-width="1.5"/>'
            f"</svg>")


def _timeline(behaviours: Sequence[str], times: Sequence[float], width: int = 1000,
              height: int = 70) -> str:
    """Coloured bands, one per stretch of one behaviour, with a legend and a cursor."""
    t0, t1 = times[0], times[-1]
    pad = 40
    names = list(dict.fromkeys(behaviours))
    colour = {b: BEHAVIOUR_COLOURS[i % len(BEHAVIOUR_COLOURS)] for i, b in enumerate(names)}

    def px(t: float) -> float:
        return pad + (t - t0) / ((t1 - t0) or 1) * (width - pad - 10)

    bands, start = [], 0
    for i in range(1, len(behaviours) + 1):
        if i == len(behaviours) or behaviours[i] != behaviours[start]:
            end_t = times[i] if i < len(times) else t1
            bands.append(f'<rect x="{px(times[start]):.1f}" y="14" '
                         f'width="{max(px(end_t) - px(times[start]), 0.5):.1f}" height="22" '
                         f'fill="{colour[behaviours[start]]}"><title>'
                         f"{esc(behaviours[start])} from {times[start]:.0f} s</title></rect>")
            start = i
    legend = "".join(f'<rect x="{pad + 170 * k}" y="46" width="10" height="10" '
                     f'fill="{colour[b]}"/><text x="{pad + 170 * k + 14}" y="55" '
                     f'font-size="10">{esc(b)}</text>' for k, b in enumerate(names))
    return (f'<svg class="strip" viewBox="0 0 {width} {height}" '
            f'xmlns="http://www.w3.org/2000/svg" role="img" aria-label="behaviours">'
            f'<text x="2" y="12" font-size="11">behaviour</text>{"".join(bands)}{legend}'
            f'<line class="cursor" data-x0="{pad}" data-w="{width - pad - 10}" x1="{pad}" '
            f'x2="{pad}" y1="10" y2="40" stroke="#d62728" stroke-width="1.5"/></svg>')


def _run_html(rid: str, title: str, sc: Scenario, samples: dict[str, Any],
              metrics: dict[str, Any]) -> str:
    track = " ".join(f"{_f(x)},{_f(y)}" for x, y in
                     _decimate(list(zip(samples["x"], samples["y"], strict=True)), 3000))
    stroke = max(sc.world.bounds[1] - sc.world.bounds[0],
                 sc.world.bounds[3] - sc.world.bounds[2]) / 500
    rays = "".join(f'<line class="ray" data-sonar="{n}" stroke="#ff7f0e" '
                   f'stroke-width="{stroke:.2f}" opacity="0.8"/>'
                   for n, s in zip(SONAR_NAMES, PAPER_SONARS, strict=True)
                   if abs(s.pitch_deg) < 80)
    inner = (f'<polyline class="track" points="{track}" fill="none" stroke="#0b5cad" '
             f'stroke-width="{stroke:.2f}"/>{rays}'
             f'<polygon class="vehicle" fill="#d62728" stroke="#000" '
             f'stroke-width="{stroke / 2:.2f}"/>')
    n = len(samples["t"])
    fields = ("t", "position", "depth", "heading", "behaviour", "state", "supervisor",
              "sonars")
    readout = "".join(f'<tr><td>{f}</td><td data-field="{f}"></td></tr>' for f in fields)
    outcome = metrics.get("outcome", "?")
    return (f'<article class="run" id="{rid}"><h3>{esc(title)} <small>{esc(sc.name)} — '
            f"{esc(outcome)} after {samples['t'][-1]:.0f} s, path "
            f"{metrics.get('path_length', 0):.0f} m, min clearance "
            f"{metrics.get('min_clearance', 0):.1f} m</small></h3>"
            f'<div class="views">{scene_svg(sc, inner=inner)}'
            f'<table class="readout">{readout}</table></div>'
            f'<input type="range" class="slider" min="0" max="{n - 1}" value="0" step="1" '
            f'aria-label="time">'
            f'{_strip(samples["depth"], samples["t"], "depth (m)", invert=True)}'
            f'{_timeline(samples["behaviour"], samples["t"])}</article>')


def run_section(folders: Sequence[Path]) -> Section:
    """Each ``des-auv simulate -o DIR`` folder: the track and a slider through time."""
    parts, runs = [], []
    for i, folder in enumerate(folders):
        metrics = _read_json(folder / "metrics.json")
        trace = _read_json(folder / "trace.json")
        rows = trace.get("rows") or []
        if not rows:
            raise UsageError(f"--run {folder}: its trace.json holds no samples")
        sc = _scene_of(folder, metrics.get("scenario") or trace.get("meta", {}).get(
            "scenario"))
        samples: dict[str, Any] = {c: [round(float(r[c]), 2) for r in rows]
                                   for c in ("t", "x", "y", "depth")}
        samples["heading"] = [round(float(r["heading"]), 4) for r in rows]
        samples["behaviour"] = [str(r.get("behaviour", "")) for r in rows]
        samples["state"] = [str(r.get("state", "")) for r in rows]
        samples["ranges"] = [[round(float(r.get(f"range_{n}") or 0.0), 1) for r in rows]
                             for n in SONAR_NAMES]
        samples["supervisor"] = _supervisor_states(folder, samples["t"])
        rid = f"run{i}"
        x0, x1, y0, y1 = sc.world.bounds
        size = max(x1 - x0, y1 - y0) / 60
        who = "Gc under M" if metrics.get("supervised") else "G alone"
        parts.append(_run_html(rid, f"{folder.name}: {who}", sc, samples, metrics))
        runs.append({"id": rid, "samples": samples, "size": size,
                     "t0": samples["t"][0], "t1": samples["t"][-1],
                     "sonars": [{"name": n, "yaw": math.radians(s.yaw_deg),
                                 "pitch": math.radians(s.pitch_deg)}
                                for n, s in zip(SONAR_NAMES, PAPER_SONARS, strict=True)]})
    return Section("runs", "Runs", "\n".join(parts), {"runs": runs})


# --------------------------------------------------------------------------- campaign
def _rate_plot(title: str, colour: str, groups: list[tuple[str, int, int]]) -> str:
    """Rates with their Wilson 95 % intervals: one row per family and run."""
    row_h, left, width = 18, 190, 460
    height = 30 + row_h * len(groups)
    out = [f'<svg class="plot" viewBox="0 0 {width} {height}" width="{width}" '
           f'height="{height}" xmlns="http://www.w3.org/2000/svg" role="img" '
           f'aria-label="{esc(title)}"><text x="4" y="14" font-size="12" '
           f'font-weight="bold">{esc(title)} (95 % Wilson)</text>']
    span = width - left - 20
    for pct in (0, 50, 100):
        x = left + span * pct / 100
        out.append(f'<line x1="{x}" x2="{x}" y1="20" y2="{height - 8}" stroke="#ddd"/>'
                   f'<text x="{x - 8}" y="{height}" font-size="9">{pct}%</text>')
    for k, (label, hits, n) in enumerate(groups):
        y = 30 + row_h * k
        lo, hi = wilson(hits, n)
        p = hits / n if n else 0.0
        out.append(f'<text x="4" y="{y + 4}" font-size="10">{esc(label)} ({n})</text>'
                   f'<line x1="{left + span * lo:.1f}" x2="{left + span * hi:.1f}" '
                   f'y1="{y}" y2="{y}" stroke="{colour}" stroke-width="2"/>'
                   f'<circle cx="{left + span * p:.1f}" cy="{y}" r="3.5" fill="{colour}">'
                   f"<title>{esc(label)}: {hits} of {n} = {100 * p:.1f} % "
                   f"[{100 * lo:.1f}, {100 * hi:.1f}]</title></circle>")
    out.append("</svg>")
    return "".join(out)


def _is(row: dict[str, Any], what: str) -> bool:
    if what == "success":
        return success(row)
    return row.get("outcome") == what


def campaign_section(folder: Path, gallery: int = 24) -> Section:
    """A ``des-auv campaign run`` folder: the rates per family and run, the gallery."""
    if not (folder / MANIFEST).exists():
        raise UsageError(f"--campaign {folder}: not a campaign folder (no {MANIFEST})")
    manifest = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    rows = read_rows(folder)
    keys: list[tuple[str, str]] = list(dict.fromkeys((r["family"], r["mode"]) for r in rows))
    plots = []
    for what, title, colour in RATES:
        groups = []
        for fam, mode in keys:
            sel = [r for r in rows if r["family"] == fam and r["mode"] == mode]
            groups.append((f"{fam} · {MODE_NAMES.get(mode, mode)}",
                           sum(1 for r in sel if _is(r, what)), len(sel)))
        plots.append(_rate_plot(title, colour, groups))
    failing = [r for r in rows if r.get("failure") and r.get("outcome") != "error"]
    shown = []
    for r in failing:
        d = folder / "traces" / r["key"].replace("/", "_")
        if not ((d / "track.csv").exists() and (d / "scene.yaml").exists()):
            continue
        sc = parse_scenario((d / "scene.yaml").read_text(encoding="utf-8"), str(d))
        with (d / "track.csv").open(encoding="utf-8") as f:
            pts = [(float(q["x"]), float(q["y"])) for q in csv.DictReader(f)]
        stroke = max(sc.world.bounds[1] - sc.world.bounds[0],
                     sc.world.bounds[3] - sc.world.bounds[2]) / 250
        colour = "#0b5cad" if r["mode"] == "supervised" else "#c62828"
        line = " ".join(f"{_f(x)},{_f(y)}" for x, y in _decimate(pts, MAX_TRACK_POINTS))
        inner = (f'<polyline points="{line}" fill="none" stroke="{colour}" '
                 f'stroke-width="{stroke:.2f}"/>')
        shown.append(f"<figure>{scene_svg(sc, 'thumb', inner)}<figcaption>"
                     f"{esc(r['key'])} · {esc(MODE_NAMES.get(r['mode'], r['mode']))}: "
                     f"{esc(r['failure'])}</figcaption></figure>")
        if len(shown) >= gallery:
            break
    head = (f"<p>Campaign <strong>{esc(manifest.get('name', folder.name))}</strong>: "
            f"{len(rows)} runs ({manifest.get('runs', '?')} scenes, seed "
            f"{manifest.get('seed', '?')}); {len(failing)} failing.</p>")
    gal = (f"<h3>Failing runs <small>{len(shown)} of {len(failing)} shown; blue Gc+M, red G "
           f"alone</small></h3><div class=\"gallery\">{''.join(shown)}</div>"
           if shown else "<p>No failing run left a trace.</p>")
    summary = {"name": manifest.get("name"), "rows": len(rows), "failing": len(failing),
               "gallery": len(shown)}
    return Section("campaign", "Campaign", head + f'<div class="plots">{"".join(plots)}</div>'
                   + gal, {"campaign": summary})
