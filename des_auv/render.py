"""Automaton diagrams through Graphviz, in the conventions of the field.

Marked states are double circles; an arrow from nowhere enters the initial state;
controllable events are solid arrows with a tick at the tail (as in TCT and Supremica
drawings), uncontrollable ones dashed; a legend says so.  States show their label
(``S4`` / ``holding-distance``) and events their display label (``Σ12``).  A witness —
a livelock's lasso, the blocking states with their strings, a given cycle — can be drawn
in colour, and for a closed loop the plant events the supervisor disables can be shown
greyed.  DOT is produced here; the ``dot`` program turns it into SVG, PNG or PDF.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .automaton import Automaton
from .errors import DesError, UsageError

__all__ = ["Highlight", "to_dot", "render", "highlight_from", "disabled_events",
           "MAX_STATES"]

MAX_STATES = 300
HIGHLIGHT = "#d62728"
GREY = "#a0a0a0"


@dataclass
class Highlight:
    """What to draw in colour: transition ids and state indices, with a caption."""

    transitions: set[int] = field(default_factory=set)
    states: set[int] = field(default_factory=set)
    caption: str = ""


def _esc(s: str) -> str:
    return s.replace("\\", "\\\\").replace('"', '\\"')


def _q(s: str) -> str:
    return '"' + _esc(s) + '"'


def _transition_id(aut: Automaton, src: int, ev: int) -> int:
    lo, hi = int(aut.indptr[src]), int(aut.indptr[src + 1])
    j = int(np.searchsorted(aut.ev[lo:hi], ev))
    return lo + j


def _path_ids(aut: Automaton, start: int, events: Sequence[int]) -> tuple[list[int], list[int]]:
    ids, states = [], [start]
    q = start
    for e in events:
        t = _transition_id(aut, q, e)
        ids.append(t)
        q = int(aut.dst[t])
        states.append(q)
    return ids, states


def highlight_from(aut: Automaton, spec: str, progress: Iterable[str] | None = None
                   ) -> Highlight:
    """``livelock`` (the first livelock's lasso), ``livelock=N``, ``blocking``, or
    ``cycle=e1,e2,…`` (a cycle with those events, and a shortest way to it)."""
    from .check import check

    kind, _, arg = spec.partition("=")
    if kind == "livelock":
        rep = check(aut, progress)
        lv = rep.livelock.livelocks
        if not lv:
            raise DesError(f"{aut.name}: no livelock to highlight")
        n = int(arg) if arg else 1
        if not 1 <= n <= len(lv):
            raise UsageError(f"--highlight livelock={n}: there are {len(lv)} livelocks")
        lasso = lv[n - 1]
        pre_ids, pre_states = _path_ids(aut, aut.initial_index, lasso.prefix)
        cyc_ids, cyc_states = _path_ids(aut, lasso.cycle.states[0], lasso.cycle.events)
        pre_names = [aut.events[e] for e in lasso.prefix]
        cyc_names = [aut.events[e] for e in lasso.cycle.events]
        cap = f"livelock {n}: {_fmt(aut, pre_names)} · ({_fmt(aut, cyc_names)})^ω"
        return Highlight(set(pre_ids) | set(cyc_ids), set(cyc_states), cap)
    if kind == "blocking":
        rep = check(aut, progress)
        if not rep.blocking:
            raise DesError(f"{aut.name}: no blocking state to highlight")
        hl = Highlight(caption=f"{rep.blocking_count} blocking state(s)")
        for w in rep.blocking:
            ids, _ = _path_ids(aut, aut.initial_index, [aut.event_index(e) for e in w.path])
            hl.transitions.update(ids)
            hl.states.add(aut.state_index(w.state))
        return hl
    if kind == "cycle":
        want = [x.strip() for x in arg.split(",") if x.strip()]
        unknown = [e for e in want if e not in set(aut.events)]
        if unknown or not want:
            raise UsageError(f"--highlight cycle=…: {unknown or 'no events'} "
                             f"{'are not events of ' + aut.name if unknown else 'given'}")
        from .algorithms.cycles import elementary_cycles
        from .algorithms.reach import reachable_mask, shortest_paths

        wi = [aut.event_index(e) for e in want]
        enum = elementary_cycles(aut, node_mask=reachable_mask(aut), max_cycles=None,
                                 budget=1_000_000, max_length=len(wi))
        paths = shortest_paths(aut)
        for c in enum.cycles:
            for r in range(len(c.states)):
                rc = c.rotated_to(c.states[r])
                cyc_ids, cyc_states = _path_ids(aut, rc.states[0], wi)
                if len(cyc_states) == len(wi) + 1 and cyc_states[-1] == rc.states[0] and \
                        all(int(aut.ev[t]) == e for t, e in zip(cyc_ids, wi, strict=True)) \
                        and paths.reachable(rc.states[0]):
                    pre = paths.event_path(rc.states[0])
                    pre_ids, _ = _path_ids(aut, aut.initial_index, pre)
                    return Highlight(set(pre_ids) | set(cyc_ids), set(cyc_states),
                                     f"cycle ({_fmt(aut, want)})^ω after "
                                     f"{_fmt(aut, [aut.events[e] for e in pre])}")
        raise DesError(f"{aut.name}: no reachable cycle with the events {','.join(want)}")
    raise UsageError(f"--highlight takes livelock, livelock=N, blocking or cycle=E1,E2,…; "
                     f"not {spec!r}")


def _fmt(aut: Automaton, names: Sequence[str]) -> str:
    return " ".join(aut.event(n).label or n for n in names) or "ε"


def disabled_events(plant: Automaton, loop: Automaton) -> dict[int, list[int]]:
    """For each closed-loop state, the plant events its plant state allows and the loop
    does not: what the supervisor disables there (plant event indices)."""
    from .algorithms.compose import component_states

    _, digits = component_states(loop)
    out: dict[int, list[int]] = {}
    lev = {e: i for i, e in enumerate(loop.events)}
    for q in range(loop.n_states):
        g = int(digits[q, 0])
        here = {loop.events[e] for e, _ in loop.successors(q)}
        off = [e for e, _ in plant.successors(g) if plant.events[e] in lev
               and plant.events[e] not in here]
        if off:
            out[q] = off
    return out


def to_dot(aut: Automaton, highlight: Highlight | None = None,
           disabled: dict[int, list[int]] | None = None, plant: Automaton | None = None,
           max_states: int = MAX_STATES, title: str | None = None) -> str:
    """DOT text for ``aut``; refuses (DesError) beyond ``max_states`` states."""
    if aut.n_states > max_states:
        raise DesError(f"{aut.name}: {aut.n_states} states is more than a legible diagram "
                       f"holds (limit {max_states}); raise it with --max-states, or draw the "
                       f"SCC condensation with --condense")
    hl = highlight or Highlight()
    lines = [f"digraph {_q(aut.name or 'automaton')} {{",
             '  rankdir=LR; nodesep=0.35; ranksep=0.5;',
             f'  node [shape={"ellipse" if any(aut.state_labels) else "circle"}, '
             'fontname="Helvetica", fontsize=11, margin=0.04];',
             '  edge [fontname="Helvetica", fontsize=10, arrowsize=0.7];']
    cap = title or aut.name
    if hl.caption:
        cap = f"{cap} — {hl.caption}"
    lines.append(f"  labelloc=t; label={_q(cap)}; fontname=\"Helvetica\";")
    lines.append('  __entry [shape=point, width=0.05, label=""];')
    for q, name in enumerate(aut.states):
        label = aut.state_labels[q]
        text = _esc(name) if not label or label == name else f"{_esc(name)}\\n{_esc(label)}"
        attrs = [f'label="{text}"']
        if aut.marked_mask[q]:
            attrs.append("peripheries=2")  # double circle (ellipse) for a marked state
        if q in hl.states:
            attrs += [f'color="{HIGHLIGHT}"', "penwidth=2.2", f'fontcolor="{HIGHLIGHT}"']
        lines.append(f"  s{q} [{', '.join(attrs)}];")
    lines.append(f"  __entry -> s{aut.initial_index};")
    # Parallel events of one kind between two states share an arrow.
    groups: dict[tuple[int, int, bool, bool], list[int]] = {}
    for t, (s, e, d) in enumerate(zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(),
                                      strict=True)):
        key = (s, d, bool(aut.controllable_mask[e]), t in hl.transitions)
        groups.setdefault(key, []).append(e)
    for (s, d, ctrl, lit), evs in groups.items():
        attrs = [f"label={_q(', '.join(aut.event_label(e) for e in evs))}"]
        if ctrl:
            attrs += ["dir=both", "arrowtail=tee"]
        else:
            attrs.append("style=dashed")
        if lit:
            attrs += [f'color="{HIGHLIGHT}"', f'fontcolor="{HIGHLIGHT}"', "penwidth=2.2"]
        lines.append(f"  s{s} -> s{d} [{', '.join(attrs)}];")
    if disabled and plant is not None:
        for q, evs in disabled.items():
            for e in evs:
                lines.append(f'  off{q}_{e} [shape=point, width=0.04, color="{GREY}"];')
                lines.append(f"  s{q} -> off{q}_{e} [label={_q(plant.event_label(e))}, "
                             f'color="{GREY}", fontcolor="{GREY}", style=dotted, '
                             f"arrowhead=tee];")
    lines += [
        "  subgraph cluster_legend {",
        '    label="legend"; fontsize=10; color="#cccccc"; style=rounded;',
        '    node [shape=plaintext, fontsize=9, width=0.1, height=0.1, label=""];',
        "    la -> lb [label=\"controllable\", dir=both, arrowtail=tee, fontsize=9];",
        "    lc -> ld [label=\"uncontrollable\", style=dashed, fontsize=9];",
    ]
    if disabled:
        lines.append(f'    le -> lf [label="disabled by the supervisor", style=dotted, '
                     f'color="{GREY}", fontcolor="{GREY}", arrowhead=tee, fontsize=9];')
    lines += ["  }", "}"]
    return "\n".join(lines) + "\n"


def condensation(aut: Automaton) -> Automaton:
    """The SCC condensation: one state per strongly connected component."""
    from .algorithms.cycles import strongly_connected_components

    comps = strongly_connected_components(aut)
    label = np.empty(aut.n_states, dtype=np.int64)
    for i, c in enumerate(comps):
        label[c] = i
    names = [f"C{i}" for i in range(len(comps))]
    labels = [f"{c.size} state(s): {aut.states[int(c[0])]}" + (" …" if c.size > 1 else "")
              for c in comps]
    from .automaton import Event, State

    # One arrow per pair of components, and (to stay deterministic) per source and event.
    pairs: set[tuple[int, int]] = set()
    by_event: dict[tuple[int, str], tuple[str, str, str]] = {}
    events: dict[str, Event] = {}
    for s, e, d in zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(), strict=True):
        a, b = int(label[s]), int(label[d])
        ev = aut.event_objects[e]
        if a == b or (a, b) in pairs or (a, ev.name) in by_event:
            continue
        pairs.add((a, b))
        events.setdefault(ev.name, ev)
        by_event[(a, ev.name)] = (names[a], ev.name, names[b])
    marked = sorted({names[int(label[q])] for q in np.flatnonzero(aut.marked_mask).tolist()})
    return Automaton([State(n, lb) for n, lb in zip(names, labels, strict=True)],
                     list(events.values()), list(by_event.values()),
                     names[int(label[aut.initial_index])], marked,
                     name=f"{aut.name} (SCC condensation)")


def render(dot_text: str, out: str | Path) -> None:
    """Write DOT text as ``out`` (.dot, .svg, .png or .pdf, by extension)."""
    p = Path(out)
    fmt = p.suffix.lower().lstrip(".")
    if fmt == "dot":
        p.write_text(dot_text, encoding="utf-8")
        return
    if fmt not in ("svg", "png", "pdf"):
        raise UsageError(f"{out}: render writes .svg, .png, .pdf or .dot, not "
                         f"{p.suffix or '(no extension)'!r}")
    exe = shutil.which("dot")
    if exe is None:
        raise DesError(f"rendering {p.suffix} needs Graphviz's dot program: apt-get install "
                       f"graphviz (or write .dot)")
    proc = subprocess.run([exe, f"-T{fmt}", "-o", str(p)], input=dot_text.encode("utf-8"),
                          capture_output=True)
    if proc.returncode != 0:
        raise RuntimeError(f"dot failed: {proc.stderr.decode(errors='replace').strip()}")
