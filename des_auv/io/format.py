"""What a file format is, declared once by the module that reads and writes it.

Each io module ends with ``FORMAT = Format(...)``: its name, extensions, what it can
carry of an automaton (:class:`Carry`), its parser and generator, and how to recognise
its text on standard input.  :mod:`des_auv.io` builds the registry from these
declarations; ``des-auv convert`` says what the target cannot carry from the same
declaration (networkx's ``readwrite`` modules each own their format in the same way).
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from ..automaton import Automaton
from ..errors import DesError

__all__ = ["Carry", "Format", "Components", "pick_component"]

# A multi-automaton file (a Waters module, a CIF file): name -> (kind, automaton).
Components = dict[str, tuple[str, Automaton]]


class Carry(enum.Enum):
    """Something an automaton may hold that a format may be unable to write."""

    NAME = "the name"
    STATE_LABELS = "state labels"
    EVENT_LABELS = "event labels and reasons"
    PROGRESS = "progress declarations"
    OBSERVABILITY = "observability"
    STATE_ORDER = "the order of the states"
    NO_INITIAL = "an automaton without an initial state"
    NONDETERMINISM = "nondeterministic transitions (two on one event from one state)"
    INITIAL_STATES = "several initial states"
    UNUSED_EVENTS = "events that no transition uses"

    def present_in(self, aut: Automaton) -> bool:
        """Whether ``aut`` has something of this kind (that a format could lose)."""
        if self is Carry.NAME:
            return bool(aut.name)
        if self is Carry.STATE_LABELS:
            return any(lb is not None for lb in aut.state_labels)
        if self is Carry.EVENT_LABELS:
            return any(e.label or e.reason for e in aut.event_objects)
        if self is Carry.PROGRESS:
            return aut.progress is not None
        if self is Carry.OBSERVABILITY:
            return any(not e.observable for e in aut.event_objects)
        if self is Carry.STATE_ORDER:
            return bool(aut.initial_states.size) and int(aut.initial_states[0]) > 0
        if self is Carry.NONDETERMINISM:
            return not aut.deterministic and _two_targets(aut)
        if self is Carry.INITIAL_STATES:
            return aut.initial_states.size > 1
        if self is Carry.UNUSED_EVENTS:
            return aut.n_events > 0 and len(set(aut.ev.tolist())) < aut.n_events
        return aut.initial_states.size == 0 and aut.n_states > 0  # NO_INITIAL


@dataclass(frozen=True)
class Format:
    """A file format: how to recognise, read and write it, and what it carries."""

    name: str
    description: str
    extensions: tuple[str, ...]
    carries: frozenset[Carry]
    parse: Callable[[str, str], Automaton | Components] | None = None
    generate: Callable[[Automaton], str] | None = None
    sniff: Callable[[str], bool] | None = None
    read_bytes: Callable[[bytes, str], Automaton] | None = None  # a fast path from bytes
    text_limit: int | None = None  # the largest text it parses (bytes)
    # How a thing it cannot carry natively survives anyway (said instead of "lost").
    kept_otherwise: Mapping[Carry, str] = field(default_factory=dict)
    note: str = ""  # said whenever the format is written (e.g. "not read back")

    @property
    def readable(self) -> bool:
        return self.parse is not None

    @property
    def writable(self) -> bool:
        return self.generate is not None

    def refusal(self, aut: Automaton) -> str | None:
        """Why this format cannot hold ``aut`` at all (its behaviour would change), or
        None.  Losing a label is a note; losing a transition or the initial state is a
        refusal."""
        for c in _REFUSED:
            if c not in self.carries and c.present_in(aut):
                return f"{self.description} cannot hold {c.value}"
        return None

    def lost(self, aut: Automaton) -> list[str]:
        """What of ``aut`` this format cannot carry, in words (empty: nothing is lost)."""
        out = []
        for c in Carry:
            if c in _REFUSED:
                continue  # refused, not lost (see refusal)
            if c in self.carries or not c.present_in(aut):
                continue
            how = self.kept_otherwise.get(c)
            out.append(c.value + (f" ({how})" if how else ""))
        return out


# Losing these would change what the automaton does: a format that cannot carry them
# refuses the automaton instead of writing something else.
_REFUSED = (Carry.NONDETERMINISM, Carry.INITIAL_STATES, Carry.NO_INITIAL)


def _two_targets(aut: Automaton) -> bool:
    import numpy as np

    key = aut.src.astype(np.int64) * max(aut.n_events, 1) + aut.ev
    return bool((key[1:] == key[:-1]).any())


def pick_component(comps: Components, path: str, component: str | None) -> Automaton:
    """One automaton of a multi-automaton file: the named one, or the only one."""
    if component is None:
        if len(comps) > 1:
            raise DesError(f"{path}: the file holds {len(comps)} components "
                           f"({', '.join(comps)}); name one as {path}#{next(iter(comps))}")
        return next(iter(comps.values()))[1]
    if component not in comps:
        raise DesError(f"{path}: no component {component!r} (components: "
                       f"{', '.join(comps)})")
    return comps[component][1]
