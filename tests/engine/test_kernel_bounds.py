"""Memory-safe kernels (issue 29, item 4): no compiled kernel indexes outside
its arrays for any input the package's checks let through.

``make test`` runs this file a second time with ``NUMBA_BOUNDSCHECK=1`` (in a
numba cache folder of its own), where a kernel that indexes outside an array
raises IndexError instead of reading or writing memory that is not its own.
The cases come from ``tests/bounds_support.py``, as do those of
``benchmarks/bounds_sweep.py``, which runs many more.
"""

import os

import numba
import numpy as np
import pytest
from bounds_support import run_case
from hypothesis import HealthCheck
from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine import subsidence_adjoint
from landlab_subsidence.engine._kernels import LOCAL_FUSED
from landlab_subsidence.engine._kernels import local_rows
from landlab_subsidence.engine._kernels import local_sweep
from landlab_subsidence.engine._kernels import lower_surface
from landlab_subsidence.engine.lattice import Window

# The budgets close to round-off; the component and the engine agree to it.
TOLERANCE = 1e-12


def test_numba_took_the_bounds_flag():
    # the checked run of make test proves something only if numba read it
    asked = os.environ.get("NUMBA_BOUNDSCHECK", "") == "1"
    assert bool(numba.config.BOUNDSCHECK) == asked


def slope_panel(angle, direction):
    """The review's case: a panel 150 m under a 30 m slope, one step."""
    grid = RasterModelGrid((31, 41), xy_spacing=10.0)
    z = grid.add_field("topographic__elevation", 30.0 * grid.node_x / 400.0)
    before = z.copy()
    sub = FiniteCellSubsidence(
        grid,
        cell_height=10.0,
        propagation_angle=angle,
        propagation_direction=direction,
    )
    void = grid.zeros(at="node")
    # 11 x 11 nodes around (200 m, 150 m)
    near_x = np.abs(grid.node_x - 200.0) <= 50.0
    void[near_x & (np.abs(grid.node_y - 150.0) <= 50.0)] = 1.0
    sub.add_void(void, z - 150.0)
    sub.run_one_step(1.0)
    return grid, sub, before, void


def closes(sub, grid, before):
    """Void = subsided on the grid + what left it; the fields say the same."""
    b = sub.volume_budget
    area = grid.dx**2
    w = grid.at_node["topographic__subsidence"]
    assert b["void"] == 121 * area
    assert b["subsided"] == pytest.approx(w.sum() * area, rel=TOLERANCE, abs=1e-9)
    assert b["subsided"] + b["outside"] == pytest.approx(b["void"], rel=TOLERANCE)
    assert b["pending"] == 0.0
    assert_allclose(grid.at_node["topographic__elevation"], before - w, atol=1e-12)
    # the state's regions lie on the grid (a set_state would refuse others)
    state = sub.get_state()
    r0, r1, c0, c1 = state["last_region"]
    assert 0 <= r0 <= r1 <= 31 and 0 <= c0 <= c1 <= 41


@pytest.mark.parametrize("direction", [0.0, 90.0, 180.0, 270.0])
def test_a_panel_drifting_off_a_slope_leaves_the_grid_whole(direction):
    # 150 m at 7 degrees drift 122 cells: past the grid's edge whichever way;
    # on main the component lowered the fields by a wrong part of the window
    # (inverted slices) and its kernel wrote outside them, a segfault
    grid, sub, before, _ = slope_panel(7.0, direction)
    closes(sub, grid, before)
    assert sub.volume_budget["subsided"] == 0.0
    assert sub.volume_budget["outside"] == sub.volume_budget["void"]
    assert_array_equal(grid.at_node["topographic__elevation"], before)
    assert_array_equal(grid.at_node["topographic__horizontal_displacement_x"], 0.0)


@pytest.mark.parametrize("direction", [0.0, 90.0, 180.0, 270.0])
def test_a_panel_drifting_over_a_slope_edge_splits_its_volume(direction):
    # at 60 degrees the trough lies 8.7 cells off: partly on the grid
    grid, sub, before, void = slope_panel(60.0, direction)
    closes(sub, grid, before)
    assert 0.0 < sub.volume_budget["outside"] < 0.5 * sub.volume_budget["void"]
    # the component's cropped movement is the engine's over the whole grid
    z = before.reshape(grid.shape)
    moved = propagate(
        z, void.reshape(grid.shape), z - 150.0, 10.0, 10.0,
        propagation_angle=60.0, propagation_direction=direction,
    )  # fmt: skip
    w = grid.at_node["topographic__subsidence"].reshape(grid.shape)
    assert_allclose(w, moved.subsidence, rtol=0, atol=TOLERANCE)


@pytest.mark.parametrize("angle", [7.0, 40.0])
@pytest.mark.parametrize("direction", [0.0, 90.0, 180.0, 270.0])
def test_the_adjoint_of_a_drift_past_the_edge_is_its_transpose(angle, direction):
    # at 7 degrees a void 6 plates down drifts 49 cells, off a 6 x 6 grid
    # (on main the adjoint's window took inverted slices: a broadcast error
    # or a wrong part of the field); at 40 degrees 7 cells, partly on it
    z = np.linspace(0.0, 3.0, 36).reshape(6, 6)
    medium = Medium.over(
        z, 1.0, propagation_angle=angle, propagation_direction=direction
    )
    t, g = np.random.default_rng(1).random((2, 6, 6))
    voids = Voids(np.arange(36), (z - 6.0).reshape(-1), t.reshape(-1))
    forward = propagate_at(z, voids, medium).subsidence
    back = subsidence_adjoint(z, g, z - 6.0, medium)
    assert np.sum(forward * g) == pytest.approx(np.sum(t * back), rel=1e-12)
    assert (np.abs(forward).max() > 0.0) == (angle == 40.0)


def test_voids_at_the_land_surface_take_a_horizontal_coefficient():
    # no radius, so no spread to climb: the void subsides in place (the
    # spread's empty shares were indexed at [0])
    z = np.zeros((5, 5))
    void = np.zeros((5, 5))
    void[2, 2] = 1.0
    moved = propagate(z, void, 0.0, 1.0, horizontal_coefficient=0.3)
    assert_array_equal(moved.subsidence, void)
    assert_array_equal(moved.displacement_x, 0.0)
    assert_array_equal(moved.displacement_y, 0.0)


def test_lower_surface_refuses_arrays_of_other_shapes():
    fields = [np.zeros((3, 4)) for _ in range(5)]
    movement = [np.ones((3, 5)) for _ in range(3)]
    with pytest.raises(ValueError, match="differ in shape"):
        lower_surface(*fields, *movement)
    assert_array_equal(fields[0], 0.0)


@settings(max_examples=200, deadline=None)
@given(
    grid=st.tuples(st.integers(1, 12), st.integers(1, 12)),
    start=st.tuples(st.integers(-30, 30), st.integers(-30, 30)),
    shape=st.tuples(st.integers(0, 20), st.integers(0, 20)),
)
def test_the_overlap_of_a_window_and_a_grid_is_their_intersection(grid, start, shape):
    win = Window(start[0], start[1], shape, None)
    on_grid, on_window = win.overlap(grid)
    for axis in range(2):
        g, o = on_grid[axis], on_window[axis]
        nodes = set(range(grid[axis])) & set(
            range(start[axis], start[axis] + shape[axis])
        )
        assert 0 <= g.start <= g.stop <= grid[axis]
        assert 0 <= o.start <= o.stop <= shape[axis]
        assert g.stop - g.start == o.stop - o.start == len(nodes)
        if nodes:
            assert g.start == min(nodes) and o.start == min(nodes) - start[axis]
    assert win.on_grid(grid) == on_grid


@st.composite
def cases(draw):
    """A case of ``bounds_support`` (see its ``random_case``), voids at the
    grid's edges and corners as often as inside it."""
    rows = draw(st.integers(3, 12))
    cols = draw(st.integers(3, 12))
    spacing = draw(st.sampled_from([1.0, 10.0]))
    graded = draw(st.booleans())

    def span(n):
        where = draw(st.sampled_from(["first", "last", "whole", "any"]))
        size = draw(st.integers(1, n))
        if where == "whole":
            return 0, n
        if where == "first":
            return 0, size
        if where == "last":
            return n - size, n
        first = draw(st.integers(0, n - size))
        return first, first + size

    maybe = st.one_of(st.none(), st.floats(0.05, 3.0))
    return {
        "shape": (rows, cols),
        "spacing": spacing,
        "surface": draw(st.sampled_from(["flat", "slope", "bumps"])),
        "relief": draw(st.floats(0.0, 6.0)),
        "slope_direction": draw(st.floats(0.0, 360.0)),
        "seed": draw(st.integers(0, 2**31 - 1)),
        "cell_height": None if graded else spacing * draw(st.floats(0.2, 3.0)),
        "tan_beta": draw(st.floats(0.5, 3.0)) if graded else None,
        "surface_rule": draw(st.sampled_from(["continuum", "nearest", "linear"])),
        "propagation_angle": draw(st.floats(1.0, 90.0)),
        "propagation_direction": draw(st.floats(0.0, 360.0)),
        "slope_slip_coefficient": draw(maybe),
        "horizontal_coefficient": draw(st.one_of(st.none(), st.floats(0.05, 0.5))),
        "panel": (*span(rows), *span(cols)),
        "depth": draw(st.floats(0.0, 30.0)),
        "method": draw(st.sampled_from(["auto", "fft", "march"])),
        "time_constant": draw(st.one_of(st.none(), st.floats(0.1, 2.0))),
        "steps": draw(st.integers(1, 2)),
    }


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
@given(case=cases())
def test_any_case_runs_with_its_volume_budget_closed(case):
    # the component's steps and the engine's propagate: each budget closes
    # and, without a time constant, the two give one trough
    out = run_case(case)
    for name, misclosure in out.items():
        assert misclosure <= 1e-9, (name, misclosure)


@pytest.mark.parametrize("shape", [(3, 3), (4, 7), (9, 5)])
@pytest.mark.parametrize("corner", [(0, 0), (0, -1), (-1, 0), (-1, -1), (1, 1)])
def test_the_local_climb_at_the_edges_is_the_numpy_march(shape, corner):
    # Knothe's medium graded from the ground above climbs every plate in a
    # compiled sweep over the box the cavity has reached (local_climb): voids
    # at the corners of tiny grids under relief, its box at the window's
    # ring from the first step, give the numpy march's numbers and a closed
    # budget (and, under NUMBA_BOUNDSCHECK, index nothing outside an array)
    rng = np.random.default_rng(len(shape) + shape[0] * 7 + corner[0] * 3 + corner[1])
    surface = rng.uniform(0.0, 30.0, size=shape)
    void = np.zeros(shape)
    void[corner] = 1.5
    void[shape[0] // 2, shape[1] // 2] += 0.5
    roof = surface.min() - rng.uniform(5.0, 120.0)
    kw = {"spacing": 10.0, "tan_beta": 1.2, "propagation_angle": 80.0}
    fast = propagate(surface, void, roof, None, **kw)
    march = propagate(surface, void, roof, None, method="march", **kw)
    assert_allclose(fast.subsidence, march.subsidence, rtol=0, atol=1e-12)
    assert fast.outside_volume == pytest.approx(march.outside_volume, abs=1e-9)
    inside = fast.subsidence.sum() * 100.0
    assert inside + fast.outside_volume == pytest.approx(fast.void_volume, rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    rows=st.integers(3, 30),
    cols=st.integers(3, 30),
    n_steps=st.integers(2, LOCAL_FUSED),
    band=st.booleans(),
)
def test_a_sweep_of_several_steps_is_those_steps_bit_for_bit(
    seed, rows, cols, n_steps, band
):
    # local_sweep makes each row of every step as soon as the step before has
    # made the rows it needs, in place: the same numbers as the steps one by
    # one, below the band and through it (with the capture), boxes at the
    # window's edges and corners too
    rng = np.random.default_rng(seed)
    r_lo, c_lo = int(rng.integers(1, rows + 1)), int(rng.integers(1, cols + 1))
    r_hi, c_hi = int(rng.integers(r_lo, rows + 1)), int(rng.integers(c_lo, cols + 1))
    nodes = np.zeros((rows + 2, cols + 2))
    size = (r_hi - r_lo + 1, c_hi - c_lo + 1)
    nodes[r_lo : r_hi + 1, c_lo : c_hi + 1] = rng.random(size)
    ground = rng.uniform(-60.0, 0.0, (rows, cols))
    step, plate = (1, -6) if band else (2, -40)
    level = rng.uniform(plate - 1.0, plate + n_steps + 1.0, (rows, cols))
    elevation = np.sort(rng.uniform(-300.0, -40.0, step * n_steps + 1))
    width = cols + 4
    one_by_one, w_one = nodes.copy(), np.zeros((rows, cols))
    buffers = [np.zeros(width) for _ in range(3)]
    buffers += [np.zeros(3 * width), np.zeros(3 * width)]
    lost = 0.0
    box = [r_lo, r_hi, c_lo, c_hi]
    for k in range(n_steps):
        lost += local_rows(one_by_one, one_by_one, box[0] - 1, box[1] + 2, *box,
                           ground, elevation[step * k], elevation[step * (k + 1)],
                           0.0, 0.125 * step, *buffers, plate + k * step, level,
                           w_one, band)  # fmt: skip
        box = [max(box[0] - 1, 1), min(box[1] + 1, rows),
               max(box[2] - 1, 1), min(box[3] + 1, cols)]  # fmt: skip
    swept, w_swept = nodes.copy(), np.zeros((rows, cols))
    rows_of = [np.zeros((LOCAL_FUSED, width)) for _ in range(3)]
    rows_of += [np.zeros((LOCAL_FUSED, 3 * width)) for _ in range(2)]
    gone = local_sweep(swept, n_steps, step, plate, r_lo, r_hi, c_lo, c_hi, ground,
                       level, w_swept, elevation, 0.0, *rows_of, 0.0)  # fmt: skip
    assert_array_equal(swept, one_by_one)
    assert_array_equal(w_swept, w_one)
    assert gone == lost


@settings(max_examples=25, deadline=None, print_blob=True)
@given(
    seed=st.integers(0, 2**32 - 1),
    rows=st.integers(17, 40),
    cols=st.integers(3, 40),
    strips=st.integers(2, 3),
)
def test_the_local_climb_in_strips_is_the_one_sweep(seed, rows, cols, strips):
    # the compiled local climb cut into strips of rows (every call, as on a
    # big grid on several threads): the same numbers as one sweep, voids at
    # several plates and at the edges, what left the window to round-off
    from landlab_subsidence.engine.migration import _local_compiled

    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:rows, 0:cols]
    surface = (
        rng.uniform(5.0, 30.0) * np.sin(x / rng.uniform(2.0, 6.0)) * np.cos(y / 5.0)
    )
    thickness = np.where(rng.random((rows, cols)) < 0.3, rng.uniform(0.5, 2.0), 0.0)
    thickness[0, 0] = thickness[-1, -1] = 1.0
    roof = surface.min() - rng.uniform(10.0, 120.0, size=(rows, cols))
    medium = Medium.over(surface, None, 10.0, tan_beta=rng.uniform(1.0, 3.0))
    plan = medium.plan(surface, Voids.from_arrays(thickness, roof))
    shape = plan.level.shape
    elevation = medium.plate_elevation(np.arange(plan.first, plan.summit + 1))
    ground = np.ascontiguousarray(plan.ground)
    out = []
    for n in (1, strips):
        nodes, w = np.zeros((shape[0] + 2, shape[1] + 2)), np.zeros(shape)
        lost = _local_compiled(plan, plan.in_window(plan.shares), nodes, w, elevation,
                               ground, strips=n, min_call=0)  # fmt: skip
        out.append((w, nodes, lost))
    assert_array_equal(out[1][0], out[0][0])
    assert_array_equal(out[1][1], out[0][1])
    assert out[1][2] == pytest.approx(out[0][2], rel=1e-12, abs=1e-300)
