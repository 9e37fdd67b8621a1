"""The ``des-auv`` command line: a thin shell over the library.

Each command registers itself the way a plugin does — a function that adds a subparser
with a ``handler`` — so the built-in ``check``, ``verify``, ``synth``, ``render``,
``convert`` and ``info`` and the commands other packages contribute (entry point group
``des_auv.commands``; ``sim`` adds ``simulate``, ``scenarios``, ``campaign``) are built and
dispatched alike.  Reports are written by :mod:`des_auv.report`.

Exit codes (ESCET's convention, :class:`des_auv.shell.Exit`, docs/conventions.md): 0 the
property holds, 1 a property fails, 2 bad input or usage (one line ``error: FILE:LINE:
…``, never a traceback), 3 internal error, 130 interrupted.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from . import _accel, shell
from .algorithms.cycles import DEFAULT_MAX_CYCLES
from .automaton import Automaton, require_deterministic
from .check import DEFAULT_WITNESSES, check
from .errors import DesError, InformationLostWarning, UsageError
from .io import load as _load
from .io import load_components, save
from .version import __version__

Exit = shell.Exit
EXIT_OK, EXIT_FAIL, EXIT_USAGE, EXIT_INTERNAL = Exit.OK, Exit.FAIL, Exit.USAGE, Exit.INTERNAL
RAW = argparse.RawDescriptionHelpFormatter
# a pattern repeated K times is a detector of K·L states, composed with the loop: past this
# the verification would not end in any useful time (or memory)
MAX_BOUND = 10_000
MAX_LISTED = 10**9  # witnesses, cycles, states: any count that fits in memory


_json, _names, _output = shell.print_json, shell.names, shell.output_file


# --------------------------------------------------------------------------- check
def _register_check(sub: Any) -> None:
    c = sub.add_parser(
        "check", help="reachability, blocking, deadlock, SCCs and livelocks, with witnesses",
        description="Check an automaton: unreachable, blocking and deadlock states, "
                    "strongly connected components and livelocks (non-progress cycles), "
                    "each with a witness string.",
        epilog="example: des-auv check specs/G.yaml --json\n"
               "         des-auv check specs/G.yaml --progress s41   # Σ41 counts as progress\n"
               "         des-auv check --compositional phil1000.wmod  # 2,000 components",
        formatter_class=RAW)
    c.add_argument("file", nargs="+",
                   help="automaton file (.yaml .yml .json .gen .wmod .fsm .ads .cif "
                        ".xml; FILE.wmod#component; '-' for standard input); several, or "
                        "a module of several components, with --symbolic/--compositional")
    c.add_argument("--progress", metavar="NAMES",
                   help="comma-separated events and/or states that count as progress "
                        "(overrides the spec; an empty string means nothing does)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.add_argument("--max-witnesses", type=shell.integer(0, MAX_LISTED),
                   default=DEFAULT_WITNESSES, metavar="N",
                   help=f"list at most N blocking/deadlock states (default {DEFAULT_WITNESSES})")
    c.add_argument("--max-cycles", type=shell.integer(0, MAX_LISTED),
                   default=DEFAULT_MAX_CYCLES, metavar="N",
                   help=f"stop enumerating elementary cycles after N (default "
                        f"{DEFAULT_MAX_CYCLES})")
    c.add_argument("--certificate", metavar="FILE",
                   help="also write the evidence of every verdict (JSON) for "
                        "proofs/checker.py")
    from .cli_components import add_check_options

    add_check_options(c)
    c.set_defaults(handler=_cmd_check)


def _cmd_check(args: argparse.Namespace) -> int:
    from .cli_components import check_components, engine_requested
    from .report import format_check

    if engine_requested(args):
        if args.certificate:
            raise UsageError("--certificate is written for the explicit check only")
        return check_components(args, load_kinded_models)
    if len(args.file) > 1:
        raise UsageError("check takes one automaton; for the product of several use "
                         "--symbolic or --compositional")
    args.file = args.file[0]
    _output(args.certificate)
    warming = None
    if args.file != "-" and os.path.isfile(args.file):
        warming = _accel.prepare(os.path.getsize(args.file))  # numba beside the read
    try:
        aut = load(args.file)
    finally:
        if warming is not None:
            warming.join()
    rep = check(aut, shell.progress(aut, args.progress), max_witnesses=args.max_witnesses,
                max_cycles=args.max_cycles)
    if args.certificate:
        from .certificate import check_certificate, write_certificate

        if args.file == "-":
            raise UsageError("--certificate names the checked file: read it from a file, "
                             "not standard input")
        write_certificate(check_certificate(rep, args.file), args.certificate)
    if args.json:
        _json(rep.to_json())
    else:
        sys.stdout.write(format_check(rep, args.file))
    return EXIT_OK if rep.ok else EXIT_FAIL


# --------------------------------------------------------------------------- verify
def _register_verify(sub: Any) -> None:
    v = sub.add_parser(
        "verify", help="verify a supervisor on its plant: admissible, nonblocking, "
                       "deadlock-free, livelock bounded, reset",
        description="Build the closed loop of a supervisor spec on its plant and verify it "
                    "property by property, each failure with a witness string.  Without "
                    "--supervisor, check the plant alone for --pattern repeated more than "
                    "--bound times.",
        epilog="example: des-auv verify specs/Gc.yaml --supervisor specs/M.yaml\n"
               "         des-auv verify specs/G.yaml --pattern s12,s24,s41 --bound 2 --json",
        formatter_class=RAW)
    v.add_argument("plant", help="the plant automaton (e.g. specs/Gc.yaml)")
    v.add_argument("--supervisor", metavar="SUP", help="supervisor spec (e.g. specs/M.yaml)")
    v.add_argument("--pattern", metavar="EVENTS", help="comma-separated event pattern")
    v.add_argument("--bound", type=shell.count(MAX_BOUND), metavar="K",
                   help=f"the pattern may repeat K times (1 to {MAX_BOUND})")
    v.add_argument("--json", action="store_true", help="print one JSON object")
    v.add_argument("--loop", metavar="OUT", help="also write the closed loop (any format)")
    v.add_argument("--certificate", metavar="FILE",
                   help="also write the evidence of every verdict (JSON) for "
                        "proofs/checker.py")
    v.add_argument("--maximal", metavar="SPEC",
                   help="also compare with supcon(plant, SPEC): does the loop allow "
                        "everything it allows?  SPEC is an automaton file, or 'livelock' "
                        "for the supervisor's livelock declaration (the pattern at most k "
                        "times in a row)")
    v.set_defaults(handler=_cmd_verify)


def _cmd_verify(args: argparse.Namespace) -> int:
    from .report import format_verify
    from .verify import verify

    _output(args.loop)
    _output(args.certificate)
    plant = load(args.plant)
    sup = load_supervisor(args.supervisor) if args.supervisor else None
    if args.certificate and sup is None:
        raise UsageError("--certificate needs --supervisor (for the plant alone: check "
                         "--certificate)")
    if sup is None and (args.pattern is None or args.bound is None):
        raise UsageError("verify without --supervisor needs --pattern and --bound")
    if args.bound is not None and args.bound < 1:
        raise UsageError("--bound must be at least 1")
    spec = None
    spec_desc: dict[str, Any] | None = None
    if args.maximal:
        if sup is None:
            raise UsageError("--maximal compares a supervisor with supcon: give --supervisor")
        if args.maximal == "livelock":
            from .algorithms.patterns import pattern_spec

            spec = pattern_spec(plant.event_objects, list(sup.livelock_pattern),
                                sup.livelock_bound, interleaved=sup.livelock_interleaved)
            spec_desc = {"pattern": list(sup.livelock_pattern), "bound": sup.livelock_bound}
            if sup.livelock_interleaved:
                spec_desc["interleaved"] = list(sup.livelock_interleaved)
        else:
            spec = load(args.maximal)
            spec_desc = {"file": args.maximal}
    _pattern_events(args.pattern, plant, args.plant)
    rep = verify(plant, sup, pattern=_names(args.pattern), bound=args.bound, maximal=spec)
    if args.loop:
        save(rep.subject, args.loop)
    if args.certificate and sup is not None:
        from .certificate import verify_certificate, write_certificate

        write_certificate(verify_certificate(rep, args.plant, args.supervisor, sup,
                                             spec_desc), args.certificate)
    if args.json:
        _json(rep.to_json())
    else:
        sys.stdout.write(format_verify(rep))
    return EXIT_OK if rep.ok else EXIT_FAIL


def _pattern_events(pattern: str | None, plant: Automaton, path: str) -> None:
    """--pattern names events of the plant (else exit 2, naming the flag and the file)."""
    if pattern is None:
        return
    names = _names(pattern) or []
    if not names:
        raise UsageError("--pattern: the pattern is empty")
    missing = [e for e in names if e not in plant.events]
    if missing:
        raise UsageError(f"--pattern: {', '.join(map(repr, missing))} "
                         f"{'is not an event' if len(missing) == 1 else 'are not events'} "
                         f"of {path}")


# --------------------------------------------------------------------------- synth
def _register_synth(sub: Any) -> None:
    y = sub.add_parser(
        "synth", help="supremal controllable nonblocking supervisor (supcon) of a plant and "
                      "a spec",
        description="Synthesise the supremal controllable nonblocking supervisor of PLANT "
                    "for the specification SPEC (a file, or --pattern/--bound for 'the "
                    "pattern repeats at most K times in a row') and write it to OUT.  "
                    "Controllability is the plant's.  --live: every closed-loop run passes "
                    "progress infinitely often (cycles no supervisor can break are "
                    "reported, as lassos); --complete: no deadlock either; --observable: "
                    "under partial observation.  Exit 1 when the supervisor is empty.",
        epilog="example: des-auv synth specs/G.yaml --pattern s12,s24,s41 --bound 2 "
               "-o out/sup.yaml",
        formatter_class=RAW)
    y.add_argument("plant", nargs="+", metavar="FILE",
                   help="PLANT and SPEC: the plant automaton, then the specification "
                        "automaton (with --symbolic: any number of component files or "
                        "modules)")
    y.add_argument("--pattern", metavar="EVENTS", help="comma-separated event pattern")
    y.add_argument("--bound", type=shell.count(MAX_BOUND), metavar="K",
                   help=f"the pattern may repeat K times (1 to {MAX_BOUND})")
    y.add_argument("-o", "--output", metavar="OUT", help="write the supervisor here (any "
                   "format by extension; '-' for YAML on stdout)")
    y.add_argument("--uncontrollable", metavar="EVENTS",
                   help="make these plant events uncontrollable first (comma-separated, or "
                        "'all'): supcon under another partition")
    y.add_argument("--certificate", metavar="FILE",
                   help="also write the evidence that the result is supcon (JSON) for "
                        "proofs/checker.py")
    kind = y.add_mutually_exclusive_group()
    kind.add_argument("--live", action="store_true",
                      help="a live supervisor: every closed-loop run passes progress "
                           "infinitely often (Büchi synthesis; SPEC optional)")
    kind.add_argument("--complete", action="store_true",
                      help="supremal controllable, complete and nonblocking (no deadlock)")
    kind.add_argument("--observable", metavar="EVENTS",
                      help="under partial observation: supremal controllable and normal, "
                           "observing only EVENTS (comma-separated; 'declared' for the "
                           "plant's observable attributes)")
    y.add_argument("--progress", metavar="NAMES",
                   help="with --live: progress events and/or states of the plant "
                        "(default: the plant's declared progress, else libFAUDES's "
                        "acceptance: plant and spec marked states)")
    y.add_argument("--forcible", metavar="EVENTS",
                   help="with --live: events the supervisor may force, preempting the "
                        "uncontrollable ones (the supervisor's orders)")
    y.add_argument("--strict", action="store_true",
                   help="with --live: a cycle no supervisor can break, once reachable "
                        "uncontrollably, leaves no supervisor (default: reported, tolerated)")
    y.add_argument("--json", action="store_true", help="print the outcome as JSON")
    from .cli_components import add_synth_options

    add_synth_options(y)
    y.set_defaults(handler=_cmd_synth)


def _cmd_synth(args: argparse.Namespace) -> int:
    from .algorithms.control import make_uncontrollable, synthesize
    from .algorithms.patterns import pattern_spec
    from .cli_components import synth_components
    from .io.spec import generate_spec
    from .report import format_synth

    _output(args.output)
    _output(args.certificate)
    if args.symbolic:
        if args.live or args.complete or args.observable or args.pattern or args.certificate:
            raise UsageError("--symbolic computes supcon: it does not take --live, "
                             "--complete, --observable, --pattern or --certificate")
        return synth_components(args, args.plant, load_kinded_models)
    if args.spec_files:
        raise UsageError("--spec goes with --symbolic (otherwise SPEC is the second file)")
    if len(args.plant) > 2:
        raise UsageError("synth takes PLANT and SPEC; for many components use --symbolic")
    args.plant, args.spec = args.plant[0], (args.plant[1] if len(args.plant) > 1 else None)
    plant = load(args.plant)
    made: list[str] = []
    if args.uncontrollable:
        made = (list(plant.events) if args.uncontrollable.strip() == "all"
                else _names(args.uncontrollable) or [])
        plant = make_uncontrollable(plant, made)
    desc: dict[str, Any]
    if args.spec is not None:
        spec = load(args.spec)
        desc = {"file": args.spec}
    elif args.pattern is not None and args.bound is not None:
        if args.bound < 1:
            raise UsageError("--bound must be at least 1")
        _pattern_events(args.pattern, plant, args.plant)
        pattern = _names(args.pattern) or []
        spec = pattern_spec(plant.event_objects, pattern, args.bound)
        desc = {"pattern": pattern, "bound": args.bound}
    elif args.live:
        spec = None
    else:
        raise UsageError("synth needs a SPEC file, or --pattern and --bound")
    if (args.progress or args.forcible or args.strict) and not args.live:
        raise UsageError("--progress, --forcible and --strict go with --live")
    if args.certificate and (args.live or args.complete or args.observable):
        raise UsageError("--certificate is written for supcon only")
    if args.live or args.complete or args.observable:
        return _synth_variant(args, plant, spec)
    assert spec is not None
    syn = synthesize(plant, spec)
    if args.certificate:
        from .certificate import synth_certificate, write_certificate

        write_certificate(synth_certificate(plant, syn, args.plant, desc, made),
                          args.certificate)
    if args.output == "-":
        sys.stdout.write(generate_spec(syn.supervisor))
    elif args.output:
        save(syn.supervisor, args.output)
    if args.json:
        _json({"empty": syn.empty, "reason": syn.reason, "states": syn.supervisor.n_states,
               "transitions": syn.supervisor.n_transitions, "explored": syn.product_states,
               "removed": syn.removed, "notes": syn.notes, "output": args.output})
    elif args.output != "-":
        sys.stdout.write(format_synth(plant, spec, syn, args.output))
    return EXIT_FAIL if syn.empty else EXIT_OK


def _write_result(aut: Any, output: str | None) -> None:
    from .io.spec import generate_spec

    if output == "-":
        sys.stdout.write(generate_spec(aut))
    elif output:
        save(aut, output)


def _synth_variant(args: argparse.Namespace, plant: Any, spec: Any) -> int:
    from .algorithms.observation import supcon_normal
    from .algorithms.omega import synthesize_complete, synthesize_live

    out: dict[str, Any]
    if args.live:
        res = synthesize_live(plant, spec, shell.progress(plant, args.progress),
                          forcible=_names(args.forcible) or [],
                          tolerate_unbreakable=not args.strict)
        result, empty = res.supervisor, res.empty
        out = {"kind": "live", **res.to_json(), "reason": res.reason}
        lines = [f"supcon_live({plant.name}{', ' + spec.name if spec else ''}): "
                 f"{res.reason}", f"  acceptance: {res.acceptance}"]
        lines += [f"  note: {n}" for n in res.notes]
        for x in res.unbreakable:
            lines.append(f"  cycle no supervisor can break: {x}")
    elif args.complete:
        cres = synthesize_complete(plant, spec)
        result, empty = cres.supervisor, cres.empty
        out = {"kind": "complete", "empty": empty, "reason": cres.reason,
               "states": result.n_states, "explored": cres.product_states,
               "notes": cres.notes}
        lines = [f"supcon_complete({plant.name}, {spec.name}): {cres.reason}"]
        lines += [f"  note: {n}" for n in cres.notes]
    else:
        obs = None if args.observable.strip() == "declared" else _names(args.observable)
        result = supcon_normal(plant, spec, obs)
        empty = result.n_states == 0
        seen = [e.name for e in plant.event_objects if e.observable] if obs is None else obs
        reason = ("the supervisor is empty: no controllable and normal sublanguage"
                  if empty else f"supervisor with {result.n_states} states")
        out = {"kind": "normal", "empty": empty, "reason": reason, "observable": seen,
               "states": result.n_states}
        lines = [f"supcon_normal({plant.name}, {spec.name}): {reason}",
                 f"  observed: {', '.join(seen) or 'nothing'}"]
    _write_result(result, args.output)
    out["output"] = args.output
    if args.json:
        _json(out)
    elif args.output != "-":
        if args.output:
            lines.append(f"  written to {args.output}")
        sys.stdout.write("\n".join(lines) + "\n")
    return EXIT_FAIL if empty else EXIT_OK


# --------------------------------------------------------------------------- reduce
def _register_reduce(sub: Any) -> None:
    r = sub.add_parser(
        "reduce", help="a smaller supervisor with the same closed loop (Su & Wonham)",
        description="Reduce SUPERVISOR (over the plant's alphabet, e.g. what synth wrote) "
                    "for PLANT: merge control-consistent states (Su & Wonham 2004).  Plant "
                    "first, as everywhere (libFAUDES's SupReduce(plant, supervisor)).  The "
                    "closed loop PLANT ‖ result is compared with PLANT ‖ SUPERVISOR "
                    "(marked and generated languages) before anything is written.  Given "
                    "in the order of the release before (SUPERVISOR PLANT) — a 'supervisor' "
                    "that allows everything the 'plant' does and more — the command refuses "
                    "and says so (--as-given reduces them as they are).",
        epilog="example: des-auv reduce specs/G.yaml /tmp/supG.yaml -o /tmp/red.yaml",
        formatter_class=RAW)
    r.add_argument("plant", help="the plant automaton")
    r.add_argument("supervisor", help="the supervisor automaton")
    r.add_argument("-o", "--output", metavar="OUT", help="write the reduced supervisor")
    r.add_argument("--as-given", action="store_true",
                   help="reduce even when the arguments look swapped (a supervisor that "
                        "restricts nothing the plant does)")
    r.add_argument("--json", action="store_true", help="print the outcome as JSON")
    r.set_defaults(handler=_cmd_reduce)


def _swapped(plant: Automaton, sup: Automaton) -> bool:
    """The arguments in the old order (SUPERVISOR PLANT): the 'supervisor' generates all
    the 'plant' generates and more, so it restricts nothing — while the 'plant' is a
    restriction of it, as a supervisor of it would be."""
    from .algorithms.language import language_included

    if set(plant.events) != set(sup.events):
        return False
    return bool(language_included(plant, sup, marked=False)) and not bool(
        language_included(sup, plant, marked=False))


def _cmd_reduce(args: argparse.Namespace) -> int:
    from .algorithms.compose import parallel
    from .algorithms.language import language_equal
    from .algorithms.reduction import reduction_report

    _output(args.output)
    plant, sup = load(args.plant), load(args.supervisor)
    require_deterministic(plant, "reduce a supervisor")
    require_deterministic(sup, "reduce a supervisor")
    if not args.as_given and _swapped(plant, sup):
        raise UsageError(f"reduce takes PLANT SUPERVISOR (plant first, as libFAUDES's "
                         f"SupReduce); {args.supervisor} allows everything {args.plant} "
                         f"does and more, so they look swapped: des-auv reduce "
                         f"{args.supervisor} {args.plant} (or --as-given)")
    red = reduction_report(plant, sup)
    a, b = parallel(plant, sup), parallel(plant, red.supervisor)
    same = language_equal(a, b)
    same_closed = language_equal(a, b, marked=False)
    if not (same and same_closed):  # a bug, not a user error
        raise AssertionError(f"reduction changed the closed loop: "
                             f"{same.counterexample or same_closed.counterexample}")
    _write_result(red.supervisor, args.output)
    cells = {f"r{i}": c for i, c in enumerate(red.cells)}
    if args.json:
        _json({"states": red.supervisor.n_states, "original_states": red.original_states,
               "closed_loop_unchanged": True, "cells": cells if len(cells) <= 200 else None,
               "output": args.output})
    elif args.output != "-":
        lines = [f"reduce({sup.name}) for {plant.name}: {red.reason}",
                 "  closed loop unchanged (marked and generated languages compared)"]
        for k, c in list(cells.items())[:20]:
            lines.append(f"  {k} = {{{', '.join(c[:8])}{', …' if len(c) > 8 else ''}}}")
        if len(cells) > 20:
            lines.append(f"  … {len(cells) - 20} more")
        if args.output:
            lines.append(f"  written to {args.output}")
        sys.stdout.write("\n".join(lines) + "\n")
    return EXIT_OK


# ------------------------------------------------------------------------- diagnose
def _register_diagnose(sub: Any) -> None:
    d = sub.add_parser(
        "diagnose", help="is a fault event diagnosable? (witness: two runs that look alike)",
        description="Decide whether every occurrence of a fault event of FILE is detected "
                    "after finitely many observations (Sampath et al. 1995; verifier of "
                    "Jiang et al. 2001).  Exit 1 with an ambiguous pair of runs when not.",
        epilog="example: des-auv diagnose tests/data/diagnosis/sonar_silent.yaml "
               "--fault sonar_fail",
        formatter_class=RAW)
    d.add_argument("file", help="the automaton")
    d.add_argument("--fault", metavar="EVENTS", required=True,
                   help="the fault event(s), comma-separated (one fault class)")
    d.add_argument("--observable", metavar="EVENTS",
                   help="the observable events (default: the events' attributes)")
    d.add_argument("--json", action="store_true", help="print the outcome as JSON")
    d.set_defaults(handler=_cmd_diagnose)


def _cmd_diagnose(args: argparse.Namespace) -> int:
    from .algorithms.diagnosis import diagnosability

    aut = load(args.file)
    res = diagnosability(aut, _names(args.fault) or [], _names(args.observable))
    if args.json:
        _json(res.to_json())
        return EXIT_OK if res.holds else EXIT_FAIL
    fault = ", ".join(res.fault)
    if res.holds:
        lines = [f"{aut.name}: the fault {fault} is diagnosable "
                 f"({res.verifier_states} verifier states)"]
    else:
        def lasso(x: tuple[tuple[str, ...], tuple[str, ...]]) -> str:
            return f"{' '.join(x[0]) or 'ε'} ({' '.join(x[1])})^ω"

        lines = [f"{aut.name}: the fault {fault} is NOT diagnosable — two runs look alike "
                 f"for ever:",
                 f"  faulty:   {lasso(res.faulty)}",
                 f"  normal:   {lasso(res.normal)}",
                 f"  observed: {lasso(res.observed)}"]
    lines += [f"  note: {n}" for n in res.notes]
    sys.stdout.write("\n".join(lines) + "\n")
    return EXIT_OK if res.holds else EXIT_FAIL


# --------------------------------------------------------------------------- render
def _register_render(sub: Any) -> None:
    r = sub.add_parser(
        "render", help="draw an automaton (or a closed loop) with Graphviz",
        description="Draw FILE as a diagram: marked states double, an entry arrow on the "
                    "initial state, controllable events solid with a tick, uncontrollable "
                    "dashed.  --highlight draws a witness in colour.  With --supervisor, "
                    "FILE is the plant and the closed loop is drawn, the events the "
                    "supervisor disables greyed.",
        epilog="example: des-auv render specs/G.yaml -o G.svg --highlight livelock\n"
               "         des-auv render specs/G.yaml -o G.png --highlight cycle=s12,s24,s41\n"
               "         des-auv render specs/Gc.yaml --supervisor specs/M.yaml -o loop.svg",
        formatter_class=RAW)
    r.add_argument("file", help="automaton file ('-' for standard input)")
    r.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="diagram to write: .svg, .png, .pdf or .dot ('-' for DOT on stdout)")
    r.add_argument("--highlight", metavar="WHAT",
                   help="livelock, livelock=N, blocking or cycle=E1,E2,...")
    r.add_argument("--progress", metavar="NAMES", help="progress for --highlight livelock")
    r.add_argument("--supervisor", metavar="SUP", help="draw the closed loop with this "
                   "supervisor spec")
    r.add_argument("--no-disabled", action="store_true",
                   help="with --supervisor: do not draw the disabled events")
    r.add_argument("--max-states", type=shell.count(MAX_LISTED), default=300, metavar="N",
                   help="refuse diagrams with more states (default 300)")
    r.add_argument("--condense", action="store_true",
                   help="draw the SCC condensation instead of every state")
    r.set_defaults(handler=_cmd_render)


def _cmd_render(args: argparse.Namespace) -> int:
    from .algorithms.cycles import condensation
    from .highlight import highlight_from, needs_report
    from .render import FORMATS, render, to_dot
    from .supervisor import closed_loop, disabled_events

    if args.output != "-":
        ext = args.output.rsplit(".", 1)[-1].lower() if "." in args.output else ""
        if ext not in FORMATS:
            raise UsageError(f"{args.output}: render writes .svg, .png, .pdf or .dot, not "
                             f"{'.' + ext if ext else '(no extension)'!r}")
        _output(args.output)
    aut = load(args.file)
    plant = None
    if args.supervisor:
        plant = aut
        aut = closed_loop(plant, load_supervisor(args.supervisor))
    if args.condense:
        aut = condensation(aut)
    hl = None
    if args.highlight:
        source = (check(aut, shell.progress(aut, args.progress))
                  if needs_report(args.highlight) else aut)
        hl = highlight_from(source, args.highlight)
    disabled = (disabled_events(plant, aut) if plant is not None and not args.no_disabled
                and not args.condense else None)
    dot = to_dot(aut, hl, disabled, plant, max_states=args.max_states)
    if args.output == "-":
        sys.stdout.write(dot)
    else:
        render(dot, args.output)
        sys.stderr.write(f"wrote {args.output}: {aut.name}, {aut.n_states} states, "
                         f"{aut.n_transitions} transitions\n")
    return EXIT_OK


# --------------------------------------------------------------------------- convert
def _register_convert(sub: Any) -> None:
    c = sub.add_parser(
        "convert", help="convert between formats (.yaml .json .gen .wmod .fsm .ads .cif .xml; "
                        ".dot out)",
        description="Read IN and write OUT, each format by its extension (or --from/--to; "
                    "'-' for stdin/stdout).  What OUT's format cannot carry is said on "
                    "stderr; a model it cannot hold at all is refused.",
        epilog="example: des-auv convert specs/G.yaml G.wmod\n"
               "         des-auv convert model.wmod#plant - --to fsm",
        formatter_class=RAW)
    c.add_argument("input", help="input file; FILE.wmod#component picks a Waters component")
    c.add_argument("output", help="output file")
    c.add_argument("--from", dest="from_fmt", metavar="FMT", help="input format")
    c.add_argument("--to", dest="to_fmt", metavar="FMT", help="output format")
    c.add_argument("--determinize", action="store_true",
                   help="determinise a nondeterministic automaton first (subset construction)")
    c.set_defaults(handler=_cmd_convert)


def _cmd_convert(args: argparse.Namespace) -> int:
    from .io import REGISTRY, format_of

    to = format_of(args.output, args.to_fmt, writing=True) if (
        args.output != "-" or args.to_fmt) else "yaml"
    _output(args.output)
    aut = load(args.input, args.from_fmt)
    if args.determinize and not aut.deterministic:
        from .algorithms.language import determinize

        aut = determinize(aut)
    with warnings.catch_warnings():  # said below, as a note
        warnings.simplefilter("ignore", InformationLostWarning)
        try:
            save(aut, args.output, to)
        except DesError as exc:  # what cannot be written: name the file it was meant for
            where = "standard output" if args.output == "-" else args.output
            raise DesError(f"{where}: {exc}") from None
    fmt = REGISTRY[to]
    lost = fmt.lost(aut)
    if lost:
        sys.stderr.write(f"note: {to} cannot carry " + "; ".join(lost) + "\n")
    if fmt.note:
        sys.stderr.write(f"note: {fmt.note}\n")
    return EXIT_OK


# --------------------------------------------------------------------------- info
def _register_info(sub: Any) -> None:
    inf = sub.add_parser(
        "info", help="sizes, alphabet with its partition, initial and marked states",
        description="Summarise an automaton: sizes, the alphabet with the controllable/"
                    "uncontrollable partition, the initial and the marked states.  A "
                    "module or CIF file with several automata lists each.",
        epilog="example: des-auv info specs/Gc.yaml --json")
    inf.add_argument("file", help="automaton file ('-' for standard input)")
    inf.add_argument("--json", action="store_true", help="print one JSON object")
    inf.set_defaults(handler=_cmd_info)


def _cmd_info(args: argparse.Namespace) -> int:
    from .report import format_info, info_dict

    comps = ({"": ("", load(args.file))} if "#" in args.file
             else load_components(_resolved(args.file)))
    infos = [info_dict(aut, kind) for kind, aut in comps.values()]
    if args.json:
        _json(infos[0] if len(infos) == 1 else {"components": infos})
    else:
        sys.stdout.write("".join(format_info(aut, kind if len(comps) > 1 else "")
                                 for kind, aut in comps.values()))
    return EXIT_OK


# --------------------------------------------------------------------------- codegen
def _register_codegen(sub: Any) -> None:
    g = sub.add_parser(
        "codegen", help="generate dependency-free C99 for the verified closed loop",
        description="Write DIR/P.h and DIR/P.c: the closed loop of PLANT under SUP (a "
                    "supervisor spec such as specs/M.yaml — Gc ‖ F_φ ‖ detectors, as "
                    "'verify --loop' builds it — or a supervisor automaton a synthesis "
                    "wrote), or PLANT alone, as static const C99 tables: no heap, no "
                    "recursion, every loop bounded.  --monitor generates the plant alone, "
                    "a runtime monitor of the vehicle's own switching (P_step returning -1 "
                    "is a model violation).  docs/codegen.md: the API and the guarantees.",
        epilog="example: des-auv codegen specs/Gc.yaml --supervisor specs/M.yaml --prefix mgc "
               "-o out/c\n"
               "         des-auv codegen specs/G.yaml --monitor --prefix gmon -o out/c",
        formatter_class=RAW)
    g.add_argument("plant", help="the plant automaton (or the automaton to generate)")
    g.add_argument("--supervisor", metavar="SUP",
                   help="a supervisor spec (YAML, like specs/M.yaml) or a supervisor "
                        "automaton (what synth or reduce wrote)")
    g.add_argument("--target", choices=("c",), default="c", help="the language (c)")
    g.add_argument("--prefix", default="sup", metavar="P",
                   help="the C prefix of every name, and of the files (default sup)")
    g.add_argument("-o", "--output", metavar="DIR", required=True,
                   help="the folder for P.h and P.c")
    g.add_argument("--monitor", action="store_true",
                   help="the plant alone, as a runtime monitor (no supervisor)")
    g.add_argument("--json", action="store_true", help="print the outcome as JSON")
    g.set_defaults(handler=_cmd_codegen)


def _is_supervisor_spec(path: str) -> bool:
    """A supervisor spec declares F (automaton:) and φ (control:) at its top level."""
    import re

    from .io.located import read_text
    from .limits import MAX_YAML_BYTES

    if not path.endswith((".yaml", ".yml")):
        return False
    text = read_text(path, MAX_YAML_BYTES)
    return bool(re.search(r"^control\s*:", text, re.M) and
                re.search(r"^automaton\s*:", text, re.M))


def _cmd_codegen(args: argparse.Namespace) -> int:
    from .codegen import generate_c, write_c

    plant = load(args.plant)
    sup: Any = None
    if args.supervisor and args.monitor:
        raise UsageError("--monitor generates the plant alone: give no --supervisor")
    if args.supervisor:
        path = _resolved(args.supervisor)
        sup = load_supervisor(path) if _is_supervisor_spec(path) else load(path)
    note = (f"From {args.plant}" + (f" under {args.supervisor}" if args.supervisor else "")
            + (" (monitor)" if args.monitor else "") + f", des-auv {__version__}.")
    gen = generate_c(plant, sup, prefix=args.prefix, monitor=args.monitor, source_note=note)
    shell.output_dir(args.output)  # (made only now: a refusal leaves nothing behind)
    h, c = write_c(gen, args.output)
    if args.json:
        _json({"header": str(h), "source": str(c), "states": gen.states,
               "events": gen.events, "transitions": gen.transitions,
               "reads_per_step": gen.reads_per_step,
               "bytes": len(gen.header.encode()) + len(gen.source.encode())})
    else:
        sys.stdout.write(f"codegen: {gen.states} states, {gen.events} events, "
                         f"{gen.transitions} transitions → {h}, {c}\n"
                         f"  worst case {gen.reads_per_step} table reads per "
                         f"{args.prefix}_step; no heap, no recursion\n")
    return EXIT_OK


# --------------------------------------------------------------------------- prove
def _register_prove(sub: Any) -> None:
    p = sub.add_parser(
        "prove", help="decide the theorems of a theorems file, certify each, and have the "
                      "independent checker accept it",
        description="For each theorem of THEOREMS (proofs/theorems.yaml): decide its "
                    "properties with check or verify, write its certificate into the "
                    "output folder and run the independent checker (proofs/checker.py, "
                    "which imports nothing of des-auv) on it.  Exit 0 when every theorem "
                    "is as stated and every certificate is accepted.",
        epilog="example: des-auv prove proofs/theorems.yaml\n"
               "         des-auv prove proofs/theorems.yaml -o /tmp/certs",
        formatter_class=RAW)
    p.add_argument("theorems", help="theorems file (YAML)")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="where the certificates go (default: certs/ beside the theorems)")
    p.add_argument("--checker", metavar="PY",
                   help="the checker (default: checker.py beside the theorems, else the "
                        "one des-auv ships)")
    p.add_argument("--root", metavar="DIR", default=".",
                   help="the folder the theorems' spec paths start from (default .)")
    p.set_defaults(handler=_cmd_prove)


def _cmd_prove(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .outputs import check_output_dir
    from .prove import format_results, load_theorems, prove

    here = Path(args.theorems).resolve().parent
    out = Path(args.output) if args.output else here / "certs"
    check_output_dir(str(out))
    checker = Path(args.checker) if args.checker else here / "checker.py"
    if not args.checker and not checker.is_file():
        from .resources import packaged_checker

        checker = packaged_checker()
    if not checker.is_file():
        raise UsageError(f"no checker at {checker} (give --checker PATH)")
    theorems = load_theorems(args.theorems)
    results = prove(theorems, out, checker, Path(args.root))
    sys.stdout.write(format_results(results))
    return EXIT_OK if all(r.ok for r in results) else EXIT_FAIL


BUILTINS: list[Callable[[Any], None]] = [_register_check, _register_verify, _register_synth,
                                          _register_reduce, _register_diagnose,
                                          _register_render, _register_convert, _register_info,
                                          _register_prove, _register_codegen]


def _plugins(sub: Any) -> None:
    """Commands other installed packages contribute (entry point group
    ``des_auv.commands``); one that fails to load is left out with a warning."""
    from importlib.metadata import entry_points

    seen: set[str] = set()
    for ep in entry_points(group="des_auv.commands"):
        if ep.name in seen or ep.name in sub.choices:
            continue  # the same plugin seen through two installations
        seen.add(ep.name)
        try:
            ep.load()(sub)
        except Exception as exc:  # noqa: BLE001 - a broken plugin must not break the CLI
            warnings.warn(f"des-auv: the command {ep.name!r} ({ep.value}) could not be "
                          f"loaded: {type(exc).__name__}: {exc}", stacklevel=1)


def _parser() -> argparse.ArgumentParser:
    p = shell.Parser(prog="des-auv",
                description="Check, verify and synthesise discrete-event models: blocking, "
                            "deadlock, livelock, supervisors.",
                epilog="exit codes: 0 holds (a run met its expectation), 1 a property "
                       "fails (a run missed), 2 bad input or usage, 3 internal error, 130 "
                       "interrupted; docs/conventions.md")
    p.add_argument("--version", action="version", version=f"des-auv {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=shell.Parser)
    for register in BUILTINS:
        register(sub)
    _plugins(sub)
    return p


# The files this run loaded, by automaton name: an error about an automaton (one that
# must be deterministic) names its file.
_loaded: dict[str, str] = {}


def _resolved(path: str | Path) -> str:
    """The command line keeps the packaged-spec fallback (``des-auv check G`` anywhere)
    and says so; the library warns instead (PackagedFallbackWarning)."""
    from .resources import resolve_input

    got = resolve_input(str(path))
    if got != str(path):
        sys.stderr.write(f"note: {path}: not in this folder; read the packaged spec {got}\n")
    return got


def load(path: str | Path, fmt: str | None = None) -> Automaton:
    aut = _load(_resolved(path), fmt)
    _loaded.setdefault(aut.name, str(path))
    return aut


def load_models(path: str) -> list[tuple[Automaton, str]]:
    """Every automaton of one file argument with how to name it: one (as :func:`load`),
    or each component of a file of several (a Waters module, CIF) as ``FILE#NAME``."""
    return [(aut, label) for aut, label, _ in load_kinded_models(path)]


def load_kinded_models(path: str) -> list[tuple[Automaton, str, str]]:
    """:func:`load_models` with each component's kind (PLANT, SPEC, PROPERTY, …)."""
    if "#" in path:
        aut = load(path)
        return [(aut, path, str(aut.meta.get("kind", "PLANT")))]
    found = load_components(_resolved(path))  # read once: one parse, one fallback note
    named = [(aut, path if len(found) == 1 else f"{path}#{name}", kind)
             for name, (kind, aut) in found.items()]
    for aut, label, _ in named:
        _loaded.setdefault(aut.name, label)
    return named


def load_supervisor(path: str | Path) -> Any:
    from .supervisor import load_supervisor as _load_supervisor

    return _load_supervisor(_resolved(path))


def _error_text(exc: DesError) -> str:
    """The error, naming its file: a message about an automaton this run loaded (it
    starts with the automaton's name) is prefixed with the file it came from."""
    text = str(exc)
    for name, path in _loaded.items():
        if path in text:
            return text
        label = name or "the automaton"
        if text.startswith((f"{label}:", f"{label} ")):
            return f"{path}: {text}"
    return text


def main(argv: Sequence[str] | None = None) -> int:
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        warnings.showwarning = _warn
        parser = _parser()
    try:
        with warnings.catch_warnings():  # a deprecated flag says so, in one line
            warnings.simplefilter("always", DeprecationWarning)
            warnings.showwarning = _warn
            args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    _loaded.clear()  # (main may run several times in one process)
    try:
        with warnings.catch_warnings():  # a warning is one line: "warning: …"
            warnings.showwarning = _warn
            # our own deprecations are said (others' stay as their packages set them)
            warnings.filterwarnings("always", category=DeprecationWarning,
                                    module=r"(des_auv|sim)(\.|$)")
            return int(args.handler(args))
    except DesError as exc:
        sys.stderr.write(f"error: {_error_text(exc)}\n")
        return EXIT_USAGE
    except BrokenPipeError:
        return EXIT_OK
    except KeyboardInterrupt:
        return Exit.INTERRUPTED
    except MemoryError:
        sys.stderr.write("error: out of memory (the model is too large for this machine)\n")
        return EXIT_USAGE
    except Exception:  # noqa: BLE001 - the CLI's last line of defence
        sys.stderr.write("internal error (please report it with the command you ran):\n")
        traceback.print_exc()
        return EXIT_INTERNAL


def _warn(message: Warning | str, category: type[Warning], filename: str, lineno: int,
          file: Any = None, line: str | None = None) -> None:
    sys.stderr.write(f"warning: {message}\n")


if __name__ == "__main__":
    raise SystemExit(main())
