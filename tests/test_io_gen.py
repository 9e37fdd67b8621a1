from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given

import des_auv
from des_auv import DesError, SpecError
from des_auv.io.gen import generate_gen, parse_gen
from tests.conftest import DATA
from tests.faudes_oracle import closure, lists, to_faudes
from tests.strategies import automata

faudes = pytest.importorskip("faudes", reason="libFAUDES oracle: pip install faudes")


def test_reads_the_libfaudes_example():
    a = des_auv.load(DATA / "faudes_machine.gen")
    assert a.name == "machine"
    assert a.states == ("idle", "busy", "down")
    assert a.controllable == {"a", "c", "d"} and a.uncontrollable == {"b"}
    assert set(a.transitions) == {("idle", "a", "busy"), ("busy", "b", "down"),
                                  ("busy", "d", "idle"), ("down", "c", "idle")}
    assert a.initial == "idle" and a.marked == {"idle"}


GEN = """<Generator name="m" ftype="System">
<Alphabet>
a +C+ b u +o+
</Alphabet>
<States>
idle "5" x
</States>
<TransRel>
idle a "5"
"5" b idle
x u idle
</TransRel>
<InitStates>
idle
</InitStates>
<MarkedStates/>
</Generator>
"""


def test_quoted_names_attributes_and_empty_sections():
    a = parse_gen(GEN, "m.gen")
    assert a.states == ("idle", "5", "x")
    assert not a.event("u").observable and a.event("a").controllable
    assert a.marked == frozenset()


def test_indices_consecutive_and_old_style_name():
    text = """<Generator> "old"
% a comment
<Alphabet> a </Alphabet>
<States> <Consecutive> 1 3 </Consecutive> </States>
<TransRel> 1 a 2 2 a 3 </TransRel>
<InitStates> 1 </InitStates>
<MarkedStates> 3 </MarkedStates>
</Generator>"""
    a = parse_gen(text, "old.gen")
    assert a.name == "old" and a.states == ("1", "2", "3")
    assert a.transitions == [("1", "a", "2"), ("2", "a", "3")]


BAD = [
    (GEN.replace("</TransRel>", ""), "m.gen:13: expected </TransRel>, found <InitStates>"),
    (GEN.replace("</Generator>", ""), "m.gen:1: <Generator> is never closed"),
    (GEN.replace("x u idle", "x u nowhere"), "m.gen:11: transition uses unknown state 'nowhere'"),
    (GEN.replace("x u idle", "x s99 idle"), "m.gen:11: transition uses unknown event 's99'"),
    (GEN.replace("x u idle", "x u"), "m.gen:12: malformed transition: expected a name, found "
     "</TransRel> (a transition is 'source event target')"),
    (GEN.replace("idle a \"5\"", "idle a \"5\"\nidle a x"),
     "m.gen:8: nondeterministic: state 'idle' has two transitions on event 'a' (to '5' and to "
     "'x') (transition 2 of <TransRel>)"),
    (GEN.replace("+o+", "+Q+"), "m.gen:3: unknown event attribute '+Q+' (known flags: C c O o F "
     "f A a)"),
    (GEN.replace("<InitStates>\nidle\n</InitStates>", "<InitStates>\n</InitStates>"),
     "m.gen:15: no initial state (<InitStates> is empty)"),
    (GEN.replace("<InitStates>\nidle\n", "<InitStates>\nidle x\n"),
     "m.gen:13: 2 initial states ['idle', 'x'] (exactly one is allowed)"),
    (GEN.replace("a +C+ b", "a +C+ b a"), "m.gen:3: event 'a' declared twice with different "
     "attributes"),
    (GEN.replace("idle \"5\" x", "idle \"5\" x idle"), "m.gen:5: duplicate state name 'idle' in "
     "<States>"),
    (GEN.replace("<Alphabet>", "<Alfabet>"), "m.gen:2: expected <Alphabet>, found <Alfabet>"),
    ("", "m.gen:1: expected <Generator>, found the end of the file"),
    (GEN.replace('idle "5" x', 'idle "5 x'), "m.gen:6: unterminated quoted string"),
    (GEN + "junk", "m.gen:18: unexpected 'junk' after </Generator>"),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_bad_gen_names_file_and_line(text, message):
    with pytest.raises(SpecError) as ei:
        parse_gen(text, "m.gen")
    assert str(ei.value) == message


def test_large_plain_sections_take_the_fast_path_and_agree():
    n = 3000
    names = [f"s{i}" for i in range(n)]
    trans = [(f"s{i}", "a" if i % 2 else "bb", f"s{(i * 7) % n}") for i in range(n)]
    text = ("<Generator name=\"big\">\n<Alphabet> a +C+ bb </Alphabet>\n<States>\n"
            + "\n".join(names) + "\n</States>\n<TransRel>\n"
            + "\n".join(" ".join(t) for t in trans) + "\n</TransRel>\n<InitStates> s0 "
            "</InitStates>\n<MarkedStates>\n" + "\n".join(names[::2]) + "\n</MarkedStates>\n"
            "</Generator>\n")
    a = parse_gen(text, "big.gen")
    assert sorted(a.transitions) == sorted(trans)
    assert a.marked == frozenset(names[::2])
    # A quote forces the token-by-token reader: same result.
    b = parse_gen(text.replace("s1 a", '"s1" a'), "big.gen")
    assert b == a
    bad = text.replace("s5 a", "s5 zz")
    with pytest.raises(SpecError, match="transition uses unknown event 'zz'"):
        parse_gen(bad, "big.gen")


@given(automata(labels=True))
def test_gen_round_trip_is_exact(a):
    back = parse_gen(generate_gen(a), "x.gen")
    assert back.states == a.states and back.event_objects == tuple(
        des_auv.Event(e.name, e.controllable, e.observable) for e in a.event_objects)
    assert back.transitions == a.transitions
    assert back.initial == a.initial and back.marked == a.marked


def test_unwritable_names_are_refused(tmp_path: Path):
    a = des_auv.Automaton(["x y"], ["a"], [], "x y")
    with pytest.raises(DesError, match="state name 'x y' cannot be written to .gen"):
        des_auv.save(a, tmp_path / "a.gen")


@given(automata(labels=True))
def test_libfaudes_reads_what_we_write_with_the_same_language(tmp_path_factory, a):
    path = tmp_path_factory.mktemp("gen") / "a.gen"
    des_auv.save(a, path)
    g = faudes.System(str(path))
    ours = to_faudes(a)
    assert lists(g) == lists(ours)
    assert faudes.LanguageEquality(g, ours)
    assert faudes.LanguageEquality(closure(g), closure(ours))
    assert lists(g)["controllable"] == set(a.controllable)


def test_we_read_what_libfaudes_writes(tmp_path: Path, G):
    path = tmp_path / "G.gen"
    to_faudes(G).Write(str(path))
    back = des_auv.load(path)
    assert set(back.transitions) == set(G.transitions)
    assert back.controllable == G.controllable and back.marked == G.marked
