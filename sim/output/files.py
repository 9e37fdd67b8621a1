"""What a closed-loop run leaves in its output folder: the trace (CSV and JSON), the
event log (CSV; the closed loop's and the plant's), the planned paths, the metrics
(JSON) and the figures (:mod:`sim.figures`)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

from ..physics.scene import Scenario
from ..supervision.closed_loop import AutomatonRun
from ..supervision.runtime import LogEntry

__all__ = ["write_run", "json_safe"]


def json_safe(v: Any) -> Any:
    """Infinity (no obstacle ever in sight) as null, so the JSON stays standard."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    return v


def _log_csv(path: Path, log: list[LogEntry]) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["time", "source", "event", "target"])
        w.writerows([f"{e.time:.1f}", e.source, e.event, e.target] for e in log)


def write_run(run: AutomatonRun, sc: Scenario, metrics: dict[str, Any], out: Path,
              figures: bool = True) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    run.trace.to_csv(out / "trace.csv")
    run.trace.to_json(out / "trace.json")
    _log_csv(out / "events.csv", run.plant_log)
    if run.supervised:
        _log_csv(out / "events_closed_loop.csv", run.log)
    plans = [{"time": p["time"], "start": p["start"], "path": p["path"],
              "occupied_cells": p["occupied"]} for p in run.plans]
    (out / "plans.json").write_text(json.dumps(plans, indent=1) + "\n", encoding="utf-8")
    (out / "metrics.json").write_text(json.dumps(json_safe(metrics), indent=2) + "\n",
                                      encoding="utf-8")
    written = [out / n for n in ("trace.csv", "trace.json", "events.csv", "plans.json",
                                 "metrics.json")]
    if figures:
        from .figures import write_figures

        written += write_figures(run, sc, out)
    return written
