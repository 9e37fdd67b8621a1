"""The scaling table (issue 16): trim, check, parallel, supcon, minimise, project and
verify, each from 10^3 states to the largest size that fits this machine, libFAUDES
beside where it finishes within its time limit, and the log–log slope of the cost.

Every measurement runs in a fresh process (its time, its peak RSS); a size whose run
passes the limit ends that operation's series (larger ones would too).

    python benchmarks/scaling.py [--quick] [--limit 120] [--ops trim,check,...]
    python benchmarks/scaling.py --table      # the Markdown table from the last results

Inputs: random automata (testsupport/random_automata.py: 8 events, 3 transitions a state)
for trim, check and minimise; the transfer line (testsupport/transfer_line.py: N machines
and N − 1 buffers, 2^(2N−1) states) for parallel, project (onto the s_i: the f_i hidden)
and supcon (plant ‖ spec, 2·3^(N−1) supervisor states); the paper's Gc under M for
verify with the livelock bound k from 2 to 200.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

from environment import environment

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results" / "scaling.json"

PRELUDE = f"""
import json, resource, sys, time
sys.path.insert(0, {str(HERE)!r}); sys.path.insert(0, {str(HERE.parent)!r})
def done(**kw):
    kw["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps(kw))
"""

OURS = {
    "trim": """
from testsupport.random_automata import random_automaton
import des_auv
a = random_automaton({n})
t = time.perf_counter(); b = des_auv.trim(a); s = time.perf_counter() - t
done(seconds=s, states=a.n_states, transitions=a.n_transitions, result=b.n_states)
""",
    "check": """
from testsupport.random_automata import random_automaton
import des_auv
a = random_automaton({n})
t = time.perf_counter(); r = des_auv.check(a); s = time.perf_counter() - t
done(seconds=s, states=a.n_states, transitions=a.n_transitions, result=r.blocking_count)
""",
    "minimise": """
from testsupport.random_automata import random_automaton
import des_auv
a = random_automaton({n})
t = time.perf_counter(); b = des_auv.minimize(a); s = time.perf_counter() - t
done(seconds=s, states=a.n_states, transitions=a.n_transitions, result=b.n_states)
""",
    "parallel": """
from testsupport.transfer_line import machines, buffers
import des_auv
parts = machines({n}) + buffers({n})
t = time.perf_counter(); g = des_auv.parallel(*parts); s = time.perf_counter() - t
done(seconds=s, states=g.n_states, transitions=g.n_transitions, result=g.n_states)
""",
    "project": """
from testsupport.transfer_line import machines, buffers
import des_auv
g = des_auv.parallel(*(machines({n}) + buffers({n})))
keep = [e for e in g.events if e.startswith("s")]
t = time.perf_counter(); p = des_auv.project(g, keep); s = time.perf_counter() - t
done(seconds=s, states=g.n_states, transitions=g.n_transitions, result=p.n_states)
""",
    "supcon": """
from testsupport.transfer_line import plant_and_spec
import des_auv
p, k = plant_and_spec({n})
t = time.perf_counter(); sup = des_auv.supcon(p, k); s = time.perf_counter() - t
done(seconds=s, states=sup.n_states, transitions=sup.n_transitions, result=sup.n_states)
""",
    "verify": """
import des_auv
from des_auv.verify import verify
g = des_auv.load_packaged("Gc")
m = des_auv.load_supervisor(des_auv.resources.packaged_spec("M"))
t = time.perf_counter(); r = verify(g, m, bound={n}); s = time.perf_counter() - t
done(seconds=s, states={n}, transitions=0, result=int(r.ok))
""",
}

FAUDES_GEN = """
import faudes
from faudes_models import line, par, random_gen
"""

FAUDES = {
    "trim": """
g = random_gen({n})
t = time.perf_counter(); g.Trim(); s = time.perf_counter() - t
done(seconds=s, result=g.Size())
""",
    "check": """
g = random_gen({n})
t = time.perf_counter(); ok = faudes.IsNonblocking(g); s = time.perf_counter() - t
done(seconds=s, result=int(ok))
""",
    "minimise": """
g = random_gen({n})
r = faudes.System()
t = time.perf_counter(); faudes.StateMin(g, r); s = time.perf_counter() - t
done(seconds=s, result=r.Size())
""",
    "parallel": """
ms, bs = line({n})
t = time.perf_counter(); g = par(ms + bs); s = time.perf_counter() - t
done(seconds=s, result=g.Size())
""",
    "project": """
ms, bs = line({n})
g = par(ms + bs)
keep = faudes.Alphabet()
for i in range(1, {n} + 1):
    keep.Insert(f"s{{i}}")
r = faudes.System()
t = time.perf_counter(); faudes.Project(g, keep, r); s = time.perf_counter() - t
done(seconds=s, result=r.Size())
""",
    "supcon": """
ms, bs = line({n})
p, k = par(ms), par(bs)
faudes.InvProject(k, p.Alphabet())
r = faudes.System()
t = time.perf_counter(); faudes.SupCon(p, k, r); s = time.perf_counter() - t
done(seconds=s, result=r.Size())
""",
}

SIZES = {
    "trim": [10**3, 10**4, 10**5, 10**6, 10**7],
    "check": [10**3, 10**4, 10**5, 10**6, 10**7],
    "minimise": [10**3, 10**4, 10**5, 10**6, 10**7],
    "parallel": [5, 7, 9, 11, 12, 13],
    "project": [5, 7, 9, 11, 12],
    "supcon": [6, 8, 10, 12, 13, 14],
    "verify": [2, 5, 10, 20, 50, 100, 200],
}
QUICK = {k: v[:2] for k, v in SIZES.items()}
SIZE_OF = {"parallel": "N", "project": "N", "supcon": "N", "verify": "k"}


def _child(code: str, limit: float) -> dict[str, Any]:
    """Run one measurement in a fresh process.  ``limit`` bounds the operation's own
    time; the process (which also builds or loads its input) gets 5× that and 5 minutes
    more.  A run over the limit is recorded as ``timeout``, a failure with its last
    line."""
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             timeout=5 * limit + 300, check=False)
    except subprocess.TimeoutExpired:
        return {"timeout": limit}
    if out.returncode != 0:
        return {"error": (out.stderr.strip().splitlines() or ["?"])[-1][:200]}
    res: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    if res.get("seconds", 0.0) > limit:
        return {"timeout": limit, "over": res}
    return res


def _states_of(op: str, n: int) -> float:
    """How many states size ``n`` of operation ``op`` has (for the prediction)."""
    if op in ("parallel", "project"):
        return 2.0 ** (2 * n - 1)
    if op == "supcon":
        return 2.0 * 3.0 ** (n - 1)
    return float(n)


def _predicted(op: str, n0: int, seconds: float, n: int) -> float:
    """A lower estimate of the time at size ``n`` from the time at ``n0``: linear in the
    states (every operation here is at least linear)."""
    return seconds * _states_of(op, n) / _states_of(op, n0)


def faudes_available() -> bool:
    try:
        import faudes  # noqa: F401
    except ImportError:
        return False
    return True


def _save(res: dict[str, Any], quick: bool) -> dict[str, Any]:
    """Write the results (after each operation: a long run stopped keeps what it did);
    a partial run updates its operations only, each keeping the environment it was
    measured on."""
    env = environment()
    for rows in res["ops"].values():
        for row in rows:
            row["environment"] = env
    path = RESULTS.with_name("scaling-quick.json") if quick else RESULTS
    if not quick and RESULTS.exists():
        old = json.loads(RESULTS.read_text())
        old["ops"].update(res["ops"])
        res = {**old, **{k: v for k, v in res.items() if k != "ops"}, "ops": old["ops"]}
    res["environment"] = env
    path.parent.mkdir(exist_ok=True)  # (a quick run writes what it measured, nothing else)
    path.write_text(json.dumps(res, indent=2) + "\n")
    return res


def run(ops: list[str], quick: bool, limit: float, faudes_limit: float) -> dict[str, Any]:
    sizes = QUICK if quick else SIZES
    have_faudes = faudes_available()
    out: dict[str, Any] = {"limit_s": limit, "faudes_limit_s": faudes_limit, "ops": {}}
    for op in ops:
        rows = []
        ours_alive = faudes_alive = True
        last: dict[str, tuple[int, float]] = {}
        for n in sizes[op]:
            row: dict[str, Any] = {"size": n}
            for who, alive, prefix, code, lim in (
                    ("ours", ours_alive, "", OURS[op], limit),
                    ("faudes", faudes_alive and have_faudes and op in FAUDES,
                     FAUDES_GEN, FAUDES.get(op, ""), faudes_limit)):
                if not alive:
                    continue
                if who in last and _predicted(op, *last[who], n) > lim:
                    # at least linear growth from the last size: it would pass the limit
                    row[who] = {"skipped": f"predicted over {lim:.0f} s"}
                else:
                    row[who] = _child(PRELUDE + prefix + code.format(n=n), lim)
                if "seconds" in row[who]:
                    last[who] = (n, row[who]["seconds"])
                elif who == "ours":
                    ours_alive = False
                else:
                    faudes_alive = False
            rows.append(row)
            print(op, json.dumps(row), flush=True)
            if not ours_alive and not faudes_alive:
                break
        out["ops"][op] = rows
        _save(out, quick)
    return out


def slope(rows: list[dict[str, Any]], who: str, x: str = "states") -> float | None:
    """Least-squares slope of log(time) against log(size), over the runs of 10 ms or
    more (below that, start-up noise hides the growth)."""
    pts = [(math.log(r[who][x]), math.log(r[who]["seconds"])) for r in rows
           if "seconds" in r.get(who, {}) and r[who]["seconds"] >= 0.01 and r[who][x] > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx else None


def _fmt_s(v: dict[str, Any] | None) -> str:
    if not v:
        return "—"
    if "seconds" in v:
        s = v["seconds"]
        return f"{s * 1000:.1f} ms" if s < 1 else f"{s:.2f} s"
    if "timeout" in v:
        return f"> {v['timeout']:.0f} s"
    if "skipped" in v:
        return "(> limit)"
    return "error"


def table(res: dict[str, Any]) -> str:
    lines = ["| operation | size | states | transitions | des-auv | peak RSS | libFAUDES | "
             "libFAUDES ÷ des-auv |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    slopes = []
    for op, rows in res["ops"].items():
        for r in rows:
            o, f = r.get("ours", {}), r.get("faudes")
            ratio = ""
            if f and "seconds" in f and "seconds" in o and o["seconds"] > 0:
                q = f["seconds"] / o["seconds"]
                ratio = f"{q:.0f}×" if q >= 10 else f"{q:.1f}×"
            size = f"{SIZE_OF.get(op, 'n')} = {r['size']:,}"
            states = f"{o['states']:,}" if "states" in o else ""
            trans = f"{o['transitions']:,}" if o.get("transitions") else ""
            peak = f"{o['peak_mb']:,.0f} MB" if "peak_mb" in o else ""
            lines.append(f"| {op} | {size} | {states} | {trans} | {_fmt_s(o)} | {peak} | "
                         f"{_fmt_s(f)} | {ratio} |")
        x = "states"
        so = slope(rows, "ours", x)
        sf = None
        if any("faudes" in r for r in rows):  # libFAUDES rows carry no sizes: ours'
            fr = [{"faudes": {**r["faudes"], x: r["ours"].get(x, 0)}} for r in rows
                  if "faudes" in r and "ours" in r]
            sf = slope(fr, "faudes", x)
        slopes.append(f"| {op} | {'' if so is None else f'{so:.2f}'} | "
                      f"{'' if sf is None else f'{sf:.2f}'} |")
    lines += ["", "Growth of the cost with the size of the input (log–log slope of time "
              "against states; for verify, against k):", "",
              "| operation | des-auv | libFAUDES |", "|---|---:|---:|", *slopes]
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--limit", type=float, default=300.0, help="seconds per run of ours")
    ap.add_argument("--faudes-limit", type=float, default=120.0)
    ap.add_argument("--ops", default=",".join(OURS))
    ap.add_argument("--table", action="store_true", help="print the table of the results")
    args = ap.parse_args()
    if args.table:
        print(table(json.loads(RESULTS.read_text())))
        return 0
    ops = [o for o in args.ops.split(",") if o]
    unknown = sorted(set(ops) - set(OURS))
    if unknown:
        print(f"error: unknown operation {unknown[0]!r} (one of {', '.join(OURS)})",
              file=sys.stderr)
        return 2
    run(ops, args.quick, args.limit, args.faudes_limit)
    path = RESULTS.with_name("scaling-quick.json") if args.quick else RESULTS
    print(table(json.loads(path.read_text())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
