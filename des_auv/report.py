"""Human-readable reports of analysis results (the CLI's default output)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .algorithms.control import Synthesis
from .algorithms.reach import Witness
from .automaton import Automaton
from .check import CheckReport
from .verify import VerifyReport

__all__ = ["format_check", "format_verify", "format_string", "event_text", "format_synth",
           "format_info", "info_dict"]

LIST_LIMIT = 10


def event_text(aut: Automaton, name: str) -> str:
    """An event as displayed: its label (Σ12) when it has one, else its id."""
    return aut.event(name).label or name


def format_string(aut: Automaton, names: Sequence[str]) -> str:
    return " ".join(event_text(aut, n) for n in names) if names else "ε"


def _names(items: Sequence[str], limit: int = LIST_LIMIT) -> str:
    shown = ", ".join(items[:limit])
    return shown + (f", … ({len(items) - limit} more)" if len(items) > limit else "")


def format_check(rep: CheckReport, source: str | None = None) -> str:
    a = rep.automaton
    lv = rep.livelock
    n_ctrl = len(a.controllable)
    lines = [
        f"des-auv check: {a.name}" + (f" ({source})" if source else ""),
        f"  {a.n_states} states, {a.n_events} events ({n_ctrl} controllable, "
        f"{a.n_events - n_ctrl} uncontrollable), {a.n_transitions} transitions",
        f"  initial {_names(a.initial_names) if a.initial_names else 'none'}; marked "
        + (_names(sorted(a.marked)) if a.marked else "none"),
    ]
    if rep.progress is None:
        prog = "visiting a marked state (nothing declared)"
    else:
        parts = []
        if rep.progress.events:
            parts.append("events " + _names([event_text(a, e) for e in
                                             sorted(rep.progress.events)]))
        if rep.progress.states:
            parts.append("states " + _names(sorted(rep.progress.states)))
        prog = "; ".join(parts) if parts else "nothing counts as progress"
        prog += f" ({lv.progress_source})"
    lines.append(f"  progress: {prog}")
    lines.append("")

    def row(key: str, verdict: str) -> None:
        lines.append(f"  {key:<14}{verdict}")

    if rep.unreachable:
        row("reachable", f"{rep.reachable} of {a.n_states}; unreachable: "
            + _names(rep.unreachable))
    else:
        row("reachable", f"all {a.n_states} states")
    if a.deterministic:
        row("deterministic", "yes")
    else:
        from .automaton import nondeterminism

        row("deterministic", f"no: {nondeterminism(a)}")
    if a.is_empty:
        row("language", "empty: no initial state")
    def witnesses(key: str, count: int, found: Sequence[Witness], fail: str,
                  fine: str) -> None:
        if not count:
            row(key, fine)
            return
        row(key, f"FAIL: {count} {fail}")
        for w in found[:LIST_LIMIT]:
            lines.append(f"      {w.state}  after {format_string(a, w.path)}")
        if count > LIST_LIMIT:
            lines.append(f"      … {count - LIST_LIMIT} more (see --json)")

    witnesses("blocking", rep.blocking_count, rep.blocking,
              "reachable state(s) cannot reach a marked state",
              "none: every reachable state can reach a marked state")
    witnesses("deadlocks", rep.deadlock_count, rep.deadlocks,
              "unmarked state(s) with no event enabled", "none")
    if rep.sccs:
        row("SCCs", f"{len(rep.sccs)} non-trivial (reachable)")
        for comp in rep.sccs[:LIST_LIMIT]:
            lines.append("      {" + _names(comp, 20) + "}")
    else:
        row("SCCs", "none non-trivial: the reachable part is acyclic")
    if lv.found:
        enum = ("all elementary non-progress cycles listed" if lv.complete
                else f"enumeration stopped at {lv.bound}")
        row("livelocks", f"FAIL: {len(lv.livelocks)} cycle(s) can repeat for ever without "
            f"progress, in {len(lv.regions)} region(s); {enum}")
        for i, lk in enumerate(lv.livelocks[:LIST_LIMIT * 2], 1):
            j = lk.to_json(a)
            cyc = format_string(a, j["cycle"])  # type: ignore[arg-type]
            pre = format_string(a, j["prefix"])  # type: ignore[arg-type]
            states = " → ".join(j["states"])  # type: ignore[arg-type]
            notes = []
            if lk.through_marked:
                notes.append("passes a marked state")
            if lk.uncontrollable:
                notes.append("all uncontrollable: no disabling supervisor can break it")
            extra = f"  [{'; '.join(notes)}]" if notes else ""
            lines.append(f"   {i:>3}. {pre} · ({cyc})^ω   {states}{extra}")
        if len(lv.livelocks) > LIST_LIMIT * 2:
            lines.append(f"      … {len(lv.livelocks) - LIST_LIMIT * 2} more (see --json)")
    else:
        row("livelocks", "none: every reachable cycle makes progress")
    if lv.excluded_cycles or not lv.excluded_complete:
        why = "pass a marked state" if rep.progress is None else "make declared progress"
        more = "" if lv.excluded_complete else f" at least (enumeration stopped at " \
                                               f"{lv.excluded_bound})"
        lines.append(f"  {'':<14}not counted: {lv.excluded_cycles}{more} cycle(s) that {why}")
    lines.append("")
    if rep.ok:
        lines.append("verdict: OK (no blocking, no deadlock, no livelock)")
    else:
        lines.append("verdict: FAILS (" + ", ".join(rep.failures) + ")")
    return "\n".join(lines) + "\n"


def format_verify(rep: VerifyReport) -> str:
    a = rep.subject
    what = "closed loop" if rep.supervised else "plant alone"
    lines = [f"des-auv verify: {a.name} ({what}: {a.n_states} states, "
             f"{a.n_transitions} transitions)", ""]
    w = max((len(n) for n in rep.properties), default=16) + 2
    for name, p in rep.properties.items():
        if p.holds:
            lines.append(f"  {name:<{w}}holds" + (f": {p.detail}" if p.detail else ""))
        else:
            lines.append(f"  {name:<{w}}FAILS: {p.detail}")
            lines.append(f"  {'':<{w}}witness: {_witness_text(a, p.witness)}"
                         + (f"  (reaches {p.state})" if p.state else ""))
    lines.append("")
    failed = [n for n, p in rep.properties.items() if not p.holds]
    lines.append("verdict: OK (all properties hold)" if not failed
                 else "verdict: FAILS (" + ", ".join(failed) + ")")
    return "\n".join(lines) + "\n"


def _witness_text(aut: Automaton, names: Sequence[str]) -> str:
    known = set(aut.events)
    return " ".join(event_text(aut, n) if n in known else n for n in names) or "ε"


def format_synth(plant: Automaton, spec: Automaton, syn: Synthesis, output: str | None) -> str:
    lines = [f"supcon({plant.name}, {spec.name}): {syn.reason}"]
    lines += [f"  note: {n}" for n in syn.notes]
    for cause, n in sorted(syn.removed.items()):
        lines.append(f"  removed {n} state(s): {cause}")
    if output:
        lines.append(f"  written to {output}")
    return "\n".join(lines) + "\n"


def info_dict(aut: Automaton, kind: str = "") -> dict[str, object]:
    """``des-auv info --json``: sizes, partition, initial and marked states (linear in
    the alphabet and the states)."""
    events = aut.event_objects
    ctrl = aut.controllable_mask.tolist()
    out: dict[str, object] = {
        "name": aut.name, "states": aut.n_states, "events": aut.n_events,
        "transitions": aut.n_transitions, "deterministic": aut.deterministic,
        "initial": aut.initial_names,
        "marked": [aut.states[i] for i in np.flatnonzero(aut.marked_mask).tolist()]
        if aut.n_states <= 10000 else int(aut.marked_mask.sum()),
        "controllable": [e.name for e, c in zip(events, ctrl, strict=True) if c],
        "uncontrollable": [e.name for e, c in zip(events, ctrl, strict=True) if not c],
        "unobservable": [e.name for e in events if not e.observable],
        "progress": None if aut.progress is None else {
            "events": sorted(aut.progress.events), "states": sorted(aut.progress.states)},
    }
    if kind:
        out["kind"] = kind
    return out


def format_info(aut: Automaton, kind: str = "") -> str:
    info = info_dict(aut, kind)
    labels = {e.name: e.label for e in aut.event_objects if e.label}

    def names(xs: object, events: bool = False) -> str:
        seq = list(xs) if isinstance(xs, list) else []
        shown = [labels.get(x, x) if events else x for x in seq[:30]]
        return (", ".join(shown) + (f", … ({len(seq) - 30} more)" if len(seq) > 30 else "")
                ) or "none"

    marked = info["marked"]
    head = f"{aut.name}: " + (f"{kind.lower()}, " if kind else "")
    lines = [f"{head}{aut.n_states} states, {aut.n_events} events, "
             f"{aut.n_transitions} transitions"
             + ("" if aut.deterministic else ", nondeterministic"),
             f"  initial         {names(info['initial'])}",
             f"  marked          {names(marked) if isinstance(marked, list) else marked}",
             f"  controllable    {names(info['controllable'], True)}",
             f"  uncontrollable  {names(info['uncontrollable'], True)}"]
    if info["unobservable"]:
        lines.append(f"  unobservable    {names(info['unobservable'], True)}")
    if aut.progress is not None:
        p = aut.progress
        lines.append("  progress        " + (", ".join(sorted(p.events) + sorted(p.states))
                                             or "nothing (declared)"))
    return "\n".join(lines) + "\n"
