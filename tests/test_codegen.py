"""The generated C *is* the verified closed loop: compiled strictly by gcc and clang,
clean under cppcheck, free of run-time errors by Frama-C EVA, sanitised, linked with no
heap symbol — and, the point, bisimilar to the closed loop des-auv verifies (a
breadth-first search over the code's own states through its API, every event in every
state), equal to the Python runtime on simulated logs and on random strings with illegal
events mixed in, with teeth: a mutant of its tables fails."""

from __future__ import annotations

import re
import shutil
import subprocess
from collections import deque
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import des_auv
from des_auv.cli import main
from des_auv.codegen import Compiled, Generated, build, generate_c, write_c
from des_auv.resources import packaged_spec
from tests.conftest import SPECS
from testsupport.runtime_oracle import expected_due

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
HEAP = ("malloc", "calloc", "realloc", "free", "aligned_alloc")


def _need(tool: str) -> str:
    path = shutil.which(tool)
    if path is None:
        pytest.skip(f"{tool} is not installed (make test installs Debian's; apt-get install "
                    f"{'frama-c-base' if tool == 'frama-c' else tool})")
    return path


@pytest.fixture(scope="module")
def mgc() -> tuple[des_auv.Automaton, des_auv.SupervisorSpec, des_auv.Automaton]:
    Gc = des_auv.load_packaged("Gc")
    M = des_auv.load_supervisor(packaged_spec("M"))
    return Gc, M, des_auv.closed_loop(Gc, M)


@pytest.fixture(scope="module")
def synthesised() -> tuple[des_auv.Automaton, des_auv.Automaton]:
    G = des_auv.load_packaged("G")
    spec = des_auv.algorithms.patterns.pattern_spec(G.event_objects, ["s12", "s24", "s41"], 2)
    return G, des_auv.supcon(G, spec)


def _cases(mgc: Any, synthesised: Any) -> dict[str, Generated]:
    Gc, M, _ = mgc
    G, sup = synthesised
    return {"mgc": generate_c(Gc, M, prefix="mgc"),
            "syn": generate_c(G, sup, prefix="syn"),
            "mon": generate_c(G, None, prefix="mon", monitor=True),
            "red": generate_c(G, des_auv.reduce(G, sup), prefix="red")}


@pytest.fixture(scope="module")
def generated(mgc: Any, synthesised: Any) -> dict[str, Generated]:
    return _cases(mgc, synthesised)


@pytest.fixture(scope="module")
def compiled(generated: dict[str, Generated], tmp_path_factory: pytest.TempPathFactory
             ) -> dict[str, Compiled]:
    _need("gcc")
    out = tmp_path_factory.mktemp("lib")
    return {k: Compiled(build(g, folder=out / k), g.prefix) for k, g in generated.items()}


# --------------------------------------------------------------------------- as made
@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_compiles_strictly_and_links_no_heap(cc, generated, tmp_path):
    _need(cc)
    for g in generated.values():
        write_c(g, tmp_path)
        obj = tmp_path / f"{g.prefix}.o"
        proc = subprocess.run([cc, *STRICT, "-c", str(tmp_path / f"{g.prefix}.c"), "-o",
                               str(obj)], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        undefined = subprocess.run(["nm", "-u", str(obj)], capture_output=True,
                                   text=True).stdout.split()
        assert not [s for s in undefined if s.lstrip("_") in HEAP], undefined
        assert {s.lstrip("_") for s in undefined if not s.startswith("U")} <= {"strcmp"}


def test_clang_weverything_and_gcc_conversion_warnings_are_clean(generated, tmp_path):
    """Past the issue's flags: clang's every warning (but padding and C89's declaration
    order) and gcc's conversion, shadow and prototype warnings, as errors; and the code
    compiles as C++ too (a vehicle's executive may be C++)."""
    extra = {"clang": ["-Weverything", "-Wno-padded", "-Wno-declaration-after-statement"],
             "gcc": ["-Wconversion", "-Wsign-conversion", "-Wshadow", "-Wstrict-prototypes",
                     "-Wmissing-prototypes", "-Wcast-qual", "-Wundef"]}
    for cc, flags in extra.items():
        _need(cc)
        for g in generated.values():
            write_c(g, tmp_path)
            proc = subprocess.run([cc, *STRICT, *flags, "-c", str(tmp_path / f"{g.prefix}.c"),
                                   "-o", str(tmp_path / "x.o")], capture_output=True, text=True)
            assert proc.returncode == 0, (cc, proc.stderr)
    if shutil.which("g++"):
        g = generated["mgc"]
        proc = subprocess.run(["g++", "-x", "c++", "-std=c++11", "-Wall", "-Wextra", "-Werror",
                               "-c", str(tmp_path / f"{g.prefix}.c"), "-o",
                               str(tmp_path / "x.o")], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr


def test_cppcheck_finds_nothing(generated, tmp_path):
    _need("cppcheck")
    for g in generated.values():
        write_c(g, tmp_path)
        proc = subprocess.run(["cppcheck", "--enable=warning,style,performance,portability",
                               "--inconclusive", "--error-exitcode=1", "-q", "--std=c99",
                               str(tmp_path / f"{g.prefix}.c")],
                              capture_output=True, text=True)
        assert proc.returncode == 0 and not proc.stderr.strip(), proc.stderr


EVA_DRIVER = """
#include "__fc_builtin.h"
#include "{p}.h"
int main(void)
{{
    {p}_state s;
    char buf[80];
    int ids[8];
    {p}_init(&s);
    while (Frama_C_nondet(0, 1)) {{ /* any call order, any event id, any buffer */
        int id = Frama_C_interval(-100000, 100000);
        (void){p}_step(&s, id);
        (void){p}_enabled(&s, id);
        (void){p}_due(&s, ids, Frama_C_interval(0, 8));
        (void){p}_state_name(&s, buf, (size_t)Frama_C_interval(0, 80));
        (void){p}_event_name(id);
    }}
    (void){p}_event_id("s12");
    (void){p}_event_id(0);
    return {p}_n_events();
}}
"""


@pytest.mark.parametrize("case", ["mgc", "syn", "mon"])
def test_frama_c_eva_proves_no_run_time_error(case, generated, tmp_path):
    _need("frama-c")
    g = generated[case]
    write_c(g, tmp_path)
    (tmp_path / "driver.c").write_text(EVA_DRIVER.format(p=g.prefix))
    # (absolute paths: Frama-C reads relative ones against $PWD, not the working folder)
    proc = subprocess.run(["frama-c", "-eva", "-eva-precision", "1",
                           str(tmp_path / f"{g.prefix}.c"), str(tmp_path / "driver.c"),
                           f"-cpp-extra-args=-I{tmp_path}"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    summary = proc.stdout.split("ANALYSIS SUMMARY")[-1]
    assert "0 alarms generated" in summary, summary
    assert "100% coverage" in summary.split("statements reached")[0], summary


SAN_DRIVER = """
#include <stdio.h>
#include "{p}.h"
int main(void)
{{
    {p}_state s;
    char buf[8];
    int ids[2];
    unsigned long x = 12345u;
    long i;
    {p}_init(&s);
    for (i = 0; i < 200000; i++) {{
        int id;
        x = x * 6364136223846793005ul + 1442695040888963407ul;
        id = (int)((x >> 33) % (unsigned long)({p}_n_events() + 6)) - 3;
        (void){p}_enabled(&s, id);
        (void){p}_step(&s, id);
        (void){p}_due(&s, ids, (int)(i % 3));
        (void){p}_state_name(&s, buf, (size_t)(i % 9));
        (void){p}_event_name(id);
        if (i % 5000 == 0) {{ {p}_init(&s); }}
    }}
    printf("%d\\n", {p}_event_id("s12"));
    return 0;
}}
"""


def test_address_and_undefined_behaviour_sanitisers(generated, tmp_path):
    _need("gcc")
    for g in generated.values():
        write_c(g, tmp_path)
        (tmp_path / f"{g.prefix}_main.c").write_text(SAN_DRIVER.format(p=g.prefix))
        exe = tmp_path / f"{g.prefix}_san"
        proc = subprocess.run(["gcc", *STRICT, "-g", "-fsanitize=address,undefined",
                               "-fno-sanitize-recover=all", str(tmp_path / f"{g.prefix}.c"),
                               str(tmp_path / f"{g.prefix}_main.c"), "-I", str(tmp_path),
                               "-o", str(exe)], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
        assert run.returncode == 0 and "runtime error" not in run.stderr, run.stderr[-2000:]


# --------------------------------------------------------------------------- is the model
def bisimulation(code: Compiled, loop: des_auv.Automaton, plant: des_auv.Automaton,
                 sup: des_auv.SupervisorSpec | None) -> list[str]:
    """A breadth-first search over the code's reachable states (copying P_state), every
    event tried in every state, matched with the loop state by state: names, targets,
    refusals (whose), P_enabled, P_due.  The differences (empty: bisimilar)."""
    diffs: list[str] = []
    assert code.events == list(loop.events)
    start = code.new_state()
    seen = {code.state_name(start): loop.initial_index}
    if code.state_name(start) != loop.initial:
        return [f"initial {code.state_name(start)} != {loop.initial}"]
    todo = deque([(start, loop.initial_index)])
    composed = loop is not plant
    if composed:
        from des_auv.algorithms.compose import component_states

        names, digits = component_states(loop)
        ip = names.index(plant.name)
    while todo and len(diffs) < 20:
        s, q = todo.popleft()
        succ = dict(loop.successors(q))
        if code.due(s) != expected_due(loop, sup, q):
            diffs.append(f"{loop.states[q]}: due {code.due(s)}")
        for e in range(-2, loop.n_events + 2):
            t = code.copy(s)
            got = code.step(t, e)
            enabled = code.enabled(s, e)
            if e in succ:
                want_name = loop.states[succ[e]]
                if got != 0 or not enabled or code.state_name(t) != want_name:
                    diffs.append(f"{loop.states[q]} --{e}--> {got} {code.state_name(t)}")
                    continue
                if want_name not in seen:
                    seen[want_name] = succ[e]
                    todo.append((t, succ[e]))
            else:
                g = int(digits[q, ip]) if composed else q
                in_plant = 0 <= e < loop.n_events and loop.events[e] in plant.events
                plant_allows = in_plant and plant.step(
                    g, plant.event_index(loop.events[e])) is not None
                want = -2 if (0 <= e < loop.n_events and (plant_allows or not in_plant)
                              and composed) else -1
                if got != want or enabled or code.state_name(t) != loop.states[q]:
                    diffs.append(f"{loop.states[q]} refuses {e}: {got}, want {want}")
    reachable = des_auv.accessible(loop).n_states
    if not diffs and len(seen) != reachable:
        diffs.append(f"{len(seen)} states reached, the loop has {reachable} reachable")
    return diffs


def test_the_code_is_bisimilar_to_the_verified_closed_loop(compiled, mgc, synthesised):
    Gc, M, loop = mgc
    assert bisimulation(compiled["mgc"], loop, Gc, M) == []
    G, sup = synthesised
    assert bisimulation(compiled["syn"], des_auv.parallel(G, sup), G, None) == []
    assert bisimulation(compiled["mon"], G, G, None) == []
    red = des_auv.reduce(G, sup)
    assert bisimulation(compiled["red"], des_auv.parallel(G, red), G, None) == []


def test_the_closed_loop_is_the_one_verify_writes(mgc, tmp_path, capsys):
    """What the code is compared with is what verify proves: its --loop output."""
    _, _, loop = mgc
    out = tmp_path / "loop.yaml"
    assert main(["verify", str(SPECS / "Gc.yaml"), "--supervisor", str(SPECS / "M.yaml"),
                 "--loop", str(out)]) == 0
    written = des_auv.load(out)
    assert written.n_states == loop.n_states and list(written.states) == list(loop.states)
    assert sorted(written.transitions) == sorted(loop.transitions)


def test_closed_loop_logs_replay_through_the_code(compiled, mgc):
    """Simulated runs (Gc under M) replayed through the C code: the same state after
    every event, the same due alarms as the Python runtime."""
    from sim.experiment.scenario import find_scenario, load_scenario
    from sim.supervision.closed_loop import run_closed_loop

    code = compiled["mgc"]
    _, M, loop = mgc
    for name in ("paper_semi_closed", "u_trap", "box_canyon"):
        sc = load_scenario(find_scenario(name))
        run = run_closed_loop(sc, sc.duration, supervised=True, seed=3)
        s = code.new_state()
        for entry in run.log:
            assert code.state_name(s) == entry.source, (name, entry)
            q = loop.state_index(entry.source)
            assert code.due(s) == expected_due(loop, M, q)
            assert code.step(s, code.event_id(entry.event)) == 0, (name, entry)
            assert code.state_name(s) == entry.target, (name, entry)


@settings(max_examples=60, deadline=None)
@given(strings=st.lists(st.integers(-3, 45), min_size=200, max_size=200))
def test_random_strings_with_illegal_events_agree_with_python(strings, compiled, mgc):
    code = compiled["mgc"]
    Gc, _, loop = mgc
    from des_auv.algorithms.compose import component_states

    names, digits = component_states(loop)
    ip = names.index(Gc.name)
    s, q = code.new_state(), loop.initial_index
    for e in strings:
        nxt = loop.step(q, e) if 0 <= e < loop.n_events else None
        got = code.step(s, e)
        if nxt is not None:
            assert got == 0
            q = nxt
        else:
            in_plant = 0 <= e < loop.n_events and loop.events[e] in Gc.events
            allows = in_plant and Gc.step(int(digits[q, ip]),
                                          Gc.event_index(loop.events[e])) is not None
            assert got == (-2 if 0 <= e < loop.n_events and (allows or not in_plant) else -1)
        assert code.state_name(s) == loop.states[q]


def _mutant(g: Generated, table: str) -> Generated:
    """The generated code with one entry of one table changed."""
    pat = re.compile(rf"({re.escape(g.prefix)}_{table}\[\d+\] = {{\n    )(\d+)")
    m = pat.search(g.source)
    assert m is not None, table
    first = int(m.group(2))
    changed = pat.sub(lambda mm: mm.group(1) + str(first + 1 if first == 0 else first - 1),
                      g.source, count=1)
    return Generated(g.prefix, g.header, changed, g.states, g.transitions, g.events,
                     g.reads_per_step)


@pytest.mark.parametrize("table", ["dst", "ev", "digits", "due_ev", "plant_ev"])
def test_a_mutant_of_the_tables_is_caught(table, generated, mgc, tmp_path):
    _need("gcc")
    Gc, M, loop = mgc
    bad = _mutant(generated["mgc"], table)
    code = Compiled(build(bad, folder=tmp_path), bad.prefix)
    assert bisimulation(code, loop, Gc, M) != []


# --------------------------------------------------------------------------- the command
def test_codegen_command_writes_both_files(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["codegen", str(SPECS / "Gc.yaml"), "--supervisor", str(SPECS / "M.yaml"),
                 "--prefix", "mgc", "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert "987 states, 42 events, 3278 transitions" in said
    header = (out / "mgc.h").read_text()
    for decl in ("void        mgc_init(mgc_state *s);", "int         mgc_n_events(void);",
                 "int         mgc_event_id(const char *name);",
                 "const char *mgc_event_name(int id);",
                 "int         mgc_enabled(const mgc_state *s, int id);",
                 "int         mgc_step(mgc_state *s, int id);",
                 "int         mgc_due(const mgc_state *s, int *ids, int cap);",
                 "size_t      mgc_state_name(const mgc_state *s, char *buf, size_t cap);",
                 "typedef struct mgc_state {"):
        assert decl in header, decl
    assert re.search(r"Worst case, table reads per call:\n \*   mgc_step \d+", header)
    assert "malloc" not in (out / "mgc.c").read_text()


@pytest.mark.parametrize(("argv", "words"), [
    (["tests/data/fuzz/nondeterministic.gen"], "is nondeterministic"),
    ([str(SPECS / "G.yaml"), "--prefix", "1bad"], "--prefix '1bad'"),
    ([str(SPECS / "G.yaml"), "--monitor", "--supervisor", str(SPECS / "M.yaml")],
     "--monitor generates the plant alone"),
    ([str(SPECS / "G.yaml"), "--supervisor", "tests/data/fuzz/nondeterministic.gen"],
     "n is nondeterministic: determinise it first"),
    ([str(SPECS / "G.yaml"), "--supervisor", str(SPECS / "F.yaml")], "events the plant"),
])
def test_codegen_refuses_what_it_cannot_generate_and_writes_nothing(argv, words, tmp_path,
                                                                     capsys):
    from tests.conftest import ROOT

    out = tmp_path / "none"
    argv = [str(ROOT / a) if a.startswith("tests/") else a for a in argv]
    assert main(["codegen", *argv, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and words in err, err
    assert not out.exists() or not any(out.iterdir())


def test_an_unknown_feedback_kind_is_refused(mgc):
    from dataclasses import replace

    from des_auv.supervisor import Feedback

    Gc, M, _ = mgc
    odd = replace(M, feedback={**M.feedback, "sm12": Feedback("telepathy", "x")})
    with pytest.raises(des_auv.UsageError, match="kind 'telepathy' cannot be generated"):
        generate_c(Gc, odd)


# --------------------------------------------------------------------------- the vehicle
def test_simulate_with_the_c_backend_is_the_same_run(tmp_path, capsys):
    import json

    for backend in ("python", "c"):
        assert main(["simulate", "paper_semi_closed", "--backend", backend, "--no-figures",
                     "-o", str(tmp_path / backend), "--json"]) == 0
    capsys.readouterr()
    for f in ("events_closed_loop.csv", "events.csv", "trace.csv"):
        assert (tmp_path / "c" / f).read_bytes() == (tmp_path / "python" / f).read_bytes(), f
    a, b = (json.loads((tmp_path / k / "metrics.json").read_text()) for k in ("python", "c"))
    a.pop("wall_time"), b.pop("wall_time"), a.pop("speed_up"), b.pop("speed_up")
    assert a == b


def test_campaign_rows_equal_run_for_run(tmp_path):
    from sim.experiment.campaign import load_campaign, run_job

    camp = load_campaign([str(Path(SPECS).parent / "tests" / "data" / "families" /
                              "short_u.yaml")])
    camp.modes = {"supervised": 1.0, "G": 1.0}
    for job in camp.jobs(3):
        py = run_job(job)
        c = run_job(type(job)(**{**job.__dict__, "backend": "c"}))
        for row in (py, c):
            row.pop("wall_time", None)
        assert py == c, job.key


def test_the_example_main_loop_of_the_docs_compiles_and_runs(generated, tmp_path):
    """docs/codegen.md's main loop, against the generated M/Gc: strict C99, and it runs
    the paper's cycle through the supervisor."""
    from tests.conftest import ROOT

    _need("gcc")
    text = (ROOT / "docs" / "codegen.md").read_text(encoding="utf-8")
    example = text.split("## An example main loop")[1].split("```c\n")[1].split("```")[0]
    g = generated["mgc"]
    write_c(g, tmp_path)
    (tmp_path / "main.c").write_text(example)
    exe = tmp_path / "main"
    proc = subprocess.run(["gcc", *STRICT, str(tmp_path / "mgc.c"), str(tmp_path / "main.c"),
                           "-I", str(tmp_path), "-o", str(exe)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[0] == "s12 -> S2.X1.trap1.wander0.budget0", lines
    assert len(lines) + run.stderr.count("model violation") == 7


@pytest.mark.parametrize("name", ["names_unicode.yaml", "windows1252.wmod", "index_sparse.gen"])
def test_any_name_reaches_c_and_back_intact(name, tmp_path):
    """Names with quotes, backslashes, '?', non-ASCII: octal escapes in the C, the same
    bytes back from P_event_name and P_state_name; the code bisimilar to the automaton."""
    from tests.conftest import ROOT

    _need("gcc")
    aut = des_auv.load(ROOT / "tests" / "data" / "fuzz" / name)
    g = generate_c(aut, None, prefix="names")
    write_c(g, tmp_path)
    proc = subprocess.run(["gcc", *STRICT, "-c", str(tmp_path / "names.c"), "-o",
                           str(tmp_path / "names.o")], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    code = Compiled(build(g, folder=tmp_path / "lib"), g.prefix)
    assert code.events == list(aut.events)
    assert all(code.event_id(e) == i for i, e in enumerate(aut.events))
    assert bisimulation(code, aut, aut, None) == []
