"""The medium: decided once per land surface, its voids shared between plates."""

import dask
import dask.array as da
import numpy as np
import pytest
from hypothesis import Phase
from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.calibrate import fit_medium
from landlab_subsidence.datasets.chunked import chunked_propagate
from landlab_subsidence.engine import SURFACE_RULES
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate
from landlab_subsidence.engine.lattice import cell_mean_levels


def test_shares_put_the_mean_number_of_migrations_at_the_roof():
    rng = np.random.default_rng(5)
    top, b = 12.3, 0.7
    n = 4000
    roof = top - b * rng.uniform(0.0, 40.0, n)
    surface = np.full((1, n), top)
    medium = Medium(b, 1.0, "nearest", top)
    shares = medium.shares(Voids(np.arange(n), roof, np.ones(n)), surface)
    assert np.all(shares.plate % 2 == 0)
    assert np.all(np.diff(shares.plate) >= 0)
    # each void's thickness is kept, and its mean plate is its roof's
    assert_allclose(np.bincount(shares.col, shares.thickness), 1.0, rtol=0, atol=1e-15)
    mean = np.bincount(shares.col, shares.thickness * shares.plate)
    assert_allclose(mean, (roof - top) / b, rtol=0, atol=1e-12)
    # two even plates next to each other at most
    for k in range(0, n, 97):
        plates = shares.plate[shares.col == k]
        assert plates.size in (1, 2) and np.ptp(plates) in (0, 2)


def test_a_roof_on_an_even_plate_is_wholly_in_it():
    medium = Medium(0.1, 1.0, "nearest", 0.0)
    # -0.4 / 0.1 is 4 plates only to round-off
    shares = medium.shares(Voids([0, 1], [-0.4, -0.3], [1.0, 1.0]), np.zeros((1, 2)))
    assert_array_equal(shares.plate, [-4, -4, -2])
    assert_array_equal(shares.thickness, [1.0, 0.5, 0.5])


def test_a_roof_above_the_surface_opens_at_the_surface():
    medium = Medium(1.0, 1.0, "linear", 0.0)
    surface = np.array([[-3.0]])
    shares = medium.shares(Voids([0], [5.0], [2.0]), surface)
    assert_array_equal(shares.plate, [-4, -2])
    assert_array_equal(shares.thickness, [1.0, 1.0])


def test_band_start_is_under_the_lowest_cell_mean_anywhere():
    rng = np.random.default_rng(2)
    for _ in range(50):
        z = rng.normal(0.0, 3.0, (7, 9))
        b = rng.uniform(0.3, 2.0)
        medium = Medium.over(z, b)
        lowest = cell_mean_levels(np.pad(z, 2, mode="edge"), z.max(), b).min()
        assert medium.band_start % 2 == 0
        assert medium.band_start <= lowest - 0.5 < medium.band_start + 2
        assert medium.top == z.max()


def test_over_flat_ground_the_lattice_alone():
    for rule in ("continuum", "nearest", "linear"):
        medium = Medium.over(np.full((4, 4), 7.0), 1.0, surface_rule=rule)
        assert medium.band_start is None
        assert medium.rule == ("nearest" if rule == "continuum" else rule)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"cell_height": 0.0}, "cell_height"),
        ({"spacing": -1.0}, "spacing"),
        ({"surface_rule": "cubic"}, "surface_rule"),
        ({"band_start": -3}, "band_start"),
        ({"surface_rule": "nearest", "band_start": -4}, "band_start"),
    ],
)
def test_bad_medium_is_refused_naming_the_parameter(kwargs, match):
    args = {"cell_height": 1.0, "spacing": 1.0, "surface_rule": "continuum", "top": 0.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        Medium(**args)


def test_voids_must_have_one_value_each():
    with pytest.raises(ValueError, match="one value per void"):
        Voids([0, 1], [-1.0], [1.0, 1.0])
    assert len(Voids([0, 1], [-1.0, -2.0], [1.0, 0.0])) == 1


# -- properties: one medium, whatever path computes it ---------------------------
GROUNDS = ("flat", "slope", "rugged")


def ground(kind, shape, b, rng):
    """A land surface: flat, a uniform slope or rugged, a few plates of relief."""
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    if kind == "flat":
        return np.full(shape, rng.uniform(-50.0, 50.0))
    if kind == "slope":
        gx, gy = rng.uniform(-0.6, 0.6, 2) * b
        return gx * x + gy * y
    relief = rng.uniform(0.5, 6.0) * b
    phase = rng.uniform(0.0, 2 * np.pi, 2)
    z = np.sin(x / rng.uniform(2.0, 6.0) + phase[0]) * np.cos(
        y / rng.uniform(2.0, 6.0) + phase[1]
    )
    return relief * z + 0.2 * b * rng.random(shape)


def random_voids(surface, b, rng, count):
    """``count`` voids (points or small blocks), roofs off the plates."""
    shape = surface.shape
    thickness = np.zeros((count,) + shape)
    roof = np.zeros((count,) + shape)
    for k in range(count):
        r, c = rng.integers(0, shape[0]), rng.integers(0, shape[1])
        h, w = rng.integers(1, 4, 2)
        thickness[k, r : r + h, c : c + w] = rng.uniform(0.1, 3.0)
        roof[k] = surface.min() - b * rng.uniform(0.2, 16.0)
    return thickness, roof


def case(seed, kind):
    rng = np.random.default_rng(seed)
    shape = tuple(int(n) for n in rng.integers(14, 30, 2))
    b = float(rng.uniform(0.5, 3.0))
    a = float(rng.uniform(0.5, 2.0))
    surface = ground(kind, shape, b, rng)
    return rng, surface, b, a


SEEDS = st.integers(0, 2**32 - 1)
RULES = st.sampled_from(SURFACE_RULES)
KINDS = st.sampled_from(GROUNDS)
# the inputs are seeds of numpy's generator: shrinking them means nothing
FEW = settings(
    max_examples=30,
    deadline=None,
    phases=(Phase.explicit, Phase.reuse, Phase.generate),
    print_blob=True,
)


@FEW
@given(
    seed=SEEDS,
    kind=KINDS,
    rule=RULES,
    count=st.integers(2, 4),
    coefficient=st.sampled_from([None, 0.3]),
    graded=st.booleans(),
)
def test_the_trough_of_several_voids_is_the_sum_of_theirs(
    seed, kind, rule, count, coefficient, graded
):
    rng, surface, b, a = case(seed, kind)
    thickness, roof = random_voids(surface, b, rng, count)
    kw = {"surface_rule": rule, "horizontal_coefficient": coefficient}
    if graded:
        # plates that thin with depth: tan(beta) about 2 at the voids' depths
        b, kw["tan_beta"] = None, 2.0
    together = propagate(surface, thickness, roof, b, a, **kw)
    alone = [
        propagate(surface, thickness[k], roof[k], b, a, **kw) for k in range(count)
    ]
    peak = np.abs(together.subsidence).max()
    for name in ("subsidence", "displacement_x", "displacement_y"):
        summed = sum(getattr(m, name) for m in alone)
        assert_allclose(getattr(together, name), summed, rtol=0, atol=1e-12 * peak)
    assert together.outside_volume == pytest.approx(
        sum(m.outside_volume for m in alone), rel=0, abs=1e-12 * together.void_volume
    )


def component_step(surface, thickness, roof, b, a, rule):
    grid = RasterModelGrid(surface.shape, xy_spacing=a)
    grid.add_field("topographic__elevation", surface.reshape(-1).copy(), at="node")
    sub = FiniteCellSubsidence(grid, cell_height=b, surface_rule=rule)
    for t, r in zip(thickness, roof, strict=True):
        sub.add_void(t.reshape(-1), r.reshape(-1))
    return grid, sub


@FEW
@given(seed=SEEDS, kind=KINDS, rule=RULES)
def test_every_path_gives_the_engines_surface(seed, kind, rule):
    rng, surface, b, a = case(seed, kind)
    thickness, roof = random_voids(surface, b, rng, 1)
    moved = propagate(surface, thickness, roof, b, a, surface_rule=rule)
    tol = 1e-12 * np.abs(moved.subsidence).max()
    grid, sub = component_step(surface, thickness, roof, b, a, rule)

    # a section along the row of the void's first node, sampled at the nodes
    row = int(np.argwhere(thickness[0])[0, 0])
    y = row * a
    n_cols = surface.shape[1]
    ds = sub.line_section(
        thickness[0].reshape(-1),
        roof[0].reshape(-1),
        (0.0, y),
        ((n_cols - 1) * a, y),
        num=n_cols,
    )
    assert_allclose(ds["surface_subsidence"].values, moved.subsidence[row],
                    rtol=0, atol=tol)  # fmt: skip

    # the chunked path, in chunks of about a third of the grid
    chunks = tuple(max(n // 3, 4) for n in surface.shape)
    # in this process: a session's distributed client would otherwise take
    # the graph (the numbers are the same, the time is not)
    with dask.config.set(scheduler="synchronous"):
        chunked = chunked_propagate(
            da.from_array(surface, chunks=chunks), thickness[0], roof[0], b, a,
            surface_rule=rule,
        ).compute()  # fmt: skip
    for name in ("subsidence", "displacement_x", "displacement_y"):
        assert_allclose(chunked[name].values, getattr(moved, name), rtol=0,
                        atol=tol, err_msg=name)  # fmt: skip

    # the component's step
    sub.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"].reshape(surface.shape)
    assert_allclose(w, moved.subsidence, rtol=0, atol=tol)

    # calibration's forward model, the component at the values given
    grid.at_node["topographic__elevation"][:] = surface.reshape(-1)
    fit = fit_medium(
        grid, thickness[0].reshape(-1), roof[0].reshape(-1), w.reshape(-1),
        ["subsidence_factor"], start={"cell_height": b, "subsidence_factor": 1.0},
        surface_rule=rule,
    )  # fmt: skip
    # q to the least-squares tolerance; the trough's shape to round-off
    q = fit.values["subsidence_factor"]
    assert q == pytest.approx(1.0, rel=1e-8)
    assert_allclose(fit.subsidence / q, w.reshape(-1), rtol=0, atol=tol)


# -- continuity: the trough moves with every parameter -------------------------------
def narrow_void(shape):
    void = np.zeros(shape)
    void[shape[0] // 2, shape[1] // 2] = 1.0
    return void


def hilly(shape):
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    return 4.0 * np.sin(x / 5.0 + 0.3) * np.cos(y / 7.0) + 0.05 * x


def assert_even_steps(peaks, sign):
    steps = sign * np.diff(peaks)
    # strictly monotone, and no step more than three times the median step
    assert np.all(steps > 0.0), steps
    assert steps.max() <= 3.0 * np.median(steps), steps


@pytest.mark.parametrize("rule", SURFACE_RULES)
@pytest.mark.parametrize("make", [np.zeros, hilly], ids=["flat", "hills"])
def test_the_peak_falls_smoothly_as_the_roof_is_lowered(rule, make):
    shape = (41, 41)
    surface = make(shape)
    void = narrow_void(shape)
    b = 2.0
    roofs = surface.min() - b * (12.0 + 0.1 * np.arange(21))
    peaks = [
        propagate(surface, void, r, b, surface_rule=rule).subsidence.max()
        for r in roofs
    ]
    assert_even_steps(peaks, -1.0)


@pytest.mark.parametrize(
    "rule, make",
    [(rule, np.zeros) for rule in SURFACE_RULES]
    # the paper's literal rule rounds the land surface to whole plates: over
    # hills its terraces move as the plates do, a step function of b
    + [("continuum", hilly), ("linear", hilly)],
    ids=[f"flat-{r}" for r in SURFACE_RULES] + ["hills-continuum", "hills-linear"],
)
def test_the_peak_rises_smoothly_as_the_cell_height_grows(rule, make):
    shape = (41, 41)
    surface = make(shape)
    void = narrow_void(shape)
    roof = surface.min() - 30.0
    heights = 1.0 * 1.01 ** np.arange(21)
    peaks = [
        propagate(surface, void, roof, b, surface_rule=rule).subsidence.max()
        for b in heights
    ]
    assert_even_steps(peaks, 1.0)


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_the_trough_is_linear_in_the_thickness(rule):
    surface = hilly((31, 31))
    void = narrow_void(surface.shape)
    one = propagate(surface, void, -20.3, 1.0, surface_rule=rule).subsidence
    for t in (0.25, 3.0, 17.5):
        scaled = propagate(surface, t * void, -20.3, 1.0, surface_rule=rule)
        assert_allclose(scaled.subsidence, t * one, rtol=1e-14, atol=1e-16)


def test_the_graded_radius_is_knothes_from_the_cover_over_each_void():
    # voids under a valley 40 m below the top: graded from the ground above
    # (the continuum rule) each radius is its own cover over tan(beta); the
    # paper's rules count the plates from the top, sqrt(H**2 + 2 D H)
    surface = np.full((3, 4), 100.0)
    surface[1, 1:3] = 60.0
    voids = Voids(np.array([5, 6, 0]), np.array([-140.0, -40.0, -100.0]), np.ones(3))
    cover = np.array([200.0, 100.0, 200.0])
    below_top = np.array([40.0, 40.0, 0.0])
    local = Medium.over(surface, None, 10.0, tan_beta=2.0)
    assert local.local_grading
    assert_allclose(local.influence_radius(voids, surface), cover / 2.0, rtol=1e-15)
    nearest = Medium.over(surface, None, 10.0, "nearest", tan_beta=2.0)
    expected = np.sqrt(cover**2 + 2.0 * below_top * cover) / 2.0
    assert_allclose(nearest.influence_radius(voids, surface), expected, rtol=1e-15)


@pytest.mark.parametrize("make", [np.zeros, hilly], ids=["flat", "hills"])
def test_the_graded_peak_falls_smoothly_as_the_roof_is_lowered(make):
    # Knothe's medium graded from the ground above: the roof's share between
    # plates and each cell's spread ratio move with it continuously
    shape = (41, 41)
    surface = 10.0 * make(shape)
    void = narrow_void(shape)
    roofs = surface.min() - 60.0 - 0.7 * np.arange(21)
    peaks = [
        propagate(surface, void, r, None, 10.0, tan_beta=1.5).subsidence.max()
        for r in roofs
    ]
    assert_even_steps(peaks, -1.0)


# --------------------------------------------------------------------------
# MediumSpec: the medium built once, before any land surface
# --------------------------------------------------------------------------
SPEC_OPTIONS = [
    {"cell_height": 2.0},
    {"tan_beta": 1.5, "horizontal_coefficient": 0.3},
    {"cell_height": 5.0, "surface_rule": "linear", "propagation_angle": 70.0,
     "propagation_direction": 45.0},
    {"tan_beta": 2.0, "slope_slip_coefficient": 0.5},
]  # fmt: skip


@pytest.mark.parametrize("options", SPEC_OPTIONS)
def test_a_spec_over_a_surface_is_the_medium_over_it(options):
    y, x = np.mgrid[0:12, 0:14]
    z = 100.0 + 3.0 * np.sin(x / 3.0) - 0.5 * y
    kw = dict(options)
    cell_height = kw.pop("cell_height", None)
    assert MediumSpec(**options).over(z, 10.0) == Medium.over(
        z, cell_height, 10.0, **kw
    )


@pytest.mark.parametrize("options", SPEC_OPTIONS)
def test_propagate_takes_the_spec_for_its_loose_parameters(options):
    y, x = np.mgrid[0:15, 0:15]
    z = 100.0 + 2.0 * np.cos(x / 4.0) + 0.3 * y
    void = np.zeros(z.shape)
    void[6:9, 5:10] = 1.5
    kw = dict(options)
    cell_height = kw.pop("cell_height", None)
    loose = propagate(z, void, 60.0, cell_height, 10.0, **kw)
    spec = propagate(z, void, 60.0, spacing=10.0, medium=MediumSpec(**options))
    for name in ("subsidence", "displacement_x", "displacement_y"):
        assert_array_equal(getattr(spec, name), getattr(loose, name))


def test_a_spec_with_loose_parameters_too_is_refused():
    z = np.zeros((5, 5))
    void = np.zeros((5, 5))
    void[2, 2] = 1.0
    with pytest.raises(TypeError, match=r"not both \(got cell_height=2.0"):
        propagate(z, void, -4.0, 2.0, medium=MediumSpec(cell_height=1.0))
    with pytest.raises(TypeError, match="medium must be a MediumSpec, got Medium"):
        propagate(z, void, -4.0, medium=Medium.over(z, 1.0))


REFUSED_DATUMS = [
    ({"top": -1.0}, 0.0, r"top must lie at or above the highest node \(0.0\)"),
    ({"band_floor": -1.0}, -3.0,
     r"band_floor must lie at or below the lowest node \(-3.0\)"),
    ({"band_floor": -1.0, "surface_rule": "nearest"}, 0.0,
     "band_floor is the continuum rule's"),
    ({"top": 1.0, "band_floor": 2.0}, 0.0,
     r"band_floor \(2.0\) must lie at or below top \(1.0\)"),
    ({"top": float("nan")}, 0.0, "top"),
    ({"cell_height": 1e-9, "band_floor": -1e6}, 0.0, "band_floor's depth"),
]  # fmt: skip


@pytest.mark.parametrize(("kw", "surface_shift", "message"), REFUSED_DATUMS)
def test_a_datum_that_does_not_hold_the_surface_is_refused(kw, surface_shift, message):
    z = np.zeros((4, 4)) + surface_shift
    z[0, 0] = 0.0
    with pytest.raises(ValueError, match=message):
        MediumSpec(**{"cell_height": 1.0, **kw}).over(z)


def test_a_datum_puts_the_band_under_its_floor_whatever_the_surface():
    spec = MediumSpec(cell_height=2.0, top=10.0, band_floor=-31.0)
    rng = np.random.default_rng(5)
    starts = {spec.over(rng.uniform(-30.0, 9.0, size=(6, 7))).band_start
              for _ in range(20)}  # fmt: skip
    # the floor's level, -20.5 plates, less half a plate: the even plate -22
    assert starts == {-22}
    graded = MediumSpec(tan_beta=2.0, top=10.0, band_floor=-31.0)
    over = graded.over(np.zeros((3, 3)), 10.0)
    level = float(over.index_elevation(np.array([-31.0]))[0]) - over.top
    assert over.band_start == Medium.band_start_for(level)


def _brute_lowest_level(plates, surface):
    # every cell mean of the surface and of its continuation beyond the edges
    levels = plates.index_elevation(np.pad(surface, 3, mode="edge"))
    return float(cell_mean_levels(levels, plates.top, plates.cell_height).min())


BETWEEN_OPTIONS = SPEC_OPTIONS + [
    {"cell_height": 1.0, "top": 140.0},
    {"tan_beta": 1.2, "top": 150.0},
    {"cell_height": 1.5, "top": 130.0, "band_floor": 60.0},
]  # fmt: skip


@pytest.mark.parametrize("options", BETWEEN_OPTIONS)
@pytest.mark.parametrize("seed", range(4))
def test_the_medium_between_a_surfaces_extremes_is_the_medium_over_it(options, seed):
    # the one place that decides the anchoring and the band (the chunked
    # engine takes it with extremes computed block by block), given the
    # lowest cell mean by brute force, is the medium over the surface
    rng = np.random.default_rng(seed)
    z = 100.0 + rng.uniform(-25.0, 25.0, size=(9, 11))
    if seed == 3:
        z[4, :] = z.min() - 7.0  # a low row: the lowest cell beyond its node's
    spec = MediumSpec(**options)
    calls = []

    def lowest_level(plates):
        calls.append(plates)
        return _brute_lowest_level(plates, z)

    medium = spec.between(float(z.min()), float(z.max()), 10.0, lowest_level)
    assert medium == spec.over(z, 10.0)
    # it asks for the lowest cell only where the band starts under it
    wanted = spec.surface_rule == "continuum" and spec.band_floor is None
    assert len(calls) == int(wanted)
    if calls:
        assert calls[0] == spec.plates(float(z.max()), 10.0)


def test_the_medium_between_the_extremes_of_flat_ground_has_no_band():
    spec = MediumSpec(cell_height=2.0)
    medium = spec.between(3.0, 3.0, 1.0, lambda plates: pytest.fail("asked"))
    assert medium.band_start is None and medium.top == 3.0
    # a top above flat ground is not the flat ground's lattice: a band
    raised = MediumSpec(cell_height=2.0, top=7.0)
    raised = raised.between(3.0, 3.0, 1.0, lambda plates: -2.0)
    assert raised.band_start == Medium.band_start_for(-2.0)


def test_the_plates_under_a_surface_are_anchored_at_its_top_or_the_datums():
    assert MediumSpec(cell_height=2.0).plates(4.0, 10.0) == Medium(
        2.0, 10.0, "continuum", 4.0
    )
    assert MediumSpec(tan_beta=1.5, top=9.0).plates(4.0, 10.0) == Medium(
        None, 10.0, "continuum", 9.0, tan_beta=1.5
    )
    # above the datum's top (refused when the medium is made) the surface's own
    assert MediumSpec(cell_height=2.0, top=3.0).plates(4.0).top == 4.0
