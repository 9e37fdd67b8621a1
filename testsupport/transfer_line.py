"""The transfer-line family (Wonham's small factory, scaled): N machines
idle –s_i (controllable)→ working –f_i (uncontrollable)→ idle, and N−1 one-slot buffers as
the specification (f_i fills buffer i, s_{i+1} empties it).  The supremal controllable
supervisor has 2·3^(N−1) states."""

from __future__ import annotations

from des_auv import Automaton, Event, parallel


def machines(n: int) -> list[Automaton]:
    return [Automaton(["I", "W"], [Event(f"s{i}", controllable=True), Event(f"f{i}")],
                      [("I", f"s{i}", "W"), ("W", f"f{i}", "I")], "I", ["I"], name=f"M{i}")
            for i in range(1, n + 1)]


def buffers(n: int) -> list[Automaton]:
    return [Automaton(["E", "F"], [Event(f"f{i}"), Event(f"s{i + 1}", controllable=True)],
                      [("E", f"f{i}", "F"), ("F", f"s{i + 1}", "E")], "E", ["E"], name=f"B{i}")
            for i in range(1, n)]


def plant_and_spec(n: int) -> tuple[Automaton, Automaton]:
    return parallel(*machines(n), name=f"plant{n}"), parallel(*buffers(n), name=f"spec{n}")
