"""Random deterministic automata for benchmarks: n states, k events, d transitions per
state (d distinct events, uniform targets), a fraction of states marked."""

from __future__ import annotations

import numpy as np

from des_auv import Automaton, Event


def random_automaton(n: int, k: int = 8, d: int = 3, marked: float = 0.1,
                     seed: int = 0, controllable_every: int = 2) -> Automaton:
    rng = np.random.default_rng(seed)
    # d distinct events per state: the first d of a random permutation of k, vectorised.
    keys = rng.random((n, k))
    ev = np.argsort(keys, axis=1)[:, :d].astype(np.int32).ravel()
    src = np.repeat(np.arange(n, dtype=np.int32), d)
    dst = rng.integers(0, n, size=n * d, dtype=np.int32)
    mk = rng.random(n) < marked
    mk[0] = True
    names = [f"q{i}" for i in range(n)]
    events = [Event(f"e{j}", controllable=(j % controllable_every == 0)) for j in range(k)]
    return Automaton.from_arrays(names, events, src, ev, dst, 0, mk, name=f"random{n}")


def random_spec(n: int, k: int = 8, seed: int = 0, controllable_every: int = 2,
                allow: float = 0.9, marked: float = 0.5) -> Automaton:
    """A specification for random_automaton's events: every uncontrollable event defined
    everywhere (random targets), each controllable one with probability ``allow`` — it
    refuses only what a supervisor may refuse, so supcon is rarely empty."""
    rng = np.random.default_rng(seed)
    src, ev, dst = [], [], []
    for q in range(n):
        for j in range(k):
            if j % controllable_every != 0 or rng.random() < allow:
                src.append(q)
                ev.append(j)
                dst.append(int(rng.integers(n)))
    mk = rng.random(n) < marked
    mk[0] = True
    events = [Event(f"e{j}", controllable=(j % controllable_every == 0)) for j in range(k)]
    return Automaton.from_arrays([f"k{i}" for i in range(n)], events,
                                 np.array(src, np.int32), np.array(ev, np.int32),
                                 np.array(dst, np.int32), 0, mk, name=f"spec{n}")
