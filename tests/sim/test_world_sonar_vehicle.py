"""The vehicle, the world's ray casting and the sonars, each against analytic answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sim.physics.sonar import FORWARD_BEAM, PAPER_SONARS, SonarSuite, danger, with_beams
from sim.physics.vehicle import Command, VehicleParams, VehicleState, step
from sim.physics.world import Cylinder, FlatSeabed, HeightmapSeabed, SlopedSeabed, World, box, wall


# ---------------------------------------------------------------- vehicle
def _circle_radius(xs: np.ndarray, ys: np.ndarray) -> float:
    A = np.column_stack([xs, ys, np.ones_like(xs)])
    b = xs ** 2 + ys ** 2
    cx, cy, c = np.linalg.lstsq(A, b, rcond=None)[0]
    return math.sqrt(c + (cx / 2) ** 2 + (cy / 2) ** 2)


@pytest.mark.parametrize("radius", [6.0, 20.0, 22.0])
def test_hard_over_turn_is_no_tighter_than_the_minimum_radius(radius):
    p = VehicleParams(min_turn_radius=radius)
    s = VehicleState(speed=2.0)
    xs, ys = [], []
    for _ in range(400):  # always ask for the heading 90° to starboard: full rudder
        s = step(s, Command(s.heading + math.pi / 2, s.depth, 2.0), p, 0.5)
        xs.append(s.x)
        ys.append(s.y)
    r = _circle_radius(np.array(xs[200:]), np.array(ys[200:]))
    assert r >= radius * 0.999 and r == pytest.approx(radius, rel=0.02)


def test_no_sideways_motion():
    p = VehicleParams()
    s = VehicleState(speed=2.0)
    for i in range(200):
        cmd = Command(math.sin(i / 10), 50 + 5 * math.sin(i / 7), 2.0)
        n = step(s, cmd, p, p.dt)
        vx, vy = (n.x - s.x) / p.dt, (n.y - s.y) / p.dt
        along = vx * math.sin(n.heading) + vy * math.cos(n.heading)
        across = vx * math.cos(n.heading) - vy * math.sin(n.heading)
        assert abs(across) < 0.02 * abs(along) + 1e-9
        s = n


def test_speed_and_pitch_limits_and_reverse():
    p = VehicleParams()
    s = VehicleState(speed=0.0)
    for _ in range(60):
        s = step(s, Command(0.0, 0.0, 99.0), p, 0.5)  # ask for far too much, climb hard
    assert s.speed <= p.max_speed + 1e-9 and abs(math.degrees(s.pitch)) <= 25.0 + 1e-9
    for _ in range(60):
        s = step(s, Command(0.0, s.depth, -9.0), p, 0.5)
    assert s.speed == pytest.approx(p.reverse_speed, abs=1e-3)


def test_current_drifts_the_vehicle():
    p = VehicleParams()
    s = step(VehicleState(speed=0.0), Command(0, 50, 0.0), p, 10.0, current=(0.3, 0.0, 0.0))
    assert s.x == pytest.approx(3.0, abs=1e-6)


# ---------------------------------------------------------------- ray casting
FLAT = FlatSeabed(200.0)


@given(st.floats(5, 90), st.floats(-20, 20))
def test_range_to_a_box_face(distance, y):
    w = World(FLAT, (box(distance, distance + 30, -40, 40, top=10.0),))
    r = w.cast(np.array([[0.0, y, 50.0]]), np.array([[1.0, 0.0, 0.0]]), 100.0)[0]
    assert r == pytest.approx(distance, abs=1e-9)


def test_box_top_face_and_miss_above():
    w = World(FLAT, (box(50, 80, -40, 40, top=100.0),))
    assert w.cast([[0, 0, 50]], [[1, 0, 0]], 100.0)[0] == 100.0  # passes above the box
    down = np.array([[math.cos(math.radians(-45)), 0, math.sin(math.radians(45))]])
    # from (0, 0, 50) at 45° down: the top (depth 100) is met at x = 50 → range 50·√2
    assert w.cast([[0, 0, 50]], down, 100.0)[0] == pytest.approx(50 * math.sqrt(2))


def test_cylinder_and_wall():
    w = World(FLAT, (Cylinder(60, 0, 10, top=0.0),))
    assert w.cast([[0, 0, 50]], [[1, 0, 0]], 100.0)[0] == pytest.approx(50.0)
    w2 = World(FLAT, (wall(40, -50, 40, 50, thickness=2, top=0.0),))
    assert w2.cast([[0, 0, 50]], [[1, 0, 0]], 100.0)[0] == pytest.approx(39.0)


@given(st.floats(0, 200), st.floats(20, 120))
def test_range_to_a_sloped_seabed(x, depth):
    g = math.tan(math.radians(15))
    sea = SlopedSeabed(150.0, gx=g)
    bottom = 150.0 + g * x
    if bottom <= depth + 1:
        return
    w = World(sea)
    down = w.cast([[x, 0, depth]], [[0, 0, 1]], 1000.0)[0]
    assert down == pytest.approx(bottom - depth)
    # forward-down at 30° towards the rising slope (−x): analytic plane intersection
    d = np.array([-math.cos(math.radians(30)), 0, math.sin(math.radians(30))])
    t = (150 + g * x - depth) / (d[2] - g * d[0])
    assert w.cast([[x, 0, depth]], [d], 1000.0)[0] == pytest.approx(t)


def test_heightmap_matches_a_plane_it_samples():
    g = 0.25
    depths = tuple(tuple(100 + g * (i * 10) for i in range(40)) for _ in range(5))
    hm = HeightmapSeabed(0.0, -20.0, 10.0, depths)
    plane = SlopedSeabed(100.0, gx=g)
    o = np.array([[50.0, 0.0, 60.0], [120.0, 5.0, 80.0]])
    d = np.array([[0.8, 0.0, 0.6], [-0.6, 0.0, 0.8]])
    assert np.allclose(World(hm).cast(o, d, 300.0), World(plane).cast(o, d, 300.0),
                       atol=1e-3)


def test_collision_and_clearance():
    w = World(FLAT, (box(50, 80, -40, 40, top=10.0),))
    assert w.collides(60, 0, 50) and not w.collides(40, 0, 50) and w.collides(0, 0, 250)
    assert w.clearance(40, 0, 50) == pytest.approx(10.0, abs=0.1)


# ---------------------------------------------------------------- sonars
def test_five_sonars_and_danger_levels():
    assert [s.name for s in PAPER_SONARS] == ["FL", "F", "FR", "FD", "D"]
    w = World(FLAT, (box(40, 70, -200, 200, top=0.0),))
    suite = SonarSuite()
    r = suite.ranges(w, 0, 0, 50, heading=math.pi / 2, pitch=0.0)  # heading east
    assert r[1] == pytest.approx(40.0)
    assert r[0] == pytest.approx(40 / math.cos(math.radians(30)))
    assert r[4] == pytest.approx(100.0)  # bottom 150 m below: out of range
    e = suite.dangers(r)
    assert e[1] == pytest.approx(6 / 100 * (100 - 40))
    assert danger(np.array([0.0, 100.0, 150.0]), np.array([100.0, 100.0, 100.0])).tolist() \
        == [6.0, 0.0, 0.0]


def test_beam_width_reports_the_nearest_echo():
    w = World(FLAT, (Cylinder(50, 5.2, 1.0, top=0.0),))  # a thin pillar off the axis
    ray = SonarSuite(beam_width_deg=0).ranges(w, 0, 0, 50, math.pi / 2, 0.0)[1]
    default = SonarSuite().ranges(w, 0, 0, 50, math.pi / 2, 0.0)[1]  # F: a 6° cone
    wide = SonarSuite(beam_width_deg=12).ranges(w, 0, 0, 50, math.pi / 2, 0.0)[1]
    assert ray == 100.0 and default == 100.0 and wide < 60.0


def test_the_forward_sonar_is_a_cone_and_the_others_rays():
    """thin_pillar's geometry: a 3 m pillar 5 m off the track.  Five ideal rays first
    see it from 12 m off its surface (So1, 30° out); So2's 6° cone from ~35 m."""
    assert [s.beam_deg for s in PAPER_SONARS] == [0.0, FORWARD_BEAM, 0.0, 0.0, 0.0]
    w = World(FLAT, (Cylinder(5.0, 0.0, 3.0, top=0.0),))  # 5 m to starboard of x = 0

    def first_seen(suite: SonarSuite) -> float:
        """How far off the pillar's surface the vehicle (northward along x = 0) is when
        a horizontal sonar first returns from it."""
        for k in range(800):
            y = -100.0 + 0.125 * k
            if (suite.ranges(w, 0.0, y, 50, 0.0, 0.0)[:3] < 100.0).any():
                return w.clearance(0.0, y, 50)
        return 0.0

    ideal = first_seen(SonarSuite(beam_width_deg=0))
    cone = first_seen(SonarSuite())
    assert 10.0 < ideal < 14.0 and cone > 30.0
    # per sonar: with_beams replaces the named ones only
    specs = with_beams(PAPER_SONARS, {"F": 0.0, "FL": 4.0})
    assert [s.beam_deg for s in specs] == [4.0, 0.0, 0.0, 0.0, 0.0]
    assert SonarSuite(specs).beams_deg == (4.0, 0.0, 0.0, 0.0, 0.0)


def test_noise_and_dropouts_are_seeded():
    w = World(FLAT, (box(40, 70, -200, 200, top=0.0),))
    s1, s2 = SonarSuite(noise_std=1.0, dropout=0.2, seed=7), SonarSuite(noise_std=1.0,
                                                                         dropout=0.2, seed=7)
    seq1 = [s1.ranges(w, 0, 0, 50, 1.5, 0) for _ in range(20)]
    seq2 = [s2.ranges(w, 0, 0, 50, 1.5, 0) for _ in range(20)]
    assert all(np.array_equal(x, y) for x, y in zip(seq1, seq2, strict=True))
    assert any((x == 100.0).any() for x in seq1)  # some dropouts
