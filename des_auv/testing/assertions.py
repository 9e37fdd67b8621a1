"""Assertions for tests: each decides a property with the project's algorithms and, when
it fails, raises :class:`PropertyViolation` — an AssertionError, so pytest and unittest
report it as a failed test — carrying the witness (an event string, a lasso, a state)
as data and in its message.  No Hypothesis needed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from ..algorithms.compose import parallel
from ..algorithms.control import controllability
from ..algorithms.cycles import livelocks
from ..algorithms.language import language_included
from ..algorithms.reach import blocking_states, shortest_paths
from ..automaton import Automaton, Progress, require_deterministic
from ..check import parse_progress
from .walks import Lasso, Run

__all__ = ["PropertyViolation", "assert_nonblocking", "assert_no_livelock",
           "assert_controllable", "assert_language_included"]


class PropertyViolation(AssertionError):
    """A property that does not hold: ``prop`` names it, ``witness`` shows it (a tuple
    of event names, a :class:`~des_auv.testing.walks.Lasso`, or a (string, event) pair),
    ``state`` the state it ends in where there is one."""

    def __init__(self, message: str, prop: str, witness: Any, state: str | None = None
                 ) -> None:
        super().__init__(message)
        self.prop = prop
        self.witness = witness
        self.state = state


def _name(aut: Automaton) -> str:
    return repr(aut.name) if aut.name else "the automaton"


def _string(events: Sequence[str]) -> str:
    return " ".join(events) if events else "the empty string"


def assert_nonblocking(aut: Automaton | Sequence[Automaton]) -> None:
    """Every reachable state can reach a marked state (of the composition, given several
    automata).  The witness: a shortest string to a state that cannot.

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q", "dead"], ["x", "y"],
    ...               [("p", "x", "q"), ("p", "y", "dead")], "p", ["q"], name="A")
    >>> assert_nonblocking(a)
    Traceback (most recent call last):
      ...
    des_auv.testing.assertions.PropertyViolation: 'A' is blocking: after y it is in state \
'dead', from which no marked state is reachable (1 such state)
    """
    if not isinstance(aut, Automaton):
        aut = parallel(*aut)
    count, found = blocking_states(aut, limit=1)
    if count:
        w = found[0]
        raise PropertyViolation(
            f"{_name(aut)} is blocking: after {_string(w.path)} it is in state {w.state!r}, "
            f"from which no marked state is reachable ({count} such state"
            f"{'s' if count > 1 else ''})", "nonblocking", w.path, w.state)


def assert_no_livelock(aut: Automaton, progress: Progress | Iterable[str] | None = None
                       ) -> None:
    """No reachable cycle avoids progress.  ``progress``: event and state names (or a
    :class:`~des_auv.Progress`); None takes what the automaton declares — and where it
    declares nothing, visiting a marked state counts as progress, as in
    :func:`des_auv.livelocks`.  The witness: the nearest shortest livelock as a
    :class:`~des_auv.testing.walks.Lasso`.

    >>> import des_auv
    >>> G = des_auv.load_packaged("G")
    >>> try:
    ...     assert_no_livelock(G)
    ... except PropertyViolation as e:
    ...     print(e.witness)
    (s12 s24 s41)^ω
    """
    p = parse_progress(aut, progress)
    report = livelocks(aut, p, max_cycles=1)
    if report.holds:
        return
    lv = report.livelocks[0]
    entry = lv.cycle.states[0]
    prefix_states = tuple(shortest_paths(aut).state_path(entry))
    en = aut.events
    prefix = Run(aut, tuple(en[e] for e in lv.prefix), prefix_states)
    cycle = Run(aut, tuple(en[e] for e in lv.cycle.events), (*lv.cycle.states, entry))
    lasso = Lasso(prefix, cycle)
    regions = len(report.regions)
    raise PropertyViolation(
        f"{_name(aut)} has a livelock: {lasso} — the cycle "
        f"{' → '.join(cycle.states)} never makes progress (progress: "
        f"{report.progress_source}; {regions} livelock region{'s' if regions > 1 else ''})",
        "no livelock", lasso, cycle.states[0])


def _larger(big: Automaton, small: Automaton) -> tuple[str, ...] | None:
    """A string ``big`` generates and ``small`` does not, when L(small) ⊊ L(big) over one
    alphabet; else None."""
    if set(big.events) != set(small.events):
        return None
    if not language_included(small, big, marked=False):
        return None
    extra = language_included(big, small, marked=False)
    return None if extra else extra.counterexample


def assert_controllable(sup: Automaton, plant: Automaton, *, as_given: bool = False
                        ) -> None:
    """The supervisor (or specification) ``sup`` is controllable with respect to
    ``plant``: no string of L(plant ‖ sup) is followed by an uncontrollable event the
    plant allows and ``sup`` disables.  The witness: a shortest such string and the event.

    The subject comes first, as in every ``assert_*`` here (``assert_language_included(a,
    b)``: a is in b) — the algorithms' :func:`des_auv.controllability` takes the plant
    first.  Swapped, a supervisor that allows less than its plant would pass unread (the
    plant restricted to it is always controllable), so a "plant" that generates nothing the
    "supervisor" does not, while the supervisor generates more, is refused as swapped;
    ``as_given=True`` checks it anyway.

    >>> from des_auv import Automaton, Event
    >>> plant = Automaton(["i", "w"], [Event("start", controllable=True), "done"],
    ...                   [("i", "start", "w"), ("w", "done", "i")], "i", ["i"], name="P")
    >>> never_done = Automaton(["i", "w"], plant.event_objects, [("i", "start", "w")],
    ...                        "i", ["i", "w"], name="S")
    >>> assert_controllable(never_done, plant)
    Traceback (most recent call last):
      ...
    des_auv.testing.assertions.PropertyViolation: 'S' is not controllable with respect to \
'P': after start the plant allows the uncontrollable done, which 'S' disables \
(state 'w.w')
    """
    require_deterministic(sup, "check controllability")
    require_deterministic(plant, "check controllability")
    if not as_given:
        more = _larger(sup, plant)
        if more is not None:
            raise ValueError(
                f"assert_controllable(sup, plant): the plant {_name(plant)} generates "
                f"nothing the supervisor {_name(sup)} does not, and the supervisor more "
                f"({_string(more)}) — are the arguments swapped? (as_given=True checks "
                f"them as given)")
    c = controllability(plant, sup)
    if not c:
        raise PropertyViolation(
            f"{_name(sup)} is not controllable with respect to {_name(plant)}: after "
            f"{_string(c.string)} the plant allows the uncontrollable {c.event}, which "
            f"{_name(sup)} disables (state {c.state!r})", "controllable",
            (c.string, c.event), c.state)


def assert_language_included(a: Automaton, b: Automaton, *, marked: bool = True) -> None:
    """Lm(a) ⊆ Lm(b) — ``marked=False``: the generated languages, L(a) ⊆ L(b).  The
    witness: a shortest string of a's language that b's lacks.

    >>> from des_auv import Automaton
    >>> one = Automaton(["p", "q"], ["x"], [("p", "x", "q")], "p", ["q"], name="one")
    >>> two = Automaton(["p", "q"], ["x"], [("p", "x", "q"), ("q", "x", "q")], "p", ["q"],
    ...                 name="two")
    >>> assert_language_included(one, two)
    >>> assert_language_included(two, one)
    Traceback (most recent call last):
      ...
    des_auv.testing.assertions.PropertyViolation: Lm('two') is not included in Lm('one'): \
'two' marks x x, 'one' does not
    """
    inc = language_included(a, b, marked=marked)
    if not inc:
        lang = "Lm" if marked else "L"
        verb = "marks" if marked else "generates"
        s = inc.counterexample or ()
        raise PropertyViolation(
            f"{lang}({_name(a)}) is not included in {lang}({_name(b)}): {_name(a)} {verb} "
            f"{_string(s)}, {_name(b)} does not", "language included", s,
            a.states[a.run(s)] if a.run(s) is not None else None)  # type: ignore[index]
