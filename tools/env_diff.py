"""Which installed releases differ from requirements/lock.txt (`make test-latest`):
``python tools/env_diff.py [LOCK]`` prints one line per package that moved, newest first
in importance — the libraries whose releases move the benchmarks (numpy, scipy, numba,
llvmlite, networkx, libFAUDES) — then the rest; exit 0 always (a report, not a check)."""

from __future__ import annotations

import sys
from importlib.metadata import distributions
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
from environment import LIBRARIES, locked_versions  # noqa: E402


def main(argv: list[str]) -> int:
    lock = Path(argv[0]) if argv else Path(__file__).resolve().parent.parent / \
        "requirements" / "lock.txt"
    pins = locked_versions(lock)
    installed = {d.metadata["Name"].lower().replace("_", "-"): d.version
                 for d in distributions() if d.metadata["Name"]}
    moved = [(name, pins[name], installed.get(name.replace("_", "-")))
             for name in sorted(pins) if installed.get(name.replace("_", "-")) != pins[name]]
    moved.sort(key=lambda m: (m[0] not in LIBRARIES, m[0]))
    print(f"against {lock}: {len(moved)} of {len(pins)} locked packages differ")
    for name, locked, now in moved:
        mark = "  *" if name in LIBRARIES else "   "
        print(f"{mark} {name:<28} locked {locked:<14} installed {now or '(absent)'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
