"""Hypothesis strategies over automata and their strings (MacIver & Hatfield-Dodds,
*Hypothesis: a new approach to property-based testing*, JOSS 2019).

Every strategy shrinks towards the small: automata towards fewer states, events and
transitions; runs, lassos and words towards short strings of early events (they are
decoded from one byte string — :mod:`des_auv.testing.walks` — which Hypothesis shrinks
shorter first, then smaller).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any, TypeVar

from hypothesis import strategies as st

from ..algorithms.reach import accessible as accessible_part
from ..automaton import Automaton, Event
from .walks import Lasso, LassoWalker, Run, Walker, decode_word

__all__ = ["automata", "runs", "lassos", "words", "perturbed"]

T = TypeVar("T")

# A strategy over decoded byte strings.  st.binary(...).map(decode) is the public way;
# the map layer costs Hypothesis some 30 µs a draw, more than the walk itself, so where
# the engine has draw_bytes (every release since the choice sequence, 6.100) one
# strategy draws the bytes and decodes them: the same bytes, the same shrinking, twice
# the strings a second (benchmarks/testing.py).
try:
    from hypothesis.internal.conjecture.data import ConjectureData

    _FAST = callable(getattr(ConjectureData, "draw_bytes", None))
except ImportError:  # an engine laid out otherwise: the public spelling
    _FAST = False


class _Decoded(st.SearchStrategy[T]):
    def __init__(self, sizes: Sequence[tuple[int, int]], decode: Callable[..., T],
                 label: str) -> None:
        super().__init__()
        self.sizes = tuple(sizes)
        self.decode = decode
        self.text = label

    def do_draw(self, data: Any) -> T:
        return self.decode(*[data.draw_bytes(lo, hi) for lo, hi in self.sizes])

    def __repr__(self) -> str:
        return self.text


def _decoded(sizes: Sequence[tuple[int, int]], decode: Callable[..., T], label: str
             ) -> st.SearchStrategy[T]:
    if _FAST:
        return _Decoded(sizes, decode, label)
    parts = st.tuples(*[st.binary(min_size=lo, max_size=hi) for lo, hi in sizes])
    return parts.map(lambda bs: decode(*bs))


def _bounds(value: int | tuple[int, int], what: str) -> tuple[int, int]:
    lo, hi = (value, value) if isinstance(value, int) else value
    if not 0 <= lo <= hi:
        raise ValueError(f"{what}: need 0 <= low <= high, got {value!r}")
    return lo, hi


def _flag(draw: st.DrawFn, fixed: bool | None) -> bool:
    return draw(st.booleans()) if fixed is None else fixed


def automata(*, states: int | tuple[int, int] = (1, 8),
             events: int | tuple[int, int] | Sequence[str | Event] = (1, 4),
             controllable: bool | None = None, observable: bool | None = True,
             marked: bool | None = None, deterministic: bool = True,
             accessible: bool = False, name: str = "drawn"
             ) -> st.SearchStrategy[Automaton]:
    """Random automata: ``states`` and ``events`` a count or a (low, high) range, or
    ``events`` the alphabet itself (names or :class:`~des_auv.Event` objects, kept as
    given).  ``controllable``, ``observable`` and ``marked`` fix every event's or state's
    attribute (True / False) or draw each one (None).  ``deterministic=False`` allows
    several transitions on one event from one state and several initial states.
    ``accessible=True`` keeps only the reachable part (so it may have fewer states than
    drawn).  States are ``q0, q1, …``, events ``e0, e1, …``: names every format accepts.

    >>> from hypothesis import given
    >>> @given(automata(states=(2, 5), controllable=True))
    ... def test_all_controllable(a):
    ...     assert a.controllable == set(a.events)
    >>> test_all_controllable()
    """
    n_lo, n_hi = _bounds(states, "states")
    n_lo = max(n_lo, 1)
    if n_hi < 1:
        raise ValueError("states: an automaton here has at least one state")
    is_range = isinstance(events, int) or (
        isinstance(events, tuple) and len(events) == 2
        and all(isinstance(x, int) for x in events))
    given_alphabet: list[str | Event] | None = None
    k_lo = k_hi = 0
    if is_range:
        k_lo, k_hi = _bounds(events, "events")  # type: ignore[arg-type]
    else:
        given_alphabet = [e if isinstance(e, Event) else str(e)
                          for e in events]  # type: ignore[union-attr]

    @st.composite
    def draw_automaton(draw: st.DrawFn) -> Automaton:
        n = draw(st.integers(n_lo, n_hi))
        if given_alphabet is not None:
            alphabet: list[str | Event] = given_alphabet
        else:
            k = draw(st.integers(k_lo, k_hi))
            alphabet = [Event(f"e{j}", controllable=_flag(draw, controllable),
                              observable=_flag(draw, observable)) for j in range(k)]
        k = len(alphabet)
        names = [f"q{i}" for i in range(n)]
        triples: list[tuple[int, int, int]] = []
        if k:
            triple = st.tuples(st.integers(0, n - 1), st.integers(0, k - 1),
                               st.integers(0, n - 1))
            if deterministic:
                triples = draw(st.lists(triple, max_size=n * k,
                                        unique_by=lambda t: (t[0], t[1])))
            else:
                triples = draw(st.lists(triple, max_size=2 * n * k, unique=True))
        enames = [e.name if isinstance(e, Event) else str(e) for e in alphabet]
        transitions = [(names[s], enames[e], names[d]) for s, e, d in triples]
        if deterministic:
            initial: str | list[str] = names[draw(st.integers(0, n - 1))]
        else:
            initial = [names[i] for i in sorted(draw(
                st.sets(st.integers(0, n - 1), min_size=1, max_size=min(n, 3))))]
        marking = [nm for nm in names if _flag(draw, marked)]
        aut = Automaton(names, alphabet, transitions, initial, marking, name=name,
                        deterministic=deterministic)
        return accessible_part(aut) if accessible else aut

    return draw_automaton()


def runs(aut: Automaton, max_len: int = 20, *, min_len: int = 0, start: str | None = None,
         marked: bool = False) -> st.SearchStrategy[Run]:
    """Strings the automaton allows, as :class:`~des_auv.testing.walks.Run` (``.events``,
    ``.states``): walks from the initial state (or ``start``) of up to ``max_len`` events,
    shorter where a state has no way on.  ``min_len`` asks that many choices (a walk
    still stops at a deadlock).  ``marked=True``: strings of the marked language, each
    walk kept where a marked state stays reachable and completed by a shortest string to
    one (so it may run past ``max_len``).

    >>> import des_auv
    >>> from hypothesis import given
    >>> G = des_auv.load_packaged("G")
    >>> @given(runs(G, max_len=6))
    ... def test_runs_are_allowed(r):
    ...     assert G.run(r.events) == G.state_index(r.end)
    >>> test_runs_are_allowed()
    """
    if max_len < 0 or min_len < 0 or min_len > max_len:
        raise ValueError(f"runs: need 0 <= min_len <= max_len, got {min_len}, {max_len}")
    walker = Walker(aut, start=start, marked=marked)
    if walker.empty:
        walker.run(b"", 0)  # raises, saying why there is no run
    # Up to two bytes a step where a state branches more than 256 ways.
    width = 2 if int(max(aut.indptr[1:] - aut.indptr[:-1], default=0)) > 256 else 1
    extra = walker.start_bytes
    return _decoded([(min_len * width + extra, max_len * width + extra)],
                    lambda b: walker.run(b, max_len),
                    f"runs({aut!r}, max_len={max_len})")


def lassos(aut: Automaton, max_prefix: int = 10, max_cycle: int = 10
           ) -> st.SearchStrategy[Lasso]:
    """Infinite runs ``prefix · cycle^ω`` (:class:`~des_auv.testing.walks.Lasso`): a walk
    of up to ``max_prefix`` events that can still reach a cycle, completed by a shortest
    string to a state on one, then a walk round that state's strongly connected
    component of up to ``max_cycle`` events, closed by a shortest way back.  Raises
    :class:`~des_auv.testing.walks.NoLassoError` where no cycle is reachable.

    >>> import des_auv
    >>> from hypothesis import given
    >>> G = des_auv.load_packaged("G")
    >>> @given(lassos(G))
    ... def test_a_lasso_returns(l):
    ...     assert G.run(l.unrolled(1)) == G.run(l.prefix.events)
    >>> test_a_lasso_returns()
    """
    walker = LassoWalker(aut)
    return _decoded([(0, max_prefix), (0, max_cycle)],
                    lambda p, c: walker.lasso(p, c, max_prefix, max_cycle),
                    f"lassos({aut!r})")


def _alphabet(alphabet: Automaton | Iterable[str | Event]) -> tuple[str, ...]:
    if isinstance(alphabet, Automaton):
        return alphabet.events
    names = tuple(e.name if isinstance(e, Event) else str(e) for e in alphabet)
    if len(set(names)) != len(names):
        raise ValueError(f"words: the alphabet names an event twice: {list(names)}")
    return names


def words(alphabet: Automaton | Iterable[str | Event], max_len: int = 20, *,
          min_len: int = 0) -> st.SearchStrategy[tuple[str, ...]]:
    """Any strings over an alphabet (event names, Events or an automaton's events), of
    ``min_len`` to ``max_len`` events — strings an automaton may refuse.

    >>> from hypothesis import given
    >>> @given(words(["a", "b"], max_len=3))
    ... def test_short(w):
    ...     assert len(w) <= 3 and set(w) <= {"a", "b"}
    >>> test_short()
    """
    names = _alphabet(alphabet)
    if max_len < 0 or min_len < 0 or min_len > max_len:
        raise ValueError(f"words: need 0 <= min_len <= max_len, got {min_len}, {max_len}")
    if not names:
        if min_len:
            raise ValueError("words: an empty alphabet has only the empty string")
        return st.just(())
    width = 2 if len(names) > 256 else 1
    return _decoded([(min_len * width, max_len * width)], lambda b: decode_word(b, names),
                    f"words({list(names)!r}, max_len={max_len})")


_KINDS = ("drop", "replace", "insert")  # shrinks towards dropping: the shorter string


def perturbed(run: Run | Sequence[str] | st.SearchStrategy[Any],
              aut: Automaton | Iterable[str | Event]) -> st.SearchStrategy[tuple[str, ...]]:
    """A run with one event dropped, replaced (by another event of ``aut``'s alphabet) or
    inserted: strings next to an allowed one, which the automaton may refuse.  ``run`` is
    a Run, a string of event names, or a strategy of either.

    >>> import des_auv
    >>> from hypothesis import given, strategies as st
    >>> G = des_auv.load_packaged("G")
    >>> @given(st.data())
    ... def test_one_edit_away(data):
    ...     r = data.draw(runs(G, max_len=5))
    ...     w = data.draw(perturbed(r, G))
    ...     assert abs(len(w) - len(r)) <= 1 and w != r.events
    >>> test_one_edit_away()
    """
    names = _alphabet(aut)
    if isinstance(run, st.SearchStrategy):
        return run.flatmap(lambda r: perturbed(r, names))
    base = tuple(run.events if isinstance(run, Run) else run)
    if not names and not base:
        raise ValueError("perturbed: an empty string over an empty alphabet has no "
                         "neighbour")
    n = len(base)
    kinds = [k for k in _KINDS if (k != "insert" or names) and (k == "insert" or n)]
    if len(names) < 2 and "replace" in kinds:
        kinds.remove("replace")  # with one event, a replacement changes nothing

    @st.composite
    def edit(draw: st.DrawFn) -> tuple[str, ...]:
        kind = draw(st.sampled_from(kinds))
        if kind == "drop":
            i = draw(st.integers(0, n - 1))
            return base[:i] + base[i + 1:]
        if kind == "insert":
            i = draw(st.integers(0, n))
            return base[:i] + (draw(st.sampled_from(names)),) + base[i:]
        i = draw(st.integers(0, n - 1))
        other = draw(st.sampled_from([e for e in names if e != base[i]]))
        return base[:i] + (other,) + base[i + 1:]

    return edit()
