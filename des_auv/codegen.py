"""Generated supervisor code: the verified closed loop as dependency-free C99.

``des-auv codegen PLANT [--supervisor SUP] --target c --prefix P -o DIR`` writes
``DIR/P.h`` and ``DIR/P.c``.  What they hold is the closed loop des-auv verifies — the
automaton :func:`des_auv.closed_loop` builds (Gc ‖ F_φ ‖ detectors for a supervisor spec
such as M; plant ‖ supervisor for an automaton a synthesis wrote; the plant alone for
``--monitor``) — as static const tables: the loop's transitions (CSR, by state), each
loop state's plant state and the plant's own transitions (so a refusal says whose it
is), the components' state names, the due alarms per state.  ``P_state`` is one index
into those tables.  There is no heap, no recursion, and every loop is bounded by a table
size; the header states the worst-case number of table reads per call.

The code is checked as it is made (tests/test_codegen.py): compiled by gcc and clang at
``-std=c99 -Wall -Wextra -Werror -pedantic``, ``cppcheck`` with no finding, Frama-C EVA
where it is installed, a sanitised build, and — the point — a breadth-first search over
the generated code's own reachable states (through its API, every event in every state)
compared with the verified closed loop state by state: a bisimulation check of the code
against the proved model.  ESCET's code generators (C, Java, PLC from CIF) leave that
equivalence unchecked; here it is a test.
"""

from __future__ import annotations

import hashlib
import os
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .algorithms.compose import component_states
from .automaton import Automaton
from .errors import UsageError
from .supervisor import SupervisorSpec, closed_loop

__all__ = ["Generated", "generate_c", "write_c", "loop_for", "due_events", "CODEGEN_LIMIT",
           "KNOWN_FEEDBACK", "build", "Compiled", "compiler"]

CODEGEN_LIMIT = 5_000_000  # transitions: tables past this are no longer "compact"
KNOWN_FEEDBACK = ("event", "detector", "sensor", "internal")
_PREFIX = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,31}$")


@dataclass(frozen=True)
class Generated:
    prefix: str
    header: str
    source: str
    states: int
    transitions: int
    events: int
    reads_per_step: int  # the worst case, as the header states it


def loop_for(plant: Automaton, supervisor: SupervisorSpec | Automaton | None,
             monitor: bool = False) -> Automaton:
    """What the code will be: the closed loop (or, for a monitor or a plain automaton,
    the automaton itself), refused when it cannot be generated."""
    if not plant.deterministic:
        raise UsageError(f"{plant.name or 'the plant'} is nondeterministic: generated code "
                         f"takes one transition per event (determinise it first: des-auv "
                         f"convert --determinize)")
    if monitor or supervisor is None:
        return plant
    if isinstance(supervisor, SupervisorSpec):
        for ev, fb in supervisor.feedback.items():
            if fb.kind not in KNOWN_FEEDBACK:
                raise UsageError(f"{supervisor.where('feedback.' + ev)}feedback {ev}: kind "
                                 f"{fb.kind!r} cannot be generated (known: "
                                 f"{', '.join(KNOWN_FEEDBACK)})")
        return closed_loop(plant, supervisor)
    from .algorithms.compose import parallel

    if not supervisor.deterministic:
        raise UsageError(f"{supervisor.name or 'the supervisor'} is nondeterministic: "
                         f"determinise it first")
    missing = sorted(set(supervisor.events) - set(plant.events))
    if missing:
        raise UsageError(f"the supervisor {supervisor.name!r} has events the plant "
                         f"{plant.name!r} does not: {', '.join(missing[:5])}")
    return parallel(plant, supervisor, name=f"{supervisor.name}/{plant.name}")


def due_events(loop: Automaton, supervisor: SupervisorSpec | None) -> list[list[int]]:
    """Per loop state, the supervisor's own events whose detector is in its alarm state
    and that the loop enables there, in the order the Python runtime tries events
    (uncontrollable first, then by index: sim.supervision.runtime)."""
    n = loop.n_states
    if supervisor is None or not isinstance(supervisor, SupervisorSpec):
        return [[] for _ in range(n)]
    names, digits = component_states(loop)
    raised = {ev: fb.source for ev, fb in supervisor.feedback.items()
              if fb.kind == "detector"}
    comp = {d: names.index(d) for d in set(raised.values()) if d in names}
    alarm_index: dict[str, int] = {}
    for d, i in comp.items():
        labels = _component_names(loop, i)
        if f"{d}!" in labels:
            alarm_index[d] = labels.index(f"{d}!")
    rank = sorted(range(loop.n_events), key=lambda e: (bool(loop.controllable_mask[e]), e))
    order = {e: r for r, e in enumerate(rank)}
    out: list[list[int]] = []
    for q in range(n):
        here = []
        for e, _ in loop.successors(q):
            det = raised.get(loop.events[e])
            if det is not None and det in alarm_index and \
                    int(digits[q, comp[det]]) == alarm_index[det]:
                here.append(e)
        out.append(sorted(here, key=order.__getitem__))
    return out


def _component_names(loop: Automaton, i: int) -> list[str]:
    """The state names of component i of a composed loop, by their index."""
    from .algorithms.compose import CompositeNames

    lazy = loop._state_names
    if isinstance(lazy, CompositeNames):
        return list(lazy.component_names[i])
    names, digits = component_states(loop)  # (a composition written and read back)
    got: dict[int, str] = {}
    for q in range(loop.n_states):
        got.setdefault(int(digits[q, i]), loop.states[q].split(".")[i])
    return [got.get(k, f"?{k}") for k in range(max(got) + 1 if got else 0)]


# --------------------------------------------------------------------------- C text
def _c_string(name: str) -> str:
    """A C string literal of the name's UTF-8 bytes: printable ASCII as it is (but '?',
    to keep trigraphs out), every other byte as a three-digit octal escape."""
    out = []
    for b in name.encode("utf-8"):
        ch = chr(b)
        if 32 <= b < 127 and ch not in '"\\?':
            out.append(ch)
        else:
            out.append(f"\\{b:03o}")
    return '"' + "".join(out) + '"'


def _ctype(values: np.ndarray | list[int]) -> str:
    hi = int(np.max(values)) if len(values) else 0
    lo = int(np.min(values)) if len(values) else 0
    if lo >= 0 and hi < 2**8:
        return "uint8_t"
    if lo >= 0 and hi < 2**16:
        return "uint16_t"
    return "int32_t"


def _table(name: str, values: np.ndarray | list[int], per_line: int = 16) -> str:
    vals = [int(v) for v in values] or [0]  # C forbids an empty array: one unused 0
    lines = [", ".join(str(v) for v in vals[i:i + per_line])
             for i in range(0, len(vals), per_line)]
    body = ",\n    ".join(lines)
    return f"static const {_ctype(vals)} {name}[{len(vals)}] = {{\n    {body}\n}};\n"


def _strings(name: str, values: list[str]) -> str:
    vals = values or [""]
    body = ",\n    ".join(_c_string(v) for v in vals)
    return f"static const char *const {name}[{len(vals)}] = {{\n    {body}\n}};\n"


def generate_c(plant: Automaton, supervisor: SupervisorSpec | Automaton | None = None, *,
               prefix: str = "sup", monitor: bool = False,
               source_note: str = "") -> Generated:
    """The header and source of the generated code (see the module docstring)."""
    if not _PREFIX.match(prefix):
        raise UsageError(f"--prefix {prefix!r}: a C identifier of at most 32 characters "
                         f"(letters, digits, '_'; not starting with a digit)")
    loop = loop_for(plant, supervisor, monitor)
    if loop.n_transitions > CODEGEN_LIMIT:
        raise UsageError(f"{loop.name}: {loop.n_transitions:,} transitions is more than "
                         f"the generator's {CODEGEN_LIMIT:,}")
    if loop.n_states == 0 or loop.initial_index < 0:
        raise UsageError(f"{loop.name or 'the automaton'} has no initial state: there is "
                         f"nothing to run")
    for e in loop.events:
        if "\0" in e:
            raise UsageError(f"{plant.name or 'the plant'}: event name {e!r} cannot be a "
                             f"C string (it holds a NUL character)")
    P = prefix
    n, k = loop.n_states, loop.n_events
    composed = loop is not plant
    # the loop's transitions by state, each state's sorted by event
    src, ev, dst = (np.asarray(a, dtype=np.int64) for a in (loop.src, loop.ev, loop.dst))
    order = np.lexsort((ev, src))
    src, ev, dst = src[order], ev[order], dst[order]
    ptr = np.searchsorted(src, np.arange(n + 1))
    max_out = int(np.diff(ptr).max()) if n else 0
    # each loop state's plant state, and the plant's own transitions in loop event ids
    if composed:
        names, digits = component_states(loop)
        ip = names.index(plant.name) if plant.name in names else 0
        plant_of = digits[:, ip].astype(np.int64)
        loop_id = {e: i for i, e in enumerate(loop.events)}
        p_src = np.asarray(plant.src, dtype=np.int64)
        p_ev = np.array([loop_id.get(plant.events[int(e)], -1) for e in plant.ev],
                        dtype=np.int64)
        keep = p_ev >= 0
        p_src, p_ev = p_src[keep], p_ev[keep]
        p_order = np.lexsort((p_ev, p_src))
        p_src, p_ev = p_src[p_order], p_ev[p_order]
        p_ptr = np.searchsorted(p_src, np.arange(plant.n_states + 1))
        in_plant = np.zeros(k, dtype=np.int64)
        for e in plant.events:
            if e in loop_id:
                in_plant[loop_id[e]] = 1
        comp_names = [_component_names(loop, i) for i in range(len(names))]
        comp_digits = digits.astype(np.int64)
    else:
        plant_of = np.arange(n)
        p_ptr, p_ev = ptr, ev
        in_plant = np.ones(k, dtype=np.int64)
        comp_names = [list(loop.states)]
        comp_digits = np.arange(n).reshape(n, 1)
    bad = next((nm for names_ in comp_names for nm in names_ if "\0" in nm), None)
    if bad is not None:
        raise UsageError(f"{plant.name or 'the plant'}: state name {bad!r} cannot be a C "
                         f"string (it holds a NUL character)")
    p_max_out = int(np.diff(p_ptr).max()) if len(p_ptr) > 1 else 0
    n_comp = len(comp_names)
    due = due_events(loop, supervisor if isinstance(supervisor, SupervisorSpec)
                     and not monitor else None)
    due_ptr = np.cumsum([0] + [len(d) for d in due])
    due_ev = [e for d in due for e in d]
    max_due = max((len(d) for d in due), default=0)
    max_name = max((len(e.encode("utf-8")) for e in loop.events), default=0)
    # worst case per P_step: the state's range (2 reads), its transitions (2 a
    # transition), and for a refusal the plant's state, range and transitions
    reads_step = 2 + 2 * max_out + 1 + 1 + 2 + p_max_out
    what = ("the runtime monitor of " if monitor else
            "the closed loop " if composed else "the automaton ") + (loop.name or "")
    guard = f"{P.upper()}_H"
    header = f"""/* {P}.h — generated by des-auv codegen: {what}.
 * {source_note}
 * Do not edit: regenerate it.  {n} states, {k} events, {len(src)} transitions.
 *
 * The code is the verified closed loop's tables (static const, no heap, no recursion,
 * every loop bounded by a table size).  Worst case, table reads per call:
 *   {P}_step {reads_step}, {P}_enabled {2 + 2 * max_out}, {P}_due {2 + max_due},
 *   {P}_event_id {k} names of at most {max_name} bytes, {P}_state_name {1 + 4 * n_comp} + the
 *   name's bytes.  Event ids are 0 … {k - 1}; any other id is unknown (refused, never read).
 */
#ifndef {guard}
#define {guard}

#include <stddef.h>

typedef struct {P}_state {{
    long q; /* the closed loop's state index: {P}_init and {P}_step set it */
}} {P}_state;

void        {P}_init({P}_state *s);
int         {P}_n_events(void);
int         {P}_event_id(const char *name);   /* -1 when unknown */
const char *{P}_event_name(int id);            /* NULL when unknown */
int         {P}_enabled(const {P}_state *s, int id);
                /* 1: the plant allows it now and the supervisor enables it */
int         {P}_step({P}_state *s, int id);
                /* 0 taken; -1 the plant does not allow it (or an unknown id); -2 the
                   supervisor disables it; s unchanged when < 0 */
int         {P}_due(const {P}_state *s, int *ids, int cap);
                /* the supervisor's own events whose alarm holds now, in the order the
                   Python runtime raises them; writes at most cap, returns how many */
size_t      {P}_state_name(const {P}_state *s, char *buf, size_t cap);
                /* the state's name (e.g. S1.X1.trap0.wander0.budget0), NUL-terminated and
                   cut to cap - 1 bytes; returns its full length (snprintf's contract) */

#endif /* {guard} */
"""
    tables = [
        _table(f"{P}_ptr", ptr), _table(f"{P}_ev", ev), _table(f"{P}_dst", dst),
        _table(f"{P}_plant_of", plant_of), _table(f"{P}_plant_ptr", p_ptr),
        _table(f"{P}_plant_ev", p_ev), _table(f"{P}_in_plant", in_plant),
        _table(f"{P}_due_ptr", due_ptr), _table(f"{P}_due_ev", due_ev),
        _strings(f"{P}_events", list(loop.events)),
    ]
    # the components' state names as one byte array with offsets: a name is the bytes
    # name_off[base[c] + d] … name_off[base[c] + d + 1] (bounded reads, no NUL search)
    blob: list[int] = []
    offsets: list[int] = []
    bases: list[int] = []
    for nm in comp_names:
        bases.append(len(offsets))
        for name in nm:
            offsets.append(len(blob))
            blob.extend(name.encode("utf-8"))
        offsets.append(len(blob))
    tables.append(_table(f"{P}_name_bytes", blob))
    tables.append(_table(f"{P}_name_off", offsets))
    tables.append(_table(f"{P}_comp_base", bases))
    tables.append(_table(f"{P}_digits", comp_digits.reshape(-1)))
    separator = """        if (c > 0) {
            if (buf != NULL && cap > 0 && len < cap - 1) {
                buf[len] = '.';
            }
            len++;
        }
""" if n_comp > 1 else ""
    source = f"""/* {P}.c — generated by des-auv codegen: {what}.  Do not edit. */
#include "{P}.h"

#include <stdint.h>
#include <string.h>

#define {P}_N_STATES {n}L
#define {P}_N_EVENTS {k}
#define {P}_N_COMP {n_comp}
#define {P}_INITIAL {loop.initial_index}L

{"".join(tables)}
/* s names a state of the tables: only then is s->q read as an index */
#define {P}_VALID(s) ((s) != NULL && (s)->q >= 0 && (s)->q < {P}_N_STATES)

void {P}_init({P}_state *s)
{{
    if (s != NULL) {{
        s->q = {P}_INITIAL;
    }}
}}

int {P}_n_events(void)
{{
    return {P}_N_EVENTS;
}}

int {P}_event_id(const char *name)
{{
    int e;
    if (name == NULL) {{
        return -1;
    }}
    for (e = 0; e < {P}_N_EVENTS; e++) {{
        if (strcmp(name, {P}_events[e]) == 0) {{
            return e;
        }}
    }}
    return -1;
}}

const char *{P}_event_name(int id)
{{
    if (id < 0 || id >= {P}_N_EVENTS) {{
        return NULL;
    }}
    return {P}_events[id];
}}

/* the loop's target on event id from state q, or -1 */
static long {P}_target(long q, int id)
{{
    long t;
    for (t = (long){P}_ptr[q]; t < (long){P}_ptr[q + 1]; t++) {{
        if ((int){P}_ev[t] == id) {{
            return (long){P}_dst[t];
        }}
    }}
    return -1;
}}

int {P}_enabled(const {P}_state *s, int id)
{{
    long q;
    if (!{P}_VALID(s) || id < 0 || id >= {P}_N_EVENTS) {{
        return 0;
    }}
    q = s->q;
    return {P}_target(q, id) >= 0;
}}

int {P}_step({P}_state *s, int id)
{{
    long q, t, g;
    if (!{P}_VALID(s) || id < 0 || id >= {P}_N_EVENTS) {{
        return -1;
    }}
    q = s->q;
    t = {P}_target(q, id);
    if (t >= 0) {{
        s->q = t;
        return 0;
    }}
    if (!{P}_in_plant[id]) {{
        return -2; /* the supervisor's own event, not possible now */
    }}
    g = (long){P}_plant_of[q]; /* < {P}_N_PLANT: the tables are made so */
    for (t = (long){P}_plant_ptr[g]; t < (long){P}_plant_ptr[g + 1]; t++) {{
        if ((int){P}_plant_ev[t] == id) {{
            return -2; /* the plant allows it: the supervisor disables it */
        }}
    }}
    return -1;
}}

int {P}_due(const {P}_state *s, int *ids, int cap)
{{
    long q, t;
    int got = 0;
    if (!{P}_VALID(s)) {{
        return 0;
    }}
    q = s->q;
    for (t = (long){P}_due_ptr[q]; t < (long){P}_due_ptr[q + 1] && got < {P}_N_EVENTS;
         t++) {{
        if (ids != NULL && got < cap) {{
            ids[got] = (int){P}_due_ev[t];
        }}
        got++;
    }}
    return got;
}}

size_t {P}_state_name(const {P}_state *s, char *buf, size_t cap)
{{
    size_t len = 0;
    long q;
    int c;
    if (buf != NULL && cap > 0) {{
        buf[0] = '\\0';
    }}
    if (!{P}_VALID(s)) {{
        return 0;
    }}
    q = s->q;
    for (c = 0; c < {P}_N_COMP; c++) {{
        /* the component's state: below its size, the tables are made so */
        long n = (long){P}_comp_base[c] + (long){P}_digits[q * {P}_N_COMP + c];
        long j;
{separator}        for (j = (long){P}_name_off[n]; j < (long){P}_name_off[n + 1]; j++) {{
            if (buf != NULL && cap > 0 && len < cap - 1) {{
                buf[len] = (char){P}_name_bytes[j];
            }}
            len++;
        }}
    }}
    if (buf != NULL && cap > 0) {{
        buf[len < cap ? len : cap - 1] = '\\0';
    }}
    return len;
}}
"""
    return Generated(P, header, source, n, len(src), k, reads_step)


def write_c(gen: Generated, folder: str | Path) -> tuple[Path, Path]:
    """Write P.h and P.c into ``folder``, each whole or not at all (a temporary file
    renamed into place)."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for suffix, text in ((".h", gen.header), (".c", gen.source)):
        target = out / f"{gen.prefix}{suffix}"
        fd, tmp = tempfile.mkstemp(dir=out, prefix=f".{gen.prefix}{suffix}.")
        try:
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        paths.append(target)
    return paths[0], paths[1]


def digest(gen: Generated) -> str:
    """A short hash of the generated text (the build cache's key)."""
    return hashlib.sha256((gen.header + gen.source).encode("utf-8")).hexdigest()[:16]


# --------------------------------------------------------------------------- running it
def compiler() -> str | None:
    """The C compiler to build with: $CC, else gcc, else clang, else cc (None: none)."""
    import shutil

    for cand in (os.environ.get("CC"), "gcc", "clang", "cc"):
        if cand and shutil.which(cand):
            return cand
    return None


def cache_dir() -> Path:
    """Where built libraries are kept ($DES_AUV_CACHE, else ~/.cache/des-auv)."""
    base = os.environ.get("DES_AUV_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "des-auv")
    return Path(base) / "codegen"


def build(gen: Generated, *, flags: tuple[str, ...] = ("-O2",), cc: str | None = None,
          folder: Path | None = None) -> Path:
    """The generated code compiled into a shared library (kept in the cache, keyed by
    the code's hash and the flags: built once)."""
    import subprocess

    cc = cc or compiler()
    if cc is None:
        raise UsageError("no C compiler (gcc, clang or $CC) to build the generated code "
                         "with (Debian: apt-get install gcc)")
    key = hashlib.sha256(f"{digest(gen)} {cc} {' '.join(flags)}".encode()).hexdigest()[:16]
    where = folder or cache_dir() / key
    lib = where / f"lib{gen.prefix}.so"
    if lib.exists():
        return lib
    where.mkdir(parents=True, exist_ok=True)
    write_c(gen, where)
    tmp = where / f".lib{gen.prefix}.{os.getpid()}.so"
    proc = subprocess.run([cc, "-std=c99", *flags, "-shared", "-fPIC", "-o", str(tmp),
                           str(where / f"{gen.prefix}.c")], capture_output=True, text=True)
    if proc.returncode != 0:
        raise UsageError(f"{cc} could not build the generated code: "
                         f"{proc.stderr.strip()[:500]}")
    os.replace(tmp, lib)
    return lib


class Compiled:
    """The generated code, loaded (ctypes), driven through exactly its C API."""

    def __init__(self, lib: Path, prefix: str) -> None:
        import ctypes

        self._c = ctypes
        self.lib = ctypes.CDLL(str(lib))
        self.prefix = prefix

        class State(ctypes.Structure):
            _fields_ = [("q", ctypes.c_long)]

        self.State = State
        self._f: dict[str, Any] = {}
        f = self._fn
        f("init", None, [ctypes.POINTER(State)])
        f("n_events", ctypes.c_int, [])
        f("event_id", ctypes.c_int, [ctypes.c_char_p])
        f("event_name", ctypes.c_char_p, [ctypes.c_int])
        f("enabled", ctypes.c_int, [ctypes.POINTER(State), ctypes.c_int])
        f("step", ctypes.c_int, [ctypes.POINTER(State), ctypes.c_int])
        f("due", ctypes.c_int, [ctypes.POINTER(State), ctypes.POINTER(ctypes.c_int),
                                ctypes.c_int])
        f("state_name", ctypes.c_size_t, [ctypes.POINTER(State), ctypes.c_char_p,
                                          ctypes.c_size_t])
        self.n_events = int(self.lib[f"{prefix}_n_events"]())
        self._ids = (ctypes.c_int * max(1, self.n_events))()
        self._buf = ctypes.create_string_buffer(256)
        self.events = [self.event_name(i) for i in range(self.n_events)]

    def _fn(self, name: str, res: Any, args: Any) -> None:
        fn = self.lib[f"{self.prefix}_{name}"]
        fn.restype = res
        fn.argtypes = args
        self._f[name] = fn

    def new_state(self) -> Any:
        s = self.State()
        self._f["init"](self._c.byref(s))
        return s

    def copy(self, s: Any) -> Any:
        t = self.State()
        t.q = s.q
        return t

    def event_id(self, name: str) -> int:
        return int(self._f["event_id"](name.encode("utf-8")))

    def event_name(self, i: int) -> str | None:
        got = self._f["event_name"](i)
        return None if got is None else bytes(got).decode("utf-8")

    def enabled(self, s: Any, i: int) -> bool:
        return bool(self._f["enabled"](self._c.byref(s), i))

    def step(self, s: Any, i: int) -> int:
        return int(self._f["step"](self._c.byref(s), i))

    def due(self, s: Any) -> list[int]:
        n = int(self._f["due"](self._c.byref(s), self._ids, self.n_events))
        return list(self._ids[:n])

    def state_name(self, s: Any) -> str:
        n = int(self._f["state_name"](self._c.byref(s), self._buf, len(self._buf)))
        if n >= len(self._buf):
            self._buf = self._c.create_string_buffer(n + 1)
            self._f["state_name"](self._c.byref(s), self._buf, len(self._buf))
        return self._buf.value.decode("utf-8")
