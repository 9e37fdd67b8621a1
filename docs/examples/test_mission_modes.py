"""A user's test file: an AUV's mission modes declared as an automaton, its properties
asserted, and a hand-written mode manager tested against it.  Copy it, run it with
pytest (docs/testing.md walks through it; tests/test_docs.py runs it)."""

from __future__ import annotations

from hypothesis import given

from des_auv import Automaton, Event
from des_auv.testing import (
    assert_no_livelock,
    assert_nonblocking,
    lassos,
    model_test,
    runs,
)

# The model: dive, survey, come home.  The vehicle decides to dive and to ascend
# (controllable); reaching depth, a low battery and surfacing happen to it.
MODES = Automaton(
    states=["surface", "diving", "survey", "ascending"],
    events=[Event("dive", controllable=True), "at_depth", Event("ascend", controllable=True),
            "battery_low", "surfaced"],
    transitions=[("surface", "dive", "diving"), ("diving", "at_depth", "survey"),
                 ("survey", "ascend", "ascending"), ("survey", "battery_low", "ascending"),
                 ("diving", "battery_low", "ascending"), ("ascending", "surfaced", "surface")],
    initial="surface", marked=["surface"], name="modes")


class ModeManager:
    """The implementation that goes on the vehicle: a table of (mode, event) → mode."""

    NEXT = {("surface", "dive"): "diving", ("diving", "at_depth"): "survey",
            ("survey", "ascend"): "ascending", ("survey", "battery_low"): "ascending",
            ("ascending", "surfaced"): "surface"}  # a low battery while diving: forgotten

    def __init__(self) -> None:
        self.mode = "surface"

    def handle(self, event: str) -> bool:
        nxt = self.NEXT.get((self.mode, event))
        if nxt is None:
            return False
        self.mode = nxt
        return True


class ManagerAdapter:
    """What model_test drives: reset(), fire(event) -> bool, state()."""

    def __init__(self, manager_class: type[ModeManager] = ModeManager) -> None:
        self.manager_class = manager_class
        self.reset()

    def reset(self) -> None:
        self.manager = self.manager_class()

    def fire(self, event: str) -> bool:
        return self.manager.handle(event)

    def state(self) -> str:
        return self.manager.mode


def test_the_modes_can_always_get_home() -> None:
    assert_nonblocking(MODES)  # every mode can reach the surface
    assert_no_livelock(MODES, progress=["surfaced"])  # no cycle avoids surfacing


@given(lassos(MODES))
def test_every_endless_mission_keeps_surfacing(mission) -> None:
    assert "surfaced" in mission.cycle.events


@given(runs(MODES, max_len=12))
def test_the_manager_follows_every_run(run) -> None:
    manager = ModeManager()
    for event, mode in zip(run.events, run.states[1:], strict=True):
        assert manager.handle(event), f"refused {event} in {manager.mode}"
        assert manager.mode == mode


def test_the_manager_is_the_model() -> None:
    model_test(MODES, ManagerAdapter())
