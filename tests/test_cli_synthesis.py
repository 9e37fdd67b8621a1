"""The synthesis commands beyond supcon: synth --live/--complete/--observable, reduce,
diagnose — outputs, JSON, exit codes, culprits named."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import des_auv
from tests.conftest import DATA, SPECS
from tests.test_cli import run

ORDERS = "s10,s40,s50,s80,s01,s19,s29,s39,s49,s59,s69,s79,s89,s90,s0r,s9r"


def test_live_g_reports_the_unbreakable_cycle(capsys):
    code, out, _ = run(capsys, "synth", str(SPECS / "G.yaml"), "--live", "--progress", "S5")
    assert code == 0
    assert "cycle no supervisor can break: s12 (s24 s42)^ω" in out


def test_live_json_and_output(capsys, tmp_path: Path):
    target = tmp_path / "live.yaml"
    code, out, _ = run(capsys, "synth", str(SPECS / "Gc.yaml"), "--live", "--progress",
                       "sg,SR", "--forcible", ORDERS, "--json", "-o", str(target))
    assert code == 0
    doc = json.loads(out)
    assert doc["kind"] == "live" and not doc["empty"] and doc["unbreakable"] == []
    assert any("safe ends" in n for n in doc["notes"])
    sup = des_auv.load(target)
    assert sup.n_states == doc["states"]


def test_live_tolerates_or_strictly_refuses_an_unbreakable_cycle(capsys, tmp_path: Path):
    plant = tmp_path / "p.yaml"
    plant.write_text("name: p\nstates: [a, b]\nevents: [{id: u}, {id: done}]\n"
                     "transitions: [[a, u, b], [b, u, b], [b, done, a]]\ninitial: a\n"
                     "marked: [a]\n")
    code, out, _ = run(capsys, "synth", str(plant), "--live", "--progress", "done")
    assert code == 0  # the u-loop is tolerated: no supervisor could break it
    assert "u (u)^ω" in out
    code, out, _ = run(capsys, "synth", str(plant), "--live", "--progress", "done",
                       "--strict")
    assert code == 1 and "no live supervisor exists" in out and "u (u)^ω" in out


def test_complete_and_observable(capsys):
    code, out, _ = run(capsys, "synth", str(SPECS / "G.yaml"), "--complete", "--pattern",
                       "s12,s24,s41", "--bound", "2")
    assert code == 0 and "complete supervisor with 16 states" in out
    code, out, _ = run(capsys, "synth", str(SPECS / "G.yaml"), "--observable", "declared",
                       "--pattern", "s12,s24,s41", "--bound", "2", "--json")
    assert code == 0 and json.loads(out)["kind"] == "normal"


def test_usage_errors(capsys):
    code, _, err = run(capsys, "synth", str(SPECS / "G.yaml"), "--live", "--complete")
    assert code == 2
    code, _, err = run(capsys, "synth", str(SPECS / "G.yaml"), "--progress", "S5",
                       "--pattern", "s12", "--bound", "1")
    assert code == 2 and "--progress, --forcible and --strict go with --live" in err
    code, _, err = run(capsys, "synth", str(SPECS / "G.yaml"), "--live", "--progress", "S99")
    assert code == 2 and "'S99' is neither an event nor a state of G" in err
    code, _, err = run(capsys, "synth", str(SPECS / "G.yaml"), "--live", "--forcible", "zz")
    assert code == 2 and "forcible event 'zz'" in err
    code, _, err = run(capsys, "synth", str(SPECS / "G.yaml"), "--observable", "s99",
                       "--pattern", "s12", "--bound", "1")
    assert code == 2 and "'s99' is not an event of G" in err
    code, _, err = run(capsys, "synth", str(SPECS / "G.yaml"), "--complete")
    assert code == 2 and "needs a SPEC" in err


def test_reduce(capsys, tmp_path: Path):
    sup = tmp_path / "sup.yaml"
    assert run(capsys, "synth", str(SPECS / "G.yaml"), "--pattern", "s12,s24,s41",
               "--bound", "2", "-o", str(sup))[0] == 0
    red = tmp_path / "red.gen"
    code, out, _ = run(capsys, "reduce", str(SPECS / "G.yaml"), str(sup), "-o", str(red))
    assert code == 0 and "4 states (from 16)" in out and "closed loop unchanged" in out
    assert des_auv.load(red).n_states == 4
    code, out, _ = run(capsys, "reduce", str(SPECS / "G.yaml"), str(sup), "--json")
    doc = json.loads(out)
    assert doc["states"] == 4 and doc["closed_loop_unchanged"] and len(doc["cells"]) == 4
    code, _, err = run(capsys, "reduce", str(SPECS / "G.yaml"), str(SPECS / "F.yaml"))
    assert code == 2 and "must have the plant's alphabet" in err


def test_reduce_in_the_old_order_is_refused_with_the_right_command(capsys, tmp_path: Path):
    """SUPERVISOR PLANT (the order of the release before) is refused, naming the order
    that works; --as-given reduces the pair as given."""
    sup = tmp_path / "sup.yaml"
    assert run(capsys, "synth", str(SPECS / "G.yaml"), "--pattern", "s12,s24,s41",
               "--bound", "2", "-o", str(sup))[0] == 0
    g = str(SPECS / "G.yaml")
    code, out, err = run(capsys, "reduce", str(sup), g)
    assert code == 2 and out == ""
    assert err == (f"error: reduce takes PLANT SUPERVISOR (plant first, as libFAUDES's "
                   f"SupReduce); {g} allows everything {sup} does and more, so they look "
                   f"swapped: des-auv reduce {g} {sup} (or --as-given)\n")
    code, out, _ = run(capsys, "reduce", str(sup), g, "--as-given")
    assert code == 0 and "closed loop unchanged" in out


def test_api_reduce_is_plant_first_and_the_old_name_warns():
    G = des_auv.load_packaged("G")
    spec = des_auv.algorithms.patterns.pattern_spec(G.event_objects, ["s12", "s24", "s41"], 2)
    sup = des_auv.supcon(G, spec)
    red = des_auv.reduce(G, sup)
    rep = des_auv.reduction_report(G, sup)
    assert isinstance(red, des_auv.Automaton) and red.n_states == 4
    assert rep.supervisor == red and rep.original_states == 16
    with pytest.warns(DeprecationWarning, match=r"reduction_report\(plant, supervisor\)"):
        old = des_auv.reduce_supervisor(sup, G)
    assert old.supervisor == red


def test_diagnose(capsys):
    silent = str(DATA / "diagnosis" / "sonar_silent.yaml")
    code, out, _ = run(capsys, "diagnose", silent, "--fault", "sonar_fail")
    assert code == 1 and "faulty:   sonar_fail (cruise)^ω" in out
    code, out, _ = run(capsys, "diagnose", silent, "--fault", "sonar_fail", "--json")
    doc = json.loads(out)
    assert code == 1 and doc["faulty"] == {"prefix": ["sonar_fail"], "cycle": ["cruise"]}
    code, out, _ = run(capsys, "diagnose", str(DATA / "diagnosis" / "sonar_watchdog.yaml"),
                       "--fault", "sonar_fail")
    assert code == 0 and "is diagnosable" in out
    code, _, err = run(capsys, "diagnose", silent, "--fault", "nope")
    assert code == 2 and "fault event 'nope'" in err
