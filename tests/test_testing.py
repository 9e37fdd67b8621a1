"""des_auv.testing: strategies, assertions and model-based testing, held to the
project's algorithms, to networkx and to libFAUDES on random automata."""

from __future__ import annotations

import itertools
from collections import deque

import networkx as nx
import pytest
from hypothesis import HealthCheck, find, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv import Automaton, Event
from des_auv.algorithms.reach import coreachable_mask, reachable_mask
from des_auv.testing import (
    AutomatonAdapter,
    Lasso,
    ModelDisagreement,
    NoLassoError,
    PropertyViolation,
    Run,
    assert_controllable,
    assert_language_included,
    assert_no_livelock,
    assert_nonblocking,
    automata,
    lassos,
    model_machine,
    model_test,
    perturbed,
    runs,
    words,
)
from des_auv.testing.walks import Walker
from tests.conftest import oracle
from testsupport.faudes_oracle import to_faudes

faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")
# model_test runs Hypothesis itself: inside a @given test, that needs saying
NESTED = settings(suppress_health_check=[HealthCheck.nested_given, HealthCheck.too_slow])
small = automata(states=(1, 6), events=(1, 3))
nondet = automata(states=(1, 5), events=(1, 3), deterministic=False)


def _graph(a: Automaton) -> nx.MultiDiGraph:
    g = nx.MultiDiGraph()
    g.add_nodes_from(range(a.n_states))
    g.add_edges_from(zip(a.src.tolist(), a.dst.tolist(), strict=True))
    return g


def _reachable(a: Automaton) -> set[int]:
    g = _graph(a)
    out: set[int] = set()
    for q in a.initial_states.tolist():
        out |= {q} | nx.descendants(g, q)
    return out


def _is_step(a: Automaton, q: int, event: str, q2: int) -> bool:
    return (event, q2) in {(a.events[e], d) for e, d in a.successors(q)}


# ------------------------------------------------------------------------- automata()
@given(st.data())
def test_automata_respect_their_bounds_and_flags(data):
    lo, hi = data.draw(st.integers(1, 4)), data.draw(st.integers(4, 7))
    ctl, obs, mk = (data.draw(st.sampled_from([None, True, False])) for _ in range(3))
    det = data.draw(st.booleans())
    a = data.draw(automata(states=(lo, hi), events=(1, 3), controllable=ctl,
                           observable=obs, marked=mk, deterministic=det))
    assert lo <= a.n_states <= hi and 1 <= a.n_events <= 3
    if det:
        assert a.deterministic and a.initial_index >= 0
    if ctl is not None:
        assert a.controllable == (set(a.events) if ctl else set())
    if obs is not None:
        assert bool(a.observable_mask.all() if obs else not a.observable_mask.any())
    if mk is not None:
        assert a.marked == (set(a.states) if mk else set())


@given(automata(states=(1, 8), accessible=True, deterministic=False))
def test_accessible_automata_have_only_reachable_states(a):
    assert _reachable(a) == set(range(a.n_states))


def test_automata_keep_a_given_alphabet():
    alphabet = [Event("go", controllable=True), Event("stop", observable=False), "tick"]
    a = find(automata(events=alphabet), lambda a: a.n_transitions >= 2)
    assert a.events == ("go", "stop", "tick")
    assert a.controllable == {"go"} and not a.event("stop").observable


def test_automata_shrink_to_the_smallest_that_fails():
    """Shrunk to a minimal automaton with three transitions: none to spare, and neither a
    state nor an event fewer could hold three (one state, three events; or two and two —
    Hypothesis's shrinker finds a minimal example, not always the same one)."""
    a = find(automata(states=(1, 8)), lambda a: a.n_transitions >= 3)
    n, k = a.n_states, a.n_events
    assert a.n_transitions == 3 and (n - 1) * k < 3 and n * (k - 1) < 3, (n, k)


def test_automata_refuse_impossible_bounds():
    with pytest.raises(ValueError, match="states"):
        automata(states=(3, 1))


# ---------------------------------------------------------------------------- runs()
@given(st.data())
def test_runs_are_paths_the_automaton_allows(data):
    a = data.draw(st.one_of(small, nondet))
    r = data.draw(runs(a, max_len=8))
    assert isinstance(r, Run) and len(r) <= 8
    assert len(r.states) == len(r.events) + 1 and r.state_ids[0] in a.initial_states
    for i, ev in enumerate(r.events):
        assert _is_step(a, r.state_ids[i], ev, r.state_ids[i + 1])
    if a.deterministic:
        assert a.run(r.events) == r.state_ids[-1]


@given(st.data())
def test_runs_draw_at_least_min_len_events_unless_stuck(data):
    a = data.draw(small)
    r = data.draw(runs(a, max_len=6, min_len=4))
    assert len(r) >= 4 or not a.successors(r.state_ids[-1])


@given(st.data())
def test_marked_runs_are_strings_of_the_marked_language(data):
    a = data.draw(small)
    if not (coreachable_mask(a)[a.initial_index]):
        with pytest.raises(ValueError, match="marked language is empty"):
            runs(a, marked=True)
        return
    r = data.draw(runs(a, max_len=6, marked=True))
    assert a.states[a.run(r.events)] in a.marked
    assert all(coreachable_mask(a)[q] for q in r.state_ids)


@given(small)
@settings(max_examples=60)
def test_runs_can_draw_every_string_of_the_language(a):
    """The decoding is onto: every string of L(a) up to three events (enumerated over
    the alphabet) comes out of some choice bytes."""
    w = Walker(a)
    drawn = {w.run(bytes(bs), 3).events for n in range(4)
             for bs in itertools.product(range(8), repeat=n)}
    language = {s for n in range(4) for s in itertools.product(a.events, repeat=n)
                if a.run(s) is not None}
    assert drawn == language


def test_runs_shrink_to_a_shortest_string_with_the_event():
    G = des_auv.load_packaged("G")
    r = find(runs(G, max_len=20), lambda r: "s41" in r.events)
    # s41 leaves S4, which G reaches in two events at best (s12 s24)
    assert r.events == ("s12", "s24", "s41")


def test_runs_start_where_asked_and_refuse_bad_lengths():
    G = des_auv.load_packaged("G")
    r = find(runs(G, start="S4"), lambda r: len(r) >= 1)
    assert r.states[0] == "S4"
    with pytest.raises(ValueError, match="min_len"):
        runs(G, max_len=2, min_len=3)


def test_runs_choose_among_more_than_256_transitions():
    n = 300
    a = Automaton(["hub", *[f"q{i}" for i in range(n)]], [f"e{i}" for i in range(n)],
                  [("hub", f"e{i}", f"q{i}") for i in range(n)], "hub")
    r = find(runs(a, max_len=1), lambda r: r.events == ("e299",))
    assert r.end == "q299"


# -------------------------------------------------------------------------- lassos()
@given(st.data())
def test_lassos_are_runs_that_return(data):
    a = data.draw(st.one_of(small, nondet))
    g = _graph(a)
    cyclic = any(True for c in nx.simple_cycles(g.subgraph(_reachable(a))))
    if not cyclic:
        with pytest.raises(NoLassoError):
            lassos(a)
        return
    lasso = data.draw(lassos(a, max_prefix=5, max_cycle=5))
    assert isinstance(lasso, Lasso) and lasso.cycle.events
    assert lasso.prefix.state_ids[0] in a.initial_states
    assert lasso.cycle.state_ids[0] == lasso.cycle.state_ids[-1] == lasso.prefix.state_ids[-1]
    for r in (lasso.prefix, lasso.cycle):
        for i, ev in enumerate(r.events):
            assert _is_step(a, r.state_ids[i], ev, r.state_ids[i + 1])
    if a.deterministic:
        assert a.run(lasso.unrolled(2)) == a.run(lasso.prefix.events)


def test_the_smallest_lasso_of_g_is_the_papers_livelock():
    G = des_auv.load_packaged("G")
    lasso = find(lassos(G), lambda lv: "s41" in lv.cycle.events)
    assert str(lasso) == "(s12 s24 s41)^ω"


# ------------------------------------------------------------- words() and perturbed()
@given(st.data())
def test_words_stay_in_the_alphabet_and_bounds(data):
    names = data.draw(st.lists(st.text("abc", min_size=1, max_size=2), unique=True,
                               max_size=4))
    w = data.draw(words(names, max_len=5, min_len=0))
    assert len(w) <= 5 and set(w) <= set(names)


def test_words_reach_every_letter_of_a_large_alphabet():
    """Every letter of a 1,000-letter alphabet is some pair of bytes' (the decoder), and
    the strategy finds the last — derandomized: a random search for one letter in a
    thousand missed it now and then within find's 2,000 examples (a flaky test)."""
    from hypothesis import settings

    from des_auv.testing.walks import decode_word

    names = [f"x{i}" for i in range(1000)]
    reached = {decode_word(bytes([a, b]), names) for a in range(256) for b in range(256)}
    assert reached == {(n,) for n in names}
    fixed = settings(max_examples=2000, database=None, derandomize=True)
    assert find(words(names, max_len=1), lambda w: w == ("x999",), settings=fixed) == \
        ("x999",)
    assert find(words([], max_len=3), lambda w: True) == ()


def _one_edit(a: tuple[str, ...], b: tuple[str, ...]) -> bool:
    if len(a) == len(b):
        return sum(x != y for x, y in zip(a, b, strict=True)) == 1
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    return len(long_) == len(short) + 1 and any(
        long_[:i] + long_[i + 1:] == short for i in range(len(long_)))


@given(st.data())
def test_perturbed_strings_are_one_edit_from_the_run(data):
    a = data.draw(small)
    r = data.draw(runs(a, max_len=6))
    w = data.draw(perturbed(r, a))
    assert _one_edit(r.events, w) and set(w) <= set(a.events)


def test_perturbed_finds_strings_the_automaton_refuses():
    G = des_auv.load_packaged("G")
    w = find(perturbed(runs(G, max_len=6), G), lambda w: G.run(w) is None)
    assert G.run(w) is None and len(w) == 1  # shrunk: one event G refuses at S1


# ------------------------------------------------------------------------ assertions
@given(small)
def test_assert_nonblocking_raises_with_a_blocking_witness(a):
    if des_auv.is_nonblocking(a):
        assert_nonblocking(a)
        return
    with pytest.raises(PropertyViolation) as e:
        assert_nonblocking(a)
    q = a.run(e.value.witness)
    assert q is not None and not coreachable_mask(a)[q] and a.states[q] == e.value.state
    assert " ".join(e.value.witness) in str(e.value)


@given(small)
def test_assert_nonblocking_agrees_with_libfaudes(a):
    raised = False
    try:
        assert_nonblocking(a)
    except PropertyViolation:
        raised = True
    assert raised == (not faudes.IsNonblocking(to_faudes(a)))


@given(small)
def test_assert_no_livelock_raises_iff_networkx_finds_a_non_progress_cycle(a):
    reach = _reachable(a)
    quiet = [q for q in reach if not a.marked_mask[q]]  # progress: marked states
    has = bool(list(itertools.islice(nx.simple_cycles(_graph(a).subgraph(quiet)), 1)))
    if not has:
        assert_no_livelock(a)
        return
    with pytest.raises(PropertyViolation) as e:
        assert_no_livelock(a)
    lasso = e.value.witness
    assert a.run(lasso.unrolled(1)) == a.run(lasso.prefix.events)
    assert not any(a.marked_mask[q] for q in lasso.cycle.state_ids)
    assert str(lasso) in str(e.value)


def test_assert_no_livelock_takes_progress_names():
    G = des_auv.load_packaged("G")
    with pytest.raises(PropertyViolation, match="livelock") as e:
        assert_no_livelock(G, ["S1"])
    assert "S1" not in e.value.witness.cycle.states and "given as argument" in str(e.value)
    assert_no_livelock(G, list(G.states))  # every state progress: no livelock left


@st.composite
def plant_and_supervisor(draw):
    plant = draw(automata(states=(1, 5), events=(1, 3)))
    sup = draw(automata(states=(1, 5), events=plant.event_objects))
    return plant, sup


@given(plant_and_supervisor())
def test_assert_controllable_agrees_with_the_algorithm_and_libfaudes(case):
    plant, sup = case
    c = des_auv.controllability(plant, sup)
    try:
        assert_controllable(sup, plant, as_given=True)
        raised = None
    except PropertyViolation as e:
        raised = e
    assert (raised is None) == c.holds
    # controllability of the closed loop's generated language, as libFAUDES reads it
    loop = des_auv.parallel(plant, sup)
    assert (raised is None) == faudes.IsControllable(to_faudes(plant), to_faudes(loop))
    if raised is not None:
        string, event = raised.witness
        assert event in plant.uncontrollable
        assert plant.run([*string, event]) is not None and sup.run([*string, event]) is None
        assert sup.run(string) is not None


@given(plant_and_supervisor())
def test_assert_controllable_takes_a_synthesised_supervisor_as_given(case):
    """supcon's result generates no more than its plant: never taken for a swap."""
    plant, spec = case
    sup = des_auv.supcon(plant, spec)
    if sup.n_states:
        assert_controllable(sup, plant)


def test_assert_controllable_refuses_swapped_arguments():
    plant = Automaton(["i", "w"], [Event("start", controllable=True), "done"],
                      [("i", "start", "w"), ("w", "done", "i")], "i", ["i"], name="P")
    never_done = Automaton(["i", "w"], plant.event_objects, [("i", "start", "w")],
                           "i", ["i", "w"], name="S")
    with pytest.raises(PropertyViolation, match="after start .* done"):
        assert_controllable(never_done, plant)
    with pytest.raises(ValueError, match="swapped"):
        assert_controllable(plant, never_done)
    assert_controllable(plant, never_done, as_given=True)  # checked as given: it holds


@given(small.flatmap(lambda a: st.tuples(st.just(a), automata(events=a.event_objects))))
def test_assert_language_included_agrees_with_libfaudes(case):
    a, b = case
    try:
        assert_language_included(a, b)
        raised = None
    except PropertyViolation as e:
        raised = e
    assert (raised is None) == faudes.LanguageInclusion(to_faudes(a), to_faudes(b))
    if raised is not None:
        s = raised.witness
        qa, qb = a.run(s), b.run(s)
        assert qa is not None and a.marked_mask[qa]
        assert qb is None or not b.marked_mask[qb]
        assert len(s) == len(des_auv.language_included(a, b).counterexample)


def test_assertions_work_without_hypothesis_imports():
    import subprocess
    import sys

    code = ("import sys; sys.modules['hypothesis'] = None\n"
            "import des_auv.testing as t\n"
            "t.assert_nonblocking(__import__('des_auv').load_packaged('G'))\n"
            "try:\n    t.runs\nexcept ImportError as e:\n    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert "pip install 'des-auv[testing]'" in out


# ----------------------------------------------------------------------- model_test()
def _shortest_disagreement(model: Automaton, impl: Automaton, enabled: bool) -> int | None:
    """Oracle: the length of a shortest string on which the two automata differ — the
    last event taken by one only, the state's name, or (``enabled``) the events enabled
    where they are — by breadth-first search over their product (None: they never do)."""
    dm, di = model.delta_table(), impl.delta_table()
    ie = [impl.events.index(name) for name in model.events]

    def differ(p: int, q: int) -> bool:
        return model.states[p] != impl.states[q] or (
            enabled and any((dm[p, e] < 0) != (di[q, ie[e]] < 0) for e in range(len(ie))))

    start = (model.initial_index, impl.initial_index)
    if differ(*start):
        return 0
    seen, queue = {start}, deque([(start, 0)])
    while queue:
        (p, q), n = queue.popleft()
        for e in range(len(ie)):
            p2, q2 = int(dm[p, e]), int(di[q, ie[e]])
            if (p2 < 0) != (q2 < 0):
                return n + 1
            if p2 >= 0 and (p2, q2) not in seen:
                if differ(p2, q2):
                    return n + 1
                seen.add((p2, q2))
                queue.append(((p2, q2), n + 1))
    return None


@given(small)
@settings(NESTED, max_examples=40)
def test_model_test_passes_the_model_itself(a):
    res = model_test(a, AutomatonAdapter(a), max_examples=5, steps=10)
    assert res.transitions_covered == res.transitions == int(reachable_mask(a)[a.src].sum())


@st.composite
def model_and_mutant(draw):
    a = draw(automata(states=(2, 6), events=(1, 3)))
    ts = a.transitions
    kind = draw(st.sampled_from(["redirect", "drop", "add"]))
    if kind != "add" and ts:
        i = draw(st.integers(0, len(ts) - 1))
        s, e, d = ts[i]
        ts = ts[:i] + ts[i + 1:]
        if kind == "redirect":
            ts.append((s, e, draw(st.sampled_from([q for q in a.states if q != d]))))
    else:
        free = [(q, e) for q in a.states for e in a.events if a.run([e], a.state_index(q))
                is None]
        if free:
            q, e = draw(st.sampled_from(free))
            ts = [*ts, (q, e, draw(st.sampled_from(a.states)))]
    return a, Automaton(a.states, a.event_objects, ts, a.initial, a.marked, name="mutant")


@pytest.mark.parametrize("enabled", [True, False], ids=["enabled()", "fire only"])
@given(case=model_and_mutant())
@settings(NESTED, max_examples=80)
def test_model_test_finds_the_shortest_disagreement_with_a_mutant(case, enabled):
    model, mutant = case
    want = _shortest_disagreement(model, mutant, enabled)
    adapter = AutomatonAdapter(mutant, enabled=enabled)
    if want is None:
        model_test(model, adapter, max_examples=5, steps=10)
        return
    with pytest.raises(ModelDisagreement) as e:
        model_test(model, adapter, max_examples=5, steps=10)
    assert len(e.value.events) == want
    q, qi = model.run(e.value.events[:-1]), mutant.run(e.value.events[:-1])
    assert q is not None and qi is not None  # both agree up to the last event


class _CountingBug(AutomatonAdapter):
    """Refuses s24 once it has fired six events: state it does not report."""

    def reset(self) -> None:
        super().reset()
        self.fired = 0

    def fire(self, event: str) -> bool:
        self.fired += 1
        return False if event == "s24" and self.fired > 6 else super().fire(event)


def test_model_test_finds_hidden_state_by_random_walks_and_shrinks():
    G = des_auv.load_packaged("G")
    with pytest.raises(ModelDisagreement) as e:
        model_test(G, _CountingBug(G), max_examples=200)
    assert e.value.kind == "refused" and e.value.events[-1] == "s24"
    assert len(e.value.events) == 7  # six events fired before, none of them removable
    assert "random walk" in str(e.value)


def test_model_test_names_every_kind_of_disagreement():
    door = Automaton(["shut", "open"], ["push", "pull"],
                     [("shut", "push", "open"), ("open", "pull", "shut")], "shut",
                     name="door")

    class Raising(AutomatonAdapter):
        def fire(self, event):
            if event == "pull":
                raise RuntimeError("stuck")
            return super().fire(event)

    class NoAnswer(AutomatonAdapter):
        def fire(self, event):
            super().fire(event)

    class Lying(AutomatonAdapter):
        def enabled(self):
            return {"push", "pull"}

    class WrongStart(AutomatonAdapter):
        def reset(self):
            self.q = 1

    cases = [(Raising(door), "raised", ("pull",), "RuntimeError: stuck"),
             (NoAnswer(door), "raised", ("pull",), "returned None"),
             (Lying(door), "enabled", (), "implementation enables pull"),
             (WrongStart(door), "state", (), "after reset")]
    for adapter, kind, string, text in cases:
        with pytest.raises(ModelDisagreement, match=text) as e:
            model_test(door, adapter, max_examples=5)
        assert (e.value.kind, e.value.events) == (kind, string), type(adapter).__name__
    with pytest.raises(TypeError, match="reset"):
        model_test(door, object())


def test_model_machine_runs_as_a_test_case():
    door = Automaton(["shut", "open"], ["push", "pull"],
                     [("shut", "push", "open"), ("open", "pull", "shut")], "shut")
    case = model_machine(door, AutomatonAdapter(door)).TestCase("runTest")
    case.settings = settings(max_examples=10, stateful_step_count=10)
    case.runTest()


# ------------------------------------------------- the generated C code, model-tested
def _compiler() -> None:
    from des_auv.codegen import compiler

    if compiler() is None:
        pytest.skip("no C compiler (make test installs Debian's gcc): the generated code "
                    "cannot be built")


def test_the_generated_supervisor_code_is_the_closed_loop():
    from des_auv.codegen import loop_for
    from des_auv.resources import packaged_spec
    from des_auv.testing import CompiledAdapter

    _compiler()
    Gc = des_auv.load_packaged("Gc")
    M = des_auv.load_supervisor(packaged_spec("M"))
    loop = loop_for(Gc, M)
    res = model_test(loop, CompiledAdapter.build(Gc, M, prefix="mbt_mgc"), max_examples=30)
    assert res.transitions_covered == res.transitions == loop.n_transitions == 3278
    assert res.pairs == loop.n_states and res.cover_complete


def test_wrongly_generated_code_is_caught_with_its_shortest_string():
    """Code generated from a wrong G (Σ41 leads back to S2, not S1) against G: the
    string the paper's livelock starts with, the state the code reports wrong."""
    from des_auv.testing import CompiledAdapter

    _compiler()
    G = des_auv.load_packaged("G")
    wrong = Automaton(G.states, G.event_objects,
                      [(s, e, "S2" if e == "s41" else d) for s, e, d in G.transitions],
                      G.initial, G.marked, name="G")
    code = CompiledAdapter.build(wrong, prefix="mbt_wrong")
    with pytest.raises(ModelDisagreement) as e:
        model_test(G, code)
    assert (e.value.events, e.value.kind) == (("s12", "s24", "s41"), "state")
    assert (e.value.model_state, e.value.implementation_state) == ("S1", "S2")
    with pytest.raises(ModelDisagreement) as e:  # states unread: its enabled set differs
        model_test(G, code, states=False)
    assert e.value.kind == "enabled" and e.value.events == ("s12", "s24", "s41")


def test_runs_are_the_same_behind_the_public_map(monkeypatch):
    """Without the engine's draw_bytes the same decoding runs behind st.binary().map():
    the same strings, shrunk the same way."""
    from des_auv.testing import strategies

    monkeypatch.setattr(strategies, "_FAST", False)
    G = des_auv.load_packaged("G")
    r = find(strategies.runs(G, max_len=20), lambda r: "s41" in r.events)
    assert r.events == ("s12", "s24", "s41")
    w = find(strategies.words(["a", "b"], max_len=4), lambda w: w.count("b") >= 2)
    assert w == ("b", "b")


def test_model_test_of_an_automaton_without_events():
    one = Automaton(["only"], [], [], "only", name="still")
    res = model_test(one, AutomatonAdapter(one))
    assert (res.transitions, res.examples) == (0, 0)


def test_a_run_reads_as_its_string():
    G = des_auv.load_packaged("G")
    lasso = find(lassos(G), lambda lv: "s41" in lv.cycle.events)
    assert G.run(lasso.prefix + lasso.cycle + lasso.cycle) == G.run(lasso.prefix)
    assert lasso.cycle == ("s12", "s24", "s41") and list(lasso.cycle) == ["s12", "s24", "s41"]
    assert lasso.cycle[-1] == "s41" and len(lasso.cycle) == 3
    assert ("s01",) + lasso.cycle == ("s01", "s12", "s24", "s41")
    assert {lasso.cycle: 1}[("s12", "s24", "s41")] == 1
