"""Kernels kept as machine code: compiled once by numba, loaded later without numba.

numba's own cache still costs a fresh process about 0.3 s before the first kernel runs
(its import, ~0.12 s, and the first call's set-up of its typing and lowering registries,
~0.15 s) — a third of loading a million-state ``.gen`` file.  The kernels of the load
path (:mod:`des_auv.io.gen_fast`, :mod:`des_auv._reach_kernels`) are therefore declared
here with fixed C signatures: the first process compiles each as a C function
(``numba.cfunc``, arrays passed as a pointer and their extents, as :func:`numba.carray`
takes them) and keeps the object code numba's LLVM produced; every later process loads
that object code with llvmlite's MCJIT (the JIT numba itself uses: no linker, no C
compiler) and calls it through :mod:`ctypes`, which lets go of the GIL during the call —
numba is never imported.

The object code is keyed by the source of the kernels' module and of this file, the
numba/llvmlite/Python versions and the host CPU (numba compiles for it); a key that
does not match is compiled afresh.  Symbols the code needs from outside — the C API,
numba's helper library on error paths no kernel takes — are resolved before the code
is linked; one that cannot be resolved sends the kernel to numba's ``njit`` instead (an
unresolved symbol would abort the process).  So does a call whose arguments do not
match a declared signature (another dtype, a non-contiguous array): correct, only
slower.  ``DES_AUV_OBJCODE=0`` skips the object code (numba's ``njit`` for every call).

A kernel takes 1-D or 2-D C-contiguous arrays and int64 scalars and returns an int64;
outputs are arrays the caller allocates.  Helpers are inlined (``inline="always"``).
"""

from __future__ import annotations

import builtins
import contextlib
import ctypes
import glob
import hashlib
import importlib.machinery
import importlib.metadata
import importlib.util
import json
import os
import struct
import sys
import tempfile
import threading
import types
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["KernelModule", "Kernel"]

_HEADER = struct.Struct("<Q")
_FORMAT = 1  # of the cache file
_lock = threading.RLock()


def _parse(arg: str) -> tuple[np.dtype[Any] | None, int]:
    """("u1[:]" → (uint8, 1), "u8[:,:]" → (uint64, 2), "i8" → (None, 0): a scalar)."""
    if "[" not in arg:
        if arg != "i8":
            raise ValueError(f"kernel scalars are int64 ('i8'), not {arg!r}")
        return None, 0
    code, dims = arg.split("[", 1)
    return np.dtype(code), dims.count(":")


class Kernel:
    """One kernel: a Python function numba can compile, and its declared signatures."""

    def __init__(self, module: KernelModule, func: Callable[..., Any],
                 signatures: Sequence[Sequence[str]]) -> None:
        self.module = module
        self.func = func
        self.name = func.__name__
        self.__doc__ = func.__doc__
        self.signatures = [tuple(_parse(a) for a in sig) for sig in signatures]
        self._texts = [tuple(sig) for sig in signatures]
        self._c: dict[int, Callable[..., int]] = {}  # signature index → ctypes function
        self._njit: Any = None
        self.misses = 0  # calls no loaded signature took (sent to numba's njit)

    def _match(self, args: tuple[Any, ...]) -> int:
        for k, sig in enumerate(self.signatures):
            if len(sig) != len(args):
                continue
            for (dt, nd), a in zip(sig, args, strict=True):
                if dt is None:
                    if not isinstance(a, (int, np.integer)) or isinstance(a, bool):
                        break
                elif not (isinstance(a, np.ndarray) and a.dtype == dt and a.ndim == nd
                          and a.flags.c_contiguous):
                    break
            else:
                return k
        return -1

    def __call__(self, *args: Any) -> int:
        self.module.load()
        k = self._match(args)
        fn = self._c.get(k) if k >= 0 else None
        if fn is None:
            self.misses += 1
            return int(self.njit()(*args))
        flat: list[Any] = []
        for (dt, _nd), a in zip(self.signatures[k], args, strict=True):
            if dt is None:
                flat.append(int(a))
            else:
                flat.append(a.ctypes.data)
                flat.extend(a.shape)
        return int(fn(*flat))

    def njit(self) -> Any:
        """numba's ``njit`` of the kernel (its helpers inlined): for calls no declared
        signature matches, and where no object code can be had."""
        if self._njit is None:
            self._njit = self.module.numba_functions()[self.name]
        return self._njit


class KernelModule:
    """The kernels of one module, their object code loaded (or made) on first use."""

    def __init__(self, module_name: str) -> None:
        self.module_name = module_name
        self.kernels: dict[str, Kernel] = {}
        self.helpers: dict[str, Callable[..., Any]] = {}
        self._loaded = False
        self._numba: dict[str, Any] | None = None
        self._engines: list[Any] = []  # kept alive: the code lives in them
        self.source: str = "none"  # where the code came from: "cache", "compiled", "njit"

    # -- declaring -------------------------------------------------------------------
    def helper(self, f: Callable[..., Any]) -> Callable[..., Any]:
        """A function the kernels call, inlined into them when they are compiled."""
        self.helpers[f.__name__] = f
        return f

    def kernel(self, *signatures: Sequence[str]) -> Callable[[Callable[..., Any]], Kernel]:
        """A kernel with the given signatures (argument codes, see :func:`_parse`)."""
        def wrap(f: Callable[..., Any]) -> Kernel:
            k = Kernel(self, f, signatures)
            self.kernels[f.__name__] = k
            return k
        return wrap

    # -- numba -------------------------------------------------------------------------
    def numba_functions(self) -> dict[str, Any]:
        """Every kernel and helper compiled by numba (``njit``), in a copy of the module's
        globals where each name is the compiled function (the module itself keeps its
        Python functions and :class:`Kernel` objects)."""
        with _lock:
            if self._numba is None:
                nb: Any = importlib.import_module("numba")  # (untyped for mypy)
                g = dict(sys.modules[self.module_name].__dict__)
                out: dict[str, Any] = {}
                for name, f in {**self.helpers,
                                **{k: v.func for k, v in self.kernels.items()}}.items():
                    copy = types.FunctionType(f.__code__, g, f.__name__, f.__defaults__,
                                              f.__closure__)
                    inline = "always" if name in self.helpers else "never"
                    out[name] = nb.njit(nogil=True, inline=inline, error_model="numpy")(copy)
                    g[name] = out[name]
                self._numba = out
            return self._numba

    # -- object code ---------------------------------------------------------------
    def load(self) -> None:
        if self._loaded:
            return
        with _lock:
            if self._loaded:
                return
            try:
                self._load_object_code()
            except Exception:  # noqa: BLE001 — any failure: numba's njit, still correct
                for k in self.kernels.values():
                    k._c.clear()
                self.source = "njit"
            self._loaded = True

    def _key(self, llvm: Any) -> str:
        h = hashlib.sha256()
        for path in (sys.modules[self.module_name].__file__, __file__):
            h.update(Path(str(path)).read_bytes())
        for part in (str(_FORMAT), importlib.metadata.version("numba"), llvm_version(),
                     sys.version, llvm.get_process_triple(), llvm.get_host_cpu_name(),
                     llvm.get_host_cpu_features().flatten()):
            h.update(part.encode() + b"\0")
        return h.hexdigest()[:24]

    def _load_object_code(self) -> None:
        if os.environ.get("DES_AUV_OBJCODE", "1") == "0":
            self.source = "njit"
            return
        import llvmlite.binding as llvm
        key = self._key(llvm)
        stem = f"{self.module_name.replace('.', '_')}-{key}.objcode"
        module_file = sys.modules[self.module_name].__file__
        dirs = cache_dirs(module_file)
        entries = None
        for d in dirs:
            entries = _read_cache(d / stem)
            if entries is not None:
                self.source = "cache"
                break
        if entries is None:
            entries = self._compile()
            self.source = "compiled"
            for d in dirs:
                if _write_cache(d / stem, entries):
                    if module_file and d == Path(module_file).parent / "__pycache__":
                        _prune(d, stem)  # this checkout's older versions of it
                    break
        llvm.initialize_native_target()
        llvm.initialize_native_asmprinter()
        triple = llvm.Target.from_default_triple()
        for entry, obj in entries:
            if not all(_resolve(llvm, s) for s in entry["externals"]):
                continue  # that kernel stays on numba's njit
            # an engine owns its target machine (and frees it): one each
            target = triple.create_target_machine(jit=True)
            engine = llvm.create_mcjit_compiler(llvm.parse_assembly(""), target)
            engine.add_object_file(llvm.ObjectFileRef.from_data(obj))
            engine.finalize_object()
            address = engine.get_function_address(entry["symbol"])
            if not address:
                continue
            self._engines.append(engine)
            kernel = self.kernels[entry["kernel"]]
            k = kernel._texts.index(tuple(entry["signature"]))
            ctypes_args: list[Any] = []
            for dt, nd in kernel.signatures[k]:
                ctypes_args += [ctypes.c_int64] if dt is None else [ctypes.c_void_p] + \
                    [ctypes.c_int64] * nd
            kernel._c[k] = ctypes.CFUNCTYPE(ctypes.c_int64, *ctypes_args)(address)

    def _compile(self) -> list[tuple[dict[str, Any], bytes]]:
        """Each kernel's signatures compiled by numba as C functions: (entry, object)."""
        import llvmlite.binding as llvm
        nb: Any = importlib.import_module("numba")  # (untyped for mypy)
        carray, cfunc, from_dtype, nt = nb.carray, nb.cfunc, nb.from_dtype, nb.types
        functions = self.numba_functions()
        out: list[tuple[dict[str, Any], bytes]] = []
        for name, kernel in self.kernels.items():
            for sig, text in zip(kernel.signatures, kernel._texts, strict=True):
                params: list[str] = []
                call: list[str] = []
                c_args: list[Any] = []
                for i, (dt, nd) in enumerate(sig):
                    if dt is None:
                        params.append(f"x{i}")
                        call.append(f"x{i}")
                        c_args.append(nt.int64)
                        continue
                    dims = [f"n{i}_{d}" for d in range(nd)]
                    params += [f"p{i}", *dims]
                    call.append(f"carray(p{i}, ({', '.join(dims)},))")
                    c_args += [nt.CPointer(from_dtype(dt))] + [nt.int64] * nd
                src = (f"def c_{name}({', '.join(params)}):\n"
                       f"    return kernel({', '.join(call)})\n")
                scope: dict[str, Any] = {"kernel": functions[name], "carray": carray}
                exec(compile(src, f"<{self.module_name}.{name}>", "exec"), scope)  # noqa: S102
                c = cfunc(nt.int64(*c_args), nogil=True, error_model="numpy")(
                    scope[f"c_{name}"])
                library = c._library
                module = llvm.parse_assembly(library.get_llvm_str())
                externals = sorted(f.name for f in module.functions
                                   if f.is_declaration and not f.name.startswith("llvm."))
                entry = {"kernel": name, "signature": list(text), "symbol": c.native_name,
                         "externals": externals}
                out.append((entry, bytes(library._get_compiled_object())))
        return out


def llvm_version() -> str:
    import llvmlite
    return str(llvmlite.__version__)


def cache_dirs(module_file: str | None) -> list[Path]:
    """Where object code may be kept, in order: ``DES_AUV_CACHE_DIR``, the package's
    ``__pycache__``, the user's cache directory — those that can be written to (or
    already hold a cache)."""
    found: list[Path] = []
    env = os.environ.get("DES_AUV_CACHE_DIR")
    candidates = [Path(env)] if env else []
    if module_file:
        candidates.append(Path(module_file).parent / "__pycache__")
    home = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    candidates.append(Path(home) / "des-auv")
    for d in candidates:
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(d, os.W_OK) or any(d.glob("*.objcode")):
            found.append(d)
    return found


def _read_cache(path: Path) -> list[tuple[dict[str, Any], bytes]] | None:
    try:
        data = path.read_bytes()
        (n,) = _HEADER.unpack_from(data)
        header = json.loads(data[_HEADER.size:_HEADER.size + n])
        if header.get("format") != _FORMAT:
            return None
        out = []
        for entry in header["entries"]:
            a = _HEADER.size + n + entry["offset"]
            out.append((entry, data[a:a + entry["length"]]))
        return out
    except (OSError, ValueError, KeyError, struct.error):
        return None


def _write_cache(path: Path, entries: list[tuple[dict[str, Any], bytes]]) -> bool:
    offset, meta = 0, []
    for entry, obj in entries:
        meta.append({**entry, "offset": offset, "length": len(obj)})
        offset += len(obj)
    header = json.dumps({"format": _FORMAT, "entries": meta}).encode()
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".objcode-")
        with os.fdopen(fd, "wb") as f:
            f.write(_HEADER.pack(len(header)) + header + b"".join(o for _, o in entries))
        os.replace(tmp, path)  # whole or not at all: another process may be reading
        return True
    except OSError:
        return False


def _prune(directory: Path, keep: str) -> None:
    """Remove the other keys' object code of the same module (an edited source leaves
    its old one behind) — only in the package's own ``__pycache__``: a shared cache
    directory may serve other installs."""
    module = keep.rsplit("-", 1)[0]
    for old in directory.glob(f"{module}-*.objcode"):
        if old.name != keep:
            with contextlib.suppress(OSError):
                old.unlink()


_helpers: dict[str, int] | None = None


def _numba_helpers() -> dict[str, int]:
    """The C helpers numba registers with LLVM (its ``_helperlib``, ``_dynfunc`` and
    runtime), read from its extension modules without importing numba itself."""
    global _helpers
    if _helpers is None:
        found: dict[str, int] = {}
        spec = importlib.util.find_spec("numba")
        root = Path(str(spec.origin)).parent if spec and spec.origin else None
        for name, pattern, prefix in (("numba._helperlib", "_helperlib*.so", "numba_"),
                                      ("numba._dynfunc", "_dynfunc*.so", "numba_"),
                                      ("numba.core.runtime._nrt_python",
                                       "core/runtime/_nrt_python*.so", "NRT_")):
            if root is None:
                break
            for path in glob.glob(str(root / pattern)):
                mod = sys.modules.get(name) or _extension(name, path)
                for py_name, address in getattr(mod, "c_helpers", {}).items():
                    internal = prefix == "NRT_" and py_name.startswith("_")
                    c_name = py_name if internal else prefix + py_name
                    found[c_name] = int(address)
        _helpers = found
    return _helpers


def _extension(name: str, path: str) -> Any:
    loader = importlib.machinery.ExtensionFileLoader(name, path)
    spec = importlib.util.spec_from_file_location(name, path, loader=loader)
    assert spec is not None
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def _resolve(llvm: Any, symbol: str) -> bool:
    """Whether ``symbol`` is known to LLVM, registering numba's helper of that name."""
    if llvm.address_of_symbol(symbol):
        return True
    if symbol == "_Py_NoneStruct":  # the C names numba gives Python objects
        address: int | None = id(None)
    elif symbol.startswith("PyExc_") and isinstance(
            exc := getattr(builtins, symbol[6:], None), type) and issubclass(exc, BaseException):
        address = id(exc)
    else:
        address = _numba_helpers().get(symbol)
    if address is None:  # the C API and the C library: what the process itself holds
        try:
            address = ctypes.cast(getattr(_process(), symbol), ctypes.c_void_p).value
        except AttributeError:
            address = None
    if address is None:
        return False
    llvm.add_symbol(symbol, address)
    return True


_self: ctypes.CDLL | None = None


def _process() -> ctypes.CDLL:
    global _self
    if _self is None:
        _self = ctypes.CDLL(None)
    return _self
