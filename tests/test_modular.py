"""Compositional nonblocking: the monolithic answer and libFAUDES's IsNonblocking on a
vector, on seeded random component sets; the transfer line; the witness."""

from __future__ import annotations

import pytest

import des_auv
from des_auv import Automaton, Event
from des_auv.algorithms.modular import modular_nonblocking
from des_auv.algorithms.reach import coreachable_mask
from tests.conftest import oracle
from testsupport.faudes_oracle import to_faudes
from testsupport.oracle_cases import random_component_set

ORACLE_CASES = 300


def components(seed: int) -> list[Automaton]:
    return random_component_set(seed, events=(2, 7), components=(2, 6), states=(1, 6))


def line(n: int) -> list[Automaton]:
    ms = [Automaton(["I", "W"], [Event(f"s{i}", controllable=True), Event(f"f{i}")],
                    [("I", f"s{i}", "W"), ("W", f"f{i}", "I")], "I", ["I"], name=f"M{i}")
          for i in range(1, n + 1)]
    bs = [Automaton(["E", "F"], [Event(f"f{i}"), Event(f"s{i + 1}", controllable=True)],
                    [("E", f"f{i}", "F"), ("F", f"s{i + 1}", "E")], "E", ["E"],
                    name=f"B{i}") for i in range(1, n)]
    return ms + bs


@pytest.mark.parametrize("seed", range(150))
def test_equals_monolithic(seed):
    comps = components(seed)
    mono = des_auv.parallel(*comps)
    res = modular_nonblocking(comps)
    assert res.holds == des_auv.is_nonblocking(mono)
    if not res.holds:  # the witness reaches a blocking state of the product
        q = mono.run(res.witness)
        assert q is not None
        assert not coreachable_mask(mono)[q]


def test_transfer_line_is_nonblocking_without_the_product():
    res = modular_nonblocking(line(30))
    assert res.holds and res.largest <= 4  # the product has 2^59 states


def test_a_blocking_line():
    comps = line(6)
    # the last buffer takes f6 from a machine that never restarts: a trap state
    stuck = Automaton(["a", "b"], [Event("s6", controllable=True), Event("x")],
                      [("a", "s6", "b")], "a", ["a"], name="once")
    res = modular_nonblocking([*comps, stuck])
    assert not res.holds and res.witness is not None


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


def test_equals_libfaudes_isnonblocking_on_a_vector():
    disagree, blocking = [], 0
    for seed in range(ORACLE_CASES):
        comps = components(seed)
        v = faudes.GeneratorVector()
        for c in comps:
            v.Append(to_faudes(c))
        ours = modular_nonblocking(comps, witness=False).holds
        blocking += not ours
        if faudes.IsNonblocking(v) != ours:
            disagree.append(seed)
    assert disagree == []
    assert 0.15 * ORACLE_CASES < blocking < 0.85 * ORACLE_CASES
