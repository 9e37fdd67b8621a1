"""Model-based testing: an implementation driven against a declared automaton by a
Hypothesis rule-based state machine (Hypothesis's stateful testing, after QuickCheck's
state machines: Claessen & Hughes, "Testing monadic code with QuickCheck", 2002).

:func:`model_test` first runs the breadth-first cover search of
:mod:`des_auv.testing.conformance` (every reachable pair of model state and observed
implementation state, every event tried there: the shortest disagreement where the
implementation's observations are its state), then Hypothesis's random walks — which
find what that search cannot, an implementation whose ``state()`` hides state (a counter,
a history) — and shrinks what they find by deleting events.  Either way the error is an
AssertionError naming the string, the event and both states.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hypothesis import HealthCheck, Verbosity, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, rule, run_state_machine_as_test

from ..algorithms.reach import reachable_mask
from ..automaton import Automaton
from .conformance import Driver, Mismatch, ModelDisagreement, cover, shrink

__all__ = ["model_test", "model_machine", "ModelTestResult", "ModelDisagreement"]


@dataclass(frozen=True)
class ModelTestResult:
    """What an agreeing run covered."""

    pairs: int  # (model state, implementation observation) pairs the cover search reached
    cover_complete: bool  # the search expanded them all within its budget
    transitions_covered: int  # model transitions fired at least once
    transitions: int  # reachable model transitions
    examples: int  # Hypothesis's random walks (as many as it ran)
    events_fired: int  # events fired at the implementation in all

    def __str__(self) -> str:
        return (f"agree: {self.transitions_covered} of {self.transitions} transitions "
                f"fired, {self.pairs} state pairs"
                f"{'' if self.cover_complete else ' (cover search cut by its budget)'}, "
                f"{self.examples} random walks, {self.events_fired} events")


class _Found(Exception):
    """A mismatch inside a Hypothesis example (an AssertionError would be reported the
    same; a private class lets us tell ours from the implementation's)."""

    def __init__(self, mismatch: Mismatch) -> None:
        super().__init__(mismatch.detail)
        self.mismatch = mismatch


def model_machine(aut: Automaton, adapter: Any, *, states: bool = True,
                  driver: Driver | None = None) -> type[RuleBasedStateMachine]:
    """A :class:`hypothesis.stateful.RuleBasedStateMachine` that walks ``aut`` and the
    implementation behind ``adapter`` in step; a disagreement fails the example.  Two
    rules: take an event the model enables (most steps: they move) and fire any event of
    the alphabet (refusals are part of the contract).  Use it as a test class —
    ``TestImpl = model_machine(aut, adapter).TestCase`` — or through :func:`model_test`.
    """
    d = driver or Driver(aut, adapter, states=states)
    names = list(aut.events)
    if not names:
        raise ValueError(f"{aut.name or 'the model'} has no events: nothing to fire")

    class ModelMachine(RuleBasedStateMachine):
        def __init__(self) -> None:
            super().__init__()
            d.walks += 1
            self.trace: tuple[str, ...] = ()
            self.q, bad, _ = d.start()
            if bad is not None:
                raise _Found(bad)

        def _fire(self, event: str) -> None:
            self.q, bad, _ = d.fire(self.trace, self.q, event)
            self.trace = (*self.trace, event)
            if bad is not None:
                raise _Found(bad)

        @rule(choice=st.integers(0, 255))
        def take_an_enabled_event(self, choice: int) -> None:
            row = d.delta[self.q]
            enabled = [e for e in range(len(row)) if row[e] >= 0]
            self._fire(names[enabled[choice % len(enabled)]] if enabled
                       else names[choice % len(names)])

        @rule(event=st.sampled_from(names))
        def fire_any_event(self, event: str) -> None:
            self._fire(event)

    ModelMachine.__name__ = ModelMachine.__qualname__ = (
        f"ModelMachine_{''.join(c if c.isalnum() else '_' for c in aut.name)}")
    return ModelMachine


def model_test(aut: Automaton, adapter: Any, *, max_examples: int = 100, steps: int = 50,
               cover_budget: int = 200_000, states: bool = True,
               hypothesis_settings: settings | None = None) -> ModelTestResult:
    """Drive the implementation behind ``adapter`` against the deterministic model
    ``aut``; return quietly (a :class:`ModelTestResult`) when they agree, raise
    :class:`~des_auv.testing.conformance.ModelDisagreement` (an AssertionError) with the
    shortest disagreeing event string found when they do not.

    The adapter is any object with ``reset()`` (back to the initial state),
    ``fire(event) -> bool`` (False: the implementation refuses the event) and, optional,
    ``state() -> str`` (compared with the model's state names; ``states=False`` ignores
    it) and ``enabled() -> set[str]``.  They disagree when the implementation refuses an
    event the model takes, takes one the model refuses, reports another state or another
    enabled set, moves on a refusal, or raises.

    First a breadth-first cover search over the model × the implementation's reported
    states, each pair once and every event there, each string from reset (stopped after
    ``cover_budget`` events; ``cover_budget=0`` skips it); then ``max_examples`` random
    walks of up to ``steps`` events by Hypothesis (``hypothesis_settings`` for the rest of
    its settings; the walks shrink, then single events are deleted while the string still
    disagrees).  Do not call it inside a ``@given`` test: it runs Hypothesis itself.

    >>> from des_auv import Automaton
    >>> from des_auv.testing import AutomatonAdapter
    >>> door = Automaton(["shut", "open"], ["push", "pull"],
    ...                  [("shut", "push", "open"), ("open", "pull", "shut")], "shut",
    ...                  name="door")
    >>> model_test(door, AutomatonAdapter(door)).transitions_covered
    2
    """
    d = Driver(aut, adapter, states=states)
    found: Mismatch | None = None
    how = ""
    pairs, complete = 0, True
    if cover_budget > 0:
        res = cover(d, cover_budget)
        pairs, complete = res.pairs, res.complete
        if res.mismatch is not None:
            found, how = res.mismatch, ""
    if found is None and max_examples > 0 and aut.n_events:
        machine = model_machine(aut, adapter, driver=d)
        base = hypothesis_settings or settings()
        chosen = settings(base, max_examples=max_examples, stateful_step_count=steps,
                          deadline=None, verbosity=Verbosity.quiet,
                          suppress_health_check=[*base.suppress_health_check,
                                                 HealthCheck.too_slow,
                                                 HealthCheck.filter_too_much])
        try:
            run_state_machine_as_test(machine, settings=chosen)
        except _Found as exc:
            found = shrink(d, exc.mismatch)
            how = (" (found by a random walk and shrunk; the cover search, which "
                   "trusts state(), did not reach it: the implementation has state its "
                   "state() does not show)" if cover_budget > 0 else "")
    if found is not None:
        raise ModelDisagreement(aut, found, how) from None
    reach = _reachable_transitions(aut)
    return ModelTestResult(pairs, complete, len(d.covered), reach, d.walks, d.fired)


def _reachable_transitions(aut: Automaton) -> int:
    return int(reachable_mask(aut)[aut.src].sum())
