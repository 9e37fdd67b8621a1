"""A random family for compositional nonblocking: N cells in a ring, each a 10-state
automaton with two events of its own and two events shared with each neighbour
(hand-overs), seeded — the shape of a production line or a convoy, where most behaviour
is local and compositional abstraction pays."""

from __future__ import annotations

import numpy as np

from des_auv import Automaton, Event


def components(n: int, states: int = 10, seed: int = 0) -> list[Automaton]:
    rng = np.random.default_rng(seed)
    hand = [[Event(f"h{c}{x}", controllable=x == "a") for x in "ab"]
            for c in range(n)]  # two hand-over events between cell c and cell c+1
    out = []
    for c in range(n):
        own = [Event(f"c{c}_{j}", controllable=j == 0) for j in range(2)]
        evs = [*own, *hand[c], *hand[(c - 1) % n]]
        seen: dict[tuple[str, str], str] = {}
        for q in range(states):
            seen[(f"q{q}", own[0].name)] = f"q{(q + 1) % states}"  # a way round
            for e in evs[1:]:
                if rng.random() < 0.4:
                    seen.setdefault((f"q{q}", e.name), f"q{int(rng.integers(states))}")
        marked = [f"q{q}" for q in range(states) if rng.random() < 0.3] or ["q0"]
        out.append(Automaton([f"q{q}" for q in range(states)], evs,
                             [(s, e, d) for (s, e), d in seen.items()], "q0", marked,
                             name=f"C{c}"))
    return out
