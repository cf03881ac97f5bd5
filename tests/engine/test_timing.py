"""Tests of time in the method: Knothe's time function and schedules."""

import math

import pytest

from landlab_subsidence.engine.timing import check_interval
from landlab_subsidence.engine.timing import interval_share
from landlab_subsidence.engine.timing import knothe_fraction


def test_knothe_fraction():
    assert knothe_fraction(None, 3.0) == 1.0
    assert knothe_fraction(2.0, 0.0) == 0.0
    assert knothe_fraction(0.1, 1.0) == pytest.approx(1 - math.exp(-0.1), rel=1e-15)


def test_interval_shares_add_up_over_consecutive_intervals():
    cuts = [-1.0, 0.5, 2.0, 2.25, 5.0, 9.0]
    shares = [
        interval_share(a, b, 0.5, 5.0) for a, b in zip(cuts[:-1], cuts[1:], strict=True)
    ]
    assert shares[0] == 0.0 and shares[-1] == 0.0
    assert math.fsum(shares) == pytest.approx(1.0, abs=1e-15)
    assert interval_share(0.0, 0.5, 0.5, 0.5) == 0.0
    assert interval_share(0.5, 0.6, 0.5, 0.5) == 1.0


def test_check_interval_names_what_is_wrong():
    with pytest.raises(ValueError, match="t1 must not be before t0"):
        check_interval(2.0, 1.0)
    with pytest.raises(ValueError, match="t0 must be finite"):
        check_interval(float("nan"), 1.0)
    with pytest.raises(TypeError, match="t1 must be a real number"):
        check_interval(0.0, "1")
