from __future__ import annotations

import importlib
import os
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
DATA = Path(__file__).resolve().parent / "data"

# Not test modules: the numba hider would hide numba from the process that imported it
# for its doctests (it is for PYTHONPATH, `make test-nonumba`).
collect_ignore = ["support"]

# A small valid spec that the error tests mutate one line at a time.
GOOD_SPEC = """\
name: m
states: [idle, busy]
events:
  - {id: a, controllable: true}
  - b
transitions:
  - [idle, a, busy]
  - [busy, b, idle]
initial: idle
marked: [idle]
"""

class MissingOracle:
    """Stands for an oracle library that is not installed: a test that touches it is
    skipped with the reason, at run time — the module's other tests still run (a
    module-level ``pytest.importorskip`` would skip them all)."""

    def __init__(self, name: str, reason: str) -> None:
        self._name, self._reason = name, reason

    def __getattr__(self, attr: str) -> Any:
        if attr.startswith("_") or attr in ("pytestmark", "patchings"):
            raise AttributeError(attr)  # what collection and inspection ask of any object
        pytest.skip(self._reason)


def oracle(name: str, reason: str) -> Any:
    """The oracle module (libFAUDES, scikit-fuzzy), or a :class:`MissingOracle`."""
    try:
        return importlib.import_module(name)
    except ImportError:
        return MissingOracle(name, reason)


# Locally, new random examples each run (the example database replays a failure); in CI
# (.ci/run sets HYPOTHESIS_PROFILE=ci) the same examples every run, from a fixed seed
# derived from each test, so a red CI run is reproduced by running it again — with the
# same budget, so CI time stays what make test measures.
settings.register_profile("default", max_examples=150, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("ci", max_examples=150, deadline=None, derandomize=True,
                          database=None, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "default")
settings.load_profile(PROFILE)


@pytest.fixture(scope="session")
def G():
    import des_auv

    return des_auv.load(SPECS / "G.yaml")


@pytest.fixture(scope="session")
def Gc():
    import des_auv

    return des_auv.load(SPECS / "Gc.yaml")
