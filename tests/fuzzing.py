"""A fuzz harness: mutated inputs through every command, each judged by what a user must
never see — exit 3, a traceback, more than 10 s, more than 1 GB.

Each case writes its files into a fresh folder and runs ``des_auv.cli.main(argv)`` in a
worker process (forked, so des-auv is imported once) under a 10 s alarm, with its peak
resident memory measured (the kernel's high-water mark, reset before each case), so a
hang, a blow-up and an escaped exception are all caught and named.  Used by
tests/test_fuzz.py (a corpus in tests/data/fuzz/ plus Hypothesis mutations of it) and
by ``python tests/fuzzing.py`` for long campaigns.
"""

from __future__ import annotations

import io
import multiprocessing as mp
import os
import random
import signal
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Iterator, Sequence
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
CORPUS = HERE / "data" / "fuzz"
# each crafted file's exit code and error line, command by command (python
# tests/fuzzing.py --pin writes it; tests/test_fuzz.py holds every run to it)
PINNED = HERE / "data" / "fuzz_pinned.json"
TIME_LIMIT = 10.0  # seconds
MEMORY_LIMIT = 1 << 30  # bytes of peak memory above the worker's start

# The commands a file of each kind goes through: {f} is the file, {o} an output path.
AUTOMATON_COMMANDS = [
    ["check", "{f}"], ["check", "{f}", "--json"], ["info", "{f}"], ["info", "{f}", "--json"],
    *[["convert", "{f}", "{o}." + ext] for ext in
      ("yaml", "json", "gen", "wmod", "fsm", "ads", "cif", "xml", "dot")],
    ["convert", "{f}", "-", "--to", "json"],
    ["render", "{f}", "-o", "-"], ["render", "{f}", "-o", "{o}.svg", "--highlight", "livelock"],
    ["synth", "{f}", "{f}", "-o", "{o}.yaml"],
    ["verify", "{f}", "--pattern", "a,b", "--bound", "2"],
    ["codegen", "{f}", "--prefix", "p", "-o", "{o}"],
]
SUPERVISOR_COMMANDS = [["verify", "{dir}/Gc.yaml", "--supervisor", "{f}"],
                       ["render", "{dir}/Gc.yaml", "--supervisor", "{f}", "-o", "-"],
                       ["codegen", "{dir}/Gc.yaml", "--supervisor", "{f}", "-o", "{o}"]]
SCENE_COMMANDS = [["simulate", "{f}", "--duration", "30", "--no-figures", "-o", "{o}"],
                  ["simulate", "{f}", "--duration", "20", "--no-supervisor", "--json"]]
KIND_COMMANDS = {"automaton": AUTOMATON_COMMANDS, "supervisor": SUPERVISOR_COMMANDS,
                 "scene": SCENE_COMMANDS, "controller": [["__controller__", "{f}"]]}


def kind_of(name: str) -> str:
    for prefix in ("supervisor", "scene", "controller"):
        if name.startswith(prefix):
            return prefix
    return "automaton"


@dataclass
class Case:
    name: str  # the file name (its extension picks the format)
    data: bytes
    argv: list[str]
    extra: dict[str, bytes] | None = None  # other files beside it (e.g. F.yaml)


@dataclass
class Outcome:
    case: str
    argv: list[str]
    rc: int
    seconds: float
    peak_bytes: int
    stderr: str
    problem: str = ""  # empty: the case behaved
    said: str = ""  # the first 'error:' line, its folder written {dir}

    @property
    def ok(self) -> bool:
        return not self.problem


class _Alarm(BaseException):
    pass


def _on_alarm(signum: int, frame: object) -> None:
    raise _Alarm


def _run_controller(path: str) -> int:
    from des_auv.errors import DesError
    from sim.control.fuzzy import load_controller

    try:
        load_controller(path)
    except DesError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return 2
    return 0


def _rss_kib(field: str) -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return 0


def _reset_peak_rss() -> bool:
    """Reset the kernel's peak-RSS mark (Linux ≥ 4.0); False where it cannot be done."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def run_case(case: Case) -> Outcome:
    """One case in this process (call it in a worker)."""
    from des_auv.cli import main

    with tempfile.TemporaryDirectory(prefix="desauv-fuzz-") as tmp:
        d = Path(tmp)
        (d / case.name).write_bytes(case.data)
        for n, b in (case.extra or {}).items():
            (d / n).write_bytes(b)
        argv = [a.replace("{f}", str(d / case.name)).replace("{o}", str(d / "out"))
                .replace("{dir}", str(d)) for a in case.argv]
        out, err = io.StringIO(), io.StringIO()
        old = signal.signal(signal.SIGALRM, _on_alarm)
        signal.setitimer(signal.ITIMER_REAL, TIME_LIMIT)
        # The kernel's peak RSS where it can be reset (cheap); else the traced heap
        # (numpy reports its buffers to tracemalloc), which slows Python several-fold.
        by_rss = _reset_peak_rss()
        base = _rss_kib("VmRSS") * 1024 if by_rss else 0
        if not by_rss:
            tracemalloc.start()
        t0 = time.perf_counter()
        problem = ""
        rc = -1
        cwd = os.getcwd()
        try:
            os.chdir(d)
            with redirect_stdout(out), redirect_stderr(err):
                rc = _run_controller(argv[1]) if argv[0] == "__controller__" else main(argv)
        except _Alarm:
            problem = f"more than {TIME_LIMIT:g} s"
        except BaseException as exc:  # noqa: BLE001 - what escapes main is the finding
            problem = f"escaped {type(exc).__name__}: {exc}"[:300]
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
            seconds = time.perf_counter() - t0
            if by_rss:
                peak = max(0, _rss_kib("VmHWM") * 1024 - base)
            else:
                _, peak = tracemalloc.get_traced_memory()
                tracemalloc.stop()
            os.chdir(cwd)
        text = err.getvalue()
        said = next((ln for ln in text.splitlines() if ln.startswith("error")), "")
        said = said.replace(str(d), "{dir}").replace(os.path.realpath(d), "{dir}")
        if not problem:
            if rc == 3 or "Traceback" in text or "internal error" in text:
                problem = "internal error: " + text.strip().splitlines()[-1][:300] if text \
                    else "exit 3"
            elif rc not in (0, 1, 2, 130):
                problem = f"exit code {rc}"
            elif "out of memory" in text:
                problem = "ran out of memory"
        if not problem and peak > MEMORY_LIMIT:
            problem = f"{peak / 2**20:.0f} MB of heap"
        return Outcome(case.name, case.argv, rc, seconds, peak, text[-2000:], problem, said)


def run_cases(cases: Sequence[Case], workers: int = 2) -> list[Outcome]:
    """Cases in forked worker processes (a crash of one worker is a finding too)."""
    ctx = mp.get_context("fork")
    out: list[Outcome] = []
    with ctx.Pool(workers, maxtasksperchild=200) as pool:
        results = [pool.apply_async(run_case, (c,)) for c in cases]
        for c, r in zip(cases, results, strict=True):
            try:
                out.append(r.get(timeout=TIME_LIMIT * 6))
            except mp.TimeoutError:
                out.append(Outcome(c.name, c.argv, -1, TIME_LIMIT * 6, 0, "",
                                   "the worker hung beyond its alarm"))
            except Exception as exc:  # noqa: BLE001 - a worker that died
                out.append(Outcome(c.name, c.argv, -1, 0, 0, "", f"worker died: {exc}"))
    return out


# --------------------------------------------------------------------------- mutations
SPICE = ['"', "'", "<", ">", "&", "%", "#", "\x00", "\t", "\n", "ü", "Σ", "\u202e", "{", "}",
         "[", "]", ",", ":", "-", "*", "&a", "*a", "!!binary", "9" * 5000, "-1", "1e999",
         ".nan", "0x1F", "true", "<States>", "</TransRel>", "<Consecutive> 1 99999999 "
         "</Consecutive>", "1e308", "99999999999999999999", "  ", "~", "null", "@", "$",
         "def", "disc int[0..1000000000] x;", "..", "&lt;", "\r", "\ufeff", "\\"]


def mutate(data: bytes, rng: random.Random) -> bytes:
    """One random edit: drop, repeat or swap lines, truncate, splice in a spicy token,
    replace a number, flip bytes."""
    text = data.decode("utf-8", errors="surrogateescape")
    lines = text.splitlines(keepends=True) or [""]
    op = rng.randrange(8)
    if op == 0 and len(lines) > 1:
        del lines[rng.randrange(len(lines))]
    elif op == 1:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i] * rng.choice((1, 2, 50)))
    elif op == 2 and len(lines) > 1:
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 3:
        cut = rng.randrange(len(text) + 1)
        return text[:cut].encode("utf-8", errors="surrogateescape")
    elif op in (4, 5):
        i = rng.randrange(len(lines))
        pos = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:pos] + rng.choice(SPICE) + lines[i][pos:]
    elif op == 6:
        import re

        nums = list(re.finditer(r"-?\d+(\.\d+)?", text))
        if nums:
            m = rng.choice(nums)
            rep = rng.choice(["0", "-1", "1e9", "99999999999", "-0.5", "1e300", "3.5",
                              "2147483648", "100000000", "nan"])
            return (text[:m.start()] + rep + text[m.end():]).encode("utf-8",
                                                                     errors="surrogateescape")
    else:
        b = bytearray(data)
        for _ in range(rng.randrange(1, 4)):
            if b:
                b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b)
    return "".join(lines).encode("utf-8", errors="surrogateescape")


REFERENCE = HERE / "data"  # the reference example of each format, seeds too


def corpus() -> dict[str, bytes]:
    """The crafted inputs of tests/data/fuzz/ and the reference files of tests/data/."""
    files = sorted(REFERENCE.iterdir()) + sorted(CORPUS.iterdir())
    return {p.name: p.read_bytes() for p in files if p.is_file()}


SIDE_FILES = ("F.yaml", "Gc.yaml")


def cases_for(name: str, data: bytes, files: dict[str, bytes],
              commands: list[list[str]] | None = None) -> Iterator[Case]:
    extra = {n: files[n] for n in SIDE_FILES if n in files and n != name}
    for argv in commands or KIND_COMMANDS[kind_of(name)]:
        yield Case(name, data, list(argv), extra)


def campaign(n: int, seed: int = 0, workers: int = 2) -> list[tuple[Case, Outcome]]:
    """n mutated cases over the corpus and every command of each file's kind."""
    rng = random.Random(seed)
    files = corpus()
    names = [k for k in files if k not in SIDE_FILES]
    cases: list[Case] = []
    while len(cases) < n:
        name = rng.choice(names)
        data = files[name]
        for _ in range(rng.randrange(1, 4)):
            data = mutate(data, rng)
        cmds = KIND_COMMANDS[kind_of(name)]
        cases.append(Case(name, data, list(rng.choice(cmds)),
                          {k: files[k] for k in SIDE_FILES if k in files}))
    return list(zip(cases, run_cases(cases, workers), strict=True))


def crafted() -> list[str]:
    """The crafted files of tests/data/fuzz/ (the side files aside)."""
    return sorted(p.name for p in CORPUS.iterdir() if p.is_file() and p.name not in SIDE_FILES)


def pin(workers: int = 2) -> dict[str, dict[str, list[object]]]:
    """Every crafted file through every command of its kind: {file: {command: [exit
    code, error line]}} — what tests/test_fuzz.py expects, written by --pin."""
    files = corpus()
    cases = [c for n in crafted() for c in cases_for(n, files[n], files)]
    out: dict[str, dict[str, list[object]]] = {}
    for c, o in zip(cases, run_cases(cases, workers), strict=True):
        if not o.ok:
            raise SystemExit(f"{c.name} {' '.join(c.argv)}: {o.problem} — fix it, then pin")
        out.setdefault(c.name, {})[" ".join(c.argv)] = [o.rc, o.said]
    return out


def main(argv: list[str] | None = None) -> int:
    import argparse
    import json

    ap = argparse.ArgumentParser(description="fuzz des-auv's commands")
    ap.add_argument("--pin", action="store_true",
                    help=f"write {PINNED.relative_to(HERE.parent)}: each crafted file's exit "
                         "code and error line, command by command")
    ap.add_argument("-n", type=int, default=500)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--save", type=Path, help="write each failing input here")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(HERE.parent))
    if args.pin:
        PINNED.write_text(json.dumps(pin(args.j), indent=1, ensure_ascii=False) + "\n",
                          encoding="utf-8")
        print(f"wrote {PINNED}")
        return 0
    pairs = campaign(args.n, args.seed, args.j)
    res = [r for _, r in pairs]
    bad = [r for r in res if not r.ok]
    if args.save:
        args.save.mkdir(parents=True, exist_ok=True)
        for k, (c, r) in enumerate(pairs):
            if not r.ok:
                (args.save / f"{k:05d}_{c.name}").write_bytes(c.data)
                (args.save / f"{k:05d}_{c.name}.argv").write_text(" ".join(c.argv) + "\n"
                                                                  + r.problem + "\n")
    classes: dict[str, list[Outcome]] = {}
    for r in bad:
        classes.setdefault(r.problem.split(":")[0] + ": " + r.problem.split(":")[-1][:80],
                           []).append(r)
    for k, rs in sorted(classes.items(), key=lambda kv: -len(kv[1])):
        print(f"{len(rs):5}  {k}   e.g. {rs[0].case} {' '.join(rs[0].argv)}")
    slow = sorted(res, key=lambda r: -r.seconds)[:3]
    print(f"{len(res)} cases, {len(bad)} problems in {len(classes)} classes; slowest "
          + ", ".join(f"{r.seconds:.1f} s ({r.case} {r.argv[0]})" for r in slow)
          + f"; peak heap {max(r.peak_bytes for r in res) / 2**20:.0f} MB")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
