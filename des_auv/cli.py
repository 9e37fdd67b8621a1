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
from .errors import DesError
from .io import load

EXIT_OK, EXIT_FAIL, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"error: {self.prog}: {message}\n"
                         f"hint: run '{self.prog} --help'\n")
        raise SystemExit(EXIT_USAGE)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="des-auv",
        description="Check discrete-event models for blocking, deadlock and livelock.",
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
    c.add_argument("file", help="automaton file (.yaml, .yml, .json or libFAUDES .gen)")
    c.add_argument("--progress", metavar="NAMES",
                   help="comma-separated events and/or states that count as progress "
                        "(overrides the spec; an empty string means nothing does)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.add_argument("--max-witnesses", type=int, default=DEFAULT_WITNESSES, metavar="N",
                   help=f"list at most N blocking/deadlock states (default {DEFAULT_WITNESSES})")
    c.add_argument("--max-cycles", type=int, default=1000, metavar="N",
                   help="stop enumerating elementary cycles after N (default 1000)")
    return p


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
        return {"check": _cmd_check}[args.command](args)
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
