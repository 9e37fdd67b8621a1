"""Issue 37: the symbolic and compositional engines on the scalable families
(benchmarks/families), beside the explicit engine and libFAUDES (IsNonblocking on a
generator vector — its compositional check —, SupCon on the composed plant and
specification), each run in a fresh process; libFAUDES and the explicit engine are
stopped after LIMIT seconds and not tried at larger sizes once they were.

`python benchmarks/large.py [--quick] [--full]`; the table for docs/performance.md with
`--table`.  `--full` adds the symbolic engine on the philosophers at N = 1,000.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from environment import environment
from synthesis import _child

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
LIMIT = 60.0

FAMILY = {
    "line": "transfer_line(*ARGS)",
    "phil": "philosophers(*ARGS)",
    "agv": "agv_zones(*ARGS)",
    "tower": "cat_mouse_tower(*ARGS)",
}

ENGINES = {
    "symbolic_nb": """
from des_auv.symbolic import symbolic_nonblocking
t0 = time.perf_counter(); v = symbolic_nonblocking(fam.components); t = time.perf_counter() - t0
out = {"s": t, "holds": v.holds, "reachable": v.reachable,
       "witness_len": len(v.witness) if v.witness is not None else None,
       "bdd_nodes": v.bdd_nodes}
""",
    "compositional_nb": """
from des_auv.algorithms.modular import modular_nonblocking
t0 = time.perf_counter(); v = modular_nonblocking(fam.components); t = time.perf_counter() - t0
out = {"s": t, "holds": v.holds, "largest": v.largest,
       "witness_len": len(v.witness) if v.witness is not None else None}
""",
    "explicit_nb": """
import des_auv
t0 = time.perf_counter(); h = des_auv.parallel(*fam.components)
ok = des_auv.is_nonblocking(h); t = time.perf_counter() - t0
out = {"s": t, "holds": ok, "reachable": h.n_states}
""",
    "faudes_nb": """
import faudes
from testsupport.faudes_oracle import to_faudes
vec = faudes.GeneratorVector()
for a in fam.components:
    vec.Append(to_faudes(a))
t0 = time.perf_counter(); ok = faudes.IsNonblocking(vec); t = time.perf_counter() - t0
out = {"s": t, "holds": bool(ok)}
""",
    "symbolic_sup": """
from des_auv.symbolic import symbolic_supcon
t0 = time.perf_counter(); r = symbolic_supcon(fam.plants, fam.specs, limit=0)
t = time.perf_counter() - t0
out = {"s": t, "states": r.states, "empty": r.empty, "iterations": r.iterations}
""",
    "explicit_sup": """
import des_auv
from des_auv.algorithms.control import synthesize
t0 = time.perf_counter()
r = synthesize(des_auv.parallel(*fam.plants), des_auv.parallel(*fam.specs))
t = time.perf_counter() - t0
out = {"s": t, "states": r.supervisor.n_states, "empty": r.empty}
""",
    "faudes_sup": """
import faudes
import des_auv
from des_auv.algorithms.control import align_spec
from testsupport.faudes_oracle import to_faudes
plant = des_auv.parallel(*fam.plants)
p = to_faudes(plant); k = to_faudes(align_spec(plant, des_auv.parallel(*fam.specs))[0])
t0 = time.perf_counter(); g = faudes.System(); faudes.SupCon(p, k, g)
t = time.perf_counter() - t0
out = {"s": t, "states": g.Size()}
""",
}

# (operation, family, sizes, quick sizes, engines); a size is the generator's arguments
PLAN: list[tuple[str, str, list[tuple[int, ...]], list[tuple[int, ...]], list[str]]] = [
    ("nonblocking", "line", [(10, 2), (17, 2), (25, 2), (40, 3)], [(10, 2), (17, 2)],
     ["symbolic_nb", "compositional_nb", "explicit_nb", "faudes_nb"]),
    ("nonblocking", "phil", [(10,), (100,), (300,), (1000,), (3000,)], [(10,), (100,)],
     ["compositional_nb", "faudes_nb", "explicit_nb"]),
    ("nonblocking", "phil", [(10,), (100,), (200,), (300,)], [(10,)], ["symbolic_nb"]),
    ("nonblocking", "agv", [(4, 8, 3), (8, 16, 3), (16, 32, 3)], [(4, 8, 3)],
     ["symbolic_nb", "compositional_nb", "explicit_nb", "faudes_nb"]),
    ("supcon", "line", [(8, 1), (10, 1), (12, 1), (20, 1), (30, 1), (60, 1)],
     [(8, 1), (30, 1)], ["symbolic_sup", "explicit_sup", "faudes_sup"]),
    ("supcon", "tower", [(2, 1), (4, 1), (8, 1), (4, 2)], [(2, 1)],
     ["symbolic_sup", "explicit_sup", "faudes_sup"]),
]
FULL = [("nonblocking", "phil", [(1000,)], [(1000,)], ["symbolic_nb"])]


def _body(family: str, args: tuple[int, ...], engine: str) -> str:
    return ("from benchmarks.families import *\n"
            f"ARGS = {args!r}\nfam = {FAMILY[family]}\n" + ENGINES[engine])


def run(quick: bool, full: bool) -> dict[str, Any]:
    try:
        import faudes  # noqa: F401
        have_faudes = True
    except ImportError:
        have_faudes = False
    rows: list[dict[str, Any]] = []
    for op, family, sizes, small, engines in PLAN + (FULL if full else []):
        stopped: set[str] = set()
        for args in small if quick else sizes:
            for engine in engines:
                if engine in stopped or (engine.startswith("faudes") and not have_faudes):
                    continue
                limited = not engine.startswith(("symbolic", "compositional"))
                got = _child(_body(family, args, engine), 0, LIMIT if limited else 1800)
                if "timeout" in got or "error" in got:
                    stopped.add(engine)
                row = {"op": op, "family": family, "size": list(args), "engine": engine,
                       **got}
                rows.append(row)
                print("  " + ", ".join(f"{k}={v:.3f}" if isinstance(v, float) else f"{k}={v}"
                                       for k, v in row.items()), flush=True)
    return {"rows": rows, "limit_s": LIMIT}


def _cell(r: dict[str, Any] | None) -> str:
    if r is None:
        return ""
    if "timeout" in r:
        return f"> {r['timeout']:.0f} s"
    if "error" in r:
        why = r["error"].split(": ", 1)[-1]
        return f"failed ({why[:40]}{'…' if len(why) > 40 else ''})"
    return f"{r['s']:.2f} s"


def _big(n: int) -> str:
    """1,234,567 below ten million, else 1.23 × 10^k (exact integers of any size)."""
    if n < 10_000_000:
        return f"{n:,}"
    digits = str(n)
    return f"{digits[0]}.{digits[1:3]} × 10^{len(digits) - 1}"


def table(path: Path) -> str:
    data = json.loads(path.read_text())
    by: dict[tuple[str, str, str], dict[str, dict[str, Any]]] = {}
    for r in data["rows"]:
        by.setdefault((r["op"], r["family"], ",".join(map(str, r["size"]))), {})[
            r["engine"].rsplit("_", 1)[0]] = r
    out = ["| operation | family (size) | result | symbolic | compositional | explicit | "
           "libFAUDES |", "|---|---|---|---:|---:|---:|---:|"]
    for (op, family, size), got in by.items():
        first = next(r for r in got.values() if "s" in r) if any(
            "s" in r for r in got.values()) else {}
        if op == "nonblocking":
            res = "nonblocking" if first.get("holds") else "blocking"
            reach = got.get("symbolic", got.get("explicit", {})).get("reachable")
            if reach:
                res += f", {_big(reach)} states"
            wl = got.get("compositional", got.get("symbolic", {})).get("witness_len")
            if wl:
                res += f", string of {wl}"
        else:
            st = first.get("states")
            res = f"{_big(st)} states" if st is not None else ""
        out.append(f"| {op} | {FAMILY[family].split('(')[0]}({size}) | {res} | "
                   f"{_cell(got.get('symbolic'))} | {_cell(got.get('compositional'))} | "
                   f"{_cell(got.get('explicit'))} | {_cell(got.get('faudes'))} |")
    return "\n".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--full", action="store_true", help="also the slow symbolic rows")
    ap.add_argument("--table", action="store_true", help="print the Markdown table of the "
                    "last full run")
    args = ap.parse_args()
    target = RESULTS / "large.json"
    if args.table:
        print(table(target))
        return 0
    res = run(args.quick, args.full)
    res["environment"] = environment()
    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / ("large-quick.json" if args.quick else "large.json")
    out.write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
