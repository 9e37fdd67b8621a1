"""Guards and runtime automata (groundwork of issue 6)."""

from __future__ import annotations

import numpy as np
import pytest

import des_auv
from sim.experiment.scenario import SCENARIO_DIR, load_scenario
from sim.supervision.closed_loop import run_automaton
from sim.supervision.guards import GUARDS, GuardContext, GuardParams, SensorHistory
from sim.supervision.runtime import (
    LogEntry,
    RuntimeAutomaton,
    RuntimeVerificationError,
    missing_guards,
)
from tests.conftest import SPECS


@pytest.mark.parametrize("spec", ["G.yaml", "Gc.yaml"])
def test_every_event_has_a_guard(spec):
    aut = des_auv.load(SPECS / spec)
    missing, _ = missing_guards(aut)
    assert missing == set()


def test_every_guard_names_an_event_of_Gc():
    gc = des_auv.load(SPECS / "Gc.yaml")
    _, stray = missing_guards(gc)
    assert stray == set()
    assert all(desc for _, desc in GUARDS.values())


def ctx(fl=100.0, f=100.0, fr=100.0, fd=100.0, d=100.0, passed=100.0, **flags):
    """Ranges of one step; ``passed``: metres run so far with the side sonars clear."""
    return GuardContext(np.array([fl, f, fr, fd, d]), GuardParams(), flags,
                        SensorHistory(side_clear_run=passed))


def test_runtime_fires_one_event_by_priority_and_logs_it(G):
    rt = RuntimeAutomaton(G)
    assert rt.step(0.0, ctx()) is None and rt.state_name == "S1"
    # forward and forward-down both see: Σ12 fires (Σ13 wants the forward sonar clear)
    assert rt.step(0.5, ctx(f=40, fd=40)) == "s12" and rt.state_name == "S2"
    assert rt.step(1.0, ctx(f=40, fl=50)) is None  # forward still sees: stay in S2
    assert rt.step(1.5, ctx(f=90, fl=50)) == "s24" and rt.label == "holding-distance"
    assert [e.event for e in rt.log] == ["s12", "s24"]


def test_hysteresis_between_detect_and_clear(G):
    rt = RuntimeAutomaton(G)
    rt.step(0.0, ctx(f=55))  # seen (< 60)
    rt.step(0.5, ctx(f=70, fl=50))  # between 60 and 80: not clear yet
    assert rt.state_name == "S2"


def test_control_pattern_restricts_controllable_events(G):
    rt = RuntimeAutomaton(G, state=G.state_index("S4"))
    assert rt.step(0.0, ctx(), allowed=set()) is None  # Σ41 withheld
    assert rt.step(0.5, ctx(), allowed={"s41"}) == "s41"


def test_replay_catches_a_step_the_spec_does_not_allow(G):
    from sim.supervision.runtime import replay

    good = [LogEntry(1.0, "S1", "s12", "S2"), LogEntry(2.0, "S2", "s24", "S4")]
    assert G.states[replay(G, good)] == "S4"
    with pytest.raises(RuntimeVerificationError,
                       match=r"t = 3.0 s: G has no transition S4 --s13--> S3"):
        replay(G, [*good, LogEntry(3.0, "S4", "s13", "S3")])


def test_G_drives_the_simulator_and_its_log_replays():
    sc = load_scenario(SCENARIO_DIR / "paper_two_cubes.yaml")
    run = run_automaton(sc, 900)
    assert run.log and run.log[0].event == "s12"  # the forward sonar sees the tall cube
    assert set(run.states) >= {"S1", "S2", "S4"}
    assert len(run.states) == len(run.trace)
    # the behaviour at each step is the state's label
    g = des_auv.load(SPECS / "G.yaml")
    labels = dict(zip(g.states, g.state_labels, strict=True))
    assert all(labels[s] == b for s, b in zip(run.states, run.trace.behaviour, strict=True))


# --------------------------------------------------------------------------- issue 12
def _in(G, name: str, **kw) -> str | None:
    rt = RuntimeAutomaton(G, state=G.state_index(name))
    return rt.step(0.0, GuardContext(**kw))


def test_emergency_ascend_has_an_exit_in_deep_water(G):
    """S3 over deep water: the downward sonar hears no bottom (R_max) — Σ35 still fires
    once forward-down is clear; and at the surface limit it fires whatever it sees."""
    rmax = np.array([100.0] * 5)
    assert _in(G, "S3", ranges=np.array([100.0] * 5), params=GuardParams(),
               max_ranges=rmax) == "s35"
    at_top = _in(G, "S3", ranges=np.array([100.0, 100.0, 100.0, 30.0, 100.0]),
                 params=GuardParams(), max_ranges=rmax, depth=13.0, surface_limit=13.0)
    assert at_top == "s35"
    below = _in(G, "S3", ranges=np.array([100.0, 100.0, 100.0, 30.0, 100.0]),
                params=GuardParams(), max_ranges=rmax, depth=60.0, surface_limit=13.0)
    assert below is None  # still something ahead-below and room to climb: keep climbing


def test_obstacle_passed_waits_for_the_sides_and_the_map_abeam(G):
    gp = GuardParams()
    passed = SensorHistory(side_clear_run=500.0, off_course=0.0)  # long clear, on course
    clear = np.array([100.0] * 5)
    assert _in(G, "S4", ranges=clear, params=gp, history=passed) == "s41"
    # an obstacle abeam on the map (the side beams look 30° ahead and miss it)
    assert _in(G, "S4", ranges=clear, params=gp, history=passed,
               flags={"abeam_clear": False}) is None
    # a side sonar within the safety distance
    side = np.array([25.0, 100.0, 100.0, 100.0, 100.0])
    assert _in(G, "S4", ranges=side, params=gp,
               history=SensorHistory(side_clear_run=0.0, off_course=0.0)) is None


def test_G_never_leaves_the_depth_envelope_over_deep_water():
    """A spurious climb over 150 m of water: every behaviour and G stay inside the
    declared envelope (min_depth … max_depth)."""
    from sim.control.behaviours import BEHAVIOURS
    from sim.control.loop import simulate
    from sim.experiment.scenario import parse_scenario

    sc = parse_scenario("bounds: [-3000, 3000, -3000, 3000]\nseabed: {flat: 400}\n"
                        "obstacles: []\nstart: {x: 0, y: 0, depth: 250, heading: 90}\n"
                        "goal: {x: 2900, y: 0, depth: 250}\n", "deep.yaml")
    for name in BEHAVIOURS:
        tr = simulate(sc, name, 400)
        lo, hi = tr.meta["min_depth"], tr.meta["max_depth"]
        assert tr.depth.min() >= lo and tr.depth.max() <= hi, name


# ----------------------------------------- model-based: the runtime against its spec
class _RuntimeAdapter:
    """The simulator's runtime automaton driven event by event: each event's guard holds
    exactly when that event is the one asked for, so a step fires it if the runtime
    enables it (and nothing else can fire)."""

    def __init__(self, make):
        self.make = make
        self.reset()

    def reset(self):
        self.rt = self.make()
        self.rt.guards = {e: ((lambda c, e=e: c == e), "") for e in self.rt.aut.events}
        self.t = 0.0

    def fire(self, event):
        self.t += 0.5
        return self.rt.step(self.t, event) == event

    def state(self):
        return self.rt.state_name


@pytest.mark.parametrize("spec", ["G.yaml", "Gc.yaml"])
def test_the_runtime_automaton_is_its_spec(spec):
    from des_auv.testing import model_test

    aut = des_auv.load(SPECS / spec)
    res = model_test(aut, _RuntimeAdapter(lambda: RuntimeAutomaton(aut)), max_examples=30)
    assert res.transitions_covered == aut.n_transitions


def test_the_compiled_runtime_on_the_closed_loop_is_the_loop():
    from des_auv.codegen import compiler
    from des_auv.testing import model_test
    from sim.supervision.closed_loop import feedback_guards
    from sim.supervision.runtime import CompiledRuntime

    if compiler() is None:
        pytest.skip("no C compiler (make test installs Debian's gcc)")
    gc = des_auv.load(SPECS / "Gc.yaml")
    sup = des_auv.load_supervisor(SPECS / "M.yaml")
    loop = des_auv.closed_loop(gc, sup)
    guards = {**GUARDS, **feedback_guards(sup)}
    res = model_test(loop, _RuntimeAdapter(lambda: CompiledRuntime(
        loop, dict(guards), plant=gc, supervisor=sup)), max_examples=10, steps=30)
    assert res.transitions_covered == loop.n_transitions
