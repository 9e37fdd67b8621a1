"""The scenario library as a test suite: run every scene twice — Gc under M and G
alone — in parallel worker processes, compute each run's metrics and check them against
the scene's expected outcome for that run.

A run a scene marks ``known_failure: {run: {reason, outcome, min_clearance, …}}`` is
still run and checked: it is *known* while it misses its expectation the way its mark
says (reported, with the reason, not hidden); *worse* when it does worse than the mark
states (another outcome, less clearance) — a regression, and the suite fails; and
*fixed* once it meets its expectation — which the suite reports too, so a stale mark is
removed rather than left to hide the next regression."""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

from .scenario import find_scenario, load_scenario, with_models

__all__ = ["RunResult", "run_scene", "run_suite", "results_table"]


@dataclass
class RunResult:
    scenario: str
    supervised: bool
    metrics: dict[str, Any]
    missed: list[str] = field(default_factory=list)
    expected: dict[str, Any] = field(default_factory=dict)
    wall_time: float = 0.0
    error: str = ""
    known_failure: str = ""  # the scene's reason, when it marks this run as failing
    worse: list[str] = field(default_factory=list)  # how it does worse than its mark

    @property
    def met(self) -> bool:
        """The run met its expectation."""
        return not self.missed and not self.error

    @property
    def ok(self) -> bool:
        """As the library says: met, or a known failure that fails as its mark states
        (an error is never ok)."""
        if self.error:
            return False
        if self.known_failure:
            return not self.met and not self.worse
        return self.met

    @property
    def status(self) -> str:
        if self.known_failure:
            if self.met:
                return "FIXED (remove known_failure)"
            return "WORSE than its known failure" if self.worse else "known failure"
        return "met" if self.met else "MISSED"

    def as_dict(self) -> dict[str, Any]:
        return {"scenario": self.scenario, "supervised": self.supervised, "ok": self.ok,
                "missed": self.missed, "expected": self.expected, "error": self.error,
                "status": self.status, "known_failure": self.known_failure,
                "worse": self.worse,
                "wall_time": round(self.wall_time, 3), **{
                    k: v for k, v in self.metrics.items() if k not in ("scenario",
                                                                      "supervised")}}


def run_scene(name_or_path: str | Path, supervised: bool, seed: int = 0,
              out_dir: str | Path | None = None, vehicle_model: str | None = None,
              sonar_model: str | None = None) -> RunResult:
    """One run of one scene, checked against its expectation for that run (on the
    vehicle and sonar models given, else the scene's)."""
    from ..supervision.closed_loop import run_closed_loop
    from .metrics import check_expectation, run_metrics, worse_than_known

    sc = with_models(load_scenario(find_scenario(name_or_path)), vehicle_model, sonar_model)
    kind = "supervised" if supervised else "unsupervised"
    mark = sc.known_failure.get(kind)
    known = mark.reason if mark else ""
    t0 = time.perf_counter()
    try:
        run = run_closed_loop(sc, sc.duration, supervised=supervised, seed=seed + sc.seed)
    except Exception as exc:  # noqa: BLE001 - reported per scene, the suite goes on
        return RunResult(sc.name, supervised, {}, [], sc.expect.get(kind, {}),
                         time.perf_counter() - t0, f"{type(exc).__name__}: {exc}", known)
    wall = time.perf_counter() - t0
    m = run_metrics(run, sc)
    exp = sc.expect.get(kind, {})
    missed = check_expectation(m, exp, run.trace.state, run.event_string())
    if out_dir is not None:
        from ..output.files import write_run

        write_run(run, sc, m, Path(out_dir))
    worse = worse_than_known(m, mark) if mark and missed else []
    return RunResult(sc.name, supervised, m, missed, exp, wall, known_failure=known,
                     worse=worse)


def _jobs_of(names: Iterable[str]) -> list[tuple[str, bool]]:
    return [(n, sup) for n in names for sup in (True, False)]


def _bar(done: int, total: int, width: int = 30) -> str:
    k = int(width * done / total) if total else width
    return f"[{'#' * k}{'.' * (width - k)}] {done}/{total}"


def run_suite(names: Iterable[str], jobs: int = 2, seed: int = 0,
              progress: TextIO | None = sys.stderr,
              on_result: Callable[[RunResult], None] | None = None,
              vehicle_model: str | None = None, sonar_model: str | None = None
              ) -> list[RunResult]:
    """Run every scene (and G alone where expected) in ``jobs`` worker processes."""
    work = _jobs_of(names)
    results: list[RunResult] = []
    tty = progress is not None and progress.isatty()

    def report(r: RunResult) -> None:
        results.append(r)
        if on_result:
            on_result(r)
        if progress is not None:
            mark = r.status if r.ok or r.known_failure else "MISSED"
            line = f"{_bar(len(results), len(work))} {r.scenario}" \
                   f"{'' if r.supervised else ' (G alone)'}: {mark}"
            progress.write(("\r\033[K" + line) if tty else line + "\n")
            progress.flush()

    if jobs <= 1 or len(work) <= 1:
        for n, sup in work:
            report(run_scene(n, sup, seed, None, vehicle_model, sonar_model))
    else:
        with ProcessPoolExecutor(max_workers=min(jobs, os.cpu_count() or jobs)) as pool:
            futs = [pool.submit(run_scene, n, sup, seed, None, vehicle_model, sonar_model)
                    for n, sup in work]
            for f in as_completed(futs):
                report(f.result())
    if tty and progress is not None:
        progress.write("\n")
    order = {(n, s): i for i, (n, s) in enumerate(work)}
    results.sort(key=lambda r: order.get((r.scenario, r.supervised), 0))
    return results


def _fmt(v: Any, spec: str = ".0f") -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return format(v, spec)
    return str(v)


def _verdict(r: RunResult) -> str:
    why = "; ".join(r.missed or ([r.error] if r.error else []))
    if r.known_failure and r.worse:
        return f"WORSE than its known failure ({r.known_failure}): {'; '.join(r.worse)}"
    if r.known_failure and not r.met:
        return f"known failure: {r.known_failure}"
    if r.known_failure:
        return "FIXED (remove known_failure)"
    return "met" if r.met else f"MISSED: {why}"


def results_table(results: list[RunResult]) -> str:
    """A plain-text table (also valid Markdown) of the runs and their metrics."""
    head = ["scenario", "run", "outcome", "time s", "path ratio", "min clear m",
            "min alt m", "changes", "interv.", "trapped s", "expected"]
    rows = []
    for r in results:
        m = r.metrics
        rows.append([r.scenario, "Gc+M" if r.supervised else "G",
                     m.get("outcome", "error"), _fmt(m.get("time")),
                     _fmt(m.get("path_ratio"), ".2f"), _fmt(m.get("min_clearance"), ".1f"),
                     _fmt(m.get("min_altitude"), ".1f"), _fmt(m.get("state_changes")),
                     _fmt(m.get("interventions")), _fmt(m.get("time_trapped")),
                     _verdict(r)])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *rows, strict=True)]
    line = "| " + " | ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)) + " |"
    sep = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    body = ["| " + " | ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=True))
            + " |" for row in rows]
    return "\n".join([line, sep, *body])
