"""Compare every .gen file under a folder as des-auv and libFAUDES read it.

    python tools/survey_gen.py DIR [--json OUT] [--list]

For each file: libFAUDES (``faudes.System(path)``, the ``pip install faudes`` oracle) and
``des_auv.load`` read it; the two readings are compared on

* states (names; an anonymous state by its index, as des-auv names it),
* events, each with its controllability and observability,
* transitions (as name triples), initial and marked states,
* languages: when both are deterministic, Lm and L are compared by libFAUDES's
  ``LanguageEquality`` on des-auv's reading converted back (by names); when not, the
  structures above being equal makes the languages equal.

A file libFAUDES cannot read is "skipped by libFAUDES"; one it reads and des-auv refuses
is "refused" (with des-auv's message); one both read with any difference is "differs"
(with the first differences).  The counts go in docs/formats.md.  The oracle is a test
dependency only; this tool is not part of the package.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import des_auv  # noqa: E402


def _faudes_reading(g: Any) -> dict[str, Any]:
    states, events, ctrl, trans, init, marked = g.ToLists()
    named = {s for s in states if isinstance(s, str)}

    def name(s: Any) -> str:
        if isinstance(s, str):
            return s
        nm = str(s)
        while nm in named:
            nm = "#" + nm
        return nm

    unobs = set()
    for e in g.Alphabet():
        if not g.Observable(e):
            unobs.add(g.EventName(e))
    return {"states": {name(s) for s in states},
            "events": {(e, e in set(ctrl), e not in unobs) for e in events},
            "transitions": {(name(a), e, name(b)) for a, e, b in trans},
            "initial": {name(s) for s in init}, "marked": {name(s) for s in marked},
            "deterministic": bool(g.IsDeterministic())}


def _our_reading(a: des_auv.Automaton) -> dict[str, Any]:
    return {"states": set(a.states),
            "events": {(e.name, e.controllable, e.observable) for e in a.event_objects},
            "transitions": set(a.transitions), "initial": set(a.initial_names),
            "marked": set(a.marked), "deterministic": a.deterministic}


def _to_faudes(a: des_auv.Automaton) -> Any:
    """des-auv's reading as a libFAUDES generator (states renamed s0, s1 …: languages
    do not depend on state names, and ours for anonymous states are not symbols)."""
    import faudes

    g = faudes.System()
    for e in a.event_objects:
        (g.InsControllableEvent if e.controllable else g.InsUncontrollableEvent)(e.name)
    for i in range(a.n_states):
        g.InsState(f"s{i}")
    for i in a.initial_states.tolist():
        g.SetInitState(f"s{i}")
    for i in range(a.n_states):
        if a.marked_mask[i]:
            g.SetMarkedState(f"s{i}")
    for s, e, d in zip(a.src.tolist(), a.ev.tolist(), a.dst.tolist(), strict=True):
        g.SetTransition(f"s{s}", a.events[e], f"s{d}")
    return g


def compare(path: Path) -> dict[str, Any]:
    """One file: {"status": "same" | "differs" | "refused" | "skipped", …}."""
    import faudes

    try:
        g = faudes.System(str(path))
    except Exception as exc:  # noqa: BLE001 - libFAUDES refuses the file
        return {"status": "skipped", "why": str(exc).strip().splitlines()[0][:200]}
    try:
        a = des_auv.load(path)
    except des_auv.DesError as exc:
        return {"status": "refused", "why": str(exc)}
    theirs, ours = _faudes_reading(g), _our_reading(a)
    diffs = []
    for key in ("states", "events", "transitions", "initial", "marked"):
        if theirs[key] != ours[key]:
            only_f = sorted(map(str, theirs[key] - ours[key]))[:3]
            only_d = sorted(map(str, ours[key] - theirs[key]))[:3]
            diffs.append(f"{key}: libFAUDES only {only_f}, des-auv only {only_d}")
    if not diffs and theirs["deterministic"] and ours["deterministic"]:
        h = _to_faudes(a)
        if not faudes.LanguageEquality(g, h):
            diffs.append("marked languages differ")
        g2, h2 = faudes.System(g), faudes.System(h)
        faudes.PrefixClosure(g2)
        faudes.PrefixClosure(h2)
        if not faudes.LanguageEquality(g2, h2):
            diffs.append("generated languages differ")
    if theirs["deterministic"] != ours["deterministic"]:
        diffs.append(f"deterministic: libFAUDES {theirs['deterministic']}, des-auv "
                     f"{ours['deterministic']}")
    return {"status": "differs", "diffs": diffs} if diffs else {"status": "same"}


def survey(folder: Path) -> dict[str, dict[str, Any]]:
    return {str(p.relative_to(folder)): compare(p) for p in sorted(folder.rglob("*.gen"))}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("--json", type=Path, help="write every file's result here")
    ap.add_argument("--list", action="store_true", help="list the files that differ or "
                                                        "are refused")
    args = ap.parse_args(argv)
    res = survey(args.folder)
    counts = Counter(r["status"] for r in res.values())
    read_by_faudes = len(res) - counts["skipped"]
    same = counts["same"]
    print(f"{len(res)} .gen files; libFAUDES reads {read_by_faudes}; des-auv reads "
          f"{same + counts['differs']} of those, {same} with no difference "
          f"({100 * same / max(read_by_faudes, 1):.1f} %); differs {counts['differs']}, "
          f"refused {counts['refused']}")
    if args.list:
        for f, r in res.items():
            if r["status"] in ("differs", "refused"):
                print(f"  {r['status']:8} {f}: {r.get('why') or '; '.join(r['diffs'])}")
    if args.json:
        args.json.write_text(json.dumps(res, indent=1) + "\n")
    return 0 if counts["differs"] == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
