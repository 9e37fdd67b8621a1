"""The BDD manager behind the symbolic engine: ``dd``'s CUDD binding when its wheel
provides it (Somenzi's CUDD 3), else ``dd``'s pure-Python ``autoref`` backend — the same
API, 8–25× slower on the families (docs/symbolic.md gives the figures).

Two things ``dd`` does not give exactly are here: the number of satisfying assignments
over a chosen variable set as a Python integer (CUDD's count is a double, which is inexact
past 2^53 and overflows past 10^308 — a product of 2,000 components has more states), and a
quantified conjunction that works on either backend.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable
from typing import Any

from ..errors import DesError

__all__ = ["Manager", "backend_names", "new_manager"]


def backend_names() -> list[str]:
    """The backends this installation can use, the fastest first."""
    out = []
    for name in ("cudd", "autoref"):
        try:
            importlib.import_module(f"dd.{name}")
        except ImportError:
            continue
        out.append(name)
    return out


class Manager:
    """One BDD manager with the variables declared in level order (no dynamic
    reordering: the order is chosen, documented and reproducible)."""

    def __init__(self, backend: str, names: Iterable[str]) -> None:
        self.backend = backend
        mod = importlib.import_module(f"dd.{backend}")
        self._mod = mod
        self.bdd: Any = mod.BDD()
        self.bdd.configure(reordering=False)
        names = list(names)
        self.bdd.declare(*names)
        self.names = names
        self.true = self.bdd.true
        self.false = self.bdd.false
        self._and_exists = getattr(mod, "and_exists", None)

    def var(self, name: str) -> Any:
        return self.bdd.var(name)

    def cube(self, assignment: dict[str, bool]) -> Any:
        return self.bdd.cube(assignment)

    def and_exists(self, u: Any, v: Any, qvars: set[str]) -> Any:
        """∃ qvars . u ∧ v, in one pass where the backend has it (CUDD's AndAbstract)."""
        if not qvars:
            return u & v
        if self._and_exists is not None:
            return self._and_exists(u, v, qvars)
        return self.bdd.exist(qvars, u & v)

    def rename(self, u: Any, mapping: dict[str, str]) -> Any:
        """u with each variable k replaced by mapping[k] (measured: CUDD's vector
        compose, which ``let`` uses, is some 10× faster here than SwapVariables)."""
        return self.bdd.let(mapping, u) if mapping else u

    def pick(self, u: Any) -> dict[str, bool]:
        """One satisfying assignment of u: a walk from the root to the true leaf, the
        low branch first (variables off the path may take any value; they are left out,
        read as False).  O(levels), where ``dd``'s pick enumerates over care variables."""
        true, false = self.bdd.true, self.bdd.false
        if u == false:
            raise DesError("internal: picked from an empty set")
        out: dict[str, bool] = {}
        f = u
        while f != true:
            low, high = (~f.low, ~f.high) if f.negated else (f.low, f.high)
            if low != false:
                out[f.var] = False
                f = low
            else:
                out[f.var] = True
                f = high
        return out

    def nodes(self, u: Any) -> int:
        return len(u)

    def count(self, u: Any, counted: set[str]) -> int:
        """Exactly how many assignments of the variables ``counted`` satisfy ``u``, which
        must depend on no other variable."""
        bdd = self.bdd
        nlev = len(self.names)
        # below[L]: how many counted variables sit at levels >= L
        below = [0] * (nlev + 1)
        for lev in range(nlev - 1, -1, -1):
            below[lev] = below[lev + 1] + (bdd.var_at_level(lev) in counted)
        # Bottom-up over the nodes (no recursion, no closure: thousands of levels must
        # not reach Python's stack limit, and a closure over BDD nodes would be a
        # reference cycle that could outlive the manager).
        true, false = bdd.true, bdd.false

        def level_of(f: Any) -> int:
            return nlev if f in (true, false) else int(f.level)

        nodes: list[Any] = []
        seen: set[int] = set()
        stack = [u]
        while stack:
            f = stack.pop()
            if f in (true, false) or int(f) in seen:
                continue
            seen.add(int(f))
            nodes.append(f)
            stack += [~c if f.negated else c for c in (f.low, f.high)]
        nodes.sort(key=lambda f: -int(f.level))
        models: dict[int, int] = {}  # over the counted variables at levels >= the node's

        def of(f: Any) -> int:
            return 1 if f == true else 0 if f == false else models[int(f)]

        for f in nodes:
            lev = int(f.level)
            total = 0
            for c in (f.low, f.high):
                c = ~c if f.negated else c
                total += of(c) << (below[lev + 1] - below[level_of(c)])
            models[int(f)] = total
        result = of(u) << (below[0] - below[level_of(u)])
        nodes.clear()
        return result


def new_manager(names: Iterable[str], backend: str | None = None) -> Manager:
    """A manager on ``backend`` (``cudd``, ``autoref``) or the fastest available."""
    have = backend_names()
    if not have:
        raise DesError("the symbolic engine needs the 'dd' package: pip install dd "
                       "(or pip install 'des-auv[symbolic]')")
    if backend is None:
        backend = have[0]
    elif backend not in have:
        raise DesError(f"BDD backend {backend!r} is not available here (have: "
                       f"{', '.join(have)})")
    return Manager(backend, names)
