from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv import DesError, SpecError
from des_auv.io.gen import generate_gen, parse_gen, read_gen_bytes
from tests.conftest import DATA, ROOT, oracle
from tests.strategies import automata
from testsupport.faudes_oracle import closure, lists, to_faudes

faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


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
    # libFAUDES skips sections it meets after a transition (as attributes), so a missing
    # </TransRel> is noticed at the end of the generator.
    (GEN.replace("</TransRel>", ""), "m.gen:17: expected </TransRel>, found </Generator>"),
    (GEN.replace("</Generator>", ""), "m.gen:18: </Generator> expected, found the end of "
     "the file"),
    (GEN.replace("x u idle", "x u nowhere"), "m.gen:11: transition uses unknown state 'nowhere'"),
    (GEN.replace("x u idle", "x s99 idle"), "m.gen:11: transition uses unknown event 's99'"),
    (GEN.replace("x u idle", "x u"), "m.gen:12: malformed transition: expected a state, found "
     "</TransRel>"),
    (GEN.replace("idle \"5\" x", "idle \"5\" x idle"), "m.gen:6: state 'idle' (index 4) "
     "appears twice in <States>"),
    (GEN.replace("<Alphabet>", "<Alfabet>"), "m.gen:2: expected <States> or <TransRel>, found "
     "<Alfabet>"),
    ("", "m.gen:1: section <Generator> expected, found the end of the file"),
    (GEN.replace('idle "5" x', 'idle "5 x'), "m.gen:6: unterminated quoted string"),
    (GEN.replace("<InitStates>\nidle", "<InitStates>\nidle#2"), "m.gen:14: <InitStates>: "
     "'idle#2' — no '#index' suffix is allowed here"),
    (GEN.replace("<States>\nidle", "<States>\nidle#9"), "m.gen:6: <States> mixes names with "
     "and without '#index'"),
]

# Files libFAUDES reads — and so do we, the same way (tests/test_io_gen_libfaudes checks
# each against libFAUDES itself).
ACCEPTED = {
    "nondeterministic": GEN.replace("idle a \"5\"", "idle a \"5\"\nidle a x"),
    "unknown flags are ignored": GEN.replace("+o+", "+Qo+"),
    "hex flags": GEN.replace("u +o+", "u 0x01 v 0x03"),
    "no initial state": GEN.replace("<InitStates>\nidle\n</InitStates>",
                                    "<InitStates>\n</InitStates>"),
    "two initial states": GEN.replace("<InitStates>\nidle\n", "<InitStates>\nidle x\n"),
    "an event declared twice": GEN.replace("a +C+ b", "a +C+ b a"),
    "trailing text": GEN + "junk",
    "a bare integer is an index": GEN.replace("x u idle", "3 u 1"),
    "short section names": GEN.replace("Alphabet>", "A>").replace("TransRel>", "T>")
    .replace("InitStates>", "I>").replace("MarkedStates/", "M/"),
    "name#index": GEN.replace("idle \"5\" x", "idle#7 \"5#3\" x#1"),
    "consecutive": GEN.replace("idle \"5\" x", "idle \"5\" x <Consecutive> 4 6 "
                                                "</Consecutive>"),
    "unquoted generator name": GEN.replace('<Generator name="m" ftype="System">',
                                           "<Generator> m"),
    "states from the transitions": GEN.replace("<States>\nidle \"5\" x\n</States>\n", ""),
    "an empty state name is an anonymous state": GEN.replace('idle "5" x', 'idle "5" x ""'),
    "printable ASCII names and entities": GEN.replace(
        'idle "5" x', 'idle "5" x "a&lt;b" \'c\' d&amp;e! "&apos;"'),
    "attributes skipped": GEN.replace("idle \"5\" x", "idle +Q+ \"5\" 0x07 x"),
    "xml flavour": """<?xml version="1.0" encoding="ISO-8859-1"?>
<Generator name="m" ftype="System">
<Alphabet><Event name="a"><Controllable/></Event><Event name="u"><Observable value="false"/>
</Event></Alphabet>
<StateSet><State id="1" name="idle"><Initial/><Marked/></State><State id="2" name="q"/>
<State id="3"/></StateSet>
<TransitionRelation><Transition x1="1" event="a" x2="2"/><Transition x1="2" event="u"
x2="3"/></TransitionRelation>
</Generator>
""",
}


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


def _big(n: int = 3000, marked: str | None = None, init: str = "s0") -> str:
    names = [f"s{i}" for i in range(n)]
    trans = [(f"s{i}", "a" if i % 2 else "bb", f"s{(i * 7) % n}") for i in range(n)]
    return ("<Generator name=\"big\">\n<Alphabet> a +C+ bb </Alphabet>\n<States>\n"
            + "\n".join(names) + "\n</States>\n<TransRel>\n"
            + "\n".join(" ".join(t) for t in trans) + f"\n</TransRel>\n<InitStates> {init} "
            "</InitStates>\n<MarkedStates>\n"
            + ("\n".join(names[::3]) if marked is None else marked)
            + "\n</MarkedStates>\n</Generator>\n")


def test_fast_state_sets_by_name_and_index_agree_with_the_token_reader():
    """The fast path's <InitStates>/<MarkedStates>: names or indices (1-based) looked up
    at once; a quote anywhere sends the whole file token by token — same automaton."""
    by_name = parse_gen(_big(), "big.gen")
    assert by_name.initial == "s0" and by_name.marked == frozenset(
        f"s{i}" for i in range(0, 3000, 3))
    by_index = parse_gen(_big(marked="\n".join(str(i + 1) for i in range(0, 3000, 3)),
                              init="1"), "big.gen")
    assert by_index == by_name
    slow = parse_gen(_big().replace("s1 a", '"s1" a'), "big.gen")
    assert slow == by_name
    assert by_name.state_index("s2999") == 2999  # the name table is made on first use


@pytest.mark.parametrize("marked, message", [
    ("s1\nnope", "<MarkedStates> names unknown state 'nope'"),
    ("1\n3001", "<MarkedStates> names state index 3001, which is not a state"),
])
def test_fast_state_sets_name_the_culprit(marked: str, message: str) -> None:
    with pytest.raises(SpecError, match=re.escape(message)):
        parse_gen(_big(marked=marked), "big.gen")


def test_fast_states_then_mixed_state_set_falls_back():
    a = parse_gen(_big(marked="s3\n7"), "big.gen")  # a name and an index: token by token
    assert a.marked == frozenset({"s3", "s6"})


@given(automata(labels=True))
def test_gen_round_trip_is_exact(a):
    back = parse_gen(generate_gen(a), "x.gen")
    assert back.states == a.states and back.event_objects == tuple(
        des_auv.Event(e.name, e.controllable, e.observable) for e in a.event_objects)
    assert back.transitions == a.transitions
    assert back.initial == a.initial and back.marked == a.marked


def test_unwritable_names_are_refused(tmp_path: Path):
    # libFAUDES's SymbolTable::ValidSymbol: printable ASCII, no blanks, no '"', no '#'.
    for name, why in (("a#1", "it holds '#'"), ("a\tb", "it holds white space"),
                      ("a b", "it holds white space"), ('a"b', "it holds '\"'"),
                      ("\x01", "it holds a control character"),
                      ("Σ", "it holds the non-ASCII character 'Σ'")):
        for kind in ("state", "event"):
            a = (des_auv.Automaton([name], ["a"], [], name) if kind == "state"
                 else des_auv.Automaton(["q"], [name], [], "q"))
            with pytest.raises(DesError, match=re.escape(
                    f"{kind} name {name!r} cannot be written to .gen: {why}")):
                des_auv.save(a, tmp_path / "a.gen")
    assert not (tmp_path / "a.gen").exists()


@pytest.mark.parametrize(("text", "message"), [
    ('<Generator> "g" <Alphabet> "a b" </Alphabet> <States> q </States> <TransRel> '
     '</TransRel> <InitStates> q </InitStates> </Generator>',
     "m.gen:1: event name 'a b' is not a libFAUDES symbol: it holds white space"),
    ('<Generator> "g" <Alphabet> "" </Alphabet> <States> q </States> <TransRel> '
     '</TransRel> </Generator>', "m.gen:1: event name '' is not a libFAUDES symbol: it is empty"),
    ('<Generator> "g"\n<Alphabet> a </Alphabet>\n<States> q über </States> <TransRel> '
     '</TransRel> </Generator>',
     "m.gen:3: state name 'über' is not a libFAUDES symbol: it holds the non-ASCII "
     "character 'ü'"),
    ('<Generator> "g" <TransRel> q "x\ty" q </TransRel> </Generator>',
     "m.gen:1: event name 'x y' is not a libFAUDES symbol: it holds white space"),
])
def test_names_libfaudes_refuses_are_refused(tmp_path: Path, text, message):
    path = tmp_path / "m.gen"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DesError) as ei:
        des_auv.load(path)
    assert str(ei.value).replace(str(tmp_path) + "/", "") == message
    faudes = pytest.importorskip("faudes")
    with pytest.raises(Exception):  # noqa: B017 - libFAUDES refuses it too (its own type)
        faudes.System(str(path))


@pytest.mark.parametrize("case", sorted(ACCEPTED))
def test_files_libfaudes_reads_are_read_the_same_way(tmp_path: Path, case):
    pytest.importorskip("faudes", reason="libFAUDES oracle: pip install faudes")
    sys.path.insert(0, str(ROOT / "tools"))
    import survey_gen

    path = tmp_path / "m.gen"
    path.write_text(ACCEPTED[case])
    got = survey_gen.compare(path)
    assert got == {"status": "same"}, got


def test_the_papers_example_of_indices():
    # libFAUDES's tutorial/data/parallel_g1.gen: states "1" "3" "2" are indices 1, 2, 3;
    # the transition 1 g 3 goes to the state named "2".
    text = """<Generator> "G1" <Alphabet> "b" "g" "a" </Alphabet>
<States> "1" "3" "2" </States>
<TransRel> 1 "g" 3 1 "a" 1 2 "b" 2 2 "a" 1 3 "b" 3 3 "g" 2 3 "a" 2 </TransRel>
<InitStates> "1" </InitStates> <MarkedStates> "1" "2" </MarkedStates> </Generator>"""
    a = parse_gen(text, "parallel_g1.gen")
    assert ("1", "g", "2") in a.transitions and ("2", "g", "3") in a.transitions
    assert a.marked == {"1", "2"}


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


def _read_or_error(text: str) -> object:
    """What a reader makes of the file: the automaton's parts, or the error's words."""
    try:
        a = read_gen_bytes(text.encode(), "r.gen")
    except SpecError as exc:
        return str(exc)
    return (list(a.states), a.event_objects, a.transitions, a.initial, a.marked)


def _fast_and_token_reader(text: str, monkeypatch: pytest.MonkeyPatch) -> tuple[object, object]:
    """The file read as it comes (large sections on the fast path), then with every
    section token by token."""
    from des_auv.io import gen as gen_module
    fast = _read_or_error(text)
    with monkeypatch.context() as m:
        m.setattr(gen_module, "_FAST_MIN", 10**12)
        return fast, _read_or_error(text)


def _random_gen(seed: int, mutation: str) -> str:
    """A large generator of plain tokens (names of 1–24 bytes, many sharing their first
    eight, or bare indices), with one mutation that the fast path must treat exactly as
    the token reader does."""
    import numpy as np
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2500, 4000))
    k = int(rng.integers(1, 12))
    by_index = mutation == "indices"
    names = [str(i + 1) for i in range(n)] if by_index else [
        ("longprefix_" if i % 3 else "") + ("_" if i % 7 == 0 else "q") + str(i)
        + ("x" * int(rng.integers(0, 8)) if i % 5 == 0 else "") for i in range(n)]
    events = [("ev_long_name_" if j % 2 else "e") + str(j) for j in range(k)]
    rows = sorted({(int(rng.integers(n)), int(rng.integers(k)), int(rng.integers(n)))
                   for _ in range(3 * n)})
    seen: set[tuple[int, int]] = set()
    rows = [r for r in rows if (r[0], r[1]) not in seen and not seen.add((r[0], r[1]))]
    lines = [f"{names[s]} {events[e]} {names[d]}" for s, e, d in rows]
    if mutation == "duplicate transition":
        lines.insert(len(lines) // 2, lines[len(lines) // 3])
    if mutation == "unsorted":
        rng.shuffle(lines)
    if mutation == "nondeterministic":
        s, e, d = rows[len(rows) // 2]
        lines.append(f"{names[s]} {events[e]} {names[(d + 1) % n]}")
    if mutation == "unknown state":
        lines[len(lines) // 2] = lines[len(lines) // 2].replace(" ", " ", 1) + "zz"
    if mutation == "unknown event":
        s, _, d = rows[1]
        lines[1] = f"{names[s]} nope {names[d]}"
    if mutation == "index among names":
        lines[5] = "7 " + lines[5].split(" ", 1)[1]
    if mutation in ("libFAUDES's indices", "zero-padded index", "index 0", "index past the end",
                    "index with letters"):  # named states, the relation by index
        lines = [f"{s + 1} {events[e]} {d + 1}" for s, e, d in rows]
        bad = {"zero-padded index": "007", "index 0": "0", "index past the end": str(n + 1),
               "index with letters": "12a"}.get(mutation)
        if bad is not None:
            lines[len(lines) // 3] = f"{bad} " + lines[len(lines) // 3].split(" ", 1)[1]
    if mutation == "reserved name":
        names[len(names) // 2] = "inf"
    if mutation == "duplicate name":
        names[len(names) - 1] = names[0]
    if mutation == "ragged":
        lines.append(names[0])
    marked = " ".join(names[i] for i in range(0, n, 4))
    return (f'<Generator name="r{seed}">\n<Alphabet>\n'
            + " ".join(e + (" +C+" if j % 3 == 0 else "") for j, e in enumerate(events))
            + "\n</Alphabet>\n<States>\n" + "\n".join(names) + "\n</States>\n<TransRel>\n"
            + "\n".join(lines) + f"\n</TransRel>\n<InitStates> {names[0]} </InitStates>\n"
            f"<MarkedStates>\n{marked}\n</MarkedStates>\n</Generator>\n")


@pytest.mark.parametrize("mutation", [
    "none", "indices", "duplicate transition", "unsorted", "nondeterministic",
    "unknown state", "unknown event", "index among names", "reserved name",
    "duplicate name", "ragged", "libFAUDES's indices", "zero-padded index", "index 0",
    "index past the end", "index with letters"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fast_path_reads_what_the_token_reader_reads(monkeypatch, mutation, seed):
    """The compiled fast path (des_auv._accel.gen_scan) against the token-by-token reader on
    the same bytes: the same automaton, or the same error naming the same culprit."""
    from des_auv._accel import gen_scan as gen_fast
    text = _random_gen(seed, mutation)
    took: list[bool] = []
    real = gen_fast.transitions
    monkeypatch.setattr(gen_fast, "transitions",
                        lambda *a, **k: took.append((got := real(*a, **k)) is not None) or got)

    fast, slow = _fast_and_token_reader(text, monkeypatch)
    assert fast == slow
    if mutation in ("none", "indices", "duplicate transition", "unsorted", "nondeterministic",
                    "index among names", "libFAUDES's indices", "zero-padded index"):
        # the fast path read the transitions itself (without numba it declines, always)
        assert took == ([True] if gen_fast.applies() else [])


def test_a_large_file_libfaudes_wrote_takes_the_fast_path(tmp_path: Path, monkeypatch):
    """libFAUDES writes the relation of named states by index ("1 s1 2"): the fast path
    reads that too, and both readers agree with libFAUDES's own counts."""
    from des_auv.io import gen as gen_module
    from des_auv.io.token_names import TokenNames
    from testsupport.transfer_line import buffers, machines

    systems = []
    for p in machines(6) + buffers(6):
        des_auv.save(p, tmp_path / f"{p.name}.gen")
        systems.append(faudes.System(str(tmp_path / f"{p.name}.gen")))
    prod = systems[0]
    for g in systems[1:]:
        out = faudes.System()
        faudes.Parallel(prod, g, out)
        prod = out
    path = tmp_path / "product.gen"
    prod.Write(str(path))
    fast = des_auv.load(path)
    from des_auv._accel import gen_scan
    # the fast path read the states (without numba, the token reader did)
    assert isinstance(fast.states, TokenNames) == gen_scan.applies()
    monkeypatch.setattr(gen_module, "_FAST_MIN", 10**12)
    slow = des_auv.load(path)
    assert (fast.n_states, fast.n_transitions) == (prod.Size(), prod.TransRelSize())
    assert list(fast.states) == list(slow.states) and fast.transitions == slow.transitions
    assert fast.marked == slow.marked and fast.initial == slow.initial


@pytest.mark.parametrize("variant", ["plain", "then a named state", "then indices",
                                     "from 2", "marked by name", "unknown index",
                                     "two blocks"])
def test_anonymous_consecutive_states_read_as_the_token_reader_does(monkeypatch, variant):
    """``<Consecutive> 1 n </Consecutive>`` (what libFAUDES writes for anonymous states):
    the states are kept as their indices, not a million dictionary entries — the same
    automaton, or the same error, as the token reader gives."""
    n = 3000
    states = {"plain": f"<Consecutive> 1 {n} </Consecutive>",
              "then a named state": f"<Consecutive> 1 {n} </Consecutive> extra",
              "then indices": f"<Consecutive> 1 {n} </Consecutive> {n + 5} {n + 7}",
              "from 2": f"<Consecutive> 2 {n} </Consecutive>",
              "marked by name": f"<Consecutive> 1 {n} </Consecutive>",
              "unknown index": f"<Consecutive> 1 {n} </Consecutive>",
              "two blocks": f"<Consecutive> 1 {n} </Consecutive> <Consecutive> {n + 1} "
                            f"{n + 10} </Consecutive>"}[variant]
    trans = "\n".join(f"{i} {'a' if i % 2 else 'b'} {(i * 7) % (n - 1) + 2}"
                       for i in range(2, n + 1))
    marked = {"marked by name": "extra", "unknown index": f"{n + 99}"}.get(
        variant, " ".join(str(i) for i in range(2, n + 1, 3)))
    text = (f'<Generator name="anon">\n<Alphabet> a +C+ b </Alphabet>\n<States> {states} '
            f"</States>\n<TransRel>\n{trans}\n</TransRel>\n<InitStates> 2 </InitStates>\n"
            f"<MarkedStates> {marked} </MarkedStates>\n</Generator>\n")

    if variant == "plain":  # kept as indices by the fast path (which needs numba)
        from des_auv._accel import gen_scan
        from des_auv.io.token_names import IndexNames
        assert isinstance(read_gen_bytes(text.encode(), "anon.gen").states,
                          IndexNames) == gen_scan.applies()
    fast, slow = _fast_and_token_reader(text, monkeypatch)
    assert fast == slow


_TOKENS = ["q1", "q2", "longprefix_q4", "longprefix_q40", "007", "0", "1", "2", "3000",
           "99999999999999999999", "inf", "true", "False", "_q7", "a.b", "a-b", "1a", "e0",
           "e1", "ev_long_name_1", "x" * 30, "nope"]


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 5), section=st.sampled_from(["States", "TransRel", "MarkedStates"]),
       edits=st.lists(st.tuples(st.floats(0, 1, exclude_max=True), st.sampled_from(_TOKENS)),
                      min_size=1, max_size=4),
       indexed=st.booleans())
def test_fast_path_and_token_reader_agree_on_any_token_edit(monkeypatch, seed, section, edits,
                                                            indexed):
    """Property: whatever tokens a large section holds, the compiled fast path reads the
    file exactly as the token reader does — the same automaton or the same error."""
    text = _random_gen(seed, "libFAUDES's indices" if indexed else "none")
    start = text.index(f"<{section}>") + len(section) + 2
    end = text.index(f"</{section}>")
    toks = text[start:end].split()
    for where, tok in edits:
        toks[int(where * len(toks))] = tok
    text = text[:start] + "\n" + " ".join(toks) + "\n" + text[end:]

    fast, slow = _fast_and_token_reader(text, monkeypatch)
    assert fast == slow
