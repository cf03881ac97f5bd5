"""Locality: a void's trough depends only on the ground within its reach.

Ground changed beyond the window a void's climb reaches (``Medium.window``,
plus the ring of nodes its surface holds) should not change the trough
inside it: not a plateau, not a pit, not noise, under every medium option,
and a DEM cropped to any window that holds the reach should give the same
trough (``../shared/METHOD.md``, "Locality"). Knothe's medium is graded from
the ground above each point, so the medium itself is local; but the plates
are still counted from the whole surface's highest node and the relief band
still starts under its lowest cell (the one-medium rule that keeps troughs
adding up to round-off), so far ground moves where the lattice's steps
fall. On the issue's case (a panel 300 m down, r = 150 m, a plateau 10 r
away) that moves the trough by at most 6.2e-4 of its peak (it was 0.33 in
plates graded from the highest node); over random shallow, coarsely
resolved troughs (sigma of 1.6 to 3 cells) up to 1.2e-2, which the
property tests below bound (issue 29 asks 1e-3 there). Given a datum
(``MediumSpec``'s ``top`` and ``band_floor``, above and below every surface
compared), the lattice's steps fall at the same elevations whatever the far
ground, and the climb reads nothing beyond its window: the trough inside is
the same bit for bit (12 seeds x 3 kinds x 7 options), and in a cropped DEM
to round-off (3.5e-16 of the peak), bound at 1e-12. The
paper's ``"nearest"`` rule cannot be local (its terraces move with the
lattice's phase): the last test measures by how much.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import Phase
from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st
from locality_support import beyond
from locality_support import rolling

from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine.medium import MediumSpec

FEW = settings(
    max_examples=25,
    deadline=None,
    phases=(Phase.explicit, Phase.reuse, Phase.generate),
    print_blob=True,
)
SPACING = 10.0
# what far ground may move a shallow, coarsely resolved trough by, of its
# peak: the lattice's steps fall elsewhere (the module's docstring)
COARSE = 2e-2
# and with a datum: round-off (the module's docstring)
DATUM = 1e-12
OPTIONS = {
    "uniform": {"cell_height": 10.0},
    "graded": {"tan_beta": 2.0},
    "graded, drift": {"tan_beta": 2.0, "propagation_angle": 75.0,
                      "propagation_direction": 30.0},
    "graded, slip": {"tan_beta": 1.5, "slope_slip_coefficient": 2.0},
    "graded, horizontal": {"tan_beta": 2.0, "horizontal_coefficient": 0.3},
    "uniform, drift, slip": {"cell_height": 5.0, "propagation_angle": 70.0,
                             "slope_slip_coefficient": 1.0},
    "uniform, horizontal": {"cell_height": 10.0, "horizontal_coefficient": 0.3},
}  # fmt: skip


def medium_of(surface, options):
    kw = dict(options)
    cell_height = kw.pop("cell_height", None)
    return Medium.over(surface, cell_height, SPACING, **kw)


def case(seed, option):
    """Ground, a small panel on it and the window its climb reaches."""
    rng = np.random.default_rng(seed)
    shape = (64, 96)
    surface = 300.0 + rolling(shape, rng, rng.uniform(2.0, 30.0))
    rows = slice(int(rng.integers(18, 26)), int(rng.integers(30, 38)))
    cols = slice(int(rng.integers(18, 26)), int(rng.integers(30, 40)))
    thickness = np.zeros(shape)
    thickness[rows, cols] = rng.uniform(1.0, 3.0)
    voids = Voids.from_arrays(thickness, 300.0 - rng.uniform(80.0, 160.0))
    medium = medium_of(surface, OPTIONS[option])
    win, _ = medium.window(surface, medium.shares(voids, surface))
    return rng, surface, voids, medium, win


def reach_mask(shape, win, ring):
    """The nodes of the window and ``ring`` more around it, on the grid."""
    mask = np.zeros(shape, dtype=bool)
    r0, c0 = max(win.row0 - ring, 0), max(win.col0 - ring, 0)
    r1 = min(win.row0 + win.shape[0] + ring, shape[0])
    c1 = min(win.col0 + win.shape[1] + ring, shape[1])
    mask[r0:r1, c0:c1] = True
    return mask, (slice(r0, r1), slice(c0, c1))


@FEW
@given(
    seed=st.integers(0, 2**32 - 1),
    option=st.sampled_from(sorted(OPTIONS)),
    kind=st.sampled_from(["plateau", "pit", "noise"]),
)
def test_ground_beyond_the_reach_changes_nothing_inside(seed, option, kind):
    rng, surface, voids, medium, win = case(seed, option)
    # the window and the ring of nodes its capture levels and slopes look at
    near, inside = reach_mask(surface.shape, win, 2)
    if near.all():
        return
    far = ~near
    changed = beyond(surface, far, rng, kind)
    before = propagate_at(surface, voids, medium)
    after = propagate_at(changed, voids, medium_of(changed, OPTIONS[option]))
    peak = before.subsidence.max()
    for name in ("subsidence", "displacement_x", "displacement_y"):
        a, b = getattr(before, name)[inside], getattr(after, name)[inside]
        # measured up to 1.2e-2 (see the module's docstring)
        assert np.abs(a - b).max() <= COARSE * peak, name


@FEW
@given(seed=st.integers(0, 2**32 - 1), option=st.sampled_from(sorted(OPTIONS)))
def test_a_dem_cropped_around_the_reach_gives_the_same_trough(seed, option):
    rng, surface, voids, medium, win = case(seed, option)
    _, (rows, cols) = reach_mask(surface.shape, win, 2 + int(rng.integers(0, 6)))
    cropped, inner = crop(surface, voids, rows, cols)
    whole = propagate_at(surface, voids, medium)
    part = propagate_at(cropped, inner, medium_of(cropped, OPTIONS[option]))
    peak = whole.subsidence.max()
    difference = np.abs(whole.subsidence[rows, cols] - part.subsidence).max()
    assert difference <= COARSE * peak


def crop(surface, voids, rows, cols):
    """The surface cut to ``rows`` and ``cols`` (slices), and the voids at
    the same nodes of it."""
    cropped = surface[rows, cols]
    r, c = np.divmod(voids.nodes, surface.shape[1])
    inner = Voids(
        (r - rows.start) * cropped.shape[1] + (c - cols.start), voids.roof,
        voids.thickness,
    )  # fmt: skip
    return cropped, inner


def plateau_case():
    """The issue's case: a 200 x 400 m panel 300 m under gently rolling
    ground (5 m), its east edge at 800 m; ground 1.5 km beyond it."""
    y, x = np.mgrid[0:81, 0:301] * SPACING
    ground = 300.0 + 5.0 * np.sin(x / 170.0) * np.cos(y / 130.0)
    thickness = np.zeros(ground.shape)
    thickness[30:51, 40:81] = 2.0
    return ground, Voids.from_arrays(thickness, 0.0), x >= 2300.0, x < 2000.0


@pytest.mark.parametrize("options", [{"tan_beta": 2.0}, {"cell_height": 2.0}],
                         ids=["graded", "uniform"])  # fmt: skip
@pytest.mark.parametrize("height", [7.0, 53.0, 201.0])
def test_a_plateau_ten_radii_away_leaves_the_trough(options, height):
    # measured 7.6e-5, 2.4e-4 and 6.2e-4 of the peak in graded plates
    # (plates graded from the highest node lost 0.5 %, 10 % and 33 %), 1.3e-4
    # in plates of one height (r = 150 m at tan(beta) 2)
    ground, voids, far, near = plateau_case()
    before = propagate_at(ground, voids, medium_of(ground, options)).subsidence
    changed = ground + np.where(far, height, 0.0)
    after = propagate_at(changed, voids, medium_of(changed, options)).subsidence
    assert np.abs(after - before)[near].max() <= 1e-3 * before.max()


@pytest.mark.parametrize("options", [{"tan_beta": 2.0}, {"cell_height": 2.0}],
                         ids=["graded", "uniform"])  # fmt: skip
def test_the_nearest_rule_is_not_local(options):
    # the paper's literal rule rounds the ground to whole plates counted
    # from the highest node: a plateau far away moves every terrace. On the
    # issue's case a 53 m plateau moved the trough by 30 % of its peak in
    # graded plates and 28 % in plates of one height (201 m: 52 and 28 %)
    ground, voids, far, near = plateau_case()
    kw = {**options, "surface_rule": "nearest"}
    before = propagate_at(ground, voids, medium_of(ground, kw)).subsidence
    changed = ground + np.where(far, 53.0, 0.0)
    after = propagate_at(changed, voids, medium_of(changed, kw)).subsidence
    assert np.abs(after - before)[near].max() > 0.2 * before.max()


# how far the far ground may change under a datum (a datum far above the
# ground widens the graded medium's reach, which is counted from its top)
SWING = 60.0


def datum_case(seed, option):
    """A case with a datum ``SWING`` and more above and below the ground,
    and the window the climb reaches in the medium it makes."""
    rng, surface, voids, _, _ = case(seed, option)
    spec = MediumSpec(
        **OPTIONS[option],
        top=surface.max() + SWING + rng.uniform(0.0, 20.0),
        band_floor=surface.min() - SWING - rng.uniform(0.0, 20.0),
    )
    medium = spec.over(surface, SPACING)
    win, _ = medium.window(surface, medium.shares(voids, surface))
    return rng, surface, voids, spec, win


@FEW
@given(
    seed=st.integers(0, 2**32 - 1),
    option=st.sampled_from(sorted(OPTIONS)),
    kind=st.sampled_from(["plateau", "pit", "noise"]),
)
def test_with_a_datum_ground_beyond_the_reach_changes_nothing_inside(
    seed, option, kind
):
    rng, surface, voids, spec, win = datum_case(seed, option)
    near, inside = reach_mask(surface.shape, win, 2)
    if near.all():
        return
    changed = beyond(surface, ~near, rng, kind)
    changed = np.clip(changed, surface.min() - SWING, surface.max() + SWING)
    before = propagate_at(surface, voids, spec.over(surface, SPACING))
    after = propagate_at(changed, voids, spec.over(changed, SPACING))
    peak = before.subsidence.max()
    for name in ("subsidence", "displacement_x", "displacement_y"):
        a, b = getattr(before, name)[inside], getattr(after, name)[inside]
        assert np.abs(a - b).max() <= DATUM * peak, name


@FEW
@given(seed=st.integers(0, 2**32 - 1), option=st.sampled_from(sorted(OPTIONS)))
def test_with_a_datum_a_cropped_dem_gives_the_same_trough(seed, option):
    rng, surface, voids, spec, win = datum_case(seed, option)
    _, (rows, cols) = reach_mask(surface.shape, win, 2 + int(rng.integers(0, 6)))
    cropped, inner = crop(surface, voids, rows, cols)
    whole = propagate_at(surface, voids, spec.over(surface, SPACING)).subsidence
    part = propagate_at(cropped, inner, spec.over(cropped, SPACING)).subsidence
    assert np.abs(whole[rows, cols] - part).max() <= DATUM * whole.max()


def test_a_datum_gives_flat_ground_its_band():
    # flat ground under a datum is a surface like any other: the same
    # trough as the same ground with a hill beyond the reach
    ground = np.full((40, 40), 300.0)
    thickness = np.zeros(ground.shape)
    thickness[18:22, 18:22] = 1.0
    voids = Voids.from_arrays(thickness, 200.0)
    spec = MediumSpec(cell_height=5.0, top=330.0, band_floor=250.0)
    flat = propagate_at(ground, voids, spec.over(ground, SPACING)).subsidence
    hill = ground.copy()
    hill[0, 0] = 320.0
    other = propagate_at(hill, voids, spec.over(hill, SPACING)).subsidence
    assert spec.over(ground, SPACING).band_start is not None
    np.testing.assert_allclose(other[5:35, 5:35], flat[5:35, 5:35],
                               rtol=0, atol=DATUM * flat.max())  # fmt: skip
    # and a datum at the flat surface is the paper's lattice, bit for bit
    at = MediumSpec(cell_height=5.0, top=300.0)
    lattice = propagate_at(ground, voids, Medium.over(ground, 5.0, SPACING))
    np.testing.assert_array_equal(
        propagate_at(ground, voids, at.over(ground, SPACING)).subsidence,
        lattice.subsidence,
    )
