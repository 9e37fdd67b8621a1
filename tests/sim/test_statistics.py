"""Wilson intervals and binning (sim.experiment.statistics): known values and laws."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from sim.experiment.statistics import Rate, bins, in_bin, wilson


def test_wilson_known_values():
    # Brown, Cai & DasGupta (2001), and the closed form at the edges
    lo, hi = wilson(0, 10)
    assert lo == 0.0 and math.isclose(hi, 0.2775, abs_tol=1e-4)
    lo, hi = wilson(10, 10)
    assert hi == 1.0 and math.isclose(lo, 0.7225, abs_tol=1e-4)
    lo, hi = wilson(50, 100)
    assert math.isclose(lo, 0.4038, abs_tol=1e-4) and math.isclose(hi, 0.5962, abs_tol=1e-4)
    assert wilson(0, 0) == (0.0, 1.0)


@given(st.integers(1, 5000), st.data())
def test_wilson_contains_the_estimate_and_narrows_with_n(n, data):
    k = data.draw(st.integers(0, n))
    lo, hi = wilson(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0
    lo4, hi4 = wilson(4 * k, 4 * n)
    assert hi4 - lo4 < hi - lo + 1e-12


@given(st.integers(1, 500), st.data())
def test_wilson_is_symmetric_and_monotone(n, data):
    k = data.draw(st.integers(0, n))
    lo, hi = wilson(k, n)
    lo2, hi2 = wilson(n - k, n)
    assert math.isclose(lo, 1 - hi2, abs_tol=1e-12) and math.isclose(hi, 1 - lo2, abs_tol=1e-12)
    if k < n:
        assert wilson(k + 1, n)[0] >= lo and wilson(k + 1, n)[1] >= hi


@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=60), st.integers(1, 8))
def test_bins_cover_every_value_once(values, n):
    bs = bins(values, n)
    for v in values:
        hits = [i for i, b in enumerate(bs) if in_bin(v, b, i == len(bs) - 1)]
        assert len(hits) == 1, (v, bs)


def test_rate_prints_its_interval():
    assert str(Rate(45, 50)) == "90.0 % [78.6, 95.7]"
    assert str(Rate(0, 0)) == "—"
