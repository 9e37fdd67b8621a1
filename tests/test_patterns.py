"""The pattern matchers (des_auv.algorithms.patterns): KMP's, and the one that reads a
pattern through interleaved events, against regular expressions on random strings."""

from __future__ import annotations

import re

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from des_auv import DesError, Event
from des_auv.algorithms.patterns import interleaved_delta, kmp_delta, pattern_monitor

ALPHABET = ["a", "b", "c", "d"]


def _regex(word: list[str], interleaved: list[str]) -> re.Pattern[str]:
    """Σ* w1 I* w2 I* … I* wL over one-letter events."""
    gap = f"[{''.join(interleaved)}]*" if interleaved else ""
    return re.compile(gap.join(re.escape(x) for x in word))


@settings(max_examples=400, deadline=None)
@given(pattern=st.lists(st.sampled_from(ALPHABET), min_size=1, max_size=4),
       repeats=st.integers(1, 3),
       interleaved=st.lists(st.sampled_from(ALPHABET), max_size=2, unique=True),
       text=st.lists(st.sampled_from(ALPHABET), max_size=30))
def test_the_matcher_finds_exactly_the_interleaved_word(pattern, repeats, interleaved, text):
    word = pattern * repeats
    try:
        mon = pattern_monitor([Event(e) for e in ALPHABET], pattern, repeats,
                              interleaved=interleaved)
    except DesError as exc:  # refused: no matcher of len(word) + 1 states
        assert "two ways to have matched" in str(exc)
        assume(False)
    got = mon.states[mon.run(text)] == "matched"
    assert got == bool(_regex(word, interleaved).search("".join(text)))


def test_without_interleaved_events_it_is_kmp():
    for word in (["a", "b", "a", "b"], ["a", "a", "b"], ["c"], ["a", "b", "c", "a", "b"]):
        assert kmp_delta(word, ALPHABET, ()) == kmp_delta(word, ALPHABET)


def test_the_papers_cycle_through_handovers():
    word = ["s12", "s24", "s41"] * 3
    events = ["s12", "s24", "s41", "s42", "sg", "s13"]
    delta = kmp_delta(word, events, ["s24", "s42"])
    cycle, with_handover = ["s12", "s24", "s41"], ["s12", "s24", "s42", "s24", "s41"]
    seen_in_a_u_trap = cycle + with_handover + cycle
    j = 0
    for e in seen_in_a_u_trap:
        j = delta[j][e] if j < len(word) else j
    assert j == len(word)
    # KMP alone loses it at the hand-over
    plain = kmp_delta(word, events)
    j = 0
    for e in seen_in_a_u_trap:
        j = plain[j][e] if j < len(word) else j
    assert j < len(word)
    # progress (Σg) still breaks it
    j = 0
    for e in [*cycle, "sg", *cycle, *cycle]:
        j = delta[j][e] if j < len(word) else j
    assert j < len(word)


def test_an_ambiguous_interleaving_is_refused():
    with pytest.raises(DesError, match="two ways to have matched"):
        interleaved_delta(["c", "b", "c", "c", "b", "c"], ALPHABET, ["b"])
