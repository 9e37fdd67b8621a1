"""State names kept as the tokens of the file they were read from, decoded on demand.

A large ``.gen`` file names a million states; a list of a million ``str`` costs more to
build (and to subset, in trim) than most analyses need — they never look at a name.
:class:`TokenNames` keeps the section's bytes and each token's offsets; a name is made
when asked, all of them (``bytes.split``, in C) when iterated.
"""

from __future__ import annotations

from typing import overload

import numpy as np
import numpy.typing as npt

from ..automaton import LazyNames

_ONE_BY_ONE = 1024  # names made singly before all are made at once


class TokenNames(LazyNames):
    """The names ``section[starts[j]:ends[j]]`` for j in ``rows`` (all, in order, when
    None); the section holds nothing but these tokens and white space, ASCII."""

    def __init__(self, section: bytes, starts: npt.NDArray[np.int64],
                 ends: npt.NDArray[np.int64], rows: npt.NDArray[np.int64] | None = None,
                 full: list[str] | None = None) -> None:
        self.section, self.starts, self.ends, self.rows = section, starts, ends, rows
        self._full = full  # every token's name, once made (shared by subsets)
        self._names: list[str] | None = full if rows is None else None
        self._asked = 0  # names made one by one so far

    def _all(self) -> list[str]:
        if self._full is None:
            self._full = self.section.decode("ascii").split()
        return self._full

    def materialise(self) -> list[str]:
        if self._names is None:
            full = self._all()
            self._names = full if self.rows is None else [full[j] for j in self.rows.tolist()]
        return self._names

    def subset(self, kept: npt.NDArray[np.integer]) -> TokenNames:
        rows = np.asarray(kept, dtype=np.int64) if self.rows is None else self.rows[kept]
        return TokenNames(self.section, self.starts, self.ends, rows, self._full)

    def __len__(self) -> int:
        return int(self.starts.size if self.rows is None else self.rows.size)

    @overload
    def __getitem__(self, i: int) -> str: ...
    @overload
    def __getitem__(self, i: slice) -> list[str]: ...

    def __getitem__(self, i: int | slice) -> str | list[str]:
        if self._names is not None:
            return self._names[i]
        if isinstance(i, slice):
            span = range(*i.indices(len(self)))
            if len(span) > _ONE_BY_ONE:
                return self.materialise()[i]
            return [self[j] for j in span]
        self._asked += 1
        if self._asked > _ONE_BY_ONE:
            return self.materialise()[i]  # many names wanted: all of them, at C speed
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(i)
        j = i if self.rows is None else int(self.rows[i])
        return self.section[int(self.starts[j]):int(self.ends[j])].decode("ascii")

    def __repr__(self) -> str:
        return f"TokenNames({len(self)} states)"


class IndexNames(LazyNames):
    """The names of anonymous states 1 … n (``<Consecutive> 1 n </Consecutive>``): state
    k is named ``str(k)``, made when asked (``rows``: a subset's positions, ascending)."""

    def __init__(self, n: int, rows: npt.NDArray[np.int64] | None = None) -> None:
        self.n, self.rows = n, rows
        self._names: list[str] | None = None

    def materialise(self) -> list[str]:
        if self._names is None:
            idx = range(1, self.n + 1) if self.rows is None else (self.rows + 1).tolist()
            self._names = list(map(str, idx))
        return self._names

    def subset(self, kept: npt.NDArray[np.integer]) -> IndexNames:
        rows = np.asarray(kept, dtype=np.int64) if self.rows is None else self.rows[kept]
        return IndexNames(self.n, rows)

    def __len__(self) -> int:
        return self.n if self.rows is None else int(self.rows.size)

    @overload
    def __getitem__(self, i: int) -> str: ...
    @overload
    def __getitem__(self, i: slice) -> list[str]: ...

    def __getitem__(self, i: int | slice) -> str | list[str]:
        if self._names is not None:
            return self._names[i]
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(i)
        return str((i if self.rows is None else int(self.rows[i])) + 1)

    def __repr__(self) -> str:
        return f"IndexNames({len(self)} states)"
