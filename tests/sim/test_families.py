"""Scene families (sim/experiment/families.py): the geometry each template promises.

A U-trap must be a trap *across the path* at every depth, width and rotation the family
draws: the straight path from the start enters the mouth and meets a wall of the U before
the goal, and the goal lies behind the U.  Sampled scenes are reproducible and dump as
plain YAML (no aliases)."""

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
