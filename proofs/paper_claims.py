"""The paper's claims about its automata, stated and checked with des-auv.

Run: ``python proofs/paper_claims.py [--out DIR]`` (``make demo`` does, with out/).
Each claim is a statement about specs/G.yaml, Gc.yaml or F.yaml, the check that
decides it, and the witness.  With ``--out`` the full check reports (text and JSON)
of the three automata are written there too.  Exit 0 when every claim holds.

Source: Xu & Feng, "An AUV Fuzzy Obstacle Avoidance Method under Event Feedback
Supervision", OCEANS 2009, §III–§IV.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import des_auv  # noqa: E402
from des_auv.report import format_check, format_string, format_verify  # noqa: E402

SPECS = ROOT / "specs"
PAPER_CYCLE = ["s12", "s24", "s41"]


@dataclass
class Claim:
    source: str
    statement: str
    check: Callable[[], tuple[bool, str]]


def _load(name: str) -> des_auv.Automaton:
    return des_auv.load(SPECS / f"{name}.yaml")


def _paper_lasso(rep: des_auv.CheckReport) -> dict[str, object] | None:
    for lv in rep.to_json()["livelocks"]:
        if lv["cycle"] == PAPER_CYCLE:
            return lv  # type: ignore[no-any-return]
    return None


def textbook_G_is_fine() -> tuple[bool, str]:
    G = _load("G").with_changes(progress=None)
    rep = des_auv.check(G)
    ok = (not rep.unreachable and rep.blocking_count == 0 and rep.deadlock_count == 0
          and _paper_lasso(rep) is None)
    return ok, (f"all {rep.reachable} states reachable, {rep.blocking_count} blocking, "
                f"{rep.deadlock_count} deadlocks; with marked S1 counted as progress the "
                f"cycle Σ12 Σ24 Σ41 is invisible ({rep.livelock.excluded_cycles} cycles "
                f"through S1 not counted)")


def G_has_the_endless_cycle() -> tuple[bool, str]:
    G = _load("G")
    rep = des_auv.check(G)
    lv = _paper_lasso(rep)
    if lv is None:
        return False, "the cycle Σ12 Σ24 Σ41 was not reported"
    return (lv["prefix"] == [] and lv["states"] == ["S1", "S2", "S4", "S1"]
            and lv["through_marked"] is True), (
        f"lasso {format_string(G, lv['prefix'])} · ({format_string(G, lv['cycle'])})^ω "
        f"over {' → '.join(lv['states'])}, through marked S1")


def G_cycle_breakable_only_by_s41() -> tuple[bool, str]:
    G = _load("G")
    lv = _paper_lasso(des_auv.check(G))
    ctrl = [e for e in PAPER_CYCLE if G.event(e).controllable]
    return (lv is not None and lv["uncontrollable"] is False and ctrl == ["s41"],
            f"controllable on the cycle: {format_string(G, ctrl)} — the only event a "
            f"disabling supervisor could withhold")


def all_uncontrollable_G_unbreakable() -> tuple[bool, str]:
    G = _load("G")
    events = [des_auv.Event(e.name, controllable=False, label=e.label)
              for e in G.event_objects]
    lv = _paper_lasso(des_auv.check(G.with_changes(events=events)))
    return (lv is not None and lv["uncontrollable"] is True,
            "with Σc = ∅ the cycle is made of uncontrollable events only: no supervisor "
            "that only disables events can break it")


def Gc_alone_keeps_the_cycle() -> tuple[bool, str]:
    Gc = _load("Gc")
    lv = _paper_lasso(des_auv.check(Gc))
    return lv is not None, ("Gc without M still runs (Σ12 Σ24 Σ41)^ω: the added states "
                            "S0, S9 help only when M orders them")


def F_is_well_formed() -> tuple[bool, str]:
    F = _load("F")
    rep = des_auv.check(F)
    cycles = [[F.events[e] for e in lk.cycle.events] for lk in rep.livelock.livelocks]
    # F alone may plan and fail for ever (X2 ⇄ X3 on σm23 σm32): M's budget bounds it,
    # which interventions_bounded proves on the closed loop, not F by itself
    only_retry = all(set(c) == {"sm23", "sm32"} for c in cycles)
    return (not rep.unreachable and rep.blocking_count == 0 and rep.deadlock_count == 0
            and only_retry), (
        "X1 → X2 → X3 → X4 → X1, X1 → X3, X3 → X2 (no path), X2/X3 → X5 (surface and report): "
        "reachable, nonblocking, deadlock-free; its one non-progress cycle, plan-fail-reverse "
        "(σm23 σm32), is bounded by M's budget on the closed loop")


def M_breaks_the_cycle() -> tuple[bool, str]:
    M = des_auv.load_supervisor(SPECS / "M.yaml")
    rep = des_auv.verify(_load("Gc"), M)
    held = [n for n, p in rep.properties.items() if p.holds]
    return rep.ok, (f"M/Gc ({rep.subject.n_states} states): " + ", ".join(held) + " hold")


def G_alone_is_unbounded() -> tuple[bool, str]:
    rep = des_auv.verify(_load("G"), pattern=PAPER_CYCLE, bound=2)
    p = rep.properties["livelock_bounded"]
    return (not p.holds and list(p.witness) == PAPER_CYCLE * 3,
            f"livelock_bounded fails with {format_string(_load('G'), p.witness)}")


CLAIMS = [
    Claim("§III", "G passes the textbook tests: nonblocking, deadlock-free, and blind to "
          "the endless cycle", textbook_G_is_fine),
    Claim("§IV", "G can repeat S1 → S2 → S4 → S1 for ever: the string (Σ12 Σ24 Σ41)^ω",
          G_has_the_endless_cycle),
    Claim("§IV", "under our partition Σ41 is the cycle's only controllable event",
          G_cycle_breakable_only_by_s41),
    Claim("§IV", "if every event is uncontrollable, disabling cannot break the cycle",
          all_uncontrollable_G_unbreakable),
    Claim("§IV", "Gc alone keeps the cycle; it takes the supervisor M to break it",
          Gc_alone_keeps_the_cycle),
    Claim("§IV", "F (Fig. 7) is reachable, nonblocking and deadlock-free", F_is_well_formed),
    Claim("§IV", "G alone repeats the cycle k+1 = 3 times with no one to stop it",
          G_alone_is_unbounded),
    Claim("§IV", "M = (F, φ) on Gc is admissible, nonblocking, deadlock-free, bounds the "
          "cycle at k = 2, resets correctly and bounds its own interventions",
          M_breaks_the_cycle),
]


def write_reports(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name in ("G", "Gc", "F"):
        a = _load(name)
        rep = des_auv.check(a)
        (out / f"{name}.check.txt").write_text(format_check(rep, f"specs/{name}.yaml"))
        (out / f"{name}.check.json").write_text(
            json.dumps(rep.to_json(), ensure_ascii=False, indent=2) + "\n")
    M = des_auv.load_supervisor(SPECS / "M.yaml")
    ver = des_auv.verify(_load("Gc"), M)
    (out / "M_on_Gc.verify.txt").write_text(format_verify(ver))
    (out / "M_on_Gc.verify.json").write_text(
        json.dumps(ver.to_json(), ensure_ascii=False, indent=2) + "\n")
    des_auv.save(ver.subject, out / "M_on_Gc.loop.yaml")
    alone = des_auv.verify(_load("G"), pattern=PAPER_CYCLE, bound=2)
    (out / "G_alone.verify.txt").write_text(format_verify(alone))
    write_diagrams(out, ver.subject)


def write_diagrams(out: Path, loop: des_auv.Automaton) -> None:
    """G, Gc, F and the closed loop as SVG and PNG; G with its livelock highlighted."""
    from des_auv.algorithms.cycles import condensation
    from des_auv.highlight import highlight_from
    from des_auv.render import render, to_dot
    from des_auv.supervisor import disabled_events

    G, Gc = _load("G"), _load("Gc")
    dots = {
        "G": to_dot(G),
        "G_livelock": to_dot(G, highlight_from(G, "cycle=" + ",".join(PAPER_CYCLE))),
        "Gc": to_dot(Gc),
        "F": to_dot(_load("F")),
        # the loop has too many states for a legible diagram: its SCC condensation
        "M_on_Gc.loop": (to_dot(loop, disabled=disabled_events(Gc, loop), plant=Gc)
                         if loop.n_states <= 300 else to_dot(condensation(loop))),
    }
    for name, dot in dots.items():
        (out / f"{name}.dot").write_text(dot)
        for ext in ("svg", "png"):
            render(dot, out / f"{name}.{ext}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, help="also write the check reports here")
    args = ap.parse_args()
    failed = 0
    lines = []
    for c in CLAIMS:
        holds, witness = c.check()
        failed += not holds
        lines.append(f"[{'holds' if holds else 'FAILS'}] {c.source} {c.statement}\n"
                     f"        {witness}")
    summary = "\n".join(lines) + f"\n\n{len(CLAIMS) - failed} of {len(CLAIMS)} claims hold\n"
    sys.stdout.write(summary)
    if args.out:
        write_reports(args.out)
        (args.out / "claims.txt").write_text(summary)
        sys.stdout.write(f"reports written to {args.out}/: "
                         + ", ".join(sorted(p.name for p in args.out.iterdir())) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
