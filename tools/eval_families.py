"""Run sampled scenes of every family, supervised and G alone, and summarise — the
tuning bench behind the library (a quick look; `des-auv campaign` is the real thing).

    python tools/eval_families.py [-k 6] [--seed 0] [--families u_trap,maze] [--noisy]
                                  [--modes sup,G] [--figures DIR] [-j 2]
                                  [--set abeam_clear=20 ...]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter, defaultdict
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

NOISE = {"noise": 5.0, "dropout": 0.1, "beam_width": 6.0}


def run_one(job: tuple[str, int, int, bool, bool, str | None, dict[str, float]]
            ) -> dict[str, Any]:
    import dataclasses

    import yaml

    from sim.experiment.families import load_family, sample_scene
    from sim.experiment.metrics import run_metrics
    from sim.experiment.scenario import parse_scenario
    from sim.supervision.closed_loop import SupervisorParams, run_closed_loop
    from sim.supervision.guards import GuardParams

    fam_name, seed, index, supervised, noisy, figs, over = job
    gfields = {f.name for f in dataclasses.fields(GuardParams)}
    guards = GuardParams(**{k: v for k, v in over.items() if k in gfields})
    sup_params = SupervisorParams(**{k: v for k, v in over.items() if k not in gfields})
    fam = load_family(Path("sim/families") / f"{fam_name}.yaml")
    doc, params = sample_scene(fam, seed, index)
    if noisy:
        doc["sonar"] = dict(NOISE)
        doc["name"] += "_noisy"
    sc = parse_scenario(yaml.safe_dump(doc, sort_keys=False), doc["name"])
    t0 = time.perf_counter()
    try:
        run = run_closed_loop(sc, sc.duration, supervised=supervised, seed=index,
                              guards=guards, sup_params=sup_params)
    except Exception as exc:  # noqa: BLE001 - the bench reports it
        return {"family": fam_name, "index": index, "sup": supervised, "noisy": noisy,
                "outcome": "error", "why": f"{type(exc).__name__}: {exc}"[:200]}
    m = run_metrics(run, sc)
    row = {"family": fam_name, "index": index, "sup": supervised, "noisy": noisy,
           "outcome": m["outcome"], "time": round(m["time"]),
           "clear": round(m["min_clearance"], 1), "interv": m["interventions"],
           "plans": m["plans"], "repeats": m["livelock_repeats"],
           "envelope": m.get("in_envelope", True), "wall": round(time.perf_counter() - t0, 1),
           "params": params}
    bad = m["outcome"] != "goal" or m["min_clearance"] < 10 or not m.get("in_envelope", True)
    if figs and bad and supervised:
        from sim.output.files import write_run

        out = Path(figs) / f"{sc.name}_{'sup' if supervised else 'G'}"
        write_run(run, sc, m, out, figures=True)
    return row


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("-k", type=int, default=6)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--families", default="")
    ap.add_argument("--noisy", action="store_true")
    ap.add_argument("--modes", default="sup")
    ap.add_argument("--figures", default=None)
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--set", action="append", default=[],
                    help="override a GuardParams/SupervisorParams field: name=value")
    a = ap.parse_args()
    from sim.experiment.families import family_names

    fams = a.families.split(",") if a.families else family_names()
    modes = [m == "sup" for m in a.modes.split(",")]
    over = {k: float(v) for k, v in (kv.split("=", 1) for kv in a.set)}
    jobs = [(f, a.seed, i, sup, a.noisy, a.figures, over) for f in fams for i in range(a.k)
            for sup in modes]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(a.j) as pool:
        rows = list(pool.map(run_one, jobs))
    by: dict[tuple[str, bool], Counter[str]] = defaultdict(Counter)
    for r in rows:
        key = r["outcome"]
        if r["outcome"] == "goal" and (r.get("clear", 99) < 10 or not r.get("envelope", True)):
            key = "goal-unsafe"
        by[(r["family"], r["sup"])][key] += 1
    for (f, sup), c in sorted(by.items()):
        print(f"{f:10} {'Gc+M' if sup else 'G   '} {dict(c)}")
    for r in rows:
        if r["outcome"] != "goal" or r.get("clear", 99) < 10 or not r.get("envelope", True):
            print("  ", {k: v for k, v in r.items() if k != "params"}, r.get("params"))
    print(f"{len(rows)} runs in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
