"""Events from sensors: a guard — a named predicate on the sonar ranges, the pose and
the history — for every event of G and Gc, keyed by the event's id in the spec.

The paper does not say what raises each event; paper-model.md §3 reads each Σij as a
sensor situation, and these guards make that reading precise.  Two thresholds per
sonar give hysteresis against chattering at the edge of a range: an obstacle is *seen*
below the detection range and *clear* only beyond the (larger) clearing range.  Events
the supervisor orders (→ S0, → S9) and the completions of its actions (Σ01, Σ90) read
flags the supervisor's runtime sets, not the sonars.

Guards read *filtered* ranges (:mod:`sim.control.filtering`: dropouts bridged, the median
of three), so noise does not fire them.  Every "obstacle passed" guard (Σ41, Σ63, Σ81,
Σ85) also needs the sides clear — the side sonars beyond their clearing range and no
occupied cell of the online map abeam within ``abeam_clear`` — because the side beams
look 30° ahead and lose an obstacle before the vehicle is past it.  Every ascend has an
exit (Σ35, Σ68, Σ78) when the bottom is out of the downward sonar's range or the vehicle
is at the envelope's surface limit, where it cannot climb further.

Thresholds are parameters (:class:`GuardParams`), documented with their reasons in
docs/simulator.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["GuardParams", "GuardContext", "SensorHistory", "GUARDS", "SENSORS", "guard_names"]

FL, F, FR, FD, D = range(5)


@dataclass(frozen=True)
class GuardParams:
    forward_detect: float = 60.0  # m: the forward sonar sees an obstacle
    forward_clear: float = 80.0  # m: ... and is clear again (hysteresis 20 m)
    side_detect: float = 70.0  # m along the 30° side beams (35 m abeam)
    side_clear: float = 95.0  # m
    down_detect: float = 60.0  # m: the forward-down sonar sees something ahead-below
    down_clear: float = 80.0
    bottom_detect: float = 40.0  # m: the downward sonar sees the bottom close
    bottom_clear: float = 60.0
    forward_close: float = 40.0  # m: while following a contour, only this close ahead is new
    low_margin: float = 15.0  # m: forward-down sees *below* the forward beam (see fd_low)
    fd_pitch_deg: float = 30.0  # the forward-down sonar's depression
    pass_distance: float = 30.0  # m run with the sides clear before a contour counts as passed
    on_course_deg: float = 20.0  # heading this near the course back to the path: resume it
    too_close_forward: float = 30.0  # m: the supervisor's "too close" (reverse) ahead ...
    too_close_side: float = 30.0  # m ... and along a side beam (15 m abeam)
    abeam_clear: float = 20.0  # m: no map obstacle this near abeam for "obstacle passed" …
    abeam_turn_clear: float = 45.0  # … nor this near on the side the course turns to
    surface_slack: float = 2.0  # m above the commanded envelope: "at the surface limit"


@dataclass
class SensorHistory:
    """What guards remember between control steps (the runtime updates it each step)."""

    side_clear_run: float = 0.0  # metres travelled with both side sonars clear
    off_course: float = math.pi  # rad between the heading and the course to the path

    def update(self, ranges: np.ndarray, params: GuardParams, travelled: float) -> None:
        if min(ranges[FL], ranges[FR]) > params.side_clear:
            self.side_clear_run += travelled
        else:
            self.side_clear_run = 0.0


@dataclass
class GuardContext:
    """What a guard may read: the ranges of this step and flags of the supervisor."""

    ranges: np.ndarray
    params: GuardParams
    flags: dict[str, bool] = field(default_factory=dict)
    history: SensorHistory = field(default_factory=SensorHistory)
    max_ranges: np.ndarray | None = None  # the sonars' R_max: thresholds never exceed them
    depth: float = 0.0  # the vehicle's depth …
    surface_limit: float = -math.inf  # … and the shallowest depth it may command

    def _lim(self, k: int, threshold: float, clear: bool) -> float:
        """A threshold the sonar can report: with a reduced range, "clear" is "no echo"
        and "sees" keeps its ratio to R_max (so hysteresis remains)."""
        if self.max_ranges is None:
            return threshold
        r = float(self.max_ranges[k])
        return min(threshold, r - 0.5) if clear else min(threshold, 0.75 * r)

    # --- sonar situations, with hysteresis built in by the two thresholds
    def fwd_sees(self) -> bool:
        return bool(self.ranges[F] < self._lim(F, self.params.forward_detect, False))

    def fwd_clear(self) -> bool:
        return bool(self.ranges[F] > self._lim(F, self.params.forward_clear, True))

    def side_sees(self) -> bool:
        side = min(self.ranges[FL], self.ranges[FR])
        return bool(side < self._lim(FL, self.params.side_detect, False))

    def side_clear(self) -> bool:
        side = min(self.ranges[FL], self.ranges[FR])
        return bool(side > self._lim(FL, self.params.side_clear, True))

    def fwd_close(self) -> bool:
        return bool(self.ranges[F] < self.params.forward_close)

    def fd_sees(self) -> bool:
        return bool(self.ranges[FD] < self._lim(FD, self.params.down_detect, False))

    def fd_low(self) -> bool:
        """The forward-down sonar sees something the forward sonar does not: an obstacle
        below the vehicle's depth.  A face that reaches above the vehicle returns on both
        beams, the forward one at about R_FD·cos(depression); a low obstacle leaves the
        forward beam much longer than that (or clear)."""
        p = self.params
        seen_by_f = self.ranges[FD] * math.cos(math.radians(p.fd_pitch_deg)) + p.low_margin
        return bool(self.fd_sees() and self.ranges[F] > seen_by_f)

    def fd_clear(self) -> bool:
        return bool(self.ranges[FD] > self._lim(FD, self.params.down_clear, True))

    def bottom_sees(self) -> bool:
        return bool(self.ranges[D] < self.params.bottom_detect)

    def bottom_clear(self) -> bool:
        return bool(self.ranges[D] > self.params.bottom_clear)

    def bottom_out(self) -> bool:
        """No echo from below: deep water (nothing for holding-altitude to hold)."""
        rmax = float(self.max_ranges[D]) if self.max_ranges is not None else math.inf
        return bool(self.ranges[D] >= rmax - 0.5)

    def at_surface_limit(self) -> bool:
        """The vehicle is as shallow as its envelope lets it command: it cannot climb."""
        return self.depth <= self.surface_limit + self.params.surface_slack

    def abeam_clear(self) -> bool:
        """The online map holds no obstacle abeam within ``abeam_clear`` (flag set by the
        runtime; without a map, the side sonars alone decide)."""
        return bool(self.flags.get("abeam_clear", True))

    def sides_clear(self) -> bool:
        return self.side_clear() and self.abeam_clear()

    def side_passed(self) -> bool:
        """The side sonars have been clear for ``pass_distance`` of travel: the side
        beams look 30° ahead, so they lose a convex corner before the vehicle is past it."""
        return self.side_clear() and self.history.side_clear_run >= self.params.pass_distance

    def too_close(self) -> bool:
        p = self.params
        return bool(self.ranges[F] < p.too_close_forward
                    or min(self.ranges[FL], self.ranges[FR]) < p.too_close_side)

    def on_course(self) -> bool:
        """Following a contour has brought the heading round to the course towards the
        desired path (within ``on_course_deg``): the contour no longer stands in the way
        (without this, holding-distance circles an obstacle for ever)."""
        return self.history.off_course < math.radians(self.params.on_course_deg)

    def flag(self, name: str) -> bool:
        return bool(self.flags.get(name, False))


Guard = Callable[[GuardContext], bool]

# Event id -> (guard, the condition in words).  One entry per event of G and Gc.
GUARDS: dict[str, tuple[Guard, str]] = {
    "s12": (lambda c: c.fwd_sees(), "forward sonar sees an obstacle (R2 < forward_detect)"),
    "s13": (lambda c: c.fd_sees() and c.fwd_clear(),
            "forward-down sonar sees an obstacle, forward clear (R2 > forward_clear)"),
    "s24": (lambda c: c.fwd_clear() and c.side_sees(),
            "forward clear (R2 > forward_clear) and a side sonar sees the obstacle"),
    "s35": (lambda c: (c.fd_clear() and (c.bottom_sees() or c.bottom_out()))
            or c.at_surface_limit(),
            "forward-down clear and the downward sonar sees the bottom or nothing (deep "
            "water); or the surface limit reached"),
    "s41": (lambda c: c.fwd_clear() and c.sides_clear()
            and (c.side_passed() or c.on_course()),
            "forward clear, the sides clear (sonars and map abeam), and the side clear for "
            "pass_distance (obstacle passed) or the heading back on course to the path"),
    "s42": (lambda c: c.fwd_close(),
            "forward sonar sees an obstacle close ahead (R2 < forward_close) while following"),
    "s46": (lambda c: c.fd_low(), "forward-down sonar sees a low obstacle while following a side"),
    "s51": (lambda c: c.bottom_clear() and c.fd_clear(), "downward and forward-down clear"),
    "s53": (lambda c: c.fd_sees() and not c.at_surface_limit(),
            "forward-down sonar sees again (below the surface limit)"),
    "s57": (lambda c: c.fd_sees() and c.bottom_sees() and not c.at_surface_limit(),
            "forward-down sees while following the bottom (below the surface limit)"),
    "s63": (lambda c: c.side_passed() and c.abeam_clear(),
            "side passed (clear for pass_distance, map clear abeam) while ascending"),
    "s68": (lambda c: c.fd_clear() and (c.bottom_sees() or c.bottom_out()),
            "forward-down clear while following a side, bottom below or out of range"),
    "s72": (lambda c: c.fwd_sees(), "forward sonar sees an obstacle in S7"),
    "s78": (lambda c: c.fd_clear() and (c.side_sees() or c.bottom_clear()
                                        or c.at_surface_limit()),
            "ascent done: forward-down clear, and a side seen, the bottom clear or the "
            "surface limit reached"),
    "s81": (lambda c: c.side_passed() and c.abeam_clear() and c.bottom_clear()
            and c.fwd_clear() and c.fd_clear(),
            "all sonars clear, the side passed, the map clear abeam"),
    "s84": (lambda c: c.bottom_clear() and c.side_sees(), "bottom clear, side still seen"),
    "s85": (lambda c: c.side_passed() and c.abeam_clear() and c.bottom_sees(),
            "side passed (map clear abeam), bottom still seen"),
    "s86": (lambda c: c.fd_sees() and c.side_sees(), "forward-down sees, side seen, in S8"),
    "s87": (lambda c: c.fd_sees() and not c.side_sees(), "forward-down sees, side clear"),
    # Gc: the supervisor's orders and the completions of its actions.
    "s10": (lambda c: c.flag("plan"), "the supervisor orders real-time path planning"),
    "s40": (lambda c: c.flag("plan"), "the supervisor orders real-time path planning"),
    "s50": (lambda c: c.flag("plan"), "the supervisor orders real-time path planning"),
    "s80": (lambda c: c.flag("plan"), "the supervisor orders real-time path planning"),
    "s01": (lambda c: c.flag("path_ready"), "the new path is ready"),
    **{f"s{i}9": ((lambda c: c.flag("reverse") or c.flag("surface")),
                  "the supervisor orders emergency reverse (or backing off to surface)")
       for i in range(1, 9)},
    "s90": (lambda c: c.flag("backed_off") and not c.flag("surface"),
            "the reverse is done: backed off far enough"),
    "s0f": (lambda c: c.flag("no_path"), "the planner finds no path to the goal on the map"),
    "s0r": (lambda c: c.flag("surface"), "the supervisor ends the episode: surface and report"),
    "s9r": (lambda c: c.flag("surface") and c.flag("backed_off"),
            "backed off, the supervisor ends the episode: surface and report"),
    "sg": (lambda c: c.flag("progress"),
           "nearer the goal, along the shortest way the map allows, than at the last Σg by the "
           "progress step (the world's say)"),
}


# Sensor conditions a supervisor spec may name in its feedback (``sensor: too_close``).
SENSORS: dict[str, tuple[Guard, str]] = {
    "too_close": ((lambda c: c.too_close()),
                  "R2 < too_close_forward or a side range < too_close_side"),
    "path_blocked": ((lambda c: c.flag("path_blocked")),
                     "new returns fall within the safety radius of the path handed over"),
}


def guard_names() -> set[str]:
    return set(GUARDS)
