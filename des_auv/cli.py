"""The ``des-auv`` command line: a thin shell over the library.

Exit codes (ESCET's convention, documented in docs/cli.md): 0 the property holds,
1 a property fails, 2 bad input or usage (one line ``error: FILE:LINE: …``, never a
traceback), 3 internal error.
"""

from __future__ import annotations

import argparse
import json
import sys
import traceback
from collections.abc import Sequence
from typing import NoReturn

from . import __version__
from .check import DEFAULT_WITNESSES, check
from .errors import DesError, UsageError
from .io import load, save

EXIT_OK, EXIT_FAIL, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"error: {self.prog}: {message}\n"
                         f"hint: run '{self.prog} --help'\n")
        raise SystemExit(EXIT_USAGE)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="des-auv",
        description="Check, verify and synthesise discrete-event models: blocking, "
                    "deadlock, livelock, supervisors.",
        epilog="exit codes: 0 holds, 1 a property fails, 2 bad input or usage, "
               "3 internal error",
    )
    p.add_argument("--version", action="version", version=f"des-auv {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    c = sub.add_parser(
        "check",
        help="reachability, blocking, deadlock, SCCs and livelocks, with witnesses",
        description="Check an automaton: unreachable, blocking and deadlock states, "
                    "strongly connected components and livelocks (non-progress cycles), "
                    "each with a witness string.",
        epilog="example: des-auv check specs/G.yaml --json\n"
               "         des-auv check specs/G.yaml --progress s41   # Σ41 counts as progress",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    c.add_argument("file", help="automaton file (.yaml .yml .json .gen .wmod .fsm .ads; "
                               "'-' for standard input)")
    c.add_argument("--progress", metavar="NAMES",
                   help="comma-separated events and/or states that count as progress "
                        "(overrides the spec; an empty string means nothing does)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.add_argument("--max-witnesses", type=int, default=DEFAULT_WITNESSES, metavar="N",
                   help=f"list at most N blocking/deadlock states (default {DEFAULT_WITNESSES})")
    c.add_argument("--max-cycles", type=int, default=1000, metavar="N",
                   help="stop enumerating elementary cycles after N (default 1000)")
    v = sub.add_parser(
        "verify",
        help="verify a supervisor on its plant: admissible, nonblocking, deadlock-free, "
             "livelock bounded, reset",
        description="Build the closed loop of a supervisor spec on its plant and verify it "
                    "property by property, each failure with a witness string.  Without "
                    "--supervisor, check the plant alone for --pattern repeated more than "
                    "--bound times.",
        epilog="example: des-auv verify specs/Gc.yaml --supervisor specs/M.yaml\n"
               "         des-auv verify specs/G.yaml --pattern s12,s24,s41 --bound 2 --json",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    v.add_argument("plant", help="the plant automaton (e.g. specs/Gc.yaml)")
    v.add_argument("--supervisor", metavar="SUP", help="supervisor spec (e.g. specs/M.yaml)")
    v.add_argument("--pattern", metavar="EVENTS", help="comma-separated event pattern")
    v.add_argument("--bound", type=int, metavar="K", help="the pattern may repeat K times")
    v.add_argument("--json", action="store_true", help="print one JSON object")
    v.add_argument("--loop", metavar="OUT", help="also write the closed loop (any format)")
    y = sub.add_parser(
        "synth",
        help="supremal controllable nonblocking supervisor (supcon) of a plant and a spec",
        description="Synthesise the supremal controllable nonblocking supervisor of PLANT "
                    "for the specification SPEC (a file, or --pattern/--bound for 'the "
                    "pattern repeats at most K times in a row') and write it to OUT.  Exit 1 "
                    "when the supervisor is empty.",
        epilog="example: des-auv synth specs/G.yaml --pattern s12,s24,s41 --bound 2 "
               "-o out/sup.yaml",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    y.add_argument("plant", help="the plant automaton")
    y.add_argument("spec", nargs="?", help="the specification automaton")
    y.add_argument("--pattern", metavar="EVENTS", help="comma-separated event pattern")
    y.add_argument("--bound", type=int, metavar="K", help="the pattern may repeat K times")
    y.add_argument("-o", "--output", metavar="OUT", help="write the supervisor here "
                   "(.yaml, .yml, .json or .gen; '-' for YAML on stdout)")
    y.add_argument("--json", action="store_true", help="print the outcome as JSON")

    r = sub.add_parser(
        "render",
        help="draw an automaton (or a closed loop) with Graphviz",
        description="Draw FILE as a diagram: marked states double, an entry arrow on the "
                    "initial state, controllable events solid with a tick, uncontrollable "
                    "dashed.  --highlight draws a witness in colour.  With --supervisor, "
                    "FILE is the plant and the closed loop is drawn, the events the "
                    "supervisor disables greyed.",
        epilog="example: des-auv render specs/G.yaml -o G.svg --highlight livelock\n"
               "         des-auv render specs/G.yaml -o G.png --highlight cycle=s12,s24,s41\n"
               "         des-auv render specs/Gc.yaml --supervisor specs/M.yaml -o loop.svg",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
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
    r.add_argument("--max-states", type=int, default=300, metavar="N",
                   help="refuse diagrams with more states (default 300)")
    r.add_argument("--condense", action="store_true",
                   help="draw the SCC condensation instead of every state")

    c2 = sub.add_parser(
        "convert",
        help="convert between formats (.yaml .json .gen .wmod .fsm .ads .cif .xml; .dot out)",
        description="Read IN and write OUT, each format by its extension (or --from/--to; "
                    "'-' for stdin/stdout).  What OUT's format cannot carry is said on "
                    "stderr.",
        epilog="example: des-auv convert specs/G.yaml G.wmod\n"
               "         des-auv convert model.wmod#plant - --to fsm",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    c2.add_argument("input", help="input file; FILE.wmod#component picks a Waters component")
    c2.add_argument("output", help="output file")
    c2.add_argument("--from", dest="from_fmt", metavar="FMT", help="input format")
    c2.add_argument("--to", dest="to_fmt", metavar="FMT", help="output format")

    inf = sub.add_parser(
        "info", help="sizes, alphabet with its partition, initial and marked states",
        description="Summarise an automaton: sizes, the alphabet with the controllable/"
                    "uncontrollable partition, the initial and the marked states.",
        epilog="example: des-auv info specs/Gc.yaml --json")
    inf.add_argument("file", help="automaton file ('-' for standard input)")
    inf.add_argument("--json", action="store_true", help="print one JSON object")
    _plugins(sub)
    return p


def _plugins(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Commands other installed packages contribute (entry point group
    ``des_auv.commands``: a function that adds a subparser with a ``handler``)."""
    from importlib.metadata import entry_points

    for ep in entry_points(group="des_auv.commands"):
        try:
            ep.load()(sub)
        except ImportError:  # a plugin whose package is broken: leave it out
            continue


def _pattern(arg: str | None) -> list[str] | None:
    return None if arg is None else [x.strip() for x in arg.split(",") if x.strip()]


def _cmd_verify(args: argparse.Namespace) -> int:
    from .report import format_verify
    from .supervisor import load_supervisor
    from .verify import verify

    plant = load(args.plant)
    sup = load_supervisor(args.supervisor) if args.supervisor else None
    if sup is None and (args.pattern is None or args.bound is None):
        raise UsageError("verify without --supervisor needs --pattern and --bound")
    rep = verify(plant, sup, pattern=_pattern(args.pattern), bound=args.bound)
    if args.loop:
        save(rep.subject, args.loop)
    if args.json:
        sys.stdout.write(json.dumps(rep.to_json(), ensure_ascii=False) + "\n")
    else:
        sys.stdout.write(format_verify(rep))
    return EXIT_OK if rep.ok else EXIT_FAIL


def _cmd_synth(args: argparse.Namespace) -> int:
    from .algorithms.control import synthesize
    from .algorithms.patterns import pattern_spec
    from .io.spec import generate_spec

    plant = load(args.plant)
    if args.spec is not None:
        spec = load(args.spec)
    elif args.pattern is not None and args.bound is not None:
        spec = pattern_spec(plant.event_objects, _pattern(args.pattern) or [], args.bound)
    else:
        raise UsageError("synth needs a SPEC file, or --pattern and --bound")
    syn = synthesize(plant, spec)
    if args.output == "-":
        sys.stdout.write(generate_spec(syn.supervisor))
    elif args.output:
        save(syn.supervisor, args.output)
    out = {"empty": syn.empty, "reason": syn.reason, "states": syn.supervisor.n_states,
           "transitions": syn.supervisor.n_transitions, "explored": syn.product_states,
           "removed": syn.removed, "output": args.output}
    if args.json:
        sys.stdout.write(json.dumps(out, ensure_ascii=False) + "\n")
    elif args.output != "-":
        sys.stdout.write(f"supcon({plant.name}, {spec.name}): {syn.reason}\n")
        for cause, n in sorted(syn.removed.items()):
            sys.stdout.write(f"  removed {n} state(s): {cause}\n")
        if args.output:
            sys.stdout.write(f"  written to {args.output}\n")
    return EXIT_FAIL if syn.empty else EXIT_OK


def _cmd_render(args: argparse.Namespace) -> int:
    from .render import condensation, disabled_events, highlight_from, render, to_dot

    aut = load(args.file)
    plant = None
    if args.supervisor:
        from .supervisor import closed_loop, load_supervisor

        plant = aut
        aut = closed_loop(plant, load_supervisor(args.supervisor))
    if args.condense:
        aut = condensation(aut)
    hl = None
    if args.highlight:
        progress = None if args.progress is None else args.progress.split(",")
        hl = highlight_from(aut, args.highlight, progress)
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


def _cmd_convert(args: argparse.Namespace) -> int:
    from .io import LOST_IN, format_of

    aut = load(args.input, args.from_fmt)
    to = format_of(args.output, args.to_fmt, writing=True) if (
        args.output != "-" or args.to_fmt) else "yaml"
    save(aut, args.output, to)
    lost = [what for what in LOST_IN.get(to, []) if _carries(aut, what)]
    if lost:
        sys.stderr.write(f"note: {to} cannot carry " + "; ".join(lost) + "\n")
    return EXIT_OK


def _carries(aut: object, what: str) -> bool:
    """Whether the automaton has something of the kind ``what`` that would be lost."""
    from .automaton import Automaton

    assert isinstance(aut, Automaton)
    if what == "state labels":
        return any(lb is not None for lb in aut.state_labels)
    if what.startswith("event labels"):
        return any(e.label or e.reason for e in aut.event_objects)
    if what == "progress declarations":
        return aut.progress is not None
    if what == "observability":
        return any(not e.observable for e in aut.event_objects)
    if what == "the name":
        return bool(aut.name)
    if what.startswith("the order of the states"):
        return aut.initial_index != 0
    return True


def _cmd_info(args: argparse.Namespace) -> int:
    aut = load(args.file)
    info = {
        "name": aut.name, "states": aut.n_states, "events": aut.n_events,
        "transitions": aut.n_transitions, "initial": aut.initial,
        "marked": [s for s in aut.states if s in aut.marked] if aut.n_states <= 10000
        else int(aut.marked_mask.sum()),
        "controllable": [e for e in aut.events if e in aut.controllable],
        "uncontrollable": [e for e in aut.events if e not in aut.controllable],
        "unobservable": [e.name for e in aut.event_objects if not e.observable],
        "progress": None if aut.progress is None else {
            "events": sorted(aut.progress.events), "states": sorted(aut.progress.states)},
    }
    if args.json:
        sys.stdout.write(json.dumps(info, ensure_ascii=False) + "\n")
        return EXIT_OK
    from .report import event_text

    def names(xs: list[str], events: bool = False) -> str:
        shown = [event_text(aut, x) if events else x for x in xs[:30]]
        return (", ".join(shown) + (f", … ({len(xs) - 30} more)" if len(xs) > 30 else "")
                ) or "none"

    marked = info["marked"] if isinstance(info["marked"], list) else []
    lines = [f"{aut.name}: {aut.n_states} states, {aut.n_events} events, "
             f"{aut.n_transitions} transitions",
             f"  initial         {aut.initial}",
             f"  marked          {names(marked) if marked else info['marked']}",
             f"  controllable    {names(info['controllable'], True)}",  # type: ignore[arg-type]
             f"  uncontrollable  {names(info['uncontrollable'], True)}"]  # type: ignore[arg-type]
    if info["unobservable"]:
        lines.append(f"  unobservable    {names(info['unobservable'], True)}")  # type: ignore[arg-type]
    if aut.progress is not None:
        p = aut.progress
        lines.append("  progress        " + (", ".join(sorted(p.events) + sorted(p.states))
                                             or "nothing (declared)"))
    sys.stdout.write("\n".join(lines) + "\n")
    return EXIT_OK


def _cmd_check(args: argparse.Namespace) -> int:
    aut = load(args.file)
    progress = None if args.progress is None else args.progress.split(",")
    rep = check(aut, progress, max_witnesses=args.max_witnesses, max_cycles=args.max_cycles)
    if args.json:
        # One write: json.dump's many small writes are slow on large reports.
        sys.stdout.write(json.dumps(rep.to_json(), ensure_ascii=False) + "\n")
    else:
        from .report import format_check

        sys.stdout.write(format_check(rep, args.file))
    return EXIT_OK if rep.ok else EXIT_FAIL


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    try:
        handler = getattr(args, "handler", None)
        if handler is not None:  # a plugin's command
            return int(handler(args))
        return {"check": _cmd_check, "verify": _cmd_verify, "synth": _cmd_synth,
                "render": _cmd_render, "convert": _cmd_convert,
                "info": _cmd_info}[args.command](args)
    except DesError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return EXIT_USAGE
    except BrokenPipeError:
        return EXIT_OK
    except KeyboardInterrupt:
        return 130
    except Exception:  # noqa: BLE001 - the CLI's last line of defence
        sys.stderr.write("internal error (please report it with the command you ran):\n")
        traceback.print_exc()
        return EXIT_INTERNAL


if __name__ == "__main__":
    raise SystemExit(main())
