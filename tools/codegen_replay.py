"""The generated code against the vehicle's own runs, at campaign scale (docs/codegen.md).

    python tools/codegen_replay.py replay [--runs 200] [--campaign sim/families/standard.yaml]
        run the campaign's first N scenes in closed loop (the Python runtime, each in every
        mode of the campaign), and replay every run's closed-loop log — what
        events_closed_loop.csv holds — through the generated C code (M/Gc for Gc under M,
        G's code for G alone): the same state name after every event, the same due alarms;
    python tools/codegen_replay.py rows DIR_PYTHON DIR_C
        compare two campaign folders row by row (wall times aside): `campaign run …` and
        `campaign run … --backend c` must give the same rows, run for run.

Exit 0 when everything agrees, 1 with the first differences.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402

import des_auv  # noqa: E402
from des_auv import shell  # noqa: E402
from des_auv.codegen import Compiled, build, generate_c  # noqa: E402
from des_auv.resources import packaged_spec  # noqa: E402
from testsupport.runtime_oracle import expected_due  # noqa: E402


def replay(runs: int, campaign_file: str) -> int:
    from sim.experiment.campaign import load_campaign
    from sim.experiment.families import sample_scene
    from sim.experiment.scenario import parse_scenario
    from sim.supervision.closed_loop import SupervisorParams, run_closed_loop

    Gc, G = des_auv.load_packaged("Gc"), des_auv.load_packaged("G")
    M = des_auv.load_supervisor(packaged_spec("M"))
    loop = des_auv.closed_loop(Gc, M)
    with tempfile.TemporaryDirectory() as tmp:
        codes = {"supervised": Compiled(build(g := generate_c(Gc, M, prefix="mgc"),
                                              folder=Path(tmp) / "mgc"), g.prefix),
                 "G": Compiled(build(h := generate_c(G, None, prefix="g", monitor=True),
                                     folder=Path(tmp) / "g"), h.prefix)}
        camp = load_campaign([campaign_file])
        t0 = time.perf_counter()
        events = done = 0
        bad: list[str] = []
        for job in camp.jobs(runs):
            doc, _ = sample_scene(job.entry.family(), job.seed, job.index)
            sc = parse_scenario(yaml.safe_dump(doc, sort_keys=False), doc["name"])
            run = run_closed_loop(sc, sc.duration, supervised=job.mode == "supervised",
                                  seed=job.index,
                                  sup_params=SupervisorParams(livelock_stop=job.livelock_stop))
            code = codes[job.mode]
            s = code.new_state()
            for entry in run.log:
                if code.state_name(s) != entry.source:
                    bad.append(f"{job.key}: t = {entry.time}: code in {code.state_name(s)}, "
                               f"the log says {entry.source}")
                    break
                if job.mode == "supervised":
                    want = expected_due(loop, M, loop.state_index(entry.source))
                    if code.due(s) != want:
                        bad.append(f"{job.key}: {entry.source}: due {code.due(s)} != {want}")
                        break
                if code.step(s, code.event_id(entry.event)) != 0 or \
                        code.state_name(s) != entry.target:
                    bad.append(f"{job.key}: {entry.source} --{entry.event}--> "
                               f"{code.state_name(s)}, the log says {entry.target}")
                    break
                events += 1
            done += 1
        wall = time.perf_counter() - t0
    print(f"{done} runs of {campaign_file} ({runs} scenes), {events} logged events replayed "
          f"through the generated code in {wall:.0f} s: {len(bad)} differences")
    for b in bad[:10]:
        print("  " + b)
    return shell.verdict(not bad)


def _rows(folder: str) -> dict[str, dict[str, Any]]:
    out = {}
    for line in (Path(folder) / "rows.jsonl").read_text(encoding="utf-8").splitlines():
        row = json.loads(line)
        row.pop("wall_time", None)
        out[row["key"]] = row
    return out


def rows(a: str, b: str) -> int:
    ra, rb = _rows(a), _rows(b)
    differ = sorted(k for k in ra.keys() | rb.keys() if ra.get(k) != rb.get(k))
    print(f"{len(ra)} rows in {a}, {len(rb)} in {b}: {len(differ)} differ")
    for k in differ[:10]:
        print(f"  {k}: {ra.get(k)} != {rb.get(k)}")
    return shell.verdict(not differ and len(ra) == len(rb))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("replay")
    r.add_argument("--runs", type=shell.count(100_000), default=200)
    r.add_argument("--campaign", default=str(ROOT / "sim" / "families" / "standard.yaml"))
    w = sub.add_parser("rows")
    w.add_argument("python_dir")
    w.add_argument("c_dir")
    a = ap.parse_args(argv)
    if a.cmd == "replay":
        return replay(a.runs, a.campaign)
    return rows(a.python_dir, a.c_dir)


if __name__ == "__main__":
    raise SystemExit(main())
