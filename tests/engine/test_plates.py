"""Tests of the medium inside the lattice, plate by plate."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import propagate
from landlab_subsidence.engine.lattice import down_share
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


def test_plate_coordinates_on_a_non_square_grid():
    """Every plate's cells sit on the grid's nodes or between them, in x and y."""
    shape, a, b = (5, 9), 2.5, 0.5
    x0, y0 = 100.0, -40.0
    void = np.zeros(shape)
    void[1, 6] = 1.0
    stack = list(plates(np.zeros(shape), void, -4 * b, b, a, xy_of_lower_left=(x0, y0)))
    x_nodes = x0 + a * np.arange(shape[1])
    y_nodes = y0 + a * np.arange(shape[0])
    for plate in stack:
        assert plate.passed.shape == (plate.y.size, plate.x.size)
        assert plate.surface_level.shape == plate.passed.shape
        assert_array_equal(np.diff(plate.x), a)
        assert_array_equal(np.diff(plate.y), a)
        if plate.corner_centred:
            # one more cell than node-centred rows and columns, half a cell out
            x_nodes_here, y_nodes_here = plate.x[:-1] + a / 2, plate.y[:-1] + a / 2
        else:
            x_nodes_here, y_nodes_here = plate.x, plate.y
        # the same halo on every side: the grid's nodes in the middle
        halo = (x_nodes_here.size - shape[1]) // 2
        assert x_nodes_here.size == shape[1] + 2 * halo
        assert y_nodes_here.size == shape[0] + 2 * halo
        assert_array_equal(x_nodes_here[halo : halo + shape[1]], x_nodes)
        assert_array_equal(y_nodes_here[halo : halo + shape[0]], y_nodes)
    # the void sits at its node; the cavity stays centred over it
    for plate in (stack[0], stack[-1]):
        i, j = np.unravel_index(np.argmax(plate.passed), plate.passed.shape)
        assert (plate.x[j], plate.y[i]) == (x_nodes[6], y_nodes[1])
    assert stack[0].passed.sum() == 1.0


def _captured_at_nodes(stack, shape):
    """What every plate captures, summed over plates, at the grid's nodes."""
    node = corner = 0.0
    for plate in stack:
        caught = plate.captured_fraction * plate.passed
        if plate.corner_centred:
            corner = corner + caught
        else:
            node = node + caught
    if np.ndim(corner):
        node = node + down_share(corner)
    halo = (node.shape[1] - shape[1]) // 2
    return node, node[halo : halo + shape[0], halo : halo + shape[1]]


@pytest.mark.parametrize(
    ("node", "roof"),
    [
        ((4, 8), -6.0),  # under the terrace, in the band's first plate
        ((4, 9), -7.0),  # shared between the plates under and at it
        ((4, 10), -5.75),  # shared between the band's first and second plates
        ((2, 7), -8.0),  # a whole lattice climb below it
        ((5, 2), -4.0),  # under the high ground, inside the band
        ((3, 3), -6.0),  # at the band's start, where nothing captures yet
    ],
)
def test_plates_capture_what_propagate_gives_around_the_band_start(node, roof):
    """Summed over plates, the cavity each cell captures is the engine's trough.

    Under the continuum rule over a terrace at -5.5 plates, the relief band
    starts at plate -6, where the terrace's cells (capture level -5.5) already
    keep half of what arrives.
    """
    shape = (9, 12)
    surface = np.zeros(shape)
    surface[:, 6:] = -5.5
    assert Medium.over(surface, 1.0).band_start == -6
    void = np.zeros(shape)
    void[node] = 1.0
    stack = list(plates(surface, void, roof, 1.0))
    assert stack[0].index <= -6
    window, grid = _captured_at_nodes(stack, shape)
    moved = propagate(surface, void, roof, 1.0)
    assert_allclose(grid, moved.subsidence, rtol=1e-13, atol=1e-16)
    # all of the void is captured somewhere, on the grid or beyond it
    assert window.sum() == pytest.approx(1.0, rel=1e-14)
    assert grid.sum() + moved.outside_volume == pytest.approx(1.0, rel=1e-14)
    start = next(p for p in stack if p.index == -6)
    caught = start.captured_fraction * start.passed
    if node[1] >= 6:
        # the terrace's cells capture in the band's first plate
        assert caught.sum() > 0.1
