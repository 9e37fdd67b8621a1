"""tools/library.py — the one tool that writes scene files — run as its docstring says,
on a copy of the library: it reproduces the generated scenes byte for byte (their
known_failure marks kept), and `mark` writes a mark with the failure it saw and removes a
stale one without touching an expectation; and a marked run that does worse than its
mark fails the suite."""

from __future__ import annotations

import importlib.util
import re
import shutil
from pathlib import Path
from types import ModuleType

import pytest

from sim.experiment.scenario import SCENARIO_DIR, load_scenario
from sim.experiment.suite import run_scene
from tests.conftest import ROOT


def _tool(scenes: Path) -> ModuleType:
    spec = importlib.util.spec_from_file_location("library_tool", ROOT / "tools" / "library.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.SCENES = scenes  # type: ignore[attr-defined]
    return mod


def test_families_rewrites_the_generated_scenes_as_they_are(tmp_path: Path):
    copy = tmp_path / "scenarios"
    shutil.copytree(SCENARIO_DIR, copy)
    tool = _tool(copy)
    assert tool.main_args(["families"]) == 0
    for p in sorted(SCENARIO_DIR.glob("*.yaml")):
        assert (copy / p.name).read_bytes() == p.read_bytes(), p.name
    assert sorted(q.name for q in copy.iterdir()) == sorted(
        q.name for q in SCENARIO_DIR.iterdir())


def test_a_settings_regression_keeps_the_command_lines_models(tmp_path: Path):
    """A scene a campaign failed when run with --vehicle-model/--sonar-model is written
    with those models, so it replays the failing run (the stretched campaign on the
    6-DOF vehicle: its family file names no model)."""
    tool = _tool(tmp_path)
    for settings, camp, entry, i, why in tool.SETTINGS_REGRESSIONS:
        name = tool._campaign_scene(camp, entry, i, why, settings)
        sc = load_scenario(tmp_path / f"{name}.yaml")
        assert sc.vehicle.get("model") == settings["vehicle_model"]
        assert sc.sonar.get("model") == settings["sonar_model"]
        assert f"--vehicle-model {settings['vehicle_model']}" in (
            tmp_path / f"{name}.yaml").read_text(encoding="utf-8").split("\n")[0]


def test_set_known_changes_one_mark_and_nothing_else(tmp_path: Path):
    tool = _tool(tmp_path)
    marked = next(p for p in sorted(SCENARIO_DIR.glob("*.yaml"))
                  if len(load_scenario(p).known_failure) == 2)
    path = tmp_path / marked.name
    shutil.copy(marked, path)
    before = path.read_text(encoding="utf-8")
    tool._set_known(path, "supervised", None)
    after = path.read_text(encoding="utf-8")
    assert "\n  supervised:" not in after.split("known_failure:")[1]
    assert after.split("known_failure:")[0] == before.split("known_failure:")[0]
    sc = load_scenario(path)
    assert list(sc.known_failure) == ["unsupervised"]
    tool._set_known(path, "unsupervised", None)
    assert "known_failure" not in path.read_text(encoding="utf-8")
    assert load_scenario(path).expect == load_scenario(marked).expect


def test_a_mark_keeps_the_measured_bound_below_what_was_measured():
    tool = _tool(SCENARIO_DIR)
    m = {"outcome": "goal", "min_clearance": 5.7, "min_altitude": 30.0}
    mark = tool.known_mark(True, ["min clearance 5.7 m < the safety radius 10 m"], m)
    assert mark == {"reason": "Gc under M: min clearance 5.7 m < the safety radius 10 m",
                    "outcome": "goal", "min_clearance": 5.6}
    alt = tool.known_mark(False, ["min altitude 8.04 m < 10 m"],
                          {"outcome": "time", "min_clearance": 40.0, "min_altitude": 8.04})
    assert alt["min_altitude"] == 7.9 and alt["min_clearance"] == 39.9


def _scene(tmp_path: Path, name: str, expect: str, mark: str = "") -> Path:
    """cube_ahead with another expectation for Gc under M (and a mark)."""
    doc = (SCENARIO_DIR / "cube_ahead.yaml").read_text(encoding="utf-8")
    lines = [ln for ln in doc.splitlines() if not ln.startswith("  supervised:")
             and not ln.startswith("name:")]
    body = "\n".join(lines).replace("expect:", f"expect:\n  supervised: {expect}")
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\n{body}\n" + (f"known_failure:\n  supervised: {mark}\n"
                                                 if mark else ""), encoding="utf-8")
    load_scenario(path)  # a valid scene
    return path


def test_mark_writes_the_failure_it_saw_and_removes_a_stale_mark(tmp_path: Path):
    missing = _scene(tmp_path, "asks_too_much", "{outcome: goal, min_clearance: 500}")
    stale = _scene(tmp_path, "stale_mark", "{outcome: goal}",
                   "{reason: 'once failed', outcome: time}")
    expects = {p.name: load_scenario(p).expect for p in (missing, stale)}
    tool = _tool(tmp_path)
    assert tool.main_args(["mark", "-j", "1"]) == 0
    got = load_scenario(missing).known_failure["supervised"]
    assert got.reason.startswith("Gc under M: min clearance") and "500" in got.reason
    assert got.outcome == "goal" and got.min_clearance is not None
    assert not load_scenario(stale).known_failure.get("supervised")
    assert {p.name: load_scenario(p).expect for p in (missing, stale)} == expects
    # the mark it wrote holds: the run is a known failure, not a regression
    r = run_scene(missing, True)
    assert r.ok and r.status == "known failure"


def test_a_marked_run_that_does_worse_fails(tmp_path: Path):
    worse = _scene(tmp_path, "worse", "{outcome: goal, min_clearance: 500}",
                   "{reason: 'too close', outcome: goal, min_clearance: 400}")
    r = run_scene(worse, True)
    assert not r.met and not r.ok and r.status == "WORSE than its known failure"
    assert r.worse and "the known failure's 400 m" in r.worse[0]
    other = _scene(tmp_path, "other_outcome", "{outcome: goal, min_clearance: 500}",
                   "{reason: 'never arrives', outcome: time}")
    r = run_scene(other, True)
    assert not r.ok and r.worse == ["outcome goal, the known failure ends in time"]


@pytest.mark.parametrize(("mark", "words"), [
    ('"G alone collides"', "say the failure the mark expects"),
    ("{reason: x}", "say the failure the mark expects (outcome, min_clearance"),
    ("{reason: x, outcome: crash}", "must be goal, time, surfaced or collision"),
    ("{reason: x, min_clearance: -1}", "min_clearance"),
    ("{outcome: time}", "reason"),
])
def test_a_mark_without_the_failure_it_expects_is_refused(tmp_path: Path, mark, words):
    from des_auv.errors import SpecError

    with pytest.raises(SpecError, match=re.escape(words)) as err:
        _scene(tmp_path, "bad_mark", "{outcome: goal}", mark)
    assert err.value.line > 0
