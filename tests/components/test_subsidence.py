"""Tests of the FiniteCellSubsidence Landlab component."""

import math

import numpy as np
import pytest
from landlab import HexModelGrid
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence import MediumSpec
from landlab_subsidence.engine import propagate

OUTPUTS = (
    "topographic__subsidence",
    "topographic__subsidence_increment",
    "topographic__horizontal_displacement_x",
    "topographic__horizontal_displacement_y",
)


def make_grid(shape=(9, 9), spacing=1.0, z=0.0):
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    grid.add_full("topographic__elevation", z, at="node")
    return grid


def budget_closes(sub, rel=1e-13):
    b = sub.volume_budget
    total = b["absorbed"] + b["subsided"] + b["outside"] + b["nodata"] + b["pending"]
    assert total == pytest.approx(b["void"] + b["slipped"], rel=rel, abs=1e-12)


def test_output_fields_created_at_construction():
    grid = make_grid()
    FiniteCellSubsidence(grid)
    for name in OUTPUTS:
        assert name in grid.at_node
        assert_array_equal(grid.at_node[name], 0.0)
    assert "void__opening_rate" not in grid.at_node


def test_unit_void_matches_fig17_and_lowers_topography():
    grid = make_grid((5, 5), z=50.0)
    sub = FiniteCellSubsidence(grid, cell_height=2.0)
    void = grid.zeros(at="node")
    void[12] = 1.0
    sub.add_void(void, 42.0)  # 8 m = 4 plates down
    sub.run_one_step(1.0)
    fig17 = np.outer([1, 4, 6, 4, 1], [1, 4, 6, 4, 1]) / 256.0
    w = grid.at_node["topographic__subsidence"].reshape(5, 5)
    assert_array_equal(w, fig17)
    assert_array_equal(
        grid.at_node["topographic__elevation"].reshape(5, 5), 50.0 - fig17
    )
    assert_array_equal(
        grid.at_node["topographic__subsidence_increment"].reshape(5, 5), fig17
    )
    assert sub.volume_budget["subsided"] == 1.0
    budget_closes(sub)


def test_boundary_nodes_subside_too():
    grid = make_grid((5, 5))
    sub = FiniteCellSubsidence(grid)
    sub.add_void(1.0, -2.0)
    sub.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"]
    assert np.all(w[grid.boundary_nodes] > 0.0)
    # everywhere covered by void, the far side of the edge is not: the corner
    # loses to the outside three quarters of a cell's spread at two plates
    assert w.reshape(5, 5)[0, 0] == pytest.approx(9.0 / 16.0, abs=1e-15)
    budget_closes(sub)


def test_subsidence_factor_scales_and_absorbs():
    results = {}
    for q in (1.0, 0.6):
        grid = make_grid((15, 15), spacing=10.0, z=100.0)
        sub = FiniteCellSubsidence(grid, cell_height=5.0, subsidence_factor=q)
        t = grid.zeros(at="node")
        t[grid.core_nodes] = 2.0
        sub.add_void(t, 40.0)
        sub.run_one_step(1.0)
        results[q] = grid.at_node["topographic__subsidence"].copy()
        b = sub.volume_budget
        assert b["absorbed"] == pytest.approx((1 - q) * b["void"], rel=1e-15)
        budget_closes(sub)
    assert_allclose(results[0.6], 0.6 * results[1.0], rtol=1e-15)


def test_time_function_and_pending():
    c, dt = 0.3, 2.0
    grid = make_grid((11, 11))
    sub = FiniteCellSubsidence(grid, time_constant=c)
    sub.add_void(np.where(grid.x_of_node == 5, 1.0, 0.0), -6.0)
    final = propagate(
        np.zeros((11, 11)),
        np.where(grid.x_of_node == 5, 1.0, 0.0).reshape(11, 11),
        -6.0,
        1.0,
    ).subsidence.reshape(-1)
    for step in range(1, 6):
        sub.run_one_step(dt)
        w = grid.at_node["topographic__subsidence"]
        expected = final * (1.0 - math.exp(-c * dt * step))
        assert_allclose(w, expected, rtol=1e-13, atol=1e-16)
        assert_allclose(
            sub.pending_subsidence, final - expected, rtol=1e-12, atol=1e-16
        )
        budget_closes(sub)
    inc = grid.at_node["topographic__subsidence_increment"]
    assert_allclose(
        inc,
        final * math.exp(-c * dt * 4) * (1 - math.exp(-c * dt)),
        rtol=1e-12,
        atol=1e-17,
    )
    assert sub.volume_budget["pending"] > 0.0


def test_time_function_step_splitting_is_consistent():
    # Knothe's law is exact over any partition of time: two half steps equal
    # one full step.
    def run(steps):
        grid = make_grid((7, 7))
        sub = FiniteCellSubsidence(grid, time_constant=0.7)
        sub.add_void(1.0, -4.0)
        for dt in steps:
            sub.run_one_step(dt)
        return grid.at_node["topographic__subsidence"].copy()

    assert_allclose(run([1.0, 1.0]), run([2.0]), rtol=1e-14)


def test_voids_of_two_steps_with_different_pending_regions_add_up():
    # Two voids opened in different steps under Knothe's time function, in
    # other rows and columns, so that the rows and the columns of their
    # pending regions differ: the pending movement is kept over the union of
    # both, and every step shows the sum of each void's run alone. Under the
    # "nearest" rule a lowering of a few hundredths of a plate leaves every
    # plate index as it was, so the second void climbs the same lattice
    # whether or not the first has lowered the surface: the sum is exact.
    shape, spacing, c, dt = (14, 17), 2.0, 0.4, 1.5
    first = (3, 4, -4.0, 0.05)  # (row, column, roof, thickness)
    second = (9, 12, -6.0, 0.03)

    def run(opened):
        grid = make_grid(shape, spacing=spacing)
        sub = FiniteCellSubsidence(
            grid, cell_height=1.0, time_constant=c, surface_rule="nearest"
        )
        history = []
        for step in range(5):
            for row, col, roof, t in opened.get(step, ()):
                void = grid.zeros(at="node")
                void[row * shape[1] + col] = t
                sub.add_void(void, roof)
            sub.run_one_step(dt)
            history.append(
                (
                    np.stack([grid.at_node[name].copy() for name in OUTPUTS]),
                    sub.get_state()["pending_region"],
                    sub.volume_budget,
                )
            )
        return history

    alone_first = run({0: [first]})
    alone_second = run({2: [second]})
    both = run({0: [first], 2: [second]})
    region_first, region_second = alone_first[-1][1], alone_second[-1][1]
    # [row0, row1, col0, col1]: neither region holds the other in either axis
    assert region_first[1] < region_second[1] and region_first[0] < region_second[0]
    assert region_first[3] < region_second[3] and region_first[2] < region_second[2]
    assert_array_equal(
        both[-1][1],
        [region_first[0], region_second[1], region_first[2], region_second[3]],
    )
    for step, (a, b, ab) in enumerate(
        zip(alone_first, alone_second, both, strict=True)
    ):
        fields, region, budget = ab
        if step < 2:
            assert_array_equal(fields, a[0])
        else:
            # the increment too: both voids' shares of this step
            assert_allclose(fields, a[0] + b[0], rtol=1e-13, atol=1e-17)
        void = budget["void"]
        opened = 0.05 + (step >= 2) * 0.03
        assert void == pytest.approx(opened * spacing**2, rel=1e-15)
        # void = subsided in the grid + left the grid + what the lag still holds
        assert budget["subsided"] + budget["outside"] + budget["pending"] == (
            pytest.approx(void, rel=1e-14)
        )
        assert budget["pending"] == pytest.approx(
            a[2]["pending"] + b[2]["pending"], rel=1e-13
        )
        assert budget["pending"] > 0.0


def test_volume_leaving_the_grid_under_the_time_function():
    # A void by the grid's edge: what leaves the grid appears under Knothe's
    # time function like what subsides on it, 1 - exp(-c t) of the final
    # outside volume by time t, and the rest is pending.
    shape, spacing, c, dt = (9, 10), 3.0, 0.35, 0.8
    void = np.zeros(shape)
    void[4, 1] = 0.5
    void[5, 1] = 0.25
    grid = make_grid(shape, spacing=spacing, z=5.0)
    sub = FiniteCellSubsidence(grid, cell_height=1.5, time_constant=c)
    sub.add_void(void.reshape(-1), -7.0)
    final = propagate(np.full(shape, 5.0), void, -7.0, 1.5, spacing=spacing)
    assert final.outside_volume > 0.1 * final.void_volume
    for step in range(1, 6):
        sub.run_one_step(dt)
        shown = -math.expm1(-c * dt * step)
        budget = sub.volume_budget
        assert budget["void"] == final.void_volume
        assert budget["outside"] == pytest.approx(
            final.outside_volume * shown, rel=1e-13
        )
        assert budget["subsided"] == pytest.approx(
            (final.void_volume - final.outside_volume) * shown, rel=1e-13
        )
        assert budget["pending"] == pytest.approx(
            final.void_volume * (1.0 - shown), rel=1e-13
        )
        budget_closes(sub)


def test_opening_rate_fields():
    grid = make_grid((9, 9), z=20.0)
    rate = grid.add_zeros("void__opening_rate", at="node")
    grid.add_full("void__roof_elevation", 10.0, at="node")
    rate[40] = 0.5
    sub = FiniteCellSubsidence(grid)
    sub.run_one_step(2.0)
    sub.run_one_step(2.0)
    assert sub.volume_budget["void"] == pytest.approx(2.0, rel=1e-15)
    # against the same voids opened directly, step by step (each meets the
    # surface the one before left)
    other = make_grid((9, 9), z=20.0)
    direct = FiniteCellSubsidence(other)
    t = other.zeros(at="node")
    t[40] = 1.0
    for _ in range(2):
        direct.add_void(t, 10.0)
        direct.run_one_step(2.0)
    assert_allclose(
        grid.at_node["topographic__subsidence"],
        other.at_node["topographic__subsidence"],
        rtol=1e-12,
        atol=1e-17,
    )
    # the inputs are read, never written
    assert rate[40] == 0.5 and np.count_nonzero(rate) == 1


def test_new_void_sees_the_current_surface():
    # Erode between steps: the second void meets the lowered surface.
    grid = make_grid((9, 9), z=10.0)
    sub = FiniteCellSubsidence(grid)
    z = grid.at_node["topographic__elevation"]
    z[:] -= 4.0  # another component removed 4 m everywhere
    t = grid.zeros(at="node")
    t[40] = 1.0
    sub.add_void(t, 2.0)  # now 4 plates down, not 8
    sub.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"].reshape(9, 9)
    assert w[4, 4] == 36.0 / 256.0


def test_queued_roof_above_lowered_surface_opens_at_surface():
    grid = make_grid((5, 5), z=10.0)
    sub = FiniteCellSubsidence(grid)
    t = grid.zeros(at="node")
    t[12] = 1.0
    sub.add_void(t, 9.0)
    grid.at_node["topographic__elevation"][:] = 8.0
    sub.run_one_step(1.0)
    assert grid.at_node["topographic__subsidence"][12] == 1.0


def test_budget_closes_with_rugged_topography_and_many_voids():
    rng = np.random.default_rng(11)
    grid = make_grid((30, 40), spacing=5.0)
    z = grid.at_node["topographic__elevation"]
    z[:] = 300.0 + 40.0 * np.sin(grid.x_of_node / 30.0) + rng.uniform(0, 4, z.size)
    sub = FiniteCellSubsidence(
        grid, cell_height=2.0, subsidence_factor=0.8, time_constant=0.2
    )
    for k in range(6):
        t = np.where(rng.uniform(size=z.size) > 0.8, rng.uniform(0, 2, z.size), 0.0)
        sub.add_void(t, 100.0 + 20 * k + 0.3 * grid.y_of_node)
        sub.run_one_step(1.5)
        budget_closes(sub)
        z[:] -= 0.01  # a little erosion between steps
    assert sub.volume_budget["outside"] > 0.0


def test_matches_engine_and_keeps_displacements():
    grid = make_grid((12, 14), spacing=2.0)
    sub = FiniteCellSubsidence(grid, cell_height=1.5)
    t = np.zeros(grid.number_of_nodes)
    t[50:54] = 1.0
    sub.add_void(t, -15.0)
    sub.run_one_step(1.0)
    moved = propagate(np.zeros(grid.shape), t.reshape(grid.shape), -15.0, 1.5, 2.0)
    assert_allclose(
        grid.at_node["topographic__horizontal_displacement_x"],
        moved.displacement_x.reshape(-1),
        rtol=0,
        atol=1e-16,
    )
    assert_allclose(
        grid.at_node["topographic__horizontal_displacement_y"],
        moved.displacement_y.reshape(-1),
        rtol=0,
        atol=1e-16,
    )


def test_field_names_for_void_inputs():
    grid = make_grid((5, 5))
    grid.add_full("seam_thickness", 0.5, at="node")
    sub = FiniteCellSubsidence(grid)
    sub.add_void("seam_thickness", -3.0)
    sub.run_one_step(1.0)
    assert sub.volume_budget["void"] == pytest.approx(12.5)


# -- bad input ---------------------------------------------------------------------
def test_rejects_non_raster_grid():
    grid = HexModelGrid((3, 3))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(TypeError, match="grid must be a landlab RasterModelGrid"):
        FiniteCellSubsidence(grid)


def test_rejects_unequal_spacing():
    grid = RasterModelGrid((4, 4), xy_spacing=(1.0, 2.0))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(ValueError, match="equal spacing"):
        FiniteCellSubsidence(grid)


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"cell_height": 0.0}, ValueError, "cell_height"),
        ({"cell_height": -1.0}, ValueError, "cell_height"),
        ({"cell_height": math.nan}, ValueError, "cell_height"),
        ({"cell_height": math.inf}, ValueError, "cell_height"),
        ({"cell_height": "1"}, TypeError, "cell_height"),
        ({"subsidence_factor": 0.0}, ValueError, "subsidence_factor"),
        ({"subsidence_factor": 1.2}, ValueError, "subsidence_factor"),
        ({"subsidence_factor": math.nan}, ValueError, "subsidence_factor"),
        ({"time_constant": 0.0}, ValueError, "time_constant"),
        ({"time_constant": -0.1}, ValueError, "time_constant"),
        ({"time_constant": math.nan}, ValueError, "time_constant"),
        ({"time_constant": True}, TypeError, "time_constant"),
    ],
)
def test_rejects_bad_parameters(kwargs, error, match):
    with pytest.raises(error, match=match):
        FiniteCellSubsidence(make_grid(), **kwargs)


def test_rejects_non_finite_topography():
    grid = make_grid()
    grid.at_node["topographic__elevation"][3] = np.nan
    with pytest.raises(ValueError, match="topographic__elevation.*non-finite"):
        FiniteCellSubsidence(grid)


def loaded():
    """A component with a void already applied and one queued."""
    grid = make_grid((9, 9), z=10.0)
    sub = FiniteCellSubsidence(grid, time_constant=0.5)
    sub.add_void(0.2, 4.0)
    sub.run_one_step(1.0)
    sub.add_void(np.where(grid.x_of_node > 4, 0.3, 0.0), 2.0)
    return grid, sub


def snapshot(grid, sub):
    fields = {name: grid.at_node[name].copy() for name in grid.at_node}
    return fields, sub.volume_budget, len(sub._queue)


def assert_unchanged(grid, sub, before):
    fields, budget, queued = before
    for name, values in fields.items():
        assert_array_equal(grid.at_node[name], values)
    assert sub.volume_budget == budget
    assert len(sub._queue) == queued


@pytest.mark.parametrize(
    "thickness, roof, error, match",
    [
        (np.nan, 2.0, ValueError, "thickness.*non-finite"),
        (np.inf, 2.0, ValueError, "thickness.*non-finite"),
        (1.0, np.nan, ValueError, "roof_elevation.*non-finite"),
        (-0.1, 2.0, ValueError, "thickness must not be negative"),
        (1.0, 10.5, ValueError, "roof_elevation lies above the land surface"),
        (np.ones(80), 2.0, ValueError, "thickness must be a scalar or an array"),
        (1.0, np.ones(82), ValueError, "roof_elevation must be a scalar or an array"),
        (1.0, "no_such_field", ValueError, "roof_elevation: no field"),
        ("abc", 2.0, ValueError, "thickness: no field"),
        (np.array(["a"] * 81), 2.0, TypeError, "thickness must be real"),
    ],
)
def test_add_void_rejects_bad_input_and_keeps_state(thickness, roof, error, match):
    grid, sub = loaded()
    before = snapshot(grid, sub)
    with pytest.raises(error, match=match):
        sub.add_void(thickness, roof)
    assert_unchanged(grid, sub, before)
    sub.run_one_step(1.0)  # what was queued before is still there
    assert sub.volume_budget["void"] == pytest.approx(0.2 * 81 + 0.3 * 36)


@pytest.mark.parametrize(
    "dt, error",
    [
        (-1.0, ValueError),
        (math.nan, ValueError),
        (math.inf, ValueError),
        ("1", TypeError),
    ],
)
def test_run_one_step_rejects_bad_dt(dt, error):
    grid, sub = loaded()
    before = snapshot(grid, sub)
    with pytest.raises(error, match="dt"):
        sub.run_one_step(dt)
    assert_unchanged(grid, sub, before)


@pytest.mark.parametrize(
    "field, value, match",
    [
        ("topographic__elevation", np.nan, "topographic__elevation.*non-finite"),
        ("void__opening_rate", np.nan, "void__opening_rate.*non-finite"),
        ("void__opening_rate", -1.0, "void__opening_rate must not be negative"),
        ("void__roof_elevation", np.inf, "void__roof_elevation.*non-finite"),
        ("void__roof_elevation", 50.0, "void__roof_elevation lies above"),
    ],
)
def test_run_one_step_rejects_bad_fields_and_keeps_state(field, value, match):
    grid, sub = loaded()
    grid.add_full("void__opening_rate", 0.01, at="node")
    grid.add_full("void__roof_elevation", 3.0, at="node")
    grid.at_node[field][7] = value
    before = snapshot(grid, sub)
    with pytest.raises(ValueError, match=match):
        sub.run_one_step(1.0)
    assert_unchanged(grid, sub, before)


def test_opening_rate_without_roof_is_an_error():
    grid, sub = loaded()
    grid.add_full("void__opening_rate", 0.01, at="node")
    before = snapshot(grid, sub)
    with pytest.raises(ValueError, match="void__roof_elevation field is required"):
        sub.run_one_step(1.0)
    assert_unchanged(grid, sub, before)


# --------------------------------------------------------------------------
# deformation indices as output fields, sections of the medium
# --------------------------------------------------------------------------
INDEX_NAMES = (
    "topographic__tilt",
    "topographic__curvature",
    "topographic__horizontal_strain",
    "subsidence__damage_category",
)


def test_indices_are_not_kept_by_default():
    grid = make_grid()
    sub = FiniteCellSubsidence(grid)
    sub.add_void(1.0, -4.0)
    sub.run_one_step(1.0)
    assert not any(name in grid.at_node for name in INDEX_NAMES)


def test_kept_indices_follow_the_cumulative_fields():
    from landlab_subsidence.analysis.deformation import deformation_fields

    grid = make_grid((15, 15), spacing=10.0, z=100.0)
    sub = FiniteCellSubsidence(
        grid, cell_height=5.0, time_constant=0.5, keep_indices=True
    )
    for name in INDEX_NAMES:
        assert_array_equal(grid.at_node[name], 0)
    assert grid.at_node["subsidence__damage_category"].dtype == np.int8
    assert grid.at_node.units["topographic__curvature"] == "1/m"
    t = grid.zeros(at="node")
    t[(np.abs(grid.x_of_node - 70) <= 20) & (np.abs(grid.y_of_node - 70) <= 20)] = 2.0
    sub.add_void(t, 60.0)
    for _ in range(3):
        sub.run_one_step(1.0)
        expected = deformation_fields(grid)
        for name in INDEX_NAMES:
            assert_array_equal(grid.at_node[name], expected[name])
    assert grid.at_node["subsidence__damage_category"].max() > 0


def test_keep_indices_must_be_a_bool_and_nothing_is_created_first():
    grid = make_grid()
    with pytest.raises(TypeError, match="keep_indices must be True or False"):
        FiniteCellSubsidence(grid, keep_indices="yes")
    assert "topographic__subsidence" not in grid.at_node


def test_section_method_uses_the_current_surface_and_the_factor():
    from landlab_subsidence.datasets.section import vertical_section

    grid = make_grid((9, 11), spacing=4.0, z=30.0)
    z = grid.at_node["topographic__elevation"]
    z[:] += 0.3 * grid.x_of_node
    sub = FiniteCellSubsidence(grid, cell_height=2.0, subsidence_factor=0.8)
    void = np.where(np.abs(grid.x_of_node - 20) <= 4, 1.0, 0.0)
    ds = sub.section(void, 14.0, row=4)
    plain = vertical_section(
        z.reshape(grid.shape), void.reshape(grid.shape), 14.0, 2.0, 4.0, row=4
    )
    assert_allclose(ds["vertical_displacement"], 0.8 * plain["vertical_displacement"])
    assert_allclose(
        ds["horizontal_displacement"], 0.8 * plain["horizontal_displacement"]
    )
    assert_array_equal(ds["surface_elevation"], plain["surface_elevation"])
    assert ds["vertical_displacement"].attrs["units"] == "m"
    # the component's state is untouched
    assert_array_equal(grid.at_node["topographic__subsidence"], 0.0)
    assert sub.volume_budget["void"] == 0.0
    sub.run_one_step(1.0)
    assert sub.volume_budget["void"] == 0.0


def test_line_section_method_matches_the_step_it_would_take():
    grid = make_grid((11, 11), spacing=5.0, z=40.0)
    sub = FiniteCellSubsidence(grid, cell_height=2.5, subsidence_factor=0.5)
    void = grid.zeros(at="node")
    void[(np.abs(grid.x_of_node - 25) <= 5) & (np.abs(grid.y_of_node - 25) <= 5)] = 1.0
    ds = sub.line_section(void, 30.0, (0.0, 25.0), (50.0, 25.0), num=11)
    sub.add_void(void, 30.0)
    sub.run_one_step(1.0)
    row = np.s_[55:66]
    assert_allclose(
        ds["surface_subsidence"],
        grid.at_node["topographic__subsidence"][row],
        atol=1e-15,
    )
    assert_allclose(
        ds["surface_horizontal_displacement"],
        grid.at_node["topographic__horizontal_displacement_x"][row],
        atol=1e-15,
    )


def test_section_methods_check_the_void():
    grid = make_grid((5, 5), z=10.0)
    sub = FiniteCellSubsidence(grid)
    with pytest.raises(ValueError, match="thickness must not be negative"):
        sub.section(-1.0, 0.0, row=2)
    with pytest.raises(ValueError, match="roof_elevation lies above the land surface"):
        sub.section(1.0, 11.0, row=2)
    with pytest.raises(ValueError, match="thickness: no field 'gap'"):
        sub.line_section("gap", 0.0, (0, 0), (4, 4))
    with pytest.raises(ValueError, match="exactly one of row and column"):
        sub.section(1.0, 0.0)


def test_surface_rule_is_passed_to_the_engine():
    rng = np.random.default_rng(5)
    shape = (20, 24)
    z0 = 50.0 + 0.3 * np.arange(shape[1]) + rng.uniform(0, 2, shape)
    t = np.zeros(shape)
    t[6:14, 8:16] = 1.0
    results = {}
    for rule in ("nearest", "linear"):
        grid = make_grid(shape, z=0.0)
        grid.at_node["topographic__elevation"][:] = z0.reshape(-1)
        sub = FiniteCellSubsidence(grid, surface_rule=rule)
        assert sub.surface_rule == rule
        sub.add_void(t.reshape(-1), 30.0)
        sub.run_one_step(1.0)
        budget_closes(sub)
        moved = propagate(z0, t, 30.0, 1.0, surface_rule=rule)
        assert_allclose(
            grid.at_node["topographic__subsidence"],
            moved.subsidence.reshape(-1),
            rtol=0,
            atol=1e-15,
        )
        results[rule] = grid.at_node["topographic__subsidence"].copy()
    assert np.abs(results["linear"] - results["nearest"]).max() > 0.01


def test_rejects_unknown_surface_rule():
    message = "surface_rule must be 'continuum', 'nearest' or 'linear'"
    with pytest.raises(ValueError, match=message):
        FiniteCellSubsidence(make_grid(), surface_rule="smooth")


def test_sections_follow_the_components_surface_rule():
    # the line section's surface vectors are the component's own numbers
    rng = np.random.default_rng(8)
    shape = (12, 14)
    z0 = 30.0 + 0.4 * np.arange(shape[1]) + rng.uniform(0, 1.5, shape)
    t = np.zeros(shape)
    t[4:8, 5:9] = 1.0
    for rule in ("nearest", "linear"):
        grid = make_grid(shape)
        grid.at_node["topographic__elevation"][:] = z0.reshape(-1)
        sub = FiniteCellSubsidence(grid, surface_rule=rule)
        ds = sub.line_section(t.reshape(-1), 10.0, (0.0, 6.0), (13.0, 6.0), num=14)
        moved = propagate(z0, t, 10.0, 1.0, surface_rule=rule)
        assert_allclose(
            ds["surface_subsidence"].values, moved.subsidence[6], rtol=0, atol=1e-14
        )


def test_volume_budget_holds_plain_floats():
    grid = make_grid((9, 9), spacing=2.0)
    sub = FiniteCellSubsidence(grid, time_constant=0.5)
    sub.add_void(1.0, -4.0)
    sub.run_one_step(1.0)
    budget = sub.volume_budget
    assert set(budget) == {
        "void",
        "slipped",
        "absorbed",
        "subsided",
        "outside",
        "nodata",
        "pending",
    }
    assert all(type(value) is float for value in budget.values())
    assert repr(budget["void"]) == "324.0"


# -- no-data nodes ------------------------------------------------------------
NODATA = -9999.0


def strip_grids(time_constant=None):
    """A DEM sloping in y with no-data in its three western columns, and the
    same DEM with those columns filled from column 3 (the nearest valid node
    of each, unique: no ties)."""
    shape = (12, 14)
    filled = make_grid(shape, spacing=10.0)
    z = filled.at_node["topographic__elevation"]
    z[:] = 200.0 + 0.3 * filled.y_of_node + 0.05 * filled.x_of_node
    z2 = z.reshape(shape)
    z2[:, :3] = z2[:, 3:4]
    holes = make_grid(shape, spacing=10.0)
    zh = holes.at_node["topographic__elevation"]
    zh[:] = z
    zh.reshape(shape)[:, :3] = NODATA
    kwargs = dict(cell_height=10.0, subsidence_factor=0.9, time_constant=time_constant)
    return (
        (filled, FiniteCellSubsidence(filled, **kwargs)),
        (holes, FiniteCellSubsidence(holes, nodata_value=NODATA, **kwargs)),
    )


@pytest.mark.parametrize("time_constant", [None, 0.5])
def test_nodata_nodes_see_the_nearest_valid_surface(time_constant):
    (filled, ref), (holes, sub) = strip_grids(time_constant)
    void = np.zeros(filled.number_of_nodes)
    # a void reaching under the no-data columns
    void.reshape(filled.shape)[4:8, 1:7] = 2.0
    for s in (ref, sub):
        s.add_void(void, roof_elevation=120.0)
        for _ in range(3):
            s.run_one_step(1.0)
    nodata = holes.x_of_node < 30.0
    assert_array_equal(sub.nodata_nodes, nodata)
    # the lattice saw the same surface: the same movement, bit for bit
    for name in OUTPUTS:
        assert_array_equal(holes.at_node[name], filled.at_node[name])
    zh = holes.at_node["topographic__elevation"]
    assert_array_equal(zh[nodata], NODATA)
    assert_array_equal(zh[~nodata], filled.at_node["topographic__elevation"][~nodata])
    # what fell at the no-data nodes is counted apart from the valid area
    w = holes.at_node["topographic__subsidence"]
    b, r = sub.volume_budget, ref.volume_budget
    area = 100.0
    assert b["nodata"] > 0.0
    assert b["nodata"] == pytest.approx(w[nodata].sum() * area, rel=1e-12)
    assert b["subsided"] == pytest.approx(w[~nodata].sum() * area, rel=1e-12)
    assert b["subsided"] + b["nodata"] == pytest.approx(r["subsided"], rel=1e-13)
    assert b["void"] == r["void"] == pytest.approx(2.0 * 24 * area, rel=1e-15)
    budget_closes(sub)


def test_nodata_void_roof_is_checked_against_the_continued_surface():
    _, (holes, sub) = strip_grids()
    void = np.zeros(holes.number_of_nodes)
    void[holes.x_of_node == 0.0] = 1.0
    # the surface there is column 3's, at least 200 m; NODATA would refuse any roof
    sub.add_void(void, roof_elevation=150.0)
    sub.run_one_step(1.0)
    assert sub.volume_budget["void"] == pytest.approx(1200.0, rel=1e-15)
    with pytest.raises(ValueError, match="roof_elevation lies above the land surface"):
        sub.add_void(void, roof_elevation=300.0)


def test_nodata_value_errors():
    grid = make_grid((3, 3), z=NODATA)
    with pytest.raises(ValueError, match=r"nodata_value \(-9999.0\) at every node"):
        FiniteCellSubsidence(grid, nodata_value=NODATA)
    with pytest.raises(TypeError, match="nodata_value"):
        FiniteCellSubsidence(make_grid((3, 3)), nodata_value="none")
    # a value no node holds: every node is valid
    sub = FiniteCellSubsidence(make_grid((3, 3)), nodata_value=NODATA)
    assert not sub.nodata_nodes.any()


# -- the horizontal coefficient: U = b r grad(W) --------------------------------
def strip_profiles(horizontal_coefficient, depth=300.0, tan_beta=2.0, m=2.0):
    """A supercritical strip 300 m down on flat ground, tan(beta) matched there:
    (x, W, U, strain) along the middle row, and Knothe's r."""
    from landlab_subsidence.analysis.deformation import deformation_fields
    from landlab_subsidence.calibrate import cell_height_for_tan_beta

    spacing = 10.0
    grid = RasterModelGrid((301, 161), xy_spacing=spacing)
    grid.add_zeros("topographic__elevation", at="node")
    x = grid.x_of_node
    void = np.where((x >= 200.0) & (x <= 1400.0), m, 0.0)
    b = cell_height_for_tan_beta(tan_beta, depth, spacing)
    sub = FiniteCellSubsidence(
        grid, cell_height=b, horizontal_coefficient=horizontal_coefficient
    )
    sub.add_void(void, -depth)
    sub.run_one_step(1.0)
    at = grid.at_node
    fields = deformation_fields(grid)
    row = np.s_[150]
    shaped = [
        v.reshape(grid.shape)[row]
        for v in (
            x,
            at["topographic__subsidence"],
            at["topographic__horizontal_displacement_x"],
            fields["topographic__horizontal_strain"],
        )
    ]
    return (*shaped, depth / tan_beta)


@pytest.mark.parametrize("coefficient", [0.2, 0.32])
def test_horizontal_coefficient_gives_the_pims_displacement(coefficient):
    from scipy.special import erf

    x, w, u, strain, r = strip_profiles(coefficient)
    w0 = 2.0
    root = math.sqrt(math.pi)
    # Knothe's trough and the PIM's U = b r dW/dx, in closed form; the void's
    # nodes cover cells from 195 to 1405 m
    x1, x2 = 195.0, 1405.0
    dw = (w0 / r) * (np.exp(-math.pi * ((x - x1) / r) ** 2)
                     - np.exp(-math.pi * ((x - x2) / r) ** 2))  # fmt: skip
    knothe = 0.5 * w0 * (erf(root * (x - x1) / r) - erf(root * (x - x2) / r))
    assert np.abs(w - knothe).max() <= 0.01 * w0
    u_max = coefficient * w0
    # the surface moves towards the trough: +x on its -x flank
    assert np.abs(u).max() == pytest.approx(u_max, rel=0.03)
    assert np.abs(u - coefficient * r * dw).max() <= 0.03 * u_max
    # the largest horizontal strain, 1.52 b W0 / r
    largest = np.abs(strain).max()
    assert largest == pytest.approx(
        math.sqrt(2 * math.pi) * math.exp(-0.5) * coefficient * w0 / r, rel=0.06
    )


def test_the_mediums_own_coefficient_is_a_quarter_of_the_fields():
    # without a coefficient the flux-vector rule: b = 1 / (2 pi tan(beta))
    x, w, u, strain, r = strip_profiles(None)
    assert np.abs(u).max() == pytest.approx(2.0 / (2 * math.pi * 2.0), rel=0.03)


def test_horizontal_coefficient_is_checked():
    grid = RasterModelGrid((4, 4))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(ValueError, match="horizontal_coefficient"):
        FiniteCellSubsidence(grid, horizontal_coefficient=-0.3)


# -- inclined seams: the cavity drifts cot(theta) per unit of height -------------
@pytest.mark.parametrize("direction", [0.0, 30.0, 90.0, 225.0])
def test_the_trough_lies_h_cot_theta_down_dip(direction):
    from landlab_subsidence.sources import Panel
    from landlab_subsidence.sources import Seam

    spacing, theta = 10.0, 80.0
    grid = RasterModelGrid((121, 121), xy_spacing=spacing)
    grid.add_zeros("topographic__elevation", at="node")
    seam = Seam.inclined(-300.0, dip=15.0, dip_direction=direction, thickness=2.0,
                         x=600.0, y=600.0)  # fmt: skip
    void = Panel(seam, x=(500.0, 700.0), y=(520.0, 680.0)).total(grid)
    sub = FiniteCellSubsidence(grid, cell_height=5.0, propagation_angle=theta,
                               propagation_direction=direction)  # fmt: skip
    sub.add_void(void.thickness, void.roof_elevation)
    sub.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"]
    budget = sub.volume_budget
    assert budget["subsided"] + budget["outside"] == pytest.approx(
        budget["void"], rel=1e-13
    )
    t = void.thickness
    x, y = grid.x_of_node, grid.y_of_node
    shift = -void.roof_elevation / math.tan(math.radians(theta))
    ux, uy = math.cos(math.radians(direction)), math.sin(math.radians(direction))
    want = np.array([(t * (x + shift * ux)).sum(), (t * (y + shift * uy)).sum()])
    got = np.array([(w * x).sum(), (w * y).sum()]) / w.sum()
    assert np.hypot(*(got - want / t.sum())) <= 0.5 * spacing
    # and it moved: 53 m at 300 m, more than five cells
    still = np.array([(t * x).sum(), (t * y).sum()]) / t.sum()
    assert np.hypot(*(got - still)) > 5 * spacing


def test_the_drifted_trough_is_the_shifted_closed_form():
    # a strip 300 m down under flat ground, tan(beta) = 2 matched there,
    # theta = 75 degrees towards +x: Knothe's profile moved by H cot(theta)
    from scipy.special import erf

    from landlab_subsidence.calibrate import cell_height_for_tan_beta

    spacing, depth, theta, m = 10.0, 300.0, 75.0, 2.0
    grid = RasterModelGrid((301, 161), xy_spacing=spacing)
    grid.add_zeros("topographic__elevation", at="node")
    x = grid.x_of_node
    void = np.where((x >= 400.0) & (x <= 1000.0), m, 0.0)
    b = cell_height_for_tan_beta(2.0, depth, spacing)
    sub = FiniteCellSubsidence(grid, cell_height=b, propagation_angle=theta)
    sub.add_void(void, -depth)
    sub.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)[150]
    xs = x.reshape(grid.shape)[150]
    r, s = depth / 2.0, depth / math.tan(math.radians(theta))
    x1, x2 = 395.0 + s, 1005.0 + s
    root = math.sqrt(math.pi)
    knothe = 0.5 * m * (erf(root * (xs - x1) / r) - erf(root * (xs - x2) / r))
    assert np.abs(w - knothe).max() <= 0.01 * m


def test_propagation_angle_is_checked_before_anything_changes():
    grid = RasterModelGrid((4, 4))
    grid.add_zeros("topographic__elevation", at="node")
    for angle in (0.0, 95.0, float("nan")):
        with pytest.raises(ValueError, match="propagation_angle"):
            FiniteCellSubsidence(grid, propagation_angle=angle)
    assert "topographic__subsidence" not in grid.at_node


@pytest.mark.parametrize("plates", [{"cell_height": 4.0}, {"tan_beta": 1.8}])
def test_sections_see_the_drift_and_the_coefficient_the_step_applies(plates):
    grid = RasterModelGrid((41, 61), xy_spacing=10.0)
    y, x = grid.y_of_node, grid.x_of_node
    grid.add_field("topographic__elevation", 5.0 * np.sin(x / 70.0), at="node")
    void = np.where((abs(x - 250.0) < 40.0) & (abs(y - 200.0) < 30.0), 1.5, 0.0)
    kw = {"horizontal_coefficient": 0.3, "propagation_angle": 70.0,
          "propagation_direction": 20.0, **plates}  # fmt: skip
    sub = FiniteCellSubsidence(grid, **kw)
    ds = sub.line_section(void, -120.0, (0.0, 200.0), (600.0, 200.0), num=61)
    sub.add_void(void, -120.0)
    sub.run_one_step(1.0)
    row = np.s_[20]
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)[row]
    ux = grid.at_node["topographic__horizontal_displacement_x"].reshape(grid.shape)
    peak = w.max()
    assert_allclose(ds["surface_subsidence"].values, w, rtol=0, atol=1e-12 * peak)
    assert_allclose(ds["surface_horizontal_displacement"].values, ux[row], rtol=0,
                    atol=1e-12 * peak)  # fmt: skip


@pytest.mark.parametrize(
    "roof, cell_height, shown",
    [
        # beyond physics first (20 km), then beyond the lattice's plates
        (
            -1e300,
            1.0,
            "the depth of a void below the top of the land surface must "
            "be at most 20000",
        ),
        (-5.0, 1e-300, "a void lies .* plates"),
    ],  # fmt: skip
)
def test_a_void_too_deep_for_the_lattice_is_refused_and_not_queued(
    roof, cell_height, shown
):
    grid = RasterModelGrid((5, 5))
    grid.add_zeros("topographic__elevation", at="node")
    sub = FiniteCellSubsidence(grid, cell_height=cell_height)
    void = grid.zeros(at="node")
    void[12] = 1.0
    with pytest.raises(ValueError, match=f"roof_elevation: {shown}"):
        sub.add_void(void, roof)
    # nothing was queued: the component carries on
    sub.run_one_step(1.0)
    assert sub.volume_budget["void"] == 0.0
    sub.add_void(void, -2.0 * cell_height)
    sub.run_one_step(1.0)
    assert sub.volume_budget["void"] == 1.0


# -- Knothe at every depth: plates that thin with depth --------------------------
@pytest.mark.parametrize("depth", [150.0, 300.0, 600.0])
def test_one_tan_beta_gives_knothes_trough_at_every_depth(depth):
    # strip panels under flat ground: W0/2 [erf(sqrt(pi)(x - x1)/r) - erf(...)]
    # with r = H / tan(beta), within 1 % of W0, the same tan(beta) for all;
    # the strip runs along y 3 r beyond the middle row either way, where
    # Knothe's influence is below 1e-12
    from scipy.special import erf

    spacing, tan_beta, m = 10.0, 2.0, 2.0
    r = depth / tan_beta
    grid = RasterModelGrid((2 * int(3 * r / spacing) + 1, int(8 * r / spacing) + 41),
                           xy_spacing=spacing)  # fmt: skip
    grid.add_zeros("topographic__elevation", at="node")
    x = grid.x_of_node
    void = np.where(abs(x - x.max() / 2) <= 1.5 * r, m, 0.0)
    sub = FiniteCellSubsidence(grid, tan_beta=tan_beta)
    sub.add_void(void, -depth)
    sub.run_one_step(1.0)
    middle = grid.shape[0] // 2
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)[middle]
    xs = x.reshape(grid.shape)[middle]
    mined = xs[void.reshape(grid.shape)[middle] > 0]
    x1, x2 = mined.min() - spacing / 2, mined.max() + spacing / 2
    root = math.sqrt(math.pi)
    knothe = 0.5 * m * (erf(root * (xs - x1) / r) - erf(root * (xs - x2) / r))
    assert np.abs(w - knothe).max() <= 0.01 * m
    assert sub.cell_height is None and sub.tan_beta == tan_beta


def test_tan_beta_or_cell_height_not_both():
    grid = RasterModelGrid((4, 4))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(ValueError, match="either cell_height or tan_beta"):
        FiniteCellSubsidence(grid, cell_height=5.0, tan_beta=2.0)
    with pytest.raises(ValueError, match="tan_beta"):
        FiniteCellSubsidence(grid, tan_beta=-1.0)
    assert FiniteCellSubsidence(grid).cell_height == 1.0


def test_slope_slip_is_in_the_budget_and_the_steps():
    # sloping ground slides: its lowering is the budget's "slipped", and the
    # budget closes over steps under Knothe's time function, bulking and
    # graded plates alike
    grid = RasterModelGrid((30, 40), xy_spacing=10.0)
    grid.add_field("topographic__elevation", 300.0 + 0.25 * grid.x_of_node, at="node")
    sub = FiniteCellSubsidence(grid, tan_beta=2.0, subsidence_factor=0.8,
                               time_constant=0.7, horizontal_coefficient=0.3,
                               slope_slip_coefficient=0.5)  # fmt: skip
    assert sub.slope_slip_coefficient == 0.5
    panel = (abs(grid.x_of_node - 200) < 60) & (abs(grid.y_of_node - 150) < 50)
    sub.add_void(np.where(panel, 2.0, 0.0), 150.0)
    for _ in range(4):
        sub.run_one_step(1.0)
        budget_closes(sub, rel=1e-12)
    assert sub.volume_budget["slipped"] > 0.0
    # the slip lowers by tan(phi) = 0.25 times its horizontal part, 0.25 times
    # the subsidence: 1/16 of W on top of W, away from the grid's edges
    plain = make_grid((30, 40), 10.0)
    plain.at_node["topographic__elevation"][:] = 300.0 + 0.25 * plain.x_of_node
    ref = FiniteCellSubsidence(
        plain, tan_beta=2.0, subsidence_factor=0.8, time_constant=0.7
    )
    ref.add_void(np.where(panel, 2.0, 0.0), 150.0)
    for _ in range(4):
        ref.run_one_step(1.0)
    inner = grid.core_nodes
    w = grid.at_node["topographic__subsidence"][inner]
    w0 = plain.at_node["topographic__subsidence"][inner]
    assert_allclose(w, w0 * (1.0 + 0.5 * 0.25**2), rtol=1e-12, atol=1e-15)


def test_slope_slip_is_checked_before_any_state():
    grid = make_grid()
    with pytest.raises(ValueError, match="slope_slip_coefficient must be a positive"):
        FiniteCellSubsidence(grid, slope_slip_coefficient=-1.0)
    assert "topographic__subsidence" not in grid.at_node


# --------------------------------------------------------------------------
# the medium given once (MediumSpec)
# --------------------------------------------------------------------------
def hilly_grid(shape=(30, 34), far=0.0):
    grid = RasterModelGrid(shape, xy_spacing=10.0)
    x, y = grid.x_of_node, grid.y_of_node
    z = 200.0 + 6.0 * np.sin(x / 70.0) * np.cos(y / 90.0)
    z = z + np.where(x > 300.0, far, 0.0)
    grid.add_field("topographic__elevation", z, at="node")
    return grid


def panel(grid):
    void = np.zeros(grid.number_of_nodes)
    void[
        (np.abs(grid.x_of_node - 120.0) < 25) & (np.abs(grid.y_of_node - 150) < 40)
    ] = 2.0
    return void


@pytest.mark.parametrize(
    "options",
    [{"cell_height": 5.0}, {"tan_beta": 2.0, "horizontal_coefficient": 0.3},
     {"cell_height": 5.0, "surface_rule": "linear", "propagation_angle": 80.0,
      "slope_slip_coefficient": 0.5}],
)  # fmt: skip
def test_the_component_takes_the_medium_as_a_spec(options):
    results = []
    for kw in (options, {"medium": MediumSpec(**options)}):
        grid = hilly_grid()
        sub = FiniteCellSubsidence(grid, **kw)
        sub.add_void(panel(grid), 150.0)
        sub.run_one_step(1.0)
        results.append(grid.at_node["topographic__subsidence"].copy())
        assert sub.medium == MediumSpec(**options)
        assert sub.cell_height == options.get("cell_height")
        assert sub.surface_rule == options.get("surface_rule", "continuum")
    assert_array_equal(results[0], results[1])


def test_the_medium_and_its_parameters_both_are_refused_before_any_field():
    grid = hilly_grid()
    with pytest.raises(TypeError, match=r"not both \(got cell_height=5.0"):
        FiniteCellSubsidence(grid, cell_height=5.0, medium=MediumSpec(cell_height=5.0))
    assert "topographic__subsidence" not in grid.at_node


def test_with_a_datum_far_ground_leaves_the_trough_step_after_step():
    # two landscapes that differ beyond the panel's reach (a 40 m plateau
    # east of x = 300 m): with the same datum the troughs near the panel
    # agree to round-off in every step, while the surface sinks under them
    spec = MediumSpec(tan_beta=2.0, top=260.0, band_floor=150.0)
    subs = []
    for far in (0.0, 40.0):
        grid = hilly_grid(far=far)
        sub = FiniteCellSubsidence(grid, medium=spec)
        subs.append((grid, sub))
    near = subs[0][0].x_of_node < 230.0
    for step in range(3):
        for grid, sub in subs:
            sub.add_void(panel(grid) * (step + 1) / 3.0, 150.0 - 10.0 * step)
            sub.run_one_step(1.0)
        a, b = (g.at_node["topographic__subsidence"] for g, _ in subs)
        assert a.max() > 0.5
        assert np.abs(a - b)[near].max() <= 1e-12 * a.max()
        budget_closes(subs[1][1])


def test_a_datum_that_does_not_hold_the_surface_is_refused_before_any_change():
    grid = hilly_grid()
    with pytest.raises(ValueError, match="band_floor must lie at or below"):
        FiniteCellSubsidence(grid, medium=MediumSpec(cell_height=5.0, band_floor=199.0))
    assert "topographic__subsidence" not in grid.at_node
    # and a surface eroded below it since: the step refuses, nothing moves
    sub = FiniteCellSubsidence(
        grid, medium=MediumSpec(cell_height=5.0, band_floor=190.0)
    )
    sub.add_void(panel(grid), 150.0)
    grid.at_node["topographic__elevation"][0] = 185.0
    before = grid.at_node["topographic__elevation"].copy()
    with pytest.raises(ValueError, match="band_floor must lie at or below"):
        sub.run_one_step(1.0)
    assert_array_equal(grid.at_node["topographic__elevation"], before)
    assert_array_equal(grid.at_node["topographic__subsidence"], 0.0)
