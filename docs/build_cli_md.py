"""Regenerate docs/cli.md from real runs: `python docs/build_cli_md.py`.

tests/test_docs.py checks that docs/cli.md matches what the commands print now, so the
reference cannot drift from the program.

A `des-auv` command runs in this process, through the entry point's own `main` with its
standard output and error captured, the environment the page is written for (100 columns)
and fresh warning filters: what a shell would show, without ~70 interpreter starts (a
minute of the test suite).  The campaign commands (a Dask cluster of worker processes
whose output goes to the process's own descriptors) and the independent checker run as
processes of their own.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

INTRO = """# des-auv command line

Every command prints a human-readable report by default and one JSON object with
`--json`.  Exit codes are the same everywhere:

| code | meaning |
|---|---|
| 0 | the property holds; the run met its expected outcome; the campaign finished |
| 1 | a property fails (the report says which, with a witness); a run missed its expected outcome |
| 2 | bad input or usage: one line `error: FILE:LINE: message` (or naming the flag), never a traceback |
| 3 | internal error (a bug: the traceback is printed, please report it; a campaign run that raised) |
| 130 | interrupted (Ctrl-C) |

The conventions every command follows — names, argument order, numbers, `--progress`,
outputs, deprecated spellings — are in [conventions.md](conventions.md).

The outputs below are real: `python docs/build_cli_md.py` regenerates this page, and
the test suite fails when it no longer matches the program.
"""

SECTIONS: list[tuple[str, str, list[str]]] = [
    ("des-auv check", "Reachability, blocking, deadlock, SCCs and livelocks of one "
     "automaton, each verdict with its witness (see [check.md](check.md)).",
     ["des-auv check --help",
      "des-auv check specs/G.yaml",
      "des-auv check specs/F.yaml",
      "des-auv check specs/G.yaml --progress s41,s51,s81",
      "des-auv check tests/data/faudes_machine.gen"]),
    ("des-auv verify", "The supervisor on its plant — admissible, nonblocking, deadlock-free, "
     "livelock bounded, reset, interventions bounded, transparent — each failure with a "
     "witness (see [supervisor.md](supervisor.md)).  Without `--supervisor`, the plant alone "
     "against `--pattern` repeated more than `--bound` times.  `--certificate FILE` (here and "
     "for `check`) writes the evidence of every verdict for the independent checker "
     "`proofs/checker.py` (see [proofs.md](proofs.md)).",
     ["des-auv verify --help",
      "des-auv verify specs/Gc.yaml --supervisor specs/M.yaml",
      "des-auv verify specs/Gc.yaml --supervisor specs/M.yaml --json",
      "des-auv verify tests/data/m_paper/Gc.yaml --supervisor tests/data/m_paper/M.yaml",
      "des-auv verify specs/G.yaml --pattern s12,s24,s41 --bound 2",
      "des-auv verify specs/Gc.yaml --supervisor specs/M.yaml --certificate /tmp/m.cert.json",
      "des-auv verify specs/Gc.yaml --supervisor specs/M.yaml --maximal livelock"]),
    ("des-auv prove", "The paper's theorems as data (`proofs/theorems.yaml`): each decided, "
     "certified into `proofs/certs/` (or `-o`) and accepted or rejected by the independent "
     "checker.",
     ["des-auv prove --help",
      "des-auv prove proofs/theorems.yaml -o /tmp/des-auv-certs"]),
    ("des-auv codegen", "Dependency-free C99 for the verified closed loop (Gc under M, a "
     "synthesised supervisor on its plant, or one automaton; `--monitor`: the plant alone, "
     "a runtime monitor): static const tables, no heap, no recursion, every loop bounded; "
     "the header states the worst-case table reads per call.  What is checked, and how, is "
     "in [codegen.md](codegen.md).  A plant it cannot generate is refused with exit 2 and "
     "nothing written.",
     ["des-auv codegen --help",
      "des-auv codegen specs/Gc.yaml --supervisor specs/M.yaml --prefix mgc "
      "-o /tmp/des-auv-cli-codegen",
      "des-auv codegen specs/G.yaml --monitor --prefix gmon -o /tmp/des-auv-cli-codegen "
      "--json",
      "des-auv codegen tests/data/fuzz/nondeterministic.gen -o /tmp/des-auv-cli-codegen"]),
    ("des-auv synth", "The supremal controllable nonblocking supervisor (supcon) of a plant "
     "and a specification — a file, or `--pattern`/`--bound` for \"the pattern repeats at "
     "most K times in a row\".  `--live`: a supervisor under which every run passes "
     "progress infinitely often (Büchi synthesis; cycles no supervisor can break are "
     "reported as lassos; `--forcible` lets it force its orders); `--complete`: no "
     "deadlock either (libFAUDES's SupConCmpl); `--observable`: under partial observation "
     "(supremal controllable and normal, libFAUDES's SupConNorm).  See "
     "[synthesis.md](synthesis.md).  Exit 1 when it is empty.",
     ["des-auv synth --help",
      "des-auv synth specs/G.yaml --pattern s12,s24,s41 --bound 2 -o /tmp/supG.yaml",
      "des-auv synth tests/data/all_uncontrollable_G.yaml --pattern s12,s24,s41 --bound 2",
      "des-auv synth specs/Gc.yaml --pattern s12,s24,s41 --bound 2 --uncontrollable "
      "s12,s24,s41 --certificate /tmp/supGc.json",
      "python proofs/checker.py /tmp/supGc.json",
      "des-auv synth specs/G.yaml --live --progress S5 --json",
      "des-auv synth specs/Gc.yaml --live --progress sg,SR --forcible "
      "s10,s40,s50,s80,s01,s19,s29,s39,s49,s59,s69,s79,s89,s90,s0r,s9r",
      "des-auv synth specs/G.yaml --complete --pattern s12,s24,s41 --bound 2",
      "des-auv synth specs/G.yaml --observable s12,s13,s41,s51 --pattern s12,s24,s41 "
      "--bound 2"]),
    ("des-auv reduce", "Supervisor reduction (Su & Wonham 2004): merge control-consistent "
     "states; the closed loop with the plant is compared (marked and generated languages) "
     "before anything is written.  The cells say which states were merged.  Plant first, "
     "as libFAUDES's `SupReduce(plant, supervisor)`: the order of the release before "
     "(supervisor first) is refused with the command that works.",
     ["des-auv reduce --help",
      "des-auv synth specs/G.yaml --pattern s12,s24,s41 --bound 2 -o /tmp/supG.yaml",
      "des-auv reduce specs/G.yaml /tmp/supG.yaml -o /tmp/supG-reduced.yaml",
      "des-auv reduce specs/G.yaml /tmp/supG.yaml --json",
      "des-auv reduce /tmp/supG.yaml specs/G.yaml"]),
    ("des-auv diagnose", "Diagnosability of a fault event (Sampath et al. 1995) with the "
     "verifier of Jiang et al. (2001); when it fails, a faulty run and a fault-free run "
     "that look alike for ever.",
     ["des-auv diagnose --help",
      "des-auv diagnose tests/data/diagnosis/sonar_silent.yaml --fault sonar_fail",
      "des-auv diagnose tests/data/diagnosis/sonar_watchdog.yaml --fault sonar_fail",
      "des-auv diagnose tests/data/diagnosis/sonar_watchdog.yaml --fault sonar_fail "
      "--observable cruise,obstacle,turn --json"]),
    ("des-auv render", "Diagrams through Graphviz: marked states double, an entry arrow on the "
     "initial state, controllable events solid with a tick, uncontrollable dashed, a legend; "
     "`--highlight` draws a witness in red; `--supervisor` draws the closed loop with the "
     "events the supervisor disables greyed.  `-o -` prints the DOT.",
     ["des-auv render --help",
      "des-auv render specs/G.yaml -o /tmp/G.svg --highlight cycle=s12,s24,s41",
      "des-auv render specs/Gc.yaml --supervisor specs/M.yaml -o /tmp/loop.png",
      "des-auv render specs/F.yaml -o -"]),
    ("des-auv convert", "Between formats by extension (or `--from`/`--to`); `-` is standard "
     "input or output.  What the target format cannot carry is said on stderr (see "
     "[formats.md](formats.md)).",
     ["des-auv convert --help",
      "des-auv convert specs/G.yaml /tmp/G.wmod",
      "des-auv convert tests/data/supremica_machine.wmod#machine - --to fsm",
      "des-auv convert tests/data/tct_machine.ADS /tmp/machine.gen",
      "des-auv convert specs/F.yaml -"
      " --to promela"]),
    ("des-auv info", "Sizes, the alphabet with its partition, the initial and marked states.",
     ["des-auv info specs/Gc.yaml",
      "des-auv info tests/data/supremica_machine.wmod#at_most_one_break --json"]),
    ("des-auv simulate", "Run a scenario of `sim/scenarios/` (or any scenario file) in "
     "closed loop — Gc under the supervisor M by default, G alone with `--no-supervisor`, "
     "one behaviour or a schedule with `--behaviour` — and write the trace (CSV, JSON), the "
     "event logs, the planned paths, the metrics and the figures.  Exit 1 when the run "
     "misses the scene's expected outcome.  `--vehicle-model remus6dof` runs the 6-DOF "
     "REMUS 100 instead of the reduced model, `--sonar-model beam` sonars with beam "
     "patterns (docs/simulator.md).",
     ["des-auv simulate --help",
      "des-auv simulate paper_semi_closed -o /tmp/semi",
      "des-auv simulate paper_semi_closed --no-supervisor --no-figures -o /tmp/semi_G",
      "des-auv simulate paper_semi_closed --vehicle-model remus6dof --sonar-model beam "
      "--no-figures -o /tmp/semi_6dof",
      "des-auv simulate paper_two_cubes --no-figures",
      "des-auv simulate cube_ahead --json",
      "des-auv simulate paper_two_cubes --behaviour 'holding-distance + holding-altitude' "
      "--duration 300 -o /tmp/run",
      "des-auv simulate tests/data/bad_scene.yaml"]),
    ("des-auv scenarios", "The scenario library: `list` shows each scene and its expected "
     "outcome; `run` runs scenes in worker processes (a progress bar on stderr), prints the "
     "results table and exits 1 if any scene misses its expected outcome.  The table of the "
     "whole library is in [simulator.md](simulator.md#results-of-the-scenario-library).",
     ["des-auv scenarios --help",
      "des-auv scenarios list",
      "des-auv scenarios run cube_ahead u_trap wall_across_30 concave_corner -j 1",
      "des-auv scenarios run nope"]),
    ("des-auv campaign", "`campaign run FILE…` samples scenes of scene families "
     "(`sim/families/*.yaml`, or a campaign file weighing several: "
     "`sim/families/standard.yaml`) and runs each in closed loop on `dask.distributed` (a "
     "LocalCluster of one worker per core, or `--scheduler`).  One row per run in "
     "`rows.jsonl` as it finishes, `rows.parquet` and `rows.csv` at the end, failing runs' "
     "traces in `traces/`; `campaign resume DIR` finishes a campaign that was stopped; "
     "`campaign report DIR` prints the statistics (Markdown, PNG figures beside it).  A "
     "campaign measures rates, so a run that misses is data, not a failed command: exit 0 "
     "when every run finished, 3 when a run raised (a bug; its row says where), 130 when "
     "interrupted.  The standard campaign's results are in [campaigns.md](campaigns.md).",
     ["des-auv campaign --help",
      "des-auv campaign run --help",
      "des-auv campaign run tests/data/families/short_cubes.yaml "
      "tests/data/families/short_u.yaml --runs 2 --modes supervised,G "
      "-o /tmp/des-auv-cli-campaign --quiet",
      "des-auv campaign report /tmp/des-auv-cli-campaign",
      "des-auv campaign resume /tmp/des-auv-cli-campaign --quiet --no-report",
      "des-auv campaign run tests/data/families/short_cubes.yaml --modes H"]),
    ("des-auv report", "One self-contained HTML page (inline SVG, CSS and script; its "
     "Content Security Policy lets the browser fetch nothing): each model drawn and "
     "searchable, a click on a state shows its transitions and why it looks as it does, "
     "the check and verify verdicts as tables, each failing property's witness stepped "
     "through the diagram (→ / ← keys), des-auv prove's certificates with what the checker "
     "says of each now, a campaign's rates with Wilson intervals and its failing runs, and "
     "a run with a time slider.  Tested in headless Chromium; see "
     "[index.md](index.md#see-it-the-html-report).",
     ["des-auv report --help",
      "des-auv report specs/G.yaml specs/Gc.yaml --supervisor specs/M.yaml --run /tmp/semi "
      "--campaign /tmp/des-auv-cli-campaign -o /tmp/des-auv-report.html",
      "des-auv report specs/G.yaml --supervisor specs/M.yaml -o /tmp/des-auv-report.html"]),
    ("Machine-readable output", "`--json` prints one object; `ok`, `unreachable`, "
     "`blocking`, `deadlocks`, `sccs` and `livelocks` are always present (event names are "
     "the declared ids).",
     ["des-auv check specs/F.yaml --json"]),
    ("Many components: --symbolic, --compositional", "`check` and `synth` on a set of "
     "components — several files, or a Waters module of many — without building the "
     "product: on BDDs (`--symbolic`: nonblocking with exact state counts, supcon) or by "
     "conflict-preserving abstraction (`--compositional`: nonblocking, the counterexample "
     "string expanded back to the real events).  The families come from "
     "`python -m benchmarks.families NAME SIZE… -o FILE.wmod`; the engines, their choices "
     "and their limits are in [symbolic.md](symbolic.md).",
     ["des-auv check --symbolic tests/data/families/philosophers6.wmod",
      "des-auv check --compositional tests/data/families/philosophers6.wmod",
      "des-auv check --symbolic tests/data/families/transfer_line5.wmod",
      "des-auv check --compositional tests/data/families/agv3.wmod --json",
      "des-auv synth --symbolic tests/data/families/transfer_line5.wmod -o /tmp/line5.yaml",
      "des-auv synth --symbolic tests/data/families/agv3.wmod --json",
      "des-auv check tests/data/families/philosophers6.wmod"]),
    ("Errors", "A user error is one line naming the file and line, exit code 2.",
     ["des-auv check tests/data/bad_unknown_event.yaml",
      "des-auv check tests/data/bad_nondeterministic.yaml",
      "des-auv check nope.yaml",
      "des-auv check specs/G.yaml --progress s99",
      "des-auv verify specs/G.yaml",
      "des-auv convert tests/data/supremica_machine.wmod /tmp/x.yaml",
      "des-auv render specs/G.yaml -o /tmp/G.svg --highlight livelock=99"]),
]


def stable(text: str) -> str:
    """Wall-clock figures vary from run to run; the page shows them as ‹t›."""
    text = re.sub(r"\d+(\.\d+)? s with (\d+) worker", r"‹t› s with \2 worker", text)
    text = re.sub(r"\(\d+ s this session\)", "(‹t› s this session)", text)
    text = re.sub(r"in [\d.]+ worker-minutes: \d+×", "in ‹t› worker-minutes: ‹x›×", text)
    text = re.sub(r"^(des-auv (?:check|synth) --(?:symbolic|compositional):.*?)\d+\.\d+ s",
                  r"\1‹t› s", text, flags=re.MULTILINE)
    text = re.sub(r'"seconds": [\d.]+', '"seconds": ‹t›', text)
    return re.sub(r'"(wall_time|speed_up)": [\d.]+', r'"\1": ‹t›', text)


# the environment the page is written for: its width, and no virtualenv on PATH
ENV = {"COLUMNS": "100", "PATH": "/usr/bin:/bin"}


def run(cmd: str) -> tuple[int, str]:
    argv = shlex.split(cmd)
    if argv[:2] == ["python", "proofs/checker.py"]:  # the independent checker, beside
        proc = subprocess.run([sys.executable, *argv[1:]], cwd=ROOT, capture_output=True,
                              text=True)
        return proc.returncode, proc.stdout + proc.stderr
    assert argv[0] == "des-auv"
    if argv[1] == "campaign":
        if "-o" in argv:  # a fresh campaign folder each time
            shutil.rmtree(argv[argv.index("-o") + 1], ignore_errors=True)
        proc = subprocess.run([sys.executable, "-m", "des_auv", *argv[1:]], cwd=ROOT,
                              capture_output=True, text=True, env=ENV)
        return proc.returncode, stable(proc.stdout + proc.stderr)
    rc, out, err = _in_process(argv[1:])
    return rc, stable(out + err)


def _in_process(args: list[str]) -> tuple[int, str, str]:
    """``des-auv ARGS`` through the entry point's ``main``, in ROOT, under ENV."""
    from des_auv.cli import main

    out, err = _capture(), _capture()
    saved_env, saved_cwd = dict(os.environ), Path.cwd()
    os.environ.clear()
    os.environ.update(ENV)
    os.chdir(ROOT)
    try:
        with warnings.catch_warnings(), contextlib.redirect_stdout(out), \
                contextlib.redirect_stderr(err):
            warnings.resetwarnings()  # a fresh process's filters: each command warns anew
            for quiet in (DeprecationWarning, PendingDeprecationWarning, ImportWarning,
                          ResourceWarning):
                warnings.simplefilter("ignore", quiet)
            rc = main(args)
    finally:
        os.chdir(saved_cwd)
        os.environ.clear()
        os.environ.update(saved_env)
    return rc, _text(out), _text(err)


def _capture() -> io.TextIOWrapper:
    # a text stream with a binary buffer beneath, as sys.stdout has
    return io.TextIOWrapper(io.BytesIO(), encoding="utf-8", newline="\n")


def _text(stream: io.TextIOWrapper) -> str:
    stream.flush()
    buf = stream.buffer
    assert isinstance(buf, io.BytesIO)
    return buf.getvalue().decode("utf-8")


def render() -> str:
    out = [INTRO]
    for title, text, cmds in SECTIONS:
        out.append(f"\n## {title}\n\n{text}\n")
        for cmd in cmds:
            rc, text_out = run(cmd)
            out.append(f"\n```console\n$ {cmd}\n{text_out.rstrip()}\n```\n"
                       f"exit code {rc}\n")
    return "".join(out)


if __name__ == "__main__":
    (ROOT / "docs" / "cli.md").write_text(render())
    print("wrote docs/cli.md")
