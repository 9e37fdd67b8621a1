"""The command line for a *set* of components: ``des-auv check --symbolic|--compositional``
and ``des-auv synth --symbolic`` on several files or a Waters module of many
components — the product is never built (des_auv.symbolic, des_auv.algorithms.modular).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from typing import Any

from .automaton import Automaton
from .errors import UsageError

__all__ = ["add_check_options", "add_synth_options", "check_components", "synth_components",
           "engine_requested"]

EXIT_OK, EXIT_FAIL = 0, 1
SHOWN = 8  # component states and string events shown in text output before "…"
# the kinds that are specifications: Waters's SPEC and SUPERVISOR (a supervisor must be
# controllable like a specification), CIF's requirements
SPEC_KINDS = ("SPEC", "SPECIFICATION", "SUPERVISOR", "REQUIREMENT")


def add_check_options(g: Any) -> None:
    # in the one "options" block, as every command's options are (docs/conventions.md)
    engine = g.add_mutually_exclusive_group()
    engine.add_argument("--symbolic", action="store_true",
                        help="nonblocking of the product of every component, and the "
                             "specifications' controllability, on BDDs, without building it")
    engine.add_argument("--compositional", action="store_true",
                        help="nonblocking of the product by conflict-preserving "
                             "abstraction (Flordal & Malik), with a counterexample string")
    _engine_options(g)
    g.add_argument("--count-blocking", action="store_true",
                   help="with --symbolic: count the blocking states even when a deadlock "
                        "already settles the verdict")


def add_synth_options(g: Any) -> None:
    g.add_argument("--symbolic", action="store_true",
                   help="supcon of every plant component under every specification "
                        "component (a module's kinds; --spec files), on BDDs")
    g.add_argument("--spec", dest="spec_files", action="append", default=[],
                   metavar="FILE", help="with --symbolic: this file's components are "
                                        "specifications (repeatable)")
    _engine_options(g)


def _engine_options(g: Any) -> None:
    g.add_argument("--order", choices=("force", "given"), default="force",
                   help="with --symbolic: the components' variable order (FORCE heuristic, "
                        "or as given; default force)")
    g.add_argument("--backend", choices=("cudd", "autoref"),
                   help="with --symbolic: the BDD package (default: CUDD when installed)")


def engine_requested(args: argparse.Namespace) -> bool:
    return bool(getattr(args, "symbolic", False) or getattr(args, "compositional", False))


# what the command line reads a file argument with: (automaton, label, kind) per
# component (des_auv.cli.load_kinded_models, which names the files in its errors)
Loader = Callable[[str], list[tuple[Automaton, str, str]]]


def _components(load: Loader, files: Sequence[str], spec_files: Sequence[str] = ()
                ) -> tuple[list[Automaton], list[Automaton], list[str]]:
    """Plants and specifications of the given files (a module's PROPERTY components are
    left out, said in the notes)."""
    plants: list[Automaton] = []
    specs: list[Automaton] = []
    notes: list[str] = []
    for path, as_spec in [(f, False) for f in files] + [(f, True) for f in spec_files]:
        for aut, label, kind in load(path):
            kind = kind.upper()
            if kind == "PROPERTY":
                notes.append(f"{label}: a property, left out of the product")
            elif as_spec or kind in SPEC_KINDS:
                specs.append(aut)
            else:
                plants.append(aut)
    return plants, specs, notes


def _state_text(names: Sequence[str], comps: Sequence[Automaton]) -> str:
    shown = [f"{a.name}={s}" for a, s in zip(comps, names, strict=True)][:SHOWN]
    more = f", … ({len(names) - SHOWN} more)" if len(names) > SHOWN else ""
    return ", ".join(shown) + more


def _string_text(events: Sequence[str]) -> str:
    if not events:
        return "ε (the initial state)"
    if len(events) <= 2 * SHOWN:
        return " ".join(events)
    return (" ".join(events[:SHOWN]) + f" … ({len(events) - 2 * SHOWN} more) … "
            + " ".join(events[-SHOWN:]))


def check_components(args: argparse.Namespace, load: Loader) -> int:
    from .algorithms.modular import modular_nonblocking
    from .symbolic import symbolic_nonblocking

    plants, specs, notes = _components(load, args.file)
    comps = plants + specs
    if not comps:
        raise UsageError("no components to check")
    if args.symbolic:
        from .symbolic import symbolic_controllable

        v = symbolic_nonblocking(comps, order=args.order, backend=args.backend,
                                 count_blocking=args.count_blocking)
        v.notes = notes + v.notes
        # with specifications among the components: are they controllable, too?
        ctrl = symbolic_controllable(plants, specs, order=args.order, backend=args.backend) \
            if specs and plants else None
        holds = v.holds and (ctrl is None or ctrl.holds)
        if args.json:
            got = {"files": list(args.file), **v.to_json()}
            if ctrl is not None:
                got["controllable"] = ctrl.to_json()
            sys.stdout.write(json.dumps(got, indent=2) + "\n")
        else:
            head = (f"des-auv check --symbolic: {len(comps)} components "
                    f"({v.backend}, {v.order} order), {v.reachable:,} reachable states "
                    f"in {v.seconds:.2f} s")
            lines = [head]
            if v.holds:
                lines.append("  nonblocking: holds — every reachable state can reach a "
                             "marked state")
            else:
                counted = (f"{v.blocking:,} blocking states" if v.blocking is not None
                           else "blocking states not counted")
                lines.append(f"  nonblocking: FAILS — {counted}, {v.deadlocks:,} of the "
                             "reachable states deadlock")
                lines.append(f"    reached by: {_string_text(v.witness or [])}")
                lines.append(f"    state: {_state_text(v.state or [], comps)}")
            if ctrl is not None and ctrl.holds:
                lines.append(f"  controllable: holds — the {len(specs)} specifications "
                             f"never refuse an uncontrollable event the {len(plants)} plants "
                             "enable")
            elif ctrl is not None:
                lines.append(f"  controllable: FAILS — after the string below the plants "
                             f"enable {ctrl.event}, a specification refuses it")
                lines.append(f"    reached by: {_string_text(ctrl.witness or [])}")
                lines.append(f"    state: {_state_text(ctrl.state or [], plants + specs)}")
            lines += [f"  note: {n}" for n in v.notes]
            sys.stdout.write("\n".join(lines) + "\n")
        return EXIT_OK if holds else EXIT_FAIL
    import time

    t0 = time.perf_counter()
    r = modular_nonblocking(comps)
    seconds = time.perf_counter() - t0
    if args.json:
        out: dict[str, Any] = {"files": list(args.file), "property": "nonblocking",
                               "engine": "compositional", "components": len(comps),
                               **r.to_json(), "seconds": round(seconds, 3)}
        out["notes"] = notes + r.notes
        out["steps"] = len(r.steps)
        sys.stdout.write(json.dumps(out, indent=2) + "\n")
    else:
        lines = [f"des-auv check --compositional: {len(comps)} components, "
                 f"{len(r.steps)} abstraction steps, largest intermediate {r.largest:,} "
                 f"states, {seconds:.2f} s"]
        if r.holds:
            lines.append("  nonblocking: holds")
        else:
            lines.append("  nonblocking: FAILS — a blocking state of the product is "
                         "reached by")
            lines.append(f"    {_string_text(list(r.witness or ()))}")
        lines += [f"  note: {n}" for n in notes + r.notes]
        sys.stdout.write("\n".join(lines) + "\n")
    return EXIT_OK if r.holds else EXIT_FAIL


def synth_components(args: argparse.Namespace, files: Sequence[str], load: Loader) -> int:
    from .io import save
    from .symbolic import symbolic_supcon

    plants, specs, notes = _components(load, files, args.spec_files)
    if not plants:
        raise UsageError("synth --symbolic needs at least one plant component")
    if not specs:
        raise UsageError("synth --symbolic needs specification components: a module's "
                         "SPEC components, or files given with --spec")
    res = symbolic_supcon(plants, specs, order=args.order, backend=args.backend)
    res.notes = notes + res.notes
    if args.output:
        if res.supervisor is None:
            raise UsageError(f"the supervisor has {res.states:,} states: too many to write "
                             "explicitly (its counts are printed)")
        if args.output == "-":
            from .io.spec import generate_spec

            sys.stdout.write(generate_spec(res.supervisor))
        else:
            save(res.supervisor, args.output)
    if args.json:
        sys.stdout.write(json.dumps({"plants": len(plants), "specifications": len(specs),
                                     **res.to_json(), "output": args.output}, indent=2)
                         + "\n")
    elif args.output != "-":
        lines = [f"des-auv synth --symbolic: {len(plants)} plants, {len(specs)} "
                 f"specifications ({res.backend}, {res.order} order), {res.seconds:.2f} s",
                 f"  product: {res.product_reachable:,} reachable states"]
        if res.empty:
            lines.append("  supcon: EMPTY — no supervisor keeps the initial state "
                         "controllable and nonblocking")
        else:
            lines.append(f"  supcon: {res.states:,} states after {res.iterations} "
                         "fixed-point iterations"
                         + (f", {res.transitions:,} transitions" if res.transitions
                            is not None else ""))
        if args.output:
            lines.append(f"  written to {args.output}")
        lines += [f"  note: {n}" for n in res.notes]
        sys.stdout.write("\n".join(lines) + "\n")
    return EXIT_FAIL if res.empty else EXIT_OK
