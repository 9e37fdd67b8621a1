"""Noise-robust events: the range filter and the guards' hysteresis on noisy streams."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.control.filtering import RangeFilter
from sim.physics.sonar import PAPER_SONARS, SonarSuite
from sim.physics.world import FlatSeabed, Prism, World
from sim.supervision.guards import GuardContext, GuardParams

RMAX = np.array([100.0] * 5)


def test_a_single_dropout_is_bridged_and_a_real_loss_stays_lost():
    f = RangeFilter(RMAX)
    seq = [50, 50, 100, 50, 50] + [100] * 8
    out = [f.update(np.full(5, float(v)))[0] for v in seq]
    assert out[:5] == [50] * 5  # the dropout at step 2 never shows
    assert out[-1] == 100  # gone for good: after the hold, R_max again


def test_median_of_three_removes_one_outlier():
    f = RangeFilter(RMAX)
    out = [f.update(np.full(5, float(v)))[0] for v in (60, 60, 10, 60, 60)]
    assert min(out) == 60


@given(st.integers(0, 2**31 - 1), st.floats(0.0, 5.0), st.floats(0.0, 0.1))
@settings(max_examples=40, deadline=None)
def test_noisy_approach_fires_seen_once(seed, sigma, dropout):
    """A wall approached at 1 m per step from 120 m to 20 m, read with noise up to
    σ = 5 m and 10 % dropouts: after the filter, the forward guard goes from clear to
    "sees" once and never back (the 20 m hysteresis takes the rest)."""
    rng = np.random.default_rng(seed)
    f = RangeFilter(RMAX)
    gp = GuardParams()
    state, flips = "clear", 0
    for true in np.arange(120.0, 20.0, -1.0):
        r = min(true, 100.0) + rng.normal(0.0, sigma) if true < 100 else 100.0
        if rng.random() < dropout:
            r = 100.0
        ranges = f.update(np.array([100.0, min(max(r, 0.0), 100.0), 100.0, 100.0, 100.0]))
        c = GuardContext(ranges, gp, max_ranges=RMAX)
        if state == "clear" and c.fwd_sees():
            state, flips = "seen", flips + 1
        elif state == "seen" and c.fwd_clear():
            state, flips = "clear", flips + 1
    assert state == "seen" and flips == 1


def test_wide_noisy_beam_still_reports_the_wall_near_its_true_range():
    wall = Prism(((50.0, -500.0), (60.0, -500.0), (60.0, 500.0), (50.0, 500.0)), 0.0)
    world = World(FlatSeabed(250.0), (wall,), (-1000, 1000, -1000, 1000))
    suite = SonarSuite(PAPER_SONARS, beam_width_deg=6.0, noise_std=5.0, dropout=0.1, seed=3)
    f = RangeFilter(suite.max_ranges)
    got = [f.update(suite.ranges(world, 0.0, 0.0, 100.0, np.pi / 2, 0.0))[1]
           for _ in range(200)]
    got = np.array(got[3:])
    assert np.abs(np.median(got) - 50.0) < 2.0
    assert (got < 100.0).mean() > 0.99  # dropouts bridged


def _reference(raws: np.ndarray, rmax: np.ndarray, hold: int = 3) -> list[np.ndarray]:
    """The filter as the module docstring says it, in numpy, array at a time."""
    last, held, recent, out = rmax.copy(), np.zeros(rmax.size, dtype=int), [], []
    for raw in raws:
        r = raw.astype(float).copy()
        none = r >= rmax - 1e-9
        bridge = none & (last < rmax) & (held < hold)
        r[bridge] = last[bridge]
        held = np.where(bridge, held + 1, 0)
        last = np.where(~none, r, np.where(bridge, last, rmax))
        recent = (recent + [r])[-3:]
        out.append(np.median(np.stack(recent), axis=0))
    return out


@given(st.integers(0, 2**32 - 1), st.floats(0.0, 0.6))
@settings(max_examples=60, deadline=None)
def test_equals_the_array_reference_exactly(seed, dropout):
    """Dropouts (R_max), echoes, rounds of R_max in a row: the filter's output equals the
    array-at-a-time reference bit for bit (the runtime's speed comes from plain floats,
    not from other arithmetic)."""
    rng = np.random.default_rng(seed)
    rmax = np.array([100.0, 120.0, 100.0, 80.0, 150.0])
    raws = rng.uniform(0.0, 1.0, (40, 5)) * rmax
    raws[rng.random((40, 5)) < dropout] = np.inf
    raws = np.minimum(raws, rmax)
    f = RangeFilter(rmax)
    for got, want in zip((f.update(r) for r in raws), _reference(raws, rmax), strict=True):
        assert got.dtype == np.float64 and np.array_equal(got, want)
