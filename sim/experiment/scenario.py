"""Scenes as data: a YAML scenario (``sim/scenarios/*.yaml``) → a
:class:`~sim.physics.scene.Scenario`.

::

    name: two-cubes
    bounds: [0, 3000, -300, 300]          # x min, x max, y min, y max (metres)
    seabed: {flat: 200}                   # or {slope: {depth0: 150, gx: 0.27, gy: 0}}
                                          # or {heightmap: {x0, y0, cell, depths: [[…]]}}
    obstacles:
      - {box: [1000, 1100, -60, 60], top: 60}            # x0 x1 y0 y1, top depth
      - {cylinder: [1500, 0, 20], top: 100}              # cx cy radius
      - {wall: [[0, 0], [0, 100]], thickness: 5, top: 0}
      - {polygon: [[0, 0], [50, 0], [50, 50]], top: 20}
      - {box: [0, 90, 0, 90], top: 60, bottom: 90}         # an overhang (floats)
    start: {x: 0, y: 0, depth: 100, heading: 90}         # heading in degrees from north
    goal: {x: 3000, y: 0, depth: 100}
    path: [[0, 0], [3000, 0]]                            # desired path (waypoints)
    current: [0.2, 0, 0]                                 # optional, m/s east, north, down
    #  or a field: {uniform: [e, n, d], shear: {surface: [e, n], bottom: [e, n], depth},
    #  vortex: {center: [x, y], circulation, core, drift: [e, n]} (or a list of them),
    #  tidal: {amplitude: [e, n], period, phase}} (sim.physics.currents)
    vehicle: {model: remus6dof, safety_radius: 10}       # optional; model: reduced (default)
    duration: 2500                                       # time limit (s) of a run
    seed: 14                  # optional: the runs' noise seed (a command's --seed adds to it)
    sonar: {noise: 1.0, dropout: 0.02, range: 60, beam_width: 6}   # optional
    #  beam_width: every sonar's cone (°), or per sonar: {F: 0, FL: 4}; default F 6°
    #  model: ray (default: the nearest return of the cone's rays) or beam (a beam
    #  pattern with a side lobe, a detection threshold: threshold_db, seabed_db)
    expect:                                              # expected outcomes, per run
      supervised: {outcome: goal, visits: [S2, S4, S6], min_clearance: 10}
      unsupervised: {outcome: time, repeats: {pattern: [s12, s24, s41], at_least: 3}}
    known_failure:                   # a run that fails: why, and the failure it expects
      unsupervised: {reason: "G alone: outcome time, expected the goal", outcome: time,
                     min_clearance: 11.2}

``supervised`` is Gc under M, ``unsupervised`` G alone; the keys an expectation may
hold are :data:`EXPECT_KEYS` (checked by :mod:`sim.experiment.metrics`).  A
``known_failure`` mark states the failure it expects (:data:`KNOWN_FAILURE_KEYS`: the
outcome and/or the measured bounds), so a marked run that does worse still fails.

The parser is one small rule per section (:mod:`des_auv.io.located`): every error
names the file and line — unknown keys, wrong types, negative sizes, a start inside an
obstacle or below the seabed, a goal outside the world, sizes past the limits.
"""

from __future__ import annotations

import math
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any

from des_auv.errors import UsageError
from des_auv.io.located import Checker, LocatedList, LocatedMap, load_located, plain, read_text
from des_auv.limits import (
    MAX_GRID_CELLS,
    MAX_OBSTACLES,
    MAX_SCENE_DURATION,
    MAX_VERTICES,
    MAX_YAML_BYTES,
)

from ..control.loop import VEHICLE_MODELS
from ..physics.currents import CurrentField, Vortex
from ..physics.scene import DEFAULT_DURATION, KnownFailure, Scenario
from ..physics.sonar import SONAR_NAMES
from ..physics.world import (
    Cylinder,
    FlatSeabed,
    HeightmapSeabed,
    Prism,
    SlopedSeabed,
    World,
    box,
    polygon_area,
    wall,
)
from ..supervision.closed_loop import SupervisorParams
from ..supervision.mapping import grid_shape

__all__ = ["Scenario", "KnownFailure", "load_scenario", "parse_scenario", "SCENARIO_DIR",
           "EXPECT_KEYS", "KNOWN_FAILURE_KEYS", "RUNS", "scenario_names", "find_scenario",
           "with_models", "VEHICLE_MODELS", "SONAR_MODELS"]

PLANNER_CELL = SupervisorParams().cell  # the grid the scene must fit (metres per cell)
SCENARIO_DIR = Path(str(resources.files("sim") / "scenarios"))
TOP_KEYS = ("name", "description", "bounds", "seabed", "obstacles", "start", "goal", "path",
            "current", "expect", "sonar", "duration", "vehicle", "known_failure", "family",
            "seed")
RUNS = ("supervised", "unsupervised")
KNOWN_FAILURE_KEYS = {
    "reason": "why the run fails (what it missed)",
    "outcome": "the outcome the failing run ends in: goal, time, surfaced or collision",
    "min_clearance": "metres: the clearance the failing run still keeps (measured)",
    "min_altitude": "metres: the altitude the failing run still keeps (measured)",
}
EXPECT_KEYS = {
    "outcome": "goal, time (no goal, no collision), surfaced (the supervisor's safe end) or "
               "safe (anything but a collision)",
    "visits": "states visited in this order (a subsequence of the state changes)",
    "min_clearance": "metres: the clearance to every obstacle never drops below it "
                     "(default: the vehicle's safety radius)",
    "min_altitude": "metres: the distance to what lies below never drops below it",
    "interventions": "at least this many supervisor interventions (σm12, σm13)",
    "max_interventions": "at most this many supervisor interventions",
    "max_time": "seconds: the goal is reached within it",
    "repeats": "{pattern: [events], at_least: N}: the pattern repeats N times in a row",
    "in_envelope": "the depth stays within the vehicle's envelope (default true)",
}
SONAR_KEYS = ("noise", "dropout", "range", "beam_width", "model", "threshold_db",
              "seabed_db")
SONAR_MODELS = ("ray", "beam")  # the first is the default
VEHICLE_KEYS = ("model", "safety_radius", "min_depth", "max_depth")
CURRENT_KEYS = ("uniform", "shear", "vortex", "tidal")
MAX_CURRENT = 10.0  # m/s: faster is not water
OBSTACLE_SHAPES = ("box", "cylinder", "wall", "polygon")
OBSTACLE_KEYS = (*OBSTACLE_SHAPES, "top", "thickness", "name", "bottom")
MAX_EXTENT = 1e7  # metres: coordinates beyond this are a mistake


# --------------------------------------------------------------------------- sections
def _coords(ck: Checker, parent: Any, key: str | int, what: str, n: int) -> list[float]:
    vals = ck.numbers(parent, key, what, n)
    if any(abs(v) > MAX_EXTENT for v in vals):
        raise ck.fail(parent, f"{what}: coordinates beyond ±{MAX_EXTENT:g} m", key)
    return vals


def _bounds(ck: Checker, doc: LocatedMap) -> tuple[float, float, float, float]:
    bx0, bx1, by0, by1 = _coords(ck, doc, "bounds", "bounds", 4)
    if bx1 <= bx0 or by1 <= by0:
        raise ck.fail(doc, "bounds must be [x min, x max, y min, y max] with min < max",
                      "bounds")
    nx, ny = grid_shape((bx0, bx1, by0, by1), PLANNER_CELL)
    if nx * ny > MAX_GRID_CELLS:
        raise ck.fail(doc, f"bounds span {nx * ny:,} planner cells of {PLANNER_CELL:g} m "
                      f"(limit {MAX_GRID_CELLS:,}): the world is too large", "bounds")
    return bx0, bx1, by0, by1


def _seabed(ck: Checker, doc: LocatedMap) -> Any:
    sb = doc["seabed"]
    if not isinstance(sb, LocatedMap) or len(sb) != 1:
        raise ck.fail(doc, "seabed must be one of {flat: DEPTH}, {slope: {...}}, "
                           "{heightmap: {...}}", "seabed")
    (kind, spec), = sb.items()
    if kind == "flat":
        return FlatSeabed(ck.number(sb, "flat", "a flat seabed's depth", lo=0, lo_open=True,
                                    hi=MAX_EXTENT))
    if kind == "slope":
        m = ck.mapping(sb, "slope", "slope", ("depth0", "gx", "gy"), ("depth0",))
        return SlopedSeabed(ck.number(m, "depth0", "slope depth0"),
                            ck.number(m, "gx", "slope gx") if "gx" in m else 0.0,
                            ck.number(m, "gy", "slope gy") if "gy" in m else 0.0)
    if kind == "heightmap":
        m = ck.mapping(sb, "heightmap", "heightmap", ("x0", "y0", "cell", "depths"),
                       ("x0", "y0", "cell", "depths"))
        rows = ck.sequence(m, "depths", "heightmap depths", max_items=MAX_VERTICES)
        grid = [ck.numbers(rows, i, f"heightmap row {i + 1}") for i in range(len(rows))]
        if len(grid) < 2 or len({len(r) for r in grid}) != 1 or len(grid[0]) < 2 or \
                len(grid[0]) > MAX_VERTICES:
            raise ck.fail(m, "heightmap depths must be a rectangular list of rows (≥ 2×2)",
                          "depths")
        cell = ck.number(m, "cell", "heightmap cell", lo=0, lo_open=True)
        return HeightmapSeabed(ck.number(m, "x0", "heightmap x0"),
                               ck.number(m, "y0", "heightmap y0"), cell,
                               tuple(tuple(r) for r in grid))
    raise ck.fail(doc, f"unknown seabed {kind!r} (flat, slope or heightmap)", "seabed")


def _obstacle(ck: Checker, olist: LocatedList, i: int) -> Prism | Cylinder:
    ob = olist[i]
    if not isinstance(ob, LocatedMap):
        raise ck.fail(olist, "an obstacle must be a mapping like {box: [...], top: DEPTH}", i)
    ck.keys(ob, OBSTACLE_KEYS, (), f"obstacle {i + 1}")
    shapes = [k for k in OBSTACLE_SHAPES if k in ob]
    if len(shapes) != 1:
        raise ck.fail(olist, f"obstacle {i + 1} needs exactly one of box, cylinder, wall, "
                             "polygon", i)
    shape = shapes[0]
    what = f"obstacle {i + 1}"
    top = ck.number(ob, "top", f"{what}: top", hi=MAX_EXTENT) if "top" in ob else 0.0
    name = ck.string(ob, "name", f"{what}: name") if "name" in ob else f"{shape}{i + 1}"
    bottom = ck.number(ob, "bottom", f"{what}: bottom") if "bottom" in ob else math.inf
    line = olist.lines[i]
    if bottom <= top:
        raise ck.fail(line, f"{what}: bottom must be deeper than top")
    if bottom < math.inf and shape != "box":
        raise ck.fail(line, f"{what}: only a box may have a bottom (an overhang)")
    if shape == "box":
        x0, x1, y0, y1 = _coords(ck, ob, "box", "box", 4)
        if x1 <= x0 or y1 <= y0:
            raise ck.fail(line, f"{what}: box [x0, x1, y0, y1] needs x0 < x1 and y0 < y1 "
                                f"(a negative or zero size)")
        return box(x0, x1, y0, y1, top, name, bottom)
    if shape == "cylinder":
        cx, cy, r = _coords(ck, ob, "cylinder", "cylinder", 3)
        if r <= 0:
            raise ck.fail(line, f"{what}: cylinder radius must be positive")
        return Cylinder(cx, cy, r, top, name)
    if shape == "wall":
        pts = ck.sequence(ob, "wall", f"{what}: wall")
        if len(pts) != 2:
            raise ck.fail(line, f"{what}: wall needs two end points")
        (x1_, y1_), (x2_, y2_) = (_coords(ck, pts, j, "wall end", 2) for j in range(2))
        th = ck.number(ob, "thickness", f"{what}: thickness", hi=1e4) if "thickness" in ob \
            else 2.0
        if th <= 0 or (x1_, y1_) == (x2_, y2_):
            raise ck.fail(line, f"{what}: a wall needs a positive thickness and two distinct "
                                "ends")
        return wall(x1_, y1_, x2_, y2_, th, top, name)
    pts = ck.sequence(ob, "polygon", f"{what}: polygon", max_items=MAX_VERTICES)
    if len(pts) < 3:
        raise ck.fail(line, f"{what}: a polygon needs at least 3 vertices")
    verts = tuple((p[0], p[1]) for p in (_coords(ck, pts, j, "vertex", 2)
                                         for j in range(len(pts))))
    if polygon_area(verts) <= 0:
        raise ck.fail(line, f"{what}: the polygon has no area")
    return Prism(verts, top, name)


def _obstacles(ck: Checker, doc: LocatedMap) -> list[Prism | Cylinder]:
    if "obstacles" not in doc or doc["obstacles"] is None:
        return []
    olist = ck.sequence(doc, "obstacles", "obstacles", max_items=MAX_OBSTACLES)
    return [_obstacle(ck, olist, i) for i in range(len(olist))]


def _start(ck: Checker, doc: LocatedMap, world: World) -> tuple[float, float, float, float]:
    st = ck.mapping(doc, "start", "start", ("x", "y", "depth", "heading"), ("x", "y", "depth"))
    sx, sy = (ck.number(st, k, f"start {k}", lo=-MAX_EXTENT, hi=MAX_EXTENT) for k in ("x", "y"))
    sz = ck.number(st, "depth", "start depth", lo=-MAX_EXTENT, hi=MAX_EXTENT)
    heading = math.radians(ck.number(st, "heading", "start heading", lo=-3600, hi=3600)
                           if "heading" in st else 0.0)
    bx0, bx1, by0, by1 = world.bounds
    if not (bx0 <= sx <= bx1 and by0 <= sy <= by1):
        raise ck.fail(doc, "the start is outside the world's bounds", "start")
    if world.collides(sx, sy, sz):
        raise ck.fail(doc, "the start is inside an obstacle or below the seabed", "start")
    return sx, sy, sz, heading


def _goal(ck: Checker, doc: LocatedMap, world: World, start_depth: float
          ) -> tuple[float, float, float]:
    gl = ck.mapping(doc, "goal", "goal", ("x", "y", "depth"), ("x", "y"))
    gx = ck.number(gl, "x", "goal x", lo=-MAX_EXTENT, hi=MAX_EXTENT)
    gy = ck.number(gl, "y", "goal y", lo=-MAX_EXTENT, hi=MAX_EXTENT)
    gz = ck.number(gl, "depth", "goal depth", lo=-MAX_EXTENT, hi=MAX_EXTENT) \
        if "depth" in gl else start_depth
    bx0, bx1, by0, by1 = world.bounds
    if not (bx0 <= gx <= bx1 and by0 <= gy <= by1):
        raise ck.fail(doc, "the goal is outside the world's bounds", "goal")
    return gx, gy, gz


def _path(ck: Checker, doc: LocatedMap, start: tuple[float, ...],
          goal: tuple[float, ...]) -> tuple[tuple[float, float], ...]:
    if "path" not in doc or doc["path"] is None:
        return ((start[0], start[1]), (goal[0], goal[1]))
    wps = ck.sequence(doc, "path", "path", max_items=MAX_VERTICES)
    if not wps:
        raise ck.fail(doc, "path needs at least one waypoint", "path")
    return tuple((p[0], p[1]) for p in (_coords(ck, wps, i, "path waypoint", 2)
                                        for i in range(len(wps))))


def _sonar_value(ck: Checker, m: LocatedMap, k: str, key: str, v: object) -> float:
    if k in ("threshold_db", "seabed_db"):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not -120 <= v <= 0:
            raise ck.fail(m, f"sonar.{key} must be a level in dB from -120 to 0", key)
        return float(v)
    limits = {"dropout": (0.0, 1.0), "noise": (0.0, 100.0), "range": (0.0, 1000.0),
              "beam_width": (0.0, 90.0)}[k]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or \
            v < limits[0] or v > limits[1] or (k == "range" and v == 0):
        raise ck.fail(m, f"sonar.{key} must be a non-negative number"
                         + (" at most 1" if k == "dropout" else f" up to {limits[1]:g}"), key)
    return float(v)


def _sonar(ck: Checker, doc: LocatedMap) -> dict[str, Any]:
    """The sonar section; a per-sonar ``beam_width`` mapping is kept as
    ``beam_width.<sonar>`` keys."""
    if "sonar" not in doc or doc["sonar"] is None:
        return {}
    m = ck.mapping(doc, "sonar", "sonar")
    out: dict[str, Any] = {}
    for k in m:
        if k not in SONAR_KEYS:
            raise ck.fail(m, f"sonar: unknown key {k!r} (known: {', '.join(SONAR_KEYS)})", k)
        if k == "model":
            out[k] = ck.string(m, k, "sonar.model")
            if out[k] not in SONAR_MODELS:
                raise ck.fail(m, f"sonar.model: unknown model {out[k]!r} (known: "
                                 f"{', '.join(SONAR_MODELS)})", k)
            continue
        if k == "beam_width" and isinstance(m[k], dict):
            beams = ck.mapping(m, k, "sonar.beam_width")
            for name in beams:
                if name not in SONAR_NAMES:
                    raise ck.fail(beams, f"sonar.beam_width: unknown sonar {name!r} (known: "
                                         f"{', '.join(SONAR_NAMES)})", name)
                out[f"beam_width.{name}"] = _sonar_value(ck, beams, k, f"beam_width.{name}",
                                                         beams[name])
            continue
        out[k] = _sonar_value(ck, m, k, k, m[k])
    return out


def _vehicle(ck: Checker, doc: LocatedMap) -> dict[str, Any]:
    if "vehicle" not in doc or doc["vehicle"] is None:
        return {}
    m = ck.mapping(doc, "vehicle", "vehicle", VEHICLE_KEYS)
    out: dict[str, Any] = {k: ck.number(m, k, f"vehicle.{k}", lo=0, hi=MAX_EXTENT)
                           for k in m if k != "model"}
    if "model" in m:
        out["model"] = ck.string(m, "model", "vehicle.model")
        if out["model"] not in VEHICLE_MODELS:
            raise ck.fail(m, f"vehicle.model: unknown model {out['model']!r} (known: "
                             f"{', '.join(VEHICLE_MODELS)})", "model")
    if "min_depth" in out and "max_depth" in out and out["min_depth"] >= out["max_depth"]:
        raise ck.fail(m, "vehicle.min_depth must be above (less than) max_depth", "min_depth")
    return out


def _speed(ck: Checker, parent: Any, key: str | int, what: str, n: int) -> tuple[float, ...]:
    vals = ck.numbers(parent, key, what, n)
    if math.hypot(*vals) > MAX_CURRENT:
        raise ck.fail(parent, f"{what}: more than {MAX_CURRENT:g} m/s is not water", key)
    return tuple(vals)


def _vortex(ck: Checker, parent: Any, key: str | int, what: str) -> Vortex:
    v = ck.mapping(parent, key, what, ("center", "circulation", "core", "drift"),
                   ("center", "circulation", "core"))
    cx, cy = _coords(ck, v, "center", f"{what}.center", 2)
    vortex = Vortex((cx, cy), ck.number(v, "circulation", f"{what}.circulation",
                                        lo=-1e6, hi=1e6),
                    ck.number(v, "core", f"{what}.core", lo=0, lo_open=True, hi=MAX_EXTENT),
                    _speed(ck, v, "drift", f"{what}.drift", 2) if "drift" in v  # type: ignore[arg-type]
                    else (0.0, 0.0))
    if vortex.peak() > MAX_CURRENT:
        raise ck.fail(parent, f"{what}: its peak speed {vortex.peak():.3g} m/s is more "
                              f"than {MAX_CURRENT:g} m/s (circulation / core too large)", key)
    return vortex


def _current(ck: Checker, doc: LocatedMap) -> CurrentField:
    """``current: [e, n, d]`` (uniform) or a field of the four parts
    (:mod:`sim.physics.currents`)."""
    if "current" not in doc or doc["current"] is None:
        return CurrentField()
    if not isinstance(doc["current"], LocatedMap):
        return CurrentField(uniform=_speed(ck, doc, "current", "current", 3))  # type: ignore[arg-type]
    m = ck.mapping(doc, "current", "current", CURRENT_KEYS)
    parts: dict[str, Any] = {}
    if "uniform" in m:
        parts["uniform"] = _speed(ck, m, "uniform", "current.uniform", 3)
    if "shear" in m:
        sh = ck.mapping(m, "shear", "current.shear", ("surface", "bottom", "depth"),
                        ("surface", "depth"))
        parts["shear_surface"] = _speed(ck, sh, "surface", "current.shear.surface", 2)
        parts["shear_bottom"] = _speed(ck, sh, "bottom", "current.shear.bottom", 2) \
            if "bottom" in sh else (0.0, 0.0)
        parts["shear_depth"] = ck.number(sh, "depth", "current.shear.depth", lo=0,
                                         lo_open=True, hi=MAX_EXTENT)
    if "vortex" in m:
        if isinstance(m["vortex"], LocatedList):
            vl = ck.sequence(m, "vortex", "current.vortex", max_items=MAX_OBSTACLES)
            parts["vortices"] = tuple(_vortex(ck, vl, i, f"current.vortex {i + 1}")
                                      for i in range(len(vl)))
        else:
            parts["vortices"] = (_vortex(ck, m, "vortex", "current.vortex"),)
    if "tidal" in m:
        td = ck.mapping(m, "tidal", "current.tidal", ("amplitude", "period", "phase"),
                        ("amplitude", "period"))
        parts["tidal_amplitude"] = _speed(ck, td, "amplitude", "current.tidal.amplitude", 2)
        parts["tidal_period"] = ck.number(td, "period", "current.tidal.period", lo=0,
                                          lo_open=True, hi=1e9)
        parts["tidal_phase"] = math.radians(ck.number(td, "phase", "current.tidal.phase",
                                                      lo=-3600, hi=3600)) \
            if "phase" in td else 0.0
    field_ = CurrentField(**parts)
    if field_.bound() > MAX_CURRENT:
        raise ck.fail(doc, f"current: up to {field_.bound():.3g} m/s where the parts add "
                           f"up; more than {MAX_CURRENT:g} m/s is not water", "current")
    return field_


def _expectation(ck: Checker, expect: LocatedMap, run: str) -> dict[str, Any]:
    exp = ck.mapping(expect, run, f"expect.{run}")
    for k, v in exp.items():
        if k not in EXPECT_KEYS:
            raise ck.fail(exp, f"expect.{run}: unknown key {k!r} (known: "
                               f"{', '.join(EXPECT_KEYS)})", k)
        if k == "outcome" and v not in ("goal", "time", "surfaced", "safe"):
            raise ck.fail(exp, f"expect.{run}.outcome must be goal, time, surfaced or safe, "
                               f"not {v!r}", k)
        if k == "visits":
            ck.names(exp, k, f"expect.{run}.visits")
        if k in ("min_clearance", "min_altitude", "interventions", "max_time",
                 "max_interventions") and (
                isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0
                or not math.isfinite(v)):
            raise ck.fail(exp, f"expect.{run}.{k} must be a non-negative number", k)
        if k == "in_envelope" and not isinstance(v, bool):
            raise ck.fail(exp, f"expect.{run}.in_envelope must be true or false", k)
        if k == "repeats":
            r = ck.mapping(exp, k, f"expect.{run}.repeats",
                           ("pattern", "at_least", "interleaved"), ("pattern", "at_least"))
            if not ck.names(r, "pattern", "pattern"):
                raise ck.fail(r, f"expect.{run}.repeats: the pattern is empty", "pattern")
            if "interleaved" in r:
                ck.names(r, "interleaved", f"expect.{run}.repeats.interleaved")
            ck.integer(r, "at_least", "at_least", lo=0, hi=1_000_000)
    out: dict[str, Any] = plain(exp)
    return out


def _expect(ck: Checker, doc: LocatedMap) -> dict[str, dict[str, Any]]:
    if "expect" not in doc or doc["expect"] is None:
        return {}
    expect = doc["expect"]
    if not isinstance(expect, LocatedMap):
        raise ck.fail(doc, "expect must be {supervised: {...}, unsupervised: {...}}", "expect")
    for run in expect:
        if run not in RUNS:
            raise ck.fail(expect, f"expect: unknown run {run!r} (supervised or unsupervised)",
                          run)
    return {run: _expectation(ck, expect, run) for run in expect}


def _known_failures(ck: Checker, doc: LocatedMap,
                    expect: dict[str, dict[str, Any]]) -> dict[str, KnownFailure]:
    if "known_failure" not in doc or doc["known_failure"] is None:
        return {}
    m = ck.mapping(doc, "known_failure", "known_failure", RUNS)
    out: dict[str, KnownFailure] = {}
    for run in m:
        what = f"known_failure.{run}"
        if not isinstance(m[run], LocatedMap):
            raise ck.fail(m, f"{what}: say the failure the mark expects, so that a run "
                             f"that does worse fails: {{reason: \"…\", outcome: time}} "
                             f"and/or a measured bound (min_clearance: 5.7)", run)
        k = ck.mapping(m, run, what, tuple(KNOWN_FAILURE_KEYS), ("reason",))
        if run not in expect:
            raise ck.fail(m, f"{what}: the scene expects nothing of this run", run)
        outcome = None
        if "outcome" in k:
            outcome = ck.string(k, "outcome", f"{what}.outcome")
            if outcome not in ("goal", "time", "surfaced", "collision"):
                raise ck.fail(k, f"{what}.outcome must be goal, time, surfaced or "
                                 f"collision, not {outcome!r}", "outcome")
        bounds = {b: ck.number(k, b, f"{what}.{b}", lo=0) if b in k else None
                  for b in ("min_clearance", "min_altitude")}
        if outcome is None and all(v is None for v in bounds.values()):
            raise ck.fail(m, f"{what}: say the failure the mark expects (outcome, "
                             f"min_clearance or min_altitude), so that a run that does "
                             f"worse fails", run)
        out[run] = KnownFailure(ck.string(k, "reason", f"{what}.reason"), outcome,
                                bounds["min_clearance"], bounds["min_altitude"])
    return out


def parse_scenario(text: str, path: str = "<scenario>") -> Scenario:
    """A scene from YAML text; every error names ``path`` and the line."""
    doc = load_located(text, path, "the scenario", TOP_KEYS,
                       ("bounds", "seabed", "start", "goal"))
    ck = Checker(path)
    bounds = _bounds(ck, doc)
    world = World(_seabed(ck, doc), tuple(_obstacles(ck, doc)), bounds)
    start = _start(ck, doc, world)
    goal = _goal(ck, doc, world, start[2])
    current = _current(ck, doc)
    duration = ck.number(doc, "duration", "duration", lo=0, lo_open=True,
                         hi=MAX_SCENE_DURATION) if "duration" in doc else DEFAULT_DURATION
    expect = _expect(ck, doc)
    known = _known_failures(ck, doc, expect)
    meta: dict[str, Any] = {}
    if "family" in doc:
        meta = plain(ck.mapping(doc, "family", "family"))
    sc = Scenario(ck.string(doc, "name", "name") if "name" in doc else Path(path).stem,
                  world, start, goal, _path(ck, doc, start, goal),
                  current, expect, _sonar(ck, doc),
                  ck.string(doc, "description", "description") if "description" in doc
                  else "", duration, _vehicle(ck, doc), meta, known,
                  ck.integer(doc, "seed", "seed", lo=0, hi=2**32 - 1) if "seed" in doc
                  else 0)
    return sc


def with_models(sc: Scenario, vehicle_model: str | None = None,
                sonar_model: str | None = None) -> Scenario:
    """The scene with its vehicle and/or sonar model replaced (``--vehicle-model``)."""
    if vehicle_model is not None and vehicle_model not in VEHICLE_MODELS:
        raise UsageError(f"unknown vehicle model {vehicle_model!r} (known: "
                         f"{', '.join(VEHICLE_MODELS)})")
    if sonar_model is not None and sonar_model not in SONAR_MODELS:
        raise UsageError(f"unknown sonar model {sonar_model!r} (known: "
                         f"{', '.join(SONAR_MODELS)})")
    if vehicle_model:
        sc = replace(sc, vehicle={**sc.vehicle, "model": vehicle_model})
    if sonar_model:
        sc = replace(sc, sonar={**sc.sonar, "model": sonar_model})
    return sc


def load_scenario(path: str | Path) -> Scenario:
    return parse_scenario(read_text(path, MAX_YAML_BYTES), str(path))


def scenario_names() -> list[str]:
    """The scenarios of the library (``sim/scenarios/*.yaml``, packaged), by name."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def find_scenario(name_or_path: str | Path) -> Path:
    """A path as given, or a name in the library."""
    p = Path(name_or_path)
    if p.is_file():
        return p
    lib = SCENARIO_DIR / f"{name_or_path}.yaml"
    if lib.exists():
        return lib
    if p.exists():
        raise UsageError(f"{p}: is a folder, not a scene file")
    raise UsageError(f"no scenario {str(name_or_path)!r} (neither a file nor one of "
                     f"{len(scenario_names())} in the library; see 'des-auv scenarios list')")

