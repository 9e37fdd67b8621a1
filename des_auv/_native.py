"""When to use the compiled kernels (:mod:`des_auv._kernels`, numba), without importing them.

numba costs about 0.3 s in a fresh process (its import, ~0.12 s, and the first call's
set-up, ~0.15 s) — the load and trim path's kernels avoid it once compiled
(:mod:`des_auv._objcode`), the rest pay it — so only inputs of at least
:data:`NATIVE_MIN` elements go to the kernels; ``DES_AUV_NATIVE=0`` keeps everything
on the numpy paths (the tests run both and compare).
"""

from __future__ import annotations

import os
import threading
from types import ModuleType

NATIVE_MIN = 200_000  # elements: below this the numpy path beats numba's start-up


def wanted(size: int) -> bool:
    """Whether an input of ``size`` elements goes to the compiled kernels."""
    return size >= NATIVE_MIN and os.environ.get("DES_AUV_NATIVE", "1") != "0"


def kernels() -> ModuleType:
    """:mod:`des_auv._kernels`, imported (and numba with it) on first use."""
    from . import _kernels
    return _kernels


def reach_kernels() -> ModuleType:
    """:mod:`des_auv._reach_kernels`: the load and trim path's kernels, run from their
    machine code without importing numba once it has been compiled (:mod:`._objcode`)."""
    from . import _reach_kernels
    return _reach_kernels


def prepare(n_bytes: int) -> threading.Thread | None:
    """Before reading an input of ``n_bytes`` that will go to numba's kernels (``check``
    of a large file), import numba and set up its registries in a thread (~0.3 s): the
    read itself runs on kernels kept as machine code that let go of the GIL, so the two
    overlap.  The caller joins the thread after the read, so nothing exits while numba
    is half imported.  Small inputs, or ``DES_AUV_NATIVE=0``: nothing (None)."""
    if not wanted(n_bytes // PREPARE_BYTES_PER_ELEMENT):
        return None

    def warm() -> None:
        kernels().warm()

    thread = threading.Thread(target=warm, name="des-auv-numba", daemon=True)
    thread.start()
    return thread


PREPARE_BYTES_PER_ELEMENT = 20  # a transition of a .gen file is some 20 bytes
