"""Tests of the deformation indices and the damage category."""

import math

import numpy as np
import pytest
from landlab import HexModelGrid
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal
from scipy.stats import binom

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.analysis.deformation import INDEX_FIELDS
from landlab_subsidence.analysis.deformation import RADIUS_BOUNDS_KM
from landlab_subsidence.analysis.deformation import STRAIN_BOUNDS_MM_PER_M
from landlab_subsidence.analysis.deformation import TILT_BOUNDS_MM_PER_M
from landlab_subsidence.analysis.deformation import curvature
from landlab_subsidence.analysis.deformation import damage_category
from landlab_subsidence.analysis.deformation import deformation_fields
from landlab_subsidence.analysis.deformation import horizontal_strain
from landlab_subsidence.analysis.deformation import tilt
from landlab_subsidence.io.cf import cf_units
from landlab_subsidence.io.recorder import indices_dataset


# --------------------------------------------------------------------------
# exact on polynomials, on the edges too
# --------------------------------------------------------------------------
def test_tilt_of_a_plane_is_exact_at_every_node():
    grid = RasterModelGrid((6, 7), xy_spacing=(2.0, 3.0))
    w = 0.003 * grid.x_of_node - 0.004 * grid.y_of_node + 1.0
    assert_allclose(tilt(grid, w), 0.005, rtol=1e-13)


def test_tilt_of_a_paraboloid_is_central_inside_one_sided_on_edges():
    grid = RasterModelGrid((5, 6), xy_spacing=2.0)
    x, y = grid.x_of_node, grid.y_of_node
    w = 0.01 * x**2
    t = tilt(grid, w).reshape(grid.shape)
    # central differences are exact for a quadratic
    assert_allclose(t[:, 1:-1], (0.02 * x).reshape(grid.shape)[:, 1:-1], rtol=1e-13)
    # on the edges the one-sided difference is the slope half a cell in
    assert_allclose(t[:, 0], 0.02 * 1.0, rtol=1e-13)
    assert_allclose(t[:, -1], 0.02 * 9.0, rtol=1e-13)
    assert np.all(np.isfinite(t))
    del y


@pytest.mark.parametrize("spacing", [1.0, (2.0, 3.0)])
def test_curvature_of_any_quadratic_is_exact_at_every_node(spacing):
    grid = RasterModelGrid((5, 6), xy_spacing=spacing)
    x, y = grid.x_of_node, grid.y_of_node
    for a, b, c in [(0.3, 0.2, 0.1), (-0.5, 0.1, 0.0), (0.1, -0.7, 0.4)]:
        w = a * x**2 + b * y**2 + c * x * y + 0.2 * x - 0.1 * y + 3.0
        hessian = np.array([[2 * a, c], [c, 2 * b]])
        eig = np.linalg.eigvalsh(hessian)
        expected = eig[np.argmax(np.abs(eig))]
        assert_allclose(curvature(grid, w), expected, rtol=1e-11)


def test_curvature_sign_sagging_negative_hogging_positive():
    grid = RasterModelGrid((3, 9), xy_spacing=10.0)
    x = grid.x_of_node
    trough_middle = 1.0 - ((x - 40.0) / 100.0) ** 2  # w peaks: sags
    assert np.all(curvature(grid, trough_middle) < 0.0)
    rim = ((x - 40.0) / 100.0) ** 2  # bowl of w: the ground bends convex
    assert np.all(curvature(grid, rim) > 0.0)


def test_curvature_saddle_tie_returns_positive():
    grid = RasterModelGrid((4, 4))
    w = grid.x_of_node * grid.y_of_node
    assert_allclose(curvature(grid, w), 1.0, rtol=1e-14)
    assert_allclose(curvature(grid, -w), 1.0, rtol=1e-14)


def test_curvature_is_symmetric_under_swapping_x_and_y():
    rng = np.random.default_rng(4)
    grid = RasterModelGrid((6, 6))
    w = rng.uniform(size=36).reshape(6, 6)
    k = curvature(grid, w.reshape(-1)).reshape(6, 6)
    k_t = curvature(grid, w.T.reshape(-1)).reshape(6, 6)
    assert_allclose(k_t, k.T, rtol=1e-13, atol=1e-15)


def test_two_nodes_along_an_axis_give_no_curvature_along_it_and_no_nan():
    grid = RasterModelGrid((2, 5))
    x = grid.x_of_node
    w = 0.5 * x**2
    k = curvature(grid, w)
    assert_allclose(k, 1.0, rtol=1e-14)
    grid = RasterModelGrid((2, 2))
    for values in (tilt(grid, [0, 1, 2, 4]), curvature(grid, [0, 1, 2, 4])):
        assert np.all(np.isfinite(values))
    # w = x + 2y + xy: only the mixed derivative, principal curvatures +-1
    assert_array_equal(curvature(grid, [0.0, 1.0, 2.0, 4.0]), [1.0] * 4)


def test_strain_uniaxial_shear_and_rotation():
    grid = RasterModelGrid((5, 4), xy_spacing=3.0)
    x, y = grid.x_of_node, grid.y_of_node
    assert_allclose(horizontal_strain(grid, 2e-3 * x, -1e-3 * y), 2e-3, rtol=1e-12)
    assert_allclose(horizontal_strain(grid, 1e-3 * x, -5e-3 * y), -5e-3, rtol=1e-12)
    # pure shear: principal strains +g and -g, extension returned
    assert_allclose(horizontal_strain(grid, 1e-3 * y, 1e-3 * x), 1e-3, rtol=1e-12)
    # a rigid rotation does not strain the ground
    rotation = horizontal_strain(grid, -0.02 * y, 0.02 * x)
    assert_allclose(rotation, 0.0, atol=1e-17)
    # and a rigid translation neither
    assert_array_equal(horizontal_strain(grid, 0.3, -0.1), 0.0)


# --------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------
def test_inputs_as_field_name_array_or_float_and_never_written():
    grid = RasterModelGrid((4, 5), xy_spacing=2.0)
    w = grid.add_field("topographic__subsidence", 0.01 * grid.x_of_node**2, at="node")
    saved = w.copy()
    assert_array_equal(curvature(grid, "topographic__subsidence"), curvature(grid, w))
    assert_array_equal(tilt(grid, list(w)), tilt(grid, w))
    assert_array_equal(tilt(grid, 2.0), 0.0)
    assert_array_equal(w, saved)


@pytest.mark.parametrize(
    "value, error, match",
    [
        (np.ones(7), ValueError, "subsidence must be a scalar or an array of one"),
        ("no_such_field", ValueError, "subsidence: no field 'no_such_field'"),
        (np.full(20, np.nan), ValueError, "subsidence has 20 non-finite"),
        (np.ones(20, dtype=complex), TypeError, "subsidence must be real"),
    ],
)
def test_bad_subsidence(value, error, match):
    grid = RasterModelGrid((4, 5))
    with pytest.raises(error, match=match):
        tilt(grid, value)
    with pytest.raises(error, match=match):
        curvature(grid, value)


def test_bad_displacement_names_the_component():
    grid = RasterModelGrid((4, 5))
    with pytest.raises(ValueError, match="uy has 1 non-finite"):
        horizontal_strain(grid, 0.0, np.r_[np.zeros(19), np.inf])
    with pytest.raises(ValueError, match="ux: no field"):
        horizontal_strain(grid, "nope", 0.0)


def test_non_raster_grid_is_refused():
    grid = HexModelGrid((3, 3))
    with pytest.raises(TypeError, match="grid must be a landlab RasterModelGrid"):
        tilt(grid, 0.0)


# --------------------------------------------------------------------------
# closed forms: a semi-infinite void
# --------------------------------------------------------------------------
def half_plane_lattice(n, columns, t=1.0, a=1.0, b=1.0):
    """The exact lattice answer for a void uniform in y over columns >= 0.

    A unit void at column c ends at c + k - n/2 with weight C(n, k)/2^n, so
    the surface over the half-plane holds the cumulative binomial; the
    flux-vector rule gives u = (a / 4b) t C(n-1, m) / 2^(n-1) (the cells below
    a surface cell differ by one binomial term).
    """
    m = columns + n // 2
    w = t * binom.cdf(m, n, 0.5)
    ux = a / (4.0 * b) * t * binom.pmf(m, n - 1, 0.5)
    return w, ux


@pytest.mark.parametrize("n", [16, 36])
def test_semi_infinite_void_through_the_component_is_the_cumulative_binomial(n):
    a, b, t = 5.0, 2.0, 1.5
    from landlab_subsidence.engine import reach

    r = reach(n)
    c0 = r + 3
    n_cols = c0 + 2 * r + 6
    n_rows = 2 * r + 3
    grid = RasterModelGrid((n_rows, n_cols), xy_spacing=a)
    grid.add_zeros("topographic__elevation", at="node")
    sub = FiniteCellSubsidence(grid, cell_height=b, keep_indices=True)
    col = np.arange(n_cols)
    sub.add_void(np.where(grid.x_of_node >= c0 * a, t, 0.0), -n * b)
    sub.run_one_step(1.0)

    mid = n_rows // 2
    region = slice(c0 - r - 1, c0 + r + 2)  # away from the void's far end
    w_exact, ux_exact = half_plane_lattice(n, col - c0, t, a, b)
    row = {
        name: grid.at_node[name].reshape(grid.shape)[mid]
        for name in (
            "topographic__subsidence",
            "topographic__horizontal_displacement_x",
            "topographic__tilt",
            "topographic__curvature",
            "topographic__horizontal_strain",
        )
    }
    # the engine's FFT path is exact to round-off: a few ulps of t
    round_off = 8 * np.finfo(float).eps * t
    assert_allclose(
        row["topographic__subsidence"][region], w_exact[region], rtol=0, atol=round_off
    )
    assert_allclose(
        row["topographic__horizontal_displacement_x"][region],
        ux_exact[region],
        rtol=0,
        atol=round_off * a / b,
    )
    # the indices are the finite differences of the exact lattice answer
    inner = np.arange(region.start, region.stop)
    w = w_exact
    # (with the engine's round-off carried through the differences)
    assert_allclose(
        row["topographic__tilt"][inner],
        (w[inner + 1] - w[inner - 1]) / (2 * a),
        rtol=0,
        atol=round_off / a,
    )
    assert_allclose(
        row["topographic__curvature"][inner],
        (w[inner + 1] - 2 * w[inner] + w[inner - 1]) / a**2,
        rtol=0,
        atol=4 * round_off / a**2,
    )
    # on the lattice, strain is exactly (a^2 / 4b) times the second difference
    assert_allclose(
        row["topographic__horizontal_strain"][inner],
        a**2 / (4 * b) * row["topographic__curvature"][inner],
        rtol=0,
        atol=2 * round_off / b,
    )

    # and it approaches the erf trough: sigma^2 = n a^2 / 4
    sigma = a * math.sqrt(n) / 2
    tilt_max = t / (sigma * math.sqrt(2 * math.pi))
    curvature_max = t / (sigma**2 * math.sqrt(2 * math.pi * math.e))
    strain_max = a**2 / (4 * b) * curvature_max
    assert row["topographic__tilt"].max() == pytest.approx(tilt_max, rel=1.3 / n)
    for name, expected in (
        ("topographic__curvature", curvature_max),
        ("topographic__horizontal_strain", strain_max),
    ):
        assert row[name].max() == pytest.approx(expected, rel=2.0 / n)
        assert -row[name].min() == pytest.approx(expected, rel=2.0 / n)


@pytest.mark.parametrize("n", [64, 256, 1024, 4096])
def test_indices_of_the_lattice_trough_converge_to_the_erf_as_one_over_n(n):
    """Maximum tilt, curvature and strain of a semi-infinite void.

    Continuum: w = t/2 (1 + erf(x / (sigma sqrt 2))), sigma^2 = n a^2 / 4, so
    max tilt t / (sigma sqrt(2 pi)), max |w''| t / (sigma^2 sqrt(2 pi e)), and
    u = (a^2 / 4b) dw/dx gives max strain (a^2 / 4b) max |w''|.

    The lattice's maximum tilt is t (p(n/2) + p(n/2 + 1)) / 2a with p the
    binomial weights, the continuum's times 1 - 5/(4n) + O(1/n^2): the test
    holds n * error to that coefficient. Curvature and strain (equal on the
    lattice up to a^2/4b) are a second difference sampled where the nodes fall
    near x = sigma; the error is about (0.83 + delta^2) / n with delta <= 1/2
    the offset in cells, so at most 1.83 / n: tolerance 2 / n.
    """
    a, b, t = 10.0, 4.0, 2.0
    half = int(5 * math.sqrt(n)) + 4
    col = np.arange(-half, half + 1)
    grid = RasterModelGrid((3, col.size), xy_spacing=a)
    w, ux = half_plane_lattice(n, col, t, a, b)
    w = np.tile(w, 3)
    ux = np.tile(ux, 3)
    sigma = a * math.sqrt(n) / 2
    tilt_max = t / (sigma * math.sqrt(2 * math.pi))
    curvature_max = t / (sigma**2 * math.sqrt(2 * math.pi * math.e))
    strain_max = a**2 / (4 * b) * curvature_max

    tilt_error = tilt(grid, w).max() / tilt_max - 1.0
    assert -1.25 / n <= tilt_error < 0.0
    # the next term of the expansion is about +2.25 / n^2
    assert n * tilt_error == pytest.approx(-1.25, abs=3.0 / n)
    k = curvature(grid, w)
    e = horizontal_strain(grid, ux, 0.0)
    for values, expected in ((k, curvature_max), (e, strain_max)):
        for extreme in (values.max(), -values.min()):
            assert abs(extreme / expected - 1.0) <= 2.0 / n
    assert np.all(np.isfinite(k)) and np.all(np.isfinite(e))
    # hogging at the rim goes with extension, sagging with compression
    big = np.abs(k) > 1e-3 * curvature_max
    assert_array_equal(np.sign(k[big]), np.sign(e[big]))


# --------------------------------------------------------------------------
# damage categories
# --------------------------------------------------------------------------
def test_categories_away_from_the_bounds():
    tilts = np.array([0.2, 1.5, 4.0, 7.0, 12.0, 30.0]) / 1000
    radii_km = np.array([100.0, 30.0, 15.0, 9.0, 5.0, 1.0])
    strains = np.array([0.1, 1.0, 2.0, 4.0, 7.0, 20.0]) / 1000
    expected = np.arange(6)
    assert_array_equal(damage_category(tilts, 0.0, 0.0), expected)
    assert_array_equal(damage_category(0.0, 1 / (radii_km * 1000), 0.0), expected)
    assert_array_equal(damage_category(0.0, 0.0, strains), expected)
    assert damage_category(tilts, 0.0, 0.0).dtype == np.int8


def test_categories_exactly_on_the_bounds_stay_in_the_lower_one():
    on = np.array(TILT_BOUNDS_MM_PER_M) / 1000
    assert_array_equal(damage_category(on, 0.0, 0.0), [0, 1, 2, 3, 4])
    assert_array_equal(damage_category(np.nextafter(on, 1), 0, 0), [1, 2, 3, 4, 5])
    # as one writes them in SI
    assert_array_equal(
        damage_category([0.5e-3, 2.5e-3, 5e-3, 10e-3, 15e-3], 0, 0), [0, 1, 2, 3, 4]
    )
    on = 1.0 / (np.array(RADIUS_BOUNDS_KM) * 1000)  # R >= 40 km is category 0
    assert_array_equal(damage_category(0.0, on, 0.0), [0, 1, 2, 3, 4])
    assert_array_equal(damage_category(0, np.nextafter(on, 1), 0), [1, 2, 3, 4, 5])
    assert_array_equal(
        damage_category(0, [1 / 40e3, 1 / 20e3, 1 / 12e3, 1 / 6e3, 1 / 4e3], 0),
        [0, 1, 2, 3, 4],
    )
    on = np.array(STRAIN_BOUNDS_MM_PER_M) / 1000
    assert_array_equal(damage_category(0.0, 0.0, on), [0, 1, 2, 3, 4])
    assert_array_equal(damage_category(0, 0, np.nextafter(on, 1)), [1, 2, 3, 4, 5])
    assert_array_equal(
        damage_category(0, 0, [0.3e-3, 1.5e-3, 3e-3, 6e-3, 9e-3]), [0, 1, 2, 3, 4]
    )


def test_worst_index_governs_and_signs_do_not_matter():
    tilts = [1e-3, 1e-3, 20e-3, 0.0]
    curvatures = [-1 / 10e3, 1 / 50e3, 1 / 50e3, -1 / 3e3]
    strains = [-0.5e-3, 4e-3, -0.1e-3, 0.0]
    assert_array_equal(damage_category(tilts, curvatures, strains), [3, 3, 5, 5])
    assert_array_equal(
        damage_category(tilts, np.negative(curvatures), np.negative(strains)),
        [3, 3, 5, 5],
    )


def test_unknown_indices_may_be_left_out():
    assert damage_category(None, 1 / 10e3, None) == 3
    assert damage_category(3e-3, None, 7e-3) == 4


@pytest.mark.parametrize(
    "args, error, match",
    [
        ((None, None, None), ValueError, "at least one of tilt"),
        ((np.nan, 0.0, 0.0), ValueError, "tilt has non-finite"),
        ((0.0, np.inf, 0.0), ValueError, "curvature has non-finite"),
        ((0.0, 0.0, "big"), TypeError, "strain must be real numbers"),
        (([0.0, 1.0], [0.0, 1.0, 2.0], 0.0), ValueError, "broadcastable shapes"),
    ],
)
def test_bad_category_inputs(args, error, match):
    with pytest.raises(error, match=match):
        damage_category(*args)


def test_deformation_fields_and_dataset():
    grid = RasterModelGrid((9, 11), xy_spacing=20.0)
    x, y = grid.x_of_node, grid.y_of_node
    w = 1.5 * np.exp(-((x - 100) ** 2 + (y - 80) ** 2) / 3000.0)
    ux, uy = -1e-2 * (x - 100) * w, -1e-2 * (y - 80) * w
    fields = deformation_fields(grid, w, ux, uy)
    assert sorted(fields) == sorted(INDEX_FIELDS)
    assert_array_equal(fields["topographic__tilt"], tilt(grid, w))
    assert_array_equal(fields["topographic__curvature"], curvature(grid, w))
    assert_array_equal(
        fields["topographic__horizontal_strain"], horizontal_strain(grid, ux, uy)
    )
    assert_array_equal(
        fields["subsidence__damage_category"],
        damage_category(
            tilt(grid, w), curvature(grid, w), horizontal_strain(grid, ux, uy)
        ),
    )

    ds = indices_dataset(grid, w, ux, uy)
    assert ds["topographic__tilt"].dims == ("y", "x")
    assert_array_equal(
        ds["topographic__curvature"].values.reshape(-1),
        fields["topographic__curvature"],
    )
    assert ds["subsidence__damage_category"].dtype == np.int8
    for name, info in INDEX_FIELDS.items():
        # in CF's spelling: "1" for dimensionless
        assert ds[name].attrs["units"] == cf_units(info["units"])

    with pytest.raises(ValueError, match="ux and uy must be given together"):
        deformation_fields(grid, w, ux, None)


def test_deformation_fields_read_the_component_fields_by_default():
    grid = RasterModelGrid((9, 9), xy_spacing=10.0)
    grid.add_zeros("topographic__elevation", at="node")
    sub = FiniteCellSubsidence(grid, cell_height=5.0)
    sub.add_void(np.where(grid.x_of_node > 40, 1.0, 0.0), -20.0)
    sub.run_one_step(1.0)
    fields = deformation_fields(grid)
    assert_array_equal(
        fields["topographic__tilt"], tilt(grid, "topographic__subsidence")
    )
    assert fields["topographic__horizontal_strain"].max() > 0.0


@pytest.mark.parametrize("shape, spacing", [((6, 7), 1.0), ((5, 9), (2.0, 3.0))])
def test_stencils_are_landlabs_link_gradients(shape, spacing):
    """The indices equal what Landlab's link gradients and mappers give."""
    rng = np.random.default_rng(8)
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    w = rng.uniform(size=grid.number_of_nodes)
    ux, uy = rng.uniform(size=(2, grid.number_of_nodes))

    def node_gradient(values):
        links = grid.calc_grad_at_link(values)
        return (
            grid.map_mean_of_horizontal_links_to_node(links),
            grid.map_mean_of_vertical_links_to_node(links),
        )

    def second(values, axis):
        links = grid.calc_grad_at_link(values)
        if axis == 1:
            per_row = links[grid.horizontal_links].reshape(shape[0], shape[1] - 1)
            inner = np.diff(per_row, axis=1) / grid.dx
            return np.pad(inner, [(0, 0), (1, 1)], mode="edge").reshape(-1)
        per_col = links[grid.vertical_links].reshape(shape[0] - 1, shape[1])
        inner = np.diff(per_col, axis=0) / grid.dy
        return np.pad(inner, [(1, 1), (0, 0)], mode="edge").reshape(-1)

    gx, gy = node_gradient(w)
    assert_allclose(tilt(grid, w), np.hypot(gx, gy), rtol=1e-12)
    wxy = 0.5 * (node_gradient(gx)[1] + node_gradient(gy)[0])
    hessian = np.array([[second(w, 1), wxy], [wxy, second(w, 0)]]).transpose(2, 0, 1)
    eig = np.linalg.eigvalsh(hessian)
    pick = np.abs(eig[:, 1]) >= np.abs(eig[:, 0])
    assert_allclose(
        curvature(grid, w), np.where(pick, eig[:, 1], eig[:, 0]), rtol=1e-10
    )
    dux, duy = node_gradient(ux), node_gradient(uy)
    shear = 0.5 * (dux[1] + duy[0])
    strain = np.array([[dux[0], shear], [shear, duy[1]]]).transpose(2, 0, 1)
    eig = np.linalg.eigvalsh(strain)
    pick = np.abs(eig[:, 1]) >= np.abs(eig[:, 0])
    assert_allclose(
        horizontal_strain(grid, ux, uy),
        np.where(pick, eig[:, 1], eig[:, 0]),
        rtol=1e-10,
    )
