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

__all__ = ["specs_dir", "packaged_spec", "packaged_names", "resolve_input",
           "resolve_with_warning", "packaged_checker"]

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


def resolve_with_warning(path: str, caller: str) -> str:
    """:func:`resolve_input`, warning (:class:`PackagedFallbackWarning`) when it falls back
    to the packaged spec — the library's loaders do not swap a missing file for another
    one silently."""
    import warnings

    from .errors import PackagedFallbackWarning

    got = resolve_input(path)
    if got != path:
        name = Path(path.partition("#")[0]).stem
        say = (f"load_supervisor(packaged_spec({name!r}))" if caller == "load_supervisor"
               else f"load_packaged({name!r})")
        warnings.warn(f"{caller}({path!r}): no such file here, so the packaged spec "
                      f"{got} was read; this fallback goes in the next release: say {say} "
                      f"or give a path", PackagedFallbackWarning, stacklevel=3)
    return got


def packaged_checker() -> Path:
    """The independent checker des-auv ships (``proofs/checker.py`` of the checkout, the
    data package ``des_auv.proofs`` of a wheel): standard library and PyYAML only."""
    from importlib.resources import files

    return Path(str(files("des_auv.proofs") / "checker.py"))
