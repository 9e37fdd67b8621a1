"""The data that ships with des-auv: the paper's automata, supervisor, fuzzy controllers
and the spec schema (the top-level ``specs/`` folder, installed as the data package
``des_auv.specs``), found through :mod:`importlib.resources` — so a wheel installed
anywhere finds them, never a path relative to the source tree.

Commands accept a packaged spec wherever they take a file: a bare name (``G``, ``Gc``,
``F``, ``M``) or a path under ``specs/`` that does not exist in the working folder
(``specs/G.yaml`` from any folder) is the packaged one.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from .errors import UsageError

__all__ = ["specs_dir", "packaged_spec", "packaged_names", "resolve_input"]

_PACKAGE = "des_auv.specs"


def specs_dir() -> Path:
    """The folder of the packaged specs (a real folder: wheels install unzipped)."""
    return Path(str(resources.files(_PACKAGE)))


def packaged_names() -> list[str]:
    """Names of the packaged automata and supervisor specs (``G``, ``Gc``, ``F``, ``M``)."""
    return sorted(p.stem for p in specs_dir().glob("*.yaml"))


def packaged_spec(name: str) -> Path:
    """The packaged file ``name`` (``G``, ``M.yaml``, ``fuzzy/H1.yaml``, ``schema``)."""
    base = specs_dir()
    p = base / name
    if not p.exists() and not p.suffix:
        p = base / f"{name}.yaml"
    if not p.exists():
        raise UsageError(f"no packaged spec {name!r} (packaged: "
                         f"{', '.join(packaged_names())})")
    return p


def resolve_input(path: str) -> str:
    """``path`` as given when it exists (or is standard input); else the packaged spec it
    names — a bare name ``G``, or ``specs/G.yaml`` — else ``path`` unchanged (so the
    caller reports the missing file)."""
    if path == "-" or path.startswith("-#"):
        return path
    base, hash_, component = path.partition("#")
    if Path(base).exists():
        return path
    p = Path(base)
    candidates = []
    if len(p.parts) == 1 and not p.suffix:
        candidates.append(p.name)
    elif len(p.parts) >= 2 and p.parts[0] == "specs":
        candidates.append(str(Path(*p.parts[1:])))
    for c in candidates:
        try:
            return str(packaged_spec(c)) + hash_ + component
        except UsageError:
            continue
    return path
