"""SPIN agrees (des_auv.io.promela): the Promela export, compiled by SPIN and a C compiler, finds a
non-progress cycle (``-DNP``, ``pan -l``) exactly when ``des-auv check`` finds a livelock,
and an invalid end state exactly when it finds a deadlock — on G, Gc, F, M/Gc, the
mutants' closed loops and 200 random automata; SPIN's trail, replayed on des-auv's
automaton, is a run whose cycle returns where it starts and makes no progress.

The random automata are checked fifty to a model: each is exported as a proctype of its
own (``generate_promela(proc=, tag=)``) and an ``init`` runs one of them, so the model's
state space is the automata's side by side, disjoint below the choice; ``pan -c0 -e``
reports every error with a trail, and each trail names the automaton it ran.  Two C
builds per fifty instead of per automaton: compiling pan.c is the cost.

SPIN comes from Debian's ``spin`` package (the Makefile installs it, with gcc and tcc, as it
does Graphviz); without it these tests are skipped, saying so.  pan.c is compiled by tcc
when there is one — a closed loop's pan.c in 0.1 s where gcc -O0 takes 5 s; the search is
SPIN's either way — else by gcc."""

from __future__ import annotations

import random
import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv.check import check
from des_auv.io.promela import generate_promela
from des_auv.supervisor import closed_loop, load_supervisor

from .strategies import automata

SPIN = shutil.which("spin")
CC = shutil.which("tcc") or shutil.which("gcc")
pytestmark = pytest.mark.skipif(
    not (SPIN and CC), reason="SPIN cross-check needs spin and a C compiler (Debian: "
                               "apt-get install spin tcc gcc; make test installs them "
                               "when it can)")
ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
MUTANTS = yaml.safe_load((Path(__file__).parent / "data" / "mutants.yaml").read_text())


Verdict = tuple[bool, bool, list[str], list[str]]
CFLAGS = ["-w"] if CC and CC.endswith("tcc") else ["-O0", "-w"]
BATCH = 50  # random automata per model


def _build(work: Path) -> None:
    subprocess.run([SPIN, "-a", "m.pml"], cwd=work, check=True, capture_output=True)
    # two searches, two compilations: -DNP's never claim disables the end-state check
    for flag, exe in (("-DNP", "pan_np"), ("-DSAFETY", "pan_end")):
        subprocess.run([CC, *CFLAGS, flag, "-o", exe, "pan.c"], cwd=work, check=True)


def _search(work: Path, exe: str, *args: str) -> str:
    out = subprocess.run([f"./{exe}", *args, "-m1000000"], cwd=work, capture_output=True,
                         text=True).stdout
    assert "max search depth too small" not in out, out  # the search was exhaustive
    return out


def _replay(work: Path, trail: int | None = None) -> tuple[str | None, list[str], list[str]]:
    """The trail's automaton (its ``C <tag>`` line, batched models only) and the events
    before and after START OF CYCLE."""
    flag = "-t" if trail is None else f"-t{trail}"
    text = subprocess.run([SPIN, flag, "m.pml"], cwd=work, capture_output=True,
                          text=True).stdout
    tag: str | None = None
    prefix: list[str] = []
    cycle: list[str] = []
    now = prefix
    for line in text.splitlines():
        t = line.strip()
        if t.startswith("C "):
            tag = t[2:]
        elif "START OF CYCLE" in t:
            now = cycle
        elif t.startswith("E "):
            ev = t[2:]
            if tag is not None:  # "E <tag> <event>": the automaton the choice ran
                own, ev = ev.split(" ", 1)
                assert own == tag, (own, tag)
            now.append(ev)
    return tag, prefix, cycle


def spin_verdict(aut: des_auv.Automaton, work: Path) -> Verdict:
    """(non-progress cycle?, invalid end state?, the trail's prefix and cycle) of the
    automaton's own model (one active process)."""
    work.mkdir(parents=True, exist_ok=True)
    (work / "m.pml").write_text(generate_promela(aut))
    _build(work)
    # the report's header lists the searches; an error reads "pan:1: non-progress cycle"
    npc = _search(work, "pan_np", "-l")
    cycle_found = re.search(r"pan:\d+: non-progress cycle", npc) is not None
    prefix, cycle = _replay(work)[1:] if cycle_found else ([], [])
    end = _search(work, "pan_end")
    return (cycle_found, re.search(r"pan:\d+: invalid end state", end) is not None, prefix,
            cycle)


def spin_verdicts_batched(auts: list[des_auv.Automaton], work: Path) -> list[Verdict]:
    """The verdicts of many automata from one model: each a proctype, ``init`` runs one
    (printing ``C <i>``); every error's trail (``-c0 -e``) names the automaton it ran."""
    work.mkdir(parents=True, exist_ok=True)
    procs = [generate_promela(a, proc=f"P{i}", tag=str(i)) for i, a in enumerate(auts)]
    choice = "".join(f'  :: printf("C {i}\\n"); run P{i}()\n' for i in range(len(auts)))
    (work / "m.pml").write_text("\n".join(procs) + f"\ninit {{\n  if\n{choice}  fi\n}}\n")
    _build(work)
    found: list[dict[int, tuple[list[str], list[str]]]] = []
    for exe, args in (("pan_np", ["-l"]), ("pan_end", [])):
        for old in work.glob("m.pml*.trail"):
            old.unlink()
        out = _search(work, exe, *args, "-c0", "-e")
        errors = int(re.search(r"errors: (\d+)", out).group(1))  # type: ignore[union-attr]
        assert len(list(work.glob("m.pml*.trail"))) == errors, out
        runs: dict[int, tuple[list[str], list[str]]] = {}
        for k in range(1, errors + 1):
            tag, prefix, cycle = _replay(work, k)
            assert tag is not None, k
            runs.setdefault(int(tag), (prefix, cycle))
        found.append(runs)
    cycles, ends = found
    return [(i in cycles, i in ends, *cycles.get(i, ([], []))) for i in range(len(auts))]


def _agree_all(auts: list[des_auv.Automaton], work: Path, batched: bool = False) -> None:
    """SPIN on each — or on fifty to a model — two at a time (the C builds are most of the
    cost), then the comparison."""
    if batched:
        chunks = [auts[i:i + BATCH] for i in range(0, len(auts), BATCH)]
        with ThreadPoolExecutor(2) as pool:
            parts = list(pool.map(lambda ic: spin_verdicts_batched(ic[1], work / f"b{ic[0]}"),
                                  enumerate(chunks)))
        verdicts = [v for part in parts for v in part]
    else:
        with ThreadPoolExecutor(2) as pool:
            verdicts = list(pool.map(lambda ia: spin_verdict(ia[1], work / str(ia[0])),
                                     enumerate(auts)))
    for aut, verdict in zip(auts, verdicts, strict=True):
        _agree(aut, verdict)


def _agree(aut: des_auv.Automaton, verdict: Verdict) -> None:
    rep = check(aut)
    cyc, bad_end, prefix, cycle = verdict
    assert cyc == rep.livelock.found, (aut.name, cyc, rep.livelock.found)
    assert bad_end == (rep.deadlock_count > 0), (aut.name, bad_end, rep.deadlock_count)
    if cyc:
        # SPIN's trail is a real run of des-auv's automaton, with the same kind of cycle
        q = aut.run(prefix)
        assert q is not None and cycle and aut.run(cycle, q) == q, (prefix, cycle)
        prog = rep.progress
        p_states = set(aut.marked) if prog is None else set(prog.states)
        p_events = set() if prog is None else set(prog.events)
        p = q
        for e in cycle:
            assert e not in p_events and aut.states[p] not in p_states
            p = aut.run([e], p)


@pytest.mark.parametrize("name", ["G", "Gc", "F"])
def test_spin_agrees_on_the_paper_automata(name, tmp_path):
    _agree_all([des_auv.load(SPECS / f"{name}.yaml")], tmp_path)


def test_spin_agrees_on_the_closed_loop(tmp_path):
    loop = closed_loop(des_auv.load(SPECS / "Gc.yaml"), load_supervisor(SPECS / "M.yaml"))
    _agree_all([loop], tmp_path)


def test_spin_agrees_on_the_mutants_closed_loops(tmp_path):
    text = (SPECS / "M.yaml").read_text()
    loops = []
    for m in MUTANTS:
        d = tmp_path / m["name"]
        d.mkdir()
        for f in ("F.yaml", "Gc.yaml", "G.yaml"):
            (d / f).write_text((SPECS / f).read_text())
        (d / "M.yaml").write_text(text.replace(m["replace"], m["with"], 1))
        loops.append(closed_loop(des_auv.load(d / "Gc.yaml"), load_supervisor(d / "M.yaml")))
    _agree_all(loops, tmp_path / "spin")


def _random_automaton(rng: random.Random, i: int) -> des_auv.Automaton:
    n, k = rng.randint(1, 7), rng.randint(1, 3)
    events = [des_auv.Event(f"e{j}", controllable=rng.random() < 0.5) for j in range(k)]
    p = rng.uniform(0.1, 0.8)
    trans = [(f"q{q}", f"e{j}", f"q{rng.randrange(n)}") for q in range(n) for j in range(k)
             if rng.random() < p]
    marked = [f"q{q}" for q in range(n) if rng.random() < 0.4]
    progress = None
    if rng.random() < 0.4:  # a declared progress: some events, some states
        progress = des_auv.Progress(frozenset(e.name for e in events if rng.random() < 0.3),
                                    frozenset(f"q{q}" for q in range(n)
                                              if rng.random() < 0.2))
    return des_auv.Automaton([f"q{q}" for q in range(n)], events, trans,
                             f"q{rng.randrange(n)}", marked, name=f"rand{i}",
                             progress=progress)


def test_spin_agrees_on_200_random_automata(tmp_path):
    rng = random.Random(14)
    auts = [_random_automaton(rng, i) for i in range(200)]
    assert sum(check(a).livelock.found for a in auts) not in (0, 200)  # both verdicts
    assert any(check(a).deadlock_count for a in auts)
    _agree_all(auts, tmp_path, batched=True)


@settings(max_examples=3, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(automata(max_states=6, max_events=3), min_size=1, max_size=20))
def test_spin_agrees_on_generated_automata(tmp_path_factory, auts):
    _agree_all(auts, tmp_path_factory.mktemp("spinh"), batched=True)


def test_the_export_names_states_and_events(tmp_path):
    text = generate_promela(des_auv.load(SPECS / "G.yaml"))
    assert text.count("active proctype") == 1
    assert "end_0: S_0:" in text  # S1 is marked: a valid end state
    assert 'printf("E s12\\n"); goto S_1' in text
    assert main_convert(tmp_path) == 0


def main_convert(tmp_path: Path) -> int:
    from des_auv.cli import main

    return main(["convert", str(SPECS / "Gc.yaml"), str(tmp_path / "Gc.pml")])
