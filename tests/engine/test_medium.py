"""The medium: decided once per land surface, its voids shared between plates."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine.lattice import cell_mean_levels


def test_shares_put_the_mean_number_of_migrations_at_the_roof():
    rng = np.random.default_rng(5)
    top, b = 12.3, 0.7
    n = 4000
    roof = top - b * rng.uniform(0.0, 40.0, n)
    surface = np.full((1, n), top)
    medium = Medium(b, 1.0, "nearest", top)
    shares = medium.shares(Voids(np.arange(n), roof, np.ones(n)), surface)
    assert np.all(shares.plate % 2 == 0)
    assert np.all(np.diff(shares.plate) >= 0)
    # each void's thickness is kept, and its mean plate is its roof's
    assert_allclose(np.bincount(shares.col, shares.thickness), 1.0, rtol=0, atol=1e-15)
    mean = np.bincount(shares.col, shares.thickness * shares.plate)
    assert_allclose(mean, (roof - top) / b, rtol=0, atol=1e-12)
    # two even plates next to each other at most
    for k in range(0, n, 97):
        plates = shares.plate[shares.col == k]
        assert plates.size in (1, 2) and np.ptp(plates) in (0, 2)


def test_a_roof_on_an_even_plate_is_wholly_in_it():
    medium = Medium(0.1, 1.0, "nearest", 0.0)
    # -0.4 / 0.1 is 4 plates only to round-off
    shares = medium.shares(Voids([0, 1], [-0.4, -0.3], [1.0, 1.0]), np.zeros((1, 2)))
    assert_array_equal(shares.plate, [-4, -4, -2])
    assert_array_equal(shares.thickness, [1.0, 0.5, 0.5])


def test_a_roof_above_the_surface_opens_at_the_surface():
    medium = Medium(1.0, 1.0, "linear", 0.0)
    surface = np.array([[-3.0]])
    shares = medium.shares(Voids([0], [5.0], [2.0]), surface)
    assert_array_equal(shares.plate, [-4, -2])
    assert_array_equal(shares.thickness, [1.0, 1.0])


def test_band_start_is_under_the_lowest_cell_mean_anywhere():
    rng = np.random.default_rng(2)
    for _ in range(50):
        z = rng.normal(0.0, 3.0, (7, 9))
        b = rng.uniform(0.3, 2.0)
        medium = Medium.over(z, b)
        lowest = cell_mean_levels(np.pad(z, 2, mode="edge"), z.max(), b).min()
        assert medium.band_start % 2 == 0
        assert medium.band_start <= lowest - 0.5 < medium.band_start + 2
        assert medium.top == z.max()


def test_over_flat_ground_the_lattice_alone():
    for rule in ("continuum", "nearest", "linear"):
        medium = Medium.over(np.full((4, 4), 7.0), 1.0, surface_rule=rule)
        assert medium.band_start is None
        assert medium.rule == ("nearest" if rule == "continuum" else rule)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"cell_height": 0.0}, "cell_height"),
        ({"spacing": -1.0}, "spacing"),
        ({"surface_rule": "cubic"}, "surface_rule"),
        ({"band_start": -3}, "band_start"),
        ({"surface_rule": "nearest", "band_start": -4}, "band_start"),
    ],
)
def test_bad_medium_is_refused_naming_the_parameter(kwargs, match):
    args = {"cell_height": 1.0, "spacing": 1.0, "surface_rule": "continuum", "top": 0.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        Medium(**args)


def test_voids_must_have_one_value_each():
    with pytest.raises(ValueError, match="one value per void"):
        Voids([0, 1], [-1.0], [1.0, 1.0])
    assert len(Voids([0, 1], [-1.0, -2.0], [1.0, 0.0])) == 1
