"""``check``: every structural property of one automaton, each verdict with its witness.

Reachability, coaccessibility, blocking and deadlock states (Cassandras & Lafortune
2008, §2.2.5), determinism, strongly connected components, and livelocks as
non-progress cycles (see :mod:`des_auv.algorithms.cycles`).  The automaton is ``ok``
when it has no blocking state, no deadlock and no livelock.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _accel
from .algorithms.cycles import (
    DEFAULT_BUDGET,
    DEFAULT_MAX_CYCLES,
    LivelockReport,
    livelocks,
    nontrivial_sccs,
)
from .algorithms.reach import (
    Witness,
    blocking_states,
    coreachable_mask,
    deadlock_states,
    reachable_mask,
)
from .automaton import Automaton, LazyNames, Progress, nondeterminism
from .errors import UsageError

__all__ = ["CheckReport", "ReportVerdict", "check", "parse_progress", "DEFAULT_WITNESSES"]

DEFAULT_WITNESSES = 100


def parse_progress(aut: Automaton, names: Iterable[str] | Progress | None) -> Progress | None:
    """Turn a list of event and/or state names into a :class:`Progress` declaration.

    A name that is both an event and a state is ambiguous: write ``event:NAME`` or
    ``state:NAME``.  ``None`` keeps what the automaton declares.
    """
    if names is None or isinstance(names, Progress):
        return names
    evs: set[str] = set()
    sts: set[str] = set()
    evnames = set(aut.events)
    for raw in names:
        nm = raw.strip()
        if not nm:
            continue
        kind, _, rest = nm.partition(":")
        if rest and kind in ("event", "state"):
            nm = rest
        else:
            kind = ""
        is_ev = nm in evnames
        is_st = aut.has_state(nm)
        if kind == "event" and not is_ev:
            raise UsageError(f"progress: {nm!r} is not an event of {aut.name or 'the automaton'}")
        if kind == "state" and not is_st:
            raise UsageError(f"progress: {nm!r} is not a state of {aut.name or 'the automaton'}")
        if not kind:
            if is_ev and is_st:
                raise UsageError(f"progress: {nm!r} is both an event and a state; "
                                 f"write event:{nm} or state:{nm}")
            if not (is_ev or is_st):
                raise UsageError(f"progress: {nm!r} is neither an event nor a state of "
                                 f"{aut.name or 'the automaton'}")
            kind = "event" if is_ev else "state"
        (evs if kind == "event" else sts).add(nm)
    return Progress(frozenset(evs), frozenset(sts))


class ReportVerdict:
    """What a report whose verdict is ``ok`` answers too (docs/conventions.md): ``holds``,
    and truthiness — exactly when it holds.  CheckReport and VerifyReport."""

    @property
    def ok(self) -> bool:
        raise NotImplementedError

    @property
    def holds(self) -> bool:
        """The verdict (docs/conventions.md: every report has ``holds`` and is truthy
        exactly when it holds)."""
        return self.ok

    def __bool__(self) -> bool:
        return self.ok


@dataclass(frozen=True)
class CheckReport(ReportVerdict):
    """What :func:`check` found.  ``to_json()`` is the CLI's ``--json`` object."""

    automaton: Automaton
    reachable: int
    unreachable: list[str]
    coaccessible: int
    blocking_count: int
    blocking: list[Witness]
    deadlock_count: int
    deadlocks: list[Witness]
    sccs: list[list[str]]
    livelock: LivelockReport
    progress: Progress | None  # effective declaration (None: marked states count)

    @property
    def ok(self) -> bool:
        return self.blocking_count == 0 and self.deadlock_count == 0 and not self.livelock.found

    @property
    def failures(self) -> list[str]:
        out = []
        if self.blocking_count:
            out.append("blocking")
        if self.deadlock_count:
            out.append("deadlock")
        if self.livelock.found:
            out.append("livelock")
        return out

    def to_json(self) -> dict[str, Any]:
        a = self.automaton
        lv = self.livelock
        prog: dict[str, Any] = {"source": lv.progress_source}
        if self.progress is not None:
            prog["events"] = sorted(self.progress.events)
            prog["states"] = sorted(self.progress.states)
        else:
            prog["states"] = sorted(a.marked)
            prog["events"] = []
        return {
            "automaton": a.name,
            "ok": self.ok,
            "failures": self.failures,
            "states": a.n_states,
            "events": a.n_events,
            "transitions": a.n_transitions,
            "initial": a.initial,
            "marked": [s for s in a.states if s in a.marked] if a.n_states <= 10000
            else int(a.marked_mask.sum()),
            "deterministic": a.deterministic,
            "nondeterminism": None if a.deterministic else nondeterminism(a),
            "reachable": self.reachable,
            "unreachable": self.unreachable,
            "coaccessible": self.coaccessible,
            "trim": not self.unreachable and self.coaccessible == a.n_states,
            "blocking": [w.to_json() for w in self.blocking],
            "blocking_count": self.blocking_count,
            "deadlocks": [w.to_json() for w in self.deadlocks],
            "deadlock_count": self.deadlock_count,
            "sccs": self.sccs,
            "progress": prog,
            "livelocks": [lk.to_json(a) for lk in lv.livelocks],
            "livelock_regions": len(lv.regions),
            "livelock_enumeration": {"complete": lv.complete, "bound": lv.bound},
            "cycles_not_counted": {
                "count": lv.excluded_cycles,
                "complete": lv.excluded_complete,
                "bound": lv.excluded_bound,
                "reason": ("they pass a marked state" if self.progress is None
                           else "they take a progress event or visit a progress state"),
            },
        }


def check(
    automaton: Automaton,
    progress: Iterable[str] | Progress | None = None,
    *,
    max_witnesses: int | None = DEFAULT_WITNESSES,
    max_cycles: int | None = DEFAULT_MAX_CYCLES,
    budget: int | None = DEFAULT_BUDGET,
) -> CheckReport:
    """Check reachability, blocking, deadlock, SCCs and livelocks of ``automaton``.

    ``progress``: event and/or state names (or a :class:`Progress`) that count as
    progress; ``None`` means what the spec declares, and where it declares nothing,
    visiting a marked state counts.  ``max_witnesses`` caps the listed blocking and
    deadlock states (the counts are always exact); ``max_cycles`` and ``budget`` bound
    the enumeration of elementary cycles (livelock *existence* is always decided).

    >>> from des_auv import load_packaged as load
    >>> rep = check(load("G"))
    >>> rep.ok, rep.failures, rep.blocking_count, rep.deadlock_count
    (False, ['livelock'], 0, 0)
    >>> check(load("Gc"), progress=["sg"]).failures
    ['livelock']
    >>> check(load("F")).failures  # F alone may plan, fail and reverse for ever
    ['livelock']
    """
    a = automaton
    prog = parse_progress(a, progress)
    effective = prog if prog is not None else a.progress
    reach = reachable_mask(a)
    co = coreachable_mask(a)
    unreachable = [a.states[i] for i in np.flatnonzero(~reach).tolist()]
    nb, blocking = blocking_states(a, max_witnesses)
    nd, deadlocks = deadlock_states(a, max_witnesses)
    # the reachable part's SCCs (a thread where they run compiled) while livelocks finds
    # its own: each is a depth-first search bound by memory latency
    reachable_sccs = _accel.background(a.n_transitions, lambda: nontrivial_sccs(a, None, reach))
    lv = livelocks(a, prog, max_cycles=max_cycles, budget=budget,
                   reachable_sccs=reachable_sccs)
    comps = reachable_sccs()
    sn = a.states
    if isinstance(sn, LazyNames):  # e.g. a large file's names: all made at once
        sn = sn.for_many(sum(int(c.size) for c in comps))
    sccs = [[sn[q] for q in c.tolist()] for c in comps]
    return CheckReport(
        automaton=a,
        reachable=int(reach.sum()),
        unreachable=unreachable,
        coaccessible=int((co & reach).sum()),
        blocking_count=nb,
        blocking=blocking,
        deadlock_count=nd,
        deadlocks=deadlocks,
        sccs=sccs,
        livelock=lv,
        progress=effective,
    )
