"""Choosing the vehicle and sonar models — per scene, per run, per campaign — and the
closed loop on the 6-DOF REMUS 100 (sim/control/loop.py, sim/experiment/*)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from des_auv.cli import main
from des_auv.errors import SpecError, UsageError
from sim.experiment.campaign import load_campaign, time_score, with_settings
from sim.experiment.scenario import (
    find_scenario,
    load_scenario,
    parse_scenario,
    with_models,
)
from sim.experiment.suite import run_scene

SCENE = """\
name: short
bounds: [-100, 1200, -300, 300]
seabed: {flat: 250}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1000, y: 0, depth: 100}
duration: 120
"""


def test_a_scene_names_its_vehicle_and_sonar_models():
    sc = parse_scenario(SCENE + "vehicle: {model: remus6dof, safety_radius: 12}\n"
                        "sonar: {model: beam}\n")
    assert sc.vehicle == {"model": "remus6dof", "safety_radius": 12.0}
    assert sc.sonar == {"model": "beam"}
    for bad, culprit in (("vehicle: {model: tank}", "vehicle.model: unknown model 'tank'"),
                         ("sonar: {model: laser}", "sonar.model: unknown model 'laser'"),
                         ("sonar: {threshold_db: 5}", "sonar.threshold_db")):
        with pytest.raises(SpecError) as err:
            parse_scenario(SCENE + bad + "\n", "s.yaml")
        assert str(err.value).startswith("s.yaml:7:") and culprit in str(err.value)


def test_with_models_replaces_them_and_refuses_unknown_ones():
    sc = with_models(parse_scenario(SCENE), "remus6dof", "beam")
    assert sc.vehicle["model"] == "remus6dof" and sc.sonar["model"] == "beam"
    assert with_models(sc) == sc
    with pytest.raises(UsageError):
        with_models(sc, "tank")


def test_simulate_runs_on_the_model_the_command_line_chooses(tmp_path, capsys):
    f = tmp_path / "s.yaml"
    f.write_text(SCENE, encoding="utf-8")
    assert main(["simulate", str(f), "--vehicle-model", "remus6dof", "--sonar-model", "beam",
                 "--json", "-o", str(tmp_path / "out"), "--no-figures"]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["outcome"] == "time" and metrics["path_length"] > 200  # 120 s under way
    trace = json.loads((tmp_path / "out" / "trace.json").read_text(encoding="utf-8"))
    assert trace["meta"]["vehicle_model"] == "remus6dof"
    assert main(["simulate", str(f), "--vehicle-model", "tank"]) == 2
    assert "invalid choice: 'tank'" in capsys.readouterr().err


def test_a_campaign_sets_the_models_for_every_family(tmp_path):
    camp = load_campaign([str(Path("sim/families/standard_6dof.yaml"))])
    assert all(e.overrides["vehicle_model"] == "remus6dof" and
               e.overrides["sonar_model"] == "beam" for e in camp.entries)
    noisy = [e for e in camp.entries if e.name.endswith("_noisy")]
    assert noisy and all("vortex_circulation" in e.overrides for e in noisy)
    std = with_settings(load_campaign(["sim/families/standard.yaml"]),
                        {"vehicle_model": "remus6dof"})
    assert {e.overrides.get("vehicle_model") for e in std.entries} == {"remus6dof"}
    assert std.manifest(10)["entries"][0]["overrides"]["vehicle_model"] == "remus6dof"


def test_the_time_score_is_barn_s():
    row = {"reference_length": 1000.0, "outcome": "goal", "failure": "", "time": 1000.0}
    assert time_score(row, 2.0) == pytest.approx(0.5)  # OT 500 s, AT 1000 s
    assert time_score({**row, "time": 400.0}, 2.0) == 1.0  # never above 1
    assert time_score({**row, "time": 9000.0}, 2.0) == pytest.approx(1 / 8)  # clipped
    assert time_score({**row, "failure": "clearance"}, 2.0) == 0.0
    assert time_score({**row, "reference_length": None}, 2.0) is None


def test_on_the_6dof_model_m_reaches_the_goal_and_g_alone_still_livelocks():
    """The paper's claims on the 6-DOF REMUS with beam sonars: Gc under M escapes the
    semi-closed area; G alone repeats Σ12 Σ24 Σ41 in the U-trap (the scenes'
    expectations, unchanged)."""
    for name, supervised in (("paper_semi_closed", True), ("u_trap", False)):
        res = run_scene(name, supervised, vehicle_model="remus6dof", sonar_model="beam")
        assert res.met, (name, res.missed)
    sc = load_scenario(find_scenario("u_trap"))
    assert sc.expect["unsupervised"]["repeats"]["pattern"] == ["s12", "s24", "s41"]


def test_the_command_line_s_model_names_are_the_modules():
    """sim.cli keeps its own copies (it imports nothing heavy to build its parser)."""
    from sim import cli
    from sim.control.loop import VEHICLE_MODELS
    from sim.experiment.scenario import SONAR_MODELS

    assert cli.VEHICLE_MODELS == VEHICLE_MODELS and cli.SONAR_MODELS == SONAR_MODELS
