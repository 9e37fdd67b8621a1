"""The direction of dependencies: sim depends on des_auv, never the reverse."""

from __future__ import annotations

import re

from tests.conftest import ROOT


def test_des_auv_never_imports_sim():
    for f in (ROOT / "des_auv").rglob("*.py"):
        text = f.read_text()
        assert not re.search(r"^\s*(from sim\b|import sim\b)", text, re.M), f


def test_simulate_reaches_the_cli_through_an_entry_point():
    text = (ROOT / "pyproject.toml").read_text()
    assert '[project.entry-points."des_auv.commands"]' in text
    assert 'simulate = "sim.cli:register"' in text
