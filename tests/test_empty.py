"""The empty automaton (no states; empty generated and marked languages) is a value:
trim and supcon of an automaton with an empty marked language give it, as libFAUDES and
TCT do, and every algorithm, writer and report takes it."""

from __future__ import annotations

import json

import pytest

import des_auv
from des_auv import Automaton, DesError, Event
from des_auv.cli import main
from des_auv.io import REGISTRY, Carry, dumps, loads

EV = [Event("a", controllable=True), Event("u")]
EMPTY = Automaton.empty(EV, name="E")
NONEMPTY = Automaton(["p", "q"], EV, [("p", "a", "q"), ("q", "u", "p")], "p", ["p"],
                     name="N")
NOT_MARKED = Automaton(["p", "q"], EV, [("p", "a", "q")], "p", [], name="M")


def test_trim_and_supcon_of_an_empty_marked_language_are_empty():
    assert des_auv.trim(NOT_MARKED).n_states == 0
    syn = des_auv.synthesize(NONEMPTY, NOT_MARKED)
    assert syn.empty and syn.supervisor.n_states == 0
    assert des_auv.supcon(NONEMPTY, NOT_MARKED).n_states == 0
    assert des_auv.supcon(EMPTY, EMPTY).n_states == 0


ALGORITHMS = {
    "accessible": lambda a: des_auv.accessible(a).n_states == 0,
    "coaccessible": lambda a: des_auv.coaccessible(a).n_states == 0,
    "trim": lambda a: des_auv.trim(a).n_states == 0,
    "is_trim": lambda a: des_auv.is_trim(a) is True,
    "is_nonblocking": lambda a: des_auv.is_nonblocking(a) is True,
    "blocking_states": lambda a: des_auv.blocking_states(a) == (0, []),
    "deadlock_states": lambda a: des_auv.deadlock_states(a) == (0, []),
    "sccs": lambda a: list(des_auv.strongly_connected_components(a)) == [],
    "condensation": lambda a: des_auv.condensation(a).n_states == 0,
    "simple_cycles": lambda a: list(des_auv.simple_cycles(a)) == [],
    "elementary_cycles": lambda a: des_auv.elementary_cycles(a).cycles == []
    and des_auv.elementary_cycles(a).complete,
    "livelocks": lambda a: not des_auv.livelocks(a).found,
    "minimize": lambda a: des_auv.minimize(a).n_states == 0,
    "determinize": lambda a: des_auv.determinize(a).n_states == 0,
    "project": lambda a: des_auv.project(a, ["a"]).n_states == 0,
    "selfloop": lambda a: des_auv.selfloop(a, [Event("z")]).n_states == 0,
    "parallel with itself": lambda a: des_auv.parallel(a, a).n_states == 0,
    "parallel with another": lambda a: des_auv.parallel(a, NONEMPTY).n_states == 0,
    "product": lambda a: des_auv.product(a, NONEMPTY).n_states == 0,
    "language_equal": lambda a: des_auv.language_equal(a, des_auv.trim(NOT_MARKED)),
    "language_included in any": lambda a: des_auv.language_included(a, NONEMPTY),
    "any not included in it": lambda a: not des_auv.language_included(NONEMPTY, a),
    "is_controllable (as spec: the empty language is controllable)":
        lambda a: des_auv.is_controllable(NONEMPTY, a) is True,
    "controllability": lambda a: (lambda c: c.holds and c.string == () and c.event is None)(
        des_auv.controllability(NONEMPTY, a)),
    "check": lambda a: des_auv.check(a).ok and des_auv.check(a).failures == [],
    "component_states": lambda a: (lambda names, rows: names == ("E", "N") and rows.shape
                                   == (0, 2))(*des_auv.component_states(
                                       des_auv.parallel(a, NONEMPTY))),
}


@pytest.mark.parametrize("name", sorted(ALGORITHMS))
def test_every_algorithm_takes_the_empty_automaton(name):
    assert ALGORITHMS[name](EMPTY)


def test_check_report_of_the_empty_automaton():
    rep = des_auv.check(EMPTY)
    assert rep.ok
    d = json.loads(json.dumps(rep.to_json()))
    assert (d["ok"], d["states"], d["failures"], d["livelocks"]) == (True, 0, [], [])
    assert d["deterministic"] is True and d["reachable"] == 0


@pytest.mark.parametrize("fmt", sorted(n for n, f in REGISTRY.items() if f.writable))
def test_every_writer_takes_the_empty_automaton(fmt):
    if fmt == "xml":  # UltraDES needs an initial state: an honest refusal
        with pytest.raises(DesError, match="cannot hold the empty automaton"):
            dumps(EMPTY, fmt)
        return
    text = dumps(EMPTY, fmt)
    assert text
    if REGISTRY[fmt].readable:
        back = loads(text, fmt)
        assert isinstance(back, Automaton)
        if Carry.UNUSED_EVENTS in REGISTRY[fmt].carries:  # .fsm: events from transitions
            assert set(back.events) == set(EMPTY.events)
        # CIF needs one location (not initial): the same, empty, languages
        assert des_auv.trim(back).n_states == 0 and back.initial_states.size == 0
        assert back.n_states == (1 if fmt == "cif" else 0)


@pytest.mark.parametrize("argv", [
    ["check", "{f}"], ["check", "{f}", "--json"], ["info", "{f}"], ["info", "{f}", "--json"],
    ["render", "{f}", "-o", "{o}.svg"], ["render", "{f}", "-o", "-"],
    ["convert", "{f}", "{o}.gen"], ["synth", "{f}", "{f}"], ["synth", "{f}", "{f}", "--json"],
])
def test_every_command_reports_the_empty_automaton(argv, tmp_path, capsys):
    f = tmp_path / "e.yaml"
    des_auv.save(EMPTY, f)
    args = [a.replace("{f}", str(f)).replace("{o}", str(tmp_path / "out")) for a in argv]
    rc = main(args)
    out, err = capsys.readouterr()
    # every command holds on it, but synth: the supremal supervisor is empty (exit 1)
    assert rc == (1 if argv[0] == "synth" else 0), err
    assert "Traceback" not in err and "internal error" not in err
    if "--json" in argv:
        json.loads(out)
    if argv[0] == "info" and "--json" not in argv:
        assert "0 states" in out
    if argv[0] == "synth" and "--json" not in argv:
        assert "empty" in out
