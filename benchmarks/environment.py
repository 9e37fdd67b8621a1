"""What a benchmark ran on, recorded beside its figures in every benchmarks/results/*.json
(``"environment"``) and printed with them: Python, the libraries whose releases move
the figures (numpy, scipy, numba, llvmlite, networkx, libFAUDES), the CPU model and its
cores, and whether the install matches requirements/lock.txt.

A figure is only comparable with another measured on the same environment: numpy 2.3
changed ``np.unique``'s algorithm for integers and made the ``.gen`` reader 8× slower
before the reader stopped calling it (issue 32).
"""

from __future__ import annotations

import os
import platform
import re
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

LIBRARIES = ("numpy", "scipy", "numba", "llvmlite", "networkx", "faudes", "dd")
LOCK = Path(__file__).resolve().parent.parent / "requirements" / "lock.txt"


def _version(name: str) -> str | None:
    try:
        return version(name)
    except PackageNotFoundError:
        return None


def cpu_model() -> str:
    """The CPU's model name (/proc/cpuinfo on Linux), else what platform says."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def locked_versions(lock: Path = LOCK) -> dict[str, str]:
    """name → version pinned in the lock, for this Python (a universal lock may pin
    several versions of one package under markers: the one whose marker holds)."""
    pins: dict[str, str] = {}
    if not lock.exists():
        return pins
    from packaging.markers import Marker  # pip's own dependency, in every venv

    for line in lock.read_text().splitlines():
        m = re.match(r"^([A-Za-z0-9_.\-]+)==([^ ;\\]+)\s*(?:;\s*(.*?))?\s*\\?$", line)
        if not m:
            continue
        name, ver, marker = m.group(1).lower(), m.group(2), m.group(3)
        if marker and not Marker(marker).evaluate():
            continue
        pins[name] = ver
    return pins


def environment() -> dict[str, Any]:
    """The record stored with every result."""
    libs = {name: _version(name) for name in LIBRARIES}
    pins = locked_versions()
    moved = {name: {"installed": v, "locked": pins.get(name)} for name, v in libs.items()
             if v is not None and pins.get(name) not in (None, v)}
    return {
        "python": platform.python_version(),
        **libs,
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "machine": platform.machine(),
        "system": platform.system(),
        "locked": not moved if pins else None,
        "differs_from_lock": moved,
    }


def line(env: dict[str, Any]) -> str:
    """One line for a table's caption: "Python 3.11.7, numpy 2.4.6, …, 2 cores"."""
    libs = ", ".join(f"{k} {env[k]}" for k in LIBRARIES if env.get(k))
    lock = "" if env.get("locked") is None else \
        ("; the lock" if env["locked"] else "; NOT the lock")
    return f"Python {env['python']}, {libs}; {env['cpu']}, {env['cores']} cores{lock}"
