"""Deformation indices of the land surface and the damage category they give.

Subsidence alone does not say what gets damaged; the tilt, the curvature and
the horizontal strain of the ground do. This module computes them at the nodes
of a raster from any subsidence and horizontal displacement (the
:class:`~landlab_subsidence.FiniteCellSubsidence` fields, or those of any other
source), and classifies each node into the Polish mining-area categories 0 to
V of ``docs/method.md`` (Section 7, Conventions), the worst index governing.

Derivatives are those of Landlab's link gradients: a first derivative at a
node is the mean of the gradients along its links on that axis (Landlab's
``calc_grad_at_link`` then ``map_mean_of_horizontal_links_to_node``), a central
difference inside the grid and a one-sided difference on its edges, never
NaN; a second derivative along an axis is the difference of the node's two
link gradients (the compact three-point stencil, exact for quadratics), and
on an edge node, which has one link on that axis, the one-sided second
difference, i.e. the value of the node next to it inside. The numbers are
computed with ``numpy.gradient`` and ``numpy.diff`` on the raster, which give
the same stencils (a test holds them equal to Landlab's to round-off) 5 to 13
times faster than Landlab's link machinery on grids of 10^6 to 2 x 10^4 nodes
(``benchmarks/bench_deformation.py``), which matters when the component keeps
the indices at every step. ``numpy.gradient`` applied twice would not do for
the second derivatives: a stencil two cells wide inside, and half the second
difference on the edges.
"""

from __future__ import annotations

import numpy as np
from landlab import RasterModelGrid

from landlab_subsidence._checks import finite_at_node
from landlab_subsidence.fields import INDEX_FIELDS

__all__ = [
    "CATEGORY_LABELS",
    "INDEX_FIELDS",
    "RADIUS_BOUNDS_KM",
    "STRAIN_BOUNDS_MM_PER_M",
    "TILT_BOUNDS_MM_PER_M",
    "curvature",
    "damage_category",
    "deformation_fields",
    "horizontal_strain",
    "tilt",
]

#: Names of the categories 0 to 5, as the tables write them.
CATEGORY_LABELS = ("0", "I", "II", "III", "IV", "V")

#: Upper bounds of tilt for categories 0 to IV (mm/m); above the last is V.
TILT_BOUNDS_MM_PER_M = (0.5, 2.5, 5.0, 10.0, 15.0)
#: Lower bounds of the radius of curvature for categories 0 to IV (km).
RADIUS_BOUNDS_KM = (40.0, 20.0, 12.0, 6.0, 4.0)
#: Upper bounds of horizontal strain for categories 0 to IV (mm/m).
STRAIN_BOUNDS_MM_PER_M = (0.3, 1.5, 3.0, 6.0, 9.0)

# The same bounds in SI. Dividing the table's exact decimal values gives the
# correctly rounded double of each bound, so a value written in SI (2.5e-3,
# 1 / 20000) lands exactly on it.
_TILT_BOUNDS = np.array([v / 1000.0 for v in TILT_BOUNDS_MM_PER_M])
_CURVATURE_BOUNDS = np.array([1.0 / (r * 1000.0) for r in RADIUS_BOUNDS_KM])
_STRAIN_BOUNDS = np.array([v / 1000.0 for v in STRAIN_BOUNDS_MM_PER_M])


def tilt(grid: RasterModelGrid, subsidence) -> np.ndarray:
    """Tilt of the ground: the magnitude of the gradient of the subsidence.

    Parameters
    ----------
    grid : RasterModelGrid
    subsidence : float, array at node, or field name
        Subsidence (positive down), in the grid's length units.

    Returns
    -------
    ndarray of float
        Tilt at every node (dimensionless): a central difference inside the
        grid, one-sided on its edges.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> w = 0.003 * grid.x_of_node + 0.004 * grid.y_of_node
    >>> np.round(tilt(grid, w), 12)
    array([0.005, 0.005, 0.005, 0.005, 0.005, 0.005, 0.005, 0.005, 0.005,
           0.005, 0.005, 0.005])
    """
    w = finite_at_node(grid, subsidence, "subsidence")
    gx, gy = _gradient(grid, w)
    return np.hypot(gx, gy)


def curvature(grid: RasterModelGrid, subsidence) -> np.ndarray:
    """Principal curvature of the subsidence with the larger magnitude.

    The principal curvatures are the eigenvalues of the Hessian of the
    subsidence ``w`` (small-slope approximation). The one of larger magnitude
    is returned with its sign, which follows ``w`` positive down: **positive
    where the ground is bent convex (hogging, at the rim of a trough, where it
    stretches), negative where it is bent concave (sagging, towards the
    middle of a trough, where it is compressed)**, so curvature and
    horizontal strain share their sign. Where the two principal curvatures
    have equal magnitude and opposite signs the positive one is returned. The
    radius of curvature of the damage table is ``1 / abs(curvature)``.

    Parameters
    ----------
    grid : RasterModelGrid
    subsidence : float, array at node, or field name
        Subsidence (positive down), in the grid's length units.

    Returns
    -------
    ndarray of float
        Curvature at every node, in 1 / (grid length unit). Compact
        three-point second differences (exact for any quadratic, on the
        edges too); the mixed derivative is the central difference of the
        first derivatives, averaged over both orders of differencing.

    Examples
    --------
    The middle of a trough sags (negative), its rim hogs (positive):

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 5), xy_spacing=100.0)
    >>> w = 0.5 - ((grid.x_of_node - 200.0) / 1000.0) ** 2
    >>> curvature(grid, w)[5:10] * 1e6
    array([-2., -2., -2., -2., -2.])
    >>> radius_km = 1.0 / abs(curvature(grid, w)[7]) / 1000.0
    >>> round(radius_km, 6)
    500.0
    """
    w = finite_at_node(grid, subsidence, "subsidence")
    wxx = _second_difference(grid, w, axis=1)
    wyy = _second_difference(grid, w, axis=0)
    gx, gy = _gradient(grid, w)
    # d/dy (dw/dx) and d/dx (dw/dy) agree inside the grid; averaging keeps the
    # edges symmetric under swapping x and y.
    wxy = 0.5 * (_gradient(grid, gx)[1] + _gradient(grid, gy)[0])
    return _dominant_eigenvalue(wxx, wyy, wxy)


def horizontal_strain(grid: RasterModelGrid, ux, uy) -> np.ndarray:
    """Principal horizontal strain of the ground with the larger magnitude.

    The strain is the symmetric part of the gradient of the horizontal
    displacement ``(ux, uy)``; its eigenvalue of larger magnitude is returned
    with its sign, **extension positive**, compression negative. Where the two
    principal strains have equal magnitude and opposite signs (pure shear) the
    extension is returned. A rigid rotation gives no strain.

    Parameters
    ----------
    grid : RasterModelGrid
    ux, uy : float, array at node, or field name
        Horizontal displacement in x and y, in the grid's length units.

    Returns
    -------
    ndarray of float
        Strain at every node (dimensionless): central differences inside the
        grid, one-sided on its edges.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 3), xy_spacing=2.0)
    >>> ux = 1e-3 * grid.x_of_node
    >>> uy = -4e-3 * grid.y_of_node
    >>> horizontal_strain(grid, ux, uy)[4]
    -0.004
    >>> x, y = grid.x_of_node, grid.y_of_node
    >>> rotation = horizontal_strain(grid, -0.01 * y, 0.01 * x)
    >>> float(np.abs(rotation).max())
    0.0
    """
    ux = finite_at_node(grid, ux, "ux")
    uy = finite_at_node(grid, uy, "uy")
    dux_dx, dux_dy = _gradient(grid, ux)
    duy_dx, duy_dy = _gradient(grid, uy)
    return _dominant_eigenvalue(dux_dx, duy_dy, 0.5 * (dux_dy + duy_dx))


def damage_category(tilt, curvature, strain) -> np.ndarray:
    """Mining-area damage category (0 to 5) of each point; the worst governs.

    The Polish categories 0 to V of ``docs/method.md``: each index is
    classified by its own bounds and the highest of the categories is returned.
    Inputs are in SI: tilt and strain dimensionless (the table's mm/m divided
    by 1000), curvature in 1/m (the table's radius ``R`` in km is
    ``1 / (1000 * abs(curvature))``). Signs are ignored: a category depends on
    magnitudes. A value exactly on a bound belongs to the lower category, as
    in the table (``T <= 0.5 mm/m`` is category 0, ``R >= 40 km`` is 0).
    Any of the three may be None when it is not known; the others then decide.

    Parameters
    ----------
    tilt, curvature, strain : float, array_like of float, or None
        Indices at the same points (broadcastable).

    Returns
    -------
    ndarray of int8
        Category 0 to 5 (:data:`CATEGORY_LABELS` names them).

    Examples
    --------
    >>> damage_category([0.4e-3, 3e-3, 0.4e-3], [1 / 50e3, 1 / 50e3, 1 / 5e3],
    ...                 [0.1e-3, 0.1e-3, 2e-3])
    array([0, 2, 4], dtype=int8)
    >>> damage_category(2.5e-3, None, None)
    array(1, dtype=int8)
    """
    parts = []
    for value, bounds, name in (
        (tilt, _TILT_BOUNDS, "tilt"),
        (curvature, _CURVATURE_BOUNDS, "curvature"),
        (strain, _STRAIN_BOUNDS, "strain"),
    ):
        if value is None:
            continue
        array = np.asarray(value)
        if not np.issubdtype(array.dtype, np.number) or np.issubdtype(
            array.dtype, np.complexfloating
        ):
            raise TypeError(f"{name} must be real numbers, got {array.dtype}")
        array = np.abs(array.astype(float))
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name} has non-finite values (NaN or infinite)")
        parts.append((array, bounds))
    if not parts:
        raise ValueError(
            "damage_category needs at least one of tilt, curvature, strain"
        )
    try:
        shape = np.broadcast_shapes(*(p[0].shape for p in parts))
    except ValueError:
        raise ValueError(
            "tilt, curvature and strain must have broadcastable shapes, got "
            + ", ".join(str(p[0].shape) for p in parts)
        ) from None
    category = np.zeros(shape, dtype=np.int8)
    for array, bounds in parts:
        # side="left": a value equal to a bound stays in the lower category
        np.maximum(category, np.searchsorted(bounds, array, side="left"), out=category)
    return category


def deformation_fields(
    grid: RasterModelGrid,
    subsidence="topographic__subsidence",
    ux="topographic__horizontal_displacement_x",
    uy="topographic__horizontal_displacement_y",
) -> dict[str, np.ndarray]:
    """All the deformation indices and the damage category, keyed by field name.

    Parameters
    ----------
    grid : RasterModelGrid
    subsidence : float, array at node, or field name
        Subsidence (positive down) in metres; the category assumes metres.
    ux, uy : float, array at node, field name, or None
        Horizontal displacement in metres. With both None there is no strain
        and tilt and curvature alone set the category.

    Returns
    -------
    dict of str to ndarray
        Arrays at node named as in :data:`INDEX_FIELDS`.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> fields = deformation_fields(grid, 0.004 * grid.x_of_node, None, None)
    >>> sorted(fields)
    ['subsidence__damage_category', 'topographic__curvature', 'topographic__tilt']
    >>> fields["subsidence__damage_category"][:4]
    array([2, 2, 2, 2], dtype=int8)
    """
    if (ux is None) != (uy is None):
        raise ValueError("ux and uy must be given together (or both None)")
    fields = {
        "topographic__tilt": tilt(grid, subsidence),
        "topographic__curvature": curvature(grid, subsidence),
    }
    if ux is not None:
        fields["topographic__horizontal_strain"] = horizontal_strain(grid, ux, uy)
    fields["subsidence__damage_category"] = damage_category(
        fields["topographic__tilt"],
        fields["topographic__curvature"],
        fields.get("topographic__horizontal_strain"),
    )
    return fields


# --------------------------------------------------------------------------
def _gradient(grid, values):
    """x and y derivatives at nodes, as the mean of each node's link gradients.

    ``numpy.gradient`` with ``edge_order=1`` is exactly that: central inside,
    one-sided on the edges.
    """
    d_dy, d_dx = np.gradient(
        np.reshape(values, grid.shape), grid.dy, grid.dx, edge_order=1
    )
    return d_dx.reshape(-1), d_dy.reshape(-1)


def _second_difference(grid, values, axis):
    """Second derivative along ``axis`` (1 = x, 0 = y) at every node."""
    values = np.reshape(values, grid.shape)
    if values.shape[axis] < 3:
        # two nodes along the axis: a straight line, no curvature to measure
        return np.zeros(grid.number_of_nodes)
    spacing = grid.dx if axis == 1 else grid.dy
    inner = np.diff(values, 2, axis=axis) / spacing**2
    pad = [(0, 0), (0, 0)]
    pad[axis] = (1, 1)
    return np.pad(inner, pad, mode="edge").reshape(-1)


def _dominant_eigenvalue(a, d, c):
    """Eigenvalue of larger magnitude of the symmetric 2x2 [[a, c], [c, d]]."""
    mean = 0.5 * (a + d)
    radius = np.hypot(0.5 * (a - d), c)
    return np.where(mean >= 0.0, mean + radius, mean - radius)
