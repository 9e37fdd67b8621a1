"""The accelerator layer: one interface per kernel, each deciding itself whether its
compiled form applies (numba installed, the input large enough) and otherwise running
numpy/scipy.  Nothing outside this package imports numba or asks which backend runs.

- :mod:`.backend` — whether numba is there (:func:`available`), when an input goes to
  the compiled kernels (:func:`wanted`), :func:`compiled`/:func:`entry` for declaring
  kernels (the simulator's, :mod:`sim._compiled`, too), numba's cache healed when a
  file of it is damaged, :func:`prepare` and :func:`background`;
- :mod:`.graph` — reach, transpose, sub-automaton, row pointer, triple order, SCCs,
  cycles, the witness tree, and :func:`unique_ints`;
- :mod:`.gen_scan` — the ``.gen`` reader's fast path over a section's bytes (tokens,
  integers, a hash table of names), which declines without numba
  (:func:`gen_scan.applies`).
"""

from __future__ import annotations

from .backend import (
    NATIVE_MIN,
    PREPARE_BYTES_PER_ELEMENT,
    available,
    background,
    compiled,
    entry,
    heal,
    status,
    wanted,
)
from .graph import (
    bfs_tree,
    bounded_cycles,
    csr_transpose,
    hop_rows,
    level_search,
    nontrivial_components,
    prepare,
    reach,
    restrict_csr,
    row_pointer,
    shortest_cycle,
    triples_order,
    unique_ints,
    warm,
)

__all__ = [
    "NATIVE_MIN", "PREPARE_BYTES_PER_ELEMENT", "available", "background", "compiled",
    "entry", "heal", "prepare", "status", "wanted", "warm",
    "bfs_tree", "bounded_cycles", "csr_transpose", "hop_rows", "level_search",
    "nontrivial_components", "reach", "restrict_csr", "row_pointer", "shortest_cycle",
    "triples_order", "unique_ints",
]
