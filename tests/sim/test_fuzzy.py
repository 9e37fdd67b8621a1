"""The fuzzy engine: memberships, the paper's controllers, and scikit-fuzzy as oracle."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.control.fuzzy import FuzzySet, load_controllers
from tests.conftest import oracle

CONTROLLERS = load_controllers()
NAMES = ["H1", "H2", "V1", "V2", "holding_distance", "holding_altitude"]


def test_all_six_controllers_are_declared():
    assert sorted(CONTROLLERS) == sorted(NAMES)
    for c in CONTROLLERS.values():
        # every combination of input sets has a rule (complete rule tables)
        assert len(c.rules) == np.prod([len(v.sets) for v in c.inputs])


def test_fig4_membership_functions():
    h1 = CONTROLLERS["H1"]
    danger = h1.inputs[0]
    assert [s.name for s in danger.sets] == ["ZE", "PS", "PM", "PB"]
    assert (danger.lo, danger.hi) == (0, 6)
    yaw = h1.output
    assert [s.name for s in yaw.sets] == ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
    rise = CONTROLLERS["V1"].output
    assert [s.name for s in rise.sets] == ["ZE", "PSS", "PS", "PSM", "PM", "PB"]
    assert (rise.lo, rise.hi) == (0, 5)


@given(st.floats(-10, 10), st.sampled_from([(0, 2, 4), (0, 0, 2), (4, 6, 6), (1, 2, 3, 5)]))
def test_membership_shape(x, pts):
    mu = float(FuzzySet("s", pts).membership(np.array([x]))[0])
    assert 0.0 <= mu <= 1.0
    if pts[1] <= x <= pts[-2]:
        assert mu == 1.0
    # A shoulder (a == b, or c == d) stays at 1 beyond its edge; otherwise outside is 0.
    if (x < pts[0] and pts[0] != pts[1]) or (x > pts[-1] and pts[-1] != pts[-2]):
        assert mu == 0.0


def test_signs_of_the_paper():
    h1, h2 = CONTROLLERS["H1"], CONTROLLERS["H2"]
    assert h1(5, 0) > 0 > h1(0, 5)  # obstacle on the left: turn right (clockwise)
    assert h2(0, 6) > 0  # straight ahead, both sides equal: starboard by convention
    assert abs(h2(0, 6)) > abs(h2(0, 2))  # closer ahead: turn harder
    v1, v2 = CONTROLLERS["V1"], CONTROLLERS["V2"]
    assert v1(6, 0) > v1(2, 0) > v1(0, 0) >= 0  # rise only, more when closer
    assert v2(2, 6) > v2(2, 0)
    hd, ha = CONTROLLERS["holding_distance"], CONTROLLERS["holding_altitude"]
    assert hd(4, 0) > 0 > hd(-4, 0)  # too far: towards the wall; too close: away
    assert ha(-4, 0) > ha(4, 0)  # too low: climb; too high: no descent command ...
    # ... where the centroid of ZE alone, 1/3, is the least a rise-only output can say
    # (the behaviours subtract it: docs/simulator.md)
    assert ha(4, 0) == pytest.approx(1 / 3)


def test_batch_equals_one_by_one():
    rng = np.random.default_rng(0)
    for c in CONTROLLERS.values():
        x = np.column_stack([rng.uniform(v.lo - 1, v.hi + 1, 50) for v in c.inputs])
        batch = c.evaluate(x)
        assert np.allclose(batch, [c.evaluate(row) for row in x])


skfuzzy = oracle("skfuzzy", "scikit-fuzzy oracle: pip install scikit-fuzzy")


@pytest.mark.parametrize("name", NAMES)
def test_equals_scikit_fuzzy_on_random_inputs(name):
    from testsupport.skfuzzy_oracle import skfuzzy_eval, to_skfuzzy

    c = CONTROLLERS[name]
    sim = to_skfuzzy(c)
    rng = np.random.default_rng(42)
    x = np.column_stack([rng.uniform(v.lo, v.hi, 200) for v in c.inputs])
    ours = c.evaluate(x)
    theirs = np.array([skfuzzy_eval(sim, c, row) for row in x])
    # skfuzzy's control API samples the aggregate on the declared 0.05 grid: it misses
    # kinks, so it is only a coarse check (our centroid is exact: the next test)
    assert np.max(np.abs(ours - theirs)) < 5e-3


def _inputs(c, rng: np.random.Generator, n: int) -> np.ndarray:
    """Random inputs over (and a little beyond) each universe, with the sets' corners
    and the universe's ends mixed in — where a grid-based engine goes wrong first."""
    cols = []
    for v in c.inputs:
        col = rng.uniform(v.lo - 0.5, v.hi + 0.5, n)
        corners = np.unique([p for s in v.sets for p in s.points])
        pick = rng.random(n) < 0.1
        col[pick] = rng.choice(corners, int(pick.sum()))
        cols.append(col)
    return np.column_stack(cols)


@pytest.mark.parametrize("name", NAMES)
@given(seed=st.integers(0, 2**32 - 1))
@settings(max_examples=2, deadline=None)
def test_exact_centroid_equals_scikit_fuzzy_primitives(name, seed):
    """10,000 random inputs per controller and seed: batch and one-by-one both within
    10⁻⁶ of scikit-fuzzy's primitives on a 50× refined output universe."""
    from testsupport.skfuzzy_oracle import skfuzzy_primitives_eval

    c = CONTROLLERS[name]
    x = _inputs(c, np.random.default_rng(seed), 10_000)
    theirs = skfuzzy_primitives_eval(c, x)
    assert np.max(np.abs(c.evaluate(x) - theirs)) < 1e-6
    one = np.array([c.evaluate_one(row) for row in x[:2000]])
    assert np.max(np.abs(one - theirs[:2000])) < 1e-6


def test_zero_danger_gives_zero_correction():
    """No danger in view: the cascaded climb (V2 of V1) and the yaw say nothing, and
    holding a perfect distance or altitude asks for no correction."""
    c = CONTROLLERS
    v1, v2 = c["V1"], c["V2"]
    assert v2.physical(v2(max(0.0, v1.corrected(v1(0, 0))), 0)) == pytest.approx(0, abs=1e-12)
    assert c["H1"].physical(c["H1"](0, 0)) == pytest.approx(0, abs=1e-12)
    assert c["H2"].physical(c["H2"](0, 6)) != 0  # a wall dead ahead still turns
    for name in ("holding_distance", "holding_altitude"):
        assert c[name].physical(c[name](0, 0)) == pytest.approx(0, abs=1e-12)


def test_scaling_comes_from_the_yaml(tmp_path):
    from sim.control.fuzzy import FUZZY_DIR, load_controller

    text = (FUZZY_DIR / "V2.yaml").read_text()
    assert "output: 8.0" in text
    (tmp_path / "V2.yaml").write_text(text.replace("output: 8.0", "output: 2.0"))
    mine, ref = load_controller(tmp_path / "V2.yaml"), CONTROLLERS["V2"]
    assert mine.physical(mine(3, 3)) == pytest.approx(ref.physical(ref(3, 3)) / 4)
    (tmp_path / "V2.yaml").write_text(text.replace("offset: ZE", "offset: 0.5"))
    mine = load_controller(tmp_path / "V2.yaml")
    assert mine.corrected(mine(3, 3)) == pytest.approx(ref(3, 3) - 0.5)
