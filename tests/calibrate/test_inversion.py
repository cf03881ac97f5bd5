"""From measured subsidence back to the voids: infer_voids."""

import warnings

import numpy as np
import pytest
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal
from scipy.stats import chi2

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.calibrate import Survey
from landlab_subsidence.calibrate import inversion
from landlab_subsidence.calibrate.inversion import infer_voids
from landlab_subsidence.calibrate.inversion import scan_roof_depth
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at

SHAPE, SPACING, ROOF = (40, 48), 10.0, -70.0
CENTRES = ((140.0, 200.0), (330.0, 170.0))


def ground(relief=0.0):
    grid = RasterModelGrid(SHAPE, xy_spacing=SPACING)
    x, y = grid.x_of_node, grid.y_of_node
    grid.add_field(
        "topographic__elevation",
        relief * np.sin(x / 60.0) * np.cos(y / 80.0),
        at="node",
    )
    return grid


def two_panels(grid):
    """Two panels of known thickness: 2 m and 1.2 m."""
    x, y = grid.x_of_node, grid.y_of_node
    one = (abs(x - CENTRES[0][0]) < 50) & (abs(y - CENTRES[0][1]) < 40)
    two = (abs(x - CENTRES[1][0]) < 30) & (abs(y - CENTRES[1][1]) < 60)
    return np.where(one, 2.0, 0.0) + np.where(two, 1.2, 0.0)


def measured(relief, noise, seed=1, rule="continuum"):
    grid = ground(relief)
    truth = two_panels(grid)
    sub = FiniteCellSubsidence(
        grid, cell_height=5.0, subsidence_factor=0.8, surface_rule=rule
    )
    sub.add_void(truth, ROOF)
    sub.run_one_step(1.0)
    rng = np.random.default_rng(seed)
    w = grid.at_node["topographic__subsidence"]
    return truth, w + rng.normal(0.0, noise, w.size)


def mined_with_coefficient(b):
    """The two panels' run on flat ground with a horizontal coefficient:
    the grid (its fields the run's) and the true thickness."""
    grid = ground()
    truth = two_panels(grid)
    sub = FiniteCellSubsidence(grid, cell_height=5.0, subsidence_factor=0.8,
                               horizontal_coefficient=b)  # fmt: skip
    sub.add_void(truth, ROOF)
    sub.run_one_step(1.0)
    return grid, truth


def panel_of(grid):
    """Each node's nearer panel centre: 0 or 1."""
    x, y = grid.x_of_node, grid.y_of_node
    d = [np.hypot(x - cx, y - cy) for cx, cy in CENTRES]
    return (d[1] < d[0]).astype(int)


@pytest.mark.parametrize(
    "relief, rule",
    [(0.0, "continuum"), (8.0, "continuum"), (8.0, "nearest"), (8.0, "linear")],
)
def test_two_panels_are_found_again(relief, rule):
    # 5 mm of noise at every node: the volume within 5 %, each panel's within
    # 10 % and its centroid within a cell, and the misfit that of the noise;
    # under every surface rule over hills
    noise = 0.005
    truth, observed = measured(relief, noise, rule=rule)
    grid = ground(relief)
    found = infer_voids(grid, observed, ROOF, cell_height=5.0,
                        subsidence_factor=0.8, surface_rule=rule,
                        noise=noise)  # fmt: skip
    assert found.smoothing_rule == "discrepancy"
    assert found.converged
    assert found.thickness.min() >= 0.0
    assert found.volume == pytest.approx(truth.sum() * SPACING**2, rel=0.05)
    which = panel_of(grid)
    x, y = grid.x_of_node, grid.y_of_node
    for k in (0, 1):
        mine = which == k
        t, true = found.thickness[mine], truth[mine]
        assert t.sum() == pytest.approx(true.sum(), rel=0.10)
        for coord in (x[mine], y[mine]):
            centroid = np.sum(t * coord) / t.sum()
            assert abs(centroid - np.sum(true * coord) / true.sum()) < SPACING
    # the misfit is the noise's: chi-square per observation near 1
    assert found.chi_square == pytest.approx(1.0, abs=0.02)
    assert found.rms == pytest.approx(noise, rel=0.02)


def test_a_survey_of_points_and_a_given_smoothing():
    truth, observed = measured(0.0, 0.0)
    grid = ground()
    rng = np.random.default_rng(4)
    nodes = rng.choice(grid.number_of_nodes, 600, replace=False)
    # points half a cell off the nodes read the model between them
    x = np.clip(grid.x_of_node[nodes] + 5.0, 0.0, (SHAPE[1] - 1) * SPACING)
    y = grid.y_of_node[nodes]
    sub = FiniteCellSubsidence(ground(), cell_height=5.0, subsidence_factor=0.8)
    sub.add_void(truth, ROOF)
    sub.run_one_step(1.0)
    w = sub.grid.at_node["topographic__subsidence"].reshape(SHAPE)
    col = x / SPACING
    j = np.minimum(col.astype(int), SHAPE[1] - 2)
    f = col - j
    i = (y / SPACING).astype(int)
    values = (1 - f) * w[i, j] + f * w[i, j + 1]
    found = infer_voids(grid, Survey(x, y, values), ROOF, cell_height=5.0,
                        subsidence_factor=0.8, smoothing=1e-4)  # fmt: skip
    assert found.smoothing_rule == "given"
    assert found.smoothing == 1e-4
    # noise-free data: what is left is the smoothing's rounding of the panels'
    # edges, 0.1 % of the largest subsidence, and less with less smoothing
    assert found.rms < 2e-3 * values.max()
    assert found.volume == pytest.approx(truth.sum() * SPACING**2, rel=0.05)
    sharper = infer_voids(grid, Survey(x, y, values), ROOF, cell_height=5.0,
                          subsidence_factor=0.8, smoothing=1e-6)  # fmt: skip
    assert sharper.rms < found.rms


def test_the_medium_given_as_a_spec_finds_the_same_void():
    truth, observed = measured(8.0, 0.005)
    grid = ground(8.0)
    loose = infer_voids(grid, observed, ROOF, cell_height=5.0,
                        subsidence_factor=0.8, smoothing=1e-4)  # fmt: skip
    spec = infer_voids(grid, observed, ROOF, subsidence_factor=0.8,
                       smoothing=1e-4, medium=MediumSpec(cell_height=5.0))  # fmt: skip
    assert_array_equal(spec.thickness, loose.thickness)
    with pytest.raises(TypeError, match="not both"):
        infer_voids(grid, observed, ROOF, cell_height=5.0, smoothing=1e-4,
                    medium=MediumSpec(cell_height=5.0))  # fmt: skip


@pytest.mark.parametrize("choice", [{"smoothing": 1e-4}, {"noise": 0.005}, {}])
def test_no_subsidence_gives_no_void(choice):
    # under every way of choosing the smoothing: nothing subsided, nothing
    # mined, and no standard error of a volume that is not there
    grid = ground(8.0)
    found = infer_voids(grid, np.zeros(grid.number_of_nodes), ROOF,
                        cell_height=5.0, **choice)  # fmt: skip
    assert_array_equal(found.thickness, 0.0)
    assert found.volume == 0.0
    assert found.rms == 0.0
    assert found.volume_standard_error is None


def test_survey_points_beyond_the_grid_are_refused():
    grid = ground()
    survey = Survey(np.array([10.0, 1e6]), np.array([10.0, 10.0]), np.array([0.0, 0.1]))
    with pytest.raises(ValueError, match="observed: survey points lie outside"):
        infer_voids(grid, survey, ROOF, cell_height=5.0, smoothing=1e-4)


@pytest.mark.parametrize(
    "change, match",
    [
        ({"observed": np.ones(5)}, "observed must have one value per node"),
        ({"observed": np.full(SHAPE[0] * SHAPE[1], np.nan)}, "observed has no values"),
        ({"roof_elevation": 10.0}, "roof_elevation lies above the land surface"),
        ({"roof_elevation": "seam"}, "no field 'seam'"),
        ({"smoothing": -1.0}, "smoothing must be a positive"),
        ({"noise": 0.0}, "noise must be a positive"),
        ({"subsidence_factor": 1.5}, "subsidence_factor must be in"),
    ],
)
def test_bad_input_is_named(change, match):
    args = {"observed": np.zeros(SHAPE[0] * SHAPE[1]), "roof_elevation": ROOF}
    args.update(change)
    with pytest.raises(ValueError, match=match):
        infer_voids(ground(), args.pop("observed"), args.pop("roof_elevation"),
                    cell_height=5.0, **args)  # fmt: skip


def test_the_depth_scan_bounds_the_roof_from_below():
    # the roof lies 70 m down: deeper ones cannot make the trough as narrow
    # with a void nowhere negative; shallower ones can, with a tapered one
    truth, observed = measured(0.0, 0.005)
    scan = scan_roof_depth(ground(), observed, [-55.0, -70.0, -100.0], noise=0.005,
                           cell_height=5.0, subsidence_factor=0.8)  # fmt: skip
    assert_array_equal(scan.consistent, [True, True, False])
    assert scan.deepest_consistent == -70.0
    assert scan.chi_square[2] > 1.5
    # every consistent roof holds the void's volume, to 5 %
    volume = truth.sum() * SPACING**2
    assert np.all(np.abs(scan.volume[scan.consistent] / volume - 1.0) < 0.05)
    with pytest.raises(ValueError, match="smoothing: scan_roof_depth chooses it"):
        scan_roof_depth(ground(), observed, [-70.0], noise=0.005, smoothing=1.0)


def test_a_line_of_sight_map_is_inverted_with_the_horizontal_displacement():
    # an ascending track (heading -12 degrees, incidence 38): the satellite
    # sees the subsidence and the horizontal displacement U = b r grad(W)
    # along its line of sight; 5 mm of noise on it
    incidence, heading, b = 38.0, -12.0, 0.3
    grid, truth = mined_with_coefficient(b)
    i, h = np.radians(incidence), np.radians(heading)
    east, north, up = -np.sin(i) * np.cos(h), np.sin(i) * np.sin(h), np.cos(i)
    at = grid.at_node
    los = (east * at["topographic__horizontal_displacement_x"]
           + north * at["topographic__horizontal_displacement_y"]
           - up * at["topographic__subsidence"])  # fmt: skip
    rng = np.random.default_rng(5)
    observed = los + rng.normal(0.0, 0.005, los.size)
    found = infer_voids(ground(), observed, ROOF, cell_height=5.0,
                        subsidence_factor=0.8, horizontal_coefficient=b,
                        line_of_sight=(incidence, heading), noise=0.005)  # fmt: skip
    assert found.volume == pytest.approx(truth.sum() * SPACING**2, rel=0.05)
    assert found.chi_square == pytest.approx(1.0, abs=0.02)
    # each panel's centroid within a cell (measured 0.3 and 0.8 m)
    which, x = panel_of(grid), grid.x_of_node
    for k in (0, 1):
        mine = which == k
        t, true = found.thickness[mine], truth[mine]
        off = np.sum(t * x[mine]) / t.sum() - np.sum(true * x[mine]) / true.sum()
        assert abs(off) < SPACING
    # read as vertical alone (divided by cos(incidence)), the same map cannot
    # be explained to its noise (chi-square 1.32) and the void moves west,
    # away from the satellite's side, by about a cell (9 to 10 m)
    vertical = infer_voids(ground(), -observed / up, ROOF, cell_height=5.0,
                           subsidence_factor=0.8, noise=0.005 / up)  # fmt: skip
    assert vertical.chi_square > 1.2
    with pytest.raises(ValueError, match="line_of_sight: give horizontal_coefficient"):
        infer_voids(ground(), observed, ROOF, cell_height=5.0,
                    line_of_sight=(incidence, heading))  # fmt: skip


def test_an_ascending_and_a_descending_track_together():
    # each track sees the subsidence and the east-west movement with other
    # signs of the latter: together they hold the void to their noise
    b, tracks = 0.3, [(38.0, -12.0), (34.0, 192.0)]
    grid, truth = mined_with_coefficient(b)
    at = grid.at_node
    rng = np.random.default_rng(6)
    maps = []
    for incidence, heading in tracks:
        i, h = np.radians(incidence), np.radians(heading)
        east, north, up = -np.sin(i) * np.cos(h), np.sin(i) * np.sin(h), np.cos(i)
        los = (east * at["topographic__horizontal_displacement_x"]
               + north * at["topographic__horizontal_displacement_y"]
               - up * at["topographic__subsidence"])  # fmt: skip
        maps.append(los + rng.normal(0.0, 0.005, los.size))
    found = infer_voids(ground(), maps, ROOF, cell_height=5.0, subsidence_factor=0.8,
                        horizontal_coefficient=b, line_of_sight=tracks,
                        noise=0.005)  # fmt: skip
    assert found.residuals.size == 2 * grid.number_of_nodes
    assert found.volume == pytest.approx(truth.sum() * SPACING**2, rel=0.05)
    assert found.chi_square == pytest.approx(1.0, abs=0.02)
    with pytest.raises(ValueError, match="one map .* for each of the 2 lines"):
        infer_voids(ground(), maps[0], ROOF, cell_height=5.0,
                    horizontal_coefficient=b, line_of_sight=tracks)  # fmt: skip


TINY, TINY_ROOF, TINY_MU = (12, 12), -20.0, 1e-3


def tiny_ground(shape=TINY):
    grid = RasterModelGrid(shape, xy_spacing=SPACING)
    grid.add_zeros("topographic__elevation", at="node")
    return grid


def dense_operators(grid, roof, subsidence_factor):
    """``A`` built column by column from the engine, and the differences ``D``."""
    surface = grid.at_node["topographic__elevation"].reshape(grid.shape)
    medium = Medium.over(surface, 5.0, grid.dx)
    n = grid.number_of_nodes
    a = np.empty((n, n))
    for k in range(n):
        moved = propagate_at(surface, Voids([k], [roof], [1.0]), medium)
        a[:, k] = subsidence_factor * moved.subsidence.reshape(-1)
    index = np.arange(n).reshape(grid.shape)
    pairs = [(index[1:], index[:-1]), (index[:, 1:], index[:, :-1])]
    here = np.concatenate([p[0].reshape(-1) for p in pairs])
    there = np.concatenate([p[1].reshape(-1) for p in pairs])
    d = np.zeros((here.size, n))
    d[np.arange(here.size), here] = 1.0
    d[np.arange(here.size), there] = -1.0
    return a, d


def tiny_panel_inversion(**keywords):
    """A panel on the tiny grid, 5 mm of noise: the bound active around it."""
    grid = tiny_ground()
    x, y = grid.x_of_node, grid.y_of_node
    truth = np.where((abs(x - 55.0) < 25.0) & (abs(y - 55.0) < 20.0), 1.5, 0.0)
    sub = FiniteCellSubsidence(grid, cell_height=5.0, subsidence_factor=0.8)
    sub.add_void(truth, TINY_ROOF)
    sub.run_one_step(1.0)
    rng = np.random.default_rng(11)
    w = grid.at_node["topographic__subsidence"]
    observed = w + rng.normal(0.0, 0.005, w.size)
    found = infer_voids(tiny_ground(), observed, TINY_ROOF, cell_height=5.0,
                        subsidence_factor=0.8, smoothing=TINY_MU,
                        **keywords)  # fmt: skip
    return grid, observed, found


def test_the_volume_standard_error_is_the_posterior_on_the_free_nodes():
    # against sigma**2 c_F^T H_F^-1 c_F with A formed column by column from
    # the engine and H_F = (A^T A + mu D^T D) on the free nodes, by numpy
    grid, observed, found = tiny_panel_inversion(noise=0.005)
    # on the land surface before mining, as the inversion's
    a, d = dense_operators(tiny_ground(), TINY_ROOF, 0.8)
    # the dense A is the inversion's own model
    assert_allclose(a @ found.thickness, found.modelled, rtol=0, atol=1e-12)
    free = found.thickness > 0.0
    # the bound holds some nodes: the free set is neither empty nor all
    assert 0 < free.sum() < grid.number_of_nodes
    h = (a.T @ a + TINY_MU * d.T @ d)[np.ix_(free, free)]
    area = SPACING**2
    assert found.noise_level == 0.005
    west = grid.x_of_node < 55.0
    for region in (np.ones(grid.number_of_nodes, dtype=bool), west):
        c = np.where(region, area, 0.0)[free]
        expected = 0.005 * np.sqrt(c @ np.linalg.solve(h, c))
        volume, error = found.volume_in(region, rtol=1e-12)
        assert volume == pytest.approx(found.thickness[region].sum() * area, rel=1e-15)
        assert error == pytest.approx(expected, rel=1e-8)
    # the node ids of a region give the same as its mask
    assert found.volume_in(np.flatnonzero(west), rtol=1e-12) == pytest.approx(
        found.volume_in(west, rtol=1e-12), rel=1e-12
    )
    # the result's own, at the default rtol 1e-6: the variance's error is of
    # the order of the square of that (measured 1e-11)
    c = np.full(free.sum(), area)
    expected = 0.005 * np.sqrt(c @ np.linalg.solve(h, c))
    assert found.volume_standard_error == pytest.approx(expected, rel=1e-8)
    # without a noise level it scales with the rms residual instead
    alone = infer_voids(tiny_ground(), observed, TINY_ROOF, cell_height=5.0,
                        subsidence_factor=0.8, smoothing=TINY_MU)  # fmt: skip
    assert alone.noise_level == alone.rms
    assert_array_equal(alone.thickness, found.thickness)
    assert alone.volume_standard_error == pytest.approx(
        expected * alone.rms / 0.005, rel=1e-8
    )


@pytest.mark.parametrize("formed", [True, False])
def test_a_few_observations_give_the_posterior_too(formed, monkeypatch):
    # 30 levelled nodes over a panel of 20 x 20, far fewer than the free
    # nodes: A is formed row by row (or, with no rows allowed, stays
    # matrix-free) and the standard error's gradients are preconditioned by
    # the smoothing's part; both against the dense posterior
    # sigma**2 c_F^T H_F^-1 c_F by numpy
    if not formed:
        monkeypatch.setattr(inversion, "_FORMED_ROWS", 0)
    grid = tiny_ground((20, 20))
    x, y = grid.x_of_node, grid.y_of_node
    truth = np.where((abs(x - 95.0) < 50.0) & (abs(y - 95.0) < 40.0), 1.5, 0.0)
    a, d = dense_operators(grid, TINY_ROOF, 0.8)
    rng = np.random.default_rng(5)
    nodes = np.sort(rng.choice(grid.number_of_nodes, 30, replace=False))
    a = a[nodes]
    observed = a @ truth + rng.normal(0.0, 0.005, nodes.size)
    found = infer_voids(grid, Survey(x[nodes], y[nodes], observed), TINY_ROOF,
                        cell_height=5.0, subsidence_factor=0.8, smoothing=TINY_MU,
                        noise=0.005)  # fmt: skip
    assert_allclose(a @ found.thickness, found.modelled, rtol=0, atol=1e-12)
    free = found.thickness > 0.0
    assert 200 < free.sum() < grid.number_of_nodes
    h = (a.T @ a + TINY_MU * d.T @ d)[np.ix_(free, free)]
    everywhere = np.ones(grid.number_of_nodes, dtype=bool)
    for region in (everywhere, x < 95.0):
        c = np.where(region, SPACING**2, 0.0)[free]
        expected = 0.005 * np.sqrt(c @ np.linalg.solve(h, c))
        assert found.volume_in(region, rtol=1e-12)[1] == pytest.approx(
            expected, rel=1e-8
        )
    # preconditioned, the gradients take about as many iterations as there
    # are observations (measured 29); without it, twice as many (61)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found.volume_in(everywhere, maxiter=35)


def test_the_spread_over_repeated_noise_is_the_linearised_estimators():
    # a thick, smooth void (1 m to 1.5 m everywhere: the bound never active)
    # under 200 realisations of 5 mm of noise, a fixed smoothing: the estimate
    # is linear in the data, t = H^-1 A^T d, so a volume c^T t scatters by
    # the "sandwich" sigma**2 c^T H^-1 A^T A H^-1 c, not by the posterior
    # sigma**2 c^T H^-1 c the standard error gives (which adds what the
    # smoothing's prior leaves unknown). For the total volume the two are
    # within 6 % (the roughness says nothing of a constant thickness); for
    # a block of 2 x 2 nodes the posterior is 1.74 times the sandwich
    shape, roof, mu, noise, count = (10, 10), -10.0, 1e-2, 0.005, 200
    grid = tiny_ground(shape)
    x, y = grid.x_of_node, grid.y_of_node
    truth = 1.0 + 0.5 * np.exp(-((x - 45.0) ** 2 + (y - 45.0) ** 2) / 800.0)
    block = (abs(x - 45.0) < 10.0) & (abs(y - 45.0) < 10.0)
    a, d = dense_operators(grid, roof, 0.8)
    w = a @ truth
    h = a.T @ a + mu * d.T @ d
    rng = np.random.default_rng(12)
    totals, blocks, errors = [], [], []
    for _ in range(count):
        observed = w + rng.normal(0.0, noise, w.size)
        found = infer_voids(tiny_ground(shape), observed, roof, cell_height=5.0,
                            subsidence_factor=0.8, smoothing=mu,
                            noise=noise)  # fmt: skip
        assert found.thickness.min() > 0.5
        totals.append(found.volume)
        blocks.append(found.thickness[block].sum() * SPACING**2)
        errors.append(found.volume_standard_error)
    # (count - 1) s**2 / variance is chi-square with count - 1 degrees of
    # freedom: within its 3-sigma (0.135 % and 99.865 %) quantiles
    low, high = chi2.ppf([0.00135, 0.99865], count - 1)
    for region, volumes in ((np.ones(x.size, dtype=bool), totals), (block, blocks)):
        c = np.where(region, SPACING**2, 0.0)
        hc = np.linalg.solve(h, c)
        sandwich = noise**2 * float(hc @ a.T @ a @ hc)
        posterior = noise**2 * float(c @ hc)
        spread = (count - 1) * np.var(volumes, ddof=1)
        assert low < spread / sandwich < high
        # the mean is the noise-free estimate's, within 3 standard errors
        expected = float(hc @ a.T @ w)
        assert abs(np.mean(volumes) - expected) < 3.0 * np.sqrt(sandwich / count)
        if region.all():
            # every node free, so every standard error is the posterior's
            assert_allclose(errors, np.sqrt(posterior), rtol=1e-8)
        else:
            # the Monte Carlo tells the two apart: the posterior is outside
            assert spread / posterior < low
            assert found.volume_in(region, rtol=1e-12)[1] == pytest.approx(
                np.sqrt(posterior), rel=1e-8
            )


def test_volume_in_names_a_bad_region():
    grid, _, found = tiny_panel_inversion()
    n = grid.number_of_nodes
    for region, match in (
        (np.ones(n), "region must be a mask .* got dtype float64"),
        (np.ones(n - 1, dtype=bool), r"region must be a mask .* \(144\)"),
        (np.ones((n, 2), dtype=bool), "region must be a mask"),
        (np.array([0, n]), r"region: node ids must be in \[0, 144\)"),
        (np.array([-1, 3]), "region: node ids must be in"),
        (np.array([3, 3]), "region: node ids must each be given once"),
        (np.ones((2, 2), dtype=int), "region must be a mask .* 1-D array of node ids"),
    ):
        with pytest.raises(ValueError, match=match):
            found.volume_in(region)
    with pytest.raises(ValueError, match="rtol must be a positive"):
        found.volume_in(np.ones(n, dtype=bool), rtol=0.0)
    with pytest.raises(ValueError, match="maxiter must be a positive integer"):
        found.volume_in(np.ones(n, dtype=bool), maxiter=0)
    # a solve cut short warns, and gives less than the converged variance:
    # conjugate gradients from zero approach it from below
    everywhere = np.ones(n, dtype=bool)
    with pytest.warns(RuntimeWarning, match="the standard error is a lower bound"):
        _, short = found.volume_in(everywhere, rtol=1e-12, maxiter=2)
    assert 0.0 < short < found.volume_in(everywhere, rtol=1e-12)[1]
    # the grid's shape is a mask too; a region of nodes at the bound alone
    # has no standard error; nor has an inversion that found no void
    mask = np.ones(TINY, dtype=bool)
    assert found.volume_in(mask) == found.volume_in(mask.reshape(-1))
    bound = np.flatnonzero(found.thickness == 0.0)[:3]
    assert found.volume_in(bound) == (0.0, None)
    nothing = infer_voids(tiny_ground(), np.zeros(n), TINY_ROOF, cell_height=5.0,
                          smoothing=TINY_MU)  # fmt: skip
    assert nothing.volume == 0.0
    assert nothing.volume_standard_error is None
    assert nothing.volume_in(mask) == (0.0, None)


def test_progress_reports_each_stage_and_changes_nothing():
    reports = []
    _, observed, found = tiny_panel_inversion(
        noise=0.005, progress=lambda *r: reports.append(r)
    )
    _, _, quiet = tiny_panel_inversion(noise=0.005)
    assert_array_equal(found.thickness, quiet.thickness)
    assert found.volume_standard_error == quiet.volume_standard_error
    assert reports[:2] == [("inversion", 0, 1), ("inversion", 1, 1)]
    # the conjugate gradients' iterations, counted with no total
    errors = reports[2:]
    assert len(errors) > 2
    assert errors == [("standard error", k, None) for k in range(len(errors))]
    # the discrepancy principle's search, a solve at a time, at most 20
    reports.clear()
    infer_voids(tiny_ground(), observed, TINY_ROOF, cell_height=5.0,
                subsidence_factor=0.8, noise=0.005,
                progress=lambda *r: reports.append(r))  # fmt: skip
    search = [r for r in reports if r[0] == "discrepancy search"]
    assert 2 <= len(search) <= 21
    assert search == [("discrepancy search", k, 20) for k in range(len(search))]
    assert reports[len(search)][0] == "standard error"
    with pytest.raises(TypeError, match="progress must be a bool, None or a callable"):
        infer_voids(tiny_ground(), observed, TINY_ROOF, progress="yes")


def test_the_depth_scan_reports_a_roof_at_a_time():
    _, observed, _ = tiny_panel_inversion()
    reports = []
    scan_roof_depth(tiny_ground(), observed, [-15.0, -20.0], noise=0.005,
                    cell_height=5.0, subsidence_factor=0.8,
                    progress=lambda *r: reports.append(r))  # fmt: skip
    scan = [r for r in reports if r[0] == "depth scan"]
    assert scan == [("depth scan", k, 2) for k in range(3)]
    # each roof's own inversion between
    assert {r[0] for r in reports} == {
        "depth scan", "discrepancy search", "standard error"
    }
