"""The five obstacle-avoidance behaviours of Xu & Feng (2009), §II, and the combined
behaviours of states S6, S7, S8 (§III, Table I).

Each behaviour maps what the vehicle perceives (sonar ranges and danger levels, pose,
the mission) to a :class:`~sim.vehicle.Command` — desired heading, depth and speed —
for the autopilot.  Behaviours with memory (the TCLC integral, the derivative of a
holding error, the side being followed) keep it in a :class:`Memory` that the run loop
owns, so a run is reproducible.

* go-to-destination: PCLC, ψd = Ab (the bearing to the goal, or to the end of the leg of
  the desired path being followed); TCLC, ψd = Ab − Θ with Θ = Kp·Di + Ki∫Di dt +
  Kd·dDi/dt on the signed cross-track distance Di to that leg (the path S→T, or a
  planned path of several legs).
* emergency reverse (S9) and real-time path planning (S0), Gc's added states: astern
  at the reverse speed, and slow ahead while the new path is computed.
* emergency-yaw: H1(eFL, eFR) → dH1, H2(dH1, eCF) → dH2, a yaw relative to the current
  heading (positive = clockwise, starboard).
* emergency-ascend: V1(eFD, eCF) → dD1, V2(dD1, eCD) → dD2, a rise (never a descent).
* holding-distance: keep the side obstacle at the safety distance (fuzzy PD, output
  towards the obstacle's side); it keeps turning towards a contour it has lost.
* holding-altitude: keep the safety altitude over the bottom (rise only; otherwise the
  mission depth, never closer to the bottom than the safety altitude).

Scalings from the fuzzy universes to degrees and metres are in ``specs/fuzzy/`` and
docs/simulator.md.  The rise outputs subtract their floor (the centroid of ZE alone,
1/3 of a unit) so that "no danger" means "no rise".
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..physics.vehicle import Command, wrap_angle
from .fuzzy import Controller, load_controllers

__all__ = ["Perception", "Mission", "Memory", "BEHAVIOURS", "STATE_BEHAVIOURS", "behaviour",
           "Tuning", "course"]

FL, F, FR, FD, D = range(5)


@dataclass(frozen=True)
class Tuning:
    """Gains and scalings of the behaviours (documented in docs/simulator.md)."""

    yaw_deg_per_unit: float = 10.0  # dH2 in [-6, 6] -> up to 60° off the current heading
    rise_m_per_unit: float = 6.0  # dD2 in [0, 5] -> up to 28 m above the current depth
    hold_yaw_deg_per_unit: float = 8.0  # holding-distance output -> degrees
    safety_distance: float = 30.0  # m, side distance holding-distance keeps
    safety_altitude: float = 20.0  # m above the bottom holding-altitude keeps
    tclc_kp: float = 0.01  # rad per metre of cross-track distance
    tclc_ki: float = 0.0002  # rad per metre-second
    tclc_kd: float = 0.05  # rad per (m/s)
    tclc_max_deg: float = 35.0
    side_angle_deg: float = 30.0  # the side sonars' angle off the bow
    lost_contour_units: float = 1.5  # holding-distance's error when the contour is lost
    waypoint_radius: float = 25.0  # m: a leg's end counts as reached within this
    reverse_speed: float = -0.5  # m/s, emergency reverse (S9)
    planning_speed: float = 1.0  # m/s while a new path is computed (S0)


@dataclass(frozen=True)
class Perception:
    ranges: np.ndarray  # FL F FR FD D, metres
    dangers: np.ndarray  # the same, on [0, 6]
    max_ranges: np.ndarray
    x: float
    y: float
    depth: float
    heading: float
    pitch: float
    speed: float
    dt: float  # the control step


@dataclass(frozen=True)
class Mission:
    start: tuple[float, float]
    goal: tuple[float, float, float]  # x, y, depth
    speed: float = 2.0
    mode: str = "TCLC"  # or "PCLC"
    waypoints: tuple[tuple[float, float], ...] = ()  # the desired path; () = start → goal

    def path(self) -> tuple[tuple[float, float], ...]:
        pts = self.waypoints or (self.start, (self.goal[0], self.goal[1]))
        if pts[-1] != (self.goal[0], self.goal[1]):
            pts = (*pts, (self.goal[0], self.goal[1]))
        return pts


@dataclass
class Memory:
    integral: float = 0.0
    last_di: float | None = None
    last_ed: float | None = None
    last_ea: float | None = None
    side: int = 0  # -1 obstacle on the port side, +1 starboard, 0 not chosen yet
    segment: int = 0  # the leg of the desired path being followed
    notes: dict[str, float] = field(default_factory=dict)


_CTRL: dict[str, Controller] = {}


def controllers() -> dict[str, Controller]:
    if not _CTRL:
        _CTRL.update(load_controllers())
    return _CTRL


def _rise_floor(c: Controller) -> float:
    """What a rise output says when only its lowest set (ZE) is concluded."""
    return c.set_centroid(0)


# --------------------------------------------------------------------------- heading parts
def _leg(p: Perception, m: Mission, mem: Memory, t: Tuning
         ) -> tuple[tuple[float, float], tuple[float, float]]:
    """The leg of the desired path being followed, moving on when its end is reached
    (within the waypoint radius, or passed along the leg)."""
    pts = m.path()
    while mem.segment < len(pts) - 2:
        (ax, ay), (bx, by) = pts[mem.segment], pts[mem.segment + 1]
        ux, uy = bx - ax, by - ay
        n = math.hypot(ux, uy) or 1.0
        along = ((p.x - ax) * ux + (p.y - ay) * uy) / n
        if math.hypot(p.x - bx, p.y - by) < t.waypoint_radius or along >= n:
            mem.segment += 1
            mem.integral = 0.0
            mem.last_di = None
        else:
            break
    return pts[mem.segment], pts[mem.segment + 1]


def cross_track(p: Perception, a: tuple[float, float], b: tuple[float, float]) -> float:
    """Signed distance to the leg a→b: positive to the right (starboard) of it."""
    ux, uy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(ux, uy) or 1.0
    return ((p.x - a[0]) * uy - (p.y - a[1]) * ux) / n


def course(p: Perception, m: Mission) -> float:
    """The bearing to the nearest point 100 m further along the desired path: where
    go-to-destination would steer (without changing any behaviour's memory)."""
    pts = m.path()
    best, best_d = pts[-1], math.inf
    for (ax, ay), (bx, by) in zip(pts[:-1], pts[1:], strict=True):
        ux, uy = bx - ax, by - ay
        n = math.hypot(ux, uy) or 1.0
        s = min(max(((p.x - ax) * ux + (p.y - ay) * uy) / n, 0.0), n)
        d = math.hypot(p.x - (ax + ux * s / n), p.y - (ay + uy * s / n))
        if d < best_d:
            s2 = min(s + 100.0, n)
            best, best_d = (ax + ux * s2 / n, ay + uy * s2 / n), d
    return math.atan2(best[0] - p.x, best[1] - p.y)


def go_heading(p: Perception, m: Mission, mem: Memory, t: Tuning) -> float:
    a, b = _leg(p, m, mem, t)
    ab = math.atan2(b[0] - p.x, b[1] - p.y)  # the bearing to the leg's end
    if m.mode == "PCLC":
        return ab
    di = cross_track(p, a, b)
    mem.integral = float(np.clip(mem.integral + di * p.dt, -2000, 2000))
    ddi = 0.0 if mem.last_di is None else (di - mem.last_di) / p.dt
    mem.last_di = di
    theta = t.tclc_kp * di + t.tclc_ki * mem.integral + t.tclc_kd * ddi
    lim = math.radians(t.tclc_max_deg)
    # Di > 0: right of the path: steer left, towards it.
    return wrap_angle(ab - float(np.clip(theta, -lim, lim)))


def yaw_heading(p: Perception, mem: Memory, t: Tuning) -> float:
    c = controllers()
    e = p.dangers
    dh1 = c["H1"](e[FL], e[FR])
    dh2 = c["H2"](dh1, e[F])
    if dh2 != 0:
        mem.side = -1 if dh2 > 0 else 1  # turning to starboard: the obstacle is to port
    return wrap_angle(p.heading + math.radians(t.yaw_deg_per_unit * dh2))


def side_distance(p: Perception, side: int, t: Tuning) -> float:
    r = p.ranges[FL] if side < 0 else p.ranges[FR]
    return float(r) * math.sin(math.radians(t.side_angle_deg))


def holding_heading(p: Perception, mem: Memory, t: Tuning) -> float:
    if mem.side == 0:  # choose the side that sees more
        mem.side = -1 if p.ranges[FL] <= p.ranges[FR] else 1
    c = controllers()["holding_distance"]
    sc = c.notes or {"eD": 5.0, "ecD": 0.5}
    ed = (side_distance(p, mem.side, t) - t.safety_distance) / sc["eD"]
    r_side = p.ranges[FL] if mem.side < 0 else p.ranges[FR]
    if r_side >= p.max_ranges[FL if mem.side < 0 else FR]:
        # Contour lost: the side sonar looks ahead, so the corner is still some way off.
        # Hold the heading until the vehicle has covered that look-ahead, then turn back
        # towards the contour gently — not at full rudder, which would cut the corner.
        if "lost_x" not in mem.notes:
            ahead = (mem.notes.get("last_side", t.safety_distance)
                     / math.tan(math.radians(t.side_angle_deg)))
            mem.notes.update(lost_x=p.x, lost_y=p.y, lost_ahead=ahead)
        gone = math.hypot(p.x - mem.notes["lost_x"], p.y - mem.notes["lost_y"])
        ed = 0.0 if gone < mem.notes["lost_ahead"] else min(ed, t.lost_contour_units)
        ecd = 0.0
        mem.last_ed = ed
        toward = controllers()["holding_distance"](ed, ecd)
        return wrap_angle(p.heading + mem.side * math.radians(t.hold_yaw_deg_per_unit *
                                                               toward))
    mem.notes.pop("lost_x", None)
    mem.notes["last_side"] = side_distance(p, mem.side, t)
    ecd = 0.0 if mem.last_ed is None else (ed - mem.last_ed) * sc["eD"] / p.dt / sc["ecD"]
    mem.last_ed = ed
    toward = c(ed, ecd)  # positive: turn towards the obstacle's side
    return wrap_angle(p.heading + mem.side * math.radians(t.hold_yaw_deg_per_unit * toward))


# --------------------------------------------------------------------------- depth parts
def ascend_depth(p: Perception, m: Mission, t: Tuning) -> float:
    c = controllers()
    e = p.dangers
    d1 = c["V1"](e[FD], e[F])
    d2 = c["V2"](d1, e[D])
    rise = max(0.0, d2 - _rise_floor(c["V2"])) * t.rise_m_per_unit
    return p.depth - rise if rise > 0 else min(m.goal[2], p.depth)


def altitude_depth(p: Perception, m: Mission, mem: Memory, t: Tuning) -> float:
    c = controllers()["holding_altitude"]
    sc = c.notes or {"eA": 2.0, "ecA": 0.25}
    alt = float(p.ranges[D]) if p.ranges[D] < p.max_ranges[D] else float(p.max_ranges[D])
    ea = (alt - t.safety_altitude) / sc["eA"]
    eca = 0.0 if mem.last_ea is None else (ea - mem.last_ea) * sc["eA"] / p.dt / sc["ecA"]
    mem.last_ea = ea
    rise = max(0.0, c(ea, eca) - _rise_floor(c)) * float(sc.get("output", 1.0)) * 4.0
    floor_depth = p.depth + (alt - t.safety_altitude)  # never nearer the bottom than that
    if rise > 0:
        return p.depth - rise
    return min(m.goal[2], floor_depth)


# --------------------------------------------------------------------------- behaviours
Behaviour = Callable[[Perception, Mission, Memory, Tuning], Command]


def go_to_destination(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    return Command(go_heading(p, m, mem, t), m.goal[2], m.speed)


def emergency_yaw(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    return Command(yaw_heading(p, mem, t), p.depth, m.speed)


def emergency_ascend(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    return Command(p.heading, ascend_depth(p, m, t), m.speed)


def holding_distance(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    return Command(holding_heading(p, mem, t), p.depth, m.speed)


def holding_altitude(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    return Command(go_heading(p, m, mem, t), altitude_depth(p, m, mem, t), m.speed)


def distance_and_ascend(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    return Command(holding_heading(p, mem, t), ascend_depth(p, m, t), m.speed)


def altitude_and_ascend(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    depth = min(ascend_depth(p, m, t), altitude_depth(p, m, mem, t))  # the larger rise
    return Command(go_heading(p, m, mem, t), depth, m.speed)


def distance_and_altitude(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    return Command(holding_heading(p, mem, t), altitude_depth(p, m, mem, t), m.speed)


def emergency_reverse(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    """S9: back off astern, slowly, holding heading and depth."""
    return Command(p.heading, p.depth, t.reverse_speed)


def path_planning(p: Perception, m: Mission, mem: Memory, t: Tuning) -> Command:
    """S0: slow ahead on the current heading while the new path is computed."""
    return Command(p.heading, p.depth, t.planning_speed)


BEHAVIOURS: dict[str, Behaviour] = {
    "go-to-destination": go_to_destination,
    "emergency-yaw": emergency_yaw,
    "emergency-ascend": emergency_ascend,
    "holding-distance": holding_distance,
    "holding-altitude": holding_altitude,
    "holding-distance + emergency-ascend": distance_and_ascend,
    "holding-altitude + emergency-ascend": altitude_and_ascend,
    "holding-distance + holding-altitude": distance_and_altitude,
    "emergency reverse": emergency_reverse,
    "real-time path planning": path_planning,
}

# The states of G (specs/G.yaml) and the behaviour each runs.
STATE_BEHAVIOURS = {"S1": "go-to-destination", "S2": "emergency-yaw",
                    "S3": "emergency-ascend", "S4": "holding-distance",
                    "S5": "holding-altitude", "S6": "holding-distance + emergency-ascend",
                    "S7": "holding-altitude + emergency-ascend",
                    "S8": "holding-distance + holding-altitude",
                    "S9": "emergency reverse", "S0": "real-time path planning"}


def behaviour(name: str) -> Behaviour:
    try:
        return BEHAVIOURS[name]
    except KeyError:
        raise KeyError(f"unknown behaviour {name!r} (known: {', '.join(BEHAVIOURS)})") from None
