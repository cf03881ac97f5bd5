"""Tests of the exact cell coverage of polygons."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence.sources.geometry import as_polygon
from landlab_subsidence.sources.geometry import cell_cover
from landlab_subsidence.sources.geometry import clip_half_plane
from landlab_subsidence.sources.geometry import polygon_area
from landlab_subsidence.sources.geometry import polygon_fractions
from landlab_subsidence.sources.geometry import rectangle


def supersampled(grid, polygon, k=400):
    """Coverage by counting k x k sample points per cell (the slow reference)."""
    from matplotlib.path import Path

    path = Path(polygon)
    offsets = (np.arange(k) + 0.5) / k - 0.5
    ox, oy = np.meshgrid(offsets * grid.dx, offsets * grid.dy)
    out = np.zeros(grid.number_of_nodes)
    for node in range(grid.number_of_nodes):
        pts = np.c_[
            grid.x_of_node[node] + ox.ravel(), grid.y_of_node[node] + oy.ravel()
        ]
        out[node] = path.contains_points(pts).mean()
    return out


def test_aligned_rectangle_is_exact():
    grid = RasterModelGrid((6, 7), xy_spacing=10.0)
    f = polygon_fractions(grid, rectangle((15.0, 45.0), (5.0, 25.0)))
    expected = np.zeros(grid.shape)
    expected[1:3, 2:5] = 1.0
    assert_array_equal(f.reshape(grid.shape), expected)


def test_rectangle_partial_cells():
    grid = RasterModelGrid((3, 4))
    f = polygon_fractions(grid, rectangle((0.25, 2.0), (-0.5, 0.75)))
    expected = np.zeros((3, 4))
    expected[0, :3] = [0.25, 1.0, 0.5]
    expected[1, :3] = [0.25 * 0.25, 0.25, 0.5 * 0.25]
    assert_allclose(f.reshape(3, 4), expected, rtol=0, atol=1e-15)


def test_general_path_equals_box_path():
    # the same rectangle as five vertices (one mid-edge) takes the general path
    grid = RasterModelGrid((30, 40), xy_spacing=3.0, xy_of_lower_left=(7.0, -2.0))
    box = rectangle((20.3, 90.7), (10.2, 60.9))
    five = np.vstack([box[:2], [[90.7, 30.0]], box[2:]])
    assert_allclose(cell_cover(grid, five), cell_cover(grid, box), rtol=0, atol=1e-13)


@pytest.mark.parametrize("angle", [0.3, 1.0, math.pi / 4])
def test_rotated_square_area_and_range(angle):
    grid = RasterModelGrid((40, 40), xy_spacing=2.0)
    corners = [
        (
            40 + 25 * math.cos(angle + k * math.pi / 2),
            40 + 25 * math.sin(angle + k * math.pi / 2),
        )
        for k in range(4)
    ]
    f = polygon_fractions(grid, corners)
    assert f.min() >= 0.0 and f.max() <= 1.0
    assert f.sum() * 4.0 == pytest.approx(2 * 25**2, rel=1e-13)


def test_star_matches_supersampling():
    grid = RasterModelGrid((8, 8), xy_spacing=1.0)
    t = np.linspace(0, 2 * np.pi, 11)[:-1]
    r = np.where(np.arange(10) % 2, 1.2, 3.1)
    star = np.c_[3.6 + r * np.cos(t), 3.4 + r * np.sin(t)]
    f = polygon_fractions(grid, star)
    # sampling 400 x 400 points per cell resolves an edge to 1/400 of a cell
    assert_allclose(f, supersampled(grid, star), rtol=0, atol=2.5e-3)
    assert f.sum() == pytest.approx(polygon_area(star), rel=1e-13)


def test_polygon_beyond_grid_counts_only_the_part_over_it():
    grid = RasterModelGrid((5, 5), xy_spacing=1.0)
    f = polygon_fractions(grid, [(-10, -10), (2.0, -10), (2.0, 10), (-10, 10)])
    # cells span x in [-0.5, 4.5]: covered from -0.5 to 2.0 over all rows
    assert f.sum() == pytest.approx(2.5 * 5)
    assert_array_equal(f.reshape(5, 5)[:, 3:], 0.0)


def test_polygon_outside_grid_is_zero():
    grid = RasterModelGrid((4, 4))
    assert_array_equal(polygon_fractions(grid, rectangle((10, 20), (10, 20))), 0.0)


def test_orientation_does_not_matter():
    grid = RasterModelGrid((6, 6))
    tri = [(0.2, 0.1), (4.3, 1.0), (1.1, 3.9)]
    # the same numbers, summed in another order: equal to round-off
    assert_allclose(
        polygon_fractions(grid, tri),
        polygon_fractions(grid, tri[::-1]),
        rtol=0,
        atol=1e-14,
    )


def test_clip_half_plane_splits_area():
    poly = as_polygon([(0, 0), (4, 0), (4, 2), (2, 5), (0, 2)])
    u = np.array([math.cos(0.4), math.sin(0.4)])
    for offset in (0.5, 2.0, 3.7):
        a = polygon_area(clip_half_plane(poly, u, offset))
        b = polygon_area(clip_half_plane(poly, -u, -offset))
        assert a + b == pytest.approx(polygon_area(poly), rel=1e-14)
    assert len(clip_half_plane(poly, u, -10.0)) == 0
    assert_array_equal(clip_half_plane(poly, u, 100.0), poly)


def test_cell_cover_of_empty_polygon_is_zero():
    grid = RasterModelGrid((3, 3))
    assert_array_equal(cell_cover(grid, np.zeros((0, 2))), 0.0)


@pytest.mark.parametrize(
    "vertices, match",
    [
        ([(0, 0), (1, 1)], "three or more"),
        ([(0, 0), (1, 0), (np.nan, 1)], "non-finite"),
        ([(0, 0), (1, 0), (2, 0)], "zero area"),
        ([(0, 0), (2, 2), (2, 0), (0, 2)], "edges cross"),
        ("abc", "pairs"),
    ],
)
def test_as_polygon_rejects_bad_input(vertices, match):
    with pytest.raises(ValueError, match=match):
        as_polygon(vertices)


def test_closing_vertex_is_dropped():
    assert len(as_polygon([(0, 0), (1, 0), (1, 1), (0, 0)])) == 3


@pytest.mark.parametrize("pair", [(1, 1), (2, 1), (0, np.inf), (1,)])
def test_rectangle_rejects_bad_interval(pair):
    with pytest.raises(ValueError, match="x must be"):
        rectangle(pair, (0, 1))


def test_cover_on_a_grid_of_tiny_cells_far_from_the_polygon():
    # the polygon lies 1e310 cells away: the indices overflow before clipping
    grid = RasterModelGrid((3, 4), xy_spacing=1e-308)
    cover = cell_cover(grid, rectangle((500.0, 600.0), (100.0, 200.0)))
    assert cover.shape == (12,) and not cover.any()
