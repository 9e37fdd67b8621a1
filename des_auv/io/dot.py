"""Graphviz DOT, written in the conventions of the field (write only: DOT is a drawing,
not a model, and is not read back).

Marked states are double circles; an arrow from nowhere enters the initial state;
controllable events are solid arrows with a tick at the tail (as in TCT and Supremica
drawings), uncontrollable ones dashed; a legend says so.  States show their label
(``S4`` / ``holding-distance``) and events their display label (``Σ12``).  A
:class:`Highlight` (built from a check's witnesses by :mod:`des_auv.highlight`) draws
transitions and states in colour, and for a closed loop the plant events the supervisor
disables can be drawn greyed.  Every name is escaped: quotes, backslashes and control
characters (which Graphviz refuses) are written visibly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..automaton import Automaton
from ..errors import DesError
from .format import Carry, Format

__all__ = ["Highlight", "generate_dot", "MAX_STATES", "HIGHLIGHT", "GREY", "FORMAT"]

MAX_STATES = 300
HIGHLIGHT = "#d62728"
GREY = "#a0a0a0"


@dataclass
class Highlight:
    """What to draw in colour: transition ids and state indices, with a caption."""

    transitions: set[int] = field(default_factory=set)
    states: set[int] = field(default_factory=set)
    caption: str = ""


_SPECIAL = re.compile(r'["\\\x00-\x1f\x7f]')


def escape(s: str) -> str:
    """Text for inside a DOT string: quotes and backslashes escaped, control characters
    (Graphviz refuses NUL and mangles the rest) shown as ``\\u0000``-style codes."""
    if not _SPECIAL.search(s):
        return s
    out = []
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 32 or ord(ch) == 127:
            out.append(f"\\\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return "".join(out)


def _q(s: str) -> str:
    return '"' + escape(s) + '"'


def generate_dot(aut: Automaton, highlight: Highlight | None = None,
                 disabled: dict[int, list[int]] | None = None, plant: Automaton | None = None,
                 max_states: int = MAX_STATES, title: str | None = None,
                 ids: str | None = None) -> str:
    """DOT text for ``aut``; refuses (DesError) beyond ``max_states`` states.

    ``ids``: a prefix P for ids in the drawing (SVG element ids, for a page's script):
    state q is ``Ps<q>``, the arrow of the events of one kind from s to d
    ``Pe<s>_<d>_<1 controllable, 0 not>``.

    >>> from des_auv import Automaton
    >>> print(generate_dot(Automaton(["p"], ["x"], [("p", "x", "p")], "p", ["p"]))
    ...       .splitlines()[0])
    digraph "automaton" {
    """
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
    state_labels = aut.state_labels
    for q, name in enumerate(aut.states):
        label = state_labels[q]
        text = escape(name) if not label or label == name else \
            f"{escape(name)}\\n{escape(label)}"
        attrs = [f'label="{text}"']
        if aut.marked_mask[q]:
            attrs.append("peripheries=2")  # double circle (ellipse) for a marked state
        if q in hl.states:
            attrs += [f'color="{HIGHLIGHT}"', "penwidth=2.2", f'fontcolor="{HIGHLIGHT}"']
        if ids is not None:
            attrs.append(f'id="{escape(ids)}s{q}"')
        lines.append(f"  s{q} [{', '.join(attrs)}];")
    for k, q in enumerate(aut.initial_states.tolist()):
        if k:
            lines.append(f'  __entry{k} [shape=point, width=0.05, label=""];')
        lines.append(f"  __entry{k or ''} -> s{q};")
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
        if ids is not None:
            attrs.append(f'id="{escape(ids)}e{s}_{d}_{int(ctrl)}"')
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


def _generate(aut: Automaton) -> str:
    return generate_dot(aut, max_states=1 << 30)


# DOT draws everything it is given but is never read back.
FORMAT = Format("dot", "Graphviz DOT (write only; see des-auv render)", (".dot",),
                frozenset({Carry.NAME, Carry.STATE_LABELS, Carry.STATE_ORDER,
                           Carry.NO_INITIAL}), None, _generate,
                note="DOT is a drawing and is not read back")
