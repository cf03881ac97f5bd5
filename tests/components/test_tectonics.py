"""Tests of the tectonic sources: bedrock drops under a cover, NormalFault."""

import math

import numpy as np
import pytest
from landlab import FieldError
from landlab import RasterModelGrid
from landlab.components import NormalFault
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal
from paper_tables import FIG19

from landlab_subsidence.components.tectonics import BedrockDrop
from landlab_subsidence.components.tectonics import CoverSubsidence
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import binomial_kernel
from landlab_subsidence.engine import propagate


def covered_grid(shape, spacing=1.0, surface=8.0, bedrock=0.0):
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    grid.add_full("topographic__elevation", surface, at="node")
    grid.add_full("bedrock__elevation", bedrock, at="node")
    return grid


def invariant_holds(grid):
    at = grid.at_node
    z, zb, soil = (
        at["topographic__elevation"],
        at["bedrock__elevation"],
        at["soil__depth"],
    )
    assert_allclose(zb + soil, z, rtol=0, atol=4 * np.spacing(np.abs(z).max()))


def budget_closes(sub):
    b = sub.volume_budget
    total = b["absorbed"] + b["subsided"] + b["outside"] + b["pending"]
    assert total == pytest.approx(b["void"], rel=1e-13, abs=1e-12)


# -- the paper ------------------------------------------------------------------
def test_dropped_block_end_is_fig19():
    grid = covered_grid((7, 12), surface=4.0)
    drop = BedrockDrop(grid, x=(1.5, 30.0), y=(1.5, 4.5), throw=1.0)
    cover = CoverSubsidence(grid, tectonics=[drop], cell_height=1.0)
    cover.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)
    assert_array_equal(w[:, :8] * 256, FIG19)
    invariant_holds(grid)
    budget_closes(cover)
    assert cover.volume_budget["void"] == 30.0  # 3 rows x 10 columns x 1


def test_the_cover_takes_the_medium_as_a_spec():
    # Fig. 19 again, the medium given once
    grid = covered_grid((7, 12), surface=4.0)
    drop = BedrockDrop(grid, x=(1.5, 30.0), y=(1.5, 4.5), throw=1.0)
    cover = CoverSubsidence(grid, tectonics=[drop], medium=MediumSpec(cell_height=1.0))
    cover.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)
    assert_array_equal(w[:, :8] * 256, FIG19)
    assert cover.medium == MediumSpec(cell_height=1.0)


# -- NormalFault ----------------------------------------------------------------
def test_normal_fault_drop_becomes_a_drape_fold():
    """NormalFault lowers bedrock__elevation; the cover sags into a monocline."""
    shape, n = (41, 40), 16
    grid = covered_grid(shape, surface=float(n))
    fault = NormalFault(
        grid,
        faulted_surface="bedrock__elevation",
        fault_trace={"x1": 19.5, "y1": 40.0, "x2": 19.5, "y2": 0.0},
        fault_throw_rate_through_time={"time": [0.0], "rate": [-0.75]},
    )
    assert fault.faulted_nodes.reshape(shape)[20, 20]  # the block east of x=19.5
    assert not fault.faulted_nodes.reshape(shape)[20, 19]
    cover = CoverSubsidence(grid, tectonics=[fault], cell_height=1.0)
    cover.run_one_step(1.0)

    zb = grid.at_node["bedrock__elevation"].reshape(shape)
    dropped = zb < 0.0
    assert_array_equal(zb[dropped], -0.75)
    # the reference: the engine fed directly with the drop at the old bedrock
    reference = propagate(
        np.full(shape, float(n)), np.where(dropped, 0.75, 0.0), 0.0, cell_height=1.0
    )
    w = grid.at_node["topographic__subsidence"].reshape(shape)
    assert_array_equal(w, reference.subsidence)
    # closed form away from the grid's top and bottom: the step convolved with
    # the binomial kernel of 16 migrations (columns 20..38 dropped); the engine
    # may take its FFT path, exact to round-off of the throw
    kernel = binomial_kernel(n)
    step = np.zeros(shape[1])
    step[20:39] = 0.75
    profile = np.convolve(step, kernel)[n // 2 : n // 2 + shape[1]]
    assert_allclose(
        w[n // 2 + 1 : -n // 2 - 1],
        np.tile(profile, (41 - n - 2, 1)),
        rtol=1e-14,
        atol=8 * np.finfo(float).eps * 0.75,
    )
    # a drape fold, not a step: the steepest jump between neighbours is the
    # kernel's peak times the throw, where NormalFault alone gives the throw
    z = grid.at_node["topographic__elevation"].reshape(shape)
    jump = np.abs(np.diff(z[20])).max()
    assert jump == pytest.approx(0.75 * math.comb(16, 8) / 2**16, rel=1e-13)
    assert jump < 0.2 * 0.75
    invariant_holds(grid)
    budget_closes(cover)
    assert cover.volume_budget["void"] == pytest.approx(0.75 * dropped.sum())


def test_normal_fault_over_many_steps_keeps_budget_and_invariant():
    grid = covered_grid((30, 30), spacing=5.0, surface=60.0)
    fault = NormalFault(
        grid,
        faulted_surface="bedrock__elevation",
        fault_trace={"x1": 70.0, "y1": 150.0, "x2": 80.0, "y2": 0.0},
        fault_throw_rate_through_time={"time": [0.0, 10.0], "rate": [-0.2, -0.05]},
        include_boundaries=True,
    )
    cover = CoverSubsidence(grid, tectonics=[fault], cell_height=5.0, time_constant=0.3)
    dropped = 0.0
    for _ in range(20):
        before = grid.at_node["bedrock__elevation"].sum()
        cover.run_one_step(1.0)
        dropped += before - grid.at_node["bedrock__elevation"].sum()
        invariant_holds(grid)
    budget_closes(cover)
    assert cover.volume_budget["void"] == pytest.approx(dropped * 25.0, rel=1e-13)
    # the pending part of the subsidence is still in the (dilated) cover
    soil = grid.at_node["soil__depth"]
    extra = (soil - 60.0).sum() * 25.0
    b = cover.volume_budget
    # (round-off of 900 soil depths of about 60 m, summed: ~1e-13 relative)
    assert extra == pytest.approx(b["pending"] + b["outside"], rel=1e-12)


def test_rising_bedrock_lifts_the_cover_rigidly():
    grid = covered_grid((12, 12), surface=10.0)
    fault = NormalFault(
        grid,
        faulted_surface="bedrock__elevation",
        fault_trace={"x1": 5.5, "y1": 12.0, "x2": 5.5, "y2": 0.0},
        fault_throw_rate_through_time={"time": [0.0], "rate": [0.5]},
    )
    cover = CoverSubsidence(grid, tectonics=[fault], cell_height=1.0)
    for _ in range(3):
        cover.run_one_step(1.0)
    up = fault.faulted_nodes
    z = grid.at_node["topographic__elevation"]
    assert_array_equal(z[up], 11.5)
    assert_array_equal(z[~up], 10.0)
    assert_array_equal(grid.at_node["soil__depth"], 10.0)
    assert_array_equal(grid.at_node["topographic__subsidence"], 0.0)
    assert cover.volume_budget["void"] == 0.0


# -- BedrockDrop ----------------------------------------------------------------
def test_bedrock_drop_volume_and_schedule():
    grid = covered_grid((20, 20), spacing=10.0, surface=100.0)
    poly = [(33, 41), (150, 60), (120, 170)]
    drop = BedrockDrop(grid, polygon=poly, throw=3.0, start=1.0, end=5.0)
    area = 0.5 * abs((150 - 33) * (170 - 41) - (120 - 33) * (60 - 41))
    total = drop.lowering(0.0, 10.0)
    assert total.sum() * 100.0 == pytest.approx(area * 3.0, rel=1e-13)
    parts = [drop.lowering(t, t + 0.5) for t in np.arange(0.0, 10.0, 0.5)]
    assert_allclose(np.sum(parts, axis=0), total, rtol=1e-13)
    zb = grid.at_node["bedrock__elevation"]
    for _ in range(3):
        drop.run_one_step(1.0)
    assert drop.current_time == 3.0
    assert_allclose(-zb, total * 2.0 / 4.0, rtol=1e-14, atol=1e-15)


def test_bedrock_drop_at_a_rate():
    grid = covered_grid((5, 5), surface=10.0)
    drop = BedrockDrop(grid, x=(1.5, 3.5), y=(-1, 5), throw=2.0, start=1.0, rate=0.5)
    assert drop.end == 5.0
    assert drop.lowering(0.0, 2.0).max() == 0.5
    assert drop.lowering(0.0, 10.0).max() == 2.0
    with pytest.raises(ValueError, match="either end or rate"):
        BedrockDrop(grid, x=(1.5, 3.5), y=(-1, 5), end=3.0, rate=1.0)
    with pytest.raises(ValueError, match="rate must be a positive finite number"):
        BedrockDrop(grid, x=(1.5, 3.5), y=(-1, 5), rate=-1.0)


def test_bedrock_drop_at_once():
    grid = covered_grid((5, 5), surface=10.0)
    drop = BedrockDrop(grid, x=(1.5, 3.5), y=(-1, 5), throw=2.0, start=1.0)
    drop.run_one_step(1.0)
    assert_array_equal(grid.at_node["bedrock__elevation"], 0.0)
    drop.run_one_step(1.0)
    assert_array_equal(grid.at_node["bedrock__elevation"].reshape(5, 5)[:, 2:4], -2.0)


# -- coupling rules -------------------------------------------------------------
def test_follow_bedrock_turns_an_earthquake_into_a_void():
    grid = covered_grid((15, 15), surface=8.0)
    fault = NormalFault(
        grid,
        faulted_surface="bedrock__elevation",
        fault_trace={"x1": 7.0, "y1": 15.0, "x2": 7.0, "y2": 0.0},
    )
    cover = CoverSubsidence(grid, cell_height=1.0)
    before = grid.at_node["bedrock__elevation"].copy()
    fault.run_one_earthquake(dz=-1.5)
    cover.follow_bedrock(before)
    cover.run_one_step(1.0)
    assert cover.volume_budget["void"] == pytest.approx(1.5 * fault.faulted_nodes.sum())
    invariant_holds(grid)


def test_other_components_changing_soil_and_bedrock_open_no_void():
    grid = covered_grid((10, 10), surface=5.0)
    cover = CoverSubsidence(grid, cell_height=1.0)
    at = grid.at_node
    for _ in range(3):
        # weathering turns bedrock into soil; erosion lowers the surface
        at["bedrock__elevation"] -= 0.1
        at["soil__depth"] += 0.1
        at["topographic__elevation"] -= 0.05
        cover.run_one_step(1.0)
    assert cover.volume_budget["void"] == 0.0
    assert_allclose(at["soil__depth"], 5.0 + 0.3 - 0.15, rtol=1e-14)
    invariant_holds(grid)


def test_thin_cover_warns():
    grid = covered_grid((9, 9), surface=4.0)
    zb = grid.at_node["bedrock__elevation"]
    zb[grid.x_of_node >= 6] = 3.95  # a bedrock ledge under a thin cover
    drop = BedrockDrop(grid, x=(1.5, 4.5), y=(-1, 9), throw=2.0)
    cover = CoverSubsidence(grid, tectonics=[drop], cell_height=1.0)
    with pytest.warns(RuntimeWarning, match="below bedrock__elevation"):
        cover.run_one_step(1.0)
    invariant_holds(grid)


# -- bad input ------------------------------------------------------------------
def test_cover_requires_bedrock():
    grid = RasterModelGrid((4, 4))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(FieldError, match="bedrock__elevation"):
        CoverSubsidence(grid)
    assert "topographic__subsidence" not in grid.at_node


def test_cover_rejects_bedrock_above_surface():
    grid = covered_grid((4, 4), surface=1.0)
    grid.at_node["bedrock__elevation"][5] = 2.0
    with pytest.raises(ValueError, match="below bedrock__elevation at 1 node"):
        CoverSubsidence(grid)
    assert "soil__depth" not in grid.at_node


def test_cover_rejects_inconsistent_soil():
    grid = covered_grid((4, 4), surface=3.0)
    grid.add_full("soil__depth", 2.0, at="node")
    with pytest.raises(ValueError, match="must equal bedrock__elevation"):
        CoverSubsidence(grid)
    grid.at_node["soil__depth"][:] = 3.0
    CoverSubsidence(grid)


def test_cover_rejects_bad_tectonics_and_dt():
    grid = covered_grid((4, 4))
    with pytest.raises(TypeError, match="tectonics\\[0\\]"):
        CoverSubsidence(grid, tectonics=[3])
    calls = []
    cover = CoverSubsidence(grid, tectonics=[calls.append])
    for dt, error in ((-1.0, ValueError), (math.inf, ValueError), ("1", TypeError)):
        with pytest.raises(error, match="dt"):
            cover.run_one_step(dt)
    assert calls == []
    cover.run_one_step(2.0)
    assert calls == [2.0]


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"x": (0, 1)}, ValueError, "give a polygon, or x and y of a rectangle"),
        ({"y": (0, 1)}, ValueError, "give a polygon, or x and y of a rectangle"),
        ({"x": (0, 1), "y": None}, ValueError, "give a polygon, or x and y"),
        (
            {"x": (0, 1), "y": (0, 1), "polygon": [(0, 0), (1, 0), (0, 1)]},
            ValueError,
            "not both",
        ),
        (
            {"x": (0, 1), "y": (0, 1), "throw": 0.0},
            ValueError,
            "throw must be a positive finite number",
        ),
        (
            {"x": (0, 1), "y": (0, 1), "throw": -1.0},
            ValueError,
            "throw must be a positive finite number",
        ),
        ({"x": (0, 1), "y": (0, 1), "start": 2.0, "end": 1.0}, ValueError, "after"),
        ({"x": (0, 1), "y": (0, 1), "throw": "1"}, TypeError, "throw"),
    ],
)
def test_bedrock_drop_rejects_bad_parameters(kwargs, error, match):
    grid = covered_grid((4, 4))
    with pytest.raises(error, match=match):
        BedrockDrop(grid, **kwargs)


def test_bedrock_drop_defaults_to_the_eastern_half():
    """Built from a grid alone, the east of a fault through the middle drops."""
    grid = covered_grid((10, 10), spacing=10.0)
    drop = BedrockDrop(grid)
    assert_array_equal(
        drop.polygon, [[45.0, -5.0], [95.0, -5.0], [95.0, 95.0], [45.0, 95.0]]
    )
    assert (drop.throw, drop.start, drop.end) == (1.0, 0.0, 0.0)
    east = grid.x_of_node > 45.0
    assert_array_equal(drop.lowering(0.0, 1.0), np.where(east, 1.0, 0.0))
    # the other defaults combine with it
    later = BedrockDrop(grid, throw=2.0, start=1.0, rate=0.5)
    assert_array_equal(later.polygon, drop.polygon)
    assert later.end == 5.0
    assert_array_equal(later.lowering(0.0, 10.0), np.where(east, 2.0, 0.0))
    # the volume is half the grid's cells times the throw
    drop.run_one_step(1.0)
    zb = grid.at_node["bedrock__elevation"]
    assert -zb.sum() * 100.0 == pytest.approx(50 * 100.0)


def test_bedrock_drop_default_block_under_a_cover():
    grid = covered_grid((9, 10), surface=6.0)
    cover = CoverSubsidence(grid, tectonics=[BedrockDrop(grid)], cell_height=1.0)
    cover.run_one_step(1.0)
    assert cover.volume_budget["void"] == pytest.approx(45.0)
    budget_closes(cover)
    invariant_holds(grid)


def test_bedrock_drop_requires_bedrock_field():
    grid = RasterModelGrid((4, 4))
    with pytest.raises(FieldError, match="bedrock__elevation"):
        BedrockDrop(grid, x=(0, 1), y=(0, 1))


def test_follow_bedrock_rejects_bad_previous():
    grid = covered_grid((4, 4))
    cover = CoverSubsidence(grid)
    z = grid.at_node["topographic__elevation"].copy()
    with pytest.raises(ValueError, match="one value per node"):
        cover.follow_bedrock(np.zeros(3))
    with pytest.raises(ValueError, match="previous has .*non-finite"):
        cover.follow_bedrock(np.full(16, np.nan))
    assert_array_equal(grid.at_node["topographic__elevation"], z)
