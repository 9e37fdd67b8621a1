"""Sonars with beams (sim/physics/beam_sonar.py): the piston pattern, the threshold, the
side lobe, incidence and seabed loss — and the ideal ray kept as the default."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.special import j1

from sim.control.loop import sonar_suite
from sim.experiment.scenario import parse_scenario
from sim.physics.beam_sonar import (
    HALF_POWER_X,
    SIDE_LOBE_X,
    BeamSonarSuite,
    pattern_db,
)
from sim.physics.sonar import SonarSuite
from sim.physics.world import Cylinder, FlatSeabed, World, box, wall

EAST = math.radians(90.0)
F, FL, FR, FD, D = 1, 0, 2, 3, 4


def test_the_piston_pattern_has_its_half_power_point_and_side_lobe():
    assert 2 * j1(HALF_POWER_X) / HALF_POWER_X == pytest.approx(1 / math.sqrt(2), abs=1e-4)
    # the side lobe is the pattern's first maximum past the first null
    xs = np.linspace(3.9, 7.0, 3001)
    lobe = xs[np.argmax(np.abs(2 * j1(xs) / xs))]
    assert lobe == pytest.approx(SIDE_LOBE_X, abs=2e-3)
    db = pattern_db(np.radians([0.0, 3.0]), 6.0)
    assert db[0] == 0.0 and db[1] == pytest.approx(-3.01, abs=0.01)
    ka = HALF_POWER_X / math.sin(math.radians(3.0))
    assert float(pattern_db(math.asin(SIDE_LOBE_X / ka), 6.0)) == pytest.approx(-17.6,
                                                                                abs=0.1)


def test_a_wall_met_square_reads_as_the_ray_reads_it():
    w = World(FlatSeabed(250), (box(50, 60, -100, 100, 0),))
    beam = BeamSonarSuite().nearest_returns(w, 0, 0, 100, EAST, 0)
    ray = SonarSuite().nearest_returns(w, 0, 0, 100, EAST, 0)
    assert beam[F] == pytest.approx(ray[F], abs=0.1)
    assert beam[FL] < ray[FL]  # the cone's edge nearer the wall reads nearer


def test_the_side_lobe_hears_a_near_pillar_beside_the_beam_and_not_a_far_one():
    """A pillar 9.6° off So2's axis: in the first side lobe (−35 dB two ways), heard
    with 20 dB of margin up to 0.42 R_max, not at 80 m; the ideal ray hears neither."""
    for dist, heard in ((25.0, True), (80.0, False)):
        off = dist * math.tan(math.radians(9.6))
        w = World(FlatSeabed(250), (Cylinder(dist, off, 0.6, 0),))
        r = BeamSonarSuite().nearest_returns(w, 0, 0, 100, EAST, 0)
        assert (r[F] < 100) == heard, (dist, r)
        assert SonarSuite().nearest_returns(w, 0, 0, 100, EAST, 0)[F] == 100


def test_the_threshold_sets_how_far_the_side_lobe_hears():
    w = World(FlatSeabed(250), (Cylinder(30.0, 30.0 * math.tan(math.radians(9.6)), 0.6, 0),))
    assert BeamSonarSuite(threshold_db=-20).nearest_returns(w, 0, 0, 100, EAST, 0)[F] < 100
    assert BeamSonarSuite(threshold_db=0).nearest_returns(w, 0, 0, 100, EAST, 0)[F] == 100


def test_incidence_loses_the_echo_by_lambert_s_law():
    """So2's axis meets a wall at 50 m square, then at 80° incidence: the echo is
    10 log10 cos² 80° = −15.2 dB weaker (the normal from the neighbour rays)."""
    axis = 1 * 13  # So2's axis ray
    square = World(FlatSeabed(250), (box(50, 52, -100, 100, 0),))
    c, s_ = math.cos(math.radians(10.0)), math.sin(math.radians(10.0))
    slant = World(FlatSeabed(250), (wall(51 - 200 * c, -200 * s_, 51 + 200 * c, 200 * s_,
                                         2.0, 0),))
    sonar = BeamSonarSuite()
    r0, l0 = sonar.echo_levels(square, 0, 0, 100, EAST, 0)
    r1, l1 = sonar.echo_levels(slant, 0, 0, 100, EAST, 0)
    assert r1[axis] == pytest.approx(r0[axis], abs=6.0)
    spreading = 40 * math.log10(r1[axis] / r0[axis])
    assert l1[axis] - l0[axis] + spreading == pytest.approx(
        10 * math.log10(math.cos(math.radians(80.0)) ** 2), abs=0.5)


def test_the_seabed_scatters_less_than_an_obstacle():
    bed = World(FlatSeabed(140), ())
    s = BeamSonarSuite(seabed_db=-10)
    r_bed, lv_bed = s.echo_levels(bed, 0, 0, 100, EAST, 0)
    hard = World(FlatSeabed(1000), (box(-50, 50, -50, 50, 140),))  # a floor that is a box
    r_box, lv_box = s.echo_levels(hard, 0, 0, 100, EAST, 0)
    down = slice(4 * 13, 5 * 13)  # the downward sonar's rays
    assert np.allclose(r_bed[down], r_box[down], atol=1e-6)
    assert np.allclose(lv_bed[down], lv_box[down] - 10, atol=1e-6)


@settings(max_examples=40, deadline=None)
@given(st.floats(-3.1, 3.1), st.floats(-0.4, 0.4), st.floats(20, 200),
       st.floats(-200, 200))
def test_a_beam_never_reads_farther_than_its_axis_ray(heading, pitch, bx, by):
    """The axis is one of the beam's rays, and met square it is heard to R_max: the
    beam's range is at most the axis's."""
    w = World(FlatSeabed(250), (box(bx, bx + 30, by, by + 30, 0),
                                Cylinder(-bx, by, 5.0, 0)))
    specs = BeamSonarSuite().specs
    ray = SonarSuite(tuple(s.__class__(s.name, s.yaw_deg, s.pitch_deg, s.max_range, 0.0)
                           for s in specs))
    b = BeamSonarSuite(threshold_db=-120).nearest_returns(w, 0, 0, 100, heading, pitch)
    a = ray.nearest_returns(w, 0, 0, 100, heading, pitch)
    assert (b <= a + 1e-6).all()


def test_scenes_choose_the_beam_model_and_the_ray_stays_the_default():
    text = """\
bounds: [0, 1000, -100, 100]
seabed: {flat: 200}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 900, y: 0}
"""
    assert type(sonar_suite(parse_scenario(text), 0)) is SonarSuite
    sc = parse_scenario(text + "sonar: {model: beam, threshold_db: -30, seabed_db: -15}\n")
    suite = sonar_suite(sc, 0)
    assert isinstance(suite, BeamSonarSuite)
    assert (suite.threshold_db, suite.seabed_db) == (-30.0, -15.0)
    assert suite.beams_deg == (6.0,) * 5
