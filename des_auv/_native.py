"""When to use the compiled kernels (:mod:`des_auv._kernels`, numba), without importing them.

numba costs about 0.3 s in a fresh process (its import, ~0.12 s, and the first call's
set-up, ~0.15 s), so only inputs of at least :data:`NATIVE_MIN` elements go to the
kernels; ``DES_AUV_NATIVE=0`` keeps everything on the numpy paths (the tests run both
and compare).
"""

from __future__ import annotations

import os
from types import ModuleType

NATIVE_MIN = 200_000  # elements: below this the numpy path beats numba's start-up


def wanted(size: int) -> bool:
    """Whether an input of ``size`` elements goes to the compiled kernels."""
    return size >= NATIVE_MIN and os.environ.get("DES_AUV_NATIVE", "1") != "0"


def kernels() -> ModuleType:
    """:mod:`des_auv._kernels`, imported (and numba with it) on first use."""
    from . import _kernels
    return _kernels
