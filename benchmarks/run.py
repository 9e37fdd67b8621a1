"""des-auv benchmarks: `make bench` (or `python benchmarks/run.py [--quick] [NAME ...]`).

Each benchmark prints a table and writes benchmarks/results/NAME.json.  libFAUDES
(`pip install faudes`) is measured in the same run, in a subprocess, when installed.
Figures and the commands that reproduce them are recorded in docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

from environment import environment, line  # noqa: E402

import des_auv  # noqa: E402
from testsupport.random_automata import random_automaton  # noqa: E402

RESULTS = HERE / "results"


def _best(fn: Any, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def _faudes_available() -> bool:
    try:
        import faudes  # noqa: F401
    except ImportError:
        return False
    return True


def _run_child(code: str, timeout: float = 900) -> dict[str, Any]:
    """Run python code in a fresh process; it prints one JSON line last."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=timeout, check=True)
    data: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    data.setdefault("child_maxrss_mb", max(after, before) / 1024)
    return data


def bench_trim(n: int) -> dict[str, Any]:
    """Issue 2: load + trim of a random automaton written as .gen, against libFAUDES."""
    tmp = Path(tempfile.mkdtemp(prefix="desauv-bench-"))
    gen = tmp / f"random{n}.gen"
    a = random_automaton(n)
    des_auv.save(a, gen)
    res: dict[str, Any] = {"states": n, "events": 8, "transitions": a.n_transitions,
                           "file_mb": round(gen.stat().st_size / 2**20, 1)}
    child = f"""
import json, sys, time, des_auv
t0 = time.perf_counter(); a = des_auv.load({str(gen)!r}); t1 = time.perf_counter()
b = des_auv.trim(a); t2 = time.perf_counter()
print(json.dumps({{"load_s": t1 - t0, "trim_s": t2 - t1, "trimmed_states": b.n_states,
                  "numba": "numba" in sys.modules}}))
"""
    # A first process compiles the numba kernels if their cache is cold (once per
    # install); it is reported apart.  Then three fresh processes; the median is reported.
    first = _run_child(child)
    res["first_process_s"] = first["load_s"] + first["trim_s"]
    runs = [_run_child(child) for _ in range(3)]
    runs.sort(key=lambda r: r["load_s"] + r["trim_s"])
    ours = runs[1]
    res["ours_load_s"], res["ours_trim_s"] = ours["load_s"], ours["trim_s"]
    res["ours_load_trim_s"] = ours["load_s"] + ours["trim_s"]
    res["ours_load_trim_all_s"] = [round(r["load_s"] + r["trim_s"], 3) for r in runs]
    res["trimmed_states"] = ours["trimmed_states"]
    res["ours_imported_numba"] = ours["numba"]  # the kernels ran from their machine code?

    # Trim alone against a bare scipy.sparse.csgraph BFS forward plus backward.
    import numpy as np
    import scipy.sparse as sp
    from scipy.sparse import csgraph

    def bare() -> None:
        m = a.n_states
        g = sp.csr_matrix((np.ones(a.n_transitions, np.int8), a.dst, a.indptr), shape=(m, m))
        fwd = csgraph.breadth_first_order(g, a.initial_index, return_predecessors=False)
        back = g.T.tocsr()
        marked = np.flatnonzero(a.marked_mask)
        ind = np.concatenate([back.indptr, [back.indptr[-1] + marked.size]])
        g2 = sp.csr_matrix((np.ones(back.nnz + marked.size, np.int8),
                            np.concatenate([back.indices, marked]), ind), shape=(m + 1, m + 1))
        bwd = csgraph.breadth_first_order(g2, m, return_predecessors=False)
        keep = np.zeros(m + 1, bool)
        keep[bwd] = True
        keep2 = np.zeros(m, bool)
        keep2[fwd] = True
        _ = keep2 & keep[:m]

    def ours_trim() -> None:
        # A fresh value (nothing cached), built as an algorithm's output is.
        fresh = des_auv.Automaton.trusted(a.states, a.event_objects, a.src, a.ev, a.dst,
                                          a.initial_index, a.marked_mask)
        des_auv.trim(fresh)

    res["bare_bfs_s"] = _best(bare)
    res["ours_trim_warm_s"] = _best(ours_trim)
    res["trim_over_bare"] = res["ours_trim_warm_s"] / res["bare_bfs_s"]
    # The floor for load + trim: the file's bytes read (in the page cache, as
    # for the fresh processes above) and the two BFS passes.
    res["bytes_read_s"] = _best(gen.read_bytes)
    res["load_trim_over_bytes_bfs"] = res["ours_load_trim_s"] / (res["bytes_read_s"]
                                                                 + res["bare_bfs_s"])

    # des-auv check on it, end to end (CLI), with peak memory.  A first run compiles
    # check's own kernels when their cache is cold (after an install, or after any edit of
    # des_auv/_accel/_graph_kernels.py): reported apart, as for load + trim.
    cmd = [sys.executable, "-m", "des_auv", "check", str(gen), "--json"]
    t = time.perf_counter()
    subprocess.run(cmd, capture_output=True, text=True)
    res["check_cli_first_s"] = time.perf_counter() - t
    t = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    proc = subprocess.run(cmd, capture_output=True, text=True)
    res["check_cli_s"] = time.perf_counter() - t
    res["check_exit"] = proc.returncode
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    res["check_peak_mb"] = max(before, after) / 1024

    if _faudes_available():
        fa = _run_child(f"""
import json, time, faudes
t0 = time.perf_counter(); g = faudes.System({str(gen)!r}); t1 = time.perf_counter()
g.Trim(); t2 = time.perf_counter()
print(json.dumps({{"load_s": t1 - t0, "trim_s": t2 - t1, "trimmed_states": g.Size()}}))
""")
        res["faudes_load_s"], res["faudes_trim_s"] = fa["load_s"], fa["trim_s"]
        res["faudes_load_trim_s"] = fa["load_s"] + fa["trim_s"]
        res["faudes_trimmed_states"] = fa["trimmed_states"]
        res["speedup_vs_faudes"] = res["faudes_load_trim_s"] / res["ours_load_trim_s"]
        res["forms"] = _trim_forms(gen, tmp)
    gen.unlink()
    return res


def _load_trim_child(path: Path) -> str:
    return f"""
import json, sys, time, des_auv
t0 = time.perf_counter(); a = des_auv.load({str(path)!r}); t1 = time.perf_counter()
b = des_auv.trim(a); t2 = time.perf_counter()
print(json.dumps({{"load_s": t1 - t0, "trim_s": t2 - t1, "trimmed_states": b.n_states}}))
"""


def _trim_forms(gen: Path, tmp: Path) -> list[dict[str, Any]]:
    """The same automaton as libFAUDES writes it — named states with the relation by
    index (``Write()``), anonymous states (``<Consecutive>``) — each loaded and trimmed
    by des-auv (median of three fresh processes) and by libFAUDES, in this run."""
    named, anon = tmp / "faudes_named.gen", tmp / "faudes_anonymous.gen"
    subprocess.run([sys.executable, "-c", f"""
import faudes
g = faudes.System({str(gen)!r}); g.Write({str(named)!r})
g.StateNamesEnabled(False); g.ClearStateNames(); g.Write({str(anon)!r})
"""], check=True, capture_output=True, timeout=900)
    rows = []
    for form, path in (("libFAUDES Write(), named states, relation by index", named),
                       ("libFAUDES Write(), anonymous states (Consecutive)", anon)):
        runs = sorted((_run_child(_load_trim_child(path)) for _ in range(3)),
                      key=lambda r: r["load_s"] + r["trim_s"])
        ours = runs[1]
        fa = _run_child(f"""
import json, time, faudes
t0 = time.perf_counter(); g = faudes.System({str(path)!r}); t1 = time.perf_counter()
g.Trim(); t2 = time.perf_counter()
print(json.dumps({{"load_s": t1 - t0, "trim_s": t2 - t1, "trimmed_states": g.Size()}}))
""")
        row = {"form": form, "file_mb": round(path.stat().st_size / 2**20, 1),
               "ours_load_s": ours["load_s"], "ours_trim_s": ours["trim_s"],
               "ours_load_trim_s": ours["load_s"] + ours["trim_s"],
               "ours_load_trim_all_s": [round(r["load_s"] + r["trim_s"], 3) for r in runs],
               "faudes_load_trim_s": fa["load_s"] + fa["trim_s"],
               "same_trim": ours["trimmed_states"] == fa["trimmed_states"]}
        row["speedup_vs_faudes"] = row["faudes_load_trim_s"] / row["ours_load_trim_s"]
        rows.append(row)
        path.unlink()
    return rows


def bench_supcon(sizes: list[int], faudes_sizes: list[int]) -> dict[str, Any]:
    """Issue 3: supcon on the transfer line against libFAUDES SupCon, and the parallel
    composition of the plant with its spec; each size in a fresh process."""
    res: dict[str, Any] = {"rows": []}
    for n in sizes:
        ours = _run_child(f"""
import json, resource, sys, time
sys.path.insert(0, {str(HERE)!r}); sys.path.insert(0, {str(HERE.parent)!r})
from testsupport.transfer_line import plant_and_spec
import des_auv
p, k = plant_and_spec({n})
t0 = time.perf_counter(); sup = des_auv.supcon(p, k); t1 = time.perf_counter()
h = des_auv.parallel(p, k); t2 = time.perf_counter()
print(json.dumps({{"supcon_s": t1 - t0, "states": sup.n_states,
                   "parallel_s": t2 - t1, "parallel_states": h.n_states,
                   "parallel_transitions": h.n_transitions,
                   "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
""")
        row: dict[str, Any] = {"N": n, **ours, "expected_states": 2 * 3 ** (n - 1)}
        if n in faudes_sizes and _faudes_available():
            fa = _run_child(f"""
import json, sys, time, faudes
sys.path.insert(0, {str(HERE)!r}); sys.path.insert(0, {str(HERE.parent)!r})
from faudes_models import line, par
ms, bs = line({n})
p, k = par(ms), par(bs)
faudes.InvProject(k, p.Alphabet())
r = faudes.System()
t0 = time.perf_counter(); faudes.SupCon(p, k, r); t1 = time.perf_counter()
print(json.dumps({{"faudes_supcon_s": t1 - t0, "faudes_states": r.Size()}}))
""", timeout=1800)
            row.update(fa)
            row["speedup_vs_faudes"] = fa["faudes_supcon_s"] / ours["supcon_s"]
        res["rows"].append(row)
    return res


def bench_fuzzy(n: int) -> dict[str, Any]:
    """Issue 5: the fuzzy engine against scikit-fuzzy's ControlSystemSimulation on the same
    controllers, same inputs, in the same run."""
    import numpy as np

    from sim.control.fuzzy import load_controllers
    from testsupport.skfuzzy_oracle import skfuzzy_eval, to_skfuzzy

    rows = []
    for name, c in load_controllers().items():
        rng = np.random.default_rng(0)
        x = np.column_stack([rng.uniform(v.lo, v.hi, n) for v in c.inputs])
        one = _best(lambda c=c, x=x: [c.evaluate_one(row) for row in x[:200]]) / 200
        batch = _best(lambda c=c, x=x: c.evaluate(x)) / n
        row: dict[str, Any] = {"controller": name, "rules": len(c.rules),
                               "ours_single_us": one * 1e6, "ours_batch_us": batch * 1e6}
        try:
            sim = to_skfuzzy(c)
            t = time.perf_counter()
            for r in x[:200]:
                skfuzzy_eval(sim, c, r)
            sk = (time.perf_counter() - t) / 200
            row["skfuzzy_us"] = sk * 1e6
            row["speedup_single"] = sk / one
            row["speedup_batch"] = sk / batch
        except ImportError:
            pass
        rows.append(row)
    return {"rows": rows, "batch": n}


def bench_sim() -> dict[str, Any]:
    """Issue 5: a 1,250 s simulated run — 2,500 control steps, five sonars cast and fuzzy
    inference every step — against real time."""
    from sim.control.loop import simulate
    from sim.experiment.scenario import SCENARIO_DIR, load_scenario

    sc = load_scenario(SCENARIO_DIR / "paper_two_cubes.yaml")
    rows = []
    for name in ("holding-distance + holding-altitude", "emergency-yaw",
                 "holding-distance + emergency-ascend", "go-to-destination"):
        best, steps, simulated = float("inf"), 0, 0.0
        for _ in range(3):
            t = time.perf_counter()
            tr = simulate(sc, name, 1250.0, goal_radius=0.0)
            best = min(best, time.perf_counter() - t)
            steps, simulated = len(tr), float(tr.t[-1])
        rows.append({"behaviour": name, "steps": steps, "simulated_s": simulated,
                     "wall_s": best, "x_real_time": simulated / best})
    return {"rows": rows}


def bench_closed_loop() -> dict[str, Any]:
    """Issue 6: the paper's two scenes in closed loop — sonars, guards, the runtime
    automaton (G, or the verified M/Gc), the online grid and the planner every step —
    against real time (best of three)."""
    from sim.experiment.scenario import SCENARIO_DIR, load_scenario

    rows = []
    for scene in ("paper_two_cubes", "paper_semi_closed"):
        sc = load_scenario(SCENARIO_DIR / f"{scene}.yaml")
        for supervised in (True, False):
            rows.append({"scene": scene, **_best_closed_loop(sc, supervised)})
    return {"rows": rows}


def _best_closed_loop(sc: Any, supervised: bool) -> dict[str, Any]:
    """The best of three closed-loop runs of ``sc`` against real time."""
    from sim.supervision.closed_loop import run_closed_loop

    best, simulated, outcome = float("inf"), 0.0, ""
    for _ in range(3):
        t = time.perf_counter()
        run = run_closed_loop(sc, sc.duration, supervised=supervised)
        best = min(best, time.perf_counter() - t)
        simulated, outcome = float(run.trace.t[-1]), run.trace.outcome
    return {"run": "Gc+M" if supervised else "G", "outcome": outcome,
            "simulated_s": simulated, "wall_s": best, "x_real_time": simulated / best}


def bench_closed_loop_6dof() -> dict[str, Any]:
    """Issue 36: the paper's two scenes in closed loop on the 6-DOF REMUS 100 with beam
    sonars (target ≥ 300× real time), beside the reduced model with rays (best of
    three)."""
    from sim.experiment.scenario import SCENARIO_DIR, load_scenario, with_models

    rows = []
    for scene in ("paper_two_cubes", "paper_semi_closed"):
        base = load_scenario(SCENARIO_DIR / f"{scene}.yaml")
        for vehicle, sonar in (("remus6dof", "beam"), ("remus6dof", "ray"),
                               ("reduced", "ray")):
            sc = with_models(base, vehicle, sonar)
            for supervised in (True, False):
                rows.append({"scene": scene, "vehicle": vehicle, "sonar": sonar,
                             **_best_closed_loop(sc, supervised)})
    return {"rows": rows}


def bench_library(jobs: int = 2) -> dict[str, Any]:
    """Issue 6: the whole scenario library (every scene under Gc+M, and G alone where a
    scene expects something of it) with two worker processes, wall clock."""
    from sim.experiment.scenario import scenario_names
    from sim.experiment.suite import run_suite

    names = scenario_names()
    t = time.perf_counter()
    res = run_suite(names, jobs=jobs, progress=None)
    wall = time.perf_counter() - t
    simulated = sum(r.metrics.get("time", 0.0) for r in res)
    return {"scenes": len(names), "runs": len(res), "met": sum(r.ok for r in res),
            "jobs": jobs, "wall_s": wall, "simulated_s": simulated,
            "slowest": sorted(((r.wall_time, r.scenario) for r in res), reverse=True)[:3]}


def bench_campaign(runs: int) -> dict[str, Any]:
    """Issue 13: the standard campaign (sim/families/standard.yaml) on a LocalCluster of
    one worker per core, wall clock from the command's start (cluster start included)."""
    import os

    from sim.experiment.campaign import load_campaign, run_campaign
    from sim.experiment.families import FAMILY_DIR

    camp = load_campaign([str(FAMILY_DIR / "standard.yaml")])
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        rows = run_campaign(camp, runs, Path(tmp) / "c", progress=None)
        wall = time.perf_counter() - t
    cores = os.cpu_count() or 1
    simulated = sum(float(r.get("time") or 0) for r in rows)
    worker_s = sum(float(r.get("wall_time") or 0) for r in rows)
    return {"scenes": runs, "runs": len(rows), "workers": cores, "wall_s": wall,
            "runs_per_s": len(rows) / wall, "simulated_h": simulated / 3600,
            "x_real_time_per_core": simulated / wall / cores,
            "x_real_time_per_worker_busy": simulated / worker_s if worker_s else 0.0,
            "errors": sum(r["outcome"] == "error" for r in rows)}


def bench_certificate(n: int) -> dict[str, Any]:
    """Issue 14: the certificate of `check` on an n-state automaton (JSON spec) and its
    check by the independent proofs/checker.py (a fresh process: reading the spec and
    the certificate, building the automaton, every verdict).  The automaton: a chain
    0 → 1 → … → n−1 with a forward jump of 7 from every state and the marked last state
    leading back to 0 — nonblocking, deadlock-free, every cycle through a marked state."""
    import json as _json

    states = [f"q{i}" for i in range(n)]
    trans = [[f"q{i}", "a", f"q{i + 1}"] for i in range(n - 1)]
    trans += [[f"q{i}", "b", f"q{i + 7}"] for i in range(n - 7)]
    trans.append([f"q{n - 1}", "c", "q0"])
    spec = {"name": "chain", "states": states,
            "events": [{"id": e, "controllable": False} for e in "abc"],
            "transitions": trans, "initial": "q0", "marked": [f"q{n - 1}"]}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "chain.json"
        path.write_text(_json.dumps(spec))
        cert = Path(tmp) / "chain.cert.json"
        t = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "des_auv", "check", str(path),
                            "--certificate", str(cert)], capture_output=True, text=True)
        make = time.perf_counter() - t
        t = time.perf_counter()
        c = subprocess.run([sys.executable, str(HERE.parent / "proofs" / "checker.py"),
                            str(cert), "-q", "--root", "/"], capture_output=True, text=True)
        checked = time.perf_counter() - t
        size = cert.stat().st_size
    return {"states": n, "transitions": len(trans), "check_exit": r.returncode,
            "make_certificate_s": make, "checker_s": checked,
            "checker_exit": c.returncode, "certificate_mb": size / 1e6,
            "checker_says": c.stderr.strip()[:200]}


def _write_wide_inputs(tmp: Path, n: int) -> dict[str, Path]:
    """Files with n events (one state, a self-loop on each) and n states (a ring), as
    .gen, YAML and (states only) TCT .ADS."""
    import numpy as np

    wide = des_auv.Automaton.from_arrays(
        ["q"], [des_auv.Event(f"e{i}", controllable=i % 2 == 0) for i in range(n)],
        np.zeros(n, dtype=np.int64), np.arange(n), np.zeros(n, dtype=np.int64), [0], [0],
        name="wide")
    ring = des_auv.Automaton.from_arrays(
        [f"s{i}" for i in range(n)], [des_auv.Event("a", controllable=True), des_auv.Event("u")],
        np.arange(n), np.arange(n) % 2, (np.arange(n) + 1) % n, [0], [0], name="ring")
    out = {}
    for label, aut in (("events", wide), ("states", ring)):
        for ext in ("gen", "yaml", "json"):
            path = tmp / f"{label}_{n}.{ext}"
            des_auv.save(aut, path)
            out[f"{label} .{ext}"] = path
    path = tmp / f"states_{n}.ADS"
    des_auv.save(ring, path)
    out["states .ADS"] = path
    return out


def bench_info(n: int) -> dict[str, Any]:
    """Issue 11: `des-auv info` (and `check`) on 10^6 events or 10^6 states, the whole
    CLI run in a fresh process: wall time and peak memory."""
    tmp = Path(tempfile.mkdtemp(prefix="desauv-bench-"))
    rows = []
    for label, path in _write_wide_inputs(tmp, n).items():
        for cmd in ("info", "check"):
            if cmd == "check" and label.startswith("events"):
                continue
            t0 = time.perf_counter()
            r = _run_child(f"""
import json, sys, io, contextlib
from des_auv.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    rc = main([{cmd!r}, {str(path)!r}])
# VmHWM: this process's peak (ru_maxrss would include the parent's, kept across exec)
hwm = [l for l in open("/proc/self/status") if l.startswith("VmHWM")][0].split()[1]
print(json.dumps({{"exit": rc, "peak_mb": int(hwm) / 1024}}))
""")
            rows.append({"input": label, "command": cmd, "exit": r["exit"],
                         "file_mb": round(path.stat().st_size / 2**20, 1),
                         "wall_s": round(time.perf_counter() - t0, 2),
                         "peak_mb": round(r["peak_mb"])})
    return {"n": n, "rows": rows}


def bench_scale(quick: bool) -> dict[str, Any]:
    """Issue 16: lean exploration and bigger models, each in a fresh process (peak RSS
    of that process): the full parallel composition of the transfer line (bytes per
    state at N = 12, time and memory at N = 13), supcon at N = 14, and the nonblocking
    and deadlock checks of the N = 13 product without its state names."""
    n_mem, n_big, n_sup = (8, 9, 10) if quick else (12, 13, 14)
    res: dict[str, Any] = {"rows": []}
    for n in (n_mem, n_big):
        row = _run_child(f"""
import json, resource, sys, time
sys.path.insert(0, {str(HERE)!r}); sys.path.insert(0, {str(HERE.parent)!r})
from testsupport.transfer_line import machines, buffers
import des_auv
from des_auv.algorithms.reach import blocking_states, deadlock_states
parts = machines({n}) + buffers({n})
t0 = time.perf_counter(); g = des_auv.parallel(*parts); t1 = time.perf_counter()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
nb, _ = blocking_states(g, 1); nd, _ = deadlock_states(g, 1); t2 = time.perf_counter()
print(json.dumps({{"op": "parallel + nonblocking + deadlock", "N": {n},
                   "states": g.n_states, "transitions": g.n_transitions,
                   "parallel_s": t1 - t0, "parallel_peak_mb": peak / 2**20,
                   "bytes_per_state": peak / g.n_states, "check_s": t2 - t1,
                   "blocking": nb, "deadlocks": nd,
                   "names_made": g._state_names._names is not None,
                   "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
""", timeout=1800)
        res["rows"].append(row)
    row = _run_child(f"""
import json, resource, sys, time
sys.path.insert(0, {str(HERE)!r}); sys.path.insert(0, {str(HERE.parent)!r})
from testsupport.transfer_line import plant_and_spec
import des_auv
p, k = plant_and_spec({n_sup})
t0 = time.perf_counter(); sup = des_auv.supcon(p, k); t1 = time.perf_counter()
print(json.dumps({{"op": "supcon", "N": {n_sup}, "states": sup.n_states,
                   "expected": 2 * 3 ** ({n_sup} - 1), "supcon_s": t1 - t0,
                   "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
""", timeout=1800)
    res["rows"].append(row)
    return res


BENCHMARKS = {
    "trim": (lambda quick: bench_trim(50_000 if quick else 1_000_000)),
    "supcon": (lambda quick: bench_supcon([6, 8] if quick else [8, 9, 10, 11, 12],
                                          [6, 8] if quick else [9, 10, 11])),
    "fuzzy": (lambda quick: bench_fuzzy(1000 if quick else 10000)),
    "sim": (lambda quick: bench_sim()),
    "closed_loop": (lambda quick: bench_closed_loop()),
    "closed_loop_6dof": (lambda quick: bench_closed_loop_6dof()),
    "library": (lambda quick: bench_library()),
    "info": (lambda quick: bench_info(50_000 if quick else 1_000_000)),
    "campaign": (lambda quick: bench_campaign(40 if quick else 1000)),
    "certificate": (lambda quick: bench_certificate(50_000 if quick else 1_000_000)),
    "scale": bench_scale,
    "synthesis": (lambda quick: _synthesis(quick)),
}


def _synthesis(quick: bool) -> dict[str, Any]:
    """Issue 15: supcon_live, reduce, supcon_normal, modular nonblocking against
    libFAUDES (benchmarks/synthesis.py; `--table` there for docs/performance.md)."""
    import synthesis

    return synthesis.run([], quick)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("names", nargs="*", help=f"benchmarks to run ({', '.join(BENCHMARKS)})")
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    ap.add_argument("--compare", action="store_true",
                    help="write to results/latest/ and print what moved against results/")
    args = ap.parse_args()
    out_dir = RESULTS / "latest" if args.compare else RESULTS
    out_dir.mkdir(parents=True, exist_ok=True)
    env = environment()
    print(f"environment: {line(env)}", flush=True)
    for name in args.names or list(BENCHMARKS):
        print(f"== {name}", flush=True)
        res = BENCHMARKS[name](args.quick)
        res["machine"] = f"{platform.machine()}, {platform.python_version()}"
        res["environment"] = env
        for k, v in res.items():
            if k in ("rows", "forms"):
                for row in v:
                    print("  " + ", ".join(f"{a}={b:.3f}" if isinstance(b, float) else
                                           f"{a}={b}" for a, b in row.items()))
                continue
            print(f"  {k:<24} {v:.3f}" if isinstance(v, float) else f"  {k:<24} {v}")
        suffix = "-quick" if args.quick else ""
        (out_dir / f"{name}{suffix}.json").write_text(json.dumps(res, indent=2) + "\n")
        if args.compare:
            moved(RESULTS / f"{name}{suffix}.json", res)
    return 0


def moved(old_path: Path, new: dict[str, Any], threshold: float = 0.10) -> None:
    """Print the figures that moved by more than ``threshold`` against a stored result,
    and the environment each was measured on."""
    if not old_path.exists():
        print(f"  (no stored {old_path.name} to compare with)")
        return
    old = json.loads(old_path.read_text())
    stored = line(old["environment"]) if "environment" in old else "environment not recorded"
    print(f"  stored: {stored}")
    for k, v in new.items():
        w = old.get(k)
        if isinstance(v, (int, float)) and isinstance(w, (int, float)) and \
                not isinstance(v, bool) and w and abs(v - w) > threshold * abs(w):
            print(f"  moved: {k:<24} {w:.4g} -> {v:.4g} ({v / w:.2f}x)")


if __name__ == "__main__":
    raise SystemExit(main())
