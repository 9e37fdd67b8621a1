"""Supervisory control: controllability and the supremal controllable sublanguage.

Ramadge & Wonham, "Supervisory control of a class of discrete event processes",
SIAM J. Control Optim. 25(1), 1987; Wonham & Cai, *Supervisory Control of Discrete-
Event Systems* (2019), §3.5 and §3.7 (the fixpoint computation of supcon).

A specification is an automaton over (a subset of) the plant's alphabet; events the
plant has and the specification does not are self-looped (inverse projection), the
usual convention.  Controllability and observability are the *plant's*: a
specification only says which strings are legal (libFAUDES's SupCon reads the attributes
from the plant likewise), so a specification file that declares none, or others, is
taken with the plant's partition — and :class:`Synthesis` says so in its notes.
K = Lm(plant ‖ spec) is controllable when no string of its prefix closure can be
followed by an uncontrollable event the plant allows and K does not.

supcon explores plant ‖ spec breadth-first and prunes on the fly: a state where the
plant enables an uncontrollable event that the specification disables is *bad* and
is not expanded.  Then, until nothing changes: remove the states that cannot reach a
marked state (blocking) and the states with an uncontrollable transition into a
removed state.  The accessible part of what is left is the supervisor; when nothing is
left it is the empty automaton.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..automaton import Automaton, BoolArray, Event
from ..errors import DesError
from ._graph import component_tables, restricted, search_from
from .compose import build_composition, event_kind, explore, selfloop
from .reach import shortest_paths, subautomaton

__all__ = ["Controllability", "controllability", "is_controllable", "Synthesis",
           "synthesize", "supcon", "is_nonblocking", "align_spec",
           "first_refused_uncontrollable"]


def align_spec(plant: Automaton, spec: Automaton) -> tuple[Automaton, list[str]]:
    """The specification over the plant's alphabet with the plant's attributes, and notes
    on what was taken from the plant.

    Events of the spec the plant lacks are an error (the spec would constrain nothing
    the plant can do); events the plant has and the spec does not are self-looped.
    """
    extra = set(spec.events) - set(plant.events)
    if extra:
        raise DesError(f"specification {spec.name!r} uses events the plant does not have: "
                       + ", ".join(sorted(extra)))
    notes: list[str] = []
    differ = [e for e in spec.event_objects if not plant.event(e.name).same_attributes(e)]
    if differ:
        if not any(e.controllable for e in spec.event_objects):
            notes.append(f"the specification {spec.name!r} declares no controllable event: "
                         f"controllability is taken from the plant {plant.name!r}")
        else:
            shown = ", ".join(f"{e.name} ({event_kind(e)} in the spec, "
                              f"{event_kind(plant.event(e.name))} in the plant)"
                              for e in differ[:5])
            more = f" and {len(differ) - 5} more" if len(differ) > 5 else ""
            notes.append(f"attributes are the plant's: {shown}{more}")
        spec = spec.with_changes(events=[plant.event(e.name) for e in spec.event_objects])
    missing = [e for e in plant.event_objects if e.name not in set(spec.events)]
    return selfloop(spec, missing), notes


def first_refused_uncontrollable(plant: Automaton, plant_states: npt.NDArray[np.integer],
                                 allows: Callable[[int], BoolArray]) -> npt.NDArray[np.int64]:
    """Per row i: the first uncontrollable event u (by index) that the plant enables at
    ``plant_states[i]`` while ``allows(u)[i]`` is False — the disabled uncontrollable
    event that makes a state bad; -1 where there is none."""
    table = plant.delta_table()
    which = np.full(plant_states.shape[0], -1, dtype=np.int64)
    for u in reversed(np.flatnonzero(~plant.controllable_mask).tolist()):
        off = (table[plant_states, u] >= 0) & ~allows(u)
        which[off] = u
    return which


def _bad_rule(plant: Automaton, spec: Automaton
              ) -> tuple[Callable[[npt.NDArray[np.int32]], BoolArray],
                         Callable[[npt.NDArray[np.int32]], npt.NDArray[np.int64]]]:
    """A stop rule for :func:`explore` on (plant, spec) and, per composite state, the
    first uncontrollable event the plant allows and the spec refuses (or -1)."""
    (_, _), (ts, cols) = component_tables([plant, spec], plant.event_objects)

    def first(digits: npt.NDArray[np.int32]) -> npt.NDArray[np.int64]:
        k = digits[:, 1]
        return first_refused_uncontrollable(plant, digits[:, 0],
                                            lambda u: ts[k, cols[u]] >= 0)

    def stop(digits: npt.NDArray[np.int32]) -> BoolArray:
        return first(digits) >= 0

    return stop, first


@dataclass(frozen=True)
class Controllability:
    """Whether Lm(plant ‖ spec) is controllable; if not, the shortest witness: a string
    of its prefix closure and the uncontrollable event the plant allows after it."""

    holds: bool
    string: tuple[str, ...] = ()
    event: str | None = None
    state: str | None = None  # the composite state (plant.spec) where it happens

    def __bool__(self) -> bool:
        return self.holds

    def to_json(self) -> dict[str, object]:
        return {"holds": self.holds,
                "witness": [] if self.holds else [*self.string, self.event]}


def controllability(plant: Automaton, spec: Automaton) -> Controllability:
    """Decide controllability of the specification with respect to the plant.

    >>> from des_auv import Automaton, Event
    >>> plant = Automaton(["i", "w"], [Event("start", controllable=True), "done"],
    ...                   [("i", "start", "w"), ("w", "done", "i")], "i", ["i"])
    >>> never_done = Automaton(["i", "w"], plant.event_objects, [("i", "start", "w")],
    ...                        "i", ["i", "w"])
    >>> c = controllability(plant, never_done)
    >>> c.holds, c.string, c.event
    (False, ('start',), 'done')
    """
    sp, _ = align_spec(plant, spec)
    stop, first = _bad_rule(plant, sp)
    ex = explore([plant, sp], plant.event_objects, stop=stop)
    bad = np.flatnonzero(ex.stopped)
    if bad.size == 0:
        return Controllability(True)
    h = build_composition([plant, sp], ex, f"{plant.name}||{spec.name}", plant.event_objects)
    paths = shortest_paths(h)
    q = int(bad[np.argmin(paths.rank[bad])])
    u = int(first(ex.digits[q:q + 1])[0])
    return Controllability(False, paths.names(q), plant.events[u], h.states[q])


def is_controllable(plant: Automaton, spec: Automaton) -> bool:
    return controllability(plant, spec).holds


def is_nonblocking(aut: Automaton | Sequence[Automaton]) -> bool:
    """Every reachable state can reach a marked state.  Given several automata, of their
    parallel composition — decided compositionally, without building the product
    (:func:`des_auv.algorithms.modular.modular_nonblocking`)."""
    from .reach import blocking_states

    if not isinstance(aut, Automaton):
        from .modular import is_nonblocking_modular

        return is_nonblocking_modular(list(aut))
    return blocking_states(aut, 0)[0] == 0


@dataclass
class SynthesisTrace:
    """How supcon decided, state by state of the explored product plant ‖ spec: the
    evidence of supremality a certificate carries (see des_auv.certificate).

    ``digits[i]`` = (plant state, spec state) of product state i; ``cause[i]`` = -1 kept,
    an uncontrollable event index (the plant allows it, the spec or an earlier removal
    refuses it) or E = n_events (blocking: nothing marked reachable among the states left);
    ``stage[i]`` = when it was removed (0: at exploration; 2t-1: blocking in round t, 2t:
    uncontrollable in round t); ``kept`` = the supervisor's states (alive and reachable),
    in the supervisor's order."""

    spec: Automaton  # the spec over the plant's alphabet (aligned)
    digits: npt.NDArray[np.int32]
    cause: npt.NDArray[np.int64]
    stage: npt.NDArray[np.int64]
    kept: npt.NDArray[np.int64]


@dataclass
class Synthesis:
    """The result of :func:`synthesize`: the supervisor and why states were removed."""

    supervisor: Automaton
    empty: bool
    product_states: int  # states of plant ‖ spec that were explored
    removed: dict[str, int] = field(default_factory=dict)  # cause -> number of states
    removed_examples: list[tuple[str, str]] = field(default_factory=list)  # (state, cause)
    iterations: int = 0
    notes: list[str] = field(default_factory=list)  # what was taken from the plant
    trace: SynthesisTrace | None = None  # the removals, for a certificate

    @property
    def reason(self) -> str:
        if not self.empty:
            return (f"supervisor with {self.supervisor.n_states} states "
                    f"({self.product_states} explored, "
                    f"{sum(self.removed.values())} removed)")
        causes = ", ".join(f"{n} for {c}" for c, n in sorted(self.removed.items()))
        if not causes:
            causes = "nothing is marked"
        return (f"the supervisor is empty: the initial state was removed ({causes}); no "
                f"controllable, nonblocking sublanguage of the specification exists")


def _coreachable_within(h: Automaton, alive: BoolArray) -> BoolArray:
    keep = alive[h.src] & alive[h.dst]
    back = restricted(h.src, h.dst, h.n_states, keep, reverse=True)
    return search_from(back, np.flatnonzero(h.marked_mask & alive).astype(np.int32),
                       h.n_states)


def make_uncontrollable(plant: Automaton, names: Sequence[str]) -> Automaton:
    """The plant with the events ``names`` uncontrollable (another partition of the same
    model: what supcon gives when the controller may refuse less)."""
    unknown = sorted(set(names) - set(plant.events))
    if unknown:
        raise DesError(f"{plant.name} has no event {unknown[0]!r}")
    chosen = set(names)
    return plant.with_changes(events=[
        Event(e.name, e.controllable and e.name not in chosen, e.observable, e.label,
              e.reason) for e in plant.event_objects])


def synthesize(plant: Automaton, spec: Automaton, *, examples: int = 20) -> Synthesis:
    """The supremal controllable nonblocking sublanguage of Lm(plant ‖ spec) (supcon).

    The supervisor is trim and its states are named ``plantstate.specstate``.  When it
    is empty (the empty automaton) the result says so, with the causes of the removals.

    >>> from des_auv import load_packaged as load
    >>> from des_auv.algorithms.patterns import pattern_spec
    >>> G = load("G")
    >>> syn = synthesize(G, pattern_spec(G.event_objects, ["s12", "s24", "s41"], 2))
    >>> syn.empty, syn.supervisor.n_states
    (False, 16)
    """
    sp, notes = align_spec(plant, spec)
    stop, first = _bad_rule(plant, sp)
    ex = explore([plant, sp], plant.event_objects, stop=stop)
    n = ex.digits.shape[0]
    h = build_composition([plant, sp], ex, f"supcon({plant.name},{spec.name})",
                          plant.event_objects)
    cause = np.full(n, -1, dtype=np.int64)  # -1 kept; 0..E-1 uncontrollable event; E blocking
    E = plant.n_events
    bad = np.flatnonzero(ex.stopped)
    cause[bad] = first(ex.digits[bad])
    stage = np.full(n, -1, dtype=np.int64)
    stage[bad] = 0
    alive = ~ex.stopped
    unc_edge = ~plant.controllable_mask[h.ev]
    iterations = 0
    while n:
        iterations += 1
        co = _coreachable_within(h, alive)
        blocked = alive & ~co
        cause[blocked] = E
        stage[blocked] = 2 * iterations - 1
        alive &= co
        leak = unc_edge & alive[h.src] & ~alive[h.dst]
        if not leak.any():
            break
        idx = h.src[leak]
        # The first leaking uncontrollable event of each state names the cause.
        uniq, first_at = np.unique(idx, return_index=True)
        cause[uniq] = h.ev[leak][first_at]
        stage[uniq] = 2 * iterations
        alive[uniq] = False
    removed: dict[str, int] = {}
    kinds, counts = np.unique(cause[cause >= 0], return_counts=True)
    for c, k in zip(kinds.tolist(), counts.tolist(), strict=True):
        label = "blocking" if c == E else f"uncontrollable {plant.events[c]}"
        removed[label] = k
    gone = np.flatnonzero(cause >= 0)[:examples]
    ex_list = [(h.states[int(q)], "blocking" if cause[q] == E
                else f"uncontrollable {plant.events[int(cause[q])]}") for q in gone]
    if n == 0 or not alive[0]:
        trace = SynthesisTrace(sp, ex.digits, cause, stage, np.zeros(0, dtype=np.int64))
        return Synthesis(Automaton.empty(plant.event_objects, h.name), True, n, removed,
                         ex_list, iterations, notes, trace)
    graph = restricted(h.src, h.dst, n, alive[h.src] & alive[h.dst])
    reach = search_from(graph, np.array([0], dtype=np.int32), n)
    sup = subautomaton(h, alive & reach)
    trace = SynthesisTrace(sp, ex.digits, cause, stage, np.flatnonzero(alive & reach))
    return Synthesis(sup, False, n, removed, ex_list, iterations, notes, trace)


def supcon(plant: Automaton, spec: Automaton) -> Automaton:
    """The supremal controllable nonblocking supervisor (trim); see :func:`synthesize`.

    An empty result is the empty automaton (no states); :func:`synthesize` says why.
    """
    return synthesize(plant, spec).supervisor

