"""Seeded random plant/specification pairs for the libFAUDES differential tests.

Hypothesis shrinks failures well but gives no fixed count; the oracle comparisons of the
synthesis functions promise "≥ N random pairs", so they walk seeds 0…N-1 of this
generator (sizes, densities and marking drawn per seed, names libFAUDES-safe).
"""

from __future__ import annotations

import numpy as np

from des_auv import Automaton, Event


def random_automaton(rng: np.random.Generator, n: int, events: list[Event], name: str,
                     density: float, marked: float) -> Automaton:
    trans = [(f"q{q}", e.name, f"q{int(rng.integers(n))}") for q in range(n) for e in events
             if rng.random() < density]
    mk = [f"q{q}" for q in range(n) if rng.random() < marked]
    return Automaton([f"q{q}" for q in range(n)], events, trans, "q0", mk, name=name)


def random_events(rng: np.random.Generator, k: int, unobservable: float = 0.0) -> list[Event]:
    return [Event(f"e{j}", controllable=bool(rng.random() < 0.5),
                  observable=not bool(rng.random() < unobservable)) for j in range(k)]


def plant_and_spec(seed: int, max_plant: int = 6, max_spec: int = 5, max_events: int = 4,
                   unobservable: float = 0.0) -> tuple[Automaton, Automaton]:
    """A plant and a specification over a subset of its events (seeded)."""
    rng = np.random.default_rng(seed)
    evs = random_events(rng, int(rng.integers(1, max_events + 1)), unobservable)
    g = random_automaton(rng, int(rng.integers(1, max_plant + 1)), evs, "P",
                         float(rng.uniform(0.3, 0.9)), float(rng.uniform(0.2, 1)))
    sub = [e for e in evs if rng.random() < 0.8] or evs[:1]
    k = random_automaton(rng, int(rng.integers(1, max_spec + 1)), sub, "K",
                         float(rng.uniform(0.4, 1)), float(rng.uniform(0.3, 1)))
    return g, k


def random_component_set(seed: int, events: tuple[int, int] = (2, 7),
                         components: tuple[int, int] = (2, 6),
                         states: tuple[int, int] = (1, 6)) -> list[Automaton]:
    """Components G0, G1, … over a shared pool of events e0, e1, … (each component uses
    about half of it), for the compositional and symbolic differential tests; the ranges
    are numpy's half-open integer ranges, drawn per seed."""
    rng = np.random.default_rng(seed)
    pool = [Event(f"e{j}", controllable=bool(rng.random() < .5))
            for j in range(int(rng.integers(*events)))]
    out = []
    for c in range(int(rng.integers(*components))):
        evs = [e for e in pool if rng.random() < 0.5] or [pool[int(rng.integers(len(pool)))]]
        out.append(random_automaton(rng, int(rng.integers(*states)), evs, f"G{c}",
                                    float(rng.uniform(.3, .9)), float(rng.uniform(.3, 1))))
    return out
