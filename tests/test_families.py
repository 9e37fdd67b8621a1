"""The scalable families (benchmarks/families): closed forms against the explicit engine
where the product fits, the engines against the closed forms where it does not."""

from __future__ import annotations

import pytest

import des_auv
from des_auv.algorithms.control import synthesize
from des_auv.algorithms.modular import modular_nonblocking
from des_auv.algorithms.reach import coreachable_mask, deadlock_mask
from des_auv.symbolic import symbolic_nonblocking, symbolic_supcon
from testsupport.families import (
    agv_zones,
    cat_mouse_tower,
    philosophers,
    philosophers_reachable,
    transfer_line,
)


@pytest.mark.parametrize(("n", "c"), [(1, 1), (2, 1), (3, 2), (4, 1), (5, 3), (6, 1)])
def test_transfer_line_closed_forms_equal_the_explicit_engine(n, c):
    fam = transfer_line(n, c)
    mono = des_auv.parallel(*fam.components)
    assert mono.n_states == fam.reachable
    assert des_auv.is_nonblocking(mono) is True
    if fam.specs:
        syn = synthesize(des_auv.parallel(*fam.plants), des_auv.parallel(*fam.specs))
        assert syn.supervisor.n_states == fam.supcon_states


@pytest.mark.parametrize("n", range(2, 9))
def test_philosophers_closed_form_and_deadlock(n):
    fam = philosophers(n)
    mono = des_auv.parallel(*fam.components)
    assert mono.n_states == fam.reachable == philosophers_reachable(n)
    q = mono.run(fam.witness_hint)
    assert q is not None and deadlock_mask(mono)[q] and not coreachable_mask(mono)[q]
    # every philosopher holding the left fork is the only blocking state
    assert int((~coreachable_mask(mono)).sum()) == 1


@pytest.mark.parametrize(("agvs", "zones", "length"), [(2, 3, 3), (3, 5, 3), (4, 6, 2)])
def test_agv_zones_engines_agree(agvs, zones, length):
    fam = agv_zones(agvs, zones, length)
    mono = des_auv.parallel(*fam.components)
    explicit = des_auv.is_nonblocking(mono)
    v = symbolic_nonblocking(fam.components)
    assert v.reachable == mono.n_states and v.holds == explicit
    assert modular_nonblocking(fam.components).holds == explicit
    syn = synthesize(des_auv.parallel(*fam.plants), des_auv.parallel(*fam.specs))
    assert symbolic_supcon(fam.plants, fam.specs).states == syn.supervisor.n_states


@pytest.mark.parametrize(("floors", "animals"), [(1, 1), (2, 1), (1, 2)])
def test_cat_mouse_tower_engines_agree(floors, animals):
    fam = cat_mouse_tower(floors, animals)
    mono = des_auv.parallel(*fam.components)
    v = symbolic_nonblocking(fam.components)
    assert v.reachable == mono.n_states
    assert v.holds == des_auv.is_nonblocking(mono)
    syn = synthesize(des_auv.parallel(*fam.plants), des_auv.parallel(*fam.specs))
    sym = symbolic_supcon(fam.plants, fam.specs)
    assert sym.empty == syn.empty
    assert sym.states == syn.supervisor.n_states


def test_the_large_sizes_meet_their_closed_forms():
    # beyond the explicit engine: the symbolic counts are the arithmetic ones
    fam = transfer_line(17, 2)
    assert symbolic_nonblocking(fam.components).reachable == fam.reachable  # 5.6e12
    fam = transfer_line(30)
    assert symbolic_supcon(fam.plants, fam.specs).states == fam.supcon_states
    fam = philosophers(40)
    v = symbolic_nonblocking(fam.components)
    assert v.reachable == fam.reachable and not v.holds


def test_philosophers_blocking_string_at_three_hundred_compositionally():
    fam = philosophers(300)
    r = modular_nonblocking(fam.components)
    assert not r.holds and r.largest < 100
    states = {a.name: a.initial_index for a in fam.components}
    tables = {a.name: (a.delta_table(), {e: i for i, e in enumerate(a.events)})
              for a in fam.components}
    for e in r.witness:
        for a in fam.components:
            table, index = tables[a.name]
            if e in index:
                states[a.name] = int(table[states[a.name], index[e]])
                assert states[a.name] >= 0
    # the end is a deadlock: every philosopher hungry, holding the left fork
    assert all(a.states[states[a.name]] in ("hungry", "left") for a in fam.components)


def test_write_a_family_as_a_module(tmp_path):
    import subprocess
    import sys

    from tests.conftest import ROOT

    out = tmp_path / "line.wmod"
    cmd = [sys.executable, "-m", "benchmarks.families", "transfer_line", "3", "2", "-o",
           str(out)]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    comps = des_auv.io.load_components(str(out))
    kinds = sorted(kind for kind, _ in comps.values())
    assert kinds == ["PLANT"] * 3 + ["SPEC"] * 2
    bad = subprocess.run(cmd[:3] + ["philosophers", "1", "-o", str(out)], cwd=ROOT,
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "n >= 2" in bad.stderr
