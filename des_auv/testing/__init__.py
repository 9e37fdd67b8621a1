"""Testing tools for des-auv's users: Hypothesis strategies over automata and their
strings, assertions that raise with the witness, and model-based testing of an
implementation against a declared automaton.  See docs/testing.md.

The assertions, runs and adapters need nothing beyond des-auv; the strategies and
:func:`model_test` need Hypothesis — ``pip install 'des-auv[testing]'``.

>>> import des_auv
>>> from des_auv.testing import assert_nonblocking, runs
>>> assert_nonblocking(des_auv.load_packaged("G"))
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .adapters import AutomatonAdapter, CompiledAdapter
from .assertions import (
    PropertyViolation,
    assert_controllable,
    assert_language_included,
    assert_no_livelock,
    assert_nonblocking,
)
from .conformance import Adapter, ModelDisagreement
from .walks import Lasso, NoLassoError, Run

if TYPE_CHECKING:
    from .model import ModelTestResult, model_machine, model_test
    from .strategies import automata, lassos, perturbed, runs, words

__all__ = [
    "Adapter",
    "AutomatonAdapter",
    "CompiledAdapter",
    "Lasso",
    "ModelDisagreement",
    "ModelTestResult",
    "NoLassoError",
    "PropertyViolation",
    "Run",
    "assert_controllable",
    "assert_language_included",
    "assert_no_livelock",
    "assert_nonblocking",
    "automata",
    "lassos",
    "model_machine",
    "model_test",
    "perturbed",
    "runs",
    "words",
]

_NEEDS_HYPOTHESIS = {
    "automata": "strategies", "runs": "strategies", "lassos": "strategies",
    "words": "strategies", "perturbed": "strategies",
    "model_test": "model", "model_machine": "model", "ModelTestResult": "model",
}


def __getattr__(name: str) -> Any:
    """The Hypothesis-based tools, imported when first asked for (so the assertions work
    without Hypothesis, and a missing Hypothesis is named with what to install)."""
    module = _NEEDS_HYPOTHESIS.get(name)
    if module is None:
        raise AttributeError(f"module 'des_auv.testing' has no attribute {name!r}")
    try:
        import hypothesis  # noqa: F401
    except ImportError:
        raise ImportError(f"des_auv.testing.{name} needs Hypothesis: pip install "
                          f"'des-auv[testing]' (or pip install hypothesis)") from None
    from importlib import import_module

    value = getattr(import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value
