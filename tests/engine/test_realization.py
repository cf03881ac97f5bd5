"""Realizations of the stochastic medium against the finite-cell numbers.

The finite-cell result is the expectation of the walk, so the counts of one
void's quanta are multinomial with the engine's numbers as probabilities:
Pearson's chi-square against them tests a realization, and the squared error
of the mean has the exact expectation ``(1 - sum p**2) / N``, the counting
noise, whatever ``N``.
"""

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from scipy import stats

from landlab_subsidence.engine import SURFACE_RULES
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import binomial_kernel
from landlab_subsidence.engine import propagate
from landlab_subsidence.engine.realization import allocate_quanta
from landlab_subsidence.engine.realization import realizations
from landlab_subsidence.engine.realization import realize


def unit_void(shape, row, col, thickness=1.0):
    void = np.zeros(shape)
    void[row, col] = thickness
    return void


def rugged(shape, seed=0):
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    noise = np.random.default_rng(seed).random(shape)
    return 3.0 * np.sin(x / 3.0) + 2.0 * np.cos(y / 4.0) + 0.3 * noise


def chi_square_p(counts, probabilities, outside_count, outside_p):
    """Pearson's test of multinomial counts; cells expecting < 5 pooled."""
    n = counts.sum() + outside_count
    expected = n * probabilities.ravel()
    observed = counts.ravel().astype(float)
    big = expected >= 5.0
    e = np.append(expected[big], expected[~big].sum() + n * outside_p)
    o = np.append(observed[big], observed[~big].sum() + outside_count)
    keep = e > 0
    statistic = float(((o[keep] - e[keep]) ** 2 / e[keep]).sum())
    return float(stats.chi2.sf(statistic, keep.sum() - 1))


@pytest.mark.parametrize("quanta", [10**2, 10**3, 10**4, 10**5, 10**6])
def test_flat_unit_cavity_is_multinomial_over_the_binomial_kernel(quanta):
    # ten plates down: the counts fall over C(10, i) C(10, j) / 2**20
    n = 10
    kernel = np.outer(binomial_kernel(n), binomial_kernel(n))
    one = realize(np.zeros((11, 11)), unit_void((11, 11), 5, 5), -n, 1.0,
                  quanta, seed=quanta)  # fmt: skip
    assert one.counts.sum() == quanta and one.outside_volume == 0.0
    # a fixed seed makes this deterministic; 1e-4 is the false-alarm rate
    assert chi_square_p(one.counts, kernel, 0, 0.0) > 1e-4


def test_error_of_the_mean_falls_at_the_counting_rate():
    # E ||w - p||**2 = (1 - sum p**2) / N exactly for multinomial counts:
    # N ||w - p||**2 in those units stays 1 as N grows a hundredfold
    n = 20
    kernel = np.outer(binomial_kernel(n), binomial_kernel(n))
    units = 1.0 - float((kernel**2).sum())
    for quanta in (10**3, 10**4, 10**5, 10**6):
        stack = realizations(np.zeros((21, 21)), unit_void((21, 21), 10, 10), -n,
                             1.0, quanta, count=16, seed=11)  # fmt: skip
        ratio = quanta * ((stack - kernel) ** 2).sum(axis=(1, 2)).mean() / units
        # one draw's ratio has a relative standard deviation of about
        # sqrt(2 sum p**2) = 0.18, the mean of 16 0.044: 0.2 is 4.5 of them
        assert abs(ratio - 1.0) < 0.2, (quanta, ratio)


@pytest.mark.parametrize("rule", SURFACE_RULES)
@pytest.mark.parametrize("roof", [-12.0, -13.0, -3.0])
def test_rugged_ground_counts_follow_the_engine(rule, roof):
    # one void node under rugged ground, near enough to the edge that some
    # cavity leaves the grid: its quanta are multinomial over the engine's
    # subsidence and its outside volume
    surface = rugged((21, 21))
    void = unit_void(surface.shape, 10, 4)
    exact = propagate(surface, void, roof, 1.0, surface_rule=rule)
    one = realize(surface, void, roof, 1.0, 400_000, seed=5, surface_rule=rule)
    outside = one.quanta[0] - int(one.counts.sum())
    assert outside * 1.0 / one.quanta[0] == pytest.approx(one.outside_volume)
    p = chi_square_p(one.counts, exact.subsidence, outside, exact.outside_volume)
    assert p > 1e-4


def _variance(surface, voids, rule, quanta):
    """Exact variance of each node's realized subsidence, void by void."""
    thickness, roof = voids
    flat = np.flatnonzero(thickness)
    n = allocate_quanta(thickness.ravel()[flat], quanta)
    total = np.zeros(surface.shape)
    for node, count in zip(flat, n, strict=True):
        t = thickness.ravel()[node]
        single = np.zeros(surface.shape)
        single.ravel()[node] = t
        p = propagate(surface, single, roof.ravel()[node], 1.0,
                      surface_rule=rule).subsidence / t  # fmt: skip
        total += (t / count) ** 2 * count * p * (1.0 - p)
    return total


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_mixed_voids_converge_at_the_counting_rate(rule):
    # voids of several thicknesses, at even and odd (free) plates, one in the
    # surface plate: the squared error over the grid has the expectation the
    # sum of the exact variances, for 10**3 quanta and for 10**5 alike
    surface = rugged((25, 25), seed=2)
    thickness = np.zeros(surface.shape)
    roof = np.zeros(surface.shape)
    thickness[12, 12], roof[12, 12] = 1.0, surface.min() - 9.0
    thickness[10, 14], roof[10, 14] = 0.5, surface.min() - 6.0
    thickness[14, 9], roof[14, 9] = 2.0, surface.min() - 14.0
    thickness[5, 5], roof[5, 5] = 0.3, surface[5, 5] + 1.0
    exact = propagate(surface, thickness, roof, 1.0, surface_rule=rule).subsidence
    for quanta in (10**3, 10**5):
        expected = _variance(surface, (thickness, roof), rule, quanta).sum()
        stack = realizations(surface, thickness, roof, 1.0, quanta, count=12,
                             seed=quanta, surface_rule=rule)  # fmt: skip
        ratio = ((stack - exact) ** 2).sum(axis=(1, 2)).mean() / expected
        # one draw's ratio has a standard deviation of 0.16 (measured over
        # 200 draws), the mean of 12 0.046: 0.25 is over 5 of them
        assert abs(ratio - 1.0) < 0.25, (quanta, ratio)


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_void_in_the_surface_plate_subsides_in_place(rule):
    surface = np.full((9, 9), 3.0)
    void = unit_void(surface.shape, 4, 4, thickness=2.0)
    one = realize(surface, void, 8.0, 1.0, 1000, seed=0, surface_rule=rule)
    assert one.counts[4, 4] == 1000
    assert one.subsidence[4, 4] == pytest.approx(2.0, rel=1e-15)


def test_volume_of_the_quanta_is_the_void_volume():
    surface = rugged((15, 15))
    thickness = np.zeros(surface.shape)
    thickness[6:9, 0:3] = [[1.0, 0.5, 0.25]] * 3
    one = realize(surface, thickness, surface.min() - 8.0, 1.0, 3001, seed=4,
                  spacing=10.0)  # fmt: skip
    assert one.quanta.sum() == 3001
    assert one.void_volume == pytest.approx(100.0 * thickness.sum(), rel=1e-15)
    assert one.outside_volume > 0.0  # the void at the grid's west edge
    captured = 100.0 * float(one.subsidence.sum()) + one.outside_volume
    assert captured == pytest.approx(one.void_volume, rel=1e-13)


def test_same_seed_same_realization_and_streams_are_independent():
    surface = rugged((15, 15))
    void = unit_void(surface.shape, 7, 7)
    a = realize(surface, void, -20.0, 1.0, 5000, seed=42)
    b = realize(surface, void, -20.0, 1.0, 5000, seed=np.random.default_rng(42))
    c = realize(surface, void, -20.0, 1.0, 5000, seed=43)
    assert_array_equal(a.counts, b.counts)
    assert np.any(a.counts != c.counts)
    eight = realizations(surface, void, -20.0, 1.0, 500, count=8, seed=1)
    three = realizations(surface, void, -20.0, 1.0, 500, count=3, seed=1)
    assert_array_equal(eight[:3], three)
    assert np.any(eight[0] != eight[1])


def test_allocation_is_proportional_and_exact():
    n = allocate_quanta(np.array([3.0, 1.0, 1.0, 0.001]), 1000)
    assert n.sum() == 1000 and n.min() >= 1
    assert_array_equal(n, [599, 200, 200, 1])


@pytest.mark.parametrize(
    "change, error, match",
    [
        ({"quanta": 2}, ValueError, "quanta must be an integer at least"),
        ({"quanta": 10.5}, ValueError, "quanta must be an integer"),
        ({"seed": None}, TypeError, "seed must be"),
        ({"surface_rule": "cubic"}, ValueError, "surface_rule must be"),
        ({"cell_height": 0.0}, ValueError, "cell_height must be a positive"),
        ({"thickness": -np.ones((5, 5))}, ValueError, "thickness must be finite"),
        ({"thickness": np.zeros((5, 5))}, ValueError, "holds no void"),
        ({"thickness": np.ones((4, 5))}, ValueError, "thickness must have the shape"),
        ({"roof_elevation": np.ones((2, 2))}, ValueError, "roof_elevation must"),
    ],
)
def test_bad_input_is_named(change, error, match):
    thickness = np.zeros((5, 5))
    thickness[1:3, 1:3] = 1.0
    args = {
        "surface": np.zeros((5, 5)),
        "thickness": thickness,
        "roof_elevation": -4.0,
        "cell_height": 1.0,
        "quanta": 100,
        "seed": 0,
    }
    args.update(change)
    with pytest.raises(error, match=match):
        realize(**args)


def test_bad_count_and_seed_for_realizations():
    void = unit_void((5, 5), 2, 2)
    with pytest.raises(ValueError, match="count must be a positive integer"):
        realizations(np.zeros((5, 5)), void, -4.0, 1.0, 10, count=0, seed=1)
    with pytest.raises(TypeError, match="seed must be an int or a SeedSequence"):
        realizations(np.zeros((5, 5)), void, -4.0, 1.0, 10, count=2,
                     seed=np.random.default_rng(1))  # fmt: skip


@pytest.mark.parametrize("rule", SURFACE_RULES)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_roofs_between_plates_follow_the_engine(rule, seed):
    # random rugged ground and a roof a random fraction of a plate off the
    # plates: each quantum starts in one of the two plates around the roof,
    # with the void's share there, so the counts are multinomial over the
    # engine's subsidence (1e-4 is the false-alarm rate of each case)
    rng = np.random.default_rng(seed)
    surface = rugged((17, 19), seed=seed) * rng.uniform(0.5, 2.0)
    void = unit_void(surface.shape, rng.integers(4, 13), rng.integers(4, 15))
    b = rng.uniform(0.6, 1.5)
    roof = surface.min() - b * rng.uniform(3.0, 9.0)
    exact = propagate(surface, void, roof, b, surface_rule=rule)
    one = realize(surface, void, roof, b, 200_000, seed=seed, surface_rule=rule)
    outside = one.quanta[0] - int(one.counts.sum())
    p = chi_square_p(one.counts, exact.subsidence, outside, exact.outside_volume)
    assert p > 1e-4


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_a_drift_and_graded_plates_follow_the_engine(rule):
    # rugged ground, plates graded by depth, a trough carried 2.4 cells off:
    # the counts are multinomial over the engine's subsidence
    surface = rugged((21, 23), seed=4)
    void = unit_void(surface.shape, 10, 9)
    kw = {"tan_beta": 1.5, "propagation_angle": 70.0, "propagation_direction": 30.0}
    roof = surface.min() - 7.0
    exact = propagate(surface, void, roof, None, surface_rule=rule, **kw)
    one = realize(surface, void, roof, None, 200_000, seed=9, surface_rule=rule, **kw)
    outside = one.quanta[0] - int(one.counts.sum())
    p = chi_square_p(one.counts, exact.subsidence, outside, exact.outside_volume)
    assert p > 1e-4


def test_realize_takes_the_medium_as_a_spec():
    y, x = np.mgrid[0:12, 0:12]
    surface = 2.0 * np.sin(x / 3.0)
    void = np.zeros(surface.shape)
    void[5:7, 4:8] = 1.0
    loose = realize(surface, void, -9.0, None, quanta=500, seed=3, tan_beta=2.0,
                    propagation_angle=80.0)  # fmt: skip
    spec = realize(surface, void, -9.0, None, quanta=500, seed=3,
                   medium=MediumSpec(tan_beta=2.0, propagation_angle=80.0))  # fmt: skip
    np.testing.assert_array_equal(spec.counts, loose.counts)
    slip = MediumSpec(cell_height=1.0, slope_slip_coefficient=0.5)
    with pytest.raises(ValueError, match="slope slip"):
        realize(surface, void, -9.0, None, quanta=500, seed=3, medium=slip)
