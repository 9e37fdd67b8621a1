"""Partial observation: observer, normality, supnorm, supcon_normal and observability —
laws, a brute-force oracle on short strings, and libFAUDES (IsNormal, SupNorm,
SupConNorm) on seeded random pairs."""

from __future__ import annotations

import itertools

import pytest

import des_auv
from des_auv import Automaton, Event
from des_auv.algorithms.control import align_spec
from des_auv.algorithms.observation import (
    generated,
    is_normal,
    observability,
    observer,
    supcon_normal,
    supnorm,
)
from des_auv.errors import DesError
from tests.conftest import oracle
from testsupport.faudes_oracle import to_faudes
from testsupport.oracle_cases import plant_and_spec

ORACLE_PAIRS = 300


def _candidate(g: Automaton, k: Automaton) -> Automaton:
    kk, _ = align_spec(g, k)
    return des_auv.trim(des_auv.product(g, kk))


def _strings(aut: Automaton, length: int, marked: bool = False) -> set[tuple[str, ...]]:
    out: set[tuple[str, ...]] = set()
    for n in range(length + 1):
        for s in itertools.product(aut.events, repeat=n):
            q = aut.run(s)
            if q is not None and (not marked or aut.marked_mask[q]):
                out.add(s)
    return out


def test_observer_is_the_projection_with_sets_of_states():
    a = Automaton(["p", "q", "r"], [Event("u", observable=False), "x"],
                  [("p", "u", "q"), ("q", "x", "r")], "p", ["r"])
    obs = observer(a)
    assert obs.states == ("{p,q}", "{r}") and obs.events == ("x",)
    assert observer(a, ["x", "u"]).n_states == 3
    with pytest.raises(DesError, match="'z' is not an event"):
        observer(a, ["z"])


@pytest.mark.parametrize("seed", range(60))
def test_observability_witness_and_brute_force(seed):
    g, k = plant_and_spec(seed, max_plant=4, max_spec=3, max_events=3, unobservable=0.4)
    h = des_auv.trim(des_auv.parallel(g, align_spec(g, k)[0]))
    res = observability(g, k)
    obs = {e.name for e in g.event_objects if e.observable}
    kbar = _strings(h, 4) if h.n_states else set()
    lg = _strings(g, 5)
    km = _strings(h, 4, marked=True) if h.n_states else set()
    lm = _strings(g, 4, marked=True)

    def p(s):
        return tuple(e for e in s if e in obs)

    violated = False
    for s, t in itertools.product(kbar, kbar):
        if p(s) != p(t):
            continue
        for e in g.events:
            if g.event(e).controllable and s + (e,) in kbar and t + (e,) in lg \
                    and len(t) < 4 and t + (e,) not in kbar:
                violated = True
        if s in km and t in lm and t not in km:
            violated = True
    if res.holds:
        assert not violated
    else:  # the witness is a real violation
        assert p(res.string) == p(res.other)
        assert h.run(res.string) is not None and h.run(res.other) is not None
        if res.event is not None:
            assert h.run(res.string + (res.event,)) is not None
            assert h.run(res.other + (res.event,)) is None
            assert g.run(res.other + (res.event,)) is not None
        else:
            assert h.marked_mask[h.run(res.string)] and not h.marked_mask[h.run(res.other)]


@pytest.mark.parametrize("seed", range(80))
def test_supnorm_and_supcon_normal_laws(seed):
    g, k = plant_and_spec(seed, unobservable=0.4)
    kk = _candidate(g, k)
    sn = supnorm(g, kk, closed=True)
    if sn.n_states:
        assert des_auv.language_included(sn, generated(des_auv.product(g, kk)))
        assert is_normal(g, des_auv.trim(sn), marked=False) or not des_auv.trim(sn).marked
    sc = supcon_normal(g, k)
    if sc.n_states:
        assert des_auv.language_included(sc, kk)
        assert des_auv.is_controllable(g, sc)
        assert is_normal(g, sc, marked=False)
        assert des_auv.is_nonblocking(sc)


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


def _to_faudes_obs(a: Automaton):
    g = to_faudes(a)
    for e in a.event_objects:
        if not e.observable:
            g.ClrObservable(e.name)
    return g


def _obs_set(g: Automaton):
    s = faudes.EventSet()
    for e in g.event_objects:
        if e.observable:
            s.Insert(e.name)
    return s


def _same(r, ours: Automaton) -> bool:
    fo = to_faudes(ours)
    rc, oc = faudes.System(r), faudes.System(fo)
    faudes.PrefixClosure(rc)
    faudes.PrefixClosure(oc)
    return bool(faudes.LanguageEquality(r, fo) and faudes.LanguageEquality(rc, oc))


def test_is_normal_equals_libfaudes():
    disagree = []
    for seed in range(ORACLE_PAIRS):
        g, k = plant_and_spec(seed, unobservable=0.4)
        kk = _candidate(g, k)
        if faudes.IsNormal(_to_faudes_obs(g), _obs_set(g), to_faudes(kk)) != \
                is_normal(g, kk):
            disagree.append(seed)
    assert disagree == []


def test_normality_witness_is_a_string_the_candidate_lacks():
    found = 0
    for seed in range(ORACLE_PAIRS):
        g, k = plant_and_spec(seed, unobservable=0.4)
        kk = _candidate(g, k)
        res = des_auv.algorithms.observation.normality(g, kk)
        if res.holds:
            continue
        found += 1
        q = g.run(res.string)
        assert q is not None and g.marked_mask[q]  # in Lm(plant)
        qk = kk.run(res.string)
        assert qk is None or not kk.marked_mask[qk]  # not in K
        obs = {e.name for e in g.event_objects if e.observable}
        assert [e for e in res.string if e in obs] == [e for e in res.looks_like if e in obs]
        assert kk.marked_mask[kk.run(res.looks_like)]
    assert found > 10


@pytest.mark.parametrize("closed", [False, True])
def test_supnorm_equals_libfaudes(closed):
    disagree = []
    for seed in range(ORACLE_PAIRS):
        g, k = plant_and_spec(seed, unobservable=0.4)
        kk = _candidate(g, k)
        r = faudes.System()
        (faudes.SupNormClosed if closed else faudes.SupNorm)(
            _to_faudes_obs(g), _obs_set(g), to_faudes(kk), r)
        if not _same(r, supnorm(g, kk, closed=closed)):
            disagree.append(seed)
    assert disagree == []


def test_supcon_normal_equals_libfaudes():
    """libFAUDES reads the plant's language as the closure of its marked language, so
    both get the trim plant (ours otherwise takes L(plant), as supcon does)."""
    disagree, nonempty = [], 0
    for seed in range(ORACLE_PAIRS):
        g, k = plant_and_spec(seed, unobservable=0.4)
        t = des_auv.trim(g)
        if t.n_states:
            g = t
        fk = to_faudes(k)
        fg = _to_faudes_obs(g)
        faudes.InvProject(fk, fg.Alphabet())
        r = faudes.System()
        faudes.SupConNorm(fg, fk, r)
        ours = supcon_normal(g, k)
        nonempty += ours.n_states > 0
        if not _same(r, ours):
            disagree.append(seed)
    assert disagree == []
    assert nonempty > ORACLE_PAIRS // 10


@pytest.mark.parametrize("ext", ["gen", "wmod", "fsm", "json", "yaml"])
def test_observability_survives_every_format_that_carries_it(tmp_path, ext):
    a = des_auv.load("tests/data/diagnosis/sonar_silent.yaml")
    p = tmp_path / f"m.{ext}"
    des_auv.save(a, p)
    b = des_auv.load(p)
    assert [e.name for e in b.event_objects if not e.observable] == ["sonar_fail"]


@pytest.mark.parametrize("xml", [True, False])
def test_observability_read_from_libfaudes_files(tmp_path, xml):
    g = faudes.System()
    g.InsControllableEvent("c")
    g.InsEvent("u")
    g.ClrObservable("u")
    g.InsState("a")
    g.SetInitState("a")
    g.SetTransition("a", "u", "a")
    g.SetTransition("a", "c", "a")
    path = str(tmp_path / "f.gen")
    (g.XWrite if xml else g.Write)(path)
    b = des_auv.load(path)
    assert {e.name: (e.controllable, e.observable) for e in b.event_objects} == \
        {"c": (True, True), "u": (False, False)}
