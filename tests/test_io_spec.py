from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from hypothesis import given

import des_auv
from des_auv import SpecError
from des_auv.io.spec import generate_spec, parse_spec
from tests.conftest import GOOD_SPEC, SPECS
from tests.strategies import automata

SCHEMA = json.loads((SPECS / "schema" / "automaton.schema.json").read_text())

GOOD = GOOD_SPEC


def test_parse_good():
    a = parse_spec(GOOD, "m.yaml")
    assert a.name == "m" and a.controllable == {"a"} and a.progress is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (GOOD.replace("[busy, b, idle]", "[busy, s99, idle]"),
         "m.yaml:8: transition uses unknown event 's99'"),
        (GOOD.replace("[busy, b, idle]", "[busy, b, nowhere]"),
         "m.yaml:8: transition uses unknown state 'nowhere' as its target state"),
        (GOOD.replace("[busy, b, idle]", "[idle, a, idle]"),
         "m.yaml:8: nondeterministic: state 'idle' has two transitions on event 'a' "
         "(to 'busy' and to 'idle')"),
        (GOOD.replace("[idle, busy]", "[idle, busy, idle]"),
         "m.yaml:2: duplicate state name 'idle'"),
        (GOOD.replace("  - b\n", "  - b\n  - b\n"), "m.yaml:6: duplicate event name 'b'"),
        (GOOD.replace("  - b\n", "  - b\n  - {id: a, controllable: false}\n"),
         "m.yaml:6: event 'a' declared twice with different attributes (controllable true vs "
         "false, observable true vs true)"),
        (GOOD.replace("initial: idle\n", ""),
         "m.yaml:1: no initial state (give exactly one with 'initial:', or 'initial: null' "
         "for none)"),
        (GOOD.replace("initial: idle", "initial: [idle, busy]"),
         "m.yaml:9: 2 initial states ['idle', 'busy'] (exactly one is allowed; declare "
         "'deterministic: false' for several)"),
        (GOOD.replace("initial: idle", "initial: nowhere"),
         "m.yaml:9: initial state 'nowhere' is not a declared state"),
        (GOOD.replace("marked: [idle]", "marked: [zz]"),
         "m.yaml:10: marked state 'zz' is not a declared state"),
        (GOOD.replace("  - [busy, b, idle]", "  - [busy, b, idle\n"),
         "m.yaml:10: invalid YAML: did not find expected ',' or ']'"),
        (GOOD.replace("{id: a, controllable: true}", "{id: a, controllable: yes please}"),
         "m.yaml:4: controllable must be true or false, not 'yes please'"),
        (GOOD.replace("[idle, a, busy]", "[idle, a]"),
         "m.yaml:7: a transition must be a list [source, event, target], not ['idle', 'a']"),
        (GOOD.replace("states: [idle, busy]", "states: 3"),
         "m.yaml:2: states must be a list, not a number"),
        (GOOD.replace("name: m", "name: m\ncolour: red"),
         "m.yaml:2: unknown key 'colour' in the spec (allowed: name, description, states, "
         "events, transitions, initial, marked, progress, meta, deterministic)"),
        (GOOD.replace("events:", "transitions: []\nevents:"), "m.yaml:7: key 'transitions' "
         "appears twice"),
        (GOOD.replace("transitions:\n  - [idle, a, busy]\n  - [busy, b, idle]\n", ""),
         "m.yaml:1: missing required key 'transitions'"),
        ("- just\n- a list\n", "m.yaml:1: a spec must be a mapping with states, events and "
         "transitions, not a list"),
        (GOOD + "progress: {events: [zz]}\n",
         "m.yaml:11: progress event 'zz' is not a declared event"),
        (GOOD.replace("{id: a, controllable: true}", "{name: a}"),
         "m.yaml:4: unknown key 'name' in event 1 (allowed: id, label, controllable, "
         "observable, reason)"),
    ],
)
def test_bad_specs_name_file_and_line(text, message):
    with pytest.raises(SpecError) as ei:
        parse_spec(text, "m.yaml")
    assert str(ei.value) == message


def test_json_spec_has_lines_too():
    data = yaml.safe_load(GOOD)
    data["transitions"][1][1] = "s99"
    text = json.dumps(data, indent=2)
    line = text.splitlines().index('      "s99",') + 1
    with pytest.raises(SpecError) as ei:
        parse_spec(text, "m.json")
    # The error points at the line where the transition's list opens, two lines above.
    assert str(ei.value) == f"m.json:{line - 2}: transition uses unknown event 's99'"


@given(automata(labels=True))
def test_yaml_round_trip_is_exact(a):
    assert parse_spec(generate_spec(a, "yaml"), "x.yaml") == a


@given(automata(labels=True))
def test_json_round_trip_is_exact(a):
    assert parse_spec(generate_spec(a, "json"), "x.json") == a


def test_round_trip_keeps_progress_labels_reasons(G):
    back = parse_spec(generate_spec(G), "G.yaml")
    assert back == G
    assert back.event("s12").label == "Σ12"
    assert back.event("s41").reason == G.event("s41").reason
    assert back.meta["progress_reason"] == G.meta["progress_reason"]


@pytest.mark.parametrize("name", ["G.yaml", "Gc.yaml", "F.yaml"])
def test_specs_validate_against_schema(name):
    jsonschema.validate(yaml.safe_load((SPECS / name).read_text()), SCHEMA)


@given(automata(labels=True))
def test_written_specs_validate_against_schema(a):
    jsonschema.validate(yaml.safe_load(generate_spec(a)), SCHEMA)


@pytest.mark.parametrize("bad", [
    {"states": 3, "events": [], "transitions": []},
    {"states": ["a"], "events": [{"id": "x", "controllable": "yes"}], "transitions": [],
     "initial": "a"},
    {"states": ["a"], "events": [], "transitions": [["a", "x"]], "initial": "a"},
    {"states": ["a"], "events": [], "transitions": [], "initial": "a", "colour": 1},
])
def test_schema_rejects_what_the_loader_rejects(bad):
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, SCHEMA)
    with pytest.raises(SpecError):
        parse_spec(json.dumps(bad), "bad.json")


def test_save_and_load_by_extension(tmp_path: Path, G):
    for ext in ("yaml", "yml", "json", "gen", "wmod", "fsm", "ads"):
        p = tmp_path / f"G.{ext}"
        des_auv.save(G, p)
        back = des_auv.load(p)
        assert back.transitions == G.transitions and back.controllable == G.controllable


def test_unknown_extension(tmp_path: Path, G):
    with pytest.raises(des_auv.UsageError, match="unknown file format '.txt'"):
        des_auv.save(G, tmp_path / "G.txt")


def test_missing_file():
    with pytest.raises(SpecError, match="nope.yaml: cannot read: No such file"):
        des_auv.load("nope.yaml")
