"""What a diagram draws in colour, built from a check's witnesses.

``--highlight`` takes ``livelock`` (the first livelock's lasso), ``livelock=N``,
``blocking`` (the blocking states with their shortest strings) or ``cycle=e1,e2,…`` (a
reachable cycle with those events, and a shortest way to it).  The first two read a
:class:`~des_auv.check.CheckReport` — the same verdicts ``des-auv check`` prints — and
the third searches the cycles of the automaton.
"""

from __future__ import annotations

from collections.abc import Sequence

from .algorithms.cycles import simple_cycles
from .algorithms.reach import reachable_mask, shortest_paths
from .automaton import Automaton, require_deterministic
from .check import CheckReport
from .errors import DesError, UsageError
from .io.dot import Highlight
from .report import format_string

__all__ = ["Highlight", "highlight_from", "highlight_livelock", "highlight_blocking",
           "highlight_cycle", "needs_report"]


def _transition_id(aut: Automaton, src: int, ev: int, dst: int | None = None) -> int:
    """The index of the transition (src, ev[, dst]) in the automaton's arrays."""
    lo, hi = int(aut.indptr[src]), int(aut.indptr[src + 1])
    for t in range(lo, hi):
        if int(aut.ev[t]) == ev and (dst is None or int(aut.dst[t]) == dst):
            return t
    raise ValueError("no such transition")


def _path_ids(aut: Automaton, start: int, events: Sequence[int],
              states: Sequence[int] | None = None) -> tuple[list[int], list[int]]:
    """Transition ids of a run from ``start`` on ``events`` (along ``states`` when
    given, for a nondeterministic automaton)."""
    ids, seq = [], [start]
    q = start
    for i, e in enumerate(events):
        t = _transition_id(aut, q, e, None if states is None else states[i + 1])
        ids.append(t)
        q = int(aut.dst[t])
        seq.append(q)
    return ids, seq


def _prefix_ids(aut: Automaton, target: int) -> tuple[list[int], list[int]]:
    """Transition ids and events of a shortest run from an initial state to ``target``."""
    paths = shortest_paths(aut)
    states = paths.state_path(target)
    events = paths.event_path(target)
    ids, _ = _path_ids(aut, states[0], events, states)
    return ids, events


def highlight_livelock(rep: CheckReport, n: int = 1) -> Highlight:
    """The n-th livelock's lasso: prefix and cycle."""
    aut = rep.automaton
    lv = rep.livelock.livelocks
    if not lv:
        raise DesError(f"{aut.name}: no livelock to highlight")
    if not 1 <= n <= len(lv):
        raise UsageError(f"--highlight livelock={n}: there are {len(lv)} livelocks")
    lasso = lv[n - 1]
    pre_ids, _ = _prefix_ids(aut, lasso.cycle.states[0])
    cyc = lasso.cycle
    cyc_ids, cyc_states = _path_ids(aut, cyc.states[0], cyc.events,
                                    [*cyc.states, cyc.states[0]])
    pre = [aut.events[e] for e in lasso.prefix]
    cyc_names = [aut.events[e] for e in lasso.cycle.events]
    cap = f"livelock {n}: {format_string(aut, pre)} · ({format_string(aut, cyc_names)})^ω"
    return Highlight(set(pre_ids) | set(cyc_ids), set(cyc_states), cap)


def highlight_blocking(rep: CheckReport) -> Highlight:
    """The blocking states and the shortest strings that reach them."""
    aut = rep.automaton
    if not rep.blocking:
        raise DesError(f"{aut.name}: no blocking state to highlight")
    hl = Highlight(caption=f"{rep.blocking_count} blocking state(s)")
    for w in rep.blocking:
        ids, _ = _prefix_ids(aut, aut.state_index(w.state))
        hl.transitions.update(ids)
        hl.states.add(aut.state_index(w.state))
    return hl


def highlight_cycle(aut: Automaton, want: Sequence[str]) -> Highlight:
    """A reachable cycle whose events are ``want`` (in order), and a shortest way to it."""
    unknown = [e for e in want if e not in set(aut.events)]
    if unknown or not want:
        raise UsageError(f"--highlight cycle=…: {unknown or 'no events'} "
                         f"{'are not events of ' + aut.name if unknown else 'given'}")
    require_deterministic(aut, "find a cycle by its events")
    wi = [aut.event_index(e) for e in want]
    paths = shortest_paths(aut)
    for c in simple_cycles(aut, node_mask=reachable_mask(aut), length_bound=len(wi)):
        for r in range(len(c.states)):
            rc = c.rotated_to(c.states[r])
            q, ok = rc.states[0], True
            for e in wi:
                nxt = aut.step(q, e)
                if nxt is None:
                    ok = False
                    break
                q = nxt
            if ok and q == rc.states[0] and paths.reachable(q):
                cyc_ids, cyc_states = _path_ids(aut, q, wi)
                pre_ids, pre = _prefix_ids(aut, q)
                return Highlight(set(pre_ids) | set(cyc_ids), set(cyc_states),
                                 f"cycle ({format_string(aut, want)})^ω after "
                                 f"{format_string(aut, [aut.events[e] for e in pre])}")
    raise DesError(f"{aut.name}: no reachable cycle with the events {','.join(want)}")


def needs_report(spec: str) -> bool:
    """Whether a ``--highlight`` value is drawn from a check report."""
    return spec.partition("=")[0] in ("livelock", "blocking")


def highlight_from(source: CheckReport | Automaton, spec: str) -> Highlight:
    """A ``--highlight`` value: ``livelock``, ``livelock=N``, ``blocking`` (from a
    :class:`CheckReport`) or ``cycle=E1,E2,…`` (from an automaton or a report)."""
    kind, _, arg = spec.partition("=")
    if kind in ("livelock", "blocking"):
        if not isinstance(source, CheckReport):
            raise TypeError("livelock and blocking highlights are drawn from a CheckReport")
        if kind == "blocking":
            return highlight_blocking(source)
        try:
            n = int(arg) if arg else 1
        except ValueError:
            raise UsageError(f"--highlight livelock=N needs a number, not {arg!r}") from None
        return highlight_livelock(source, n)
    if kind == "cycle":
        aut = source.automaton if isinstance(source, CheckReport) else source
        return highlight_cycle(aut, [x.strip() for x in arg.split(",") if x.strip()])
    raise UsageError(f"--highlight takes livelock, livelock=N, blocking or cycle=E1,E2,…; "
                     f"not {spec!r}")
