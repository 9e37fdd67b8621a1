"""Certificates (des_auv.certificate) and the independent checker (proofs/checker.py):
the checker stands alone, accepts what des-auv proves, and rejects any single change."""

from __future__ import annotations

import ast
import copy
import importlib.util
import json
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv.certificate import check_certificate, verify_certificate
from des_auv.check import check
from des_auv.supervisor import load_supervisor
from des_auv.verify import verify

from .strategies import automata

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
CHECKER = ROOT / "proofs" / "checker.py"
PAPER_M = Path(__file__).parent / "data" / "m_paper"

_spec = importlib.util.spec_from_file_location("independent_checker", CHECKER)
assert _spec is not None and _spec.loader is not None
checker = importlib.util.module_from_spec(_spec)
sys.modules["independent_checker"] = checker
_spec.loader.exec_module(checker)


def test_the_checker_imports_nothing_of_des_auv():
    tree = ast.parse(CHECKER.read_text())
    mods = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            mods |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            mods.add(node.module.split(".")[0])
    allowed = set(sys.stdlib_module_names) | {"yaml"}
    assert mods <= allowed, mods - allowed
    assert "des_auv" not in CHECKER.read_text().replace("des-auv", "")


def _verify_cert(plant: Path, sup_path: Path) -> dict[str, Any]:
    sup = load_supervisor(sup_path)
    rep = verify(des_auv.load(plant), sup)
    return json.loads(json.dumps(verify_certificate(rep, plant, sup_path, sup)))


def _check_cert(path: Path) -> dict[str, Any]:
    return json.loads(json.dumps(check_certificate(check(des_auv.load(path)), path)))


def _accepts(cert: dict[str, Any]) -> list[str]:
    return checker.check_certificate(cert, Path("/"))


def _rejects(cert: dict[str, Any]) -> str:
    with pytest.raises(checker.Reject) as exc:
        checker.check_certificate(cert, Path("/"))
    return str(exc.value)


@pytest.fixture(scope="module")
def m_cert() -> dict[str, Any]:
    return _verify_cert(SPECS / "Gc.yaml", SPECS / "M.yaml")


def test_every_holds_of_M_on_Gc_is_accepted(m_cert):
    assert all(v["holds"] for v in m_cert["verdicts"].values())
    lines = _accepts(m_cert)
    assert len(lines) == 7 and all("fails" not in x for x in lines)
    assert m_cert["inputs"]["supervisor"]["sha256"] and m_cert["subject"]["states"] == 987
    assert m_cert["verdicts"]["livelock_bounded"]["interleaved"] == ["s24", "s42"]


def test_a_livelock_read_without_the_specs_interleaving_is_refused(m_cert):
    """The invariant was computed for the cycle read through the hand-overs; a
    certificate that claims it for another reading is not the spec's claim."""
    cert = copy.deepcopy(m_cert)
    cert["verdicts"]["livelock_bounded"]["interleaved"] = []
    assert "interleaved events are not the spec's" in _rejects(cert)


def test_the_checkers_matcher_is_its_own_and_agrees():
    """proofs/checker.py builds the interleaved matcher itself (breadth-first over the
    NFA's position sets); on the paper's cycle it agrees with des-auv's."""
    from des_auv.algorithms.patterns import kmp_delta

    word = ["s12", "s24", "s41"] * 3
    events = ["s12", "s24", "s41", "s42", "sg", "s13", "s21"]
    for inter in ([], ["s24", "s42"], ["s42"], ["sg"]):
        assert checker.matcher(word, events, inter) == kmp_delta(word, events, inter)


def test_the_paper_M_fails_and_the_checker_confirms():
    cert = _verify_cert(PAPER_M / "Gc.yaml", PAPER_M / "M.yaml")
    assert not cert["verdicts"]["interventions_bounded"]["holds"]
    lines = _accepts(cert)
    assert any(x.startswith("interventions_bounded: fails, confirmed") for x in lines)


@pytest.mark.parametrize("name", ["G", "F", "Gc"])
def test_check_certificates_of_the_paper_models(name):
    cert = _check_cert(SPECS / f"{name}.yaml")
    lines = _accepts(cert)
    assert any("no_livelock: fails, confirmed" in x for x in lines)  # each has a livelock


def test_a_changed_spec_is_refused(m_cert, tmp_path):
    cert = copy.deepcopy(m_cert)
    cert["inputs"]["supervisor"]["sha256"] = "0" * 64
    assert "not the file the certificate was made for" in _rejects(cert)


def test_a_certificate_that_claims_too_much_is_refused(m_cert):
    cert = _verify_cert(PAPER_M / "Gc.yaml", PAPER_M / "M.yaml")
    lie = copy.deepcopy(cert)
    lie["verdicts"]["interventions_bounded"] = {"holds": True, "rank": [0] * len(
        cert["states"])}
    assert "does not fall" in _rejects(lie)
    cert2 = copy.deepcopy(m_cert)
    cert2["verdicts"]["admissible"] = {"holds": False, "witness": ["s12"]}
    assert "decided here, it holds" in _rejects(cert2)


# ------------------------------------------------------------ any single change rejects
def _mutations(cert: dict[str, Any], draw: Any) -> dict[str, Any] | None:
    """One change to one piece of evidence."""
    c = copy.deepcopy(cert)
    v = c["verdicts"]
    kinds = [k for k in ("rank", "enabled", "invariant", "pairs")
             if any(k in x for x in v.values())]
    if c["states"] is not None:  # a verify certificate names its states
        kinds.append("state")
    if not kinds:  # every verdict fails: nothing but witnesses (tested on their own)
        return None
    kind = draw(st.sampled_from(kinds))
    if kind == "state":
        i = draw(st.integers(0, len(c["states"]) - 1))
        c["states"][i] = c["states"][i] + "x"
        return c
    name = draw(st.sampled_from(sorted(n for n, x in v.items() if kind in x
                                       and n != "interventions_bounded")))
    ev = v[name][kind]
    i = draw(st.integers(0, len(ev) - 1))
    if kind == "rank":
        ev[i] = draw(st.integers(-1, max(ev) + 2).filter(lambda r: r != ev[i]))
    elif kind == "enabled":
        events = sorted({e for e in ev if e is not None}) + [None, "nope"]
        ev[i] = draw(st.sampled_from(events).filter(lambda e: e != ev[i]))
    elif kind == "invariant":
        if draw(st.booleans()):
            del ev[i]
        else:
            ev[i] = [ev[i][0], ev[i][1] + draw(st.integers(1, 3))]
    else:  # pairs
        if draw(st.booleans()):
            del ev[i]
        else:
            other = draw(st.sampled_from(c["states"]).filter(lambda s: s != ev[i][1]))
            ev[i] = [ev[i][0], other]
            if ev[i] in ev[:i] + ev[i + 1:]:
                del ev[i]
    return c


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.data())
def test_any_single_change_to_M_certificate_is_rejected(m_cert, data):
    changed = _mutations(m_cert, data.draw)
    assert changed is not None
    _rejects(changed)


@settings(max_examples=120, deadline=None)
@given(automata(max_states=8, max_events=4), st.data())
def test_random_automata_certificates_are_accepted_and_changes_rejected(tmp_path_factory,
                                                                        a, data):
    path = tmp_path_factory.mktemp("rand") / "a.yaml"
    des_auv.save(a, path)
    cert = _check_cert(path)
    _accepts(cert)
    changed = _mutations(cert, data.draw)
    if changed is not None:
        _rejects(changed)


@pytest.mark.parametrize("name", ["G", "F", "Gc"])
def test_every_changed_event_of_a_lasso_is_rejected(name):
    cert = _check_cert(SPECS / f"{name}.yaml")
    lasso = cert["verdicts"]["no_livelock"]["lasso"]
    events = sorted(des_auv.load(SPECS / f"{name}.yaml").events)
    for part in ("prefix", "cycle"):
        for i, e in enumerate(lasso[part]):
            for other in events:
                if other == e:
                    continue
                c = copy.deepcopy(cert)
                c["verdicts"]["no_livelock"]["lasso"][part][i] = other
                _rejects(c)


def test_every_changed_event_of_the_paper_M_lasso_is_rejected():
    cert = _verify_cert(PAPER_M / "Gc.yaml", PAPER_M / "M.yaml")
    lasso = cert["verdicts"]["interventions_bounded"]["lasso"]
    events = sorted(set(des_auv.load(PAPER_M / "Gc.yaml").events) | {"sm12", "sm13", "sm41"})
    for part in ("prefix", "cycle"):
        for i, e in enumerate(lasso[part]):
            for other in events:
                if other != e:
                    c = copy.deepcopy(cert)
                    c["verdicts"]["interventions_bounded"]["lasso"][part][i] = other
                    _rejects(c)


# ------------------------------------------------------------ random supervisors
CONTROLLABLE = ["s41", "s51", "s63", "s81", "s84", "s85"]


@settings(max_examples=25, deadline=None)
@given(st.lists(st.sampled_from(CONTROLLABLE), unique=True), st.integers(1, 3),
       st.integers(1, 4))
def test_random_supervisors_certificates_are_accepted(tmp_path_factory, idle, k, wander):
    d = tmp_path_factory.mktemp("sup")
    for f in ("F.yaml", "Gc.yaml", "G.yaml"):
        (d / f).write_text((SPECS / f).read_text())
    text = (SPECS / "M.yaml").read_text()
    text = text.replace("    enable: [s41, s51, s63, s81, s84, s85]\n",
                        f"    enable: [{', '.join(idle)}]\n")
    text = text.replace("    pattern: [s12, s24, s41]\n    bound: 2\n    interleaved",
                        f"    pattern: [s12, s24, s41]\n    bound: {k}\n    interleaved")
    text = text.replace("    pattern: [s24, s42]\n    bound: 3\n",
                        f"    pattern: [s24, s42]\n    bound: {wander}\n")
    (d / "M.yaml").write_text(text)
    cert = _verify_cert(d / "Gc.yaml", d / "M.yaml")
    lines = _accepts(cert)
    assert len(lines) == 7
    # transparent exactly when idle enables every controllable event of G
    assert cert["verdicts"]["transparent"]["holds"] == (set(idle) == set(CONTROLLABLE))


# ------------------------------------------------------------ supcon certificates
def _synth_cert(plant_path: Path, spec: dict[str, Any], made: list[str] | None = None
                ) -> dict[str, Any]:
    from des_auv.algorithms.control import make_uncontrollable, synthesize
    from des_auv.algorithms.patterns import pattern_spec
    from des_auv.certificate import synth_certificate

    plant = make_uncontrollable(des_auv.load(plant_path), made or [])
    s = (des_auv.load(spec["file"]) if "file" in spec
         else pattern_spec(plant.event_objects, spec["pattern"], spec["bound"]))
    cert = synth_certificate(plant, synthesize(plant, s), plant_path, spec, made or [])
    return json.loads(json.dumps(cert, default=str))


def _synth_mutations(cert: dict[str, Any], draw: Any) -> list[dict[str, Any]]:
    """Changes that each make a false claim: a wrong rank, a removed state claimed kept,
    a kept state claimed removed, a removal for a controllable event, the verdict
    flipped."""
    v = cert["verdicts"]["supervisor_exists"]
    out = []
    c = copy.deepcopy(cert)
    c["verdicts"]["supervisor_exists"]["holds"] = not v["holds"]
    out.append(c)
    if v["kept"]:
        i = draw(st.integers(0, len(v["kept"]) - 1))
        c = copy.deepcopy(cert)
        c["verdicts"]["supervisor_exists"]["kept"][i][2] += draw(st.sampled_from([-1, 1]))
        out.append(c)
        c = copy.deepcopy(cert)
        p, q, _ = c["verdicts"]["supervisor_exists"]["kept"].pop(i)
        c["verdicts"]["supervisor_exists"]["removed"].append([p, q, 1, "blocking"])
        out.append(c)
    if v["removed"]:
        i = draw(st.integers(0, len(v["removed"]) - 1))
        c = copy.deepcopy(cert)
        p, q, _, _ = c["verdicts"]["supervisor_exists"]["removed"].pop(i)
        c["verdicts"]["supervisor_exists"]["kept"].append([p, q, draw(st.integers(0, 3))])
        c["verdicts"]["supervisor_exists"]["holds"] = True
        out.append(c)
    return out


def test_supcon_certificates_of_the_paper_partitions(tmp_path):
    every_g = list(des_auv.load(SPECS / "G.yaml").events)
    pattern = {"pattern": ["s12", "s24", "s41"], "bound": 2}
    for name, made, exists, n in [("G", [], True, 16), ("G", every_g, False, 0),
                                  ("Gc", [], True, 19), ("Gc", every_g, False, 0)]:
        cert = _synth_cert(SPECS / f"{name}.yaml", pattern, made)
        assert cert["verdicts"]["supervisor_exists"]["holds"] is exists
        assert cert["subject"]["states"] == n
        (line,) = _accepts(cert)
        assert line.startswith("supervisor_exists: " + ("holds" if exists else "fails"))


def test_a_partition_changed_in_the_certificate_is_rejected():
    cert = _synth_cert(SPECS / "G.yaml", {"pattern": ["s12", "s24", "s41"], "bound": 2})
    cert["uncontrollable"] = ["s41"]  # then Σ41 cannot be withheld: no supervisor
    assert "uncontrollable" in _rejects(cert)


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(automata(max_states=7, max_events=4), automata(max_states=4, max_events=3), st.data())
def test_random_supcon_certificates_are_accepted_and_false_claims_rejected(
        tmp_path, plant, spec, data):
    plant_path, spec_path = tmp_path / "plant.yaml", tmp_path / "spec.yaml"
    des_auv.save(plant, plant_path)
    des_auv.save(spec, spec_path)  # spec events e0..e2 are among the plant's or not
    if not set(spec.events) <= set(plant.events):
        return
    cert = _synth_cert(plant_path, {"file": spec_path})
    assert cert["subject"]["states"] == des_auv.supcon(plant, spec).n_states
    _accepts(cert)
    for changed in _synth_mutations(cert, data.draw):
        _rejects(changed)


def test_maximal_certificates(m_cert, tmp_path):
    from des_auv.algorithms.language import project
    from des_auv.algorithms.patterns import pattern_spec

    Gc, sup = des_auv.load(SPECS / "Gc.yaml"), load_supervisor(SPECS / "M.yaml")
    live = {"pattern": ["s12", "s24", "s41"], "bound": 2}
    rep = verify(Gc, sup, maximal=pattern_spec(Gc.event_objects, live["pattern"], 2))
    cert = json.loads(json.dumps(verify_certificate(rep, SPECS / "Gc.yaml",
                                                    SPECS / "M.yaml", sup, live)))
    assert _accepts(cert)[-1].startswith("maximal: fails, confirmed: supcon allows s10 s0r")
    for bad in (["s10"], ["s10", "s0r", "s01"], ["s12", "s0r"]):
        c = copy.deepcopy(cert)
        c["verdicts"]["maximal"]["witness"] = bad
        _rejects(c)
    c = copy.deepcopy(cert)
    c["verdicts"]["maximal"]["holds"] = True
    assert "refuses" in _rejects(c)
    # the loop's own language as the spec: supcon is inside the loop, maximal holds
    seen = tmp_path / "seen.yaml"
    des_auv.save(project(rep.subject, Gc.events, name="seen"), seen)
    rep = verify(Gc, sup, maximal=des_auv.load(seen))
    assert rep.properties["maximal"].holds
    cert = json.loads(json.dumps(verify_certificate(rep, SPECS / "Gc.yaml", SPECS / "M.yaml",
                                                    sup, {"file": seen}), default=str))
    assert _accepts(cert)[-1].startswith("maximal: holds, checked")
    c = copy.deepcopy(cert)
    c["verdicts"]["maximal"]["holds"] = False
    c["verdicts"]["maximal"]["witness"] = ["s10", "s0r"]
    _rejects(c)
