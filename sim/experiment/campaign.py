"""Campaigns: many sampled scenes, run in closed loop on a Dask cluster, one row per run.

A campaign is read from family files (``sim/families/*.yaml``) or from a campaign file
that weighs several families, with overrides (``sim/families/standard.yaml``)::

    campaign: standard
    seed: 2026
    modes: {supervised: 1.0, G: 0.2}   # the share of the scenes run in each mode
    livelock_stop: 8                    # end a run after a cycle repeated 8× in place
    set: {vehicle_model: remus6dof}     # optional: settings for every family below
    families:
      - {family: u_trap, weight: 3}
      - {family: u_trap, name: u_trap_noisy, weight: 2,
         set: {noise: {choice: [2, 5]}, dropout: 0.1, beam_width: 6}}

Scene ``i`` of a campaign belongs to the family that a smooth weighted round robin (the
deterministic interleaving nginx uses for weighted upstreams) gives it, so the first
100 scenes of a 1,000-scene campaign are the 100 scenes of a 100-scene one.  Within its
family it is sample ``j`` (:func:`sim.experiment.families.sample_scene` under the
campaign's seed): reproducible from (family, seed, j).  A mode of share ``s`` runs the
scenes whose ``j`` is a multiple of ``round(1 / s)``.

Execution is ``dask.distributed`` — a ``LocalCluster`` of one single-threaded worker
process per core by default, or an existing scheduler (``--scheduler tcp://HOST:PORT``).
Each finished row is appended to ``rows.jsonl`` and flushed to disk before the next is
taken, so a campaign stopped at any point (Ctrl-C, the machine going down) resumes from
its folder, re-running only the runs that have no row; rows are keyed and never written
twice.  A run that raises becomes a row with outcome ``error`` and its message; a worker
that dies is replaced by Dask and its run re-scheduled (after three deaths the run is
an ``error`` row).  At the end ``rows.parquet`` (pyarrow) and ``rows.csv`` hold every row
in campaign order, and ``traces/<key>/`` the track and events of every failing run.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, TextIO

from des_auv.errors import DesError, SpecError, UsageError
from des_auv.io.located import Checker, LocatedMap, load_located, read_text
from des_auv.limits import MAX_YAML_BYTES

from .families import FAMILY_DIR, Family, parse_family
from .suite import _bar

__all__ = ["Campaign", "Entry", "Job", "load_campaign", "run_job", "run_campaign",
           "read_rows", "OUTCOMES", "MODES", "ROW_FIELDS", "with_settings", "time_score"]

MODES = ("supervised", "G")
OUTCOMES = ("goal", "collision", "envelope", "livelock", "time", "surfaced", "error")
ROWS = "rows.jsonl"
MANIFEST = "campaign.json"
FORMAT = 1
# The columns every row has, in this order; the family's parameters follow as p_<name>.
ROW_FIELDS = ("key", "scene", "family", "template", "seed", "index", "mode", "noisy",
              "outcome", "failure", "safe", "time", "path_length", "reference_length",
              "time_score", "min_clearance",
              "safety_radius", "min_altitude", "min_depth", "max_depth", "in_envelope",
              "interventions", "plans", "state_changes", "livelock_repeats",
              "livelock_rounds", "time_trapped", "events", "wall_time", "error")


# --------------------------------------------------------------------------- the plan
@dataclass(frozen=True)
class Entry:
    """One family of a campaign: its text (kept, so a resumed campaign samples the same
    scenes), its weight and the parameters it overrides."""

    name: str
    family_text: str
    family_path: str
    weight: float = 1.0
    overrides: Mapping[str, Any] = field(default_factory=dict)

    def family(self) -> Family:
        fam = parse_family(self.family_text, self.family_path)
        fam.name = self.name
        fam.parameters = {**fam.parameters, **self.overrides}
        return fam


@dataclass(frozen=True)
class Job:
    """One run: the ``index``-th sample of ``entry`` in ``mode``."""

    entry: Entry
    seed: int
    index: int
    mode: str
    livelock_stop: int
    order: int  # the scene's place in the campaign
    backend: str = "python"  # what steps the automaton (the run is the same either way)

    @property
    def key(self) -> str:
        return f"{self.entry.name}/{self.seed}/{self.index}/{self.mode}"


@dataclass
class Campaign:
    name: str
    entries: list[Entry]
    seed: int = 0
    modes: dict[str, float] = field(default_factory=lambda: {"supervised": 1.0})
    livelock_stop: int = 8
    sources: list[str] = field(default_factory=list)

    def scenes(self, n: int) -> Iterator[tuple[int, Entry, int]]:
        """(campaign order, entry, sample index) of the first ``n`` scenes: a smooth
        weighted round robin over the entries, so every prefix keeps the weights."""
        current = [0.0] * len(self.entries)
        total = sum(e.weight for e in self.entries)
        counts = [0] * len(self.entries)
        for i in range(n):
            for k, e in enumerate(self.entries):
                current[k] += e.weight
            k = max(range(len(current)), key=lambda q: (current[q], -q))
            current[k] -= total
            yield i, self.entries[k], counts[k]
            counts[k] += 1

    def jobs(self, n: int) -> list[Job]:
        out = []
        for order, entry, j in self.scenes(n):
            for mode, share in self.modes.items():
                every = max(1, round(1 / share)) if share > 0 else 0
                if every and j % every == 0:
                    out.append(Job(entry, self.seed, j, mode, self.livelock_stop, order))
        return out

    def manifest(self, runs: int) -> dict[str, Any]:
        return {"format": FORMAT, "name": self.name, "seed": self.seed, "runs": runs,
                "modes": self.modes, "livelock_stop": self.livelock_stop,
                "sources": self.sources,
                "entries": [{"name": e.name, "family_path": e.family_path,
                             "family_sha256": hashlib.sha256(
                                 e.family_text.encode()).hexdigest(),
                             "family_text": e.family_text, "weight": e.weight,
                             "overrides": dict(e.overrides)} for e in self.entries]}

    @classmethod
    def from_manifest(cls, m: Mapping[str, Any]) -> Campaign:
        entries = [Entry(e["name"], e["family_text"], e["family_path"], float(e["weight"]),
                         e["overrides"]) for e in m["entries"]]
        return cls(m["name"], entries, int(m["seed"]), dict(m["modes"]),
                   int(m["livelock_stop"]), list(m.get("sources", [])))


def _family_file(ck: Checker, where: Any, key: str, name: str, base: Path) -> Path:
    for cand in (base / name, base / f"{name}.yaml", FAMILY_DIR / f"{name}.yaml"):
        if cand.is_file():
            return cand
    raise ck.fail(where, f"no family {name!r} (neither a file beside the campaign nor one "
                         f"of {', '.join(sorted(f.stem for f in FAMILY_DIR.glob('*.yaml')))})",
                  key)


def _modes(ck: Checker, doc: LocatedMap, key: str) -> dict[str, float]:
    v = doc[key]
    if not isinstance(v, LocatedMap):
        names = ck.names(doc, key, "modes")
        v_out = {n: 1.0 for n in names}
    else:
        v_out = {str(k): ck.number(v, k, f"modes: the share of {k}", lo=0.0)
                 for k in v}
    for m, share in v_out.items():
        if m not in MODES:
            raise ck.fail(doc, f"unknown mode {m!r} (known: {', '.join(MODES)})", key)
        if share > 1:
            raise ck.fail(doc, f"mode {m}: a share is at most 1 (got {share:g})", key)
    if not any(s > 0 for s in v_out.values()):
        raise ck.fail(doc, "modes: no mode runs anything", key)
    return v_out


def _campaign_file(text: str, path: str) -> Campaign:
    from .families import _distribution

    doc = load_located(text, path, "a campaign",
                       ("campaign", "description", "seed", "modes", "livelock_stop",
                        "set", "families"), ("campaign", "families"))
    ck = Checker(path)
    every: dict[str, Any] = {}  # the campaign's settings for all its families
    if "set" in doc:
        s_all = ck.mapping(doc, "set", "set")
        every = {str(k): _distribution(ck, s_all, k) for k in s_all}
    base = Path(path).resolve().parent
    entries: list[Entry] = []
    seen: set[str] = set()
    fams = ck.sequence(doc, "families", "families", allow_null=False)
    if not fams:
        raise ck.fail(doc, "families: a campaign needs at least one family", "families")
    for i in range(len(fams)):
        item = ck.mapping(fams, i, f"families[{i}]")
        ck.keys(item, ("family", "name", "weight", "set"), ("family",))
        fname = ck.string(item, "family", f"families[{i}].family")
        fpath = _family_file(ck, item, "family", fname, base)
        ftext = read_text(fpath, MAX_YAML_BYTES)
        fam = parse_family(ftext, str(fpath))
        name = ck.string(item, "name", f"families[{i}].name") if "name" in item \
            else fam.name
        if name in seen:
            raise ck.fail(item, f"two families are named {name!r}: give one a name:",
                          "family")
        seen.add(name)
        weight = ck.number(item, "weight", f"families[{i}].weight", lo=0.0) \
            if "weight" in item else 1.0
        if weight <= 0:
            raise ck.fail(item, f"families[{i}].weight must be positive", "weight")
        over: dict[str, Any] = dict(every)
        if "set" in item:
            s = ck.mapping(item, "set", f"families[{i}].set")
            over.update({str(k): _distribution(ck, s, k) for k in s})
        entry = Entry(name, ftext, str(fpath), float(weight), over)
        try:
            from .families import sample_scene

            sample_scene(entry.family(), 0, 0)
        except SpecError as exc:
            raise ck.fail(item, f"family {name}: with these settings it does not build a "
                                f"valid scene: {exc.message}", "set") from None
        except (KeyError, TypeError, ValueError) as exc:
            raise ck.fail(item, f"family {name}: its settings do not fit template "
                                f"{fam.template!r}: {type(exc).__name__} {exc}",
                          "set") from None
        entries.append(entry)
    return Campaign(
        ck.string(doc, "campaign", "campaign"), entries,
        ck.integer(doc, "seed", "seed", lo=0) if "seed" in doc else 0,
        _modes(ck, doc, "modes") if "modes" in doc else {"supervised": 1.0},
        ck.integer(doc, "livelock_stop", "livelock_stop", lo=0)
        if "livelock_stop" in doc else 8,
        [path])


def with_settings(campaign: Campaign, settings: Mapping[str, Any]) -> Campaign:
    """The campaign with ``settings`` set in every family (``--vehicle-model``): they
    win over the files' own; kept in the manifest, so a resumed campaign has them."""
    if not settings:
        return campaign
    entries = [replace(e, overrides={**e.overrides, **settings}) for e in campaign.entries]
    return replace(campaign, entries=entries)


def load_campaign(paths: Sequence[str | Path]) -> Campaign:
    """Family files and campaign files, merged into one campaign (each family weight 1
    unless a campaign file weighs it); seed, modes and livelock stop from the first
    campaign file."""
    if not paths:
        raise UsageError("campaign: name at least one family or campaign file")
    entries: list[Entry] = []
    camp: Campaign | None = None
    for p in paths:
        text = read_text(p, MAX_YAML_BYTES)
        probe = load_located(text, str(p))
        if isinstance(probe, LocatedMap) and "campaign" in probe:
            c = _campaign_file(text, str(p))
            camp = camp or c
            entries += c.entries
        else:
            fam = parse_family(text, str(p))
            entries.append(Entry(fam.name, text, str(p)))
    names = [e.name for e in entries]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise UsageError(f"campaign: family {dup[0]!r} is named twice among the inputs")
    base = camp or Campaign("+".join(names[:3]) + ("+…" if len(names) > 3 else ""), [])
    return Campaign(base.name, entries, base.seed, dict(base.modes), base.livelock_stop,
                    [str(p) for p in paths])


# --------------------------------------------------------------------------- one run
def _failure(outcome: str, mode: str, m: Mapping[str, Any]) -> str:
    """The failure class of a run ('' when it reached the goal safely).  The time limit
    after three rounds of Σ12 Σ24 Σ41 — read through the hand-overs Σ24/Σ42, as M's trap
    detector and ``verify`` read the cycle — is a livelock."""
    if outcome == "goal":
        return "" if m["min_clearance"] >= m["safety_radius"] else "clearance"
    if outcome == "livelock" or (outcome == "time" and m["livelock_rounds"] >= 3):
        return "livelock of G" if mode == "G" else "loop of M"
    if outcome == "time" and mode == "supervised" and m["interventions"] >= 3:
        return "loop of M"
    return {"time": "time limit", "surfaced": "surfaced (M gave up)"}.get(outcome, outcome)


def time_score(row: Mapping[str, Any], speed: float) -> float | None:
    """BARN's score of a run (Perille et al., *Benchmarking Metric Ground Navigation*,
    SSRR 2020; the BARN Challenge, Xiao et al. 2023): 0 unless a success, else the
    optimal time OT over the actual time AT clipped to [OT, 8 OT] — OT the reference
    path on the true map (:func:`sim.experiment.metrics.reference_path`) at the
    vehicle's nominal speed.  BARN clips from 4 OT (its robots are slow); from OT the
    score still tells a direct run from a long way round.  None: no reference path."""
    ref = row.get("reference_length")
    if not ref:
        return None
    if row.get("failure") or row.get("outcome") != "goal":
        return 0.0
    ot = float(ref) / speed
    return round(ot / min(max(float(row["time"]), ot), 8 * ot), 4)


def _scalar(v: Any) -> Any:
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(v)
    return v


def _finite(v: Any) -> Any:
    return None if isinstance(v, float) and not math.isfinite(v) else v


def run_job(job: Job) -> dict[str, Any]:
    """Run one job; never raises — a run that fails is a row with outcome ``error``.
    The row carries ``_trace`` (track, events, scene) for a run that did not reach the
    goal safely: the client writes it (workers may not share its disk)."""
    import yaml

    from ..control.loop import vehicle_params
    from ..supervision.closed_loop import SupervisorParams, run_closed_loop
    from .families import DISTURBANCE_PARAMS, sample_scene
    from .metrics import run_metrics
    from .scenario import parse_scenario

    t0 = time.perf_counter()
    row: dict[str, Any] = {"key": job.key, "scene": "", "family": job.entry.name,
                           "template": "", "seed": job.seed, "index": job.index,
                           "mode": job.mode, "noisy": False, "order": job.order}
    try:
        fam = job.entry.family()
        row["template"] = fam.template
        doc, params = sample_scene(fam, job.seed, job.index)
        row["scene"] = doc["name"]
        row["noisy"] = any(float(params.get(k) or 0) != 0 for k in DISTURBANCE_PARAMS)
        row.update({f"p_{k}": _scalar(v) for k, v in params.items()})
        sc = parse_scenario(yaml.safe_dump(doc, sort_keys=False), doc["name"])
        run = run_closed_loop(sc, sc.duration, supervised=job.mode == "supervised",
                              seed=job.index,
                              sup_params=SupervisorParams(livelock_stop=job.livelock_stop),
                              backend=job.backend)
        m = run_metrics(run, sc)
    except Exception as exc:  # noqa: BLE001 - a campaign records it and goes on
        row.update(outcome="error", failure="error", error=f"{type(exc).__name__}: {exc}",
                   wall_time=round(time.perf_counter() - t0, 3))
        return row
    outcome = m["outcome"]
    if outcome != "collision" and not m["in_envelope"]:
        outcome = "envelope"  # out of the depth envelope: a failure whatever came after
    events = run.event_string()
    row.update(
        outcome=outcome, failure=_failure(outcome, job.mode, m),
        safe=outcome not in ("collision", "envelope") and
        m["min_clearance"] >= m["safety_radius"],
        time=m["time"], path_length=round(m["path_length"], 1),
        reference_length=None if m["reference_length"] is None
        else round(m["reference_length"], 1),
        min_clearance=_finite(round(m["min_clearance"], 2)),
        safety_radius=m["safety_radius"], min_altitude=_finite(round(m["min_altitude"], 2)),
        min_depth=round(m["min_depth"], 2), max_depth=round(m["max_depth"], 2),
        in_envelope=m["in_envelope"], interventions=m["interventions"], plans=m["plans"],
        state_changes=m["state_changes"], livelock_repeats=m["livelock_repeats"],
        livelock_rounds=m["livelock_rounds"], time_trapped=m["time_trapped"],
        events=" ".join(events[:200]) + (" …" if len(events) > 200 else ""),
        wall_time=round(time.perf_counter() - t0, 3), error="")
    row["time_score"] = time_score(row, vehicle_params(sc).nominal_speed)
    if row["failure"]:
        tr = run.trace
        step = 2
        row["_trace"] = {
            "scene": doc,
            "track": [[round(float(a), 1) for a in v[::step]]
                      for v in (tr.t, tr.x, tr.y, tr.depth)],
            "states": list(tr.state[::step]),
            "events": [[round(e.time, 1), e.source, e.event, e.target]
                       for e in run.plant_log],
            "plans": [p["path"] for p in run.plans]}
    return row


# --------------------------------------------------------------------------- storage
def read_rows(folder: str | Path) -> list[dict[str, Any]]:
    """The rows finished so far, once each (a torn last line — the campaign stopped
    while writing it — is not a row)."""
    p = Path(folder) / ROWS
    rows: dict[str, dict[str, Any]] = {}
    if not p.exists():
        return []
    with p.open(encoding="utf-8") as f:
        for line in f:
            if not line.endswith("\n"):
                break
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                continue
            rows.setdefault(r["key"], r)
    return sorted(rows.values(), key=lambda r: (r.get("order", 0), MODES.index(r["mode"])
                                                if r["mode"] in MODES else 9))


def _repair(path: Path) -> None:
    """Cut a torn last line so that appending starts on a fresh one."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        path.write_bytes(data[:data.rfind(b"\n") + 1])


def _write_trace(folder: Path, row: dict[str, Any], trace: dict[str, Any]) -> None:
    import yaml

    out = folder / "traces" / row["key"].replace("/", "_")
    out.mkdir(parents=True, exist_ok=True)
    (out / "scene.yaml").write_text(yaml.safe_dump(trace["scene"], sort_keys=False),
                                    encoding="utf-8")
    with (out / "track.csv").open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["t", "x", "y", "depth", "state"])
        w.writerows([*v, s] for v, s in zip(zip(*trace["track"], strict=True),
                                            trace["states"], strict=True))
    with (out / "events.csv").open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["time", "source", "event", "target"])
        w.writerows(trace["events"])
    (out / "plans.json").write_text(json.dumps(trace["plans"]) + "\n", encoding="utf-8")


def write_tables(folder: str | Path, rows: list[dict[str, Any]] | None = None) -> list[Path]:
    """rows.parquet and rows.csv: every row, in campaign order, fixed columns first."""
    folder = Path(folder)
    rows = read_rows(folder) if rows is None else rows
    params = sorted({k for r in rows for k in r if k.startswith("p_")})
    cols = [*ROW_FIELDS, *params]
    table = {c: [r.get(c) for r in rows] for c in cols}
    out = []
    with (folder / "rows.csv").open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(cols)
        if rows:
            w.writerows(zip(*table.values(), strict=True))
    out.append(folder / "rows.csv")
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:  # the CSV is there; Parquet needs the campaign extra
        return out
    pq.write_table(pa.table({c: pa.array(v) for c, v in table.items()}),
                   folder / "rows.parquet")
    out.append(folder / "rows.parquet")
    return out


# --------------------------------------------------------------------------- progress
class Progress:
    """runs done, rate and ETA on one line (a terminal) or every 5 % (a log)."""

    def __init__(self, total: int, done: int, stream: TextIO | None) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.stream = stream
        self.t0 = time.perf_counter()
        self.tty = stream is not None and stream.isatty()
        self.last_pct = -1

    def update(self, row: Mapping[str, Any]) -> None:
        self.done += 1
        if self.stream is None:
            return
        elapsed = time.perf_counter() - self.t0
        rate = (self.done - self.start_done) / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        line = (f"{_bar(self.done, self.total)} runs, "
                f"{rate:.2f} runs/s, ETA {_clock(eta)} — {row['key']}: {row['outcome']}")
        pct = int(100 * self.done / self.total) if self.total else 100
        if self.tty:
            self.stream.write("\r\033[K" + line)
        elif pct // 5 != self.last_pct // 5 or self.done == self.total:
            self.stream.write(line + "\n")
        self.last_pct = pct
        self.stream.flush()

    def close(self) -> None:
        if self.tty and self.stream is not None:
            self.stream.write("\n")


def _clock(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    s = int(s)
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


# --------------------------------------------------------------------------- running
@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int | None) -> Iterator[Any]:
    """A client of ``scheduler``, or of a LocalCluster of single-threaded worker
    processes (one per core unless ``workers`` says)."""
    import logging

    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise UsageError("campaigns run on dask.distributed: pip install "
                         "'des-auv[campaign]' (make installs it)") from None

    if scheduler:
        try:
            wait = os.environ.get("DES_AUV_SCHEDULER_TIMEOUT", "10s")
            client = Client(scheduler, timeout=wait)  # type: ignore[no-untyped-call]
        except (OSError, TimeoutError) as exc:
            raise UsageError(f"--scheduler {scheduler}: cannot reach it ({exc})") from None
        try:
            yield client
        finally:
            client.close()  # type: ignore[no-untyped-call]
        return
    n = workers or os.cpu_count() or 1
    with warnings.catch_warnings():
        # the scheduler's HTTP server (metrics, health) binds :8787 even without a
        # dashboard, and says so when another cluster holds it; it then takes a free port
        warnings.filterwarnings("ignore", message=r"Port \d+ is already in use")
        # CRITICAL: at shutdown a worker may still send a heartbeat to the scheduler that
        # has just closed and log an ERROR with a traceback (seen on a loaded machine, in
        # the middle of docs/cli.md); a run's own failure is its error row, and a lost
        # worker is retried by the scheduler and counted — neither needs distributed's log
        cluster = LocalCluster(n_workers=n, threads_per_worker=1,  # type: ignore[no-untyped-call]
                               processes=True, dashboard_address=None,
                               silence_logs=logging.CRITICAL)
    with cluster, Client(cluster) as client:  # type: ignore[no-untyped-call]
        yield client


def run_campaign(campaign: Campaign, runs: int, folder: str | Path, *,
                 scheduler: str | None = None, workers: int | None = None,
                 resume: bool = False, progress: TextIO | None = sys.stderr,
                 on_row: Callable[[dict[str, Any]], None] | None = None,
                 backend: str = "python") -> list[dict[str, Any]]:
    """Run (or finish) the campaign's first ``runs`` scenes into ``folder``; returns
    every row, in campaign order."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    manifest = campaign.manifest(runs)
    mpath = folder / MANIFEST
    if resume:
        if not mpath.exists():
            raise UsageError(f"campaign resume {folder}: no {MANIFEST} there (not a "
                             "campaign folder)")
    else:
        if (folder / ROWS).exists() and read_rows(folder):
            raise UsageError(f"{folder} already holds a campaign: des-auv campaign resume "
                             f"{folder} finishes it; or choose another folder")
        mpath.write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
    jobs = [replace(j, backend=backend) for j in campaign.jobs(runs)]
    _repair(folder / ROWS)
    have = {r["key"] for r in read_rows(folder)}
    todo = [j for j in jobs if j.key not in have]
    bar = Progress(len(jobs), len(jobs) - len(todo), progress)
    if todo:
        with dask_client(scheduler, workers) as client, \
                (folder / ROWS).open("a", encoding="utf-8") as out:
            _drive(client, todo, folder, out, bar, have, on_row)
    bar.close()
    rows = read_rows(folder)
    write_tables(folder, rows)
    return rows


def _drive(client: Any, todo: list[Job], folder: Path, out: io.TextIOBase, bar: Progress,
           have: set[str], on_row: Callable[[dict[str, Any]], None] | None) -> None:
    import signal
    import threading

    from distributed import as_completed

    futures = client.map(run_job, todo, key=[f"run-{_token(j)}" for j in todo], pure=False)
    by_key = {f.key: j for f, j in zip(futures, todo, strict=True)}
    # Ctrl-C sets a flag the loop looks at between rows: a KeyboardInterrupt raised
    # inside Dask's own waiting can be swallowed there
    stop = threading.Event()
    old = None
    if threading.current_thread() is threading.main_thread():
        old = signal.signal(signal.SIGINT, lambda *_: stop.set())
    try:
        done = as_completed(futures)  # type: ignore[no-untyped-call]
        while not done.is_empty():  # type: ignore[no-untyped-call]
            if stop.is_set():
                raise KeyboardInterrupt
            batch = done.next_batch(block=False)  # type: ignore[no-untyped-call]
            if not batch:
                time.sleep(0.05)
                continue
            for fut in batch:
                _take(fut, by_key[fut.key], folder, out, bar, have, on_row)
                if stop.is_set():
                    raise KeyboardInterrupt
    finally:
        if old is not None:
            signal.signal(signal.SIGINT, old)


def _take(fut: Any, job: Job, folder: Path, out: io.TextIOBase, bar: Progress,
          have: set[str], on_row: Callable[[dict[str, Any]], None] | None) -> None:
    """One finished run: its row appended and flushed to disk, its trace written."""
    try:
        row = fut.result()
    except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker: the run's worker died
        row = {"key": job.key, "family": job.entry.name, "seed": job.seed,
               "index": job.index, "mode": job.mode, "order": job.order,
               "outcome": "error", "failure": "error",
               "error": f"{type(exc).__name__}: {exc}"[:500]}
    fut.release()
    if row["key"] in have:
        return
    trace = row.pop("_trace", None)
    if trace is not None:
        _write_trace(folder, row, trace)
    out.write(json.dumps(row) + "\n")
    out.flush()
    os.fsync(out.fileno())
    have.add(row["key"])
    bar.update(row)
    if on_row is not None:
        on_row(row)


def _token(job: Job) -> str:
    return hashlib.sha1(f"{job.key}/{time.time_ns()}".encode()).hexdigest()[:16]


def load_resume(folder: str | Path) -> tuple[Campaign, int]:
    """The campaign and its run count, as its folder's manifest keeps them."""
    mpath = Path(folder) / MANIFEST
    if not mpath.exists():
        raise UsageError(f"campaign resume {folder}: no {MANIFEST} there (not a campaign "
                         "folder)")
    try:
        m = json.loads(mpath.read_text(encoding="utf-8"))
        if m.get("format") != FORMAT:
            raise UsageError(f"{mpath}: campaign format {m.get('format')!r}, this des-auv "
                             f"reads {FORMAT}")
        return Campaign.from_manifest(m), int(m["runs"])
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise DesError(f"{mpath}: not a readable campaign manifest ({exc})") from None


def summary_counts(rows: Iterable[Mapping[str, Any]]) -> dict[str, dict[str, int]]:
    out: dict[str, dict[str, int]] = {}
    for r in rows:
        d = out.setdefault(r["mode"], {})
        d[r["outcome"]] = d.get(r["outcome"], 0) + 1
    return out

