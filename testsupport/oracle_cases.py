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
