from __future__ import annotations

import os
from pathlib import Path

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

settings.register_profile("default", max_examples=150, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("ci", max_examples=300, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


@pytest.fixture(scope="session")
def G():
    import des_auv

    return des_auv.load(SPECS / "G.yaml")


@pytest.fixture(scope="session")
def Gc():
    import des_auv

    return des_auv.load(SPECS / "Gc.yaml")
