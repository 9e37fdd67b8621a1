"""The symbolic engine (des_auv.symbolic) against the explicit one and against arithmetic:
exact counts, verdicts, witness strings that replay on the product, supcon's language,
on seeded random component sets (300 nonblocking + 200 synthesis/controllability cases,
the compositional engine's answer and witness on each nonblocking case too) and on the
scalable families; both BDD backends; the CLI."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

import des_auv
from des_auv import Automaton, Event
from des_auv.algorithms.control import synthesize
from des_auv.algorithms.modular import modular_nonblocking
from des_auv.algorithms.reach import coreachable_mask
from des_auv.cli import main
from des_auv.errors import DesError
from des_auv.symbolic import (
    SymbolicSystem,
    backend_names,
    symbolic_controllable,
    symbolic_nonblocking,
    symbolic_supcon,
)
from des_auv.symbolic.bdd import new_manager
from des_auv.symbolic.order import force_order, total_span
from testsupport.oracle_cases import random_automaton, random_component_set

NONBLOCKING_CASES = 300
SYNTHESIS_CASES = 200


def random_components(seed: int) -> list[Automaton]:
    return random_component_set(seed, events=(2, 8), components=(2, 6), states=(1, 7))


def plants_and_specs(seed: int) -> tuple[list[Automaton], list[Automaton]]:
    rng = np.random.default_rng(10_000 + seed)
    pool = [Event(f"e{j}", controllable=bool(rng.random() < .5))
            for j in range(int(rng.integers(2, 7)))]
    plants = []
    for c in range(int(rng.integers(1, 4))):
        evs = [e for e in pool if rng.random() < 0.6] or pool[:1]
        plants.append(random_automaton(rng, int(rng.integers(1, 6)), evs, f"P{c}",
                                       float(rng.uniform(.4, .9)), float(rng.uniform(.3, 1))))
    used = sorted({e for p in plants for e in p.events})
    by_name = {e.name: e for e in pool}
    specs = []
    for c in range(int(rng.integers(1, 3))):
        evs = [by_name[e] for e in used if rng.random() < 0.6] or [by_name[used[0]]]
        specs.append(random_automaton(rng, int(rng.integers(1, 5)), evs, f"E{c}",
                                      float(rng.uniform(.4, 1)), float(rng.uniform(.3, 1))))
    return plants, specs


def replay_blocks(mono: Automaton, witness: list[str] | tuple[str, ...]) -> bool:
    q = mono.run(list(witness))
    return q is not None and not coreachable_mask(mono)[q]


@pytest.mark.parametrize("seed", range(NONBLOCKING_CASES))
def test_nonblocking_equals_explicit_and_compositional(seed):
    comps = random_components(seed)
    mono = des_auv.parallel(*comps)
    explicit = des_auv.is_nonblocking(mono)
    sym = symbolic_nonblocking(comps, count_blocking=True)
    comp = modular_nonblocking(comps)
    assert sym.holds == explicit == comp.holds
    assert sym.reachable == mono.n_states
    if not explicit:
        assert replay_blocks(mono, sym.witness)
        assert replay_blocks(mono, comp.witness)
        # the state the symbolic witness names is the one the string reaches
        assert ".".join(sym.state) == mono.states[mono.run(sym.witness)]
        assert sym.blocking == int((~coreachable_mask(mono)).sum())
    else:
        assert sym.witness is None and comp.witness is None


@pytest.mark.parametrize("seed", range(SYNTHESIS_CASES))
def test_supcon_and_controllability_equal_explicit(seed):
    plants, specs = plants_and_specs(seed)
    plant, spec = des_auv.parallel(*plants), des_auv.parallel(*specs)
    syn = synthesize(plant, spec)
    sym = symbolic_supcon(plants, specs)
    assert sym.empty == syn.empty
    if not syn.empty:
        assert sym.states == syn.supervisor.n_states
        assert sym.supervisor is not None
        assert des_auv.language_equal(sym.supervisor, syn.supervisor).holds
        assert des_auv.language_equal(sym.supervisor, syn.supervisor, marked=False).holds
    ctrl = symbolic_controllable(plants, specs)
    assert ctrl.holds == des_auv.is_controllable(plant, spec)
    if not ctrl.holds:  # the string is in the loop and the plant continues it by the event
        loop = des_auv.parallel(plant, spec)
        assert loop.run(ctrl.witness) is not None
        assert plant.run(ctrl.witness + [ctrl.event]) is not None
        assert loop.run(ctrl.witness + [ctrl.event]) is None


@pytest.mark.skipif("autoref" not in backend_names(), reason="dd not installed")
@pytest.mark.parametrize("seed", range(0, 60, 3))
def test_the_pure_python_backend_agrees(seed):
    comps = random_components(seed)
    a = symbolic_nonblocking(comps, backend="autoref", count_blocking=True)
    b = symbolic_nonblocking(comps, count_blocking=True)
    assert (a.holds, a.reachable, a.blocking) == (b.holds, b.reachable, b.blocking)
    plants, specs = plants_and_specs(seed)
    assert (symbolic_supcon(plants, specs, backend="autoref").states
            == symbolic_supcon(plants, specs).states)


@pytest.mark.parametrize("backend", backend_names())
def test_exact_count_over_a_variable_subset(backend):
    rng = np.random.default_rng(5)
    xs = [f"x{i}" for i in range(7)]
    names = [v for x in xs for v in (x, x + "'")]
    m = new_manager(names, backend)
    for _ in range(80):
        u = m.false
        for _ in range(int(rng.integers(0, 6))):
            picked = rng.choice(7, size=int(rng.integers(0, 5)), replace=False)
            u = u | m.cube({xs[i]: bool(rng.random() < .5) for i in picked})
        if rng.random() < .5:
            u = ~u
        brute = sum(m.bdd.let({x: bool(b) for x, b in zip(xs, bits, strict=True)}, u)
                    == m.true for bits in itertools.product([0, 1], repeat=7))
        assert m.count(u, set(xs)) == brute
        if u != m.false:
            got = m.pick(u)
            assert m.bdd.let({x: got.get(x, False) for x in xs}, u) == m.true
    del u


def test_counts_past_double_precision():
    # 700 three-state components: 3^700 ≈ 10^334 states, exact (CUDD's double: inf)
    comps = [Automaton(["a", "b", "c"], [Event(f"t{k}")],
                       [("a", f"t{k}", "b"), ("b", f"t{k}", "c")], "a", ["c"], name=f"C{k}")
             for k in range(700)]
    v = symbolic_nonblocking(comps)
    assert v.holds and v.reachable == 3 ** 700


def test_force_order_is_a_permutation_never_worse():
    rng = np.random.default_rng(3)
    for _ in range(30):
        n = int(rng.integers(3, 40))
        edges = [list(rng.choice(n, size=int(rng.integers(2, 4)), replace=False))
                 for _ in range(int(rng.integers(1, 2 * n)))]
        order = force_order(n, edges)
        assert sorted(order) == list(range(n))
        assert total_span(order, edges) <= total_span(list(range(n)), edges)


def test_a_chain_given_shuffled_is_put_back_in_line():
    n = 12
    perm = [5, 0, 9, 3, 11, 1, 7, 2, 10, 4, 8, 6]
    edges = [[perm[i], perm[i + 1]] for i in range(n - 1)]
    assert total_span(force_order(n, edges), edges) == n - 1


def test_given_and_force_orders_agree():
    comps = random_components(7)
    a = symbolic_nonblocking(comps, order="given", count_blocking=True)
    b = symbolic_nonblocking(comps, order="force", count_blocking=True)
    c = symbolic_nonblocking(comps, order=list(range(len(comps)))[::-1],
                             count_blocking=True)
    assert (a.holds, a.reachable, a.blocking) == (b.holds, b.reachable, b.blocking) \
        == (c.holds, c.reachable, c.blocking)


def test_bad_inputs_are_named():
    comps = random_components(1)
    with pytest.raises(DesError, match="order"):
        SymbolicSystem(comps, order="alphabetical")
    with pytest.raises(DesError, match="each of the"):
        SymbolicSystem(comps, order=[0, 0])
    with pytest.raises(DesError, match="no plant has"):
        symbolic_supcon(comps[:1], [Automaton(["s"], [Event("zz")], [], "s", ["s"])])
    with pytest.raises(DesError, match="backend"):
        symbolic_nonblocking(comps, backend="sylvan")


def test_an_empty_component_makes_an_empty_nonblocking_product():
    empty = Automaton.empty([Event("zz")], "nothing")
    v = symbolic_nonblocking([*random_components(2), empty])
    assert v.holds and v.reachable == 0 and v.notes


def test_a_deadlock_settles_blocking_without_counting():
    comps = random_components(4)
    v = symbolic_nonblocking(comps)
    mono = des_auv.parallel(*comps)
    if not v.holds and v.blocking is None:
        q = mono.run(v.witness)
        assert q is not None and q in set(np.flatnonzero(~coreachable_mask(mono)).tolist())


# ------------------------------------------------------------------------------ CLI
def wmod(tmp_path, plants, specs, name="m"):
    from des_auv.io.wmod import generate_wmod

    comps = {a.name: ("PLANT", a) for a in plants}
    comps.update({a.name: ("SPEC", a) for a in specs})
    path = tmp_path / f"{name}.wmod"
    path.write_text(generate_wmod(comps, name), encoding="utf-8")
    return str(path)


def test_cli_check_symbolic_and_compositional_on_a_module(tmp_path, capsys):
    from testsupport.families import philosophers

    fam = philosophers(6)
    path = wmod(tmp_path, fam.plants, [])
    for engine in ("--symbolic", "--compositional"):
        assert main(["check", engine, path, "--json"]) == 1
        got = json.loads(capsys.readouterr().out)
        assert got["holds"] is False and got["components"] == 12
        mono = des_auv.parallel(*fam.plants)
        assert replay_blocks(mono, got["witness"])
    assert main(["check", "--symbolic", path]) == 1
    out = capsys.readouterr().out
    assert f"{fam.reachable:,} reachable states" in out and "reached by: " in out


def test_cli_check_several_files(tmp_path, capsys):
    from des_auv.io import save

    paths = []
    for a in random_components(11):
        p = tmp_path / f"{a.name}.yaml"
        save(a, str(p))
        paths.append(str(p))
    mono = des_auv.parallel(*random_components(11))
    want = 0 if des_auv.is_nonblocking(mono) else 1
    assert main(["check", "--symbolic", *paths]) == want
    assert main(["check", "--compositional", *paths]) == want
    capsys.readouterr()
    assert main(["check", *paths]) == 2  # several files need an engine
    assert "--symbolic or --compositional" in capsys.readouterr().err


def test_cli_synth_symbolic_writes_the_supervisor(tmp_path, capsys):
    from testsupport.families import transfer_line

    fam = transfer_line(4, 2)
    path = wmod(tmp_path, fam.plants, fam.specs)
    out = tmp_path / "sup.yaml"
    assert main(["synth", "--symbolic", path, "-o", str(out), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["states"] == fam.supcon_states
    sup = des_auv.load(str(out))
    ref = synthesize(des_auv.parallel(*fam.plants), des_auv.parallel(*fam.specs)).supervisor
    assert des_auv.language_equal(sup, ref).holds
    # the same with the specifications as separate files
    spec_files = []
    for b in fam.specs:
        p = tmp_path / f"{b.name}.yaml"
        des_auv.save(b, str(p))
        spec_files += ["--spec", str(p)]
    plant_path = wmod(tmp_path, fam.plants, [], "plants")
    assert main(["synth", "--symbolic", plant_path, *spec_files]) == 0
    assert f"supcon: {fam.supcon_states:,} states" in capsys.readouterr().out


def test_cli_synth_symbolic_usage_errors(tmp_path, capsys):
    from testsupport.families import philosophers

    path = wmod(tmp_path, philosophers(3).plants, [])
    assert main(["synth", "--symbolic", path]) == 2
    assert "specification components" in capsys.readouterr().err
    assert main(["synth", path, path, path]) == 2
    assert "--symbolic" in capsys.readouterr().err


def test_a_specification_takes_the_plants_attributes():
    from testsupport.families import transfer_line

    fam = transfer_line(3)
    # the buffers declared with every event uncontrollable: the plants' s_i still decide
    specs = [b.with_changes(events=[Event(e) for e in b.events]) for b in fam.specs]
    r = symbolic_supcon(fam.plants, specs)
    assert r.states == fam.supcon_states
    assert any("are the plants'" in n for n in r.notes)


def test_cli_check_symbolic_checks_the_specifications_controllability(tmp_path, capsys):
    from testsupport.families import transfer_line

    fam = transfer_line(4, 2)
    path = wmod(tmp_path, fam.plants, fam.specs)
    assert main(["check", "--symbolic", path, "--json"]) == 1  # the buffers overflow
    got = json.loads(capsys.readouterr().out)
    assert got["holds"] is True and got["controllable"]["holds"] is False
    plant, spec = des_auv.parallel(*fam.plants), des_auv.parallel(*fam.specs)
    loop = des_auv.parallel(plant, spec)
    w, e = got["controllable"]["witness"], got["controllable"]["event"]
    assert loop.run(w) is not None and loop.run([*w, e]) is None
    assert plant.run([*w, e]) is not None


def test_without_dd_the_symbolic_engine_names_the_package(tmp_path):
    import subprocess
    import sys

    from tests.conftest import ROOT

    path = ROOT / "tests" / "data" / "families" / "philosophers6.wmod"
    code = ("import sys; sys.modules['dd'] = None\n"
            "from des_auv.cli import main\n"
            f"sys.exit(main(['check', '--symbolic', {str(path)!r}]))\n")
    got = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert got.returncode == 2
    assert "pip install dd" in got.stderr and "Traceback" not in got.stderr
    code = code.replace("'--symbolic'", "'--compositional'")  # needs no dd
    assert subprocess.run([sys.executable, "-c", code], capture_output=True).returncode == 1


def test_cli_a_cif_requirement_is_a_specification(capsys):
    from tests.conftest import ROOT

    cif = ROOT / "tests" / "data" / "families" / "machine_requirement.cif"
    assert main(["check", "--symbolic", str(cif), "--json"]) in (0, 1)
    got = json.loads(capsys.readouterr().out)
    assert got["components"] == 2 and "controllable" in got
    assert main(["synth", "--symbolic", str(cif), "--json"]) in (0, 1)
    assert json.loads(capsys.readouterr().out)["specifications"] == 1
