"""The simulator's compiled kernels (sim._compiled) against the numpy and plain-Python
references they stand in for: the same numbers bit for bit, on random inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.physics.sonar import PAPER_SONARS, SonarSuite
from sim.physics.vehicle import Command, VehicleParams, VehicleState, step, step_reference
from sim.physics.world import (
    Cylinder,
    FlatSeabed,
    HeightmapSeabed,
    Prism,
    SlopedSeabed,
    World,
    box,
    wall,
)
from sim.supervision.mapping import OccupancyMap
from sim.supervision.progress import geodesic_field, geodesic_field_reference

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


# ------------------------------------------------------------------ vehicle
@settings(max_examples=150, deadline=None)
@given(x=finite, y=finite, depth=st.floats(0, 400), heading=st.floats(-4, 4),
       pitch=st.floats(-0.5, 0.5), speed=st.floats(-1, 3), yaw=st.floats(-0.3, 0.3),
       cmd_h=st.floats(-7, 7), cmd_d=st.floats(-50, 500), cmd_u=st.floats(-2, 4),
       duration=st.sampled_from([0.05, 0.5, 1.0, 0.37]),
       current=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-0.2, 0.2)),
       radius=st.sampled_from([6.0, 20, 22.5]), gain=st.sampled_from([1.5, 1, 3.0]))
def test_vehicle_step_is_the_reference_bit_for_bit(x, y, depth, heading, pitch, speed, yaw,
                                                   cmd_h, cmd_d, cmd_u, duration, current,
                                                   radius, gain):
    s = VehicleState(x, y, depth, heading, pitch, speed, yaw)
    cmd = Command(cmd_h, cmd_d, cmd_u)
    p = VehicleParams(min_turn_radius=radius, heading_gain=gain)  # an int gain too
    assert step(s, cmd, p, duration, current) == step_reference(s, cmd, p, duration, current)


# ------------------------------------------------------------------ worlds
def _world(seed: int) -> World:
    """A random world: boxes, walls, U-shaped and random polygons (some overhanging),
    cylinders, on a flat, sloped or heightmap seabed."""
    rng = np.random.default_rng(seed)
    kind = seed % 3
    if kind == 0:
        seabed: FlatSeabed | SlopedSeabed | HeightmapSeabed = FlatSeabed(
            float(rng.uniform(60, 200)))
    elif kind == 1:
        seabed = SlopedSeabed(float(rng.uniform(60, 150)), float(rng.uniform(-0.3, 0.3)),
                              float(rng.uniform(-0.3, 0.3)))
    else:
        g = rng.uniform(60, 160, size=(12, 14))
        seabed = HeightmapSeabed(-300.0, -250.0, 50.0, tuple(map(tuple, g.tolist())))
    obs: list[Prism | Cylinder] = []
    for _ in range(int(rng.integers(0, 7))):
        cx, cy = rng.uniform(-250, 250, 2)
        top = float(rng.uniform(10, 120))
        pick = int(rng.integers(0, 5))
        if pick == 0:
            w, h = rng.uniform(3, 80, 2)
            obs.append(box(cx - w, cx + w, cy - h, cy + h, top))
        elif pick == 1:
            obs.append(wall(cx, cy, cx + rng.uniform(-150, 150), cy + rng.uniform(-150, 150),
                            float(rng.uniform(1, 10)), top))
        elif pick == 2:
            obs.append(Cylinder(cx, cy, float(rng.uniform(1, 30)), top))
        elif pick == 3:  # an overhang the vehicle may pass beneath
            w = rng.uniform(10, 60)
            obs.append(box(cx - w, cx + w, cy - w, cy + w, top, bottom=top + 20.0))
        else:  # a star-shaped polygon, concave
            k = int(rng.integers(3, 9))
            ang = np.sort(rng.uniform(0, 2 * math.pi, k))
            rad = rng.uniform(10, 90, k)
            obs.append(Prism(tuple((float(cx + r * math.cos(a)), float(cy + r * math.sin(a)))
                                   for a, r in zip(ang, rad, strict=True)), top))
    return World(seabed, tuple(obs))


def _rays(seed: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed + 1000)
    o = np.column_stack([rng.uniform(-300, 300, m), rng.uniform(-300, 300, m),
                         rng.uniform(0, 150, m)])
    d = rng.normal(size=(m, 3))
    d[: m // 5, 2] = 0.0  # level rays
    d[m // 5: m // 4, :2] = 0.0  # straight up or down
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return o, d


@pytest.mark.parametrize("seed", range(24))
def test_cast_is_the_reference_bit_for_bit(seed):
    world = _world(seed)
    o, d = _rays(seed, 400)
    for rmax in (100.0, np.random.default_rng(seed).uniform(1, 400, o.shape[0])):
        fast, ref = world.cast(o, d, rmax), world.cast_reference(o, d, rmax)
        assert np.array_equal(fast, ref), np.flatnonzero(fast != ref)[:5]
    # rays from inside obstacles, and along their faces, hit too
    if world.obstacles:
        assert (world.cast(o, d, 100.0) < 100.0).any()


@pytest.mark.parametrize("seed", range(12))
def test_collides_is_the_reference(seed):
    world = _world(seed)
    rng = np.random.default_rng(seed)
    pts = np.column_stack([rng.uniform(-300, 300, 600), rng.uniform(-300, 300, 600),
                           rng.uniform(0, 220, 600)])
    got = [world.collides(*p) for p in pts.tolist()]
    assert got == [world.collides_reference(*p) for p in pts.tolist()]
    assert any(got) and not all(got)


@pytest.mark.parametrize("beam", [0.0, 6.0, None])  # None: the default, So2 alone a cone
@pytest.mark.parametrize("seed", range(8))
def test_sonars_are_the_reference_bit_for_bit(seed, beam):
    world = _world(seed)
    sonars = SonarSuite(PAPER_SONARS, beam_width_deg=beam)
    rng = np.random.default_rng(seed)
    for _ in range(60):
        pose = (*rng.uniform(-200, 200, 2), rng.uniform(5, 100), rng.uniform(-4, 4),
                rng.uniform(-0.4, 0.4))
        assert np.array_equal(sonars.nearest_returns(world, *pose),
                              sonars.nearest_returns_reference(world, *pose))


# ------------------------------------------------------------------ the online map
def _map_pair(seed: int) -> tuple[OccupancyMap, OccupancyMap, np.random.Generator]:
    rng = np.random.default_rng(seed)
    cell = float(rng.choice([10.0, 7.5, 5.0, 12.3]))
    a = OccupancyMap.over((-200.0, 200.0, -150.0, 250.0), cell, float(rng.uniform(5, 15)))
    # a map already holding outlines, isolated echoes and free water
    a.logodds[:] = rng.choice(np.array([0.0, 0.85, 1.7, 4.0, -0.4, -4.0, 0.6, 0.45],
                                       dtype=np.float32), size=a.logodds.shape,
                              p=[0.5, 0.1, 0.05, 0.05, 0.1, 0.1, 0.05, 0.05])
    b = OccupancyMap.over((-200.0, 200.0, -150.0, 250.0), cell, a.vertical_clearance)
    b.logodds[:] = a.logodds
    return a, b, rng


@pytest.mark.parametrize("seed", range(16))
def test_map_update_is_the_reference_bit_for_bit(seed):
    fast, ref, rng = _map_pair(seed)
    yaws = [s.yaw_deg for s in PAPER_SONARS]
    tilts = [s.pitch_deg for s in PAPER_SONARS]
    rmax = [s.max_range for s in PAPER_SONARS]
    for k in range(200):
        pose = (*rng.uniform(-250, 250, 2), rng.uniform(5, 80), rng.uniform(-4, 4),
                rng.uniform(-0.5, 0.5))
        r = rng.uniform(0, 110, 5)
        r[rng.random(5) < 0.3] = 100.0  # no echo
        if k % 50 == 0:
            r[1] = 160.0  # past R_max: the kernel asks for more samples
        fast.update(*pose, r, yaws, tilts, rmax)
        ref.update_reference(*pose, r.tolist(), yaws, tilts, rmax)
        assert np.array_equal(fast.logodds, ref.logodds), k


def test_map_update_names_a_length_mismatch():
    m = OccupancyMap.over((0.0, 100.0, 0.0, 100.0), 10.0)
    with pytest.raises(ValueError, match="differ in length"):
        m.update(50, 50, 20, 0, 0, [10.0, 20.0], [0, 30, 60], [0, 0, 0], [100, 100])


@pytest.mark.parametrize("seed", range(12))
def test_continued_walls_is_the_reference(seed):
    fast, _, rng = _map_pair(seed)
    # unknown water, some seen free, scattered echoes
    fast.logodds[:] = np.where(rng.random(fast.logodds.shape) < 0.2, -2.0, 0.0)
    fast.logodds[rng.random(fast.logodds.shape) < 0.03] = 2.0
    # and a straight wall in a band of unknown water, so that an end exists to extend
    fast.logodds[1:10, :] = 0.0
    fast.logodds[5, 8:20] = 2.0
    fast.logodds[12:30, 12] = 2.0
    for reach, radius in ((250.0, 40.0), (100.0, 25.0)):
        assert np.array_equal(fast.continued_walls(reach, radius),
                              fast.continued_walls_reference(reach, radius))
    assert fast.continued_walls().any()


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), density=st.floats(0, 0.6),
       ny=st.integers(1, 40), nx=st.integers(1, 40), cell=st.sampled_from([20.0, 7.3, 1.0]))
def test_geodesic_field_is_the_reference_bit_for_bit(seed, density, ny, nx, cell):
    rng = np.random.default_rng(seed)
    blocked = rng.random((ny, nx)) < density
    goal = (int(rng.integers(ny)), int(rng.integers(nx)))
    got = geodesic_field(blocked.copy(), goal, cell)
    ref = geodesic_field_reference(blocked.copy(), goal, cell)
    assert np.array_equal(got, ref)
    assert got[goal] == 0.0
