"""Automata generated from an event pattern repeated k times.

A string contains ``pattern^k`` (the pattern repeated k times in a row) exactly when the
Knuth–Morris–Pratt matcher of the word w = pattern^k reaches its last state (Knuth,
Morris & Pratt, "Fast pattern matching in strings", SIAM J. Comput. 6(2), 1977; the
matcher as a DFA over the whole alphabet is Aho & Corasick's, 1975).  From that matcher:

* :func:`pattern_monitor` — an observer that never blocks and reaches ``matched`` when
  pattern^k occurs (events in ``reset`` start the count again): product it with a model
  to find a run containing pattern^k, shortest first;
* :func:`pattern_spec` — the specification "the pattern repeats at most k times in a
  row": every string without pattern^(k+1), all states marked (for synthesis);
* :func:`kmp_delta` — the matcher's transition table, for detectors built elsewhere;
  :func:`interleaved_delta` — the same with events allowed between the pattern's own.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..automaton import Automaton, Event
from ..errors import DesError

__all__ = ["interleaved_delta", "kmp_delta", "pattern_monitor", "pattern_spec"]


def kmp_delta(word: Sequence[str], alphabet: Sequence[str],
              interleaved: Sequence[str] = ()) -> list[dict[str, int]]:
    """delta[j][a]: matched length after reading ``a`` having matched ``word[:j]``
    (for j < len(word)).  With ``interleaved`` events, see :func:`interleaved_delta`."""
    if interleaved:
        return interleaved_delta(word, alphabet, interleaved)
    m = len(word)
    fail = [0] * (m + 1)
    k = 0
    for i in range(1, m):
        while k and word[i] != word[k]:
            k = fail[k]
        if word[i] == word[k]:
            k += 1
        fail[i + 1] = k
    delta: list[dict[str, int]] = []
    for j in range(m):
        row = {}
        for a in alphabet:
            if a == word[j]:
                row[a] = j + 1
            elif j == 0:
                row[a] = 0
            else:
                row[a] = delta[fail[j]][a]
        delta.append(row)
    return delta


def interleaved_delta(word: Sequence[str], alphabet: Sequence[str],
                      interleaved: Sequence[str]) -> list[dict[str, int]]:
    """The matcher of Σ* w1 I* w2 I* … I* wL: the word with any events of
    ``interleaved`` (I) between its letters — a cycle read through hand-overs that do not
    break it (S2 ↔ S4 within Σ12 Σ24 Σ41).  Built by the subset construction (Rabin &
    Scott 1959) of the obvious NFA (positions 0…L; 0 loops on every event, each position
    on I), so it is exact; a reachable subset is named by its largest position, which
    must identify it (else DesError): the matcher then has L + 1 states like KMP's, and
    without I it is KMP's."""
    m, inter, alpha = len(word), set(interleaved), list(alphabet)

    def step(subset: frozenset[int], a: str) -> frozenset[int]:
        out = {0}
        for j in subset:
            if j < m and word[j] == a:
                out.add(j + 1)
            if 0 < j < m and a in inter:
                out.add(j)
        return frozenset(out)

    by_max: dict[int, frozenset[int]] = {0: frozenset({0})}
    todo = [frozenset({0})]
    delta: dict[int, dict[str, int]] = {}
    while todo:
        cur = todo.pop()
        row: dict[str, int] = {}
        for a in alpha:
            nxt = step(cur, a)
            top = max(nxt)
            seen = by_max.get(top)
            if seen is None:
                by_max[top] = nxt
                if top < m:
                    todo.append(nxt)
            elif seen != nxt and top < m:
                raise DesError(f"the pattern {' '.join(word[:m])} with interleaved "
                               f"{sorted(inter)} has no matcher of {m + 1} states (two "
                               f"ways to have matched {top} events)")
            row[a] = top
        delta[max(cur)] = row
    # positions never reached keep KMP-like rows (they are unreachable from 0)
    return [delta.get(j, {a: 0 for a in alpha}) for j in range(m)]


def _check(pattern: Sequence[str], events: Sequence[Event], k: int) -> None:
    names = {e.name for e in events}
    missing = [p for p in pattern if p not in names]
    if not pattern:
        raise DesError("the pattern is empty")
    if missing:
        raise DesError(f"pattern events {missing} are not in the alphabet")
    if k < 1:
        raise DesError(f"the bound must be at least 1, not {k}")


def pattern_monitor(events: Sequence[Event], pattern: Sequence[str], repeats: int,
                    reset: Sequence[str] = (), transparent: Sequence[str] = (),
                    name: str = "monitor", interleaved: Sequence[str] = ()) -> Automaton:
    """Observer over ``events`` whose state ``matched`` is reached when pattern^repeats
    occurs; it never blocks an event.  ``reset`` events restart the matcher;
    ``transparent`` events leave it where it is (they do not break a repetition);
    ``interleaved`` events may come between the pattern's own (:func:`interleaved_delta`)."""
    _check(pattern, events, repeats)
    word = list(pattern) * repeats
    names = [e.name for e in events]
    delta = kmp_delta(word, names, interleaved)
    L = len(word)
    states = [f"m{j}" for j in range(L)] + ["matched"]
    resets, through = set(reset), set(transparent)
    trans = []
    for j in range(L):
        for a in names:
            nxt = j if a in through else 0 if a in resets else delta[j][a]
            trans.append((states[j], a, states[nxt]))
    trans.extend(("matched", a, "matched") for a in names)
    return Automaton(states, list(events), trans, "m0", states, name=name)


def pattern_spec(events: Sequence[Event], pattern: Sequence[str], max_repeats: int,
                 name: str | None = None, interleaved: Sequence[str] = ()) -> Automaton:
    """The specification: the pattern repeats at most ``max_repeats`` times in a row.

    Its marked language is every string over ``events`` without pattern^(max_repeats+1).

    >>> from des_auv import Event
    >>> spec = pattern_spec([Event("a"), Event("b")], ["a", "b"], 1)
    >>> spec.run(["a", "b", "a"]) is not None, spec.run(["a", "b", "a", "b"]) is None
    (True, True)
    """
    _check(pattern, events, max_repeats)
    word = list(pattern) * (max_repeats + 1)
    names = [e.name for e in events]
    delta = kmp_delta(word, names, interleaved)
    L = len(word)
    states = [f"c{j}" for j in range(L)]
    trans = [(states[j], a, states[delta[j][a]]) for j in range(L) for a in names
             if delta[j][a] < L]
    label = " ".join(pattern)
    return Automaton(states, list(events), trans, "c0", states,
                     name=name or f"at most {max_repeats} x ({label})")
