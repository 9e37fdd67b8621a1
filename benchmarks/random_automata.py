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
