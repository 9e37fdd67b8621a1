"""Waters .wmod, UMDES .fsm and TCT .ADS: the reference examples, round trips, and bad
input — each an exact message, exit code 2, nothing written."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given

import des_auv
from des_auv import DesError, SpecError
from des_auv.cli import main
from des_auv.io import dumps, loads
from des_auv.io.wmod import parse_wmod
from tests.conftest import DATA
from tests.strategies import automata

MACHINE = {("idle", "a", "busy"), ("busy", "b", "down"), ("busy", "d", "idle"),
           ("down", "c", "idle")}


def structure(a: des_auv.Automaton) -> tuple:
    return (set(a.states), {(e.name, e.controllable, e.observable) for e in a.event_objects},
            set(a.transitions), a.initial, a.marked)


def test_reference_wmod():
    comps = des_auv.load_components(DATA / "supremica_machine.wmod")
    kind, m = comps["machine"]
    assert kind == "PLANT" and set(m.transitions) == MACHINE and m.marked == {"idle"}
    assert m.controllable == {"a", "c", "d"}
    kind, spec = comps["at_most_one_break"]
    assert kind == "SPEC" and spec.transitions == [("e0", "b", "e1")]
    assert spec.marked == {"e0", "e1"} and spec.events == ("b",)
    assert des_auv.load(f"{DATA / 'supremica_machine.wmod'}#machine") == m


def test_wmod_with_two_components_needs_a_name():
    with pytest.raises(DesError, match=r"holds 2 components \(machine, at_most_one_break\); "
                                       r"name one as .*supremica_machine.wmod#machine"):
        des_auv.load(DATA / "supremica_machine.wmod")


def test_reference_fsm():
    a = des_auv.load(DATA / "umdes_machine.fsm")
    assert set(a.transitions) == MACHINE and a.initial == "idle" and a.marked == {"idle"}
    b = des_auv.load(DATA / "desuma_umdes_example.fsm")
    assert {(e.name, e.controllable, e.observable) for e in b.event_objects} == {
        ("a", False, False), ("b", False, False), ("c", True, True), ("d", True, True)}
    assert b.marked == {"A", "C"}


def test_reference_cif_xml_and_faudes_xml():
    from des_auv.io.cif import parse_cif

    comps = parse_cif((DATA / "escet_machine.cif").read_text(), "m.cif")
    kind, m = comps["machine"]
    assert kind == "PLANT" and m.controllable == {"c_a", "c_c", "c_d"}
    assert len(m.transitions) == 4 and m.marked == {"idle"}
    assert comps["at_most_one_break"][0] == "REQUIREMENT"
    cmt = des_auv.load(f"{DATA / 'cmt_n2_excerpt.cif'}#R11C")
    assert cmt.initial == "l1" and cmt.n_transitions == 2
    # The state invariant "R11C.l0 or R11M.l0" becomes a requirement automaton over the
    # two rooms' locations: every location pair but (l1, l1).
    kind, inv = des_auv.load_components(DATA / "cmt_n2_excerpt.cif")["invariant1"]
    assert kind == "REQUIREMENT" and set(inv.states) == {"l1.l0", "l0.l0", "l0.l1"}
    u = des_auv.load(DATA / "ultrades_machine.xml")
    assert set(u.transitions) == MACHINE and u.controllable == {"a", "c", "d"}
    x = des_auv.load(DATA / "faudes_machine_x.gen")  # libFAUDES's XML flavour
    assert set(x.transitions) == MACHINE and x.marked == {"idle"}


def test_reference_ads():
    a = des_auv.load(DATA / "tct_machine.ADS")
    assert set(a.transitions) == {("0", "11", "1"), ("1", "10", "2"), ("1", "15", "0"),
                                  ("2", "13", "0")}
    assert a.controllable == {"11", "13", "15"} and a.marked == {"0"} and a.name == "MACHINE"


@pytest.mark.parametrize("fmt", ["wmod", "fsm", "ads", "cif", "xml", "gen", "yaml", "json"])
@given(a=automata(labels=False))
def test_round_trips_keep_the_structure(fmt, a):
    from des_auv.io import REGISTRY, Carry

    carries = REGISTRY[fmt].carries
    if Carry.OBSERVABILITY not in carries:
        a = a.with_changes(events=[des_auv.Event(e.name, e.controllable)
                                   for e in a.event_objects])
    back = loads(dumps(a, fmt), fmt)
    want = structure(a)
    if Carry.UNUSED_EVENTS not in carries:  # .fsm: events come from the transitions
        used = set(a.events[e] for e in set(a.ev.tolist()))
        want = (want[0], {e for e in want[1] if e[0] in used}, *want[2:])
    assert structure(back) == want


@given(a=automata(labels=True))
def test_our_round_trips_are_exact(a):
    for fmt in ("yaml", "json"):
        assert loads(dumps(a, fmt), fmt) == a


def test_ads_keeps_names_in_comments(G):
    back = loads(dumps(G, "ads"), "ads")
    assert structure(back) == structure(G) and back.name == "G"


# --------------------------------------------------------------------- bad input
WMOD = (DATA / "supremica_machine.wmod").read_text()
FSM = (DATA / "umdes_machine.fsm").read_text()
ADS = (DATA / "tct_machine.ADS").read_text()
CIF = (DATA / "escet_machine.cif").read_text()
XML = (DATA / "ultrades_machine.xml").read_text()

BAD = [
    ("trunc.wmod", WMOD[:400], "trunc.wmod:2: invalid XML: unclosed token"),
    ("kind.wmod", WMOD.replace('Kind="CONTROLLABLE" Name="a"', 'Kind="SOMETIMES" Name="a"'),
     "kind.wmod:9: event 'a' has unknown kind 'SOMETIMES' (known: CONTROLLABLE, "
     "UNCONTROLLABLE, PROPOSITION)"),
    ("undeclared.wmod", WMOD.replace('<SimpleIdentifier Name="d"/>',
                                     '<SimpleIdentifier Name="zz"/>'),
     "undeclared.wmod:27: edge busy -> idle of 'machine' uses undeclared event 'zz'"),
    ("nowhere.wmod", WMOD.replace('Source="down" Target="idle"', 'Source="down" Target="x"'),
     "nowhere.wmod:28: edge down -> x of 'machine': 'x' is not a node (group nodes are not "
     "supported)"),
    ("noname.wmod", WMOD.replace('<SimpleNode Name="idle" Initial="true">',
                                 '<SimpleNode Initial="true">'),
     "noname.wmod:18: a node of 'machine' has no Name"),
    ("foreach.wmod", WMOD.replace("<ComponentList>", "<ComponentList><ForeachComponent "
                                                     "Name=\"i\"/>"),
     "foreach.wmod:14: parametrised components (ForeachComponent) are not supported: flatten "
     "the module in Waters/Supremica first (its 'instantiate' step)"),
    ("compkind.wmod", WMOD.replace('Kind="SPEC"', 'Kind="WISH"'),
     "compkind.wmod:32: component 'at_most_one_break' has unknown kind 'WISH' (known: PLANT, "
     "SPEC, SUPERVISOR, PROPERTY)"),
    ("field.fsm", FSM.replace("busy\t0\t2", "busy\t0"),
     "field.fsm:6: a state line is 'name marked transitions', got 'busy\\t0'"),
    ("tline.fsm", FSM.replace("b\tdown\tuc\to", "b\tdown\tuc"),
     "tline.fsm:7: a transition line is 'event target c|uc o|uo', got 'b\\tdown\\tuc'"),
    ("target.fsm", FSM.replace("c\tidle\tc\to", "c\tnowhere\tc\to"),
     "target.fsm:11: transition uses unknown state 'nowhere' as its target state"),
    ("ctrl.fsm", FSM.replace("a\tbusy\tc\to", "a\tbusy\tmaybe\to"),
     "ctrl.fsm:4: controllability must be c or uc, not 'maybe'"),
    ("short.fsm", FSM.replace("3\n", "4\n", 1),
     "short.fsm:11: the file declares 4 states but ends after 3"),
    ("clash.fsm", FSM.replace("d\tidle\tc\to", "a\tidle\tuc\to"),
     "clash.fsm:8: event 'a' has other attributes here than on line 4"),
    ("tline.ADS", ADS.replace("1 10 2", "1 10"),
     "tline.ADS:32: a transition is 'source event target' (three numbers), got '1 10'"),
    ("range.ADS", ADS.replace("2 13 0", "2 13 7"),
     "range.ADS:34: transition uses state 7, but the state size is 3"),
    ("size.ADS", ADS.replace("\n3\n", "\nthree\n"),
     "size.ADS:10: the state size must be a whole number, not 'three'"),
    ("marker.ADS", ADS.replace("\n0\n\nVocal", "\nidle\n\nVocal"),
     "marker.ADS:17: a marker state must be a state number or *, not 'idle'"),
    ("label.ADS", ADS.replace("0 11 1", "0 1011 1"),
     "label.ADS:31: event 1011 is out of TCT's range 0..999"),
    ("guard.cif", CIF.replace("edge c_a goto busy;",
                              "edge c_a when at_most_one_break.e0 goto busy;"),
     "guard.cif:9: 'at_most_one_break.e0' is not a variable of an automaton declared before "
     "(location references cannot be flattened)"),
    ("locref.cif", CIF + "plant automaton late:\n  location: initial;\n    edge c_a when "
     "machine.idle;\nend\n", "locref.cif:26: the location reference 'machine.idle' cannot "
     "be flattened: not supported"),
    ("undeclared.cif", CIF.replace("edge c_d goto idle;", "edge zz goto idle;"),
     "undeclared.cif:12: undeclared event 'zz'"),
    ("unclosed.cif", CIF[:CIF.index("\nend")], "unclosed.cif:7: automaton 'machine' is never "
     "closed with 'end'"),
    ("twice.cif", CIF.replace("location down:", "location idle:"),
     "twice.cif:13: location 'idle' declared twice in 'machine'"),
    ("target.cif", CIF.replace("edge c_c goto idle;", "edge c_c goto nowhere;"),
     "target.cif:14: automaton 'machine': edge goes to unknown location 'nowhere'"),
    ("data.cif", CIF.replace("plant automaton machine:", "disc int x = 0;\nplant automaton "
                                                        "machine:"),
     "data.cif:7: a 'disc' variable must be declared inside an automaton"),
    ("unbounded.cif", CIF.replace("location idle:", "disc int n = 0;\n  location idle:"),
     "unbounded.cif:8: an unbounded int cannot be flattened: give a range int[lo..hi]"),
    ("time.cif", CIF.replace("location idle:", "cont t = 0;\n  location idle:"),
     "time.cif:8: CIF continuous variables (time) ('cont') cannot be flattened into plain "
     "automata: not supported"),
    ("trunc.xml", XML[:500], "trunc.xml:11: invalid XML: unclosed token"),
    ("marking.xml", XML.replace('Marking="Unmarked" Id="1"', 'Marking="Often" Id="1"'),
     "marking.xml:6: state 'busy': Marking must be Marked or Unmarked, not 'Often'"),
    ("ctrl.xml", XML.replace('Controllability="Uncontrollable"', 'Controllability="Maybe"'),
     "ctrl.xml:12: event 'b': Controllability must be Controllable or Uncontrollable, not "
     "'Maybe'"),
    ("target.xml", XML.replace('Origin="2" Trigger="2" Destination="0"',
                               'Origin="2" Trigger="2" Destination="9"'),
     "target.xml:20: transition refers to unknown state id '9'"),
    ("event.xml", XML.replace('Origin="0" Trigger="0"', 'Origin="0" Trigger="7"'),
     "event.xml:17: transition refers to unknown event id '7'"),
    ("noinit.xml", XML.replace('<InitialState Id="0"/>', ''), "noinit.xml: no initial state "
     "(<InitialState Id=…> naming a state)"),
    ("doctype.xml", '<?xml version="1.0"?>\n<!DOCTYPE a [<!ENTITY x SYSTEM "file:///etc/'
     'passwd">]>\n' + XML, "doctype.xml:2: a document type declaration (<!DOCTYPE …>): not "
     "accepted, so that no external entity is ever read"),
    ("nondet.ADS", ADS.replace("1 15 0", "1 10 0"),
     "nondet.ADS:33: nondeterministic: state '1' has two transitions on event '10' (to '2' "
     "and to '0')"),
]


@pytest.mark.parametrize(("name", "text", "message"), BAD, ids=[b[0] for b in BAD])
def test_bad_input_per_format(tmp_path: Path, monkeypatch, capsys, name, text, message):
    monkeypatch.chdir(tmp_path)
    Path(name).write_text(text)
    rc = main(["convert", name, "out.yaml"])
    out, err = capsys.readouterr()
    assert rc == 2 and err == f"error: {message}\n" and out == ""
    assert not Path("out.yaml").exists(), "nothing is written on bad input"


def test_refused_conversion_writes_nothing(tmp_path: Path, capsys):
    a = des_auv.Automaton(["x#1"], ["a"], [], "x#1", name="hashed")
    src = tmp_path / "a.yaml"
    des_auv.save(a, src)
    rc = main(["convert", str(src), str(tmp_path / "a.gen")])
    assert rc == 2 and not (tmp_path / "a.gen").exists()
    assert "cannot be written to .gen" in capsys.readouterr().err


def test_parse_wmod_error_lines():
    with pytest.raises(SpecError, match="expected a <Module> element"):
        parse_wmod("<Other/>", "x.wmod")
