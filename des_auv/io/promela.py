"""Promela (SPIN's input language; Holzmann, *The SPIN Model Checker*, 2003), write only:
an automaton — or a closed loop, which is one — as a single process, so that SPIN's own
searches decide what ``des-auv check`` decides:

* every state is a labelled location ``S_<n>`` whose ``if`` offers one option per
  transition; an option prints its event (``printf("E <event>\\n")``: a replayed trail
  says the run) and jumps to the target;
* a marked state's label starts with ``end`` (a valid end state): SPIN's invalid end
  states are des-auv's deadlocks;
* a progress state's label starts with ``progress``, and a progress event's option passes
  a ``progress`` location on its way: ``pan -l`` (compiled with ``-DNP``) finds exactly
  the reachable cycles without progress — des-auv's livelocks.  Without a progress
  declaration the marked states are progress, as in ``check``;
* a state with no transition blocks (``false``).

The initial state is entered first; unreachable states are written too (SPIN ignores
them).  Names are indices (``S_12``), with the original names in comments.
"""

from __future__ import annotations

from ..automaton import Automaton
from .format import Carry, Format

__all__ = ["generate_promela", "FORMAT"]


def _c(text: str) -> str:
    return text.replace("*/", "* /")


def _s(text: str) -> str:
    """An event name inside printf's string."""
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("%", "%%")


def generate_promela(aut: Automaton, proc: str | None = None, tag: str = "") -> str:
    """The Promela text; ``proc`` names a (non-active) proctype instead of the one active
    process, and ``tag`` goes into every printed event (``E <tag> <event>``) — several
    automata in one model, one compilation (tests/test_promela.py)."""
    n = aut.n_states
    prog = aut.progress
    if prog is None:
        p_states = set(aut.marked)
        p_events: set[str] = set()
    else:
        p_states, p_events = set(prog.states), set(prog.events)
    head = f"proctype {proc}() {{" if proc else "active proctype A() {"
    lines = [f"/* {_c(aut.name or 'automaton')}: written by des-auv (Promela, one process) */",
             "", head]
    mark = f"E {tag} " if tag else "E "
    if aut.initial_states.size == 0 or n == 0:
        lines += ["  end_empty: false", "}"]
        return "\n".join(lines) + "\n"
    q0 = int(aut.initial_states[0])
    order = [q0, *[q for q in range(n) if q != q0]]
    succ: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for s, e, d in zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(), strict=True):
        succ[s].append((e, d))
    marked = aut.marked_mask
    hop = 0
    hops: list[str] = []
    for q in order:
        name = aut.states[q]
        labels = [f"S_{q}:"]
        if marked[q]:
            labels.insert(0, f"end_{q}:")
        if name in p_states:
            labels.insert(0, f"progress_{q}:")
        lines.append(f"  /* {_c(name)} */")
        if not succ[q]:
            lines.append(f"  {' '.join(labels)} false;")
            continue
        lines.append(f"  {' '.join(labels)}")
        lines.append("  if")
        for e, d in succ[q]:
            ev = aut.events[e]
            target = f"S_{d}"
            if ev in p_events:  # pass a progress location on the way
                target = f"H_{hop}"
                # a real statement: SPIN folds a bare goto (and its labels) away
                hops.append(f"  progress_h{hop}: H_{hop}: skip; goto S_{d};")
                hop += 1
            lines.append(f'  :: printf("{mark}{_s(ev)}\\n"); goto {target}')
        lines.append("  fi;")
    lines += hops
    lines.append("}")
    return "\n".join(lines) + "\n"


FORMAT = Format("promela", "Promela for SPIN (write only: spin -a, pan -l / invalid end "
                           "states)", (".pml", ".promela"),
                frozenset({Carry.PROGRESS, Carry.STATE_ORDER, Carry.NAME,
                           Carry.UNUSED_EVENTS}),
                None, generate_promela,
                note="Promela is written for SPIN and is not read back")
