"""The scenario library and the simulator's commands (``des-auv simulate``,
``des-auv scenarios``)."""

from __future__ import annotations

import json

import pytest

from des_auv.cli import main
from sim.experiment.scenario import SCENARIO_DIR, load_scenario, scenario_names
from sim.experiment.suite import results_table, run_suite

# The types of scene issue 6 asks for, each by the name it has in the library.
TYPES = [
    "open_water", "cube_ahead", "cube_offset_left", "cube_offset_right", "two_cubes_wide_gap",
    "two_cubes_narrow_gap", "staggered_cubes", "wall_across_0", "wall_across_30",
    "wall_across_60", "wall_alongside", "corridor", "gap_in_wall", "convex_corner",
    "concave_corner", "u_trap", "deep_u_goal_behind", "box_canyon", "double_u",
    "simple_maze", "cluttered_field", "goal_in_enclosure", "goal_behind_obstacle",
    "start_facing_away", "thin_pillar", "flat_seabed", "seabed_step", "slope_15",
    "seamount", "trench", "overhang", "cube_on_seabed", "tall_wall_beyond_envelope",
    "cross_current", "sonar_noise_dropouts", "reduced_sonar_range",
]


def test_the_library_has_every_type_and_each_declares_its_outcome():
    names = scenario_names()
    assert len(names) >= 30
    assert set(TYPES) <= set(names)
    for n in names:
        sc = load_scenario(SCENARIO_DIR / f"{n}.yaml")
        # every scene runs G alone and Gc under M, each with its own expected outcome
        assert sc.expect.get("supervised", {}).get("outcome"), n
        assert sc.expect.get("unsupervised", {}).get("outcome"), n
        assert sc.description, n
        # the clearance expectation is the vehicle's declared safety radius, ≥ 10 m
        assert sc.vehicle.get("safety_radius", 0) >= 10, n
        for run, mark in sc.known_failure.items():
            # a mark states the failure it expects, so that a run doing worse fails
            assert run in sc.expect and mark.reason.strip() and mark.bounds(), n


FAMILIES_IN_LIBRARY = ("u_trap", "cubes", "wall", "gap", "corridor", "clutter", "maze")


def test_each_family_is_in_the_library_with_a_noise_variant():
    names = set(scenario_names())
    for fam in FAMILIES_IN_LIBRARY:
        clean = [n for n in names if n.startswith(f"fam_{fam}_") and
                 not n.endswith("_noisy")]
        assert clean, fam
        for n in clean:
            assert f"{n}_noisy" in names, n
            sc = load_scenario(SCENARIO_DIR / f"{n}_noisy.yaml")
            assert sc.sonar.get("noise", 0) >= 5 and sc.sonar.get("dropout", 0) >= 0.1
            assert sc.sonar.get("beam_width", 0) >= 6


def test_the_whole_library_meets_its_expected_outcomes():
    """Every scene, G alone and Gc under M, in two worker processes (the suite's own
    figure is in docs/performance.md).  A run marked known_failure must still fail —
    once it meets its expectation the mark is stale and this test says so."""
    res = run_suite(scenario_names(), jobs=2, progress=None)
    wrong = {f"{r.scenario} ({'Gc+M' if r.supervised else 'G'})":
             r.error or (r.worse if r.known_failure and not r.met else
                         "FIXED: remove known_failure" if r.known_failure else r.missed)
             for r in res if not r.ok}
    assert wrong == {}
    assert len(res) == 2 * len(scenario_names())
    table = results_table(res)
    assert table.count("| met") + table.count("| known failure") == len(res)
    # the known failures are the exception, not the rule
    known = [r for r in res if r.known_failure]
    assert len(known) <= len(res) // 5


def test_simulate_writes_trace_events_metrics_and_figures(tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(["simulate", "cube_ahead", "--seed", "1", "-o", str(out)])
    said = capsys.readouterr().out
    assert rc == 0 and said.startswith("cube_ahead (Gc under M): reached the goal after")
    assert "expected outcome: met" in said
    for f in ("trace.csv", "trace.json", "events.csv", "events_closed_loop.csv", "plans.json",
              "metrics.json", "track.png", "states.png", "motion.png", "grid.png",
              "view3d.png"):
        assert (out / f).stat().st_size > 0, f
    m = json.loads((out / "metrics.json").read_text())
    assert m["outcome"] == "goal" and m["missed"] == [] and m["speed_up"] > 0
    head = (out / "events.csv").read_text().splitlines()
    switches = [ln for ln in head[1:] if ",sg," not in ln]  # Σg: progress self-loops
    assert head[0] == "time,source,event,target" and ",S1,s12,S2" in switches[0]


def test_simulate_without_the_supervisor_runs_G_alone(capsys):
    # G alone in the semi-closed area: the scene expects it to circle (its G expectation)
    rc = main(["simulate", "paper_semi_closed", "--no-supervisor", "--json"])
    m = json.loads(capsys.readouterr().out)
    assert rc == 0 and m["outcome"] == "time" and m["livelock_repeats"] >= 3


def test_a_missed_expectation_exits_1(tmp_path, capsys):
    text = (SCENARIO_DIR / "cube_ahead.yaml").read_text().replace(
        "supervised: {outcome: goal}",
        "supervised: {outcome: goal, max_time: 100}")
    p = tmp_path / "hurry.yaml"
    p.write_text(text)
    assert main(["simulate", str(p)]) == 1
    assert "MISSED — goal not reached within 100 s" in capsys.readouterr().out
    assert main(["scenarios", "run", str(p), "-j", "1"]) == 1
    out = capsys.readouterr().out
    # both runs were given the hurry (the text replaced is in both expectations)
    assert "MISSED: goal not reached within 100 s" in out and "0/2 runs met" in out


def test_scenarios_run_in_parallel_prints_a_table_and_json(tmp_path, capsys):
    rc = main(["scenarios", "run", "open_water", "cube_ahead", "-j", "2", "-o",
               str(tmp_path)])
    cap = capsys.readouterr()
    assert rc == 0 and "4/4 runs met their expected outcome" in cap.out
    assert "| open_water" in cap.out and "4/4" in cap.err  # the progress bar
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["runs"] == 4 and data["missed"] == 0
    assert main(["scenarios", "run", "open_water", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["results"][0]["outcome"] == "goal"


@pytest.mark.parametrize(("argv", "message"), [
    (["scenarios", "run"], "error: scenarios run: name the scenes to run, or --all"),
    (["scenarios", "run", "--all", "u_trap"], "error: scenarios run: give --all or names, "
                                              "not both"),
    (["scenarios", "run", "no_such_scene"], "error: no scenario 'no_such_scene'"),
    (["simulate", "no_such_scene"], "error: no scenario 'no_such_scene'"),
    (["scenarios", "run", "u_trap", "-j", "0"],
     "error: des-auv scenarios run: argument -j/--jobs: 0 is out of range: 1 to 256"),
])
def test_bad_usage_exits_2(argv, message, capsys):
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith(message)


def test_scenarios_list(capsys):
    assert main(["scenarios", "list"]) == 0
    out = capsys.readouterr().out
    assert "paper_semi_closed" in out and "Gc+M + G alone" in out
    assert f"{len(scenario_names())} scenarios in " in out.splitlines()[-1]
    assert out.rstrip().endswith("sim/scenarios/")
