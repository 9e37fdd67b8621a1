"""Scenes as data: a YAML scenario (``sim/scenarios/*.yaml``) → a :class:`Scenario`.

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
    duration: 2500                                       # time limit (s) of a run
    sonar: {noise: 1.0, dropout: 0.02, range: 60, beam_width: 6}   # optional
    expect:                                              # expected outcomes
      supervised: {outcome: goal, visits: [S2, S4, S6], min_clearance: 10}
      unsupervised: {outcome: time, repeats: {pattern: [s12, s24, s41], at_least: 3}}

``supervised`` is Gc under M, ``unsupervised`` G alone; the keys an expectation may
hold are :data:`EXPECT_KEYS` (checked by :mod:`sim.metrics`).

Errors name the file and line (unknown keys, negative sizes, a start inside an obstacle
or below the seabed, a goal outside the world).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from des_auv.errors import SpecError
from des_auv.io.spec import _line_of, _Map, load_located

from .world import (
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

__all__ = ["Scenario", "load_scenario", "parse_scenario", "SCENARIO_DIR", "EXPECT_KEYS",
           "scenario_names", "find_scenario"]

SCENARIO_DIR = Path(__file__).resolve().parent / "scenarios"
TOP_KEYS = ("name", "description", "bounds", "seabed", "obstacles", "start", "goal", "path",
            "current", "expect", "sonar", "duration")
EXPECT_KEYS = {
    "outcome": "goal, time (no goal, no collision) or safe (goal or time)",
    "visits": "states visited in this order (a subsequence of the state changes)",
    "min_clearance": "metres: the horizontal clearance never drops below it",
    "min_altitude": "metres: the distance to what lies below never drops below it",
    "interventions": "at least this many supervisor interventions (σm12, σm13)",
    "max_time": "seconds: the goal is reached within it",
    "repeats": "{pattern: [events], at_least: N}: the pattern repeats N times in a row",
}
SONAR_KEYS = ("noise", "dropout", "range", "beam_width")
DEFAULT_DURATION = 2500.0


@dataclass(frozen=True)
class Scenario:
    name: str
    world: World
    start: tuple[float, float, float, float]  # x, y, depth, heading (rad)
    goal: tuple[float, float, float]
    path: tuple[tuple[float, float], ...]
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)
    expect: dict[str, Any] = field(default_factory=dict)
    sonar: dict[str, Any] = field(default_factory=dict)
    description: str = ""
    duration: float = DEFAULT_DURATION


def parse_scenario(text: str, path: str = "<scenario>") -> Scenario:
    def fail(line: int | None, msg: str) -> SpecError:
        return SpecError(path, line, msg)

    doc = load_located(text, path, "the scenario", TOP_KEYS,
                       ("bounds", "seabed", "start", "goal"))

    def nums(v: Any, n: int | None, what: str, line: int | None) -> list[float]:
        if not isinstance(v, list) or (n is not None and len(v) != n) or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            raise fail(line, f"{what} must be a list of {n if n else ''} numbers".replace(
                "of  ", "of "))
        return [float(x) for x in v]

    def number(m: Any, key: str, what: str) -> float:
        v = m.get(key) if isinstance(m, dict) else None
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            raise fail(_line_of(m, key), f"{what} must be a number")
        return float(v)

    bx0, bx1, by0, by1 = nums(doc["bounds"], 4, "bounds", doc.lines["bounds"])
    if bx1 <= bx0 or by1 <= by0:
        raise fail(doc.lines["bounds"], "bounds must be [x min, x max, y min, y max] with "
                                        "min < max")
    sb = doc["seabed"]
    sline = doc.lines["seabed"]
    if not isinstance(sb, _Map) or len(sb) != 1:
        raise fail(sline, "seabed must be one of {flat: DEPTH}, {slope: {...}}, "
                          "{heightmap: {...}}")
    (kind, spec), = sb.items()
    if kind == "flat":
        if not isinstance(spec, (int, float)) or spec <= 0:
            raise fail(sline, "a flat seabed needs a positive depth")
        seabed: Any = FlatSeabed(float(spec))
    elif kind == "slope":
        seabed = SlopedSeabed(number(spec, "depth0", "slope depth0"),
                              float(spec.get("gx", 0.0)), float(spec.get("gy", 0.0)))
    elif kind == "heightmap":
        rows = spec.get("depths") if isinstance(spec, dict) else None
        if not isinstance(rows, list) or len(rows) < 2 or len({len(r) for r in rows}) != 1:
            raise fail(sline, "heightmap depths must be a rectangular list of rows (≥ 2×2)")
        cell = number(spec, "cell", "heightmap cell")
        if cell <= 0:
            raise fail(_line_of(spec, "cell"), "heightmap cell must be positive")
        seabed = HeightmapSeabed(number(spec, "x0", "heightmap x0"),
                                 number(spec, "y0", "heightmap y0"), cell,
                                 tuple(tuple(float(x) for x in r) for r in rows))
    else:
        raise fail(sline, f"unknown seabed {kind!r} (flat, slope or heightmap)")

    obstacles: list[Prism | Cylinder] = []
    olist = doc.get("obstacles") or []
    if not isinstance(olist, list):
        raise fail(doc.lines.get("obstacles"), "obstacles must be a list")
    for i, ob in enumerate(olist):
        line = _line_of(olist, i)
        if not isinstance(ob, _Map):
            raise fail(line, "an obstacle must be a mapping like {box: [...], top: DEPTH}")
        shapes = [k for k in ("box", "cylinder", "wall", "polygon") if k in ob]
        extra = [k for k in ob if k not in ("box", "cylinder", "wall", "polygon", "top",
                                            "thickness", "name", "bottom")]
        if extra:
            raise fail(line, f"unknown key {extra[0]!r} in obstacle {i + 1}")
        if len(shapes) != 1:
            raise fail(line, f"obstacle {i + 1} needs exactly one of box, cylinder, wall, "
                             "polygon")
        top = number(ob, "top", f"obstacle {i + 1}: top") if "top" in ob else 0.0
        name = str(ob.get("name", f"{shapes[0]}{i + 1}"))
        bottom = number(ob, "bottom", f"obstacle {i + 1}: bottom") if "bottom" in ob \
            else math.inf
        if bottom <= top:
            raise fail(line, f"obstacle {i + 1}: bottom must be deeper than top")
        if bottom < math.inf and shapes[0] != "box":
            raise fail(line, f"obstacle {i + 1}: only a box may have a bottom (an overhang)")
        if shapes[0] == "box":
            x0, x1, y0, y1 = nums(ob["box"], 4, "box", line)
            if x1 <= x0 or y1 <= y0:
                raise fail(line, f"obstacle {i + 1}: box [x0, x1, y0, y1] needs x0 < x1 and "
                                 f"y0 < y1 (a negative or zero size)")
            obstacles.append(box(x0, x1, y0, y1, top, name, bottom))
        elif shapes[0] == "cylinder":
            cx, cy, r = nums(ob["cylinder"], 3, "cylinder", line)
            if r <= 0:
                raise fail(line, f"obstacle {i + 1}: cylinder radius must be positive")
            obstacles.append(Cylinder(cx, cy, r, top, name))
        elif shapes[0] == "wall":
            pts = ob["wall"]
            if not isinstance(pts, list) or len(pts) != 2:
                raise fail(line, f"obstacle {i + 1}: wall needs two end points")
            (x1_, y1_), (x2_, y2_) = (nums(p, 2, "wall end", line) for p in pts)
            th = number(ob, "thickness", f"obstacle {i + 1}: thickness") \
                if "thickness" in ob else 2.0
            if th <= 0 or (x1_, y1_) == (x2_, y2_):
                raise fail(line, f"obstacle {i + 1}: a wall needs a positive thickness and "
                                 "two distinct ends")
            obstacles.append(wall(x1_, y1_, x2_, y2_, th, top, name))
        else:
            pts = ob["polygon"]
            if not isinstance(pts, list) or len(pts) < 3:
                raise fail(line, f"obstacle {i + 1}: a polygon needs at least 3 vertices")
            verts = tuple(tuple(nums(p, 2, "vertex", line)) for p in pts)
            if polygon_area(verts) <= 0:  # type: ignore[arg-type]
                raise fail(line, f"obstacle {i + 1}: the polygon has no area")
            obstacles.append(Prism(verts, top, name))  # type: ignore[arg-type]
    world = World(seabed, tuple(obstacles), (bx0, bx1, by0, by1))

    st = doc["start"]
    if not isinstance(st, _Map):
        raise fail(doc.lines["start"], "start must be {x, y, depth, heading}")
    sx, sy, sz = (number(st, k, f"start {k}") for k in ("x", "y", "depth"))
    heading = math.radians(float(st.get("heading", 0.0)))
    if not (bx0 <= sx <= bx1 and by0 <= sy <= by1):
        raise fail(doc.lines["start"], "the start is outside the world's bounds")
    if world.collides(sx, sy, sz):
        raise fail(doc.lines["start"], "the start is inside an obstacle or below the seabed")
    gl = doc["goal"]
    if not isinstance(gl, _Map):
        raise fail(doc.lines["goal"], "goal must be {x, y, depth}")
    gx, gy = number(gl, "x", "goal x"), number(gl, "y", "goal y")
    gz = float(gl.get("depth", sz))
    if not (bx0 <= gx <= bx1 and by0 <= gy <= by1):
        raise fail(doc.lines["goal"], "the goal is outside the world's bounds")
    wps = doc.get("path") or [[sx, sy], [gx, gy]]
    waypoints = tuple(tuple(nums(p, 2, "path waypoint", doc.lines.get("path"))) for p in wps)
    current = tuple(nums(doc["current"], 3, "current", doc.lines["current"])) \
        if "current" in doc else (0.0, 0.0, 0.0)
    expect = doc.get("expect") or {}
    eline = doc.lines.get("expect")
    if not isinstance(expect, dict):
        raise fail(eline, "expect must be {supervised: {...}, unsupervised: {...}}")
    for run_kind, exp in expect.items():
        line = _line_of(expect, run_kind) or eline
        if run_kind not in ("supervised", "unsupervised"):
            raise fail(line, f"expect: unknown run {run_kind!r} (supervised or unsupervised)")
        if not isinstance(exp, dict):
            raise fail(line, f"expect.{run_kind} must be a mapping")
        for k, v in exp.items():
            kl = _line_of(exp, k) or line
            if k not in EXPECT_KEYS:
                raise fail(kl, f"expect.{run_kind}: unknown key {k!r} (known: "
                               f"{', '.join(EXPECT_KEYS)})")
            if k == "outcome" and v not in ("goal", "time", "safe"):
                raise fail(kl, f"expect.{run_kind}.outcome must be goal, time or safe, "
                               f"not {v!r}")
            if k == "visits" and not (isinstance(v, list) and all(isinstance(x, str)
                                                                   for x in v)):
                raise fail(kl, f"expect.{run_kind}.visits must be a list of state ids")
            if k in ("min_clearance", "min_altitude", "interventions", "max_time") and (
                    not isinstance(v, (int, float)) or isinstance(v, bool) or v < 0):
                raise fail(kl, f"expect.{run_kind}.{k} must be a non-negative number")
            if k == "repeats" and not (isinstance(v, dict) and isinstance(v.get("pattern"),
                                                                          list)
                                       and isinstance(v.get("at_least"), int)):
                raise fail(kl, f"expect.{run_kind}.repeats must be "
                               "{pattern: [events], at_least: N}")
    sonar = doc.get("sonar") or {}
    if not isinstance(sonar, dict):
        raise fail(doc.lines.get("sonar"), "sonar must be a mapping")
    for k, v in sonar.items():
        kl = _line_of(sonar, k) or doc.lines.get("sonar")
        if k not in SONAR_KEYS:
            raise fail(kl, f"sonar: unknown key {k!r} (known: {', '.join(SONAR_KEYS)})")
        if not isinstance(v, (int, float)) or isinstance(v, bool) or v < 0 or (
                k == "dropout" and v > 1) or (k == "range" and v == 0):
            raise fail(kl, f"sonar.{k} must be a non-negative number"
                           + (" at most 1" if k == "dropout" else ""))
    duration = doc.get("duration", DEFAULT_DURATION)
    if not isinstance(duration, (int, float)) or isinstance(duration, bool) or duration <= 0:
        raise fail(doc.lines.get("duration"), "duration must be a positive number of seconds")
    return Scenario(str(doc.get("name", Path(path).stem)), world, (sx, sy, sz, heading),
                    (gx, gy, gz), waypoints, current,  # type: ignore[arg-type]
                    {k: dict(v) for k, v in expect.items()}, dict(sonar),
                    str(doc.get("description", "")), float(duration))


def load_scenario(path: str | Path) -> Scenario:
    from des_auv.io.spec import _read_text

    return parse_scenario(_read_text(path), str(path))


def scenario_names() -> list[str]:
    """The scenarios of the library (sim/scenarios/*.yaml), by name."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def find_scenario(name_or_path: str | Path) -> Path:
    """A path as given, or a name in the library."""
    p = Path(name_or_path)
    if p.exists():
        return p
    lib = SCENARIO_DIR / f"{name_or_path}.yaml"
    if lib.exists():
        return lib
    from des_auv.errors import UsageError

    raise UsageError(f"no scenario {str(name_or_path)!r} (neither a file nor one of "
                     f"{len(scenario_names())} in sim/scenarios/; see 'des-auv scenarios list')")
