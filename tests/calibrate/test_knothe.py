"""The lattice against Knothe's radius of influence, on the component's own troughs."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.calibrate import cell_height_for_influence_radius
from landlab_subsidence.calibrate import cell_height_for_tan_beta
from landlab_subsidence.calibrate import influence_radius
from landlab_subsidence.calibrate import tan_beta

SPACING = 10.0


def point_void_variance(depth, cell_height, surface=0.0, size=101):
    """Per-axis variance of the trough of a point void, from the component."""
    grid = RasterModelGrid((size, size), xy_spacing=SPACING)
    grid.add_full("topographic__elevation", surface, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=cell_height)
    middle = size * size // 2
    void = grid.zeros(at="node")
    void[middle] = 1.0
    sub.add_void(void, roof_elevation=surface - depth)
    sub.run_one_step(1.0)
    # the whole trough is on the grid (what is outside is round-off)
    assert abs(sub.volume_budget["outside"]) < 1e-12
    w = grid.at_node["topographic__subsidence"]
    dx = grid.x_of_node - grid.x_of_node[middle]
    dy = grid.y_of_node - grid.y_of_node[middle]
    return (w * dx**2).sum() / w.sum(), (w * dy**2).sum() / w.sum()


@pytest.mark.parametrize("plates, surface", [(40, 0.0), (64, 350.0), (2, -20.0)])
def test_the_trough_has_knothes_variance_at_an_exact_lattice_depth(plates, surface):
    # depth from the roof up to the flat surface, an even number of plates:
    # the component's trough has R**2 / (2 pi) per axis, to round-off
    cell_height = 5.0
    depth = plates * cell_height
    radius = influence_radius(cell_height, depth, SPACING)
    assert cell_height_for_influence_radius(radius, depth, SPACING) == pytest.approx(
        cell_height, rel=1e-15
    )
    for variance in point_void_variance(depth, cell_height, surface):
        assert variance == pytest.approx(radius**2 / (2 * math.pi), rel=1e-13)


@pytest.mark.parametrize("ratio", [39.0, 40.4, 40.5, 40.6, 41.0, 41.5, 38.6])
def test_between_lattice_depths_the_component_spreads_as_depth_over_b(ratio):
    # a roof between the node-centred plates is shared between the two
    # around it: the trough's variance is a**2 depth / (4 b) at every depth
    cell_height = 5.0
    depth = ratio * cell_height
    for variance in point_void_variance(depth, cell_height):
        assert variance == pytest.approx(ratio * SPACING**2 / 4, rel=1e-13)


def test_the_closed_forms():
    # b = pi a**2 H / (2 R**2) and tan(beta) = H / R
    assert cell_height_for_influence_radius(100.0, 200.0, 10.0) == math.pi
    assert cell_height_for_tan_beta(2.0, 200.0, 10.0) == math.pi
    b = cell_height_for_tan_beta(1.7, 420.0, 7.5)
    assert tan_beta(b, 420.0, 7.5) == pytest.approx(1.7, rel=1e-15)
    assert influence_radius(b, 420.0, 7.5) == pytest.approx(420.0 / 1.7, rel=1e-15)


def test_the_match_holds_only_at_its_depth():
    # the lattice's radius grows as the square root of depth, Knothe's as depth
    b = cell_height_for_tan_beta(2.0, 200.0, 10.0)
    assert influence_radius(b, 800.0, 10.0) == pytest.approx(2 * 100.0, rel=1e-15)
    assert tan_beta(b, 800.0, 10.0) == pytest.approx(4.0, rel=1e-15)
    # and so the component's own troughs: 4x the depth, 4x the variance
    near, far = point_void_variance(40.0, 5.0), point_void_variance(160.0, 5.0)
    assert np.allclose(np.array(far) / np.array(near), 4.0, rtol=1e-13, atol=0)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: cell_height_for_influence_radius(0.0, 200.0, 10.0), "radius"),
        (lambda: cell_height_for_influence_radius(100.0, -1.0, 10.0), "depth"),
        (lambda: influence_radius(5.0, 200.0, float("nan")), "spacing"),
        (lambda: influence_radius(-5.0, 200.0, 10.0), "cell_height"),
        (lambda: cell_height_for_tan_beta(0.0, 200.0, 10.0), "tan_beta"),
    ],
)
def test_bad_numbers_are_named(call, name):
    with pytest.raises(ValueError, match=f"^{name} must be a positive finite number"):
        call()
