"""Subsidence coupled with Landlab's flow routing, erosion and diffusion.

The loop the README documents: a longwall panel is mined under a gently
sloping surface while FlowAccumulator (with DepressionFinderAndRouter),
FastscapeEroder or StreamPowerEroder and LinearDiffuser act on the same
``topographic__elevation``.
"""

import numpy as np
import pytest
from landlab import RasterModelGrid
from landlab.components import FastscapeEroder
from landlab.components import FlowAccumulator
from landlab.components import LinearDiffuser
from landlab.components import StreamPowerEroder

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence import Longwall
from landlab_subsidence import Schedule
from landlab_subsidence import Seam

FLOODED = 3  # Landlab's flood_status_code of a node in a lake


def sloping_grid():
    grid = RasterModelGrid((40, 60), xy_spacing=10.0)
    # a plane falling 1 % to the west edge, the only open one
    z = 100.0 + 0.01 * grid.x_of_node + 0.002 * grid.y_of_node
    grid.add_field("topographic__elevation", z, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)
    return grid


def panel_nodes(grid, x, y):
    return (
        (grid.x_of_node > x[0])
        & (grid.x_of_node < x[1])
        & (grid.y_of_node > y[0])
        & (grid.y_of_node < y[1])
    )


@pytest.mark.parametrize("eroder", [FastscapeEroder, StreamPowerEroder])
def test_mined_trough_becomes_a_lake_while_the_surface_erodes(eroder):
    grid = sloping_grid()
    z = grid.at_node["topographic__elevation"]
    z0 = z.copy()
    x, y = (200.0, 400.0), (130.0, 260.0)
    sub = FiniteCellSubsidence(
        grid, cell_height=10.0, subsidence_factor=0.9, time_constant=0.2
    )
    schedule = Schedule(
        [
            Longwall(
                Seam(roof_elevation=0.0, thickness=2.0),
                x=x,
                y=y,
                advance_rate=4.0,
                start=5.0,
            )
        ]
    )
    flow = FlowAccumulator(
        grid, flow_director="D8", depression_finder="DepressionFinderAndRouter"
    )
    fluvial = eroder(grid, K_sp=2e-4, m_sp=0.5, n_sp=1.0, erode_flooded_nodes=False)
    diffusion = LinearDiffuser(grid, linear_diffusivity=0.05)

    dt, steps = 1.0, 120
    for k in range(steps):
        schedule.add_voids(sub, k * dt, (k + 1) * dt)
        sub.run_one_step(dt)
        flow.run_one_step()
        fluvial.run_one_step(dt)
        diffusion.run_one_step(dt)

    # the whole panel was mined and the budget closes to round-off
    b = sub.volume_budget
    assert b["void"] == pytest.approx(200.0 * 130.0 * 2.0, rel=1e-12)
    total = b["absorbed"] + b["subsided"] + b["outside"] + b["pending"]
    assert total == pytest.approx(b["void"], rel=1e-13)

    # the flow router sees the trough as a closed depression: a lake over the
    # panel, none elsewhere on the plane
    over = panel_nodes(grid, x, y)
    depth = grid.at_node["depression__depth"]
    lake = grid.at_node["flood_status_code"] == FLOODED
    centre = grid.find_nearest_node((300.0, 195.0))
    assert lake[centre] and depth[centre] > 0.1
    # deepest on the downhill side, where the trough's rim holds the water
    assert depth[over].max() > 0.5
    assert lake[over].mean() > 0.5
    far = grid.x_of_node > 500.0
    assert not lake[far].any()

    # erosion and diffusion changed the surface too: it is not the initial
    # surface lowered by the subsidence alone
    w = grid.at_node["topographic__subsidence"]
    other = z - (z0 - w)
    assert np.abs(other).max() > 0.05
    # and the subsidence field still records only the subsidence
    assert w.sum() * 100.0 == pytest.approx(b["subsided"], rel=1e-13)
