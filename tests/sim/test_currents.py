"""Currents that vary in space and time (sim/physics/currents.py), as scenes and families
declare them (sim/experiment/scenario.py, sim/experiment/families.py)."""

from __future__ import annotations

import math

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from des_auv.errors import SpecError
from sim.control.loop import simulate
from sim.experiment.families import parse_family, sample_scene
from sim.experiment.scenario import parse_scenario
from sim.physics.currents import STILL, CurrentField, Vortex

SCENE = """\
name: water
bounds: [-100, 3000, -500, 500]
seabed: {flat: 250}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 2500, y: 0, depth: 100}
"""


def test_a_list_is_a_uniform_stream_and_nothing_is_still_water():
    assert parse_scenario(SCENE + "current: [0.2, 0, 0]\n").current == \
        CurrentField(uniform=(0.2, 0.0, 0.0))
    assert parse_scenario(SCENE).current == STILL
    assert STILL.at(10, 20, 30, 40) == (0.0, 0.0, 0.0)


def test_a_field_of_four_parts_is_read():
    sc = parse_scenario(SCENE + """\
current:
  uniform: [0.1, 0.0, 0.0]
  shear: {surface: [0.3, 0.0], bottom: [0.0, 0.0], depth: 200}
  vortex: [{center: [800, 100], circulation: 300, core: 60},
           {center: [1500, -50], circulation: -100, core: 40, drift: [0.1, 0]}]
  tidal: {amplitude: [0.0, 0.2], period: 3000, phase: 90}
""")
    c = sc.current
    assert c.shear_depth == 200 and len(c.vortices) == 2
    assert c.vortices[1].drift == (0.1, 0.0)
    assert c.tidal_phase == pytest.approx(math.pi / 2)
    assert not c.steady_uniform


def test_shear_falls_linearly_with_depth():
    c = CurrentField(shear_surface=(0.4, 0.0), shear_bottom=(0.0, 0.2), shear_depth=200)
    assert c.at(0, 0, 0, 0)[:2] == pytest.approx((0.4, 0.0))
    assert c.at(0, 0, 100, 0)[:2] == pytest.approx((0.2, 0.1))
    assert c.at(0, 0, 500, 0)[:2] == pytest.approx((0.0, 0.2))


def test_a_lamb_oseen_vortex_turns_counter_clockwise_and_peaks_at_its_core():
    v = Vortex((0.0, 0.0), 200.0, 50.0)
    c = CurrentField(vortices=(v,))
    east, north, _ = c.at(100.0, 0.0, 0, 0)  # east of the centre: flows north
    assert north > 0 and abs(east) < 1e-12
    speeds = [math.hypot(*c.at(r, 0.0, 0, 0)[:2]) for r in range(1, 300)]
    r_peak = 1 + speeds.index(max(speeds))
    assert r_peak == pytest.approx(1.121 * 50, abs=1.0)
    assert max(speeds) == pytest.approx(v.peak(), rel=1e-3)
    # far away: the potential vortex Γ / (2π r)
    assert math.hypot(*c.at(1000.0, 0, 0, 0)[:2]) == pytest.approx(200 / (2 * math.pi * 1000))


def test_a_drifting_vortex_moves_and_a_tide_reverses():
    c = CurrentField(vortices=(Vortex((0.0, 0.0), 200.0, 50.0, (1.0, 0.0)),))
    assert c.at(100.0, 0, 0, 100.0)[:2] == pytest.approx((0.0, 0.0), abs=1e-12)  # on it
    t = CurrentField(tidal_amplitude=(0.0, 0.3), tidal_period=1000.0)
    assert t.at(0, 0, 0, 250.0)[1] == pytest.approx(0.3)
    assert t.at(0, 0, 0, 750.0)[1] == pytest.approx(-0.3)


@settings(max_examples=60, deadline=None)
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(0, 0.4), st.floats(-500, 500),
       st.floats(5, 200), st.floats(0, 0.3), st.floats(-2000, 2000), st.floats(-2000, 2000),
       st.floats(0, 400), st.floats(0, 1e5))
def test_the_bound_bounds_the_field_everywhere(ue, un, sh, gamma, core, tide, x, y, z, t):
    c = CurrentField(uniform=(ue, un, 0.0), shear_surface=(sh, 0.0), shear_depth=150.0,
                     vortices=(Vortex((100.0, 50.0), gamma, core),),
                     tidal_amplitude=(0.0, tide), tidal_period=900.0)
    e, n, d = c.at(x, y, z, t)
    assert math.hypot(e, n, d) <= c.bound() + 1e-9


@pytest.mark.parametrize(("text", "culprit"), [
    ("current: {uniform: [11, 0, 0]}", "more than 10 m/s"),
    ("current: {vortex: {center: [0, 0], circulation: 100000, core: 1}}", "peak speed"),
    ("current: {vortex: {center: [0, 0], circulation: 10, core: 0}}", "core"),
    ("current: {tidal: {amplitude: [0.1, 0], period: 0}}", "period"),
    ("current: {swirl: 1}", "swirl"),
    ("current: {shear: {surface: [0.2, 0]}}", "depth"),
    ("current:\n  uniform: [6, 0, 0]\n  tidal: {amplitude: [6, 0], period: 100}",
     "parts add up"),
])
def test_a_bad_current_names_its_line_and_culprit(text, culprit):
    with pytest.raises(SpecError) as err:
        parse_scenario(SCENE + text + "\n", "scene.yaml")
    assert "scene.yaml:" in str(err.value) and culprit in str(err.value)


def test_the_vehicle_reads_the_current_where_it_is():
    """A stream only north of y = 0 (a vortex far away stands in for none): the run in
    the stream is set across, the run beside it is not."""
    sc = parse_scenario(SCENE + "current: {uniform: [0, 0.3, 0]}\nduration: 100\n")
    still = parse_scenario(SCENE + "duration: 100\n")
    for model in ("reduced", "remus6dof"):
        scm = type(sc)(**{**sc.__dict__, "vehicle": {"model": model}})
        stm = type(still)(**{**still.__dict__, "vehicle": {"model": model}})
        a = simulate(scm, "go-to-destination", 100.0)
        b = simulate(stm, "go-to-destination", 100.0)
        # go-to-destination (TCLC) steers back onto the line: the set shows as a crab
        assert abs(b.y[-1]) < 2.0
        assert a.meta["vehicle_model"] == model
        assert not (a.x == b.x).all()


def test_families_declare_water_with_generic_parameters():
    fam = parse_family("""\
family: wet
template: cubes
parameters:
  count: 1
  size: [100, 100]
  spread: 0
  current_speed: 0.2
  current_direction: 0
  shear_speed: 0.1
  vortex_circulation: 150
  vortex_along: 0.5
  vortex_offset: 100
  tidal_amplitude: 0.1
  tidal_period: 1200
  vehicle_model: remus6dof
  sonar_model: beam
""", "wet.yaml")
    doc, params = sample_scene(fam, 1, 0)
    cur = doc["current"]
    assert cur["uniform"][:2] == pytest.approx([0.0, 0.2])
    assert cur["shear"]["surface"] == pytest.approx([0.0, 0.1])
    gx = doc["goal"]["x"]
    assert cur["vortex"]["center"] == pytest.approx([gx / 2, 100.0], abs=0.2)
    assert cur["tidal"]["period"] == 1200
    assert doc["vehicle"]["model"] == "remus6dof" and doc["sonar"]["model"] == "beam"
    sc = parse_scenario(yaml.safe_dump(doc, sort_keys=False))
    assert len(sc.current.vortices) == 1 and sc.vehicle["model"] == "remus6dof"


def test_the_current_family_keeps_its_own_stream_without_generic_water():
    fam = parse_family(
        "family: c\ntemplate: current\nparameters: {current: 0.3, direction: 90}\n", "c.yaml")
    doc, _ = sample_scene(fam, 1, 0)
    assert doc["current"] == [0.3, 0.0, 0]
