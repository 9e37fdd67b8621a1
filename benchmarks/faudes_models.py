"""The benchmarks' inputs built in libFAUDES (imported by the child processes that time
libFAUDES; needs `pip install faudes`): the transfer line and a random automaton."""

from __future__ import annotations

import os
import tempfile
from typing import Any

import faudes


def gen(states: list[str], evs: list[tuple[str, bool]], trans: list[tuple[str, str, str]],
        name: str) -> Any:
    """A faudes.System: ``evs`` as (name, controllable); the first state initial and
    marked."""
    g = faudes.System()
    g.Name(name)
    for e, c in evs:
        (g.InsControllableEvent if c else g.InsUncontrollableEvent)(e)
    for s in states:
        g.InsState(s)
    g.SetInitState(states[0])
    g.SetMarkedState(states[0])
    for t in trans:
        g.SetTransition(*t)
    return g


def par(gs: list[Any]) -> Any:
    """The parallel composition of ``gs``, left to right."""
    r = gs[0]
    for g in gs[1:]:
        out = faudes.System()
        faudes.Parallel(r, g, out)
        r = out
    return r


def line(n: int) -> tuple[list[Any], list[Any]]:
    """The transfer line's machines and buffers (testsupport/transfer_line.py)."""
    ms = [gen(["I", "W"], [(f"s{i}", True), (f"f{i}", False)],
              [("I", f"s{i}", "W"), ("W", f"f{i}", "I")], f"M{i}") for i in range(1, n + 1)]
    bs = [gen(["E", "F"], [(f"f{i}", False), (f"s{i + 1}", True)],
              [("E", f"f{i}", "F"), ("F", f"s{i + 1}", "E")], f"B{i}") for i in range(1, n)]
    return ms, bs


def random_gen(n: int) -> Any:
    """testsupport/random_automata.py's automaton of n states, written as .gen by des-auv
    and read by libFAUDES."""
    import des_auv
    from testsupport.random_automata import random_automaton

    path = os.path.join(tempfile.mkdtemp(), "r.gen")
    des_auv.save(random_automaton(n), path)
    return faudes.System(path)
