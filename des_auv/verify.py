"""``verify``: the supervisor M on its plant, property by property, each with a witness.

On the closed loop M/Gc (:func:`des_auv.supervisor.closed_loop`):

1. **admissible** — no reachable loop state disables an uncontrollable event that the
   plant allows there: the loop's language is controllable with respect to the plant's
   (Ramadge & Wonham 1987).  Witness: a shortest string and the disabled event.
2. **nonblocking** — from every reachable loop state a marked state can be reached.
   Witness: a shortest string to a blocking state.
3. **deadlock_free** — no reachable unmarked loop state has nothing enabled.
4. **livelock_bounded** — no run holds pattern^(k+1) without an intervention: the
   product with a KMP monitor of pattern^(k+1) whose count the interventions restart
   (:mod:`des_auv.algorithms.patterns`).  Witness: a shortest such string.
5. **reset** — every entry into F's reset state finds the plant back at its initial state
   and every pattern detector cleared (awake, nothing counted), and every reset event
   returns F to its initial state.  Witness: a shortest string to a violation.  (A
   counter — the intervention budget — is meant to carry over a reset.)
6. **interventions_bounded** — no cycle of the loop takes one of the supervisor's
   interventions without a progress event: the strongly connected components of the
   loop without its progress transitions (Tarjan 1972, scipy) hold no intervention.
   Progress is what the spec declares (``interventions_bounded.progress``, else the
   plant's progress events) less the supervisor's own moves — a controllable event or
   one of F's: a supervisor cannot count its own orders as progress.  Witness: a lasso,
   a shortest prefix to the intervention and a cycle back to it.

7. **transparent** — while M is idle it changes nothing: every string of the reference
   (``transparent.reference``, G for M/Gc; the plant when none is declared) is allowed by
   the closed loop until an intervention is enabled — M taking over is the other
   properties' business.  Breadth-first over (reference state, loop state) pairs; the
   loop's events outside the reference (a sensor's alarm, Σg, the detectors'
   bookkeeping) move the loop alone.  Witness: a shortest string of the reference that
   the loop refuses, and the event refused.

8. **maximal** (with a specification only) — the loop, projected on the plant's events,
   allows every string that supcon(plant, spec) allows: nothing a supervisor for the
   same specification could allow is withheld.  Witness: a shortest string of supcon the
   loop refuses.  (Said beside it: whether the loop allows more than supcon.)

Without a supervisor the plant itself is checked, with the pattern and bound given;
admissible and reset then hold trivially.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.sparse import csgraph

from .algorithms._graph import restricted
from .algorithms.compose import component_states, parallel
from .algorithms.control import first_refused_uncontrollable
from .algorithms.patterns import pattern_monitor
from .algorithms.reach import blocking_states, deadlock_states, shortest_paths
from .automaton import Automaton
from .check import ReportVerdict
from .supervisor import SupervisorSpec, closed_loop

__all__ = ["PropertyResult", "VerifyReport", "verify", "PROPERTY_NAMES"]

PROPERTY_NAMES = ("admissible", "nonblocking", "deadlock_free", "livelock_bounded", "reset",
                  "interventions_bounded", "transparent")


@dataclass(frozen=True)
class PropertyResult:
    holds: bool
    witness: tuple[str, ...] = ()
    detail: str = ""
    state: str | None = None
    lasso: tuple[tuple[str, ...], tuple[str, ...]] | None = None  # (prefix, cycle)
    # what a certificate needs beyond the verdict (des_auv.certificate): the invariant a
    # holding property rests on, or the loop's own run to a witness
    evidence: Any = field(default=None, compare=False, repr=False)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"holds": self.holds, "witness": list(self.witness)}
        if self.lasso is not None:
            out["lasso"] = {"prefix": list(self.lasso[0]), "cycle": list(self.lasso[1])}
        if self.detail:
            out["detail"] = self.detail
        if self.state is not None:
            out["state"] = self.state
        return out


@dataclass
class VerifyReport(ReportVerdict):
    subject: Automaton  # the closed loop, or the plant alone
    properties: dict[str, PropertyResult] = field(default_factory=dict)
    supervised: bool = True
    plant: Automaton | None = None

    @property
    def ok(self) -> bool:
        return all(p.holds for p in self.properties.values())

    def to_json(self) -> dict[str, Any]:
        return {"ok": self.ok, "subject": self.subject.name,
                "states": self.subject.n_states, "transitions": self.subject.n_transitions,
                "properties": {k: v.to_json() for k, v in self.properties.items()}}


def _admissible(plant: Automaton, loop: Automaton) -> PropertyResult:
    _, digits = component_states(loop)
    col = np.array([loop.event_index(e) for e in plant.events], dtype=np.int64)
    ltab = loop.delta_table()
    # The same rule that makes a state bad in supcon: an uncontrollable event the plant
    # enables at the loop state's plant component and the loop does not.
    first = first_refused_uncontrollable(plant, digits[:, 0],
                                         lambda u: ltab[:, col[u]] >= 0)
    paths = shortest_paths(loop)
    bad = np.flatnonzero((first >= 0) & (paths.rank >= 0))
    if bad.size == 0:
        return PropertyResult(True)
    qw = int(bad[np.argmin(paths.rank[bad])])
    u = int(first[qw])
    return PropertyResult(False, (*paths.names(qw), plant.events[u]),
                          f"the supervisor disables the uncontrollable {plant.events[u]}",
                          loop.states[qw])


def _livelock(subject: Automaton, pattern: Sequence[str], bound: int,
              interventions: Sequence[str], plant_events: Sequence[str],
              interleaved: Sequence[str] = ()) -> PropertyResult:
    # The supervisor's own bookkeeping events (not the plant's, not interventions) do not
    # break a repetition: the pattern is read in the plant's events.
    plant_set, iv = set(plant_events), set(interventions)
    internal = [e for e in subject.events if e not in plant_set and e not in iv]
    mon = pattern_monitor(subject.event_objects, pattern, bound + 1, interventions,
                          internal, name="monitor", interleaved=interleaved)
    prod = parallel(subject, mon)
    _, digits = component_states(prod)
    bad = np.flatnonzero(digits[:, 1] == mon.state_index("matched"))
    label = " ".join(subject.event(p).label or p for p in pattern)
    if interleaved:
        label += ", " + " ".join(subject.event(p).label or p for p in interleaved) + \
            " between"
    if bad.size == 0:
        mnames = mon.states
        inv = [[int(q), mnames[int(m)]] for q, m in digits.tolist()]
        return PropertyResult(True, (), f"no run holds ({label})^{bound + 1} without an "
                                        f"intervention",
                              evidence={"invariant": inv, "monitor_states": list(mnames)})
    paths = shortest_paths(prod)
    q = int(bad[np.argmin(paths.rank[bad])])
    return PropertyResult(False, paths.names(q), f"({label})^{bound + 1} with no intervention",
                          prod.states[q].rsplit(".", 1)[0])


def _reset(plant: Automaton, loop: Automaton, sup: SupervisorSpec) -> PropertyResult:
    F = sup.automaton
    names, digits = component_states(loop)
    fcol, ndet = 1, len(names) - 2
    # F's reset states: those the reset event leaves.
    reset_states = {F.state_index(s) for s, e, d in F.transitions if e == sup.reset_event}
    comp_names = loop.states.component_names  # type: ignore[attr-defined]

    def det_state(q: int, j: int) -> str:
        return str(comp_names[2 + j][digits[q, 2 + j]])

    paths = shortest_paths(loop)
    bad: list[tuple[int, int, str]] = []  # (rank, transition, why)
    fsrc, fdst = digits[loop.src, fcol], digits[loop.dst, fcol]
    for t in np.flatnonzero(~np.isin(fsrc, list(reset_states)) &
                            np.isin(fdst, list(reset_states))).tolist():
        d = int(loop.dst[t])
        if digits[d, 0] != plant.initial_index:
            bad.append((int(paths.rank[loop.src[t]]), t,
                        f"F enters its reset state with {plant.name} at "
                        f"{plant.states[digits[d, 0]]}, not {plant.initial}"))
        for j in range(ndet):
            det = sup.detectors.get(names[2 + j])
            if det is not None and det.is_counter:
                continue  # the budget carries over a reset, by design
            if det_state(d, j) != f"{names[2 + j]}0":
                bad.append((int(paths.rank[loop.src[t]]), t,
                            f"F enters its reset state with detector {names[2 + j]} at "
                            f"{det_state(d, j)}, not cleared"))
    if sup.reset_event:
        from .supervisor import loop_event

        # a reset raised by a plant event is that event in the loop (F moves with it)
        rid = loop.event_index(loop_event(sup, sup.reset_event))
        for t in np.flatnonzero(loop.ev == rid).tolist():
            d = int(loop.dst[t])
            if digits[d, fcol] != F.initial_index:
                bad.append((int(paths.rank[loop.src[t]]), t,
                            f"{sup.reset_event} leaves F at {F.states[digits[d, fcol]]}"))
    if not bad:
        rl = F.event(sup.reset_event).label or sup.reset_event if sup.reset_event else "-"
        return PropertyResult(True, (), f"entering reset finds {plant.name} at "
                                        f"{plant.initial} and the detectors cleared; {rl} "
                                        f"returns F to {F.initial}")
    _, t, why = min(bad)
    return PropertyResult(False, (*paths.names(int(loop.src[t])), loop.events[loop.ev[t]]),
                          why, loop.states[int(loop.dst[t])])


def _path_events(aut: Automaton, keep: npt.NDArray[np.bool_], g: Any, a: int, b: int
                 ) -> tuple[str, ...]:
    """The events of a shortest path a → b over the kept transitions (b reachable)."""
    if a == b:
        return ()
    _, pred = csgraph.breadth_first_order(g, a, directed=True, return_predecessors=True)
    states = [b]
    while states[-1] != a:
        states.append(int(pred[states[-1]]))
    states.reverse()
    out = []
    for u, v in zip(states, states[1:], strict=False):
        t = np.flatnonzero(keep & (aut.src == u) & (aut.dst == v))[0]
        out.append(aut.events[aut.ev[t]])
    return tuple(out)


def _interventions_bounded(plant: Automaton, loop: Automaton, sup: SupervisorSpec
                           ) -> PropertyResult:
    from .supervisor import loop_event

    F = sup.automaton
    counted = [e for e in dict.fromkeys(loop_event(sup, e) for e in sup.bounded_count)
               if e in loop.events]
    declared = sup.bounded_progress if sup.bounded_progress is not None else (
        sorted(plant.progress.events) if plant.progress is not None else [])
    own = [e for e in declared if e in F.events or
           (e in plant.events and plant.event(e).controllable)]
    progress = [e for e in declared if e not in own and e in loop.events]
    note = ""
    if own:
        note = "; not progress: " + ", ".join(
            f"{(plant.event(e).label if e in plant.events else F.event(e).label) or e} "
            f"(the supervisor's own)" for e in own)
    def label(e: str) -> str:  # σm32 for Σ0f: the F event the spec names
        fe = [x for x in sup.bounded_count if loop_event(sup, x) == e and x != e]
        lb = loop.event(e).label or e
        return f"{F.event(fe[0]).label or fe[0]} ({lb})" if fe else lb

    labels = ", ".join(label(e) for e in counted)
    keep = ~np.isin(loop.ev, [loop.event_index(e) for e in progress])
    g = restricted(loop.src, loop.dst, loop.n_states, keep)
    _, comp = csgraph.connected_components(g, directed=True, connection="strong")
    cidx = [loop.event_index(e) for e in counted]
    paths = shortest_paths(loop)
    inside = keep & (comp[loop.src] == comp[loop.dst]) & np.isin(loop.ev, cidx) & \
        (paths.rank[loop.src] >= 0)
    if not inside.any():
        shown = " ".join(loop.event(e).label or e for e in progress) or "nothing"
        return PropertyResult(True, (), f"no cycle takes {labels or 'an intervention'} "
                                        f"without progress ({shown}){note}",
                              evidence={"counted": counted, "progress": progress,
                                        "keep": keep})
    cand = np.flatnonzero(inside)
    t = int(cand[np.argmin(paths.rank[loop.src[cand]])])
    prefix = paths.names(int(loop.src[t]))
    cycle = (loop.events[loop.ev[t]], *_path_events(loop, keep, g, int(loop.dst[t]),
                                                    int(loop.src[t])))
    named = " ".join(loop.event(e).label or e for e in progress) or "progress event"
    return PropertyResult(False, (*prefix, "(", *cycle, ")ω"),
                          f"the supervisor intervenes for ever without progress: "
                          f"{label(loop.events[loop.ev[t]])} on a cycle with no {named}"
                          f"{note}",
                          loop.states[int(loop.src[t])], lasso=(prefix, cycle))


def _transparent(plant: Automaton, loop: Automaton, sup: SupervisorSpec,
                 reference: Automaton) -> PropertyResult:
    from collections import deque

    from .errors import DesError

    missing = [e for e in reference.events if e not in loop.events]
    if missing:
        raise DesError(f"{sup.where('transparent')}transparent: the reference "
                       f"{reference.name} has event {missing[0]!r}, which the closed loop "
                       f"does not know")
    rtab, ltab = reference.delta_table(), loop.delta_table()
    r_ev = np.array([loop.event_index(e) for e in reference.events], dtype=np.int64)
    iv = [loop.event_index(e) for e in sup.interventions if e in loop.events]
    in_ref = np.zeros(loop.n_events, dtype=bool)
    in_ref[r_ev] = True
    alone = np.flatnonzero(~in_ref & ~np.isin(np.arange(loop.n_events), iv))
    # M takes over where a detector's alarm is pending (urgent: it withholds every
    # controllable event until F takes it); a sensor's alarm may come at any time and is
    # an event of the loop alone, so it is explored, not assumed
    names, digits = component_states(loop)
    comp_names = loop.states.component_names  # type: ignore[attr-defined]
    taking_over = np.zeros(loop.n_states, dtype=bool)
    for j, n in enumerate(names):
        if n in sup.detectors and f"{n}!" in comp_names[j]:
            taking_over |= digits[:, j] == list(comp_names[j]).index(f"{n}!")
    start = (reference.initial_index, loop.initial_index)
    parent: dict[tuple[int, int], tuple[tuple[int, int], int] | None] = {start: None}
    todo = deque([start])
    while todo:
        r, q = todo.popleft()
        if taking_over[q]:
            continue  # M is taking over here: not idle any more
        nxt: list[tuple[tuple[int, int], int]] = []
        for k, le in enumerate(r_ev.tolist()):
            r2 = int(rtab[r, k])
            if r2 < 0:
                continue
            q2 = int(ltab[q, le])
            if q2 < 0:
                word: list[str] = []  # the reference's events
                run: list[str] = []  # the loop's, the loop-alone moves included
                node: tuple[int, int] | None = (r, q)
                while node is not None and parent[node] is not None:
                    prev, e = parent[node]  # type: ignore[misc]
                    run.append(loop.events[e if e >= 0 else -1 - e])
                    if e >= 0:
                        word.append(loop.events[e])
                    node = prev
                ev = reference.events[k]
                why = ("the plant cannot" if ev in plant.events and
                       plant.delta_table()[int(digits[q, 0]), plant.event_index(ev)] < 0
                       else "disabled by the supervisor")
                return PropertyResult(
                    False, (*reversed(word), ev),
                    f"while idle the supervisor refuses {loop.event(ev).label or ev} after a "
                    f"string of {reference.name} ({why})", loop.states[q],
                    evidence={"loop_run": list(reversed(run)), "refused": ev})
            nxt.append(((r2, q2), le))
        for le in alone.tolist():
            q2 = int(ltab[q, le])
            if q2 >= 0:
                nxt.append(((r, q2), -1 - le))
        for node, e in nxt:
            if node not in parent:
                parent[node] = ((r, q), e)
                todo.append(node)
    return PropertyResult(True, (), f"until M takes over (a detector's alarm) the loop "
                                    f"allows every string of {reference.name} "
                                    f"({len(parent)} pairs)",
                          evidence={"pairs": [[reference.states[r], loop.states[q]]
                                              for r, q in parent]})


def _maximal(plant: Automaton, loop: Automaton, spec: Automaton) -> PropertyResult:
    """L(supcon(plant, spec)) ⊆ P(L(loop)): the supervisor allows everything the supremal
    controllable nonblocking supervisor for ``spec`` allows (Wonham & Ramadge 1987)."""
    from .algorithms.control import synthesize
    from .algorithms.language import language_included, project

    syn = synthesize(plant, spec)
    sup = syn.supervisor
    seen = project(loop, plant.events, name=f"P({loop.name})")
    more = language_included(sup, seen, marked=False)
    within = language_included(seen, sup, marked=False)
    side = ("nothing beyond it" if within.holds else "more than it too, e.g. " + " ".join(
        plant.event(e).label or e for e in within.counterexample or ()))
    if more.holds:
        return PropertyResult(True, (), f"the loop allows every string supcon({plant.name}, "
                                        f"{spec.name}) allows ({sup.n_states} states), and "
                                        f"{side}", evidence={"synthesis": syn})
    w = tuple(more.counterexample or ())
    return PropertyResult(False, w, f"supcon({plant.name}, {spec.name}) allows "
                                    f"{plant.event(w[-1]).label or w[-1]} there and the "
                                    f"supervisor does not; the loop allows {side}", None,
                          evidence={"synthesis": syn})


def verify(plant: Automaton, supervisor: SupervisorSpec | None = None, *,
           pattern: Sequence[str] | None = None, bound: int | None = None,
           maximal: Automaton | None = None) -> VerifyReport:
    """Verify ``supervisor`` on ``plant`` (or the plant alone), property by property.

    ``pattern`` and ``bound`` override the supervisor's livelock declaration; without a
    supervisor they are required.  ``maximal`` (a specification) adds the property
    *maximal*: the loop allows everything supcon(plant, spec) allows.

    >>> from des_auv import load_packaged as load, load_supervisor
    >>> from des_auv.resources import packaged_spec
    >>> rep = verify(load("Gc"), load_supervisor(packaged_spec("M")))
    >>> rep.ok, list(rep.properties)[:3]
    (True, ['admissible', 'nonblocking', 'deadlock_free'])
    >>> verify(load("G"), pattern=["s12", "s24", "s41"], bound=2).ok
    False
    """
    if supervisor is None:
        if pattern is None or bound is None:
            from .errors import UsageError

            raise UsageError("without a supervisor, give the pattern and the bound to check")
        subject = plant
        interventions: Sequence[str] = ()
        interleaved: Sequence[str] = ()
    else:
        subject = closed_loop(plant, supervisor)
        interleaved = supervisor.livelock_interleaved if pattern is None else ()
        pattern = tuple(pattern) if pattern is not None else supervisor.livelock_pattern
        bound = bound if bound is not None else supervisor.livelock_bound
        interventions = supervisor.interventions
    rep = VerifyReport(subject, supervised=supervisor is not None, plant=plant)
    if supervisor is None:
        rep.properties["admissible"] = PropertyResult(True, (), "no supervisor: nothing is "
                                                                "disabled")
    else:
        rep.properties["admissible"] = _admissible(plant, subject)
    nb, blk = blocking_states(subject, 1)
    rep.properties["nonblocking"] = (
        PropertyResult(True) if nb == 0 else
        PropertyResult(False, blk[0].path, f"{nb} blocking state(s)", blk[0].state))
    nd, dl = deadlock_states(subject, 1)
    rep.properties["deadlock_free"] = (
        PropertyResult(True) if nd == 0 else
        PropertyResult(False, dl[0].path, f"{nd} deadlock state(s)", dl[0].state))
    rep.properties["livelock_bounded"] = _livelock(subject, pattern, bound, interventions,
                                                   plant.events, interleaved)
    if supervisor is None:
        rep.properties["reset"] = PropertyResult(True, (), "no supervisor: nothing to reset")
        rep.properties["interventions_bounded"] = PropertyResult(
            True, (), "no supervisor: nothing intervenes")
        rep.properties["transparent"] = PropertyResult(True, (), "no supervisor: nothing "
                                                                 "is changed")
    else:
        rep.properties["reset"] = _reset(plant, subject, supervisor)
        rep.properties["interventions_bounded"] = _interventions_bounded(plant, subject,
                                                                         supervisor)
        from .errors import DesError
        from .io import load

        ref_path = supervisor.transparent_reference
        if ref_path is not None and not ref_path.is_file():
            raise DesError(f"{supervisor.where('transparent')}transparent: reference "
                           f"{ref_path} is not a file")
        ref = load(ref_path) if ref_path is not None else plant
        rep.properties["transparent"] = _transparent(plant, subject, supervisor, ref)
    if maximal is not None:
        rep.properties["maximal"] = _maximal(plant, subject, maximal)
    return rep
