"""The paper's claims (proofs/paper_claims.py) hold, and the demo writes its reports."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

sys.path.insert(0, str(ROOT / "proofs"))
import paper_claims  # noqa: E402


@pytest.mark.parametrize("claim", paper_claims.CLAIMS, ids=lambda c: c.check.__name__)
def test_claim_holds(claim):
    holds, witness = claim.check()
    assert holds, witness


def test_demo_writes_reports(tmp_path: Path):
    proc = subprocess.run([sys.executable, str(ROOT / "proofs" / "paper_claims.py"), "--out",
                           str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "8 of 8 claims hold" in proc.stdout
    assert (tmp_path / "M_on_Gc.verify.json").exists()
    for name in ("G", "G_livelock", "Gc", "F", "M_on_Gc.loop"):
        assert (tmp_path / f"{name}.svg").read_text().lstrip().startswith("<?xml")
        assert (tmp_path / f"{name}.png").read_bytes()[:4] == b"\x89PNG"
    g = json.loads((tmp_path / "G.check.json").read_text())
    assert ["s12", "s24", "s41"] in [lv["cycle"] for lv in g["livelocks"]]
    assert "(Σ12 Σ24 Σ41)^ω" in (tmp_path / "G.check.txt").read_text()
