"""The lattice in the mining engineer's terms: Knothe's radius of influence.

Knothe's influence function ``exp(-pi r**2 / R**2) / R**2`` is a Gaussian of
variance ``R**2 / (2 pi)`` per axis. A void ``n = depth / b`` plates below a
flat surface spreads on the lattice as the outer product of two binomials of
variance ``n a**2 / 4`` per axis (``a`` the node spacing, ``b`` the
``cell_height``; ``docs/method.md``, Section 1). The functions here set the
two equal at one depth::

    n a**2 / 4 = R**2 / (2 pi),    so    b = pi a**2 depth / (2 R**2),

and the same through Knothe's angle of draw, ``tan(beta) = depth / R``.

**What "depth" means.** The depth is the land surface's elevation over the
void minus the void's roof elevation. The lattice counts it in plates from
the void's plate to the surface plate; plate 0 is centred on the highest node
(on flat ground, the surface), so a roof exactly ``n b`` below a flat surface
lies at the centre of plate ``-n`` and climbs ``n`` plates. A roof between
the node-centred (even) plates is shared between the two around it, in the
proportions that put its mean number of plates at ``depth / b``
(:meth:`~landlab_subsidence.engine.Medium.shares`), so the component's trough
has the variance ``a**2 depth / (4 b)`` at every depth and the relation is
exact on flat ground wherever the roof lies.

**Only at the depth given.** The stochastic medium spreads as the square
root of the depth (``R`` grows as ``sqrt(depth)`` for a fixed ``b``),
Knothe's as the depth itself (``R = depth / tan(beta)`` for a fixed angle).
A ``cell_height`` matched at one depth gives a narrower trough than Knothe's
deeper down and a wider one above.
"""

from __future__ import annotations

import math

from landlab_subsidence._checks import positive_number
from landlab_subsidence.engine.medium import lattice_radius

__all__ = [
    "cell_height_for_influence_radius",
    "cell_height_for_tan_beta",
    "influence_radius",
    "tan_beta",
]


def cell_height_for_influence_radius(
    radius: float, depth: float, spacing: float
) -> float:
    """The ``cell_height`` whose trough has Knothe's radius of influence at a depth.

    ``b = pi a**2 depth / (2 R**2)``: a void ``depth / b`` plates down then
    spreads with Knothe's variance ``R**2 / (2 pi)`` per axis (see the module
    docstring for what depth means and when the component matches exactly).

    Parameters
    ----------
    radius : float
        Knothe's radius of influence ``R`` (length).
    depth : float
        From the void's roof up to the land surface over it (length).
    spacing : float
        The grid's node spacing ``a`` (the lattice's cell width).

    Returns
    -------
    float
        The plate height ``b``, in the same length units.

    Examples
    --------
    A 10 m grid and a radius of influence of 100 m, 200 m down:

    >>> b = cell_height_for_influence_radius(100.0, 200.0, 10.0)
    >>> round(b, 4), round(200.0 / b, 2)  # the plate height, the plates climbed
    (3.1416, 63.66)
    >>> round(influence_radius(b, 200.0, 10.0), 12)
    100.0
    """
    radius = positive_number(radius, "radius")
    depth = positive_number(depth, "depth")
    spacing = positive_number(spacing, "spacing")
    return math.pi * spacing**2 * depth / (2.0 * radius**2)


def influence_radius(cell_height: float, depth: float, spacing: float) -> float:
    """Knothe's radius of influence of the lattice's trough at a depth.

    ``R = a sqrt(pi depth / (2 b))``, the inverse of
    :func:`cell_height_for_influence_radius`.

    Parameters
    ----------
    cell_height : float
        The plate height ``b``.
    depth : float
        From the void's roof up to the land surface over it.
    spacing : float
        The node spacing ``a``.

    Returns
    -------
    float

    Examples
    --------
    The radius grows as the square root of the depth:

    >>> influence_radius(5.0, 200.0, 10.0) * 2 == influence_radius(5.0, 800.0, 10.0)
    True
    """
    cell_height = positive_number(cell_height, "cell_height")
    depth = positive_number(depth, "depth")
    spacing = positive_number(spacing, "spacing")
    return float(lattice_radius(depth, cell_height, spacing))


def cell_height_for_tan_beta(tan_beta: float, depth: float, spacing: float) -> float:
    """The ``cell_height`` for Knothe's angle of draw ``beta`` at a depth.

    ``R = depth / tan(beta)``, then :func:`cell_height_for_influence_radius`:
    ``b = pi a**2 tan(beta)**2 / (2 depth)``.

    Parameters
    ----------
    tan_beta : float
        ``tan(beta)``, the depth over the radius of influence.
    depth, spacing : float
        As for :func:`cell_height_for_influence_radius`.

    Returns
    -------
    float

    Examples
    --------
    >>> cell_height_for_tan_beta(2.0, 200.0, 10.0) == (
    ...     cell_height_for_influence_radius(100.0, 200.0, 10.0))
    True
    """
    tan_beta = positive_number(tan_beta, "tan_beta")
    depth = positive_number(depth, "depth")
    return cell_height_for_influence_radius(depth / tan_beta, depth, spacing)


def tan_beta(cell_height: float, depth: float, spacing: float) -> float:
    """``tan(beta) = depth / R`` of the lattice's trough at a depth.

    Parameters
    ----------
    cell_height, depth, spacing : float
        As for :func:`influence_radius`.

    Returns
    -------
    float

    Examples
    --------
    >>> round(tan_beta(cell_height_for_tan_beta(1.8, 350.0, 5.0), 350.0, 5.0), 12)
    1.8
    """
    return positive_number(depth, "depth") / influence_radius(
        cell_height, depth, spacing
    )
