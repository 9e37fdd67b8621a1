"""An implementation against its model: the driver that fires events at both and
compares them, the breadth-first cover search, and the shrinking of a disagreement.

The implementation is reached through an adapter — ``reset()``, ``fire(event) -> bool``
(False: refused), optionally ``state() -> str`` and ``enabled() -> set[str]``.  After
every event the driver compares acceptance, then the state, then the enabled set; a
refused event must leave the implementation where it was.  Any string decides whether the
two disagree (events both refuse are skipped over), so a failing string can be shrunk by
deleting events and replaying (Zeller & Hildebrandt, "Simplifying and isolating
failure-inducing input", IEEE TSE 28(2), 2002 — the one-event-at-a-time pass).

The cover search explores the model × the implementation's observations (its reported
state and enabled set) breadth-first from reset, every string replayed from reset: each
reachable pair once, every event of the alphabet tried there (refused ones in a row
without a reset, since a refusal must change nothing).  For an implementation whose
observations are its whole state — any correct one whose ``state()`` names the model's
state — the first disagreement it meets is a shortest one; it is the transition-tour
idea of conformance testing (Lee & Yannakakis, "Principles and methods of testing finite
state machines — a survey", Proc. IEEE 84(8), 1996) with the model as its guide.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, Protocol

from ..automaton import Automaton, require_deterministic

__all__ = ["Adapter", "ModelDisagreement", "Driver", "Mismatch", "cover", "CoverResult",
           "shrink"]


class Adapter(Protocol):
    """What :func:`des_auv.testing.model_test` drives; ``state()`` and ``enabled()`` are
    optional (a method that is absent is not compared)."""

    def reset(self) -> None: ...

    def fire(self, event: str) -> bool: ...


@dataclass(frozen=True)
class Mismatch:
    """Where the implementation and the model part: after ``events`` (the last one the
    event they disagree on, or the empty string for the state after reset)."""

    events: tuple[str, ...]
    kind: str  # "refused", "accepted", "state", "enabled", "raised"
    detail: str
    model_state: str
    implementation_state: str | None = None


class ModelDisagreement(AssertionError):
    """The implementation and the model disagree on the string ``events``."""

    def __init__(self, model: Automaton, mismatch: Mismatch, how: str = "") -> None:
        s = mismatch.events
        where = (f"after {' '.join(s)} ({len(s)} event{'s' if len(s) != 1 else ''})"
                 if s else "after reset, before any event")
        name = repr(model.name) if model.name else "the model"
        super().__init__(f"the implementation and {name} disagree {where}: "
                         f"{mismatch.detail}{how}")
        self.events = s
        self.kind = mismatch.kind
        self.model_state = mismatch.model_state
        self.implementation_state = mismatch.implementation_state
        self.mismatch = mismatch


class Driver:
    """Fires events at the model and the implementation in step and compares them."""

    def __init__(self, model: Automaton, adapter: Any, *, states: bool = True) -> None:
        require_deterministic(model, "test an implementation against it")
        if model.initial_index < 0:
            raise ValueError(f"{model.name or 'the model'} has no initial state: nothing "
                             f"to test an implementation against")
        for method in ("reset", "fire"):
            if not callable(getattr(adapter, method, None)):
                raise TypeError(f"the adapter {type(adapter).__name__} has no {method}() "
                                f"method: it needs reset() and fire(event) -> bool")
        self.model = model
        self.adapter = adapter
        self.has_state = states and callable(getattr(adapter, "state", None))
        self.has_enabled = callable(getattr(adapter, "enabled", None))
        self.delta = model.delta_table().tolist()
        self.index = {e: i for i, e in enumerate(model.events)}
        self.names = model.events
        self._state_names: dict[int, str] = {}
        self._enabled: dict[int, frozenset[str]] = {}
        self.fired = 0  # events fired at the implementation
        self.covered: set[tuple[int, int]] = set()  # model transitions exercised
        self.walks = 0  # random walks begun (model.py's state machine)

    def state_name(self, q: int) -> str:
        name = self._state_names.get(q)
        if name is None:
            name = self._state_names[q] = self.model.states[q]
        return name

    def enabled(self, q: int) -> frozenset[str]:
        got = self._enabled.get(q)
        if got is None:
            row = self.delta[q]
            got = self._enabled[q] = frozenset(
                self.names[e] for e in range(len(row)) if row[e] >= 0)
        return got

    def observe(self) -> tuple[str | None, frozenset[str] | None]:
        st = str(self.adapter.state()) if self.has_state else None
        en = frozenset(map(str, self.adapter.enabled())) if self.has_enabled else None
        return st, en

    def _compare(self, s: tuple[str, ...], q: int,
                 obs: tuple[str | None, frozenset[str] | None]) -> Mismatch | None:
        st, en = obs
        if st is not None and st != self.state_name(q):
            return Mismatch(s, "state", f"the model is in {self.state_name(q)!r}, the "
                            f"implementation reports {st!r}", self.state_name(q), st)
        if en is not None and en != self.enabled(q):
            want = self.enabled(q)
            parts = []
            if want - en:
                parts.append(f"the model enables {', '.join(sorted(want - en))}, the "
                             f"implementation does not")
            if en - want:
                parts.append(f"the implementation enables {', '.join(sorted(en - want))}, "
                             f"the model does not")
            return Mismatch(s, "enabled", f"in {self.state_name(q)!r} " + "; ".join(parts),
                            self.state_name(q), st)
        return None

    def start(self) -> tuple[int, Mismatch | None, tuple[Any, ...]]:
        """Reset; (the model's initial state, a mismatch there or None, the observation)."""
        q = self.model.initial_index
        try:
            self.adapter.reset()
            obs = self.observe()
        except Exception as exc:  # the implementation's own failure is a finding
            return q, Mismatch((), "raised", f"reset() raised {_exc(exc)}",
                               self.state_name(q)), (None, None)
        return q, self._compare((), q, obs), obs

    def fire(self, s: tuple[str, ...], q: int, event: str
             ) -> tuple[int, Mismatch | None, tuple[Any, ...]]:
        """Fire ``event`` after the string ``s`` that led the model to ``q``: (the model's
        next state, a mismatch or None, the implementation's observation)."""
        s2 = (*s, event)
        e = self.index[event]
        q2 = self.delta[q][e]
        try:
            got = self.adapter.fire(event)
            self.fired += 1
            if got is None:
                raise TypeError("fire() returned None; it must return True (taken) or "
                                "False (refused)")
            taken = bool(got)
            obs = self.observe()
        except Exception as exc:
            return q, Mismatch(s2, "raised", f"fire({event!r}) raised {_exc(exc)}",
                               self.state_name(q)), (None, None)
        here = self.state_name(q)
        if q2 >= 0 and not taken:
            return q, Mismatch(s2, "refused", f"the model takes {event} from {here!r} (to "
                               f"{self.state_name(q2)!r}); the implementation refuses it",
                               here, obs[0]), obs
        if q2 < 0 and taken:
            return q, Mismatch(s2, "accepted", f"the model refuses {event} in {here!r}; "
                               f"the implementation takes it" + (
                                   f" (to {obs[0]!r})" if obs[0] is not None else ""),
                               here, obs[0]), obs
        if q2 >= 0:
            self.covered.add((q, e))
            q = q2
        return q, self._compare(s2, q, obs), obs

    def replay(self, events: Iterable[str]) -> Mismatch | None:
        """The first mismatch on the string from reset (events outside the model's
        alphabet are skipped), or None."""
        q, bad, _ = self.start()
        if bad is not None:
            return bad
        s: tuple[str, ...] = ()
        for ev in events:
            if ev not in self.index:
                continue
            q, bad, _ = self.fire(s, q, ev)
            if bad is not None:
                return bad
            s = (*s, ev)
        return None


def _exc(exc: BaseException) -> str:
    text = str(exc)
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


@dataclass(frozen=True)
class CoverResult:
    mismatch: Mismatch | None
    pairs: int  # (model state, observation) pairs reached
    replays: int  # strings replayed from reset
    complete: bool  # every pair reached was expanded within the budget


def cover(driver: Driver, budget: int = 200_000) -> CoverResult:
    """Breadth-first over (model state, observation) pairs; stop at the first mismatch
    (a shortest one where observations are the implementation's state) or when
    ``budget`` events have been fired."""
    q0, bad, obs0 = driver.start()
    if bad is not None:
        return CoverResult(bad, 0, 1, True)
    seen = {(q0, obs0)}
    queue: deque[tuple[tuple[str, ...], int]] = deque([((), q0)])
    replays = 1
    order = driver.names
    start_fired = driver.fired
    while queue:
        if driver.fired - start_fired > budget:
            return CoverResult(None, len(seen), replays, False)
        s, q = queue.popleft()
        row = driver.delta[q]
        # events the model refuses here: in a row, the implementation reset once
        refused = [e for e in order if row[driver.index[e]] < 0]
        if refused:
            got = driver.replay(s)  # reset, and the string again (it agreed before)
            replays += 1
            if got is not None:
                return CoverResult(got, len(seen), replays, True)
            for i, ev in enumerate(refused):
                _, bad, _ = driver.fire(s, q, ev)
                if bad is not None:
                    if i:  # earlier refusals in the row: confirm it alone, from reset
                        alone = driver.replay((*s, ev))
                        replays += 1
                        bad = alone or Mismatch((*s, *refused[:i + 1]), bad.kind,
                                                bad.detail, bad.model_state,
                                                bad.implementation_state)
                    return CoverResult(bad, len(seen), replays, True)
        for ev in order:
            if row[driver.index[ev]] < 0:
                continue
            got = driver.replay(s)  # reset, and the string again (it agreed before)
            replays += 1
            if got is not None:
                return CoverResult(got, len(seen), replays, True)
            q2, bad, obs = driver.fire(s, q, ev)
            if bad is not None:
                return CoverResult(bad, len(seen), replays, True)
            key = (q2, obs)
            if key not in seen:
                seen.add(key)
                queue.append(((*s, ev), q2))
    return CoverResult(None, len(seen), replays, True)


def shrink(driver: Driver, mismatch: Mismatch) -> Mismatch:
    """Delete events from a disagreeing string while it still disagrees, one at a time,
    until no single deletion does; each candidate replayed from reset."""
    best = mismatch
    changed = True
    while changed:
        changed = False
        s = best.events
        for i in range(len(s)):
            cand = driver.replay(s[:i] + s[i + 1:])
            if cand is not None and len(cand.events) < len(best.events):
                best, changed = cand, True
                break
    return best
