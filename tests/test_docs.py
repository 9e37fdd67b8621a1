"""The docs stay true: docs/cli.md is what the commands print now."""

from __future__ import annotations

import sys

from tests.conftest import ROOT

sys.path.insert(0, str(ROOT / "docs"))
import build_cli_md  # noqa: E402


def test_cli_md_is_current():
    assert (ROOT / "docs" / "cli.md").read_text() == build_cli_md.render(), (
        "docs/cli.md is stale: run python docs/build_cli_md.py")


def test_paper_map_names_existing_files():
    import re

    text = (ROOT / "docs" / "paper-map.md").read_text()
    for path in re.findall(r"`((?:des_auv|sim|specs|proofs|docs|tests|benchmarks)/[^`]+)`",
                           text):
        p = path.split("::")[0]
        assert list(ROOT.glob(p)) if "*" in p else (ROOT / p).exists(), path


def test_simulator_md_rule_tables_are_current():
    import build_simulator_md

    from sim.control.fuzzy import load_controllers

    text = (ROOT / "docs" / "simulator.md").read_text()
    for name, c in load_controllers().items():
        assert build_simulator_md.table(c) in text, (
            f"docs/simulator.md is stale for {name}: run python docs/build_simulator_md.py")
        assert (ROOT / "docs" / "figures" / f"fuzzy_{name}.png").exists()


def test_proofs_md_is_current():
    import build_proofs_md

    assert (ROOT / "docs" / "proofs.md").read_text() == build_proofs_md.render(), (
        "docs/proofs.md is stale: run python docs/build_proofs_md.py")


def test_testing_md_is_current_and_its_example_runs():
    """docs/testing.md is what its example's tests report now: building it runs them —
    the bug caught by both the property test and model_test, the fix passing all four."""
    import build_testing_md

    assert (ROOT / "docs" / "testing.md").read_text() == build_testing_md.render(), (
        "docs/testing.md is stale: run python docs/build_testing_md.py")
