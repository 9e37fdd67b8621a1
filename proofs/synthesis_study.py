"""Synthesis on the paper's automata: supcon of G and Gc for "the cycle Σ12 Σ24 Σ41
repeats at most k times in a row", under the declared partition and with every event of
G uncontrollable; then M's closed loop against the supervisor synthesised on Gc.

Run: ``python proofs/synthesis_study.py [--bound K]``.  docs/supervisor.md quotes it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import des_auv  # noqa: E402
from des_auv.algorithms.control import make_uncontrollable  # noqa: E402
from des_auv.algorithms.patterns import pattern_spec  # noqa: E402
from des_auv.report import format_string  # noqa: E402

PATTERN = ["s12", "s24", "s41"]


def withheld(plant: des_auv.Automaton, sup: des_auv.Automaton) -> list[str]:
    """Where the supervisor withholds a plant event: 'S4 after Σ12 Σ24 Σ41 …: Σ41'."""
    out = []
    paths = des_auv.algorithms.reach.shortest_paths(sup)
    for q in range(sup.n_states):
        g = plant.state_index(sup.states[q].split(".")[0])
        allowed = {sup.events[e] for e, _ in sup.successors(q)}
        for e, _ in plant.successors(g):
            if plant.events[e] not in allowed:
                out.append(f"{plant.states[g]} after {format_string(plant, paths.names(q))}: "
                           f"withholds {format_string(plant, [plant.events[e]])}")
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bound", type=int, default=2)
    k = ap.parse_args().bound
    G = des_auv.load(ROOT / "specs" / "G.yaml")
    Gc = des_auv.load(ROOT / "specs" / "Gc.yaml")
    cases = [("G", G), ("G, every event uncontrollable", make_uncontrollable(G, G.events)),
             ("Gc", Gc), ("Gc, every event of G uncontrollable",
                          make_uncontrollable(Gc, G.events))]
    print(f"specification: (Σ12 Σ24 Σ41) repeats at most {k} times in a row\n")
    for title, plant in cases:
        spec = pattern_spec(plant.event_objects, PATTERN, k)
        syn = des_auv.synthesize(plant, spec)
        print(f"## {title}")
        print(f"   {syn.reason}")
        for cause, n in sorted(syn.removed.items()):
            print(f"   removed {n} state(s): {cause}")
        if not syn.empty:
            for line in withheld(plant, syn.supervisor)[:6]:
                print(f"   {line}")
        print()
    M = des_auv.load_supervisor(ROOT / "specs" / "M.yaml")
    loop = des_auv.closed_loop(Gc, M)
    seen = des_auv.project(loop, Gc.events, name="P(M/Gc)")
    sup = des_auv.supcon(Gc, pattern_spec(Gc.event_objects, PATTERN, k))
    print(f"## M's closed loop ({loop.n_states} states; {seen.n_states} seen on Gc's events) "
          f"against supcon on Gc ({sup.n_states} states)")
    for marked in (True, False):
        which = "marked" if marked else "generated"
        a = des_auv.language_included(seen, sup, marked=marked)
        b = des_auv.language_included(sup, seen, marked=marked)
        print(f"   {which}: L(M/Gc) ⊆ L(supcon): {a.holds}"
              + ("" if a else f" — counterexample {format_string(Gc, a.counterexample or ())}"))
        print(f"   {which}: L(supcon) ⊆ L(M/Gc): {b.holds}"
              + ("" if b else f" — counterexample {format_string(Gc, b.counterexample or ())}"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
