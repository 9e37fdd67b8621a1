"""Hides numba (and llvmlite) from every Python process started with this folder on
PYTHONPATH — the suite's run "as without numba" (`make test-nonumba`, a CI step): an
import of either raises ModuleNotFoundError, as on an install without the ``fast`` extra,
in the test processes and in every subprocess they start."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from importlib.abc import MetaPathFinder
from importlib.machinery import ModuleSpec
from types import ModuleType

HIDDEN = ("numba", "llvmlite")


class _Hide(MetaPathFinder):
    def find_spec(self, fullname: str, path: Sequence[str] | None,
                  target: ModuleType | None = None) -> ModuleSpec | None:
        if fullname.split(".")[0] in HIDDEN:
            raise ModuleNotFoundError(f"No module named {fullname!r} (hidden)", name=fullname)
        return None


sys.meta_path.insert(0, _Hide())
