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
    for path in re.findall(r"`((?:des_auv|specs|proofs|docs|tests|benchmarks)/[^`]+)`", text):
        assert (ROOT / path.split("::")[0]).exists(), path
