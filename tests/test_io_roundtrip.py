"""Every writer is exact or refuses: over generated names (spaces, tabs, quotes, digits
only, dots, markup characters, unicode) an automaton written in one format and read
back — and then written in another and read back — has the same states, events,
partition, transitions, initial and marked states, or the write is refused with a
DesError that says why.  libFAUDES itself reads our .gen files back to the same
generator."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv import DesError, Event, State
from des_auv.io import REGISTRY, Carry, dumps, loads
from tests.conftest import oracle
from testsupport.faudes_oracle import lists

WRITABLE = sorted(n for n, f in REGISTRY.items() if f.readable and f.writable)
# Characters that break naive writers: white space, quotes, markup, comment starters,
# separators, unicode letters and symbols, a right-to-left mark.
TRICKY = " \t\"'<>&#%;,:.=+-_$@()[]{}\\/|*!?~`^" + "üßΣσ→中\u202e"
NAME = st.one_of(
    st.text(st.sampled_from("abcXYZ019" + TRICKY), min_size=1, max_size=8),
    st.from_regex(r"[0-9]{1,4}", fullmatch=True),  # digits only: indices in some formats
    st.from_regex(r"[a-z]{1,3}(\.[a-z0-9]{1,3}){1,2}", fullmatch=True),  # dotted
    st.sampled_from(["plant", "event", "location", "initial", "marked", "true", "if", "#1",
                     "EVENTS", "Consecutive", "States", "-", "1e5", "0x1F", "null"]),
)


@st.composite
def named_automata(draw: st.DrawFn) -> des_auv.Automaton:
    """A small deterministic automaton whose state and event names are drawn from NAME."""
    states = draw(st.lists(NAME, min_size=1, max_size=5, unique=True))
    enames = draw(st.lists(NAME, min_size=1, max_size=4, unique=True))
    events = [Event(e, controllable=draw(st.booleans())) for e in enames]
    triples = []
    for s in states:
        for e in enames:
            if draw(st.booleans()):
                triples.append((s, e, draw(st.sampled_from(states))))
    marked = [s for s in states if draw(st.booleans())]
    # Every event used and the initial state first: what every format can carry.
    used = {e for _, e, _ in triples}
    events = [ev for ev in events if ev.name in used] or events[:1]
    if not triples:
        triples = [(states[0], events[0].name, states[0])]
    return des_auv.Automaton([State(s) for s in states], events, triples, states[0], marked,
                             name="rt")


def structure(a: des_auv.Automaton) -> tuple:
    return (set(a.states), {(e.name, e.controllable) for e in a.event_objects},
            set(a.transitions), a.initial, set(a.marked))


def _through(a: des_auv.Automaton, fmt: str) -> des_auv.Automaton | None:
    """``a`` written as ``fmt`` and read back; None when the writer refused."""
    try:
        text = dumps(a, fmt)
    except DesError:
        return None
    back = loads(text, fmt)
    assert isinstance(back, des_auv.Automaton)
    return back


def _carries_all(fmt: str) -> bool:
    return Carry.UNUSED_EVENTS in REGISTRY[fmt].carries


@pytest.mark.parametrize("fmt", WRITABLE)
@settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow])
@given(a=named_automata())
def test_each_writer_is_exact_or_refuses(fmt, a):
    back = _through(a, fmt)
    if back is not None:
        assert structure(back) == structure(a), dumps(a, fmt)


@settings(max_examples=400, suppress_health_check=[HealthCheck.too_slow])
@given(a=named_automata(), first=st.sampled_from(WRITABLE), second=st.sampled_from(WRITABLE))
def test_every_format_pair_is_exact_or_refuses(a, first, second):
    mid = _through(a, first)
    assume(mid is not None)
    assert mid is not None
    back = _through(mid, second)
    if back is not None:
        assert structure(back) == structure(a)


# Names that every format must carry (refusing them would be a defect, not honesty).
PLAIN = st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,6}", fullmatch=True)


@pytest.mark.parametrize("fmt", WRITABLE)
@settings(max_examples=60)
@given(states=st.lists(PLAIN, min_size=1, max_size=5, unique=True),
       events=st.lists(PLAIN, min_size=1, max_size=3, unique=True))
def test_plain_names_are_never_refused(fmt, states, events):
    triples = [(s, events[i % len(events)], states[(i + 1) % len(states)])
               for i, s in enumerate(states)]
    used = {e for _, e, _ in triples}
    a = des_auv.Automaton(states, [Event(e) for e in events if e in used], triples,
                          states[0], states[:1], name="plain")
    back = _through(a, fmt)
    assert back is not None, f"{fmt} refused plain names {states} {events}"
    assert structure(back) == structure(a)


def test_yaml_and_json_never_refuse_a_name():
    a = des_auv.Automaton(["a b", "\t", "\"q'", "7", "x.y", "Σ→中", "#1", "-"],
                          [Event(" e 1 "), Event("<&>", controllable=False)],
                          [("a b", " e 1 ", "\t"), ("\t", "<&>", "7"), ("7", " e 1 ", "#1")],
                          "a b", ["-"])
    for fmt in ("yaml", "json"):
        assert loads(dumps(a, fmt), fmt) == a


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


@settings(max_examples=120, deadline=None)
@given(a=named_automata())
def test_libfaudes_reads_our_gen_back(a, tmp_path_factory):
    try:
        text = dumps(a, "gen")
    except DesError:
        assume(False)
        return
    path = tmp_path_factory.mktemp("rt") / "a.gen"
    path.write_text(text, encoding="utf-8")
    got = lists(faudes.System(str(path)))
    assert got == {"states": set(a.states), "events": set(a.events),
                   "controllable": a.controllable, "transitions": set(a.transitions),
                   "initial": {a.initial}, "marked": set(a.marked)}
