"""Conversions between des-auv automata and libFAUDES generators, for differential tests.

libFAUDES is an oracle here, never a runtime dependency.  State names go across as
names (never as bare indices, which libFAUDES would read as indices).
"""

from __future__ import annotations

from typing import Any

import pytest

import des_auv


def _faudes() -> Any:
    """libFAUDES, or the calling test skipped (only it) with the reason."""
    return pytest.importorskip("faudes", reason="libFAUDES oracle: pip install faudes")


def to_faudes(a: des_auv.Automaton) -> Any:
    faudes = _faudes()

    g = faudes.System()
    g.Name(a.name or "g")
    for e in a.event_objects:
        (g.InsControllableEvent if e.controllable else g.InsUncontrollableEvent)(e.name)
    for s in a.states:
        g.InsState(s)
    for s in a.initial_names:
        g.SetInitState(s)
    for s in a.marked:
        g.SetMarkedState(s)
    for s, e, d in a.transitions:
        g.SetTransition(s, e, d)
    return g


def lists(g: Any) -> dict[str, Any]:
    """A libFAUDES generator as plain sets of names."""
    states, events, ctrl, trans, init, marked = g.ToLists()
    return {"states": set(states), "events": set(events), "controllable": set(ctrl),
            "transitions": set(trans), "initial": set(init), "marked": set(marked)}


def blocking_names(g: Any) -> set[str]:
    return {g.StateName(i) for i in g.BlockingStates()}


def closure(g: Any) -> Any:
    faudes = _faudes()

    h = faudes.System(g)
    faudes.PrefixClosure(h)
    return h
