from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from des_auv.cli import main
from tests.conftest import DATA, GOOD_SPEC, ROOT, SPECS

GOOD = GOOD_SPEC
GEN = (DATA / "faudes_machine.gen").read_text()


def run(capsys, *argv: str) -> tuple[int, str, str]:
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_check_G_fails_with_exit_1_and_reports_the_cycle(capsys):
    rc, out, _ = run(capsys, "check", str(SPECS / "G.yaml"))
    assert rc == 1
    assert "ε · (Σ12 Σ24 Σ41)^ω   S1 → S2 → S4 → S1" in out


def test_check_json(capsys):
    rc, out, _ = run(capsys, "check", str(SPECS / "G.yaml"), "--json")
    assert rc == 1
    j = json.loads(out)
    for key in ("ok", "unreachable", "blocking", "deadlocks", "sccs", "livelocks"):
        assert key in j
    assert j["ok"] is False
    assert {"prefix": [], "cycle": ["s12", "s24", "s41"], "states": ["S1", "S2", "S4", "S1"],
            "through_marked": True, "uncontrollable": False} in j["livelocks"]


def test_check_ok_exit_0(capsys):
    rc, out, _ = run(capsys, "check", str(DATA / "faudes_machine.gen"))
    assert rc == 0 and "verdict: OK" in out
    rc, _, _ = run(capsys, "check", str(DATA / "faudes_machine.gen"))
    assert rc == 0


def test_progress_option(capsys):
    rc, out, _ = run(capsys, "check", str(SPECS / "G.yaml"), "--json", "--progress",
                     "s41,s51,s81")
    cycles = [lv["cycle"] for lv in json.loads(out)["livelocks"]]
    assert ["s12", "s24", "s41"] not in cycles and rc == 1
    rc, out, _ = run(capsys, "check", str(DATA / "faudes_machine.gen"), "--json",
                     "--progress", "")
    assert rc == 1 and json.loads(out)["livelocks"]  # nothing is progress: idle cycles count


BAD_INPUTS = [
    ("nondet.yaml", GOOD.replace("[busy, b, idle]", "[idle, a, idle]"),
     "nondet.yaml:8: nondeterministic: state 'idle' has two transitions on event 'a' "
     "(to 'busy' and to 'idle')"),
    ("unknown_state.yaml", GOOD.replace("[busy, b, idle]", "[busy, b, nowhere]"),
     "unknown_state.yaml:8: transition uses unknown state 'nowhere' as its target state"),
    ("unknown_event.yaml", GOOD.replace("[busy, b, idle]", "[busy, s99, idle]"),
     "unknown_event.yaml:8: transition uses unknown event 's99'"),
    ("dup_state.yaml", GOOD.replace("[idle, busy]", "[idle, busy, busy]"),
     "dup_state.yaml:2: duplicate state name 'busy'"),
    ("dup_event.yaml", GOOD.replace("  - b\n", "  - b\n  - b\n"),
     "dup_event.yaml:6: duplicate event name 'b'"),
    ("attrs.yaml", GOOD.replace("  - b\n", "  - b\n  - {id: b, controllable: true}\n"),
     "attrs.yaml:6: event 'b' declared twice with different attributes (controllable false vs "
     "true, observable true vs true)"),
    ("no_init.yaml", GOOD.replace("initial: idle\n", ""),
     "no_init.yaml:1: no initial state (give exactly one with 'initial:', or 'initial: null' "
     "for none)"),
    ("two_init.yaml", GOOD.replace("initial: idle", "initial: [idle, busy]"),
     "two_init.yaml:9: 2 initial states ['idle', 'busy'] (exactly one is allowed; declare "
     "'deterministic: false' for several)"),
    ("malformed.yaml", GOOD.replace("marked: [idle]", "marked: [idle"),
     "malformed.yaml:11: invalid YAML: did not find expected ',' or ']'"),
    ("types.yaml", GOOD.replace("[idle, busy]", "{idle: 1}"),
     "types.yaml:2: states must be a list, not a mapping"),
    ("unbalanced.gen", GEN.replace("</TransRel>", ""),
     "unbalanced.gen:39: expected </TransRel>, found </Generator>"),
    ("attr.gen", GEN.replace("<States>", "<States>\n\"a#b\""),
     "attr.gen:20: state 'a#b': the part after '#' must be an index"),
    ("gen_unknown.gen", GEN.replace("down           c              idle",
                                    "down           c              nowhere"),
     "gen_unknown.gen:27: transition uses unknown state 'nowhere'"),
    ("model.txt", GOOD,
     "model.txt: unknown file format '.txt' (known: .ads, .cif, .fsm, .gen, .json, .wmod, "
     ".xml, .yaml, .yml)"),
]


@pytest.mark.parametrize(("name", "text", "message"), BAD_INPUTS,
                         ids=[b[0] for b in BAD_INPUTS])
def test_bad_input_is_one_line_and_exit_2(tmp_path: Path, capsys, monkeypatch, name, text,
                                          message):
    monkeypatch.chdir(tmp_path)
    Path(name).write_text(text)
    rc, out, err = run(capsys, "check", name)
    assert rc == 2 and out == ""
    assert err == f"error: {message}\n"


def test_missing_file(capsys, tmp_path: Path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc, _, err = run(capsys, "check", "nope.yaml")
    assert rc == 2 and err == "error: nope.yaml: cannot read: No such file or directory\n"


def test_bad_progress_name(capsys):
    rc, _, err = run(capsys, "check", str(SPECS / "G.yaml"), "--progress", "s99")
    assert rc == 2 and err == "error: progress: 's99' is neither an event nor a state of G\n"


def test_usage_errors_exit_2(capsys):
    rc, _, err = run(capsys, "check")
    assert rc == 2 and err.startswith("error: des-auv check: the following arguments are "
                                      "required: file")
    rc, _, err = run(capsys, "frobnicate")
    assert rc == 2 and "invalid choice: 'frobnicate'" in err
    rc, _, _ = run(capsys)
    assert rc == 2


def test_internal_error_exit_3(capsys, monkeypatch):
    import des_auv.cli as cli

    def boom(*a, **k):
        raise RuntimeError("bug")

    monkeypatch.setattr(cli, "check", boom)
    rc, _, err = run(capsys, "check", str(SPECS / "F.yaml"))
    assert rc == 3 and "internal error" in err and "RuntimeError: bug" in err


def test_help_has_examples(capsys):
    assert main(["check", "--help"]) == 0
    assert "example: des-auv check specs/G.yaml --json" in capsys.readouterr().out


def test_console_script_no_traceback(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(GOOD.replace("[busy, b, idle]", "[busy, s99, idle]"))
    proc = subprocess.run([sys.executable, "-m", "des_auv", "check", str(bad)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 2
    assert proc.stderr == f"error: {bad}:8: transition uses unknown event 's99'\n"
    assert "Traceback" not in proc.stderr


def test_verify_M_on_Gc(capsys):
    rc, out, _ = run(capsys, "verify", str(SPECS / "Gc.yaml"), "--supervisor",
                     str(SPECS / "M.yaml"), "--json")
    j = json.loads(out)
    assert rc == 0 and j["ok"] is True
    assert set(j["properties"]) == {"admissible", "nonblocking", "deadlock_free",
                                    "livelock_bounded", "reset", "interventions_bounded",
                                    "transparent"}
    assert all(set(p) >= {"holds", "witness"} for p in j["properties"].values())


def test_verify_G_alone(capsys):
    rc, out, _ = run(capsys, "verify", str(SPECS / "G.yaml"), "--pattern", "s12,s24,s41",
                     "--bound", "2", "--json")
    j = json.loads(out)
    assert rc == 1 and j["ok"] is False
    assert j["properties"]["livelock_bounded"]["witness"] == ["s12", "s24", "s41"] * 3
    rc, out, _ = run(capsys, "verify", str(SPECS / "G.yaml"), "--pattern", "s12,s24,s41",
                     "--bound", "2")
    assert "witness: Σ12 Σ24 Σ41 Σ12 Σ24 Σ41 Σ12 Σ24 Σ41" in out


def test_verify_usage(capsys):
    rc, _, err = run(capsys, "verify", str(SPECS / "G.yaml"))
    assert rc == 2 and err == "error: verify without --supervisor needs --pattern and --bound\n"
    rc, _, err = run(capsys, "verify", str(SPECS / "G.yaml"), "--pattern", "s12,s99",
                     "--bound", "2")
    assert rc == 2 and err == f"error: --pattern: 's99' is not an event of {SPECS / 'G.yaml'}\n"


def test_synth(capsys, tmp_path: Path):
    out_file = tmp_path / "sup.gen"
    rc, out, _ = run(capsys, "synth", str(SPECS / "G.yaml"), "--pattern", "s12,s24,s41",
                     "--bound", "2", "-o", str(out_file))
    assert rc == 0 and "supervisor with 16 states" in out
    import des_auv

    assert des_auv.load(out_file).n_states == 16
    rc, out, _ = run(capsys, "synth", str(DATA / "faudes_machine.gen"),
                     str(DATA / "faudes_machine.gen"), "--json")
    assert rc == 0 and json.loads(out)["empty"] is False


def test_synth_empty_exits_1(capsys, tmp_path: Path):
    g = tmp_path / "g.yaml"
    g.write_text("states: [a, b]\nevents: [u]\ntransitions: [[a, u, b]]\ninitial: a\n"
                 "marked: [a, b]\n")
    k = tmp_path / "k.yaml"
    k.write_text("states: [a]\nevents: [u]\ntransitions: []\ninitial: a\nmarked: [a]\n")
    rc, out, _ = run(capsys, "synth", str(g), str(k))
    assert rc == 1 and "the supervisor is empty" in out
    assert "removed 1 state(s): uncontrollable u" in out


@pytest.mark.parametrize("cmd", ["check", "verify", "synth", "render", "convert", "info",
                                 "simulate", "scenarios"])
def test_every_command_has_help_with_an_example(capsys, cmd):
    assert main([cmd, "--help"]) == 0
    assert "example: des-auv " + cmd in capsys.readouterr().out


def test_top_level_help_lists_commands_and_exit_codes(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for cmd in ("check", "verify", "synth", "render", "convert", "info"):
        assert cmd in out
    said = " ".join(out.split("exit codes:")[1].split())
    assert said.startswith("0 holds (a run met its expectation), 1 a property fails (a run "
                           "missed), 2 bad input or usage, 3 internal error, 130 interrupted")


def test_info(capsys):
    rc, out, _ = run(capsys, "info", str(SPECS / "G.yaml"))
    assert rc == 0 and "G: 8 states, 19 events, 19 transitions" in out
    assert "controllable    Σ41, Σ51, Σ63, Σ81, Σ84, Σ85" in out
    rc, out, _ = run(capsys, "info", str(SPECS / "G.yaml"), "--json")
    j = json.loads(out)
    assert j["initial"] == ["S1"] and j["marked"] == ["S1"] and len(j["uncontrollable"]) == 13


def test_convert_notes_what_is_lost(capsys, tmp_path: Path):
    rc, _, err = run(capsys, "convert", str(SPECS / "G.yaml"), str(tmp_path / "G.wmod"))
    assert rc == 0
    assert err == ("note: wmod cannot carry state labels; event labels and reasons; progress "
                   "declarations\n")
    import des_auv

    back = des_auv.load(tmp_path / "G.wmod")
    assert set(back.transitions) == set(des_auv.load(SPECS / "G.yaml").transitions)


def test_stdin_and_stdout(tmp_path: Path):
    text = (SPECS / "F.yaml").read_text()
    proc = subprocess.run([sys.executable, "-m", "des_auv", "convert", "-", "-", "--to", "fsm"],
                          input=text, capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0 and proc.stdout.startswith("5\n")
    proc2 = subprocess.run([sys.executable, "-m", "des_auv", "check", "-", "--json"],
                           input=proc.stdout, capture_output=True, text=True, cwd=ROOT)
    # F alone has its plan-fail-reverse livelock (X2 ⇄ X3): exit 1, and it says so
    assert proc2.returncode == 1 and json.loads(proc2.stdout)["ok"] is False
    assert json.loads(proc2.stdout)["states"] == 5
    gen = (DATA / "faudes_machine.gen").read_text()
    proc3 = subprocess.run([sys.executable, "-m", "des_auv", "info", "-"], input=gen,
                           capture_output=True, text=True, cwd=ROOT)
    assert proc3.returncode == 0 and proc3.stdout.startswith("machine: 3 states")
