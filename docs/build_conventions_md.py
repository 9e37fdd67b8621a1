"""Regenerate docs/conventions.md: `python docs/build_conventions_md.py`.

The prose is below; the two tables are computed — the API table from ``des_auv.__all__``
(each name's kind and return annotation) and the CLI table from the parsers themselves
(what ``--help`` prints: every command's arguments and options).  tests/test_conventions.py
checks that the page is current and that every public name follows the convention of
its category, so the page and the program cannot drift apart.
"""

from __future__ import annotations

import argparse
import inspect
import sys
import typing
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# The categories of the public API, and what a name in each returns.  A name's category
# follows from its spelling where it can (is_*, synthesize_*, *_report); the rest are
# listed.  tests/test_conventions.py holds every public function to its category.
OPERATIONS = ("accessible", "coaccessible", "trim", "parallel", "product", "selfloop",
              "project", "determinize", "minimize", "observer", "condensation", "supcon",
              "supcon_normal", "supnorm", "supcon_complete", "supcon_live", "reduce",
              "closed_loop")
VERDICTS = ("check", "verify", "controllability", "diagnosability", "normality",
            "observability", "livelocks", "language_included", "language_equal",
            "modular_nonblocking")
QUERIES = ("strongly_connected_components", "elementary_cycles", "simple_cycles",
           "blocking_states", "deadlock_states", "component_states")
FILES = ("load", "load_packaged", "load_components", "load_supervisor", "save")
DEPRECATED = {"reduce_supervisor": "reduction_report(plant, supervisor)"}

CATEGORY_TEXT = {
    "operation": "an `Automaton`",
    "predicate": "a `bool`",
    "synthesis": "a result object: `.supervisor`, `.reason`, the evidence",
    "report": "a result object: `.supervisor`, `.reason`, the evidence",
    "verdict": "a verdict object: `.holds`, truthy exactly when it holds, its witness",
    "query": "what it names (components, cycles, counts with witnesses)",
    "file": "an automaton or spec read from a file (or `None`, written)",
    "deprecated": "as before, with a `DeprecationWarning` naming the new spelling",
}


def category(name: str) -> str:
    if name in DEPRECATED:
        return "deprecated"
    if name.startswith("is_"):
        return "predicate"
    if name.startswith("synthesize"):
        return "synthesis"
    if name.endswith("_report"):
        return "report"
    for cat, names in (("operation", OPERATIONS), ("verdict", VERDICTS),
                       ("query", QUERIES), ("file", FILES)):
        if name in names:
            return cat
    raise KeyError(f"{name}: public, but in no category of docs/build_conventions_md.py")


def public_functions() -> list[tuple[str, Any]]:
    import des_auv

    return [(n, getattr(des_auv, n)) for n in sorted(des_auv.__all__)
            if inspect.isfunction(getattr(des_auv, n))]


def returns(fn: Any) -> str:
    hint = typing.get_type_hints(fn).get("return")
    origin = typing.get_origin(hint)
    if origin is not None:
        return getattr(origin, "__name__", str(origin))
    return "None" if hint is type(None) else getattr(hint, "__name__", str(hint))


def api_table() -> str:
    rows = ["| name | category | returns |", "|---|---|---|"]
    for name, fn in public_functions():
        cat = category(name)
        extra = f" → use `{DEPRECATED[name]}`" if cat == "deprecated" else ""
        rows.append(f"| `{name}` | {cat}{extra} | `{returns(fn)}` |")
    return "\n".join(rows)


def commands() -> list[tuple[str, argparse.ArgumentParser]]:
    """Every command's parser, subcommands (scenarios run, campaign run, …) included."""
    from des_auv.cli import _parser

    out: list[tuple[str, argparse.ArgumentParser]] = []

    def walk(prefix: str, parser: argparse.ArgumentParser) -> None:
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if prefix:
            out.append((prefix, parser))
        for sub in subs:
            for name, child in sub._name_parser_map.items():
                walk(f"{prefix} {name}".strip(), child)

    walk("", _parser())
    return out


def arguments(parser: argparse.ArgumentParser) -> tuple[list[str], list[str]]:
    """The positionals and the options ``--help`` shows (suppressed ones are not)."""
    pos: list[str] = []
    opts: list[str] = []
    for a in parser._actions:
        if a.help == argparse.SUPPRESS or isinstance(a, argparse._HelpAction):
            continue
        if isinstance(a, argparse._SubParsersAction):
            pos.append("ACTION")
        elif a.option_strings:
            opts.append(max(a.option_strings, key=len))
        else:  # as the usage line shows it
            pos.append(str(a.metavar or a.dest))
    return pos, opts


def cli_table() -> str:
    rows = ["| command | arguments | options |", "|---|---|---|"]
    for name, parser in commands():
        pos, opts = arguments(parser)
        rows.append(f"| `des-auv {name}` | {' '.join(pos) or '—'} | "
                    f"{' '.join(f'`{o}`' for o in opts) or '—'} |")
    return "\n".join(rows)


PAGE = """# Conventions: one voice for the API and the command line

*Generated by `python docs/build_conventions_md.py` (its tables from the program itself);
tests/test_conventions.py checks that it is current and that every public name keeps
its convention.*

des-auv is used two ways — as a Python library and as the `des-auv` command line with
the simulator's commands — and both should read as one tool.  These are the rules, each
followed everywhere; a spelling that breaks one is kept for one release as a deprecated
alias that warns (`DeprecationWarning`, naming the new spelling), then removed.

## Names and what they return

| a function named … | returns |
|---|---|
| like an operation (`trim`, `parallel`, `supcon`, `reduce`, `supcon_live`) | {operation} |
| `is_*` | {predicate} |
| `synthesize_*`, `*_report` | {synthesis} |
| after the property it decides (`check`, `verify`, `controllability`, `language_included`) | {verdict} |
| after what it lists (`strongly_connected_components`, `deadlock_states`) | {query} |

So `supcon_live(plant, …)` is the live supervisor, an automaton, and
`synthesize_live(plant, …)` the result with its lassos and notes; `reduce(plant,
supervisor)` the reduced supervisor and `reduction_report(plant, supervisor)` the result
with the merged cells.  (For one release, `supcon_live(…)` still answers the old result
object's attributes — `.supervisor`, `.empty`, `.omega` — with a warning, and
`reduce_supervisor(supervisor, plant)` still works, with a warning.)

**Plant first**, everywhere: `supcon(plant, spec)`, `reduce(plant, supervisor)`,
`verify(plant, supervisor)`, `des-auv reduce PLANT SUPERVISOR` — libFAUDES's order
(`SupReduce(plant, supervisor, result)`).  `des-auv reduce` given the order of the
release before (a "supervisor" that allows everything the "plant" does and more) refuses
and prints the command that works; `--as-given` reduces the pair as given.  The one
exception is des_auv.testing's assertions, which read as sentences about their subject —
`assert_controllable(sup, plant)`, `assert_language_included(a, b)` — and refuse a swapped
pair the same way (`as_given=True`; docs/testing.md).

**Files are files.**  `load(path)` reads a file; the packaged specs are
`load_packaged("G")` (and `des_auv.resources.packaged_spec("M")` for the supervisor).
For one release a bare `load("G")` still reads the packaged spec, with a
`PackagedFallbackWarning`; the command line keeps the convenience (`des-auv check G`
anywhere) and says so in a `note:` line.

## Warnings and errors

* Bad input raises a `DesError`: `SpecError` names the file and line, `UsageError` the
  argument.  The command line prints it as one line, `error: FILE:LINE: …`, exit 2.
* A writer that drops information warns with `InformationLostWarning`
  (`des_auv.save(a, "x.fsm")` on an automaton with unused events, labels, progress);
  the command line prints a `note:` instead.
* A deprecated spelling warns with `DeprecationWarning` (`PackagedFallbackWarning` is
  one); the command line prints it as `warning: …` and goes on.

## The command line

One helper module, `des_auv/shell.py`, serves both shells (des-auv's commands and the
simulator's plugins): the parser, the exit codes, the numeric arguments, `--progress`,
output paths and JSON.

| exit | meaning |
|---|---|
| 0 | the property holds; the run met its expected outcome; the campaign finished |
| 1 | a property fails (with a witness); a run missed its expected outcome |
| 2 | bad input or usage: one line naming the file (and line) or the flag |
| 3 | internal error: a bug, with its traceback (a campaign run that raised: its row) |
| 130 | interrupted (Ctrl-C); a campaign says how to resume |

* **Numbers** are checked where they are read: not a number, not finite or out of range
  is exit 2 naming the flag (`error: des-auv simulate: argument --duration: 'nan' is not
  a finite number`).  Bounds: `--duration` ≤ 86,400 s, `--bound` 1 … 10,000, seeds
  0 … 2³²−1, counts ≥ 1.
* **`--progress NAMES`** means the same to every command that takes it (check, synth
  --live, render): events and/or states, `event:NAME`/`state:NAME` where a name is both,
  an empty string for "nothing is progress".
* **`-o`/`--output`** paths are checked before any work (a folder where a file is meant,
  a missing or read-only folder: exit 2 at once); `-` is standard output where a file is
  written.
* **`--json`** prints one JSON object computed from the same report as the text.
* **Subcommands** where a command does several things: `scenarios list|run`,
  `campaign run|resume|report`.  Flags are spelled out: `--heading-mode TCLC|PCLC`
  (`--mode` is deprecated), beside `--modes supervised,G` (which runs are made).

## The public API

{api_table}

## Every command

What `--help` shows, command by command (options by their long spelling; deprecated
spellings are not shown).

{cli_table}
"""


def render() -> str:
    return PAGE.format(api_table=api_table(), cli_table=cli_table(),
                       **{k: v for k, v in CATEGORY_TEXT.items()})


def main() -> int:
    (ROOT / "docs" / "conventions.md").write_text(render(), encoding="utf-8")
    print("wrote docs/conventions.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
