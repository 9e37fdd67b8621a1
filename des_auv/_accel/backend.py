"""Whether the compiled forms apply, and how they are compiled: the one place that knows
numba.

numba is optional (the ``fast`` extra; the Makefile installs it).  Without it, or with
``DES_AUV_NUMBA=0``, :func:`compiled` hands back the Python function itself — the
kernels are plain Python that numba can compile, so they still run, slowly — and
:func:`available` is False, so that every public function of :mod:`des_auv._accel`
takes its numpy/scipy path instead.  ``DES_AUV_NATIVE=0`` keeps numba for the
simulator's step but sends every graph and reader kernel to numpy (the tests run both
and compare).

Compiled code is kept by numba's own on-disk cache (``cache=True``: beside the source in
``__pycache__``, or numba's user-wide directory; numba writes each file whole, by a
rename).  numba does not survive a cache file that is truncated or overwritten — the
first call raises from ``pickle`` — so every kernel called from Python is an
:class:`Entry`: its first call in a process that fails while a des-auv cache file
exists removes those files (:func:`heal`) and compiles afresh.

numba's start-up costs a fresh process some 0.3–0.5 s (its import and the first call's
set-up of its typing registries): :data:`NATIVE_MIN` keeps small inputs on numpy, and
:func:`prepare` overlaps that start-up with the read of a large file.
"""

from __future__ import annotations

import glob
import importlib.util
import os
import pickle
import struct
import sys
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, TypeVar

NATIVE_MIN = 200_000  # elements: below this the numpy path beats numba's start-up
PREPARE_BYTES_PER_ELEMENT = 20  # a transition of a .gen file is some 20 bytes

T = TypeVar("T")
_modules: list[str] = []  # the modules whose kernels numba caches (for heal)
_lock = threading.Lock()
healed: list[str] = []  # cache files removed by heal() in this process (for the tests)


def _numba_wanted() -> bool:
    return os.environ.get("DES_AUV_NUMBA", "1") != "0"


_AVAILABLE: bool | None = None


def available() -> bool:
    """Whether numba is installed and not switched off (``DES_AUV_NUMBA=0``): kernels
    then run compiled.  Found without importing numba."""
    global _AVAILABLE
    if _AVAILABLE is None:
        try:
            _AVAILABLE = _numba_wanted() and importlib.util.find_spec("numba") is not None
        except (ImportError, ValueError):  # a broken or hidden install
            _AVAILABLE = False
    return _AVAILABLE


def wanted(size: int) -> bool:
    """Whether an input of ``size`` elements goes to the compiled kernels: numba there,
    the input large enough to repay its start-up, and ``DES_AUV_NATIVE`` not 0."""
    return size >= NATIVE_MIN and os.environ.get("DES_AUV_NATIVE", "1") != "0" \
        and available()


def _numba() -> Any:
    import numba  # noqa: PLC0415 — imported only where a kernel is declared with numba
    return numba


def compiled(**options: Any) -> Callable[[Callable[..., Any]], Any]:
    """numba's ``njit`` (letting go of the GIL, with its on-disk cache — or without it
    where no directory can hold one: numba refuses ``cache=True`` outright for a
    read-only install with no writable home), or, without numba, the function itself.

    For kernels that other kernels call; a kernel called from Python is an
    :func:`entry` of one of these."""
    def wrap(f: Callable[..., Any]) -> Any:
        if not available():
            return f
        _register(f.__module__)
        nb = _numba()
        try:
            return nb.njit(cache=True, nogil=True, **options)(f)
        except RuntimeError:  # "cannot cache function …: no locator available"
            return nb.njit(cache=False, nogil=True, **options)(f)
    return wrap


def _register(module: str) -> None:
    with _lock:
        if module not in _modules:
            _modules.append(module)


# what a cache file numba cannot read raises on the first call (its index and data are
# pickles): truncated, overwritten, or written by something else
_CACHE_ERRORS = (pickle.UnpicklingError, EOFError, struct.error, ValueError, TypeError,
                 AttributeError, ImportError, IndexError, KeyError, OSError)


class Entry:
    """A compiled kernel called from Python: the kernel itself after a first call that
    went well; a first call that raises while des-auv cache files exist heals them
    (:func:`heal`) and runs once more, compiling afresh."""

    def __init__(self, kernel: Any) -> None:
        self.kernel = kernel
        self.py_func = getattr(kernel, "py_func", kernel)
        self.__doc__ = self.py_func.__doc__
        self.__name__ = self.py_func.__name__
        self.__wrapped__ = self.py_func
        self._ready = not available()  # plain Python: nothing to load

    def __call__(self, *args: Any) -> Any:
        if self._ready:
            return self.kernel(*args)
        try:
            out = self.kernel(*args)
        except _CACHE_ERRORS:
            if not heal():
                raise  # no cache file to blame: the error is the call's own
            out = self.kernel(*args)
        self._ready = True
        return out


def entry(kernel: Any) -> Any:
    """The Python-facing form of a :func:`compiled` kernel (see :class:`Entry`)."""
    return Entry(kernel)


def cache_files() -> list[Path]:
    """numba's cache files of des-auv's kernel modules: ``<module>.<function>-<line>…``
    ``.nbi`` (index) and ``.nbc`` (code), beside the source in ``__pycache__`` or in
    numba's user-wide directory (the locations numba's documentation gives)."""
    found: list[Path] = []
    for name in list(_modules):
        module = sys.modules.get(name)
        source = getattr(module, "__file__", None)
        if not source:
            continue
        stem = Path(source).stem
        dirs = [Path(source).parent / "__pycache__"]
        user = os.environ.get("NUMBA_CACHE_DIR")
        if user:
            dirs.append(Path(user))
        dirs.append(Path(os.path.expanduser("~")) / ".cache" / "numba")
        for d in dirs:
            if d.is_dir():
                pattern = "**/" if d.name != "__pycache__" else ""
                found += [Path(p) for p in glob.glob(str(d / f"{pattern}{stem}.*.nb[ic]"),
                                                     recursive=True)]
    return found


def heal() -> bool:
    """Remove des-auv's numba cache files (numba then compiles afresh and writes them
    anew); whether there were any."""
    files = cache_files()
    for f in files:
        try:
            f.unlink()
            healed.append(str(f))
        except OSError:
            pass
    return bool(files)


def background(size: int, work: Callable[[], T]) -> Callable[[], T]:
    """A getter of ``work()``: started now in a thread when an input of ``size`` goes to
    the compiled kernels (they let go of the GIL, so it overlaps what the caller does
    meanwhile), else computed on the getter's first call; either way once."""
    if not wanted(size):
        memo: list[T] = []

        def lazily() -> T:
            if not memo:
                memo.append(work())
            return memo[0]
        return lazily
    pool = ThreadPoolExecutor(max_workers=1)
    pending = pool.submit(work)
    pool.shutdown(wait=False)  # the thread ends with the work

    def result() -> T:
        return pending.result()
    return result


def status() -> dict[str, Any]:
    """What this process has: numba's version (or None) and whether kernels run compiled."""
    version = None
    if available():
        from importlib.metadata import PackageNotFoundError
        from importlib.metadata import version as _version
        try:
            version = _version("numba")
        except PackageNotFoundError:
            version = None
    return {"numba": version, "compiled": available(),
            "native_min": NATIVE_MIN if os.environ.get("DES_AUV_NATIVE", "1") != "0"
            else None}
