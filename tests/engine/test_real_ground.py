"""Real ground: the continuum surface rule against Litwiniszyn's continuum medium.

The reference is the seeded Monte Carlo of the continuum process in
``tests/continuum_reference.py`` (independent of the engine); differences are
compared with its counting noise subtracted. The DEMs are Landlab's tutorial
DEMs (``tests/data``): ``DEM_10m.asc`` (rounded to whole metres, as the
issue's case) and ``hugo_site_filled.asc``, and a fractal synthetic surface.
"""

import math
import pathlib

import numpy as np
import pytest
from continuum_reference import continuum_subsidence
from continuum_reference import gaussian_flat
from continuum_reference import systematic_rms
from continuum_reference import systematic_std
from landlab import RasterModelGrid
from landlab.io.esri_ascii import load
from numpy.testing import assert_array_equal
from scipy.ndimage import distance_transform_edt
from scipy.stats import norm

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.analysis.deformation import deformation_fields
from landlab_subsidence.analysis.deformation import tilt
from landlab_subsidence.engine import SURFACE_RULES
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.scenario import synthetic_topography

DATA = pathlib.Path(__file__).parents[1] / "data"


def slope_case(slope, depth=40, width=10, lo=10):
    """A uniform void under a uniform slope (``slope`` plates per cell, a = b = 1).

    The void lies ``depth`` plates below the lowest node, over the whole
    grid; the interior is far enough from the edges that their influence is
    below round-off of the 1 % target.
    """
    margin = 12
    for _ in range(20):
        sd = math.sqrt(depth + slope * (lo + width + margin)) / 2
        margin = int(math.ceil(3.5 * sd))
    cols = lo + width + margin
    rows = 2 * int(math.ceil(3.5 * sd)) + 6
    z = np.tile(slope * np.arange(cols, dtype=float), (rows, 1))
    z -= z.max()
    inner = np.zeros(z.shape, bool)
    inner[rows // 2 - 3 : rows // 2 + 3, lo : lo + width] = True
    return z, np.ones(z.shape), z.min() - depth, inner


@pytest.mark.parametrize("slope", [0.25, 0.5, 1.0, 1.5, 2.5, 3.0, 4.0, 6.0])
def test_uniform_slope_is_a_uniform_lowering(slope):
    # the continuum answer is a uniform lowering t; nearest leaves 25 % here
    z, void, roof, inner = slope_case(slope)
    w = propagate(z, void, roof, 1.0).subsidence
    assert np.abs(w[inner] - 1.0).max() < 0.01


@pytest.mark.parametrize("slope", [0.25, 1.0, 3.0, 6.0])
def test_uniform_slope_does_not_move_the_ground_sideways(slope):
    # the continuum's medium under a uniform lowering is uniform, so nothing
    # moves sideways (here under 5e-4 of the lowering); the flux vector of
    # what the lattice captures on the slope moves it uphill by a quarter of
    # the slope in plates per cell (a = b), up to a half beyond 2
    z, void, roof, inner = slope_case(slope)
    moved = propagate(z, void, roof, 1.0)
    assert np.abs(moved.displacement_x[inner]).max() < 1e-3
    assert np.abs(moved.displacement_y[inner]).max() < 1e-3
    nearest = propagate(z, void, roof, 1.0, surface_rule="nearest")
    expected = min(slope / 4, 0.5)
    assert nearest.displacement_x[inner].mean() == pytest.approx(expected, rel=0.01)


def strip_under_slope(slope, depth, rule="continuum"):
    """A strip panel (60 rows, 80 columns) ``depth`` plates under a slope of
    ``slope`` plates per cell rising in x (a = b = 1), and along its middle
    row the horizontal displacement of Litwiniszyn's continuum medium,
    ``B d/dx`` of the free trough at the surface's height (closed form)."""
    rows, cols = 61, 200
    x = np.arange(cols, dtype=float)
    z = np.tile(slope * x, (rows, 1))
    z -= z.max()
    void = np.zeros(z.shape)
    void[:, 60:140] = 1.0
    roof = z.min() - depth
    moved = propagate(z, void, roof, 1.0, surface_rule=rule)
    sd = np.sqrt(z[0] - roof) / 2  # the lattice's spread, a sqrt(n) / 2
    y = rows // 2
    across = norm.cdf((rows - 0.5 - y) / sd) - norm.cdf((-0.5 - y) / sd)
    edges = norm.pdf((59.5 - x) / sd) - norm.pdf((139.5 - x) / sd)
    reference = across * 0.25 * edges / sd  # B = a**2 / (4 b)
    return moved.displacement_x[y], reference


@pytest.mark.parametrize(
    "slope, bound", [(0.0, 0.003), (0.25, 0.015), (1.0, 0.04), (3.0, 0.09)]
)
def test_displacement_on_a_slope_converges_to_the_continuum(slope, bound):
    # error over the whole section, as a fraction of the largest displacement:
    # on flat ground the lattice's own (0.25 % at 100 plates); on slopes the
    # gradient relation u = B grad(w) leaves the term of the surface's slope
    # (D grad(z) . grad(w), D = a**2 / 8 b: 1.37, 3.76 and 8.93 % at 0.25, 1
    # and 3 plates per cell), which shrinks as the void deepens
    errors = []
    for depth in (100, 200):
        u, reference = strip_under_slope(slope, depth)
        errors.append(np.abs(u - reference).max() / np.abs(reference).max())
    assert errors[0] < bound
    assert errors[1] < errors[0]
    if slope:
        # the lattice's flux vector there is off by more than the trough itself
        u, reference = strip_under_slope(slope, 100, rule="nearest")
        assert np.abs(u - reference).max() > 5 * np.abs(reference).max()


@pytest.mark.parametrize("depth, ratio", [(4, 0.5), (10, 0.4), (50, 1.25), (200, 1.8)])
def test_nearly_flat_ground_moves_within_twice_the_lattices_own_error(depth, ratio):
    # a 5 x 5 cell void under flat ground (the lattice's flux vector) and
    # under ground tilted by a millionth (the band and its gradient): each
    # against the continuum's closed form, B d/dx of the free trough. The
    # band's error is at most `ratio` times the lattice's own (measured:
    # 3.3 / 7.9, 1.4 / 4.1, 1.1 / 0.9, 0.4 / 0.2 % of the largest)
    size = 8 * int(math.sqrt(depth)) + 21
    c = size // 2
    void = np.zeros((size, size))
    void[c - 2 : c + 3, c - 2 : c + 3] = 1.0
    flat = np.zeros(void.shape)
    tilted = flat + 1e-6 * np.arange(size)[None, :]
    x = np.arange(size, dtype=float)
    sd = math.sqrt(depth) / 2
    across = norm.cdf((c + 2.5 - x) / sd) - norm.cdf((c - 2.5 - x) / sd)
    edges = (norm.pdf((c - 2.5 - x) / sd) - norm.pdf((c + 2.5 - x) / sd)) / sd
    reference = 0.25 * np.outer(across, edges)
    errors = [
        np.abs(propagate(z, void, -float(depth), 1.0).displacement_x - reference).max()
        for z in (flat, tilted)
    ]
    assert errors[1] <= ratio * errors[0]


def read_dem(name):
    with open(DATA / name) as stream:
        grid = load(stream, name="topographic__elevation", at="node")
    z = grid.at_node["topographic__elevation"].reshape(grid.shape).copy()
    # no-data nodes take the elevation of the nearest valid node
    missing = z == -9999.0
    if missing.any():
        nearest = distance_transform_edt(
            missing, return_distances=False, return_indices=True
        )
        z = z[tuple(nearest)]
    return z, float(grid.dx)


def fractal(n=64, hurst=0.8, relief=60.0, seed=1):
    rng = np.random.default_rng(seed)
    k = np.hypot(np.fft.fftfreq(n)[None, :], np.fft.fftfreq(n)[:, None])
    k[0, 0] = 1.0
    amplitude = k ** (-(hurst + 1.0))
    amplitude[0, 0] = 0.0
    z = np.fft.ifft2(amplitude * np.exp(2j * np.pi * rng.random((n, n)))).real
    return (z - z.min()) / (z.max() - z.min()) * relief


def dem_case(name):
    if name == "fractal":
        z, a, depth, panel = fractal(), 10.0, 400.0, 36
    else:
        z, a = read_dem(name)
        depth, panel = 500.0, 30
        if name == "DEM_10m.asc":
            z = np.round(z)  # the DEM in whole metres
    void = np.zeros(z.shape)
    r0, c0 = (z.shape[0] - panel) // 2, (z.shape[1] - panel) // 2
    void[r0 : r0 + panel, c0 : c0 + panel] = 1.0
    return z, void, float(z.max()) - depth, 5.0, a


def wide_panel_case(name):
    """A panel over most of a DEM, 200 m down, and its interior (3 sd in)."""
    if name == "fractal":
        z, a = fractal(), 10.0
    else:
        z, a = read_dem(name)
        if name == "DEM_10m.asc":
            z = np.round(z)
    b, depth, edge = 5.0, 200.0, 6
    void = np.zeros(z.shape)
    void[edge:-edge, edge:-edge] = 1.0
    margin = edge + int(math.ceil(2.5 * math.sqrt(depth / b) / 2))
    inner = np.zeros(z.shape, bool)
    inner[margin:-margin, margin:-margin] = True
    return z, void, float(z.max()) - depth, b, a, inner


def fine_steps(b):
    """The reference's steps near the surface for DEMs: its own step error
    there is below 0.3 % of the maximum (halving them moves it less)."""
    return {"kappa": 0.25, "dz_min": b / 100, "dz_max": b / 10}


@pytest.mark.parametrize("name", ["DEM_10m.asc", "hugo_site_filled.asc", "fractal"])
def test_real_ground_converges_to_the_continuum(name):
    z, void, roof, b, a = dem_case(name)
    reference, info = continuum_subsidence(
        z, void, roof, b, a, quanta=1_000_000, seed=7, **fine_steps(b)
    )
    w = propagate(z, void, roof, b, a).subsidence
    rms = systematic_rms(w, reference, info["unit"]) / reference.max()
    assert rms <= 0.015
    # and the paper's literal rule is far from it on the same ground
    nearest = propagate(z, void, roof, b, a, surface_rule="nearest").subsidence
    assert systematic_rms(nearest, reference, info["unit"]) / reference.max() > 0.05


@pytest.mark.parametrize(
    "name, quanta", [("DEM_10m.asc", 8_000_000), ("hugo_site_filled.asc", 4_000_000)]
)
def test_interior_roughness_is_the_continuums_own(name, quanta):
    # a panel over most of the DEM, 200 m down, wide enough for full
    # subsidence over about a thousand interior nodes: there the subsidence
    # varies no more than the continuum's own variation plus 1 % of its mean
    z, void, roof, b, a, inner = wide_panel_case(name)
    reference, info = continuum_subsidence(
        z, void, roof, b, a, quanta=quanta, seed=7, **fine_steps(b)
    )
    own = systematic_std(reference, info["unit"], inner) / reference[inner].mean()
    w = propagate(z, void, roof, b, a).subsidence
    assert inner.sum() > 900
    assert np.std(w[inner]) / w[inner].mean() <= own + 0.01


def test_reference_matches_the_gaussian_on_flat_ground():
    z = np.zeros((41, 41))
    void = np.zeros(z.shape)
    void[18:23, 18:23] = 1.0
    w, info = continuum_subsidence(z, void, -20.0, 1.0, quanta=1_000_000, seed=1)
    exact = gaussian_flat(z.shape, void, 20.0, 1.0)
    # the residual is the counting noise: chi-square per node near 1
    chi2 = np.sum((w - exact) ** 2) / np.sum(info["noise_var"])
    assert 0.8 < chi2 < 1.2


def test_reference_is_uniform_on_a_uniform_slope():
    z = np.tile(0.5 * np.arange(48, dtype=float), (40, 1))
    w, info = continuum_subsidence(
        z, np.ones(z.shape), z.min() - 40, 1.0, quanta=1_000_000, seed=2
    )
    interior = w[14:26, 10:20]
    noise = np.sqrt(info["unit"] * interior.mean() / interior.size)
    assert abs(interior.mean() - 1.0) < 4 * noise


def hills_interior(x, y):
    """The default hills' panel less three standard deviations of its trough."""
    margin = 3 * 10.0 * math.sqrt((320.0 - 100.0) / 10.0) / 2
    return (
        (x >= 500 + margin)
        & (x <= 1100 - margin)
        & (y >= 400 + margin)
        & (y <= 800 - margin)
    )


def test_smooth_hills_subside_as_flat_ground_over_the_panel():
    # the default scenario's hills and panel, subsiding at once: over the
    # panel's interior the lowering is that of flat ground, q t = 2.4 m, to
    # 1 % (the nearest rule gives 1.5 to 3.3 m there)
    grid = RasterModelGrid((121, 161), xy_spacing=10.0)
    z = synthetic_topography(grid, "hills", base=300.0, relief=40.0, seed=1)
    grid.add_field("topographic__elevation", z, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=10.0, subsidence_factor=0.8)
    x, y = grid.x_of_node, grid.y_of_node
    panel = (x >= 500) & (x <= 1100) & (y >= 400) & (y <= 800)
    sub.add_void(np.where(panel, 3.0, 0.0), 100.0)
    sub.run_one_step(1.0)
    inner = hills_interior(x, y)
    w = grid.at_node["topographic__subsidence"][inner]
    assert inner.sum() > 1000
    assert np.abs(w / 2.4 - 1.0).max() < 0.01
    # and the ground tilts as little as flat ground's: damage category 0
    assert tilt(grid, "topographic__subsidence")[inner].max() <= 0.5e-3
    # nor does it stretch: the horizontal strain is of category 0 (0.3 mm/m)
    # everywhere over the interior, 0.04 mm/m at most (flat ground 0.02)
    fields = deformation_fields(
        grid,
        grid.at_node["topographic__subsidence"],
        grid.at_node["topographic__horizontal_displacement_x"],
        grid.at_node["topographic__horizontal_displacement_y"],
    )
    assert np.abs(fields["topographic__horizontal_strain"][inner]).max() < 0.1e-3
    # and it bends as little: the curvature is of category 0 (2.5e-5 1/m)
    # everywhere over the interior (1.75e-5 at most; the trough's shoulder
    # on flat ground 7.5e-6)
    curvature = np.abs(fields["topographic__curvature"][inner])
    assert curvature.max() <= 2.5e-5
    # so every interior node is of the damage category of flat ground there
    flat = RasterModelGrid(grid.shape, xy_spacing=10.0)
    flat.add_full("topographic__elevation", float(z.max()), at="node")
    level = FiniteCellSubsidence(flat, cell_height=10.0, subsidence_factor=0.8)
    level.add_void(np.where(panel, 3.0, 0.0), 100.0)
    level.run_one_step(1.0)
    flat_fields = deformation_fields(
        flat,
        flat.at_node["topographic__subsidence"],
        flat.at_node["topographic__horizontal_displacement_x"],
        flat.at_node["topographic__horizontal_displacement_y"],
    )
    category = "subsidence__damage_category"
    assert_array_equal(fields[category][inner], flat_fields[category][inner])


@pytest.mark.parametrize("shift", [0.25, 0.5, 0.75])
def test_smooth_hills_bend_as_little_wherever_the_plates_lie(shift):
    # the lattice anchored a fraction of a plate higher: the land surface
    # lies elsewhere within its plates (and the void's roof in another
    # plate). Under the linear capture of every plate the curvature over the
    # interior then reached 3.1e-5 (category I) at a shift of 3/4; the
    # band's capture does not depend on that phase
    grid = RasterModelGrid((121, 161), xy_spacing=10.0)
    z = synthetic_topography(grid, "hills", base=300.0, relief=40.0, seed=1)
    x, y = grid.x_of_node, grid.y_of_node
    panel = np.flatnonzero((x >= 500) & (x <= 1100) & (y >= 400) & (y <= 800))
    surface = z.reshape(grid.shape)
    medium = Medium.over(surface, 10.0, 10.0, top=float(z.max()) + 10.0 * shift)
    voids = Voids(panel, np.full(panel.size, 100.0), np.full(panel.size, 2.4))
    moved = propagate_at(surface, voids, medium)
    inner = hills_interior(x, y)
    fields = deformation_fields(
        grid,
        moved.subsidence.reshape(-1),
        moved.displacement_x.reshape(-1),
        moved.displacement_y.reshape(-1),
    )
    assert np.abs(fields["topographic__curvature"][inner]).max() <= 2.5e-5
    assert (fields["subsidence__damage_category"][inner] == 0).all()


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_flat_ground_is_the_lattice_under_every_rule(rule):
    z = np.zeros((21, 21))
    void = np.zeros(z.shape)
    void[10, 10] = void[4, 12] = 1.0
    roof = np.where(np.arange(441).reshape(21, 21) == 220, -9.0, -4.0)
    lattice = propagate(z, void, roof, 1.0, surface_rule="nearest", method="march")
    moved = propagate(z, void, roof, 1.0, surface_rule=rule)
    assert_array_equal(moved.subsidence, lattice.subsidence)
    assert_array_equal(moved.displacement_x, lattice.displacement_x)


# Knothe's medium (tan_beta): plates graded from the highest node, against the
# continuum process whose variance per unit height grows with depth


def panel_interior(void):
    """The panel's central half in each direction (its interior)."""
    rows, cols = np.nonzero(void)
    inner = np.zeros(void.shape, bool)
    r0, r1, c0, c1 = rows.min(), rows.max(), cols.min(), cols.max()
    dr, dc = (r1 - r0) // 4, (c1 - c0) // 4
    inner[r0 + dr : r1 - dr + 1, c0 + dc : c1 - dc + 1] = True
    return inner & (void > 0)


def knothe_dem_case(name, tan_beta=1.0, depth=200.0):
    """A DEM case in Knothe's medium: tan(beta) = 1, the widest trough of
    practice, 200 m below the highest node, where the DEMs' 51 to 60 m of
    relief span 17 to 23 of the graded plates."""
    z, void, _, b, a = dem_case(name)
    return z, void, float(z.max()) - depth, b, a, tan_beta


@pytest.mark.parametrize(
    "name, tan_beta, depth",
    [(name, 1.0, 200.0) for name in ("DEM_10m.asc", "hugo_site_filled.asc", "fractal")]
    + [("DEM_10m.asc", 1.5, 300.0)],
)
def test_knothes_medium_converges_to_its_local_continuum(name, tan_beta, depth):
    # against the continuum graded from the ground above each quantum
    # (METHOD.md): measured 0.21, 0.35, 0.39 and 0.13 % rms of the peak
    # (benchmarks/real_ground.py, the reference's own seed scatter 0 to 0.37
    # %), where plates graded from the highest node were 3.6, 3.3, 3.4 and
    # 2.9 % off and 2.6 to 5.9 % low over the panel
    z, void, roof, b, a, tan_beta = knothe_dem_case(name, tan_beta, depth)
    reference, info = continuum_subsidence(
        z, void, roof, b, a, quanta=1_000_000, seed=7, tan_beta=tan_beta
    )
    voids = Voids.from_arrays(void, roof)
    medium = Medium.over(z, None, a, tan_beta=tan_beta)
    w = propagate_at(z, voids, medium).subsidence
    peak = reference.max()
    assert systematic_rms(w, reference, info["unit"]) / peak <= 0.008
    inner = panel_interior(void)
    assert abs((w - reference)[inner].mean()) / peak <= 0.004


def test_knothes_reference_is_knothes_trough_on_flat_ground():
    a, tan_beta, depth = 10.0, 2.0, 200.0
    z = np.zeros((81, 81))
    void = np.zeros(z.shape)
    void[38:43, 38:43] = 1.0
    w, info = continuum_subsidence(
        z, void, -depth, 5.0, a, quanta=1_000_000, seed=1, tan_beta=tan_beta
    )
    # Knothe's influence function: a Gaussian of variance r**2 / (2 pi)
    sigma = depth / tan_beta / math.sqrt(2.0 * math.pi) / a
    k = np.arange(-40, 41)
    p = norm.cdf((k + 0.5) / sigma) - norm.cdf((k - 0.5) / sigma)
    exact = np.real(
        np.fft.ifft2(np.fft.fft2(void) * np.fft.fft2(np.fft.ifftshift(np.outer(p, p))))
    )
    chi2 = np.sum((w - exact) ** 2) / np.sum(info["noise_var"])
    assert 0.8 < chi2 < 1.2


@pytest.mark.parametrize("tan_beta, slope", [(2.0, 0.4), (1.5, 0.3), (2.5, 0.6)])
def test_uniform_slope_in_knothes_medium(tan_beta, slope):
    # Graded from the ground above, the spread sigma2 = (S - z) / (pi
    # tan(beta)**2) grows uphill at s / (pi tan(beta)**2) per unit length, and
    # the Ito form's flux -grad(sigma2 p) / 2 carries the cavity downhill at
    # kappa s = s / (2 pi tan(beta)**2) per unit of height. A column under
    # ground s dx higher holds its cavity s dx longer: the ground over a
    # uniform void gains kappa s**2, and as the spread is nil at the surface
    # no boundary layer takes any back: 1 + s**2 / (2 pi tan(beta)**2)
    # exactly (0.6 % to 0.9 % more here). The lattice gives it to 1.5e-4.
    a, below = 10.0, 50.0
    cols = 100
    for _ in range(50):
        sigma = (slope * a * cols + below) / tan_beta / math.sqrt(2 * math.pi) / a
        cols = int(8 * sigma) + 10
    rows = int(8 * sigma) + 10
    z = np.tile(slope * a * np.arange(cols, dtype=float), (rows, 1))
    void = np.ones(z.shape)
    medium = Medium.over(z, None, a, tan_beta=tan_beta)
    w = propagate_at(z, Voids.from_arrays(void, z.min() - below), medium).subsidence
    r, c = rows // 2, cols // 2
    expected = 1.0 + slope**2 / (2.0 * math.pi * tan_beta**2)
    assert np.abs(w[r - 3 : r + 3, c - 5 : c + 5] - expected).max() < 3e-4


def test_smooth_hills_in_knothes_medium_move_the_cavity_to_the_valleys():
    # the default hills and panel in Knothe's medium, tan(beta) = 2. Graded
    # from the ground above, the Ito flux carries the cavity from where the
    # cover is thick to where it is thin: over a wide void the lowering
    # gains kappa div(H grad(S)) of the void, kappa = 1 / (2 pi tan(beta)**2)
    # and H the cover (the uniform slope's kappa s**2 above, to first order
    # in the relief). Over the panel's interior (three of the trough's
    # standard deviations in) that is up to 2.9 % here; the lattice follows
    # it to 0.26 % (0.5 % asserted). (The tilt this puts over the interior,
    # 0.9 mm/m, is damage category I where flat ground's is 0.)
    grid = RasterModelGrid((121, 161), xy_spacing=10.0)
    z = synthetic_topography(grid, "hills", base=300.0, relief=40.0, seed=1)
    x, y = grid.x_of_node, grid.y_of_node
    panel = np.flatnonzero((x >= 500) & (x <= 1100) & (y >= 400) & (y <= 800))
    voids = Voids(panel, np.full(panel.size, 100.0), np.full(panel.size, 2.4))
    margin = 3.0 * (z.max() - 100.0) / 2.0 / math.sqrt(2.0 * math.pi)
    inner = (
        (x >= 500 + margin) & (x <= 1100 - margin)
        & (y >= 400 + margin) & (y <= 800 - margin)
    )  # fmt: skip
    assert inner.sum() > 300
    surface = z.reshape(grid.shape)
    medium = Medium.over(surface, None, 10.0, tan_beta=2.0)
    moved = propagate_at(surface, voids, medium)
    cover = surface - 100.0
    grad_y, grad_x = np.gradient(surface, 10.0)
    div = np.gradient(cover * grad_x, 10.0, axis=1)
    div += np.gradient(cover * grad_y, 10.0, axis=0)
    expected = 2.4 * (1.0 + div / (2.0 * math.pi * 2.0**2)).reshape(-1)[inner]
    w = moved.subsidence.reshape(-1)[inner]
    assert np.abs(w / 2.4 - 1.0).max() > 0.02
    assert np.abs(w - expected).max() < 0.005 * 2.4
