"""Tests of the lattice: plates, kernels, windows and the capture fraction."""

import math
from fractions import Fraction

import numpy as np
import pytest
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence.engine.lattice import binomial_kernel
from landlab_subsidence.engine.lattice import binomial_transform
from landlab_subsidence.engine.lattice import capture_fraction
from landlab_subsidence.engine.lattice import plate_index
from landlab_subsidence.engine.lattice import reach
from landlab_subsidence.engine.lattice import window


def test_binomial_kernel_exact():
    assert_array_equal(binomial_kernel(4) * 16, [1, 4, 6, 4, 1])
    k = binomial_kernel(2000)
    assert k[1000] == float(Fraction(math.comb(2000, 1000), 2**2000))
    assert math.fsum(k) == pytest.approx(1.0, abs=1e-15)


def test_transform_is_the_kernels_dft():
    for n, length in ((2, 8), (6, 20), (10, 31)):
        kernel = np.zeros(length)
        for m, value in enumerate(binomial_kernel(n)):
            kernel[(m - n // 2) % length] += value
        assert_allclose(
            np.fft.fft(kernel).real, binomial_transform(n, length), atol=1e-15
        )
        assert_allclose(
            np.fft.rfft(kernel).real,
            binomial_transform(n, length, onesided=True),
            atol=1e-15,
        )
    with pytest.raises(ValueError, match="even"):
        binomial_transform(3, 8)


def test_reach_tail_below_round_off():
    for n in (64, 300, 1000, 2000):
        h = reach(n)
        k = binomial_kernel(n)
        tail = 2 * math.fsum(k[n // 2 + h + 1 :])
        assert tail < 1e-20
        assert 2 * math.fsum(k[n // 2 + h :]) >= 1e-20
    assert reach(10) == 5


def test_plate_index_rounds_half_up():
    assert_array_equal(
        plate_index([0.0, -0.5, -0.51, -1.5, 0.49], 0.0, 1.0), [0, 0, -1, -1, 0]
    )


def test_capture_fraction_is_whole_at_whole_levels_and_linear_between():
    assert_array_equal(capture_fraction(-2, [-2.0, -1.0, -3.0]), [1.0, 0.0, 1.0])
    assert_allclose(capture_fraction(-2, [-1.25, -1.75]), [0.25, 0.75], rtol=1e-15)


def test_window_reaches_past_the_edge_with_the_edge_surface():
    surface = np.arange(20.0).reshape(4, 5)
    w = window(surface, rows=[0, 1], cols=[4], deepest=-4)
    halo = reach(4) + 1
    assert (w.row0, w.col0) == (-halo, 4 - halo)
    assert w.shape == (2 + 2 * halo, 1 + 2 * halo)
    assert w.surface.shape == (w.shape[0] + 2, w.shape[1] + 2)
    # beyond the grid the surface continues at the nearest edge node
    columns = np.clip(np.arange(w.col0 - 1, w.col0 + w.shape[1] + 1), 0, 4)
    assert_array_equal(w.surface[0], surface[0, columns])
    assert_array_equal(w.surface[:, -1], 4.0 + 5.0 * np.clip(np.arange(-4, 6), 0, 3))
    assert w.on_grid(surface.shape) == (slice(0, 4), slice(1, 5))


def test_window_inside_the_grid_is_a_view_of_it():
    surface = np.random.default_rng(0).normal(size=(30, 30))
    w = window(surface, rows=[15], cols=[15], deepest=-2)
    assert np.shares_memory(w.surface, surface)
    assert_array_equal(w.surface, surface[12:19, 12:19])


def cumulative_capture(level, plates, fraction):
    """Fraction of a lone cell's cavity captured by each plate of ``plates``."""
    alive = np.ones(np.shape(level))
    out = []
    for plate in plates:
        alive = alive * (1.0 - fraction(plate, level))
        out.append(1.0 - alive)
    return np.array(out)


def test_band_capture_is_the_linear_rule_averaged_over_half_a_plate():
    from landlab_subsidence.engine.lattice import band_capture_fraction

    level = np.linspace(-3.0, 1.0, 97)
    plates = np.arange(-6, 4)
    got = cumulative_capture(level, plates, band_capture_fraction)
    # the linear rule's cumulative capture, averaged over surfaces placed
    # uniformly within half a plate of the level (midpoint rule, exact to
    # the square of the offsets' spacing for a piecewise-quadratic mean)
    offsets = (np.arange(4000) + 0.5) / 4000 - 0.5
    linear = np.mean(
        [cumulative_capture(level + d, plates, capture_fraction) for d in offsets],
        axis=0,
    )
    assert_allclose(got, linear, rtol=0, atol=1e-7)
    # a cell captures everything by half a plate above its level, nothing
    # before half a plate below it, and on average at its level
    assert_array_equal(got[-1], 1.0)
    per_plate = np.diff(got, axis=0, prepend=0.0)
    assert_allclose(per_plate.T @ plates, level, rtol=0, atol=1e-13)
    assert (per_plate[plates[:, None] < level - 1.5] == 0).all()


def test_band_capture_shares_add_up_to_one_at_every_phase():
    # what a cell captures at plate k is the quadratic B-spline of k - level
    # + 1/2 (hence of the phase of the surface only through its shifts by
    # whole plates, which add up to one)
    from scipy.interpolate import BSpline

    from landlab_subsidence.engine.lattice import band_capture_fraction

    level = np.linspace(-2.0, 0.0, 41)
    plates = np.arange(-5, 3)
    per_plate = np.diff(
        cumulative_capture(level, plates, band_capture_fraction), axis=0, prepend=0.0
    )
    spline = BSpline.basis_element([-1.0, 0.0, 1.0, 2.0], extrapolate=False)
    want = np.nan_to_num(spline(plates[:, None] - level + 0.5))
    assert_allclose(per_plate, want, rtol=0, atol=1e-14)
