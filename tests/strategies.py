"""Hypothesis strategies: small random automata and event strings over them."""

from __future__ import annotations

from hypothesis import strategies as st

from des_auv import Automaton, Event, State


@st.composite
def automata(draw: st.DrawFn, max_states: int = 7, max_events: int = 4,
             density: float | None = None, labels: bool = False) -> Automaton:
    """A random deterministic automaton with faudes-valid names."""
    n = draw(st.integers(1, max_states))
    k = draw(st.integers(1, max_events))
    events = [Event(f"e{j}", controllable=draw(st.booleans()),
                    observable=draw(st.booleans()) if labels else True) for j in range(k)]
    p = density if density is not None else draw(st.floats(0.1, 0.9))
    triples = []
    for q in range(n):
        for j in range(k):
            if draw(st.floats(0, 1)) < p:
                triples.append((f"q{q}", f"e{j}", f"q{draw(st.integers(0, n - 1))}"))
    marked = [f"q{q}" for q in range(n) if draw(st.booleans())]
    init = draw(st.integers(0, n - 1))
    states = [State(f"q{q}", f"label {q}" if labels and q % 2 else None) for q in range(n)]
    return Automaton(states, events, triples, f"q{init}", marked, name="rand")


@st.composite
def automaton_and_string(draw: st.DrawFn, max_len: int = 8) -> tuple[Automaton, list[str]]:
    a = draw(automata())
    s = draw(st.lists(st.sampled_from(a.events), max_size=max_len))
    return a, s
