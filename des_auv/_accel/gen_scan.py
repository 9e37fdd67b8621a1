"""The ``.gen`` reader's fast path (:mod:`des_auv.io.gen`): compiled kernels over a
section's bytes, which decline without numba (:func:`applies`).

A large section of plain tokens (``<States>``, ``<TransRel>``, ``<InitStates>``,
``<MarkedStates>``) is read here in one pass over its bytes: token boundaries, decimal
values, and names looked up in an open-addressing hash table (linear probing, FNV-1a;
Knuth, TAOCP vol. 3, 6.4).  A slot keeps the key's first eight bytes and its length beside
its row, so a name of up to eight bytes is matched without touching the key buffer.

Every kernel answers "could not" (a status, never an exception) for anything it does not
expect; the caller then reads the section token by token, which names the culprit.  The
bytes have been checked to be printable ASCII and blanks before any kernel sees them, so
a byte ``<= 32`` is white space.

The helpers are inlined (``inline="always"``): a call that passes arrays otherwise
costs their reference counting, several times the work of a lookup.  Outputs are arrays
the Python function beside each kernel allocates.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from .backend import available, compiled, entry

_FNV_OFFSET = np.uint64(0xCBF29CE484222325)
_FNV_PRIME = np.uint64(0x100000001B3)
_MIX = np.uint64(0x9E3779B97F4A7C15)

# slot columns: first eight bytes (little endian, zero padded), row | length << 32
_EMPTY = np.uint64(0xFFFFFFFFFFFFFFFF)
_BLOCK = 4096  # keys (triples) read, then looked up, together


@compiled(inline="always")
def _key(buf: Any, a: int, b: int) -> tuple[Any, Any]:
    """(FNV-1a hash, first eight bytes) of buf[a:b]."""
    h = _FNV_OFFSET
    w = np.uint64(0)
    for i in range(a, b):
        c = np.uint64(buf[i])
        h = (h ^ c) * _FNV_PRIME
        if i - a < 8:
            w |= c << np.uint64(8 * (i - a))
    return h, w


# printable ASCII and the usual blanks, but none of "'%<>+&=# (quotes, entities,
# options, markup and index marks need the token reader)
_PLAIN = np.zeros(256, dtype=np.bool_)
_PLAIN[33:127] = True
_PLAIN[np.frombuffer(b"\"'%<>+&=#", dtype=np.uint8)] = False
_PLAIN[np.frombuffer(b" \t\r\n", dtype=np.uint8)] = True


@entry
@compiled()
def _plain(buf: Any, table: Any) -> int:
    for i in range(buf.size):
        if not table[buf[i]]:
            return 0
    return 1


def plain(buf: np.ndarray) -> bool:
    """Whether the bytes are plain tokens and white space only (see _PLAIN) — and the
    fast path applies at all: without numba its kernels would run as Python, byte by
    byte, far slower than the token reader, so every section is "not plain" then."""
    return applies() and bool(_plain(buf, _PLAIN))


def applies() -> bool:
    """Whether the fast path runs (its kernels compiled: numba there)."""
    return available()


@entry
@compiled()
def count_tokens(buf: Any) -> int:
    """The number of white-space separated tokens."""
    n = 0
    inside = False
    for i in range(buf.size):
        t = buf[i] > 32
        if t and not inside:
            n += 1
        inside = t
    return n


def tokens(buf: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end offsets of the white-space separated tokens."""
    n = count_tokens(buf)
    starts = np.empty(n, dtype=np.int64)
    ends = np.empty(n, dtype=np.int64)
    _tokens(buf, starts, ends)
    return starts, ends


@entry
@compiled()
def _tokens(buf: Any, starts: Any, ends: Any) -> int:
    k = 0
    inside = False
    for i in range(buf.size):
        t = buf[i] > 32
        if t and not inside:
            starts[k] = i
        elif inside and not t:
            ends[k] = i
            k += 1
        inside = t
    if inside:
        ends[k] = buf.size
    return 0


def classify(buf: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> tuple[int, int, bool]:
    """(kind, longest token, a reserved word among them): kind 1 all decimal digits, 2 all
    names (first byte a letter or '_'), 0 a mixture or anything else; an empty list is
    kind 1.  The reserved words are libFAUDES's true, True, false, False and inf."""
    out = np.zeros(2, dtype=np.int64)
    kind = _classify(buf, starts, ends, out)
    return kind, int(out[0]), bool(out[1])


@entry
@compiled()
def _classify(buf: Any, starts: Any, ends: Any, out: Any) -> int:
    """The kind; into ``out`` the longest token and whether a reserved word is there."""
    digits = True
    names = True
    longest = 0
    reserved = False
    for k in range(starts.size):
        a, b = starts[k], ends[k]
        if b - a > longest:
            longest = b - a
        c = buf[a]
        if not ((65 <= c <= 90) or (97 <= c <= 122) or c == 95):
            names = False
        if digits:
            for i in range(a, b):
                if not (48 <= buf[i] <= 57):
                    digits = False
                    break
        if not digits and not names:
            break
        if names and 3 <= b - a <= 5 and not reserved:
            reserved = _reserved(buf, a, b)
    out[0] = longest
    out[1] = 1 if reserved else 0
    if not digits and not names:
        return 0
    return 1 if digits else 2


@compiled(inline="always")
def _reserved(buf: Any, a: int, b: int) -> bool:
    n = b - a
    c0 = buf[a]
    if n == 3:
        return bool(c0 == 105 and buf[a + 1] == 110 and buf[a + 2] == 102)  # inf
    if n == 4:  # true, True
        return bool((c0 == 116 or c0 == 84) and buf[a + 1] == 114 and buf[a + 2] == 117
                    and buf[a + 3] == 101)
    # false, False
    return bool((c0 == 102 or c0 == 70) and buf[a + 1] == 97 and buf[a + 2] == 108
                and buf[a + 3] == 115 and buf[a + 4] == 101)


def read_names(buf: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, int, int, bool, np.ndarray, int]:
    """A section's tokens: (starts, ends, kind, longest, reserved — see :func:`classify`
    —, the hash table of the names and the first duplicate, see :func:`build_table`; an
    empty table unless kind is 2)."""
    starts, ends = tokens(buf)
    kind, longest, reserved = classify(buf, starts, ends)
    if kind == 2:
        slots, dup = build_table(buf, starts, ends)
    else:
        slots, dup = build_table(buf, starts[:0], ends[:0])
    return starts, ends, kind, longest, reserved, slots, dup


@compiled(inline="always")
def _int_at(buf: Any, a: int, b: int) -> int:
    """The decimal value of buf[a:b]; -1 if it is not 1 to 18 digits."""
    if b - a > 18 or b <= a:
        return -1
    v = 0
    for i in range(a, b):
        d = buf[i] - 48
        if d < 0 or d > 9:
            return -1
        v = v * 10 + d
    return v


def parse_ints(buf: np.ndarray, starts: np.ndarray, ends: np.ndarray
               ) -> tuple[np.ndarray, bool]:
    """The tokens' decimal values; False if one is not 1 to 18 digits."""
    out = np.empty(starts.size, dtype=np.int64)
    return out, bool(_parse_ints(buf, starts, ends, out))


@entry
@compiled()
def _parse_ints(buf: Any, starts: Any, ends: Any, out: Any) -> int:
    for k in range(starts.size):
        v = _int_at(buf, starts[k], ends[k])
        if v < 0:
            return 0
        out[k] = v
    return 1


@compiled(inline="always")
def _bits(n_slots: int) -> int:
    bits = 0
    while (1 << bits) < n_slots:
        bits += 1
    return bits


@compiled(inline="always")
def _find(slots: Any, bits: int, kbuf: Any, kstarts: Any, qbuf: Any, a: int, b: int) -> int:
    """Row of qbuf[a:b] among the keys, or -1.  One function with the comparison
    written out: a helper of its own, even inlined, cost 5x the whole lookup."""
    mask = np.int64(slots.shape[0] - 1)
    h, w = _key(qbuf, a, b)
    p = np.int64((h * _MIX) >> np.uint64(64 - bits))
    n = np.uint64(b - a)
    while True:
        tag = slots[p, 1]
        if tag == _EMPTY:
            return -1
        if slots[p, 0] == w and (tag >> np.uint64(32)) == n:
            row = np.int64(tag & np.uint64(0xFFFFFFFF))
            same = True
            if b - a > 8:  # the first eight bytes are equal: compare the rest
                ka = kstarts[row]
                for i in range(8, b - a):
                    if kbuf[ka + i] != qbuf[a + i]:
                        same = False
                        break
            if same:
                return int(row)
        p = (p + 1) & mask


def build_table(buf: np.ndarray, starts: np.ndarray, ends: np.ndarray
                ) -> tuple[np.ndarray, int]:
    """(slots, first duplicate): the table of the keys buf[starts[k]:ends[k]]; the index
    of the first key seen twice, or -1."""
    bits = 4
    while (1 << bits) < 2 * starts.size:
        bits += 1
    slots = np.empty((1 << bits, 2), dtype=np.uint64)
    slots[:, 1] = _EMPTY
    slots[:, 0] = 0
    scratch = np.empty((2, _BLOCK + 1), dtype=np.uint64)
    return slots, int(_build_table(buf, starts, ends, slots, scratch))


@entry
@compiled()
def _build_table(buf: Any, starts: Any, ends: Any, slots: Any, scratch: Any) -> int:
    """Insert the keys in order; the first seen twice, or -1.  A block's first slots
    are read in one loop of independent loads before its keys are probed (as in
    :func:`_fill_transitions`): the cache misses of a large table overlap."""
    n = starts.size
    bits = _bits(slots.shape[0])
    mask = np.int64(slots.shape[0] - 1)
    first, word = scratch[0], scratch[1]
    for k0 in range(0, n, _BLOCK):
        k1 = min(n, k0 + _BLOCK)
        touched = np.uint64(0)
        for k in range(k0, k1):
            h, w = _key(buf, starts[k], ends[k])
            p = (h * _MIX) >> np.uint64(64 - bits)
            first[k - k0], word[k - k0] = p, w
            touched ^= slots[np.int64(p), 1]  # the load that brings the line in
        # Stored, so the loads are kept; not used: an insert of this block may change
        # a slot, so the probes below read the table itself.
        first[_BLOCK] = touched
        for k in range(k0, k1):
            a, b = starts[k], ends[k]
            p = np.int64(first[k - k0])
            w = word[k - k0]
            nb = np.uint64(b - a)
            while True:  # one probe sequence: a match is a duplicate, an empty slot is ours
                tag = slots[p, 1]
                if tag == _EMPTY:
                    slots[p, 0] = w
                    slots[p, 1] = np.uint64(k) | (nb << np.uint64(32))
                    break
                if slots[p, 0] == w and (tag >> np.uint64(32)) == nb:
                    row = np.int64(tag & np.uint64(0xFFFFFFFF))
                    same = True
                    if b - a > 8:
                        ka = starts[row]
                        for i in range(8, b - a):
                            if buf[ka + i] != buf[a + i]:
                                same = False
                                break
                    if same:
                        return k
                p = (p + 1) & mask
    return -1

def find_all(slots: np.ndarray, kbuf: np.ndarray, kstarts: np.ndarray,
             qbuf: np.ndarray, qstarts: np.ndarray, qends: np.ndarray
             ) -> tuple[np.ndarray, bool]:
    """Rows of the query tokens; False if one is not a key."""
    out = np.empty(qstarts.size, dtype=np.int64)
    return out, bool(_find_all(slots, kbuf, kstarts, qbuf, qstarts, qends, out))


@entry
@compiled()
def _find_all(slots: Any, kbuf: Any, kstarts: Any, qbuf: Any, qstarts: Any, qends: Any,
              out: Any) -> int:
    bits = _bits(slots.shape[0])
    for k in range(qstarts.size):
        r = _find(slots, bits, kbuf, kstarts, qbuf, qstarts[k], qends[k])
        if r < 0:
            return 0
        out[k] = r
    return 1


@entry
@compiled()
def _fill_transitions(buf: Any, i: int, t_lo: int, t_hi: int, src: Any, ev: Any, dst: Any,
                      by_name: int, rows_by_index: int,
                      s_slots: Any, s_buf: Any, s_starts: Any, known: Any,
                      e_slots: Any, e_buf: Any, e_starts: Any,
                      scratch_i: Any, scratch_u: Any) -> int:
    """Triples t_lo … t_hi - 1 of a <TransRel> body, the first starting at byte ``i`` or
    after white space there, into ``src``, ``ev``, ``dst``.

    States are names looked up among the state keys (``by_name``: their rows) or decimal
    indices that ``known`` marks; with ``rows_by_index`` = n > 0 a state token that
    starts with a digit is an index 1 … n too (index k: row k - 1), as libFAUDES writes a
    relation over named states.  Events are names looked up among the event keys.
    False if a token is none of these or the tokens do not make whole triples.

    A block of triples is read first (tokens, hashes), then its state names' first
    slots are fetched in one loop of independent loads — the cache misses of a large
    table overlap instead of waiting one by one — and only then compared and probed.
    """
    s_bits, e_bits = _bits(s_slots.shape[0]), _bits(e_slots.shape[0])
    s_mask = np.int64(s_slots.shape[0] - 1)
    # per state token of a block: where it is, its first slot, what that slot holds
    ta, tb, tp = scratch_i[0], scratch_i[1], scratch_i[2]
    tw, sw, st = scratch_u[0], scratch_u[1], scratch_u[2]
    size = buf.size
    last_a, last_b = -1, -1  # sources come in runs: a repeat is not looked up again
    for t0 in range(t_lo, t_hi, _BLOCK):
        t1 = min(t_hi, t0 + _BLOCK)
        # 1. read the block's tokens; events looked up at once (a small table)
        for t in range(t0, t1):
            for col in range(3):
                while buf[i] <= 32:
                    i += 1
                a = i
                while i < size and buf[i] > 32:
                    i += 1
                b = i
                j = 2 * (t - t0) + (col >> 1)
                if col == 1:
                    r = _find(e_slots, e_bits, e_buf, e_starts, buf, a, b)
                    if r < 0:
                        return 0
                    ev[t] = r
                elif not by_name:
                    r = _int_at(buf, a, b)
                    if r < 0 or r >= known.size or not known[r]:
                        return 0
                    if col == 0:
                        src[t] = r
                    else:
                        dst[t] = r
                else:
                    ta[j], tb[j] = a, b
                    if col == 0:  # a repeated source: marked by tp = -1
                        rep = b - a == last_b - last_a
                        if rep:
                            for q in range(b - a):
                                if buf[a + q] != buf[last_a + q]:
                                    rep = False
                                    break
                        last_a, last_b = a, b
                        if rep and t > t_lo:
                            tp[j] = -1
                            continue
                    if rows_by_index and 48 <= buf[a] <= 57:  # an index: no lookup
                        r = _int_at(buf, a, b)
                        if r < 1 or r > rows_by_index:
                            return 0
                        ta[j] = r - 1
                        tp[j] = -2
                        continue
                    h, w = _key(buf, a, b)
                    tw[j] = w
                    tp[j] = np.int64((h * _MIX) >> np.uint64(64 - s_bits))
        if not by_name:
            continue
        k = 2 * (t1 - t0)
        # 2. the first slots, fetched together
        for j in range(k):
            p = tp[j]
            if p >= 0:
                sw[j] = s_slots[p, 0]
                st[j] = s_slots[p, 1]
        # 3. compare, probe on where the first slot was not it
        for j in range(k):
            t = t0 + (j >> 1)
            p = tp[j]
            if p == -1:
                src[t] = src[t - 1]
                continue
            if p == -2:
                row = ta[j]
            else:
                a, b = ta[j], tb[j]
                nb = np.uint64(b - a)
                w, tag = sw[j], st[j]
                while True:
                    if tag == _EMPTY:
                        return 0
                    if w == tw[j] and (tag >> np.uint64(32)) == nb:
                        row = np.int64(tag & np.uint64(0xFFFFFFFF))
                        same = True
                        if b - a > 8:
                            ka = s_starts[row]
                            for q in range(8, b - a):
                                if s_buf[ka + q] != buf[a + q]:
                                    same = False
                                    break
                        if same:
                            break
                    p = (p + 1) & s_mask
                    w, tag = s_slots[p, 0], s_slots[p, 1]
            if j & 1:
                dst[t] = row
            else:
                src[t] = row
    return 1


@entry
@compiled()
def skip_tokens(buf: Any, i: int, k: int) -> int:
    """The byte just after the k-th token from byte ``i`` on (``i`` itself when k = 0)."""
    size = buf.size
    while k > 0 and i < size:
        while i < size and buf[i] <= 32:
            i += 1
        while i < size and buf[i] > 32:
            i += 1
        k -= 1
    return i


def transitions(buf: np.ndarray, by_name: bool, states: KeyTable, known: np.ndarray,
                events: KeyTable, rows_by_index: int = 0
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The triples ``source event target`` of a <TransRel> body (see
    :func:`_fill_transitions`), read by two threads each taking half; None if a token is
    not what it should be or the tokens do not make whole triples."""
    mid = buf.size // 2
    while mid < buf.size and buf[mid] > 32:  # a cut in white space, not in a token
        mid += 1
    before = count_tokens(buf[:mid])
    n = before + count_tokens(buf[mid:])
    m = n // 3
    if n % 3:
        return None
    if known.size >= 1 << 31:
        return None
    src, ev, dst = (np.empty(m, dtype=np.int32) for _ in range(3))  # rows, indices < 2^31
    tables = (states.slots, states.buf, states.starts, known,
              events.slots, events.buf, events.starts)

    def fill(i: int, t_lo: int, t_hi: int) -> bool:
        scratch_i = np.empty((3, 2 * _BLOCK), dtype=np.int64)  # each thread its own
        scratch_u = np.empty((3, 2 * _BLOCK), dtype=np.uint64)
        return bool(_fill_transitions(buf, i, t_lo, t_hi, src, ev, dst, int(by_name),
                                      rows_by_index, *tables, scratch_i, scratch_u))

    if m < 2 * _BLOCK:
        return (src, ev, dst) if fill(0, 0, m) else None
    # the second half starts at a whole triple: the first token after the cut whose
    # number is a multiple of three
    half = -(-before // 3)
    cut = skip_tokens(buf, mid, 3 * half - before)
    with ThreadPoolExecutor(max_workers=2) as pool:  # the kernel lets go of the GIL
        jobs = [pool.submit(fill, 0, 0, half), pool.submit(fill, cut, half, m)]
        ok = all(j.result() for j in jobs)
    return (src, ev, dst) if ok else None


class KeyTable:
    """The keys of one token list (a byte buffer and offsets) with their hash table."""

    def __init__(self, buf: np.ndarray, starts: np.ndarray, ends: np.ndarray,
                 slots: np.ndarray | None = None, duplicate: int = -1) -> None:
        self.buf, self.starts, self.ends = buf, starts, ends
        if slots is None:
            slots, duplicate = build_table(buf, starts, ends)
        self.slots, self.duplicate = slots, int(duplicate)

    @classmethod
    def of_names(cls, names: list[str]) -> KeyTable:
        # from the names' own lengths, not by splitting: a name may hold a blank
        encoded = [nm.encode("utf-8") for nm in names]
        ends = np.cumsum(np.fromiter(map(len, encoded), dtype=np.int64, count=len(encoded)))
        starts = ends - np.fromiter(map(len, encoded), dtype=np.int64, count=len(encoded))
        buf = np.frombuffer(b"".join(encoded), dtype=np.uint8)
        return cls(buf, starts, ends)

    def find(self, buf: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray | None:
        rows, ok = find_all(self.slots, self.buf, self.starts, buf, starts, ends)
        return rows if ok else None

    def parts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        return self.slots, self.buf, self.starts, self.ends
