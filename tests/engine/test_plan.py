"""The climb plan (``Medium.plan``): one window, one set of levels, for every path."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import Phase
from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st

from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine import subsidence_adjoint

FEW = settings(
    max_examples=40,
    deadline=None,
    phases=(Phase.explicit, Phase.reuse, Phase.generate),
    print_blob=True,
)


@st.composite
def media(draw):
    """A medium option, as the component takes them."""
    graded = draw(st.booleans())
    options = {
        "surface_rule": draw(st.sampled_from(["continuum", "nearest", "linear"])),
        "propagation_angle": draw(st.sampled_from([90.0, 80.0, 60.0, 35.0])),
        "propagation_direction": draw(st.floats(0.0, 360.0)),
        "horizontal_coefficient": draw(st.sampled_from([None, 0.3])),
        "slope_slip_coefficient": draw(st.sampled_from([None, 1.5])),
    }
    if graded:
        options["tan_beta"] = draw(st.floats(0.8, 3.0))
        return None, options
    return draw(st.floats(1.0, 10.0)), options


@FEW
@given(option=media(), seed=st.integers(0, 2**32 - 1))
def test_the_plans_window_holds_the_whole_climb(option, seed):
    # voids in the middle of a grid wide enough to hold the plan's window:
    # had the window been too small for any step of the climb (the lattice's,
    # the band's, a drift, the graded medium's), cavity would have left it
    # and been counted as outside the grid; nothing may
    cell_height, options = option
    rng = np.random.default_rng(seed)
    surface = 300.0 + rng.uniform(1.0, 25.0) * np.sin(
        np.mgrid[0:160, 0:160][1] / rng.uniform(5.0, 20.0)
    )
    thickness = np.zeros(surface.shape)
    thickness[76:84, 74:86] = 1.0
    voids = Voids.from_arrays(thickness, 300.0 - rng.uniform(30.0, 90.0))
    medium = Medium.over(surface, cell_height, 10.0, **options)
    plan = medium.plan(surface, voids)
    win = plan.window
    assert win.row0 >= 0 and win.col0 >= 0
    assert win.row0 + win.shape[0] <= surface.shape[0]
    assert win.col0 + win.shape[1] <= surface.shape[1]
    moved = propagate_at(surface, voids, medium)
    # (outside is what the window holds less what lands on the grid: its
    # round-off)
    assert moved.outside_volume <= 1e-14 * moved.void_volume
    # and the plan's fields are those of its window
    if plan.level is not None:
        assert plan.level.shape == win.shape
        assert plan.summit >= plan.shares.plate.max()
        assert plan.first <= plan.shares.plate.min()
    if plan.ground is not None:
        assert plan.ground.shape == win.shape


def test_every_path_takes_the_plan():
    # the adjoint's climb is the one propagate_at plans: <G t, g> = <t, G^T g>
    # over the plan's window, in the graded medium from the ground above
    rng = np.random.default_rng(5)
    surface = 100.0 + rng.uniform(0.0, 15.0, size=(24, 30))
    medium = Medium.over(surface, None, 10.0, tan_beta=1.5)
    roof = surface.min() - 60.0
    t = rng.uniform(0.0, 1.0, size=surface.shape)
    g = rng.normal(size=surface.shape)
    voids = Voids(np.arange(surface.size), np.full(surface.size, roof), t.reshape(-1))
    forward = propagate_at(surface, voids, medium).subsidence
    back = subsidence_adjoint(surface, g, roof, medium)
    lhs, rhs = float(np.sum(forward * g)), float(np.sum(t * back))
    assert lhs == pytest.approx(rhs, rel=1e-12)


def test_a_plan_takes_voids_or_shares():
    z = np.zeros((5, 5))
    medium = Medium.over(z, 1.0)
    with pytest.raises(TypeError, match="voids or shares"):
        medium.plan(z)
    voids = Voids([12], [-4.0], [1.0])
    with pytest.raises(TypeError, match="voids or shares"):
        medium.plan(z, voids, shares=medium.shares_of(voids, z))
