"""What CI runs is what it says: .ci/run selects the Hypothesis profile "ci" (registered
in tests/conftest.py: derandomised, no example database), and a run under it uses it."""

from __future__ import annotations

import os
import re
import subprocess
import sys

from hypothesis import settings

from tests.conftest import ROOT


def test_ci_run_selects_the_ci_profile():
    text = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    exported = re.search(r"^export HYPOTHESIS_PROFILE=(\w+)$", text, re.M)
    assert exported and exported.group(1) == "ci"
    assert text.index("export HYPOTHESIS_PROFILE") < text.index("make test")
    ci = settings.get_profile("ci")
    assert ci.derandomize and ci.database is None and ci.deadline is None


def test_the_profile_in_force_is_the_one_the_environment_names():
    if os.environ.get("HYPOTHESIS_PROFILE") == "ci":
        assert settings.default.derandomize
    probe = subprocess.run(
        [sys.executable, "-c", "import tests.conftest as c; from hypothesis import settings; "
                               "print(c.PROFILE, settings.default.derandomize)"],
        cwd=ROOT, env={**os.environ, "HYPOTHESIS_PROFILE": "ci"}, capture_output=True,
        text=True)
    assert probe.returncode == 0, probe.stderr
    assert probe.stdout.split() == ["ci", "True"]
