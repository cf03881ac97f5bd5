"""Tests of the displacement of the medium inside the lattice."""

import math

import numpy as np
import pytest
import xarray as xr
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence.datasets.section import line_section
from landlab_subsidence.datasets.section import sample_line
from landlab_subsidence.datasets.section import vertical_section
from landlab_subsidence.engine import SURFACE_RULES
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import propagate


def pascal_row(k):
    return np.array([math.comb(k, m) for m in range(k + 1)], dtype=float) / 2**k


def strip_void(n_rows, n_cols, column, t=1.0):
    void = np.zeros((n_rows, n_cols))
    void[:, column] = t
    return void


def rugged(shape, seed=3):
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0 : shape[0], 0 : shape[1]]
    return 20 + 6 * np.sin(xx / 4.0) + 3 * np.cos(yy / 3.0) + rng.uniform(0, 1.5, shape)


# --------------------------------------------------------------------------
# the paper's 2-D numbers
# --------------------------------------------------------------------------
@pytest.mark.parametrize("n", [4, 6, 12])
def test_unit_cavity_section_is_pascals_triangle_fig8(n):
    n_rows, n_cols, c = n + 3, n + 9, n // 2 + 4
    ds = vertical_section(
        np.zeros((n_rows, n_cols)),
        strip_void(n_rows, n_cols, c),
        -float(n),
        cell_height=1.0,
        row=n_rows // 2,
    )
    assert_array_equal(ds["plate"], np.arange(-n, 1))
    assert_array_equal(ds["z"], np.arange(-n, 1, dtype=float))
    for k in range(n + 1):
        # cells of plate k sit at x = c + (m - k/2), i.e. position 2c + 1 + 2m - k
        # of the half-cell axis; the plate's other cells hold nothing
        expected = np.full(2 * n_cols + 1, np.nan)
        first = 1 if k % 2 == 0 else 0
        expected[first::2] = 0.0
        expected[2 * c + 1 - k : 2 * c + 2 + k : 2] = pascal_row(k)
        assert_array_equal(ds["vertical_displacement"].values[k], expected)
        assert_array_equal(
            ds["transverse_displacement"].values[k][np.isfinite(expected)], 0.0
        )


@pytest.mark.parametrize("a, b", [(1.0, 1.0), (2.0, 0.5), (4.0, 2.0)])
def test_flux_vector_rule_in_the_2d_section(a, b):
    # u(C) = (a / 4b) (p_B - p_A), B the cell below on the +x side: per unit
    # cavity (a / 4b) (C(k-1, m) - C(k-1, m-1)) / 2^(k-1), exact in binary
    n, t = 8, 1.0
    n_rows, n_cols, c = n + 3, n + 9, n // 2 + 4
    ds = vertical_section(
        np.zeros((n_rows, n_cols)),
        strip_void(n_rows, n_cols, c, t),
        -n * b,
        cell_height=b,
        spacing=a,
        row=n_rows // 2,
    )
    u = ds["horizontal_displacement"].values
    p = ds["vertical_displacement"].values
    assert_array_equal(u[0][np.isfinite(u[0])], 0.0)  # the void's own plate
    for k in range(1, n + 1):
        below = np.nan_to_num(p[k - 1])
        right = np.r_[below[1:], 0.0]
        left = np.r_[0.0, below[:-1]]
        cells = np.isfinite(p[k])
        assert_array_equal(u[k][cells], (a / (4 * b) * (right - left))[cells])
        previous = np.r_[0.0, pascal_row(k - 1), 0.0]
        closed = a / (4 * b) * t * (previous[1:] - previous[:-1])
        positions = np.arange(2 * c + 1 - k, 2 * c + 2 + k, 2)
        assert_array_equal(u[k][positions], closed)
    # surface points move towards the void
    top = u[-1]
    x = ds["x"].values
    assert np.all(top[(x < c * a) & (top != 0) & np.isfinite(top)] > 0)
    assert np.all(top[(x > c * a) & (top != 0) & np.isfinite(top)] < 0)


def test_void_between_node_plates_starts_in_both():
    # three plates down: half in plate -4, half in plate -2 (where the half
    # from below has spread over the cells around it)
    void = np.zeros((5, 5))
    void[2, 2] = 2.0
    ds = vertical_section(np.zeros((5, 5)), void, -3.0, 1.0, row=2)
    assert ds["plate"].values[0] == -4
    assert ds["vertical_displacement"].values[0, 5] == 1.0
    assert ds["vertical_displacement"].values[2, 5] == 1.0 + 0.25


def test_void_in_the_surface_plate_subsides_in_place():
    void = np.zeros((3, 3))
    void[1, 1] = 0.5
    ds = vertical_section(np.zeros((3, 3)), void, 0.0, 1.0, row=1)
    assert_array_equal(ds["plate"], [0])
    assert_array_equal(ds["vertical_displacement"].values[0, 1::2], [0, 0.5, 0])


# --------------------------------------------------------------------------
# the same lattice as the engine
# --------------------------------------------------------------------------
def test_flat_surface_section_top_is_the_engines_subsidence():
    void = np.zeros((9, 11))
    void[3:6, 4:8] = 1.5
    ds = vertical_section(np.zeros((9, 11)), void, -6.0, 1.5, spacing=3.0, row=4)
    moved = propagate(np.zeros((9, 11)), void, -6.0, 1.5, spacing=3.0)
    top = ds.sel(z=0.0)
    assert_allclose(top["vertical_displacement"].values[1::2], moved.subsidence[4])
    assert_allclose(
        top["horizontal_displacement"].values[1::2], moved.displacement_x[4], atol=1e-16
    )
    assert_allclose(
        top["transverse_displacement"].values[1::2], moved.displacement_y[4], atol=1e-16
    )


def test_column_section_on_a_non_square_grid_is_the_engines_column():
    # a grid taller in x than in y, away from the origin: the section's y runs
    # along the grid's rows, and its top plate is the engine's column
    shape, a, x0, y0 = (7, 12), 3.0, 100.0, -20.0
    void = np.zeros(shape)
    void[2:4, 7:10] = 1.5
    void[5, 8] = 0.5
    ds = vertical_section(
        np.zeros(shape), void, -6.0, 1.5, spacing=a, column=8, xy_of_lower_left=(x0, y0)
    )
    moved = propagate(np.zeros(shape), void, -6.0, 1.5, spacing=a)
    assert_array_equal(ds["y"], y0 + a / 2 * (np.arange(2 * shape[0] + 1) - 1))
    assert ds.attrs["section_at"] == x0 + 8 * a
    top = ds.sel(z=0.0)
    assert_allclose(top["vertical_displacement"].values[1::2], moved.subsidence[:, 8])
    assert_allclose(
        top["horizontal_displacement"].values[1::2],
        moved.displacement_y[:, 8],
        atol=1e-16,
    )
    assert_allclose(
        top["transverse_displacement"].values[1::2],
        moved.displacement_x[:, 8],
        atol=1e-16,
    )


def test_lines_on_a_non_square_grid_are_the_engines_at_the_band_start():
    # The continuum rule over a terrace at -5.5 plates: its band starts at
    # plate -6, where the terrace's cells already capture half of what
    # arrives. Voids at, between and under that plate; lines along a column
    # and along a row of a grid away from the origin hold the engine's
    # nodes.
    shape, a, x0, y0 = (9, 12), 2.0, 10.0, 50.0
    surface = np.zeros(shape)
    surface[:, 6:] = -5.5
    void = np.zeros(shape)
    void[4, 8], void[2, 9], void[6, 10], void[5, 2] = 1.0, 0.5, 0.25, 0.75
    roof = np.full(shape, -6.0)
    roof[2, 9], roof[6, 10], roof[5, 2] = -7.0, -8.0, -4.0
    moved = propagate(surface, void, roof, 1.0, spacing=a)
    right, top = x0 + a * (shape[1] - 1), y0 + a * (shape[0] - 1)
    lines = [
        ((x0 + a * j, y0), (x0 + a * j, top), moved.subsidence[:, j])
        for j in (2, 8, 11)
    ]
    lines += [
        ((x0, y0 + a * i), (right, y0 + a * i), moved.subsidence[i]) for i in (2, 4, 6)
    ]
    for start, end, expected in lines:
        num = expected.size
        ds = line_section(
            surface, void, roof, 1.0, a, start=start, end=end, num=num,
            xy_of_lower_left=(x0, y0),
        )  # fmt: skip
        assert_allclose(ds["x"], np.linspace(start[0], end[0], num), rtol=1e-15)
        assert_allclose(ds["y"], np.linspace(start[1], end[1], num), rtol=1e-15)
        assert_allclose(ds["surface_subsidence"], expected, rtol=1e-13, atol=1e-16)
    assert moved.subsidence[:, 8].max() > 0.1


@pytest.mark.parametrize("rule", ["nearest", "linear"])
@pytest.mark.parametrize("cell_height", [1.0, 0.7])
def test_surface_along_lines_is_the_engines_on_rugged_ground(cell_height, rule):
    shape = (17, 23)
    surface = rugged(shape)
    rng = np.random.default_rng(5)
    void = np.where(rng.uniform(size=shape) > 0.85, rng.uniform(0.5, 2, shape), 0.0)
    roof = surface.min() - rng.uniform(3, 12, shape)
    # and some voids inside the relief, in odd plates too
    shallow = np.where(rng.uniform(size=shape) > 0.9, 0.3, 0.0)
    void = np.stack([void, shallow])
    roof = np.stack([roof, surface - rng.uniform(0.0, 3.0, shape)])
    moved = propagate(
        surface, void, roof, cell_height, spacing=2.0, method="march", surface_rule=rule
    )
    for row in (0, 5, 16):
        ds = sum(
            line_section(
                surface,
                void[k],
                roof[k],
                cell_height,
                2.0,
                start=(0.0, 2.0 * row),
                end=(44.0, 2.0 * row),
                num=shape[1],
                surface_rule=rule,
            )
            for k in range(2)
        )
        assert_allclose(ds["surface_subsidence"], moved.subsidence[row], atol=1e-15)
        assert_allclose(
            ds["surface_horizontal_displacement"], moved.displacement_x[row], atol=1e-15
        )
        assert_allclose(
            ds["surface_transverse_displacement"], moved.displacement_y[row], atol=1e-15
        )
        # (the two sections' sum holds the surface elevation twice)
        assert_allclose(ds["surface_elevation"], 2 * surface[row], rtol=1e-15)


def test_cells_above_the_land_surface_are_air():
    shape = (7, 14)
    surface = np.full(shape, 10.0)
    surface[:, 7:] = 6.0  # a cliff of four plates
    void = np.zeros(shape)
    void[:, 3:11] = 1.0
    ds = vertical_section(surface, void, -4.0, 1.0, row=3, surface_rule="nearest")
    w = ds["vertical_displacement"]
    x = ds["x"].values
    for k, plate in enumerate(ds["plate"].values):
        cells = np.zeros(x.size, bool)
        cells[(1 if plate % 2 == 0 else 0) :: 2] = True
        ground = np.where(x < 6.5, 0, -4)  # plate of the surface over each cell
        if plate % 2:  # corner cells on the cliff's edge: mean of 10 and 6
            ground = np.where(np.isclose(x, 6.5), -2, ground)
        expected = cells & (ground >= plate)
        assert_array_equal(np.isfinite(w.values[k]), expected)


def test_column_section_mirrors_row_section_of_a_symmetric_problem():
    shape = (11, 11)
    yy, xx = np.mgrid[0:11, 0:11]
    surface = 3.0 * np.cos((xx - 5) / 3.0) * np.cos((yy - 5) / 3.0)
    void = np.zeros(shape)
    void[3:6, 4:8] = 1.0
    void = void + void.T
    by_row = vertical_section(surface, void, -8.0, 1.0, row=4)
    by_column = vertical_section(surface, void, -8.0, 1.0, column=4)
    assert by_column["vertical_displacement"].dims == ("z", "y")
    for name in (
        "vertical_displacement",
        "horizontal_displacement",
        "transverse_displacement",
    ):
        assert_allclose(by_column[name].values, by_row[name].values, atol=1e-16)
    assert by_column.attrs["section"] == "column 4 (x = 4.0)"
    assert by_row.attrs["section"] == "row 4 (y = 4.0)"


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_column_section_follows_the_surface_rule(rule):
    # a column section is the row section of the transposed problem under the
    # same rule (it once fell back to the default rule)
    yy, xx = np.mgrid[0:12, 0:10]
    surface = 2.6 * np.sin(xx / 2.3) + 1.7 * np.cos(yy / 1.9) + 0.3 * xx
    void = np.zeros(surface.shape)
    void[4:8, 3:6] = 1.0
    by_column = vertical_section(
        surface, void, -9.0, 1.0, column=4, surface_rule=rule
    )
    by_row = vertical_section(
        surface.T, void.T, -9.0, 1.0, row=4, surface_rule=rule
    )
    assert_array_equal(
        by_column["vertical_displacement"].values,
        by_row["vertical_displacement"].values,
    )
    others = [r for r in SURFACE_RULES if r != rule]
    for other in others:
        assert not np.array_equal(
            vertical_section(surface, void, -9.0, 1.0, column=4, surface_rule=other)[
                "vertical_displacement"
            ].values,
            by_column["vertical_displacement"].values,
            equal_nan=True,
        )


def test_line_along_a_row_agrees_with_the_vertical_section():
    void = np.zeros((9, 9))
    void[3:6, 2:5] = 1.0
    surface = np.zeros((9, 9))
    section = vertical_section(
        surface, void, -6.0, 1.0, row=4, xy_of_lower_left=(10, 20)
    )
    line = line_section(
        surface,
        void,
        -6.0,
        1.0,
        start=(10.0, 24.0),
        end=(18.0, 24.0),
        num=9,
        xy_of_lower_left=(10, 20),
    )
    assert_array_equal(line["x"], np.arange(10.0, 19.0))
    assert_array_equal(line["y"], 24.0)
    assert_array_equal(line["distance"], np.arange(9.0))
    for k, plate in enumerate(section["plate"].values):
        values = section["vertical_displacement"].values[k]
        if plate % 2 == 0:
            expected = values[1::2]
        else:  # each node lies on the face between two corner cells
            expected = 0.5 * (values[0:-1:2] + values[2::2])
        assert_allclose(line["vertical_displacement"].values[k], expected, rtol=1e-15)


def test_diagonal_line_through_a_point_void_is_symmetric():
    void = np.zeros((9, 9))
    void[4, 4] = 1.0
    ds = line_section(
        np.zeros((9, 9)), void, -6.0, 1.0, start=(0.0, 0.0), end=(8.0, 8.0), num=17
    )
    assert ds["distance"].values[-1] == pytest.approx(8 * math.sqrt(2), rel=1e-15)
    w = ds["vertical_displacement"].values
    u = ds["horizontal_displacement"].values
    assert_allclose(w, w[:, ::-1], rtol=1e-14)
    assert_allclose(u, -u[:, ::-1], atol=1e-16)
    assert_allclose(ds["transverse_displacement"], 0.0, atol=1e-16)
    su = ds["surface_horizontal_displacement"].values
    assert np.all(su[:8][su[:8] != 0] > 0) and np.all(su[9:][su[9:] != 0] < 0)
    assert su[2] > 0


def test_sample_line_is_bilinear():
    values = np.arange(12.0).reshape(3, 4)  # value = 4 y + x
    d, x, y, v = sample_line(values, (0.5, 0.25), (2.5, 1.75), num=5, spacing=1.0)
    assert_allclose(v, 4 * y + x, rtol=1e-14)
    assert_allclose(d, np.linspace(0, 2.5, 5), rtol=1e-15)


def test_section_round_trips_through_netcdf(tmp_path):
    void = np.zeros((5, 7))
    void[2, 3] = 1.0
    for ds in (
        vertical_section(np.zeros((5, 7)), void, -4.0, 1.0, row=2),
        line_section(np.zeros((5, 7)), void, -4.0, 1.0, start=(0, 0), end=(6, 4)),
    ):
        ds.to_netcdf(tmp_path / "s.nc")
        with xr.open_dataset(tmp_path / "s.nc") as back:
            xr.testing.assert_identical(back.load(), ds)


# --------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------
GOOD = {
    "surface": np.zeros((4, 5)),
    "thickness": np.pad(np.ones((2, 3)), 1),
    "roof_elevation": -2.0,
    "cell_height": 1.0,
}


@pytest.mark.parametrize(
    "change, error, match",
    [
        ({"row": None}, ValueError, "exactly one of row and column"),
        ({"row": 1, "column": 1}, ValueError, "exactly one of row and column"),
        ({"row": 4}, ValueError, r"row must lie in \[0, 4\)"),
        ({"row": 1.0}, TypeError, "row must be an integer"),
        ({"row": None, "column": -1}, ValueError, "column must lie in"),
        ({"thickness": np.zeros((4, 5))}, ValueError, "thickness holds no void"),
        ({"thickness": -np.ones((4, 5))}, ValueError, "thickness must not be negative"),
        ({"thickness": np.ones((4, 4))}, ValueError, "thickness must have the shape"),
        ({"roof_elevation": 1.0}, ValueError, "roof_elevation lies above the surface"),
        ({"roof_elevation": np.ones(3)}, ValueError, "roof_elevation must be a float"),
        ({"surface": np.full((4, 5), np.nan)}, ValueError, "surface has non-finite"),
        ({"surface": np.zeros(5)}, ValueError, "surface must be 2-D"),
        ({"cell_height": 0.0}, ValueError, "cell_height must be a positive"),
        ({"cell_height": "1"}, TypeError, "cell_height must be a real number"),
        ({"spacing": -1.0}, ValueError, "spacing must be a positive"),
    ],
)
def test_bad_vertical_section_input(change, error, match):
    args = {**GOOD, "row": 1, **change}
    with pytest.raises(error, match=match):
        vertical_section(**args)


@pytest.mark.parametrize(
    "change, error, match",
    [
        ({"start": (-1.0, 0.0)}, ValueError, r"start \(-1.0, 0.0\) lies outside"),
        ({"end": (0.0, 3.5)}, ValueError, "end .* lies outside"),
        ({"end": (0.0, 0.0)}, ValueError, "start and end must differ"),
        ({"num": 1}, ValueError, "num must be an integer of at least 2"),
        ({"num": 2.5}, ValueError, "num must be an integer"),
        ({"start": (1.0,)}, ValueError, "start must be a pair"),
        ({"start": "ab"}, TypeError, "start must be a pair"),
    ],
)
def test_bad_line_input(change, error, match):
    args = {**GOOD, "start": (0.0, 0.0), "end": (4.0, 3.0), **change}
    with pytest.raises(error, match=match):
        line_section(**args)


@pytest.mark.parametrize(
    "loose, name",
    [({"cell_height": 2.0}, "cell_height"), ({"spacing": 5.0}, "spacing"),
     ({"surface_rule": "nearest"}, "surface_rule")],
)  # fmt: skip
def test_loose_values_that_are_not_the_mediums_are_refused(loose, name):
    # a section's coordinates are its spacing's: a spacing beside a medium of
    # another would put every cell elsewhere
    surface = np.zeros((5, 7))
    void = np.zeros(surface.shape)
    void[2, 3] = 1.0
    medium = Medium.over(surface, 1.0, 10.0)
    with pytest.raises(ValueError, match=name):
        vertical_section(surface, void, -4.0, row=2, medium=medium, **loose)
    with pytest.raises(ValueError, match=name):
        line_section(surface, void, -4.0, start=(0.0, 20.0), end=(60.0, 20.0),
                     medium=medium, **loose)  # fmt: skip
    # the medium alone, or with its own values, gives the same section
    alone = vertical_section(surface, void, -4.0, row=2, medium=medium)
    same = vertical_section(surface, void, -4.0, 1.0, 10.0, row=2, medium=medium)
    assert_array_equal(alone["x"].values, same["x"].values)
    assert float(alone["x"][2] - alone["x"][0]) == 10.0
