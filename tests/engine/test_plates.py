"""Tests of the medium inside the lattice, plate by plate."""

import numpy as np
import pytest

from landlab_subsidence.engine.plates import plates


def test_flux_vector_rule_in_3d_plate_by_plate():
    """Every cell E of every plate against its four cells below, by coordinates."""
    a, b = 2.0, 0.5  # a / 8b = 1/2: the numbers stay exact
    void = np.zeros((5, 5))
    void[2, 2] = 1.0
    void[1, 3] = 0.5
    stack = list(plates(np.zeros((5, 5)), void, -6 * b, b, spacing=a))
    assert [p.index for p in stack] == list(range(-6, 1))
    for lower, upper in zip(stack[:-1], stack[1:], strict=True):
        sent = np.where(lower.captured, 0.0, lower.passed)
        for i, y in enumerate(upper.y):
            for j, x in enumerate(upper.x):
                rows = np.flatnonzero(np.abs(lower.y - y) == a / 2)
                cols = np.flatnonzero(np.abs(lower.x - x) == a / 2)
                p = sent[np.ix_(rows, cols)]
                east = lower.x[cols] > x
                north = lower.y[rows] > y
                ux = a / (8 * b) * (p[:, east].sum() - p[:, ~east].sum())
                uy = a / (8 * b) * (p[north].sum() - p[~north].sum())
                assert upper.displacement_x[i, j] == ux
                assert upper.displacement_y[i, j] == uy
                # the vertical component is what passed: a quarter of each
                assert upper.passed[i, j] == p.sum() / 4


def test_every_plate_carries_the_whole_void_on_a_flat_surface():
    void = np.zeros((7, 9))
    void[3, 4], void[2, 5] = 1.0, 0.75
    for plate in plates(np.full((7, 9), 5.0), void, -3.0, 0.25, spacing=3.0):
        assert plate.passed.sum() == pytest.approx(1.75, rel=1e-14)
