"""Kernels kept as machine code (des_auv._objcode): the same answers as numba's njit of
the same functions, a fresh process that never imports numba, and every way the object
code can be missing, stale or unusable falling back to a correct (slower) path."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from des_auv import _objcode, _reach_kernels
from des_auv.io import gen_fast

ROOT = Path(__file__).resolve().parents[1]


def _njit(kernel: _objcode.Kernel, *args: Any) -> int:
    return int(kernel.njit()(*args))


def _graph(draw: Any, n: int, m: int, idx: Any) -> tuple[np.ndarray, np.ndarray]:
    rows = np.sort(np.asarray(draw(st.lists(st.integers(0, n - 1), min_size=m, max_size=m)),
                              dtype=np.int64))
    cols = np.asarray(draw(st.lists(st.integers(0, n - 1), min_size=m, max_size=m)), dtype=idx)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=n), out=indptr[1:])
    return indptr, cols


@st.composite
def graphs(draw: Any) -> tuple[np.ndarray, np.ndarray, int]:
    n = draw(st.integers(1, 40))
    m = draw(st.integers(0, 120))
    indptr, cols = _graph(draw, n, m, np.int32)
    return indptr, cols, n


@settings(max_examples=150, deadline=None)
@given(graphs(), st.data())
def test_reach_kernels_equal_numbas_own(g: tuple[np.ndarray, np.ndarray, int], data: Any
                                        ) -> None:
    """Each kernel of the load and trim path, from its machine code and from numba's
    njit, on the same inputs: the same outputs, array for array."""
    indptr, cols, n = g
    misses = {name: kern.misses for name, kern in _reach_kernels._K.kernels.items()}
    roots = np.asarray(data.draw(st.lists(st.integers(0, n - 1), max_size=3)), dtype=np.int64)
    k = _reach_kernels
    for dt in (np.int32, np.int64):  # scipy's graphs: indptr and indices of one dtype
        ip = indptr.astype(dt)
        ix = cols.astype(dt)
        a = (np.zeros(n, bool), np.empty(n, np.int32))
        b = (np.zeros(n, bool), np.empty(n, np.int32))
        assert k._csr_reach(ip, ix, roots, *a) == _njit(k._csr_reach, ip, ix, roots, *b)
        assert np.array_equal(a[0], b[0])
    outs = [(np.zeros(n + 1, np.int64), np.empty(cols.size, np.int32), np.empty(n, np.int64))
            for _ in range(2)]
    k._csr_transpose(indptr, cols, *outs[0])
    _njit(k._csr_transpose, indptr, cols, *outs[1])
    assert all(np.array_equal(x, y) for x, y in zip(outs[0][:2], outs[1][:2], strict=True))
    keep = np.asarray(data.draw(st.lists(st.booleans(), min_size=n, max_size=n)))
    ev = np.asarray(data.draw(st.lists(st.integers(0, 100), min_size=cols.size,
                                       max_size=cols.size)), dtype=np.int8)
    mine, theirs = np.empty(n, np.int32), np.empty(n, np.int32)
    m = k._restrict_count(indptr, cols, keep, mine)
    assert m == _njit(k._restrict_count, indptr, cols, keep, theirs)
    kk = int(keep.sum())
    fills = [(np.zeros(kk + 1, np.int64), np.empty(m, np.int8), np.empty(m, np.int32))
             for _ in range(2)]
    k._restrict_fill(indptr, ev, cols, keep, mine, *fills[0])
    _njit(k._restrict_fill, indptr, ev, cols, keep, mine, *fills[1])
    assert all(np.array_equal(x, y) for x, y in zip(*fills, strict=True))
    src = np.repeat(np.arange(n, dtype=np.int32), np.diff(indptr))
    assert k._triples_order(src, ev, cols) == _njit(k._triples_order, src, ev, cols)
    assert k.source() in ("cache", "compiled")
    assert {name: kern.misses for name, kern in k._K.kernels.items()} == misses  # all native


@st.composite
def key_lists(draw: Any) -> list[bytes]:
    # short and long names (the slot keeps eight bytes; longer ones compare the rest),
    # prefixes of one another, and repeats
    alphabet = st.sampled_from(list(b"ab_0Z"))
    words = draw(st.lists(st.lists(alphabet, min_size=1, max_size=14).map(bytes),
                          min_size=0, max_size=60))
    return list(words)


def _tokens(words: list[bytes]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    buf = np.frombuffer(b" ".join(words) + b" ", dtype=np.uint8)
    starts, ends = gen_fast.tokens(buf)
    return buf, starts, ends


@settings(max_examples=200, deadline=None)
@given(key_lists(), key_lists())
def test_hash_table_is_a_dictionary(keys: list[bytes], queries: list[bytes]) -> None:
    """build_table finds the first repeated key as a dict would; find_all the rows."""
    buf, starts, ends = _tokens(keys)
    slots, dup = gen_fast.build_table(buf, starts, ends)
    seen: dict[bytes, int] = {}
    first_dup = -1
    for i, w in enumerate(keys):
        if w in seen:
            first_dup = i
            break
        seen[w] = i
    assert dup == first_dup
    if dup >= 0:
        return
    qbuf, qs, qe = _tokens(queries)
    rows, ok = gen_fast.find_all(slots, buf, starts, qbuf, qs, qe)
    assert ok == all(q in seen for q in queries)
    if ok:
        assert rows.tolist() == [seen[q] for q in queries]


def test_a_large_table_over_many_blocks() -> None:
    """More keys than a block (the first slots are read a block at a time), with a
    duplicate far in: found at its index."""
    words = [f"state_{i:07d}".encode() for i in range(3 * gen_fast._BLOCK + 17)]
    buf, starts, ends = _tokens(words)
    _, dup = gen_fast.build_table(buf, starts, ends)
    assert dup == -1
    buf, starts, ends = _tokens([*words, words[5000]])
    _, dup = gen_fast.build_table(buf, starts, ends)
    assert dup == len(words)


def test_an_unmatched_signature_goes_to_njit() -> None:
    """Arguments no declared signature covers (uint16 columns, a strided view) are not
    refused: numba's njit answers, the same."""
    indptr = np.array([0, 2, 3, 3], np.int64)
    cols = np.array([1, 2, 2], np.uint16)
    k = _reach_kernels._K.kernels["_csr_reach"]
    before = k.misses
    seen = _reach_kernels.csr_reach(indptr, cols, np.array([0], np.int64), 3)
    assert seen.tolist() == [True, True, True]
    assert k.misses == before + 1
    strided = np.array([1, 9, 2, 9, 2, 9], np.int64)[::2]
    seen = _reach_kernels.csr_reach(indptr, strided, np.array([0], np.int64), 3)
    assert seen.tolist() == [True, True, True]


_CHILD = """
import json, sys
import numpy as np
from des_auv import _reach_kernels as k
seen = k.csr_reach(np.array([0, 1, 2, 2], np.int64), np.array([1, 2], np.int32),
                   np.array([0], np.int64), 3)
print(json.dumps({"seen": seen.tolist(), "source": k.source(),
                  "numba": "numba" in sys.modules,
                  "misses": sum(x.misses for x in k._K.kernels.values())}))
"""


def _child(env: dict[str, str]) -> dict[str, Any]:
    import os
    out = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True,
                         env={**os.environ, **env}, cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stderr
    result: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def test_a_fresh_process_runs_the_kernels_without_numba() -> None:
    """Once compiled, a process loads the object code and never imports numba."""
    _child({})  # compiles and writes the cache if this checkout has none yet
    got = _child({})
    assert got == {"seen": [True, True, True], "source": "cache", "numba": False,
                   "misses": 0}


def test_objcode_off_uses_njit() -> None:
    got = _child({"DES_AUV_OBJCODE": "0"})
    assert got["seen"] == [True, True, True]
    assert got["source"] == "njit" and got["numba"]


def _fresh_module(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> _objcode.KernelModule:
    """_reach_kernels' csr_reach (its first signature only: quick to compile) in a new
    KernelModule whose cache is ``tmp_path``."""
    module = _objcode.KernelModule(_reach_kernels.__name__)
    kern = _reach_kernels._K.kernels["_csr_reach"]
    module.kernels[kern.name] = _objcode.Kernel(module, kern.func, kern._texts[:1])
    monkeypatch.setattr(_objcode, "cache_dirs", lambda _file: [tmp_path])
    return module


def _reach(module: _objcode.KernelModule) -> list[bool]:
    seen = np.zeros(3, bool)
    module.kernels["_csr_reach"](np.array([0, 1, 2, 2], np.int32), np.array([1, 2], np.int32),
                                 np.array([0], np.int32), seen, np.empty(3, np.int32))
    return [bool(x) for x in seen]


def test_compiled_then_cached_then_corrupt(monkeypatch: pytest.MonkeyPatch,
                                           tmp_path: Path) -> None:
    """No cache: compiled and written; the next module reads it; a damaged file is
    compiled afresh, not trusted."""
    first = _fresh_module(monkeypatch, tmp_path)
    assert _reach(first) == [True, True, True] and first.source == "compiled"
    files = list(tmp_path.glob("*.objcode"))
    assert len(files) == 1
    second = _fresh_module(monkeypatch, tmp_path)
    assert _reach(second) == [True, True, True] and second.source == "cache"
    files[0].write_bytes(b"\x10\x00\x00\x00\x00\x00\x00\x00not json at all")
    third = _fresh_module(monkeypatch, tmp_path)
    assert _reach(third) == [True, True, True] and third.source == "compiled"


def test_nowhere_to_write_still_runs(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    module = _fresh_module(monkeypatch, tmp_path)
    monkeypatch.setattr(_objcode, "cache_dirs", lambda _file: [])
    assert _reach(module) == [True, True, True] and module.source == "compiled"


def test_an_unresolvable_symbol_sends_the_kernel_to_njit(monkeypatch: pytest.MonkeyPatch,
                                                          tmp_path: Path) -> None:
    """Linking code with a symbol nobody provides would abort the process: such a
    kernel is never linked, and numba's njit runs it."""
    module = _fresh_module(monkeypatch, tmp_path)
    monkeypatch.setattr(_objcode, "_resolve", lambda _llvm, _symbol: False)
    assert _reach(module) == [True, True, True]
    assert module.kernels["_csr_reach"].misses == 1


def test_scalars_must_be_int64() -> None:
    with pytest.raises(ValueError, match="int64"):
        _objcode._parse("f8")


def test_prune_keeps_only_the_current_key(tmp_path: Path) -> None:
    """An edited source leaves its old object code behind: the package's own cache drops
    it when the new one is written; other modules' files stay."""
    for name in ("m-aaa.objcode", "m-bbb.objcode", "other-aaa.objcode"):
        (tmp_path / name).write_bytes(b"x")
    _objcode._prune(tmp_path, "m-bbb.objcode")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m-bbb.objcode", "other-aaa.objcode"]


def test_check_of_a_large_bad_file_exits_cleanly_while_numba_warms(tmp_path: Path) -> None:
    """`check` of a large file imports numba in a thread beside the read; a read that
    fails at once still ends with the culprit and exit 2, nothing half imported."""
    n = 300_000
    body = "\n".join(f"s{i} a s{i + 1}" for i in range(n - 1))
    path = tmp_path / "big.gen"
    path.write_text('<Generator>\n"big"\n<Alphabet> a </Alphabet>\n<States>\n'
                    + " ".join(f"s{i}" for i in range(n)) + "\n</States>\n<TransRel>\n"
                    f"s0 zz s1\n{body}\n</TransRel>\n<InitStates> s0 </InitStates>\n"
                    "<MarkedStates> s1 </MarkedStates>\n</Generator>\n")
    from des_auv import _native
    assert _native.wanted(path.stat().st_size // _native.PREPARE_BYTES_PER_ELEMENT)
    out = subprocess.run([sys.executable, "-m", "des_auv", "check", str(path)],
                         capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert out.returncode == 2
    assert out.stderr.strip() == f"error: {path}:8: transition uses unknown event 'zz'"
