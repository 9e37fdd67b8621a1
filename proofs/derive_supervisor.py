"""The paper's M, derived: from Gc, the progress declaration and the livelock pattern,
synthesise a livelock-free supervisor, reduce it, and set it beside the hand-made M.

Run: ``python proofs/derive_supervisor.py [--bound K]``.  docs/supervisor.md quotes it.

* plant: Gc (specs/Gc.yaml); specification: "the cycle Σ12 Σ24 Σ41 repeats at most k
  times in a row" (M.yaml's ``livelock``); progress: Gc's declared Σg, and SR — "surface
  and report", M's declared safe end — as a state where a run may rest.
* two derivations: (a) a supervisor that only *disables* (Ramadge–Wonham), which must
  break every non-progress cycle it can and may leave cycles of uncontrollable events
  (reported, tolerated); (b) one that may also *force* its orders — the events Gc adds to
  G (reverse, plan, hand over, surface), as M does by event feedback.
* each is reduced (Su & Wonham) and compared with M's closed loop seen on Gc's events:
  sizes, what it enables where, language inclusion both ways with the shortest
  counterexample, and M's own non-progress cycles.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import des_auv  # noqa: E402
from des_auv import Automaton, Progress  # noqa: E402
from des_auv.algorithms.patterns import pattern_spec  # noqa: E402
from des_auv.report import format_string  # noqa: E402

PATTERN = ["s12", "s24", "s41"]


def enabled_table(plant: Automaton, sup: Automaton, limit: int = 12) -> list[str]:
    """Per state of a reduced supervisor: the controllable events it enables, and the
    uncontrollable ones it preempts (by forcing), as labels."""
    rows = []
    for q in range(min(sup.n_states, limit)):
        on = {sup.events[e] for e, _ in sup.successors(q)}
        ctrl = [plant.event_label(plant.event_index(e)) for e in plant.events
                if e in on and plant.event(e).controllable]
        rows.append(f"   {sup.states[q]}: enables {', '.join(ctrl) or 'nothing'}")
    if sup.n_states > limit:
        rows.append(f"   … {sup.n_states - limit} more")
    return rows


def lasso(aut: Automaton, x: des_auv.algorithms.cycles.Livelock) -> str:
    pre = [aut.events[e] for e in x.prefix]
    cyc = [aut.events[e] for e in x.cycle.events]
    return f"{format_string(aut, pre)} ({format_string(aut, cyc)})^ω"


def compare(plant: Automaton, seen: Automaton, loop: Automaton, title: str) -> list[str]:
    out = []
    for marked in (False, True):
        which = "marked" if marked else "generated"
        a = des_auv.language_included(seen, loop, marked=marked)
        b = des_auv.language_included(loop, seen, marked=marked)
        out.append(f"   {which}: L(M/Gc) ⊆ L({title}): {a.holds}"
                   + ("" if a else f" — shortest counterexample "
                      f"{format_string(plant, a.counterexample or ())}"))
        out.append(f"   {which}: L({title}) ⊆ L(M/Gc): {b.holds}"
                   + ("" if b else f" — shortest counterexample "
                      f"{format_string(plant, b.counterexample or ())}"))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bound", type=int, default=2)
    k = ap.parse_args().bound
    Gc = des_auv.load(ROOT / "specs" / "Gc.yaml")
    G = des_auv.load(ROOT / "specs" / "G.yaml")
    M = des_auv.load_supervisor(ROOT / "specs" / "M.yaml")
    declared = Gc.progress or Progress()
    progress = Progress(events=declared.events, states=declared.states | {"SR"})
    orders = [e.name for e in Gc.event_objects if e.name not in G.events and e.controllable]
    spec = pattern_spec(Gc.event_objects, PATTERN, k)
    print(f"plant Gc ({Gc.n_states} states); specification: (Σ12 Σ24 Σ41) at most {k} "
          f"times in a row; progress: "
          f"{', '.join(sorted(progress.events) + sorted(progress.states))}")
    print(f"M's orders (events Gc adds to G): {format_string(Gc, orders)}\n")

    mloop = des_auv.closed_loop(Gc, M)
    seen = des_auv.project(mloop, Gc.events, name="P(M/Gc)")
    rests = frozenset(q for q in mloop.states if q.split(".")[0] in progress.states)
    m_live = des_auv.livelocks(mloop, Progress(events=progress.events, states=rests),
                               max_cycles=50)
    print(f"## M (F: {M.automaton.n_states} states; closed loop {mloop.n_states} states, "
          f"{seen.n_states} seen on Gc's events)")
    for x in M.automaton.states:
        ctrl = [Gc.event_label(Gc.event_index(e)) for e in sorted(M.control[x],
                                                                  key=Gc.events.index)]
        print(f"   {x}: enables {', '.join(ctrl) or 'nothing'}")
    breakable = [x for x in m_live.livelocks if not x.uncontrollable]
    forced_only = [x for x in m_live.livelocks if x.uncontrollable]
    print(f"   non-progress regions of M/Gc: {len(m_live.regions)}")
    def length(x: des_auv.algorithms.cycles.Livelock) -> int:
        return len(x.prefix) + len(x.cycle.events)

    if breakable:
        print(f"   a non-progress cycle with a controllable event in it: "
              f"{lasso(mloop, min(breakable, key=length))}")
    if forced_only:
        print(f"   one of uncontrollable events only: "
              f"{lasso(mloop, min(forced_only, key=length))}")
    print()

    for title, forcible in (("disabling only", []), ("forcing M's orders", orders)):
        res = des_auv.synthesize_live(Gc, spec, progress, forcible=forcible)
        print(f"## derived, {title}")
        print(f"   {res.reason}")
        for x in res.unbreakable[:4]:
            print(f"   tolerated (no supervisor can break it): "
                  f"{format_string(Gc, x.prefix)} ({format_string(Gc, x.cycle)})^ω")
        if res.empty:
            print()
            continue
        red = des_auv.reduction_report(Gc, res.supervisor)
        print(f"   reduced: {red.reason}")
        print(*enabled_table(Gc, red.supervisor), sep="\n")
        # as a supervisor it restricts what happens, not what is marked: the closed loop
        # marks what Gc marks (the derived supervisor's own marking is its acceptance)
        r = red.supervisor
        unmarking = Automaton(r.states, r.event_objects, r.transitions, r.initial, r.states,
                              name=r.name)
        loop = des_auv.parallel(Gc, unmarking, name="derived")
        print(*compare(Gc, seen, loop, "derived"), sep="\n")
        print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
