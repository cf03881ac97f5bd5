"""The transpose of the medium's map from voids to subsidence."""

import numpy as np
import pytest

from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine.adjoint import displacement_adjoint
from landlab_subsidence.engine.adjoint import subsidence_adjoint

SHAPE = (26, 31)


def hills(seed):
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0 : SHAPE[0], 0 : SHAPE[1]] * 10.0
    kx, ky, phase = rng.uniform(0.01, 0.04, 3)
    relief = rng.uniform(5.0, 40.0)
    return 300.0 + relief * np.sin(kx * x + phase) * np.cos(ky * y), x


def forward(z, roof, t, medium):
    """G t: a void at every node."""
    roof = np.broadcast_to(roof, z.shape).reshape(-1)
    voids = Voids(np.arange(z.size), roof, t.reshape(-1))
    return propagate_at(z, voids, medium).subsidence


CASES = {
    "flat": {},
    "tan_beta": {"tan_beta": 2.0},
    "drift": {"propagation_angle": 70.0, "propagation_direction": 30.0},
    "slip": {"slope_slip_coefficient": 0.5},
}


RULES = ["nearest", "linear", "continuum"]


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("rule", RULES)
def test_the_adjoint_is_the_transpose(rule, case, seed):
    # <G t, g> = <t, G^T g> for random t >= 0 and g, on rugged ground, with a
    # roof that dips and lies between plates, under every surface rule
    rng = np.random.default_rng(100 + seed)
    z, x = hills(seed)
    if case == "flat":
        z = np.full(SHAPE, 300.0)
    roof = 150.0 + rng.uniform(-0.3, 0.3) * x + rng.uniform(0.0, 5.0)
    kw = dict(CASES[case])
    medium = Medium.over(z, None if "tan_beta" in kw else 5.0, 10.0, rule, **kw)
    t = rng.random(SHAPE)
    g = rng.standard_normal(SHAPE)
    lhs = np.sum(forward(z, roof, t, medium) * g)
    rhs = np.sum(t * subsidence_adjoint(z, g, roof, medium))
    assert abs(lhs - rhs) <= 1e-12 * np.sum(np.abs(forward(z, roof, t, medium) * g))


@pytest.mark.parametrize("rule", RULES)
def test_flat_ground_under_every_rule(rule):
    rng = np.random.default_rng(7)
    z = np.zeros(SHAPE)
    medium = Medium.over(z, 5.0, 10.0, rule)
    t, g = rng.random(SHAPE), rng.standard_normal(SHAPE)
    lhs = np.sum(forward(z, -97.0, t, medium) * g)
    rhs = np.sum(t * subsidence_adjoint(z, g, -97.0, medium))
    assert lhs == pytest.approx(rhs, rel=1e-12)


@pytest.mark.parametrize("rule", RULES)
def test_each_node_of_the_adjoint_is_a_column_of_the_map(rule):
    # G^T g at a node is <G e_node, g>: the subsidence of a unit void there,
    # weighted by g, on rugged ground, the corner cells' capture included
    rng = np.random.default_rng(3)
    z, _ = hills(3)
    medium = Medium.over(z, 5.0, 10.0, rule)
    g = rng.standard_normal(SHAPE)
    adjoint = subsidence_adjoint(z, g, 180.0, medium)
    for node in rng.choice(z.size, 5, replace=False):
        w = propagate_at(z, Voids([node], [180.0], [1.0]), medium).subsidence
        assert adjoint.reshape(-1)[node] == pytest.approx(np.sum(w * g), rel=1e-10)


def test_a_field_of_another_shape_is_refused():
    z, _ = hills(0)
    with pytest.raises(ValueError, match="field must have the shape"):
        subsidence_adjoint(z, np.zeros((3, 3)), 100.0, Medium.over(z, 5.0, 10.0))


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("graded", [False, True])
@pytest.mark.parametrize("rule", RULES)
def test_the_displacements_adjoint_is_its_transpose(rule, graded, seed):
    # U = b r grad(W), void by void: <U_x t, g_x> + <U_y t, g_y> =
    # <t, H^T (g_x, g_y)> on rugged ground, with a roof that dips
    rng = np.random.default_rng(200 + seed)
    z, x = hills(seed)
    roof = 150.0 + rng.uniform(-0.3, 0.3) * x
    cell = None if graded else 5.0
    kw = {"tan_beta": 2.0} if graded else {}
    medium = Medium.over(z, cell, 10.0, rule, horizontal_coefficient=0.3, **kw)
    t = rng.random(SHAPE)
    gx, gy = rng.standard_normal(SHAPE), rng.standard_normal(SHAPE)
    voids = Voids(np.arange(z.size), np.broadcast_to(roof, SHAPE).reshape(-1),
                  t.reshape(-1))  # fmt: skip
    moved = propagate_at(z, voids, medium)
    lhs = np.sum(moved.displacement_x * gx) + np.sum(moved.displacement_y * gy)
    rhs = np.sum(t * displacement_adjoint(z, gx, gy, roof, medium))
    scale = np.sum(
        np.abs(moved.displacement_x * gx) + np.abs(moved.displacement_y * gy)
    )
    assert abs(lhs - rhs) <= 1e-12 * scale


def test_the_displacements_adjoint_needs_a_coefficient():
    z, _ = hills(0)
    with pytest.raises(ValueError, match="horizontal_coefficient"):
        displacement_adjoint(z, np.zeros(SHAPE), np.zeros(SHAPE), 100.0,
                             Medium.over(z, 5.0, 10.0))  # fmt: skip
