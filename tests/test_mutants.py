"""The mutation suite (tests/data/mutants.yaml): each mutant of specs/M.yaml is rejected
by des-auv verify, naming exactly the properties it breaks, each with a witness — and the
independent checker confirms every failing verdict from the certificate."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest
import yaml

import des_auv
from des_auv.certificate import verify_certificate
from des_auv.supervisor import load_supervisor
from des_auv.verify import verify

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
MUTANTS = yaml.safe_load((Path(__file__).parent / "data" / "mutants.yaml").read_text())

_spec = importlib.util.spec_from_file_location("independent_checker_m",
                                               ROOT / "proofs" / "checker.py")
assert _spec is not None and _spec.loader is not None
checker = importlib.util.module_from_spec(_spec)
sys.modules["independent_checker_m"] = checker
_spec.loader.exec_module(checker)


def test_at_least_twelve_mutants():
    assert len(MUTANTS) >= 12
    assert len({m["name"] for m in MUTANTS}) == len(MUTANTS)


@pytest.mark.parametrize("m", MUTANTS, ids=[m["name"] for m in MUTANTS])
def test_mutant_is_rejected_by_both(tmp_path, m):
    text = (SPECS / "M.yaml").read_text()
    assert text.count(m["replace"]) >= 1, m["name"]
    for f in ("F.yaml", "Gc.yaml", "G.yaml"):
        (tmp_path / f).write_text((SPECS / f).read_text())
    (tmp_path / "M.yaml").write_text(text.replace(m["replace"], m["with"], 1))
    sup = load_supervisor(tmp_path / "M.yaml")
    rep = verify(des_auv.load(tmp_path / "Gc.yaml"), sup)
    failed = [n for n, p in rep.properties.items() if not p.holds]
    assert failed == m["breaks"], (m["name"], failed)
    for n in failed:
        p = rep.properties[n]
        assert p.witness or p.lasso, n  # every verdict has its witness
    cert = json.loads(json.dumps(verify_certificate(rep, tmp_path / "Gc.yaml",
                                                    tmp_path / "M.yaml", sup)))
    lines = checker.check_certificate(cert, Path("/"))
    confirmed = [x.split(":")[0] for x in lines if "fails, confirmed" in x]
    assert confirmed == m["breaks"]
    # the checker does not take a mutant's word: told it holds, it refuses
    lie = json.loads(json.dumps(cert))
    lie["verdicts"][failed[0]] = {"holds": True}
    with pytest.raises(checker.Reject):
        checker.check_certificate(lie, Path("/"))
