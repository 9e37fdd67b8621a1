"""Supervisory control: controllability and the supremal controllable sublanguage.

Ramadge & Wonham, "Supervisory control of a class of discrete event processes",
SIAM J. Control Optim. 25(1), 1987; Wonham & Cai, *Supervisory Control of Discrete-
Event Systems* (2019), §3.5 and §3.7 (the fixpoint computation of supcon).

A specification is an automaton over (a subset of) the plant's alphabet; events the
plant has and the specification does not are self-looped (inverse projection), the
usual convention.  K = Lm(plant ‖ spec) is controllable when no string of its prefix
closure can be followed by an uncontrollable event the plant allows and K does not.

supcon explores plant ‖ spec breadth-first and prunes on the fly: a state where the
plant enables an uncontrollable event that the specification disables is *bad* and
is not expanded.  Then, until nothing changes: remove the states that cannot reach a
marked state (blocking) and the states with an uncontrollable transition into a
removed state.  The accessible part of what is left is the supervisor.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..automaton import Automaton
from ..errors import DesError
from .compose import _build, _kind, _tables, explore, selfloop
from .reach import _graph, _search_from, shortest_paths, subautomaton

__all__ = ["Controllability", "controllability", "is_controllable", "Synthesis",
           "synthesize", "supcon", "is_nonblocking"]


def _aligned(plant: Automaton, spec: Automaton) -> Automaton:
    extra = set(spec.events) - set(plant.events)
    if extra:
        raise DesError(f"specification {spec.name!r} uses events the plant does not have: "
                       + ", ".join(sorted(extra)))
    for e in spec.event_objects:
        if not plant.event(e.name).same_attributes(e):
            raise DesError(f"event {e.name!r} is {_kind(plant.event(e.name))} in the plant "
                           f"{plant.name!r} but {_kind(e)} in the specification")
    return selfloop(spec, [e for e in plant.event_objects if e.name not in set(spec.events)])


def _bad_rule(plant: Automaton, spec: Automaton):  # type: ignore[no-untyped-def]
    """A stop rule for :func:`explore`: composite states (plant g, spec k) where some
    uncontrollable event is enabled at g and not at k; also returns, per state, the
    first such event (or -1)."""
    (tp, colp), (ts, cols) = _tables([plant, spec], plant.event_objects)
    unc = [e for e in range(plant.n_events) if not plant.controllable_mask[e]]

    def first_disabled(digits: npt.NDArray[np.int32]) -> npt.NDArray[np.int64]:
        g, k = digits[:, 0], digits[:, 1]
        which = np.full(digits.shape[0], -1, dtype=np.int64)
        for u in reversed(unc):
            off = (tp[g, colp[u]] >= 0) & (ts[k, cols[u]] < 0)
            which[off] = u
        return which

    def stop(digits: npt.NDArray[np.int32]) -> npt.NDArray[np.bool_]:
        return first_disabled(digits) >= 0

    return stop, first_disabled


@dataclass(frozen=True)
class Controllability:
    """Whether Lm(plant ‖ spec) is controllable; if not, the shortest witness: a string
    of its prefix closure and the uncontrollable event the plant allows after it."""

    holds: bool
    string: tuple[str, ...] = ()
    event: str | None = None
    state: str | None = None  # the composite state (plant.spec) where it happens

    def to_json(self) -> dict[str, object]:
        return {"holds": self.holds,
                "witness": [] if self.holds else [*self.string, self.event]}


def controllability(plant: Automaton, spec: Automaton) -> Controllability:
    """Decide controllability of the specification with respect to the plant."""
    sp = _aligned(plant, spec)
    stop, first = _bad_rule(plant, sp)
    ex = explore([plant, sp], plant.event_objects, stop=stop)
    bad = np.flatnonzero(ex.stopped)
    if bad.size == 0:
        return Controllability(True)
    h = _build([plant, sp], ex, f"{plant.name}||{spec.name}", plant.event_objects)
    paths = shortest_paths(h)
    q = int(bad[np.argmin(paths.rank[bad])])
    u = int(first(ex.digits[q:q + 1])[0])
    return Controllability(False, paths.names(q), plant.events[u], h.states[q])


def is_controllable(plant: Automaton, spec: Automaton) -> bool:
    return controllability(plant, spec).holds


def is_nonblocking(aut: Automaton) -> bool:
    """Every reachable state can reach a marked state."""
    from .reach import blocking_states

    return blocking_states(aut, 0)[0] == 0


@dataclass
class Synthesis:
    """The result of :func:`synthesize`: the supervisor and why states were removed."""

    supervisor: Automaton
    empty: bool
    product_states: int  # states of plant ‖ spec that were explored
    removed: dict[str, int] = field(default_factory=dict)  # cause -> number of states
    removed_examples: list[tuple[str, str]] = field(default_factory=list)  # (state, cause)
    iterations: int = 0

    @property
    def reason(self) -> str:
        if not self.empty:
            return (f"supervisor with {self.supervisor.n_states} states "
                    f"({self.product_states} explored, "
                    f"{sum(self.removed.values())} removed)")
        causes = ", ".join(f"{n} for {c}" for c, n in sorted(self.removed.items()))
        return (f"the supervisor is empty: the initial state was removed ({causes}); no "
                f"controllable, nonblocking sublanguage of the specification exists")


def _coreach_within(src: npt.NDArray[np.int32], dst: npt.NDArray[np.int32],
                    alive: npt.NDArray[np.bool_], marked: npt.NDArray[np.bool_]
                    ) -> npt.NDArray[np.bool_]:
    n = alive.size
    keep = alive[src] & alive[dst]
    s, d = src[keep], dst[keep]
    order = np.argsort(d, kind="stable")
    rptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(d, minlength=n), out=rptr[1:])
    back = _graph(rptr, s[order].astype(np.int32), n)
    return _search_from(back, np.flatnonzero(marked & alive).astype(np.int32), n)


def synthesize(plant: Automaton, spec: Automaton, *, examples: int = 20) -> Synthesis:
    """The supremal controllable nonblocking sublanguage of Lm(plant ‖ spec) (supcon).

    The supervisor is trim and its states are named ``plantstate.specstate``.  When it
    is empty the result says so, with the causes of the removals.
    """
    sp = _aligned(plant, spec)
    stop, first = _bad_rule(plant, sp)
    ex = explore([plant, sp], plant.event_objects, stop=stop)
    n = ex.digits.shape[0]
    h = _build([plant, sp], ex, f"supcon({plant.name},{spec.name})", plant.event_objects)
    cause = np.full(n, -1, dtype=np.int64)  # -1 kept; 0..E-1 uncontrollable event; E blocking
    E = plant.n_events
    bad = np.flatnonzero(ex.stopped)
    cause[bad] = first(ex.digits[bad])
    alive = ~ex.stopped
    unc_edge = ~plant.controllable_mask[h.ev]
    iterations = 0
    while True:
        iterations += 1
        co = _coreach_within(h.src, h.dst, alive, h.marked_mask)
        blocked = alive & ~co
        cause[blocked] = E
        alive &= co
        leak = unc_edge & alive[h.src] & ~alive[h.dst]
        if not leak.any():
            break
        idx = h.src[leak]
        # The first leaking uncontrollable event of each state names the cause.
        uniq, first_at = np.unique(idx, return_index=True)
        cause[uniq] = h.ev[leak][first_at]
        alive[uniq] = False
    removed: dict[str, int] = {}
    kinds, counts = np.unique(cause[cause >= 0], return_counts=True)
    for c, k in zip(kinds.tolist(), counts.tolist(), strict=True):
        label = "blocking" if c == E else f"uncontrollable {plant.events[c]}"
        removed[label] = k
    gone = np.flatnonzero(cause >= 0)[:examples]
    ex_list = [(h.states[int(q)], "blocking" if cause[q] == E
                else f"uncontrollable {plant.events[int(cause[q])]}") for q in gone]
    if not alive[0]:
        empty = Automaton.from_arrays([h.states[0]], h.event_objects, [], [], [], 0,
                                      np.zeros(1, dtype=bool), name=h.name,
                                      check_names=False, trusted=True)
        return Synthesis(empty, True, n, removed, ex_list, iterations)
    reach = _search_from(_graph(*_restricted_csr(h, alive), n),
                         np.array([0], dtype=np.int32), n)
    sup = subautomaton(h, alive & reach)
    return Synthesis(sup, False, n, removed, ex_list, iterations)


def _restricted_csr(h: Automaton, alive: npt.NDArray[np.bool_]
                    ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int32]]:
    keep = alive[h.src] & alive[h.dst]
    indptr = np.zeros(h.n_states + 1, dtype=np.int64)
    np.cumsum(np.bincount(h.src[keep], minlength=h.n_states), out=indptr[1:])
    return indptr, h.dst[keep]


def supcon(plant: Automaton, spec: Automaton) -> Automaton:
    """The supremal controllable nonblocking supervisor (trim); see :func:`synthesize`.

    An empty result is an automaton with the initial state alone, no transitions and no
    marking; :func:`synthesize` says why.
    """
    return synthesize(plant, spec).supervisor
