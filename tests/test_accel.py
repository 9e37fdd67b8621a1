"""The accelerator layer (des_auv._accel): one voice for numba, numpy paths that stand
without it, numba's cache healed when a file of it is damaged, and no private API of any
dependency."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import des_auv
from des_auv import _accel
from des_auv._accel import backend

from .conftest import ROOT

needs_numba = pytest.mark.skipif(not _accel.available(),
                                 reason="numba is not installed (or hidden): nothing compiles")


@given(st.lists(st.integers(-5, 40), max_size=60))
def test_unique_ints_is_numpys_unique(values: list[int]) -> None:
    a = np.array(values, dtype=np.int64)
    got = _accel.unique_ints(a)
    assert np.array_equal(got, np.unique(a)) and got.dtype == a.dtype


def test_unique_ints_hands_back_an_increasing_array_as_it_is() -> None:
    a = np.arange(10, dtype=np.int64)
    assert _accel.unique_ints(a) is a  # no copy, no sort: files list their states in order


@given(st.lists(st.tuples(st.integers(0, 4), st.integers(0, 2), st.integers(0, 4)),
                max_size=30))
@settings(max_examples=300)
def test_triples_order_both_ways(rows: list[tuple[int, int, int]]) -> None:
    """The numpy form against its definition (and the compiled one, where it runs)."""
    src, ev, dst = (np.array([r[i] for r in rows], dtype=dt)
                    for i, dt in ((0, np.int32), (1, np.int8), (2, np.int32)))
    increasing = all(rows[i] < rows[i + 1] for i in range(len(rows) - 1))
    pair = next((i + 1 for i in range(len(rows) - 1) if rows[i][:2] == rows[i + 1][:2]), -1)
    want = (increasing, pair if increasing else -1)
    with pytest.MonkeyPatch.context() as m:
        m.setenv("DES_AUV_NATIVE", "0")
        assert _accel.triples_order(src, ev, dst) == want
    if _accel.available():
        with pytest.MonkeyPatch.context() as m:
            m.setattr(backend, "NATIVE_MIN", 0)
            m.delenv("DES_AUV_NATIVE", raising=False)
            assert _accel.triples_order(src, ev, dst) == want


def _python(code: str, env: dict[str, str] | None = None, timeout: float = 300
            ) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, env={**os.environ, **(env or {})}, timeout=timeout)


def test_importing_des_auv_does_not_import_numba() -> None:
    """numba costs a fresh process 0.3–0.5 s: only a large input (or the simulator)
    imports it."""
    got = _python("import sys, des_auv; des_auv.load('G'); des_auv.check(des_auv.load('G'))\n"
                  "print('numba' in sys.modules)")
    assert got.returncode == 0, got.stderr
    assert got.stdout.strip() == "False"


HIDE = {"PYTHONPATH": str(ROOT / "tests" / "support" / "hide_numba")}


def test_without_numba_every_path_runs_on_numpy() -> None:
    """numba hidden (as on an install without the `fast` extra): an automaton of 200,000
    transitions is built, trimmed, checked, written and read back — the fast .gen path
    declines and the token reader reads it."""
    code = """
import json, sys, tempfile, numpy as np, des_auv
from des_auv import Automaton, Event, _accel
n, m = 50_000, 200_000
rng = np.random.default_rng(1)
src = np.sort(rng.integers(0, n, m)); ev = rng.integers(0, 4, m); dst = rng.integers(0, n, m)
key = np.unique((src * 4 + ev) * n + dst)
src, ev, dst = key // (4 * n), (key // n) % 4, key % n
a = Automaton.from_arrays([f"q{i}" for i in range(n)], [Event(f"e{j}") for j in range(4)],
                          src, ev, dst, 0, np.arange(0, n, 7), deterministic=False)
t = des_auv.trim(a)
path = tempfile.mktemp(suffix=".gen"); des_auv.save(a, path); b = des_auv.load(path)
print(json.dumps({"available": _accel.available(), "numba": "numba" in sys.modules,
                  "trim": t.n_states, "same": b.transitions == a.transitions,
                  "check": des_auv.check(t).failures}))
"""
    got = _python(code, HIDE)
    assert got.returncode == 0, got.stderr
    hidden = json.loads(got.stdout.strip().splitlines()[-1])
    assert hidden["available"] is False and hidden["numba"] is False and hidden["same"]
    seen = _python(code)  # the same with numba where it is installed: the same answers
    assert seen.returncode == 0, seen.stderr
    compiled = json.loads(seen.stdout.strip().splitlines()[-1])
    assert (hidden["trim"], hidden["check"]) == (compiled["trim"], compiled["check"])
    assert hidden["trim"] > 0


KERNEL_CALL = """
import json, numpy as np
from des_auv._accel import _graph_kernels as k, backend
indptr = np.array([0, 1, 2, 2], dtype=np.int64); indices = np.array([1, 2], dtype=np.int32)
seen = k.csr_reach(indptr, indices, np.array([0], dtype=np.int64), 3)
print(json.dumps({"seen": seen.tolist(), "healed": len(backend.healed),
                  "files": len(backend.cache_files())}))
"""


def _run_kernel(cache: Path) -> dict[str, object]:
    got = _python(KERNEL_CALL, {"NUMBA_CACHE_DIR": str(cache)})
    assert got.returncode == 0, got.stderr
    out: dict[str, object] = json.loads(got.stdout.strip().splitlines()[-1])
    assert out["seen"] == [True, True, True]
    return out


@needs_numba
@pytest.mark.parametrize("damage", ["truncated", "overwritten", "foreign", "index cut"])
def test_a_damaged_cache_file_is_healed_and_recompiled(tmp_path: Path, damage: str) -> None:
    """numba itself dies on such a file (an UnpicklingError from its first call): the
    layer removes des-auv's cache files, compiles afresh, and the answer is right."""
    first = _run_kernel(tmp_path)
    assert first["healed"] == 0 and first["files"]
    files = sorted(tmp_path.rglob("_graph_kernels.*.nb[ic]"))
    data = [f for f in files if f.suffix == ".nbc"]
    index = [f for f in files if f.suffix == ".nbi"]
    assert data and index
    for f in data if damage != "index cut" else index:
        raw = f.read_bytes()
        if damage in ("truncated", "index cut"):
            f.write_bytes(raw[: len(raw) // 3])
        elif damage == "overwritten":
            f.write_bytes(bytes(np.random.default_rng(0).integers(0, 256, len(raw),
                                                                  dtype=np.uint8)))
        else:  # another file's contents under this name
            f.write_bytes(b"\x80\x04\x95" + b"des-auv: not numba's" * 40)
    again = _run_kernel(tmp_path)
    assert again["healed"], "the damaged files were not removed"
    third = _run_kernel(tmp_path)  # healed for good: no removal the next time
    assert third["healed"] == 0


@needs_numba
def test_concurrent_writers_to_one_cold_cache(tmp_path: Path) -> None:
    """Four processes compile the same kernels into one empty cache at once (numba writes
    each file whole, by a rename): every one answers right, and so does a fifth that
    loads what they left."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    procs = [subprocess.Popen([sys.executable, "-c", KERNEL_CALL], cwd=ROOT, env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(4)]
    for p in procs:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
        assert json.loads(out.strip().splitlines()[-1])["seen"] == [True, True, True]
    assert _run_kernel(tmp_path)["healed"] == 0


@needs_numba
def test_an_error_of_the_call_itself_is_not_blamed_on_the_cache(tmp_path: Path) -> None:
    """A first call that raises with no cache file to blame raises as it is."""
    @backend.entry
    @backend.compiled()
    def needs_an_array(a: np.ndarray) -> int:
        return int(a[0])

    with pytest.raises(Exception):  # noqa: B017 — numba's typing error for a string
        needs_an_array("not an array")


def test_no_private_api_of_any_dependency() -> None:
    """The issue's check: no numba internals in des_auv or sim."""
    pattern = re.compile(r"_get_compiled_object|\._library|c_helpers")
    hits = [f"{p.relative_to(ROOT)}:{i}" for pkg in ("des_auv", "sim")
            for p in (ROOT / pkg).rglob("*.py")
            for i, line in enumerate(p.read_text().splitlines(), 1) if pattern.search(line)]
    assert not hits


def test_only_the_accelerator_layer_imports_numba() -> None:
    """Automaton, algorithms/, io/ and sim never name numba; they ask des_auv._accel."""
    hits = [str(p.relative_to(ROOT)) for pkg in ("des_auv", "sim")
            for p in (ROOT / pkg).rglob("*.py")
            if "_accel" not in p.parts and re.search(r"^\s*(import|from) numba", p.read_text(),
                                                      re.M)]
    assert not hits


def test_status_says_what_runs() -> None:
    s = _accel.status()
    assert s["compiled"] == _accel.available()
    assert (s["numba"] is not None) == _accel.available()
    assert des_auv.load_packaged("G").n_states  # (the layer imports with the package)
