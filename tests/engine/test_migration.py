"""Tests of the finite-cell engine on plain arrays."""

import math
from fractions import Fraction

import numpy as np
import pytest
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal
from paper_tables import FIG17
from paper_tables import FIG19
from reference_lattice import walk

from landlab_subsidence.engine import SURFACE_RULES
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import binomial_kernel
from landlab_subsidence.engine import propagate
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine import reach

METHODS = ("march", "fft", "auto")


def unit_void(shape, row, col):
    void = np.zeros(shape)
    void[row, col] = 1.0
    return void


# -- paper tables -------------------------------------------------------------


def test_fig17_exact():
    moved = propagate(
        np.zeros((5, 5)), unit_void((5, 5), 2, 2), -4.0, 1.0, method="march"
    )
    assert_array_equal(moved.subsidence * 256, FIG17)
    assert moved.outside_volume == 0.0


@pytest.mark.parametrize("method", ("fft", "auto"))
def test_fig17_fast_paths(method):
    moved = propagate(
        np.zeros((5, 5)), unit_void((5, 5), 2, 2), -4.0, 1.0, method=method
    )
    assert_allclose(moved.subsidence * 256, FIG17, rtol=0, atol=1e-12)


def test_fig19_exact():
    # The long narrow block dropped under the cover: three cells wide, the
    # end part of a strip that runs on beyond the table's right edge.
    void = np.zeros((7, 16))
    void[2:5, 2:] = 1.0
    moved = propagate(np.zeros((7, 16)), void, -4.0, 1.0, method="march")
    assert_array_equal(moved.subsidence[:, :8] * 256, FIG19)


def test_pascal_triangle_in_2d_section():
    # A void uniform in y is the paper's 2-D section (Fig. 8): the surface
    # lowering along x is a row of Pascal's triangle over 2**n.
    for n in (2, 4, 6, 8, 10):
        # uniform over the n/2 rows either side of the section
        void = np.zeros((n + 1, 2 * n + 1))
        void[:, n] = 1.0
        moved = propagate(np.zeros_like(void), void, -float(n), 1.0, method="march")
        row = moved.subsidence[n // 2] * 2**n
        assert_array_equal(
            row[n // 2 : n // 2 + n + 1], [math.comb(n, k) for k in range(n + 1)]
        )


def test_section_numbers_at_every_plate():
    # Climbing one plate at a time the section passes through every row of
    # the triangle: plate k below the surface holds C(n - k, j) / 2**(n - k).
    for depth in range(0, 9, 2):
        void = np.zeros((1, 21))
        void[0, 10] = 1.0
        moved = propagate(np.zeros((1, 21)), void, -float(depth), 1.0, method="march")
        # a single-row grid: the y spread leaves the grid and is counted
        expected_x = binomial_kernel(depth)
        kernel_y_centre = binomial_kernel(depth)[depth // 2]
        assert_array_equal(
            moved.subsidence[0, 10 - depth // 2 : 10 + depth // 2 + 1],
            expected_x * kernel_y_centre,
        )
        assert moved.subsidence.sum() + moved.outside_volume == pytest.approx(
            1.0, abs=1e-15
        )


# -- binomial limit for deep voids ---------------------------------------------
@pytest.mark.parametrize("n", (100, 600, 2000))
def test_deep_unit_cavity_is_outer_product_of_binomials(n):
    half = n // 2
    h = reach(n) + 2
    size = 2 * h + 1
    moved = propagate(
        np.zeros((size, size)), unit_void((size, size), h, h), -float(n), 1.0
    )
    k = np.arange(half - h, half + h + 1)
    exact = np.array(
        [float(Fraction(math.comb(n, int(j)), 2**n)) if 0 <= j <= n else 0.0 for j in k]
    )
    expected = np.outer(exact, exact)
    # round-off of the transforms: below one ulp of the unit cavity itself
    assert_allclose(moved.subsidence, expected, rtol=0, atol=1e-16)


@pytest.mark.parametrize("depth, upper", [(5.0, 0.5), (4.5, 0.75), (5.8, 0.1)])
def test_a_roof_between_node_plates_is_shared_between_them(depth, upper):
    # the void's mean number of migrations is its depth in plates: a roof
    # between plates 4 and 6 gives the troughs of both, in proportion
    shape = (11, 11)
    void = unit_void(shape, 5, 5)
    between = propagate(np.zeros(shape), void, -depth, 1.0, method="march")
    four = propagate(np.zeros(shape), void, -4.0, 1.0, method="march")
    six = propagate(np.zeros(shape), void, -6.0, 1.0, method="march")
    for name in ("subsidence", "displacement_x"):
        want = upper * getattr(four, name) + (1.0 - upper) * getattr(six, name)
        assert_allclose(getattr(between, name), want, rtol=0, atol=1e-16)


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_vertical_translation_changes_nothing(rule):
    rng = np.random.default_rng(3)
    z = rng.uniform(0, 8, (9, 10))
    t = rng.uniform(0, 1, (9, 10)) * (rng.uniform(size=(9, 10)) > 0.6)
    roof = z.min() - rng.uniform(3, 9, (9, 10))
    a = propagate(z, t, roof, 1.0, surface_rule=rule)
    b = propagate(z + 1234.0, t, roof + 1234.0, 1.0, surface_rule=rule)
    # fractional roofs and levels carry the round-off of the shift itself,
    # 1234 * 2**-52 ~ 3e-13 of a plate
    tol = 1e-12
    assert_allclose(b.subsidence, a.subsidence, rtol=0, atol=tol)
    assert_allclose(b.displacement_y, a.displacement_y, rtol=0, atol=tol)


# -- rugged topography against the literal walker -------------------------------
def rugged_case(seed):
    rng = np.random.default_rng(seed)
    shape = (7, 9)
    z = 10.0 + rng.uniform(0.0, 6.0, shape)
    t = np.zeros((3,) + shape)
    roof = np.zeros((3,) + shape)
    t[0, 3, 4] = 1.0
    roof[0] = z.min() - 7.3
    t[1, 1:3, 5:8] = rng.uniform(0.0, 1.0, (2, 3))
    roof[1] = z - rng.uniform(0.0, 5.0, shape)
    t[2, 0, 0] = 0.5  # at a corner of the grid, in the surface plate
    roof[2] = z - 0.2
    return z, t, roof


def walker_voids(t, roof):
    return [
        (i, j, roof[layer, i, j], t[layer, i, j])
        for layer, i, j in zip(*np.nonzero(t), strict=True)
    ]


@pytest.mark.parametrize("rule", ("nearest", "linear"))  # the walker's rules
@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("method", METHODS)
def test_rugged_surface_matches_literal_walker(seed, method, rule):
    z, t, roof = rugged_case(seed)
    sub, ux, uy, outside = walk(
        z, walker_voids(t, roof), cell_height=1.0, spacing=2.0, rule=rule
    )
    moved = propagate(
        z, t, roof, cell_height=1.0, spacing=2.0, method=method, surface_rule=rule
    )
    assert_allclose(moved.subsidence, sub, rtol=0, atol=1e-15)
    assert_allclose(moved.displacement_x, ux, rtol=0, atol=1e-15)
    assert_allclose(moved.displacement_y, uy, rtol=0, atol=1e-15)
    # the FFT of each plate's shares: round-off of a few ulps of the volume
    assert moved.outside_volume == pytest.approx(outside * 4.0, abs=4e-14)


@pytest.mark.parametrize("rule", SURFACE_RULES)
@pytest.mark.parametrize("seed", range(4))
def test_volume_conserved_under_rugged_topography(seed, rule):
    rng = np.random.default_rng(seed)
    shape = (40, 50)
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    z = 200.0 + 30.0 * np.sin(x / 7.0) * np.cos(y / 5.0) + rng.uniform(0, 5, shape)
    t = np.zeros((4,) + shape)
    roof = np.zeros((4,) + shape)
    t[0, 5:15, 5:20] = 2.0
    roof[0] = 120.0
    t[1, 20:35, 30:45] = 1.5
    roof[1] = 150.0 + 0.5 * x  # an inclined seam
    t[2, 0:3, 45:50] = 0.7  # at the edge, most of it leaves the grid
    roof[2] = 170.0
    t[3, 25, 10] = 4.0
    roof[3] = z[25, 10] - 1.0
    moved = propagate(z, t, roof, cell_height=2.5, spacing=5.0, surface_rule=rule)
    total = math.fsum(t.ravel()) * 25.0
    assert moved.void_volume == pytest.approx(total, rel=1e-15)
    inside = math.fsum(moved.subsidence.ravel()) * 25.0
    assert inside + moved.outside_volume == pytest.approx(total, rel=1e-13)
    assert moved.outside_volume > 0.01 * total
    assert moved.subsidence.min() > -1e-15


@pytest.mark.parametrize("rule", SURFACE_RULES)
@pytest.mark.parametrize("seed", range(3))
def test_fast_paths_equal_the_march(seed, rule):
    rng = np.random.default_rng(seed)
    shape = (60, 70)
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    z = 100.0 + 12.0 * np.exp(-((x - 30) ** 2 + (y - 25) ** 2) / 300.0)
    z += rng.uniform(0, 2, shape)
    t = np.zeros((4,) + shape)
    roof = np.zeros((4,) + shape)
    t[0, 20:30, 20:40] = 1.0
    roof[0] = 20.0
    t[1, 40:45, 10:60] = rng.uniform(0.5, 1.0, (5, 50))
    roof[1] = 40.0 + 0.4 * x  # many void plates
    t[2, 10, 50] = 3.0
    roof[2] = 60.0
    # shallow voids inside the relief band, several to a row and a plate
    t[3] = np.where(rng.uniform(size=shape) > 0.9, rng.uniform(0.1, 1.0, shape), 0.0)
    roof[3] = z - rng.uniform(0.0, 10.0, shape)
    march = propagate(z, t, roof, 1.0, method="march", surface_rule=rule)
    for method in ("fft", "auto"):
        fast = propagate(z, t, roof, 1.0, method=method, surface_rule=rule)
        scale = march.subsidence.max()
        assert_allclose(fast.subsidence, march.subsidence, rtol=0, atol=1e-12 * scale)
        assert_allclose(
            fast.displacement_x,
            march.displacement_x,
            rtol=0,
            atol=1e-12 * np.abs(march.displacement_x).max(),
        )
        assert fast.outside_volume == pytest.approx(
            march.outside_volume, rel=1e-9, abs=1e-12
        )


# -- symmetry ---------------------------------------------------------------------
@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_mirror_symmetry(rule):
    rng = np.random.default_rng(7)
    shape = (15, 17)
    z = rng.uniform(0, 10, shape)
    z = z + z[:, ::-1]  # symmetric about the middle column
    t = np.zeros(shape)
    t[5:10, 4:13] = rng.uniform(0, 1, (5, 9))
    t = t + t[:, ::-1]
    roof = z.min() - 12.0
    moved = propagate(z, t, roof, 1.0, surface_rule=rule)
    assert_allclose(moved.subsidence, moved.subsidence[:, ::-1], rtol=0, atol=1e-15)
    assert_allclose(
        moved.displacement_x, -moved.displacement_x[:, ::-1], rtol=0, atol=1e-15
    )
    assert_allclose(
        moved.displacement_y, moved.displacement_y[:, ::-1], rtol=0, atol=1e-15
    )
    # and the transpose of the problem is the transpose of the answer
    moved_t = propagate(z.T, t.T, roof, 1.0, surface_rule=rule)
    assert_allclose(moved_t.subsidence, moved.subsidence.T, rtol=0, atol=1e-15)
    assert_allclose(moved_t.displacement_x, moved.displacement_y.T, rtol=0, atol=1e-15)


# -- horizontal displacement ----------------------------------------------------------
def test_flux_vector_rule_on_the_lattice():
    # Per unit void, u_x(E) = a/(8b) [(p_B + p_D) - (p_A + p_C)] with the p's
    # the corner-centred plate just below the (flat) surface.
    n, a, b = 8, 3.0, 2.0
    size = n + 3
    c = size // 2
    moved = propagate(
        np.zeros((size, size)),
        unit_void((size, size), c, c),
        -n * b,
        b,
        spacing=a,
        method="march",
    )
    below = np.outer(binomial_kernel(n - 1), binomial_kernel(n - 1))
    corners = np.zeros((size + 1, size + 1))
    lo = c - (n - 1) // 2
    corners[lo : lo + n, lo : lo + n] = below
    plus_x = corners[:-1, 1:] + corners[1:, 1:]
    minus_x = corners[:-1, :-1] + corners[1:, :-1]
    expected = a / (8 * b) * (plus_x - minus_x)
    assert_allclose(moved.displacement_x, expected, rtol=0, atol=1e-17)
    assert_allclose(moved.displacement_y, expected.T, rtol=0, atol=1e-17)


def test_horizontal_displacement_continuum_limit():
    # u = (a^2 / 4b) dw/dx for a deep void; with a Gaussian trough of
    # variance n a^2 / 4 the ratio u / (x w) tends to -a^2/(4b sigma^2) = -1/(n b).
    n, a, b = 400, 1.0, 1.0
    h = reach(n) + 1
    size = 2 * h + 1
    moved = propagate(
        np.zeros((size, size)), unit_void((size, size), h, h), -n * b, b, spacing=a
    )
    w = moved.subsidence[h]
    ux = moved.displacement_x[h]
    x = (np.arange(size) - h) * a
    dwdx = np.gradient(w, a)
    near = np.abs(x) <= 2 * math.sqrt(n) / 2  # within two standard deviations
    # the lattice's exact difference and the continuum derivative agree to O(1/n)
    assert_allclose(
        ux[near],
        (a * a / (4 * b)) * dwdx[near],
        rtol=0,
        atol=3.0 / n * np.abs(ux).max(),
    )
    # the surface moves towards the void
    assert np.all(ux[x < 0][w[x < 0] > 1e-12] > 0)
    assert np.all(ux[x > 0][w[x > 0] > 1e-12] < 0)


def test_surface_trough_tends_to_gaussian():
    n = 400
    h = reach(n) + 1
    size = 2 * h + 1
    moved = propagate(
        np.zeros((size, size)), unit_void((size, size), h, h), -float(n), 1.0
    )
    x = np.arange(size) - h
    sigma2 = n / 4.0
    var = (moved.subsidence.sum(axis=0) * x**2).sum()
    assert var == pytest.approx(sigma2, rel=1e-12)
    gauss = np.exp(-(x**2) / (2 * sigma2)) / math.sqrt(2 * math.pi * sigma2)
    assert_allclose(
        moved.subsidence.sum(axis=0), gauss, rtol=0, atol=2.0 / n * gauss.max()
    )


# -- how cells meet the land surface -----------------------------------------------
def test_rules_agree_on_a_flat_surface():
    void = unit_void((11, 11), 5, 5)
    nearest = propagate(np.zeros((11, 11)), void, -6.0, 1.0, surface_rule="nearest")
    linear = propagate(np.zeros((11, 11)), void, -6.0, 1.0, surface_rule="linear")
    assert_array_equal(linear.subsidence, nearest.subsidence)
    assert_array_equal(linear.displacement_x, nearest.displacement_x)


@pytest.mark.parametrize("slope", (0.1, 0.3, 0.7))
def test_uniform_void_under_a_uniform_slope(slope):
    # The exact answer of the continuum is w = t everywhere. The nearest-plate
    # rule makes a terrace of every plate the slope crosses and leaves a
    # ripple of a quarter of t at each step; the linear rule leaves a ripple
    # of about slope / 4 (slope in plates per cell).
    shape = (40, 200)
    z = np.tile(slope * np.arange(shape[1]), (shape[0], 1))
    t = np.ones(shape)
    middle = np.s_[20, 60:140]
    nearest = propagate(z, t, -60.0, 1.0, surface_rule="nearest").subsidence[middle]
    assert np.abs(nearest - 1.0).max() == pytest.approx(0.25, abs=2e-3)
    linear = propagate(z, t, -60.0, 1.0, surface_rule="linear").subsidence[middle]
    assert np.abs(linear - 1.0).max() <= slope / 4 + 5e-3
    # both keep the mean
    assert linear.mean() == pytest.approx(1.0, abs=0.01)


def test_engine_rejects_unknown_surface_rule():
    with pytest.raises(ValueError, match="surface_rule"):
        propagate(np.zeros((4, 4)), np.ones((4, 4)), -2.0, 1.0, surface_rule="cubic")


# -- helpers and bad input ------------------------------------------------------------
def test_void_in_surface_plate_subsides_in_place():
    z = np.zeros((3, 3))
    moved = propagate(z, unit_void((3, 3), 1, 1), 0.0, 1.0)
    assert_array_equal(moved.subsidence, unit_void((3, 3), 1, 1))
    assert_array_equal(moved.displacement_x, np.zeros((3, 3)))
    # 0.3 plates down: 0.85 of it in place, 0.15 two plates down
    moved = propagate(z, unit_void((3, 3), 1, 1), -0.3, 1.0)
    two = np.outer([1.0, 2.0, 1.0], [1.0, 2.0, 1.0]) / 16.0
    want = 0.85 * unit_void((3, 3), 1, 1) + 0.15 * two
    assert_allclose(moved.subsidence, want, rtol=0, atol=1e-16)


def test_no_void_is_no_movement():
    moved = propagate(np.zeros((4, 4)), np.zeros((4, 4)), -3.0, 1.0)
    assert_array_equal(moved.subsidence, 0.0)
    assert moved.void_volume == 0.0


def test_engine_rejects_bad_shapes():
    with pytest.raises(ValueError, match="surface must be 2-D"):
        propagate(np.zeros(4), np.zeros(4), -1.0, 1.0)
    with pytest.raises(ValueError, match="shape of the surface"):
        propagate(np.zeros((4, 4)), np.zeros((3, 4)), -1.0, 1.0)
    with pytest.raises(ValueError, match="method"):
        propagate(np.zeros((4, 4)), np.zeros((4, 4)), -1.0, 1.0, method="magic")
    medium = Medium.over(np.zeros((4, 4)), 1.0)
    with pytest.raises(ValueError, match="one value per void"):
        propagate_at(np.zeros((4, 4)), Voids([1, 2], [0.0], [1.0, 1.0]), medium)
    with pytest.raises(ValueError, match="nodes must lie"):
        propagate_at(np.zeros((4, 4)), Voids([16], [0.0], [1.0]), medium)
    with pytest.raises(TypeError, match="medium must be a Medium"):
        propagate_at(np.zeros((4, 4)), Voids([1], [0.0], [1.0]), 1.0)


@pytest.mark.parametrize("strips", [2, 3, 5])
def test_continuum_band_strips_change_no_number(monkeypatch, strips):
    """The band climbed in strips of rows (threads) gives the very numbers of one."""
    from landlab_subsidence.engine import _kernels

    rng = np.random.default_rng(7)
    shape = (330, 60)
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    z = 40.0 * np.sin(x / 17.0) * np.cos(y / 23.0) + rng.uniform(0.0, 3.0, shape)
    t = np.zeros((2,) + shape)
    roof = np.zeros((2,) + shape)
    t[0, 40:110, 20:70] = 1.0
    roof[0] = -60.0
    t[1] = np.where(rng.uniform(size=shape) > 0.95, 0.5, 0.0)
    roof[1] = z - rng.uniform(5.0, 50.0, shape)

    def run(n):
        monkeypatch.setattr(_kernels, "_band_threads", lambda: n)
        monkeypatch.setattr(_kernels, "_BAND_MIN_WORK", 0)
        monkeypatch.setattr(_kernels, "_pool", None)
        return propagate(z, t, roof, 1.0, surface_rule="continuum")

    one, many = run(1), run(strips)
    assert_array_equal(many.subsidence, one.subsidence)
    assert_array_equal(many.displacement_x, one.displacement_x)
    assert_array_equal(many.displacement_y, one.displacement_y)
    assert many.outside_volume == one.outside_volume


def test_warm_up_compiles_every_kernel():
    import numba

    from landlab_subsidence.engine import _kernels
    from landlab_subsidence.engine import warm_up

    assert warm_up() >= 0.0
    # the kernels the engine calls from Python (the others are compiled
    # into them)
    names = [*_kernels.__all__, "_band_open", "_band_pass"]
    kernels = [getattr(_kernels, name) for name in names]
    kernels = [k for k in kernels if isinstance(k, numba.core.registry.CPUDispatcher)]
    assert len(kernels) == 14
    assert [k.__name__ for k in kernels if not k.signatures] == []


def test_warm_up_leaves_nothing_to_compile_for_a_component_step():
    # what the first step of a later process would otherwise compile (a
    # window inside the grid passes views, not copies, to the kernels)
    import numba
    from landlab import RasterModelGrid

    from landlab_subsidence import FiniteCellSubsidence
    from landlab_subsidence.engine import _kernels
    from landlab_subsidence.engine import warm_up

    warm_up()
    kernels = [
        k
        for k in vars(_kernels).values()
        if isinstance(k, numba.core.registry.CPUDispatcher)
    ]
    before = {k.__name__: len(k.signatures) for k in kernels}
    for relief in (0.0, 3.0):
        grid = RasterModelGrid((40, 50), xy_spacing=10.0)
        z = 100.0 + relief * np.sin(grid.x_of_node / 30.0)
        grid.add_field("topographic__elevation", z, at="node")
        x, y = grid.x_of_node, grid.y_of_node
        for rule in ("continuum", "nearest", "linear"):
            sub = FiniteCellSubsidence(grid, cell_height=5.0, surface_rule=rule)
            sub.add_void(np.where((abs(x - 250) < 60) & (abs(y - 200) < 50), 2.0, 0.0),
                         40.0)  # fmt: skip
            sub.run_one_step(1.0)
    assert {k.__name__: len(k.signatures) for k in kernels} == before


@pytest.mark.parametrize("depth", [40.0, 41.0, 120.0])
def test_flat_ground_shortcut_is_the_general_climb_bit_for_bit(monkeypatch, depth):
    # flat ground whose surface lies in a node-centred plate takes one FFT and
    # one fused pass for its last two plates; the general climb must give the
    # very same numbers, and the march the same to round-off
    from landlab_subsidence.engine import _kernels
    from landlab_subsidence.engine import migration

    rng = np.random.default_rng(1)
    z = np.zeros((120, 130))
    void = np.zeros((2, 120, 130))
    void[:, 40:70, 50:90] = rng.random((2, 30, 40))
    roof = np.full(void.shape, -depth)
    roof[1] -= 21.0
    taken = []
    fused = _kernels.flat_top
    monkeypatch.setattr(
        _kernels, "flat_top", lambda *args: taken.append(1) or fused(*args)
    )
    fast = propagate(z, void, roof, 1.0)
    assert taken == [1]
    monkeypatch.setattr(migration, "_flat_anchor", lambda *args: None)
    general = propagate(z, void, roof, 1.0)
    assert taken == [1]
    for name in ("subsidence", "displacement_x", "displacement_y"):
        assert_array_equal(getattr(fast, name), getattr(general, name))
    assert fast.outside_volume == general.outside_volume
    march = propagate(z, void, roof, 1.0, method="march")
    assert_allclose(fast.subsidence, march.subsidence, rtol=0, atol=1e-14)
    assert_allclose(fast.displacement_x, march.displacement_x, rtol=0, atol=1e-14)


def test_the_relief_band_stays_inside_its_window():
    # a band step spreads as far as two lattice steps: a void 8 plates down
    # under 6 plates of relief, on a grid far wider than its trough, sends
    # nothing beyond the grid (a window sized for the lattice alone sent
    # 6.6e-6 of the void out of it)
    y, x = np.mgrid[0:41, 0:41]
    z = 3.0 * np.sin(x / 4.0) * np.cos(y / 5.0)
    void = np.zeros(z.shape)
    void[20, 20] = 1.0
    moved = propagate(z, void, z[20, 20] - 8.0, 1.0)
    assert moved.outside_volume <= 1e-20 * moved.void_volume
    assert moved.subsidence.sum() == pytest.approx(1.0, rel=1e-14, abs=0)


# --------------------------------------------------------------------------
# the slip of sloping ground (Medium.slope_slip_coefficient)
# --------------------------------------------------------------------------


def slip_case(seed):
    """A random smooth surface and two voids at random depths under it."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:40, 0:50] * 10.0
    kx, ky, phase = rng.uniform(0.005, 0.02, 3)
    z = (
        300.0
        + 40.0 * np.sin(kx * x + phase) * np.cos(ky * y)
        + rng.uniform(-0.3, 0.3) * x
    )
    voids = [
        Voids.from_arrays(
            np.where((abs(x - cx) < 80) & (abs(y - cy) < 60), t, 0.0), roof
        )  # fmt: skip
        for cx, cy, t, roof in zip(
            rng.uniform(150, 350, 2),
            rng.uniform(120, 270, 2),
            rng.uniform(1, 3, 2),
            rng.uniform(50, 150, 2),
            strict=True,
        )  # fmt: skip
    ]
    return z, voids


def test_slope_slip_is_nil_on_flat_ground():
    z = np.zeros((30, 30))
    voids = Voids.from_arrays(np.pad(np.ones((6, 6)), 12), -40.0)
    plain = propagate_at(z, voids, Medium.over(z, 5.0, 10.0))
    slip = propagate_at(z, voids, Medium.over(z, 5.0, 10.0, slope_slip_coefficient=0.7))
    assert_array_equal(slip.subsidence, plain.subsidence)
    assert_array_equal(slip.displacement_x, plain.displacement_x)
    assert slip.slip_volume == 0.0


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_slope_slip_on_a_uniform_slope_is_down_the_slope(rule):
    # z rises by s per metre towards +x and +y: tan(phi) = s sqrt(2); the
    # slip moves D W s down each axis and lowers by D W tan(phi)**2. On the
    # grid's edge the surface continues flat beyond it (as the engine takes
    # it), so the slope across the edge, and the slip along it, is half
    s, d = 0.2, 0.6
    y, x = np.mgrid[0:30, 0:40] * 10.0
    z = s * (x + y)
    voids = Voids.from_arrays(np.where((x > 100) & (x < 300) & (y > 80) & (y < 220),
                                       2.0, 0.0), -100.0)  # fmt: skip
    plain = propagate_at(z, voids, Medium.over(z, 5.0, 10.0, rule))
    slip = propagate_at(z, voids, Medium.over(z, 5.0, 10.0, rule,
                                              slope_slip_coefficient=d))  # fmt: skip
    slope = np.full(z.shape, s)
    slope_x, slope_y = slope.copy(), slope.copy()
    slope_x[:, [0, -1]] /= 2.0
    slope_y[[0, -1], :] /= 2.0
    w = plain.subsidence
    assert_allclose(slip.displacement_x - plain.displacement_x, -d * w * slope_x,
                    rtol=1e-12, atol=1e-15)  # fmt: skip
    assert_allclose(slip.displacement_y - plain.displacement_y, -d * w * slope_y,
                    rtol=1e-12, atol=1e-15)  # fmt: skip
    lowered = d * w * (slope_x**2 + slope_y**2)
    assert_allclose(slip.subsidence - w, lowered, rtol=1e-12, atol=1e-15)
    assert slip.slip_volume == pytest.approx(100.0 * lowered.sum(), rel=1e-12)


@pytest.mark.parametrize("seed", range(8))
def test_slope_slip_keeps_troughs_adding(seed):
    # linear in W over a given land surface: two voids' movement is the sum
    # of each one's, slip and all, on rugged ground
    z, (one, two) = slip_case(seed)
    medium = Medium.over(z, 5.0, 10.0, slope_slip_coefficient=0.5)
    both = propagate_at(z, one + two, medium)
    apart = [propagate_at(z, v, medium) for v in (one, two)]
    for name in ("subsidence", "displacement_x", "displacement_y"):
        total = getattr(apart[0], name) + getattr(apart[1], name)
        assert_allclose(getattr(both, name), total, rtol=0, atol=1e-12, err_msg=name)
    assert both.slip_volume == pytest.approx(
        apart[0].slip_volume + apart[1].slip_volume, rel=1e-12
    )
    # the budget: what subsides on the grid is the void, less what left it,
    # plus what slid
    inside = both.subsidence.sum() * 100.0
    expected = both.void_volume - both.outside_volume + both.slip_volume
    assert inside == pytest.approx(expected, rel=1e-12)


def test_slope_slip_is_checked():
    with pytest.raises(ValueError, match="slope_slip_coefficient must be a positive"):
        Medium.over(np.zeros((3, 3)), 1.0, slope_slip_coefficient=-0.1)


@pytest.mark.parametrize("rule", SURFACE_RULES)
@pytest.mark.parametrize("method", ["march", "fft", "auto"])
def test_a_share_above_the_rounded_surface_plate_is_captured(rule, method):
    # a void opening at ground 1.93 plates below the top is shared between
    # plates -2 and 0, while the nearest rule rounds that ground to plate -2:
    # the share at plate 0 lay above every level of its window, and the
    # summit, taken from the levels alone, dropped it (3.4 % of the void)
    surface = np.tile(100.0 - 1.932 * np.arange(10.0)[:, None] / 9.0, (1, 3))
    void = np.zeros(surface.shape)
    void[9, 0] = 1.0
    moved = propagate(surface, void, surface, 1.0, surface_rule=rule, method=method)
    total = moved.subsidence.sum() + moved.outside_volume
    assert total == pytest.approx(1.0, rel=1e-12)
