"""Scene families (sim/experiment/families.py): the geometry each template promises.

A U-trap must be a trap *across the path* at every depth, width and rotation the family
draws: the straight path from the start enters the mouth and meets a wall of the U before
the goal, and the goal lies behind the U.  A wall scene's goal is clear of the wall, at any
angle (a steep wall off the path used to run through it).  Sampled scenes are
reproducible and dump as plain YAML (no aliases)."""

from __future__ import annotations

import math

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.experiment.families import FAMILY_DIR, load_family, sample_scene, u_trap

Point = tuple[float, float]


def _crossing(a: Point, b: Point, c: Point, d: Point) -> float | None:
    """Where segment ab meets segment cd, as the fraction along ab (None: they miss)."""
    r = (b[0] - a[0], b[1] - a[1])
    s = (d[0] - c[0], d[1] - c[1])
    den = r[0] * s[1] - r[1] * s[0]
    if abs(den) < 1e-12:
        return None
    qp = (c[0] - a[0], c[1] - a[1])
    t = (qp[0] * s[1] - qp[1] * s[0]) / den
    u = (qp[0] * r[1] - qp[1] * r[0]) / den
    return t if 0 <= t <= 1 and 0 <= u <= 1 else None


@settings(max_examples=300, deadline=None)
@given(depth=st.floats(200, 700), width=st.floats(300, 800), rotation=st.floats(-30, 30),
       behind=st.floats(250, 600))
def test_the_path_enters_every_u_traps_mouth_and_is_blocked_inside(
        depth: float, width: float, rotation: float, behind: float) -> None:
    doc = u_trap({"depth": depth, "width": width, "rotation": rotation,
                  "goal_behind": behind}, None)  # type: ignore[arg-type]  # draws nothing
    bottom, lower, upper = (tuple(map(tuple, o["wall"])) for o in doc["obstacles"])
    start: Point = (0.0, 0.0)
    goal: Point = (doc["goal"]["x"], doc["goal"]["y"])
    mouth_lo, mouth_hi = lower[0], upper[0]
    # the mouth's centre is on the path, its corners a half-width either side
    assert math.isclose((mouth_lo[1] + mouth_hi[1]) / 2, 0.0, abs_tol=0.11)
    for corner in (mouth_lo, mouth_hi):
        assert math.dist(corner, (500.0, 0.0)) >= width / 2 - 0.2
    entry = _crossing(start, goal, mouth_lo, mouth_hi)
    assert entry is not None
    blocked = [t for wall in (bottom, lower, upper)
               if (t := _crossing(start, goal, wall[0], wall[1])) is not None]
    assert blocked and min(blocked) > entry  # a wall of the U, inside it, before the goal
    # the goal lies behind the U: farther along the U's axis than its bottom
    axis = (math.cos(math.radians(rotation)), math.sin(math.radians(rotation)))
    along = (goal[0] - 500.0) * axis[0] + goal[1] * axis[1]
    assert along > depth


def test_sampled_scenes_are_reproducible_and_plain_yaml() -> None:
    fam = load_family(FAMILY_DIR / "u_trap.yaml")
    a, pa = sample_scene(fam, 7, 3)
    b, pb = sample_scene(fam, 7, 3)
    assert a == b and pa == pb
    assert sample_scene(fam, 7, 4)[0] != a
    text = yaml.safe_dump(a, sort_keys=False)
    assert "&id" not in text and "*id" not in text  # walls sharing a corner, written out


def _to_wall(q: Point, wall: dict) -> float:
    """From q to the wall's solid — a rectangle about its centre segment, ``thickness``
    wide — in the wall's own frame; negative inside."""
    (ax, ay), (bx, by) = wall["wall"]
    length = math.dist((ax, ay), (bx, by))
    ux, uy = (bx - ax) / length, (by - ay) / length
    wx, wy = q[0] - ax, q[1] - ay
    along, across = wx * ux + wy * uy, abs(wx * -uy + wy * ux)
    beyond = max(-along, along - length, 0.0)
    off = across - wall["thickness"] / 2
    return off if beyond == 0 and off < 0 else math.hypot(beyond, max(off, 0.0))


def test_a_wall_through_the_goal_moves_the_goal_on_until_it_is_clear() -> None:
    from sim.experiment.families import GOAL_CLEARANCE, wall

    # a wall at 60° whose centre line passes through the goal 300 m behind it
    p = {"length": 1200, "angle": 60, "offset": 173.2, "goal_behind": 300, "thickness": 10}
    doc = wall(p, None)  # type: ignore[arg-type]  # no gap: draws nothing
    (w,) = doc["obstacles"]
    assert _to_wall((1200.0, 0.0), w) < 0  # where goal_behind alone would put it: inside
    goal = (doc["goal"]["x"], doc["goal"]["y"])
    assert goal[1] == 0.0 and goal[0] > 1200.0  # on along the path, behind
    assert GOAL_CLEARANCE - 0.1 <= _to_wall(goal, w) < GOAL_CLEARANCE + 10.0


@settings(max_examples=300, deadline=None)
@given(length=st.floats(300, 1600), angle=st.floats(-80, 80), offset=st.floats(-200, 200),
       behind=st.floats(250, 800), thickness=st.floats(5, 25))
def test_every_wall_scenes_goal_is_clear_of_the_wall(
        length: float, angle: float, offset: float, behind: float, thickness: float) -> None:
    from sim.experiment.families import GOAL_CLEARANCE, wall

    doc = wall({"length": length, "angle": angle, "offset": offset, "goal_behind": behind,
                "thickness": thickness}, None)  # type: ignore[arg-type]
    goal = (doc["goal"]["x"], doc["goal"]["y"])
    assert _to_wall(goal, doc["obstacles"][0]) >= GOAL_CLEARANCE - 0.1  # the goal's 0.1 m
