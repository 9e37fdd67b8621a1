"""Issue 15: supcon_live, reduce, supcon_normal and modular nonblocking against libFAUDES
(SupBuechiCon, SupReduce, SupConNorm, IsNonblocking on a vector), on the transfer line
and on random families, each run in a fresh process; libFAUDES is stopped after
FAUDES_LIMIT seconds.  `python benchmarks/synthesis.py [--quick] [OP ...]`; the table for
docs/performance.md with `--table`.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import resource
import subprocess
import sys
from pathlib import Path
from typing import Any

from environment import environment

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
FAUDES_LIMIT = 60.0

# (op, family, sizes, quick sizes); the size is N of the transfer line or n of a random
# plant (the specification testsupport/random_automata.py's random_spec of 6 states).
PLAN: list[tuple[str, str, list[int], list[int]]] = [
    ("supcon_live", "line", [4, 5, 6, 7, 8, 9, 10], [4, 5]),
    ("supcon_live", "random", [1000, 3000, 10000, 30000], [300]),
    ("reduce", "line", [4, 5, 6, 7, 8], [4, 5]),
    ("reduce", "random", [100, 300, 1000], [100]),
    ("supcon_normal", "line", [4, 5, 6, 7, 8, 9], [3, 4]),
    ("supcon_normal", "random", [10, 20, 30, 40], [10]),
    ("modular", "line", [20, 40, 80, 120, 160], [10, 20]),
    ("modular", "random", [25, 50, 100, 200, 300], [25]),
]

SETUP = f"""
import json, sys, time
sys.path.insert(0, {str(HERE)!r}); sys.path.insert(0, {str(HERE.parent)!r})
sys.path.insert(0, {str(HERE.parent)!r})
"""

OURS = {
    ("supcon_live", "line"): """
from testsupport.transfer_line import plant_and_spec
import des_auv
p, k = plant_and_spec(N)
t0 = time.perf_counter(); r = des_auv.synthesize_live(p, k); t = time.perf_counter() - t0
out = {"s": t, "states": r.omega.n_states, "live_states": r.supervisor.n_states}
""",
    ("supcon_live", "random"): """
from testsupport.random_automata import random_automaton, random_spec
import des_auv
p = random_automaton(N, marked=0.3, seed=1); k = random_spec(6, seed=2)
t0 = time.perf_counter(); r = des_auv.synthesize_live(p, k); t = time.perf_counter() - t0
out = {"s": t, "states": r.omega.n_states, "live_states": r.supervisor.n_states}
""",
    ("reduce", "line"): """
from testsupport.transfer_line import plant_and_spec
import des_auv
p, k = plant_and_spec(N); sup = des_auv.supcon(p, k)
t0 = time.perf_counter(); r = des_auv.reduction_report(p, sup); t = time.perf_counter() - t0
out = {"s": t, "from": sup.n_states, "states": r.supervisor.n_states}
""",
    ("reduce", "random"): """
from testsupport.random_automata import random_automaton, random_spec
import des_auv
p = random_automaton(N, marked=0.3, seed=1); k = random_spec(6, seed=2)
sup = des_auv.supcon(p, k)
t0 = time.perf_counter(); r = des_auv.reduction_report(p, sup); t = time.perf_counter() - t0
out = {"s": t, "from": sup.n_states, "states": r.supervisor.n_states}
""",
    ("supcon_normal", "line"): """
from testsupport.transfer_line import plant_and_spec
import des_auv
p, k = plant_and_spec(N)
obs = [e for e in p.events if e != f"f{N}"]
t0 = time.perf_counter(); r = des_auv.supcon_normal(p, k, obs); t = time.perf_counter() - t0
out = {"s": t, "states": r.n_states}
""",
    ("supcon_normal", "random"): """
from testsupport.random_automata import random_automaton, random_spec
import des_auv
p = des_auv.trim(random_automaton(N, marked=0.3, seed=1))
k = random_spec(6, seed=2)
obs = [e for e in p.events if e not in ("e1", "e3")]
t0 = time.perf_counter(); r = des_auv.supcon_normal(p, k, obs); t = time.perf_counter() - t0
out = {"s": t, "states": r.n_states}
""",
    ("modular", "line"): """
from testsupport.transfer_line import machines, buffers
import des_auv
comps = machines(N) + buffers(N)
t0 = time.perf_counter(); r = des_auv.modular_nonblocking(comps); t = time.perf_counter() - t0
out = {"s": t, "holds": r.holds, "largest": r.largest}
""",
    ("modular", "random"): """
from modular_random import components
import des_auv
comps = components(N)
t0 = time.perf_counter(); r = des_auv.modular_nonblocking(comps, witness=False)
t = time.perf_counter() - t0
out = {"s": t, "holds": r.holds, "largest": r.largest}
""",
}

# libFAUDES: the same models, built (or read from .gen files des-auv wrote) untimed.
FAUDES = {
    ("supcon_live", "line"): """
import faudes
from faudes_models import line, par
ms, bs = line(N); p, k = par(ms), par(bs); faudes.InvProject(k, p.Alphabet())
r = faudes.System()
t0 = time.perf_counter(); faudes.SupBuechiCon(p, k, r); t = time.perf_counter() - t0
out = {"s": t, "states": r.Size()}
""",
    ("supcon_live", "random"): """
import faudes, tempfile, os
from testsupport.random_automata import random_automaton, random_spec
import des_auv
d = tempfile.mkdtemp()
des_auv.save(random_automaton(N, marked=0.3, seed=1), os.path.join(d, "p.gen"))
des_auv.save(random_spec(6, seed=2), os.path.join(d, "k.gen"))
p = faudes.System(os.path.join(d, "p.gen")); k = faudes.System(os.path.join(d, "k.gen"))
faudes.InvProject(k, p.Alphabet())
r = faudes.System()
t0 = time.perf_counter(); faudes.SupBuechiCon(p, k, r); t = time.perf_counter() - t0
out = {"s": t, "states": r.Size()}
""",
    ("reduce", "line"): """
import faudes
from faudes_models import line, par
ms, bs = line(N); p, k = par(ms), par(bs); faudes.InvProject(k, p.Alphabet())
sup = faudes.System(); faudes.SupCon(p, k, sup)
r = faudes.System()
t0 = time.perf_counter(); faudes.SupReduce(p, sup, r); t = time.perf_counter() - t0
out = {"s": t, "states": r.Size()}
""",
    ("reduce", "random"): """
import faudes, tempfile, os
from testsupport.random_automata import random_automaton, random_spec
import des_auv
d = tempfile.mkdtemp()
p = random_automaton(N, marked=0.3, seed=1)
sup = des_auv.supcon(p, random_spec(6, seed=2))
des_auv.save(p, os.path.join(d, "p.gen")); des_auv.save(sup, os.path.join(d, "s.gen"))
fp = faudes.System(os.path.join(d, "p.gen")); fs = faudes.System(os.path.join(d, "s.gen"))
r = faudes.System()
t0 = time.perf_counter(); faudes.SupReduce(fp, fs, r); t = time.perf_counter() - t0
out = {"s": t, "states": r.Size()}
""",
    ("supcon_normal", "line"): """
import faudes
from faudes_models import line, par
ms, bs = line(N); p, k = par(ms), par(bs); faudes.InvProject(k, p.Alphabet())
p.ClrObservable(f"f{N}")
r = faudes.System()
t0 = time.perf_counter(); faudes.SupConNorm(p, k, r); t = time.perf_counter() - t0
out = {"s": t, "states": r.Size()}
""",
    ("supcon_normal", "random"): """
import faudes, tempfile, os
from testsupport.random_automata import random_automaton, random_spec
import des_auv
d = tempfile.mkdtemp()
des_auv.save(des_auv.trim(random_automaton(N, marked=0.3, seed=1)), os.path.join(d, "p.gen"))
des_auv.save(random_spec(6, seed=2), os.path.join(d, "k.gen"))
p = faudes.System(os.path.join(d, "p.gen")); k = faudes.System(os.path.join(d, "k.gen"))
faudes.InvProject(k, p.Alphabet())
p.ClrObservable("e1"); p.ClrObservable("e3")
r = faudes.System()
t0 = time.perf_counter(); faudes.SupConNorm(p, k, r); t = time.perf_counter() - t0
out = {"s": t, "states": r.Size()}
""",
    ("modular", "line"): """
import faudes
from faudes_models import line
ms, bs = line(N)
v = faudes.GeneratorVector()
for g in ms + bs: v.Append(g)
t0 = time.perf_counter(); h = faudes.IsNonblocking(v); t = time.perf_counter() - t0
out = {"s": t, "holds": bool(h)}
""",
    ("modular", "random"): """
import faudes, tempfile, os
from modular_random import components
import des_auv
d = tempfile.mkdtemp()
v = faudes.GeneratorVector()
for i, c in enumerate(components(N)):
    f = os.path.join(d, f"c{i}.gen"); des_auv.save(c, f); v.Append(faudes.System(f))
t0 = time.perf_counter(); h = faudes.IsNonblocking(v); t = time.perf_counter() - t0
out = {"s": t, "holds": bool(h)}
""",
}


def _big_stack() -> None:
    # libFAUDES's SupReduce recurses deeply: with the default 8 MB stack it crashes on
    # supervisors of ~1,500 states; the children get an unlimited stack (where allowed)
    with contextlib.suppress(ValueError, OSError):
        resource.setrlimit(resource.RLIMIT_STACK, (resource.RLIM_INFINITY,
                                                   resource.RLIM_INFINITY))


def _child(body: str, n: int, timeout: float) -> dict[str, Any]:
    code = SETUP + f"N = {n}\n" + body + "\nprint(json.dumps(out))\n"
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             timeout=timeout, check=True, preexec_fn=_big_stack)
    except subprocess.TimeoutExpired:
        return {"timeout": timeout}
    except subprocess.CalledProcessError as exc:
        last = [x for x in (exc.stderr or "").strip().splitlines() if "WARNING" not in x]
        why = "segmentation fault" if exc.returncode in (-11, 139) else \
            (last[-1] if last else f"exit {exc.returncode}")
        return {"error": why}
    data: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    return data


def run(ops: list[str], quick: bool) -> dict[str, Any]:
    try:
        import faudes  # noqa: F401
        have_faudes = True
    except ImportError:
        have_faudes = False
    rows: list[dict[str, Any]] = []
    for op, family, sizes, small in PLAN:
        if ops and op not in ops:
            continue
        faudes_done = False  # past libFAUDES's limit once: not tried at larger sizes
        for n in small if quick else sizes:
            ours = _child(OURS[(op, family)], n, 900)
            row: dict[str, Any] = {"op": op, "family": family, "size": n,
                                   **{f"ours_{k}": v for k, v in ours.items()}}
            if have_faudes and not faudes_done:
                fa = _child(FAUDES[(op, family)], n, FAUDES_LIMIT)
                row.update({f"faudes_{k}": v for k, v in fa.items()})
                if "timeout" in fa or "error" in fa:
                    faudes_done = True
                elif "s" in fa and "s" in ours:
                    row["speedup"] = fa["s"] / max(ours["s"], 1e-6)
            rows.append(row)
            print("  " + ", ".join(f"{k}={v:.3f}" if isinstance(v, float) else f"{k}={v}"
                                   for k, v in row.items()), flush=True)
    return {"rows": rows, "faudes_limit_s": FAUDES_LIMIT}


def table(path: Path) -> str:
    data = json.loads(path.read_text())
    out = ["| operation | family | size | ours | libFAUDES | speed-up | "
           "result (ours / libFAUDES) |",
           "|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        ours = f"{r['ours_s']:.3f} s" if "ours_s" in r else "—"
        if "faudes_s" in r:
            fa = f"{r['faudes_s']:.2f} s"
        elif "faudes_timeout" in r:
            fa = f"> {r['faudes_timeout']:.0f} s"
        elif "faudes_error" in r:
            fa = f"crashed ({r['faudes_error']})"
        else:
            fa = "not run"
        sp = "" if "speedup" not in r else (f"{r['speedup']:.0f}×" if r["speedup"] >= 10
                                            else f"{r['speedup']:.1f}×")
        res_o = r.get("ours_states", r.get("ours_holds", ""))
        res_f = r.get("faudes_states", r.get("faudes_holds", ""))
        if "ours_from" in r:
            res_o = f"{r['ours_from']} → {res_o}"
        out.append(f"| {r['op']} | {r['family']} | {r['size']} | {ours} | {fa} | {sp} | "
                   f"{res_o} / {res_f} |")
    return "\n".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("ops", nargs="*", help="supcon_live, reduce, supcon_normal, modular")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--table", action="store_true", help="print the Markdown table of the "
                    "last full run")
    args = ap.parse_args()
    target = RESULTS / "synthesis.json"
    if args.table:
        print(table(target))
        return 0
    res = run(args.ops, args.quick)
    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / ("synthesis-quick.json" if args.quick else "synthesis.json")
    if args.ops and out.exists():  # the other operations' rows stay as they were measured
        kept = [r for r in json.loads(out.read_text())["rows"] if r["op"] not in args.ops]
        order = [op for op, *_ in PLAN]
        res["rows"] = sorted(kept + res["rows"], key=lambda r: order.index(r["op"]))
    res["environment"] = environment()
    out.write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
