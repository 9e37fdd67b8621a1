"""Scenes as data: the paper's two scenes load; bad scenes are refused with FILE:LINE."""

from __future__ import annotations

import math

import pytest

from des_auv import SpecError
from sim.experiment.scenario import SCENARIO_DIR, load_scenario, parse_scenario

GOOD = """\
name: s
bounds: [0, 1000, -100, 100]
seabed: {flat: 200}
obstacles:
  - {box: [400, 500, -50, 50], top: 20}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 900, y: 0, depth: 100}
"""


def test_paper_scenes_load():
    two = load_scenario(SCENARIO_DIR / "paper_two_cubes.yaml")
    assert len(two.world.obstacles) == 2 and two.start[3] == pytest.approx(math.pi / 2)
    semi = load_scenario(SCENARIO_DIR / "paper_semi_closed.yaml")
    assert semi.expect["supervised"]["outcome"] == "goal"
    assert semi.expect["unsupervised"]["repeats"] == {"pattern": ["s12", "s24", "s41"],
                                                      "at_least": 3}
    assert semi.duration == 3000
    assert not semi.world.collides(*semi.start[:3])


def test_a_livelock_expectation_may_read_through_hand_overs():
    sc = parse_scenario(GOOD + "expect:\n  unsupervised:\n    repeats: {pattern: [s12, s24, "
                        "s41], at_least: 3, interleaved: [s24, s42]}\n", "s.yaml")
    assert sc.expect["unsupervised"]["repeats"]["interleaved"] == ["s24", "s42"]


def test_good_scene():
    sc = parse_scenario(GOOD, "s.yaml")
    assert sc.path == ((0.0, 0.0), (900.0, 0.0)) and sc.world.seabed_depth(5, 5) == 200.0


@pytest.mark.parametrize(("text", "message"), [
    (GOOD.replace("name: s", "name: s\ncolour: red"), "s.yaml:2: unknown key 'colour' in the "
     "scenario"),
    (GOOD.replace("[400, 500, -50, 50]", "[500, 400, -50, 50]"), "s.yaml:5: obstacle 1: box "
     "[x0, x1, y0, y1] needs x0 < x1 and y0 < y1 (a negative or zero size)"),
    (GOOD.replace("{x: 0, y: 0, depth: 100", "{x: 450, y: 0, depth: 100"), "s.yaml:6: the "
     "start is inside an obstacle or below the seabed"),
    (GOOD.replace("{x: 900, y: 0", "{x: 1900, y: 0"), "s.yaml:7: the goal is outside the "
     "world's bounds"),
    (GOOD.replace("{flat: 200}", "{flat: -5}"), "s.yaml:3: a flat seabed's depth must be > 0, "
     "not -5"),
    (GOOD.replace("top: 20}", "top: 20, colour: red}"), "s.yaml:5: unknown key 'colour' in "
     "obstacle 1"),
    (GOOD.replace("{box: [400, 500, -50, 50], top: 20}", "{cylinder: [400, 0, -3]}"),
     "s.yaml:5: obstacle 1: cylinder radius must be positive"),
    (GOOD.replace("seabed: {flat: 200}\n", ""), "s.yaml:1: missing required key 'seabed'"),
    (GOOD + "expect: {superviser: {outcome: goal}}\n", "s.yaml:8: expect: unknown run "
     "'superviser' (supervised or unsupervised)"),
    (GOOD + "expect:\n  supervised: {outcome: arrive}\n", "s.yaml:9: expect.supervised."
     "outcome must be goal, time, surfaced or safe, not 'arrive'"),
    (GOOD + "expect:\n  supervised:\n    visit: [S2]\n", "s.yaml:10: expect.supervised: "
     "unknown key 'visit'"),
    (GOOD + "expect:\n  unsupervised: {min_clearance: -1}\n", "s.yaml:9: expect."
     "unsupervised.min_clearance must be a non-negative number"),
    (GOOD + "expect:\n  unsupervised:\n    repeats: {pattern: [s12], at_least: 2, "
     "interleaved: s24}\n", "s.yaml:10: expect.unsupervised.repeats.interleaved must be a "
     "list"),
    (GOOD + "sonar: {range: 0}\n", "s.yaml:8: sonar.range must be a non-negative number"),
    (GOOD + "sonar: {dropout: 2}\n", "s.yaml:8: sonar.dropout must be a non-negative number "
     "at most 1"),
    (GOOD + "sonar: {gain: 2}\n", "s.yaml:8: sonar: unknown key 'gain'"),
    (GOOD + "sonar:\n  beam_width: {F: 6, B: 3}\n", "s.yaml:9: sonar.beam_width: unknown "
     "sonar 'B' (known: FL, F, FR, FD, D)"),
    (GOOD + "sonar:\n  beam_width: {F: -6}\n", "s.yaml:9: sonar.beam_width.F must be a "
     "non-negative number up to 90"),
    (GOOD + "duration: -5\n", "s.yaml:8: duration must be > 0, not -5"),
    (GOOD + "duration: 1.0e+12\n", "s.yaml:8: duration must be at most 200000, not "
     "1000000000000.0"),
    (GOOD.replace("{flat: 200}", "{flat: .nan}"), "s.yaml:3: a flat seabed's depth must be "
     "finite, not nan"),
    (GOOD.replace("top: 20}", "top: [20]}"), "s.yaml:5: obstacle 1: top must be a number, not "
     "a list"),
    (GOOD.replace("[400, 500, -50, 50]", "[400, 500, -50]"), "s.yaml:5: box must be a list of "
     "4 numbers"),
    (GOOD.replace("{box: [400, 500, -50, 50], top: 20}", "{polygon: [[0, 0], [1, 1]]}"),
     "s.yaml:5: obstacle 1: a polygon needs at least 3 vertices"),
    (GOOD.replace("heading: 90", "heading: east"), "s.yaml:6: start heading must be a number, "
     "not a string 'east'"),
])
def test_bad_scenes(text, message):
    with pytest.raises(SpecError) as ei:
        parse_scenario(text, "s.yaml")
    assert str(ei.value).startswith(message)


def test_sonar_beams_one_for_all_or_per_sonar():
    """Absent: So2 a 6° cone, the others rays; a number: every sonar; a mapping: the
    named sonars only."""
    from sim.control.loop import sonar_suite
    from sim.physics.sonar import FORWARD_BEAM

    def beams(extra: str) -> tuple[float, ...]:
        return sonar_suite(parse_scenario(GOOD + extra, "s.yaml"), 0).beams_deg

    assert beams("") == (0.0, FORWARD_BEAM, 0.0, 0.0, 0.0)
    assert beams("sonar: {beam_width: 4}\n") == (4.0,) * 5
    assert beams("sonar: {beam_width: 0}\n") == (0.0,) * 5
    assert beams("sonar: {beam_width: {F: 0, FD: 3}}\n") == (0.0, 0.0, 0.0, 3.0, 0.0)
    sc = parse_scenario(GOOD + "sonar: {beam_width: {F: 0}}\n", "s.yaml")
    assert sc.sonar == {"beam_width.F": 0.0}


def test_simulate_command(tmp_path, capsys):
    from des_auv.cli import main

    rc = main(["simulate", "paper_two_cubes", "--behaviour",
               "holding-distance + holding-altitude", "--duration", "60", "-o", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0 and out.startswith("paper_two_cubes (holding-distance + holding-altitude): "
                                      "time limit reached after 60.0 s")
    for f in ("trace.csv", "trace.json", "metrics.json", "trace.png"):
        assert (tmp_path / f).exists()
    from tests.conftest import DATA

    bad = str(DATA / "bad_scene.yaml")
    rc = main(["simulate", bad])
    err = capsys.readouterr().err
    assert rc == 2 and err == (f"error: {bad}:6: the start is inside an obstacle or below "
                               "the seabed\n")
    rc = main(["simulate", "paper_two_cubes", "--behaviour", "0:go-to-destination,x:y"])
    assert rc == 2 and "is not 'seconds:behaviour'" in capsys.readouterr().err
    rc = main(["simulate", "paper_two_cubes", "--behaviour", "go-to-destination",
               "--duration", "700"])
    assert rc == 1 and "COLLIDED" in capsys.readouterr().out  # no avoidance: hits the cube
