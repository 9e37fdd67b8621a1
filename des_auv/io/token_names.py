"""State names kept as the tokens of the file they were read from, decoded on demand.

A large ``.gen`` file names a million states; a list of a million ``str`` costs more to
build (and to subset, in trim) than most analyses need — they never look at a name.
:class:`TokenNames` keeps the section's bytes and each token's offsets; a name is made
when asked, all of them (``bytes.split``, in C) when iterated.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..automaton import LazyNames


class TokenNames(LazyNames):
    """The names ``section[starts[j]:ends[j]]`` for j in ``rows`` (all, in order, when
    None); the section holds nothing but these tokens and white space, ASCII."""

    _one_by_one = 1024  # then all at once: bytes.split is far cheaper per name

    def __init__(self, section: bytes, starts: npt.NDArray[np.int64],
                 ends: npt.NDArray[np.int64], rows: npt.NDArray[np.int64] | None = None,
                 full: list[str] | None = None) -> None:
        self.section, self.starts, self.ends, self.rows = section, starts, ends, rows
        self._full = full  # every token's name, once made (shared by subsets)
        self._names = full if rows is None else None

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

    def _name(self, i: int) -> str:
        j = i if self.rows is None else int(self.rows[i])
        return self.section[int(self.starts[j]):int(self.ends[j])].decode("ascii")


class IndexNames(LazyNames):
    """The names of anonymous states 1 … n (``<Consecutive> 1 n </Consecutive>``): state
    k is named ``str(k)``, made when asked (``rows``: a subset's positions, ascending)."""

    _one_by_one = 1024  # then all at once: map(str, …) is cheaper per name

    def __init__(self, n: int, rows: npt.NDArray[np.int64] | None = None) -> None:
        self.n, self.rows = n, rows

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

    def _name(self, i: int) -> str:
        return str((i if self.rows is None else int(self.rows[i])) + 1)
