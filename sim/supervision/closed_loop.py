"""The closed loop: the declared automata drive the simulator.

* Without a supervisor the runtime executes G (specs/G.yaml).
* With one it executes the verified closed loop M/Gc — ``des_auv.closed_loop(Gc, M)``,
  the synchronous composition Gc ‖ F_φ ‖ detectors that ``des-auv verify`` checks — so
  F's state, the control pattern φ(x) and the history detectors at runtime *are* the
  automata the toolkit verified (same patterns, same bounds), not a re-implementation.
  The behaviour of each step is the Gc component's label; F's state tells the guards
  what the supervisor orders (X2 → emergency reverse, X3 → real-time path planning).

The supervisor's actions (Xu & Feng 2009, §IV):

* emergency reverse (S9): astern until the vehicle has backed off ``reverse_distance``
  (or ``reverse_time`` has passed), then Σ90 hands over to planning;
* real-time path planning (S0): the online occupancy grid of sonar returns (Fig. 15),
  A* and minimum-radius smoothing (:mod:`sim.planner`); after ``planning_time`` the new
  path (the paper's C M N B) replaces the desired path and Σ01 returns to S1;
* reset (X4): F's internal σm41; the detectors restart with cleared history on Σ01.

Every run's log is replayed afterwards: the closed-loop log on M/Gc, its projection on
Gc (or the log on G), so a step the specs do not allow stops with an error naming the
time, state and event (runtime verification).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from des_auv import Automaton, DesError, SupervisorSpec, load, load_supervisor
from des_auv import closed_loop as compose_closed_loop
from des_auv.algorithms.compose import component_states
from des_auv.resources import packaged_spec

from ..control.behaviours import BEHAVIOURS, Mission, Perception, course
from ..control.loop import Trace, simulate
from ..physics.scene import Scenario
from ..physics.sonar import PAPER_SONARS
from ..physics.vehicle import wrap_angle
from .guards import GUARDS, SENSORS, Guard, GuardContext, GuardParams, SensorHistory
from .planner import OccupancyGrid, plan
from .runtime import LogEntry, RuntimeAutomaton, replay

__all__ = ["AutomatonRun", "AutomatonDriver", "SupervisorParams", "run_automaton",
           "run_closed_loop", "SPEC_G", "SPEC_GC", "SPEC_M", "feedback_guards"]

SPEC_G, SPEC_GC, SPEC_M = packaged_spec("G"), packaged_spec("Gc"), packaged_spec("M")

# The behaviours of the supervisor's actions: F's states and Gc's added states carry
# these labels in the specs.  F's state label -> the flag its orders read (sim.guards:
# s10/s40/s50/s80, s19…s89).
REVERSE, PLANNING = "emergency reverse", "real-time path planning"
ORDERS = {REVERSE: "reverse", PLANNING: "plan"}


@dataclass(frozen=True)
class SupervisorParams:
    """Parameters of the supervisor's actions (documented in docs/simulator.md)."""

    planning_time: float = 10.0  # s in S0 before the new path is handed over
    reverse_distance: float = 40.0  # m backed off before S9 ends
    reverse_time: float = 120.0  # s: S9 ends after this even if not backed off that far
    cell: float = 10.0  # m, the online grid's cells
    safety: float = 40.0  # m: planned paths keep this far from sonar returns
    min_radius: float = 20.0  # m, the vehicle's minimum turning radius


def _sensor(sup: SupervisorSpec, name: str, ev: str) -> Guard:
    if name not in SENSORS:
        raise DesError(f"{sup.where('feedback.' + ev)}feedback of {ev} names the sensor "
                       f"{name!r}, which the simulator does not know (known: "
                       f"{', '.join(SENSORS)})")
    return SENSORS[name][0]


def _alarm_or(key: str, sensor: Guard | None) -> Guard:
    def guard(c: GuardContext) -> bool:
        return c.flag(key) or (sensor is not None and sensor(c))

    return guard


def feedback_guards(sup: SupervisorSpec) -> dict[str, tuple[Guard, str]]:
    """Guards of F's own events.  A detector's alarm and F's internal moves fire as soon
    as F can take them (the closed loop decides when that is); a sensor condition fires
    when it holds — the driver tells the guards which detectors are in their alarm state
    (flag ``alarm:NAME``)."""
    out: dict[str, tuple[Guard, str]] = {}
    for ev, fb in sup.feedback.items():
        if fb.kind == "internal":
            out[ev] = ((lambda c: True), "F's internal move: fires as soon as F can take it")
        elif fb.kind == "sensor":
            out[ev] = (_sensor(sup, fb.source, ev), f"sensor {fb.source}: "
                                                    f"{SENSORS[fb.source][1]}")
        elif fb.kind == "detector":
            key = f"alarm:{fb.source}"
            if fb.sensor:
                out[ev] = (_alarm_or(key, _sensor(sup, fb.sensor, ev)),
                           f"the {fb.source} detector's alarm, or sensor {fb.sensor}: "
                           f"{SENSORS[fb.sensor][1]}")
            else:
                out[ev] = (_alarm_or(key, None), f"the {fb.source} detector's alarm")
    return out


@dataclass
class AutomatonRun:
    trace: Trace
    states: list[str]  # the runtime automaton's state at each control step
    log: list[LogEntry]  # G's log, or the closed loop's
    plant_log: list[LogEntry]  # the log on G or Gc (the closed loop's projection)
    supervised: bool = False
    plans: list[dict[str, Any]] = field(default_factory=list)  # time, start, path
    grid: OccupancyGrid | None = None
    interventions: list[LogEntry] = field(default_factory=list)

    def event_string(self) -> list[str]:
        return [e.event for e in self.plant_log]


class AutomatonDriver:
    """A :class:`sim.run.Driver` that executes G, or the closed loop M/Gc."""

    def __init__(self, scenario: Scenario, *, supervised: bool, guards: GuardParams,
                 sup_params: SupervisorParams, plant: Automaton | None = None,
                 supervisor: SupervisorSpec | None = None) -> None:
        self.scenario = scenario
        self.gp, self.sp = guards, sup_params
        self.supervised = supervised
        self.history = SensorHistory()
        self.grid = OccupancyGrid.over(scenario.world.bounds, sup_params.cell)
        self._yaws = [s.yaw_deg for s in PAPER_SONARS[:3]]
        self.plans: list[dict[str, Any]] = []
        self.states: list[str] = []
        self.plant_states: list[str] = []
        self._last: tuple[float, float] | None = None
        self._entered: dict[str, Any] = {}
        if supervised:
            self.plant = plant if plant is not None else load(SPEC_GC)
            self.sup = supervisor if supervisor is not None else load_supervisor(SPEC_M)
            self.aut = compose_closed_loop(self.plant, self.sup)
            names, digits = component_states(self.aut)
            self._digits = digits
            self._ip, self._if = names.index(self.plant.name), names.index(
                self.sup.automaton.name)
            self._alarms = [(i, f"alarm:{n}", f"{n}!") for i, n in enumerate(names)
                            if n in self.sup.detectors]
            F = self.sup.automaton
            self._f_orders = [ORDERS.get(lb or "", "") for lb in F.state_labels]
            self.rt = RuntimeAutomaton(self.aut, {**GUARDS, **feedback_guards(self.sup)})
        else:
            self.plant = plant if plant is not None else load(SPEC_G)
            self.aut = self.plant
            self.rt = RuntimeAutomaton(self.aut)

    # --- the components of the current state
    def plant_state(self) -> int:
        if not self.supervised:
            return self.rt.state
        return int(self._digits[self.rt.state, self._ip])

    def f_state(self) -> int:
        return int(self._digits[self.rt.state, self._if]) if self.supervised else -1

    # --- the supervisor's actions
    def _flags(self, t: float, p: Perception, mission: Mission) -> tuple[dict[str, bool],
                                                                          Mission | None]:
        flags: dict[str, bool] = {}
        new: Mission | None = None
        if not self.supervised:
            return flags, new
        order = self._f_orders[self.f_state()]
        if order:
            flags[order] = True
        parts = self.rt.state_name.split(".")  # the components' states: S4.X1.trap3.…
        for i, key, alarm_state in self._alarms:
            flags[key] = parts[i] == alarm_state
        pq = self.plant_state()
        q = self.plant.states[pq]
        behaviour = self.plant.state_labels[pq]
        entered = self._entered
        if entered.get("state") != q:
            entered.clear()
            entered.update(state=q, t=t, x=p.x, y=p.y)
        if behaviour == REVERSE:
            backed = math.hypot(p.x - entered["x"], p.y - entered["y"])
            flags["backed_off"] = (backed >= self.sp.reverse_distance
                                   or t - entered["t"] >= self.sp.reverse_time)
        elif behaviour == PLANNING and t - entered["t"] >= self.sp.planning_time:
            path = entered.get("path")
            if path is None:
                path = self._plan(t, p)
                entered["path"] = path
            if path is not None:
                flags["path_ready"] = True
                new = Mission((p.x, p.y), mission.goal, mission.speed, mission.mode,
                              tuple(path))
        return flags, new

    def _plan(self, t: float, p: Perception) -> list[tuple[float, float]] | None:
        goal = (self.scenario.goal[0], self.scenario.goal[1])
        for safety in (self.sp.safety, self.sp.safety / 2):
            path = plan(self.grid, (p.x, p.y), goal, safety, self.sp.min_radius)
            if path is not None:
                break
        else:
            path = None
        self.plans.append({"time": t, "start": (p.x, p.y), "path": path,
                           "occupied": int((self.grid.hits > 0).sum())})
        return path

    # --- one control step
    def decide(self, t: float, p: Perception, mission: Mission) -> tuple[str, Mission | None]:
        if self._last is not None:
            travelled = math.hypot(p.x - self._last[0], p.y - self._last[1])
        else:
            travelled = 0.0
        self._last = (p.x, p.y)
        self.history.update(p.ranges, self.gp, travelled)
        self.history.off_course = abs(wrap_angle(p.heading - course(p, mission)))
        self.grid.add_returns(p.x, p.y, p.heading, p.ranges[:3].tolist(), self._yaws,
                              p.max_ranges[:3].tolist())
        flags, new = self._flags(t, p, mission)
        fired = self.rt.step(t, GuardContext(p.ranges, self.gp, flags, self.history,
                                             p.max_ranges))
        if fired is None or not self.supervised or fired != self.sup.wake_event:
            new = None  # the path changes with the hand-over (Σ01) only
        self.states.append(self.rt.state_name)
        q = self.plant_state()
        self.plant_states.append(self.plant.states[q])
        name = self.plant.state_labels[q] or self.plant.states[q]
        if name not in BEHAVIOURS:
            raise KeyError(f"state {self.plant.states[q]} ({name}) has no behaviour")
        return name, new

    # --- after the run
    def plant_log(self) -> list[LogEntry]:
        if not self.supervised:
            return list(self.rt.log)
        names = self.plant.states
        out = []
        for e in self.rt.log:
            if e.event in self.plant.events:
                src = names[int(self._digits[self.aut.state_index(e.source), self._ip])]
                dst = names[int(self._digits[self.aut.state_index(e.target), self._ip])]
                out.append(LogEntry(e.time, src, e.event, dst))
        return out


def run_closed_loop(scenario: Scenario, duration: float, *, supervised: bool = True,
                    seed: int = 0, guards: GuardParams | None = None,
                    sup_params: SupervisorParams | None = None,
                    plant: Automaton | None = None, supervisor: SupervisorSpec | None = None,
                    mode: str = "TCLC") -> AutomatonRun:
    """Run G (``supervised=False``) or Gc under M on the scenario, replaying the logs."""
    drv = AutomatonDriver(scenario, supervised=supervised, guards=guards or GuardParams(),
                          sup_params=sup_params or SupervisorParams(), plant=plant,
                          supervisor=supervisor)
    trace = simulate(scenario, drv, duration, seed=seed, mode=mode)
    trace.state = drv.plant_states
    plant_log = drv.plant_log()
    replay(drv.aut, drv.rt.log)  # runtime verification on the automaton executed
    if supervised:
        replay(drv.plant, plant_log)  # ... and its projection on Gc
    trace.meta.update(events=[e.event for e in plant_log], supervised=supervised,
                      automaton=drv.aut.name)
    inter = [e for e in drv.rt.log if supervised and e.event in drv.sup.interventions]
    return AutomatonRun(trace, drv.states, list(drv.rt.log), plant_log, supervised,
                        drv.plans, drv.grid, inter)


def run_automaton(scenario: Scenario, duration: float, aut: Automaton | None = None, *,
                  seed: int = 0, guards: GuardParams | None = None) -> AutomatonRun:
    """Run ``aut`` (default G) alone, without a supervisor."""
    return run_closed_loop(scenario, duration, supervised=False, seed=seed, guards=guards,
                           plant=aut)
