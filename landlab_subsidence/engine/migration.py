"""The finite-cell engine: migration of cavities through a lattice of plates.

This module is the mathematics of the package and knows nothing of Landlab:
it works on plain 2-D numpy arrays (row = y, column = x) and uses only numpy
and scipy. It implements the lattice of Litwiniszyn's stochastic theory as the
finite-cell method describes it (see ``docs/method.md``):

* the medium above a void is divided into plates of height ``b``
  (``cell_height``), each a raster of square cells of width ``a``
  (``spacing``); consecutive plates are offset by half a cell, so that even
  plates are node-centred and odd plates corner-centred;
* a cavity in a cell moves up into the four cells of the plate above that
  overlap it, a quarter into each;
* a portion of cavity that arrives in a cell whose plate holds or lies above
  the local land surface is captured there and lowers the surface;
* the lattice is unbounded: what ends outside the grid is counted, not lost.

Plate indices come from rounding elevation differences to whole plates,
``plate = floor((z - z_top) / b + 1/2)`` with ``z_top`` the highest node of the
land surface, so that on a flat surface the surface plate (index 0) is
node-centred. A corner-centred cell's land surface is the mean elevation of its
four nodes, and what it captures is shared equally among them. A void whose own
plate is corner-centred is shared equally among the four corner cells around
its node, which is the same as placing it one plate lower at its node (and the
flux-vector rule treats that share as sent up from the node). On a
flat surface a void ``n`` plates down (``n`` even) therefore spreads as the
outer product of two binomial distributions ``C(n, k) / 2**n``; an odd ``n``
behaves as ``n + 1``.

Three ways of moving cavity give the same numbers:

* the plate-by-plate march in numpy, with capture against the land surface at
  every plate (:func:`propagate` with ``method="march"``): the literal method,
  kept as the reference the others are tested against;
* over the plates that lie wholly below the land surface of the region the
  cavity reaches, the ``n``-fold migration is a convolution with a separable
  binomial kernel whose discrete Fourier transform is known in closed form,
  ``cos(pi k / L) ** n`` per axis; it is done with one real FFT per distinct
  void plate and one inverse FFT, never transforming the kernel;
* the compiled climb (``landlab_subsidence.engine._kernels``, numba), which takes
  all the plates of a band in one sweep down the rows of the window, a few
  rows per plate held in cache; it climbs the relief band, with capture, and
  any stretch of the plates below it where that is cheaper than another FFT
  (many void plates close together).

Only the band of plates that the relief of the land surface spans is climbed
with capture, and only over the window that the cavity can reach: the void's
bounding box widened by the distance beyond which the binomial tail holds less
than :data:`TAIL_MASS` of the void. Whatever would leave that window is counted
as outside the grid, so the volume budget closes to round-off.

Horizontal displacement follows the flux-vector rule of the paper (Sec. 3 and
5): each of the four cells A, B, C, D below a capturing cell E sends a quarter
of what passed through it along the line joining its centre to E's; the mass
moves opposite to the resultant, so per unit void

``u_x(E) = a / (8 b) * ((p_B + p_D) - (p_A + p_C))``

with B, D the cells on E's +x side, and likewise in y. Surface points move
towards the void; in the continuum limit ``u = (a**2 / 4 b) dw/dx``. Under
the ``"continuum"`` rule, wherever the window is not flat, the surface moves
by that limit itself
(:func:`~landlab_subsidence.engine.lattice.gradient_displacement`): there
the flux vector of captured cavity is bent by the capture of its neighbours.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
import scipy.fft
from numba.core import event as numba_event

from landlab_subsidence.engine import _kernels
from landlab_subsidence.engine.lattice import GRADIENT_MARGIN
from landlab_subsidence.engine.lattice import SURFACE_RULES
from landlab_subsidence.engine.lattice import Window
from landlab_subsidence.engine.lattice import band_capture_fraction
from landlab_subsidence.engine.lattice import band_transform
from landlab_subsidence.engine.lattice import binomial_transform
from landlab_subsidence.engine.lattice import capture_fraction
from landlab_subsidence.engine.lattice import climb_up
from landlab_subsidence.engine.lattice import continuum_step
from landlab_subsidence.engine.lattice import down_share
from landlab_subsidence.engine.lattice import even_plate_above
from landlab_subsidence.engine.lattice import flux
from landlab_subsidence.engine.lattice import gradient_displacement
from landlab_subsidence.engine.lattice import local_step
from landlab_subsidence.engine.lattice import relief_band
from landlab_subsidence.engine.lattice import ring_loss
from landlab_subsidence.engine.lattice import surface_levels
from landlab_subsidence.engine.medium import Medium
from landlab_subsidence.engine.medium import MediumSpec
from landlab_subsidence.engine.medium import Voids

__all__ = [
    "FIRST_COMPILE_MESSAGE",
    "FirstCompileNotice",
    "SurfaceMovement",
    "propagate",
    "propagate_at",
    "warm_up",
]


# Relative costs of one full-window FFT (per cell and per log2 of the size) and
# of one compiled plate step (per cell), used only to choose between paths
# that give the same numbers. Measured roughly on this project's machine.
_FFT_COST_PER_CELL_LOG = 0.9
_STEP_COST_PER_CELL = 1.0

# A plate no climb reaches: below it nothing is captured.
_NEVER = 2**62


@dataclass
class SurfaceMovement:
    """Movement of the land surface caused by voids, as the lattice gives it.

    Attributes
    ----------
    subsidence : ndarray of float
        Lowering of the land surface at nodes (positive down), in the units of
        the void thickness, over ``region`` of the grid.
    displacement_x, displacement_y : ndarray of float
        Horizontal displacement of the land surface at nodes, in the grid's
        x (column) and y (row) directions, over ``region``.
    void_volume : float
        Volume of the voids that were propagated.
    outside_volume : float
        Volume of surface lowering that fell outside the grid.
    region : tuple of slice
        The rows and columns of the grid the arrays cover: the whole grid,
        or with ``crop=True`` only the part the voids can reach.
    slip_volume : float
        Volume of surface lowering by the slip of sloping ground
        (:attr:`Medium.slope_slip_coefficient`), which no void opened: the
        subsidence's volume on the grid is ``void_volume - outside_volume +
        slip_volume``.

    Examples
    --------
    A unit void two plates under the middle of a 9 x 9 grid, cropped to the
    nodes it can reach; the surface on either side moves towards the trough:

    >>> import numpy as np
    >>> z = np.zeros((9, 9))
    >>> moved = propagate_at(z, Voids([40], [-2.0], [1.0]),
    ...                      Medium.over(z, cell_height=1.0), crop=True)
    >>> moved.region
    (slice(2, 7, None), slice(2, 7, None))
    >>> moved.subsidence[1:4, 1:4] * 16
    array([[1., 2., 1.],
           [2., 4., 2.],
           [1., 2., 1.]])
    >>> moved.displacement_x[2] * 64
    array([ 0.,  4.,  0., -4.,  0.])
    >>> moved.void_volume, moved.outside_volume
    (1.0, 0.0)
    """

    subsidence: np.ndarray
    displacement_x: np.ndarray
    displacement_y: np.ndarray
    void_volume: float
    outside_volume: float
    region: tuple[slice, slice] = (slice(None), slice(None))
    slip_volume: float = 0.0


# --------------------------------------------------------------------------
# propagation
# --------------------------------------------------------------------------
def propagate(
    surface: np.ndarray,
    thickness: np.ndarray,
    roof_elevation: np.ndarray | float,
    cell_height: float | None = None,
    spacing: float = 1.0,
    method: str = "auto",
    surface_rule: str = "continuum",
    horizontal_coefficient: float | None = None,
    tan_beta: float | None = None,
    propagation_angle: float = 90.0,
    propagation_direction: float = 0.0,
    slope_slip_coefficient: float | None = None,
    *,
    medium: MediumSpec | None = None,
) -> SurfaceMovement:
    """Propagate voids up to the land surface through the finite-cell lattice.

    Parameters
    ----------
    surface : ndarray of float, shape (n_rows, n_cols)
        Elevation of the land surface at nodes.
    thickness : ndarray of float, shape (n_rows, n_cols) or (m, n_rows, n_cols)
        Thickness of the void (volume per plan area) at nodes, for one void
        or a stack of ``m`` voids; zero where there is none.
    roof_elevation : float or ndarray of float
        Elevation of each void's roof, broadcastable to ``thickness``. A void
        whose roof lies in the surface plate subsides in place; one whose
        roof falls between the node-centred plates is shared between the two
        around it (:meth:`~landlab_subsidence.engine.medium.Medium.shares`).
    cell_height : float or None
        Plate height ``b``; None with ``tan_beta``.
    spacing : float, optional
        Cell width ``a`` (the raster's node spacing).
    method : {"auto", "march", "fft"}, optional
        ``"march"`` climbs every plate one by one; ``"fft"`` uses the
        closed-form transform for every plate below the land surface;
        ``"auto"`` picks the cheapest mix. All give the same numbers.
    surface_rule : {"continuum", "nearest", "linear"}, optional
        How a cell meets the land surface (``docs/method.md``, section 3):
        ``"continuum"`` climbs the relief band one plate at a time on the
        node lattice, capturing at the mean height of the land surface over
        each node's cell, and converges to the continuum medium on sloping
        ground; ``"nearest"``, the paper's literal rule, rounds the surface
        to whole plates; ``"linear"`` lets a cell the surface crosses capture
        the fraction of its cavity its position gives. All the same on a
        flat surface.
    horizontal_coefficient : float, optional
        The surface moves sideways by ``U = b r grad(W)``, void by void
        (:attr:`Medium.horizontal_coefficient`); by default the medium's own
        displacement.
    tan_beta : float, optional
        Instead of ``cell_height``, plates that thin with depth so that one
        ``tan(beta)`` gives Knothe's trough at every depth
        (:attr:`Medium.tan_beta`).
    propagation_angle, propagation_direction : float, optional
        An inclined seam's drift (:attr:`Medium.propagation_angle`).
    slope_slip_coefficient : float, optional
        Sloping ground slides further down its slope
        (:attr:`Medium.slope_slip_coefficient`).
    medium : MediumSpec, optional
        The medium built once (its plates, rule, drift, slip, horizontal
        coefficient and datum), instead of the loose parameters above
        (:class:`~landlab_subsidence.engine.medium.MediumSpec`).

    Returns
    -------
    SurfaceMovement

    Examples
    --------
    A unit cavity four plates below a flat surface gives the paper's Fig. 17:

    >>> import numpy as np
    >>> surface = np.zeros((5, 5))
    >>> void = np.zeros((5, 5))
    >>> void[2, 2] = 1.0
    >>> moved = propagate(surface, void, roof_elevation=-4.0, cell_height=1.0)
    >>> moved.subsidence * 256
    array([[ 1.,  4.,  6.,  4.,  1.],
           [ 4., 16., 24., 16.,  4.],
           [ 6., 24., 36., 24.,  6.],
           [ 4., 16., 24., 16.,  4.],
           [ 1.,  4.,  6.,  4.,  1.]])
    >>> moved.outside_volume
    0.0
    """
    surface = np.asarray(surface, dtype=float)
    if surface.ndim != 2:
        raise ValueError(f"surface must be 2-D, got shape {surface.shape}")
    spec = MediumSpec.of(
        medium, cell_height=cell_height, surface_rule=surface_rule,
        horizontal_coefficient=horizontal_coefficient, tan_beta=tan_beta,
        propagation_angle=propagation_angle,
        propagation_direction=propagation_direction,
        slope_slip_coefficient=slope_slip_coefficient,
    )  # fmt: skip
    voids = Voids.from_arrays(thickness, roof_elevation, surface.shape)
    return propagate_at(surface, voids, spec.over(surface, spacing), method)


def propagate_at(
    surface: np.ndarray,
    voids: Voids,
    medium: Medium,
    method: str = "auto",
    crop: bool = False,
) -> SurfaceMovement:
    """Propagate voids given node by node through a medium; see :func:`propagate`.

    Parameters
    ----------
    surface : ndarray of float, shape (n_rows, n_cols)
        Elevation of the land surface at nodes.
    voids : Voids
        The voids, node by node.
    medium : Medium
        The medium (:meth:`Medium.over` the whole land surface: where its
        plates are anchored and where its relief band starts). A part of a
        grid computed apart with the whole grid's medium climbs as the whole
        does (:mod:`landlab_subsidence.datasets.chunked`).
    method : {"auto", "march", "fft"}, optional
        As for :func:`propagate`.
    crop : bool, optional
        Return the movement only over the rows and columns the voids can
        reach (``SurfaceMovement.region``), which costs nothing elsewhere.

    Returns
    -------
    SurfaceMovement

    Examples
    --------
    >>> import numpy as np
    >>> z = np.zeros((3, 3))
    >>> voids = Voids(np.array([4]), np.array([-2.0]), np.array([1.0]))
    >>> moved = propagate_at(z, voids, Medium.over(z, cell_height=1.0))
    >>> moved.subsidence * 16
    array([[1., 2., 1.],
           [2., 4., 2.],
           [1., 2., 1.]])
    """
    surface = np.asarray(surface, dtype=float)
    if surface.ndim != 2:
        raise ValueError(f"surface must be 2-D, got shape {surface.shape}")
    if method not in ("auto", "march", "fft"):
        raise ValueError(f"method must be 'auto', 'march' or 'fft', got {method!r}")
    if not isinstance(voids, Voids):
        raise TypeError(f"voids must be a Voids, got {type(voids).__name__}")
    if not isinstance(medium, Medium):
        raise TypeError(f"medium must be a Medium, got {type(medium).__name__}")
    if len(voids) == 0:
        shape = (0, 0) if crop else surface.shape
        region = (slice(0, 0), slice(0, 0)) if crop else (slice(None), slice(None))
        return SurfaceMovement(
            np.zeros(shape), np.zeros(shape), np.zeros(shape), 0.0, 0.0, region
        )
    plan = medium.plan(surface, voids)
    spread = None
    if medium.horizontal_coefficient is not None:
        # U = b r grad(W) void by void is b grad of the sum of r W: the same
        # medium carries the voids once more, each weighted by its radius
        radius = medium.influence_radius(voids, surface)
        spread = medium.shares(
            Voids(voids.nodes, voids.roof, voids.thickness * radius), surface
        )
    area = medium.spacing**2
    win = plan.window
    row0, col0, z_pad = win.row0, win.col0, win.surface
    flat = medium.rule != "continuum" and z_pad.min() == z_pad.max()

    def climb(z_pad, shares):
        shares = plan.in_window(shares)
        if plan.ground is not None:
            return local_climb(plan, shares, method != "march")
        if method == "march":
            return _numpy_march(z_pad, plan, shares)
        return _fast_climb(z_pad, plan, shares, method, flat)

    shares = plan.shares
    w, ux, uy, lost = climb(z_pad, shares)
    moving = None
    if spread is not None:
        # grad(w) is gradient_displacement's with kappa = 1 / (2 a); voids
        # that all open at the land surface have no radius, and no shares
        moving = climb(z_pad, spread)[0] if spread.plate.size else np.zeros(w.shape)
        factor = medium.horizontal_coefficient / (2.0 * medium.spacing)
    elif ux is None and medium.kappa == 0.0:
        # graded plates: the medium's own displacement at the surface is nil
        ux, uy = np.zeros(w.shape), np.zeros(w.shape)
    elif ux is None:
        # the continuum rule's surface moves by a**2 / (4 b) grad(w)
        moving, factor = w, medium.kappa
    del z_pad
    if moving is not None:
        # grad(w) reaches beyond the subsidence (gradient_displacement)
        m = GRADIENT_MARGIN
        ux, uy = gradient_displacement(moving, factor, beyond=m)
        w = np.pad(w, m)
        row0, col0 = row0 - m, col0 - m
        win = Window(row0, col0, w.shape, None)

    # the part of the window that lies on the grid (none of it where the
    # drift has carried the window past the grid's edge)
    (rows_on, cols_on), on_grid = win.overlap(surface.shape)
    g0, g1, h0, h1 = rows_on.start, rows_on.stop, cols_on.start, cols_on.stop
    total = float(w.sum())
    if crop:
        region = (slice(g0, g1), slice(h0, h1))
        subsidence = w[on_grid]
        displacement_x = ux[on_grid]
        displacement_y = uy[on_grid]
        inside = total if subsidence.shape == w.shape else float(subsidence.sum())
    else:
        region = (slice(None), slice(None))
        subsidence = np.zeros(surface.shape)
        displacement_x = np.zeros(surface.shape)
        displacement_y = np.zeros(surface.shape)
        inner = np.s_[g0:g1, h0:h1]
        subsidence[inner] = w[on_grid]
        displacement_x[inner] = ux[on_grid]
        displacement_y[inner] = uy[on_grid]
        inside = float(subsidence[inner].sum())
    slip = 0.0
    if medium.slope_slip_coefficient is not None:
        slip = _slope_slip(
            surface, region, subsidence, displacement_x, displacement_y, medium
        )
    return SurfaceMovement(
        subsidence,
        displacement_x,
        displacement_y,
        float(voids.thickness.sum()) * area,
        float(total - inside + lost) * area,
        region,
        slip * area,
    )


def _slope_slip(surface, region, w, ux, uy, medium):
    """Add the slip of sloping ground to ``w``, ``ux`` and ``uy`` (in place)
    over ``region``, and return its vertical part's sum.

    ``U_slip = -D w grad(z)`` and ``w_slip = D w |grad(z)|**2``
    (:attr:`Medium.slope_slip_coefficient`).
    """
    grad_x, grad_y = _surface_gradient(surface, region, medium.spacing)
    if grad_x.size == 0:
        return 0.0
    moving = medium.slope_slip_coefficient * w
    ux -= moving * grad_x
    uy -= moving * grad_y
    extra = moving * (grad_x**2 + grad_y**2)
    w += extra
    return float(extra.sum())


def slope_slip_factor(surface, region, medium):
    """``1 + D |grad(z)|**2``: what the slip of sloping ground multiplies the
    subsidence by over ``region``, a diagonal of the map from voids to
    subsidence (as ``_slope_slip`` applies it)."""
    grad_x, grad_y = _surface_gradient(surface, region, medium.spacing)
    return 1.0 + medium.slope_slip_coefficient * (grad_x**2 + grad_y**2)


def _surface_gradient(surface, region, spacing):
    """The land surface's gradient over ``region``: central differences with
    the surface continued at its edge beyond the grid, as the engine continues
    it, so that a chunk widened by a halo gives the whole grid's numbers."""
    rows, cols = (
        range(*r.indices(n)) for r, n in zip(region, surface.shape, strict=True)
    )
    if len(rows) == 0 or len(cols) == 0:
        return np.zeros((0, 0)), np.zeros((0, 0))
    ring = np.pad(surface, 1, mode="edge")[
        rows.start : rows.stop + 2, cols.start : cols.stop + 2
    ]
    grad_y, grad_x = np.gradient(ring, spacing)
    return grad_x[1:-1, 1:-1], grad_y[1:-1, 1:-1]


def lattice_bands(node_level, void_plate):
    """Plates that bound the lattice's work under the ``"nearest"`` and
    ``"linear"`` rules: the lowest level (below it nothing is captured), the
    top of the capture-free plates, and the summit (an even plate, where
    every cell has captured all, at or above every void's plate: a void
    shared between plates around a land surface rounded to the plate below
    has a share above it)."""
    lowest = int(math.floor(node_level.min()))
    summit = even_plate_above(max(float(node_level.max()), float(np.max(void_plate))))
    # Below `free_top` no cell of the window holds the land surface: nothing is
    # captured there and the migration is a plain convolution.
    free_top = lowest - 1 if lowest % 2 else lowest - 2
    return lowest, free_top, summit


def lattice_levels(z_pad, medium):
    """The capture levels of the node and the corner cells of a window
    (``z_pad``, its surface extended by one node on every side) under the
    ``"nearest"`` or ``"linear"`` rule: a corner's surface is the mean of
    its four nodes'."""
    top, cell_height, rule = medium.top, medium.cell_height, medium.rule
    node_level = surface_levels(z_pad[1:-1, 1:-1], top, cell_height, rule)
    corner_level = surface_levels(down_share(z_pad), top, cell_height, rule)
    return node_level, corner_level


def _numpy_march(z_pad, plan, shares):
    """The literal plate-by-plate march in numpy, the reference for the rest."""
    medium = plan.medium
    if medium.rule == "continuum":
        return _continuum_march(plan, shares)
    node_level, corner_level = lattice_levels(z_pad, medium)
    _, _, summit = lattice_bands(node_level, shares.plate)
    deepest = int(shares.plate[0])
    nodes = np.zeros(node_level.shape)
    node_w, node_ux, node_uy, corner_w, corner_ux, corner_uy, lost = _march(
        nodes, deepest, summit, shares, node_level, corner_level, medium.kappa
    )
    w = node_w + down_share(corner_w)
    ux = node_ux + down_share(corner_ux)
    uy = node_uy + down_share(corner_uy)
    return w, ux, uy, lost + ring_loss(corner_w)


def _continuum_march(plan, shares):
    """The ``"continuum"`` rule in numpy: the lattice, then the relief band.

    Below the medium's band start no cell captures and the cavity climbs the
    ordinary lattice. Through the band it climbs one plate at a time on the
    node lattice (:func:`~landlab_subsidence.engine.lattice.continuum_step`),
    and a cell of plate ``k`` keeps the fraction of what arrives that
    :func:`~landlab_subsidence.engine.lattice.band_capture_fraction` gives
    its level (:func:`~landlab_subsidence.engine.lattice.cell_mean_levels`),
    with every node in every plate.
    """
    medium, level, summit = plan.medium, plan.level, plan.summit
    kappa = medium.kappa
    start = medium.band_start
    shape = level.shape
    nodes = np.zeros(shape)
    lost = 0.0
    plate = plan.first
    while plate < start:
        _place(nodes, shares, plate)
        corners, _, _ = climb_up(nodes, grow=True)
        lost += ring_loss(corners)
        nodes, _, _ = climb_up(corners, grow=False)
        plate += 2
    w = np.zeros(shape)
    while True:
        # a cell of this plate keeps the fraction of the arriving cavity that
        # its level gives
        _place(nodes, shares, plate)
        kept = band_capture_fraction(plate, level)
        w += kept * nodes
        nodes -= kept * nodes
        if plate >= summit:
            break
        nodes, _, _, gone = continuum_step(nodes, kappa)
        lost += gone
        plate += 1
    if nodes.any():
        raise AssertionError("cavity left above the summit plate")
    return w, None, None, lost


def local_climb(plan, shares, compiled=True):
    """The climb of Knothe's medium graded from the ground above.

    (:attr:`~landlab_subsidence.engine.medium.Medium.local_grading`.) The
    ``shares`` (the plan's, or the same voids weighted otherwise, in the
    window's rows and columns) climb the ``plan``'s window from its first
    plate:
    below the medium's band start two plates a step, through the band one
    plate a step with the ``"continuum"`` rule's capture at ``level``, each
    cell of the plan's ``ground`` spreading by its own
    :meth:`~landlab_subsidence.engine.medium.Medium.spread_ratio` of the
    lattice's variance (:func:`~landlab_subsidence.engine.lattice.local_step`).
    The graded plates, counted from ``top``, are only the steps the climb is
    taken in: where every ratio is one it is the lattice's own climb. Both
    the numpy march (``compiled=False``, the reference) and the compiled one
    (``_kernels.local_climb``) give the same numbers. The medium's own
    horizontal displacement is nil here (:attr:`Medium.kappa`).

    Returns
    -------
    w, None, None, lost
        The cavity each window cell captured, no displacement of the medium's
        own, and what left the window.

    Examples
    --------
    Over a uniform slope the numpy march and the compiled climb agree, and
    every bit of the void is captured or left the window:

    >>> import numpy as np
    >>> z = np.tile(2.0 * np.arange(15.0), (15, 1))
    >>> medium = Medium.over(z, None, 10.0, tan_beta=2.0)
    >>> plan = medium.plan(z, Voids([112], [-60.0], [1.0]))
    >>> shares = plan.in_window(plan.shares)
    >>> w, _, _, lost = local_climb(plan, shares)
    >>> slow, _, _, lost_slow = local_climb(plan, shares, compiled=False)
    >>> bool(np.allclose(w, slow, rtol=0, atol=1e-15)), round(w.sum() + lost, 12)
    (True, 1.0)
    """
    medium, level, ground = plan.medium, plan.level, plan.ground
    start, first, summit = medium.band_start, plan.first, plan.summit
    shape = level.shape
    if compiled:
        nodes = np.zeros((shape[0] + 2, shape[1] + 2))
        w = np.zeros(shape)
        elevation = medium.plate_elevation(np.arange(first, summit + 1))
        ground = np.ascontiguousarray(ground)
        lost = _local_compiled(plan, shares, nodes, w, elevation, ground)
        return w, None, None, lost
    nodes = np.zeros(shape)
    w = np.zeros(shape)
    lost = 0.0
    plate = first
    while True:
        _place(nodes, shares, plate)
        if plate >= start:
            kept = band_capture_fraction(plate, level)
            w += kept * nodes
            nodes -= kept * nodes
            if plate >= summit:
                break
        step = 1 if plate >= start else 2
        ratio = medium.spread_ratio(ground, plate, plate + step)
        nodes, gone = local_step(nodes, ratio, step)
        lost += gone
        plate += step
    return w, None, None, lost


#: Cells times steps from which a compiled call of the local climb is cut
#: into strips of rows, one a thread (below it the threads cost more).
_LOCAL_MIN_CALL = 250_000


def _local_compiled(
    plan, shares, nodes, w, elevation, ground, strips=None, min_call=_LOCAL_MIN_CALL
):
    """:func:`local_climb`'s compiled climb (the numbers of its numpy march).

    The voids are placed as their plate is reached, over the box of rows and
    columns the cavity has reached (one cell wider a step). The steps up to
    the next void's plate (the band's start, the summit) are swept up to
    :data:`~landlab_subsidence.engine._kernels.LOCAL_FUSED` at a time
    (``_kernels.local_sweep``: each row of a step made as soon as the step
    before has made the rows it needs, so the rows are read once for all of
    them; a single step is ``local_rows``). A call of enough work is cut
    into strips of rows made at once on the band's threads
    (``local_sweep_rows``, ``local_rows`` into a second array): the same
    numbers, what left the window to round-off. ``strips`` (the band's
    threads by default) and ``min_call`` are the warm-up's and the tests'
    to choose.
    """
    medium, level = plan.medium, plan.level
    start, first, summit = medium.band_start, plan.first, plan.summit
    rows, cols = w.shape
    width = cols + 4
    strips = _kernels._band_threads() if strips is None else strips
    fused = _kernels.LOCAL_FUSED
    buffers = [
        ([np.zeros((fused, width)) for _ in range(3)]
         + [np.zeros((fused, 3 * width)) for _ in range(2)])
        for _ in range(strips)
    ]  # fmt: skip
    works = [None] * strips
    pool = _kernels._band_pool() if strips > 1 else None
    src, dst = nodes, np.zeros(nodes.shape) if strips > 1 else None
    box = None
    lost = 0.0
    placed = 0
    plate = first
    while True:
        upto = int(np.searchsorted(shares.plate, plate, side="right"))
        if upto > placed:
            r, c = shares.row[placed:upto], shares.col[placed:upto]
            _kernels.scatter_add(src, r, c, shares.thickness[placed:upto], 1)
            here = (int(r.min()) + 1, int(r.max()) + 1, int(c.min()) + 1,
                    int(c.max()) + 1)  # fmt: skip
            box = here if box is None else (
                min(box[0], here[0]), max(box[1], here[1]),
                min(box[2], here[2]), max(box[3], here[3]),
            )  # fmt: skip
            placed = upto
        if plate >= summit:
            if box is not None:
                _kernels.local_capture(src, w, level, plate, *box)
            break
        if box is None:
            plate += 1 if plate >= start else 2
            continue
        r_lo, r_hi, c_lo, c_hi = box
        # the steps up to the next void's plate, the band's start or the summit
        step, limit = (2, start) if plate < start else (1, summit)
        if placed < shares.plate.size:
            limit = min(limit, int(shares.plate[placed]))
        n = max(min((limit - plate) // step, fused), 1)
        work = (r_hi - r_lo + 3) * (c_hi - c_lo + 3) * n
        cut = None
        if strips > 1 and work >= min_call and r_hi - r_lo >= 8 * strips:
            # the rows the last of the n steps makes
            made = (max(r_lo - n, 0), min(r_hi + n, rows + 1) + 1)
            cut = np.linspace(*made, strips + 1).astype(int)
        if n > 1:
            z = elevation[plate - first :]
            if cut is None:
                lost = _kernels.local_sweep(src, n, step, plate, *box, ground, level,
                                            w, z, medium.top, *buffers[0],
                                            lost)  # fmt: skip
            else:
                for k in range(strips):
                    need = (int(cut[k + 1] - cut[k]) + 2 * n + 2, cols + 2)
                    if works[k] is None or works[k].shape[0] < need[0]:
                        # (every row a strip reads is copied in first)
                        works[k] = np.empty(need)
                calls = [
                    (src, works[k], dst, int(cut[k]), int(cut[k + 1]), n, step,
                     plate, *box, ground, level, w, z, medium.top, *buffers[k])
                    for k in range(strips)
                ]  # fmt: skip
                futures = [pool.submit(_kernels.local_sweep_rows, *call)
                           for call in calls[1:]]  # fmt: skip
                gone = _kernels.local_sweep_rows(*calls[0])
                for future in futures:
                    gone = gone + future.result()
                for k in range(n):
                    lost += gone[k]
                src, dst = dst, src
        else:
            z0, z1 = elevation[plate - first], elevation[plate + step - first]
            capture = plate >= start
            if cut is None:
                lost += _kernels.local_rows(
                    src, src, r_lo - 1, r_hi + 2, *box, ground, z0, z1, medium.top,
                    0.125 * step, *(b[0] for b in buffers[0]), plate, level, w,
                    capture,
                )  # fmt: skip
            else:
                # (in the band each strip takes the capture into w in its rows)
                calls = [
                    (src, dst, int(cut[k]), int(cut[k + 1]), *box, ground, z0, z1,
                     medium.top, 0.125 * step, *(b[0] for b in buffers[k]), plate,
                     level, w, capture)
                    for k in range(strips)
                ]  # fmt: skip
                futures = [pool.submit(_kernels.local_rows, *call)
                           for call in calls[1:]]  # fmt: skip
                lost += _kernels.local_rows(*calls[0])
                for future in futures:
                    lost += future.result()
                src, dst = dst, src
        box = (max(r_lo - n, 1), min(r_hi + n, rows),
               max(c_lo - n, 1), min(c_hi + n, cols))  # fmt: skip
        plate += step * n
    if placed != shares.plate.size:
        raise ValueError("a void's plate was not one the climb stops at")
    if src is not nodes:
        nodes[...] = src
    return lost


def _fast_climb(z_pad, plan, shares, method, flat=False):
    """Closed-form FFT below the land surface, compiled climb through the relief."""
    medium = plan.medium
    if medium.rule == "continuum":
        return _fast_band(plan, shares, method)
    top, cell_height, kappa, rule = (
        medium.top, medium.cell_height, medium.kappa, medium.rule,
    )  # fmt: skip
    void_plate = shares.plate
    deepest = int(void_plate[0])
    if flat:
        # every cell has the level of one cell: the kernel's own arithmetic on
        # one cell, spread, instead of a pass over the window
        one_node, one_corner = _kernels.surface_levels(
            np.full((3, 3), z_pad[0, 0]), top, cell_height, rule == "linear"
        )
        lowest, free_top, summit = lattice_bands(one_node, void_plate)
        moved = _flat_anchor(
            z_pad, kappa, shares, method, one_node[0, 0], one_corner[0, 0], free_top
        )
        if moved is not None:
            return moved
        rows, cols = z_pad.shape
        node_plate = np.full((rows - 2, cols - 2), one_node[0, 0])
        corner_plate = np.full((rows - 1, cols - 1), one_corner[0, 0])
        corner_lowest = one_corner[0, 0]
    else:
        node_plate, corner_plate = _kernels.surface_levels(
            z_pad, top, cell_height, rule == "linear"
        )
        corner_lowest = corner_plate.min()
        lowest, free_top, summit = lattice_bands(node_plate, void_plate)
    climb = _Climb(node_plate, corner_plate, lowest, kappa, shares)
    lost = 0.0
    split = _choose_split(void_plate, free_top, climb.shape, method)
    if split is None:
        lost += climb(deepest, summit, deepest - 1)
    else:
        lost += climb(deepest, split, deepest - 1)
        _fft_to(climb.nodes, split, free_top, shares)
        lost += climb(free_top, summit, free_top)
    if corner_lowest < summit:
        # a corner cell of plate k keeps clip(k + 1 - level): only a corner
        # level below the summit can have captured anything
        lost += _kernels.share_corners(*climb.corner_parts, *climb.node_parts)
    return (*climb.node_parts, lost)


def _fast_band(plan, shares, method):
    """The ``"continuum"`` rule: the lattice to the medium's band start, the
    band above it; compiled, with closed-form FFTs where no cell captures.

    Below the plate where the window's lowest cell starts capturing the
    migration is a convolution: the lattice's binomial up to the band start
    and the band's ``[1/8, 3/4, 1/8]`` after it, both with known transforms.
    """
    medium, level, summit = plan.medium, plan.level, plan.summit
    void_plate = shares.plate
    deepest = int(void_plate[0])
    band_start = medium.band_start
    # the window's own first capturing plate, at or above the medium's start
    local = max(relief_band(level, void_plate[-1:])[0], band_start)
    shape = level.shape
    climb = _Climb.capture_free(shape, medium.kappa, shares)
    lost = 0.0
    split = _choose_split(void_plate, local, shape, method, split_top=band_start)
    if split is None:
        # climbed all the way: the lattice to the band start, the band after
        start = max(deepest, band_start)
        lost += climb(deepest, start, deepest - 1)
    else:
        lost += climb(deepest, split, deepest - 1)
        _fft_to(climb.nodes, split, local, shares, band_start)
        start = local
    nodes, w = climb.nodes, climb.node_parts[0]
    rest = shares.take(climb.due(start, summit))
    lost += _kernels.continuum_band(nodes, start, summit, level, *rest, w)
    return w, None, None, lost


class _Climb:
    """The compiled lattice climb over one window, with its accumulators."""

    def __init__(self, node_plate, corner_plate, lowest, kappa, shares):
        shape = node_plate.shape
        self.shape = shape
        self._levels = (node_plate, corner_plate, lowest, kappa)
        self._shares = shares
        self.node_parts = (np.zeros(shape), np.zeros(shape), np.zeros(shape))
        corner_shape = (shape[0] + 1, shape[1] + 1)
        self.corner_parts = tuple(np.zeros(corner_shape) for _ in range(3))
        self.nodes = np.zeros((shape[0] + 2, shape[1] + 2))

    @classmethod
    def capture_free(cls, shape, kappa, shares):
        """A climb below the land surface, where no cell captures."""
        corners = (shape[0] + 1, shape[1] + 1)
        never = np.full(shape, np.inf), np.full(corners, np.inf)
        return cls(*never, _NEVER, kappa, shares)

    def due(self, start, stop):
        """The shares of plates in (start, stop], a slice of the sorted arrays."""
        lo, hi = np.searchsorted(self._shares.plate, [start, stop], side="right")
        return slice(lo, hi)

    def __call__(self, start, stop, first):
        """Climb from ``start`` to ``stop``, placing the shares of plates in
        ``(first, stop]``; those of ``start`` itself are placed after the
        cells of that plate have captured what they hold."""
        plates, rows, cols, t = self._shares.take(self.due(first, stop))
        # the sweep takes each plate's voids row by row (those of `start` in
        # any order); sort only what is not in that order already
        key = (plates - start) * (self.shape[0] + 1) + rows
        key[plates == start] = 0
        if key.size > 1 and np.any(key[1:] < key[:-1]):
            order = np.argsort(key, kind="stable")
            plates, rows, cols, t = (v[order] for v in (plates, rows, cols, t))
        node_plate, corner_plate, lowest, kappa = self._levels
        return _kernels.climb(
            self.nodes, start, stop, lowest, node_plate, corner_plate, kappa,
            plates, rows, cols, t, *self.node_parts, *self.corner_parts,
        )  # fmt: skip


def _flat_anchor(z_pad, kappa, shares, method, node_level, corner_level, free_top):
    """The climb over flat ground in a node-centred plate, or None if it is not.

    All the voids lie in or below ``free_top``, two plates under the surface
    plate: one FFT carries them there, and the last two plates, where every
    node captures everything at once, are one compiled pass
    (:func:`~landlab_subsidence.engine._kernels.flat_top`) with the same
    arithmetic as the general climb. None when the surface is not in a
    node-centred plate, a void lies above ``free_top``, or the FFT does not pay
    (then the general climb, with the same numbers). Where climbing the
    deepest plates first costs less than their own FFTs, they are climbed.
    """
    void_plate, rows, cols, t = shares
    level = node_level
    if not (level == corner_level and level % 2 == 0 and void_plate[-1] <= free_top):
        return None
    shape = (z_pad.shape[0] - 2, z_pad.shape[1] - 2)
    split = _choose_split(void_plate, free_top, shape, method)
    if split is None:
        return None
    deepest = int(void_plate[0])
    lost = 0.0
    if split == deepest:
        nodes = np.zeros(z_pad.shape)
        # nothing is captured this deep: the deepest plate's voids all go in
        last = np.searchsorted(void_plate, deepest, side="right")
        _kernels.scatter_add(nodes, rows[:last], cols[:last], t[:last], 1)
    else:
        # a few plates climbed first where that is cheaper than their FFTs
        climb = _Climb.capture_free(shape, kappa, shares)
        lost += climb(deepest, split, deepest - 1)
        nodes = climb.nodes
    _fft_to(nodes, split, free_top, shares)
    w = np.empty(shape)
    ux = np.empty(shape)
    uy = np.empty(shape)
    lost += _kernels.flat_top(nodes, kappa, w, ux, uy)
    return w, ux, uy, lost


def _sorted_unique(values):
    """Distinct values of a sorted array."""
    if values.size == 0:
        return values
    keep = np.empty(values.size, dtype=bool)
    keep[0] = True
    np.not_equal(values[1:], values[:-1], out=keep[1:])
    return values[keep]


def _place(nodes, shares, plate):
    """Add the shares of one (node-centred) plate into ``nodes``."""
    here = shares.plate == plate
    if np.any(here):
        flat = shares.row[here] * nodes.shape[1] + shares.col[here]
        nodes += np.bincount(
            flat, weights=shares.thickness[here], minlength=nodes.size
        ).reshape(nodes.shape)


def _choose_split(void_plate, free_top, shape, method, split_top=None):
    """Plate up to which to climb before the FFT takes over, or None for no FFT.

    Climbing costs a pass per plate; the FFT costs one forward transform per
    distinct void plate still to add and one inverse. The FFT carries
    everything to ``free_top``; the climb before it stops at or below
    ``split_top`` (``free_top`` by default). Any choice gives the same
    numbers; this one costs least.
    """
    if void_plate[0] > free_top:
        return None
    split_top = free_top if split_top is None else split_top
    # void_plate is sorted
    plates = _sorted_unique(
        void_plate[: np.searchsorted(void_plate, free_top, side="right")]
    )
    size = tuple(scipy.fft.next_fast_len(s, real=True) for s in shape)
    n_cells = size[0] * size[1]
    fft_cost = _FFT_COST_PER_CELL_LOG * n_cells * math.log2(n_cells)
    step_cost = _STEP_COST_PER_CELL * (shape[0] + 1) * (shape[1] + 1)
    if method == "fft":
        return int(plates[0])
    best_split, best_cost = None, (free_top - plates[0]) * step_cost
    for i, split in enumerate(plates):
        if split > split_top:
            break
        cost = (split - plates[0]) * step_cost + (len(plates) - i + 1) * fft_cost
        if cost < best_cost:
            best_split, best_cost = int(split), cost
    return best_split


def _fft_to(nodes, plate, target, shares, band_start=None):
    """Carry ``nodes`` (padded, at ``plate``) and higher shares up to ``target``.

    One real FFT of the cavity and of each share plate in ``(plate, target]``,
    each multiplied by the closed-form transform of its kernel (the
    lattice's binomial up to ``band_start``, the relief band's
    ``[1/8, 3/4, 1/8]`` per plate above it), and one inverse FFT. Nothing
    leaves the window here: the periodic transform folds the kernel's tail
    back in instead, and by the choice of the window that tail is below
    :data:`~landlab_subsidence.engine.lattice.TAIL_MASS` of the void.
    """

    void_plate, rows, cols, t = shares
    shape = (nodes.shape[0] - 2, nodes.shape[1] - 2)
    size = tuple(scipy.fft.next_fast_len(s, real=True) for s in shape)
    lo, hi = np.searchsorted(void_plate, [plate, target], side="right")
    groups = [plate] + [int(p) for p in _sorted_unique(void_plate[lo:hi])]
    spectrum = None
    for group in groups:
        if group == plate:
            layer = nodes[1:-1, 1:-1]
        else:
            layer = np.zeros(shape)
            a, b = np.searchsorted(void_plate, [group - 1, group], side="right")
            _kernels.scatter_add(layer, rows[a:b], cols[a:b], t[a:b], 0)
        part = scipy.fft.rfft2(layer, s=size, workers=-1)
        del layer
        if band_start is None or target <= band_start:
            lattice, band = target - group, 0
        else:
            lattice = max(band_start - group, 0)
            band = target - max(group, band_start)
        if lattice or band:
            _kernels.scale_outer(
                part,
                binomial_transform(lattice, size[0]) * band_transform(band, size[0]),
                binomial_transform(lattice, size[1], onesided=True)
                * band_transform(band, size[1], onesided=True),
            )
        if spectrum is None:
            spectrum = part
        else:
            spectrum += part
        del part
    nodes[1:-1, 1:-1] = scipy.fft.irfft2(spectrum, s=size, workers=-1)[
        : shape[0], : shape[1]
    ]


def _march(nodes, start, summit, shares, node_level, corner_level, kappa):
    """Climb plate by plate from ``start`` (node-centred) to ``summit``.

    At every plate the cavity that arrives in a cell at or above the land
    surface is captured there (see :func:`surface_levels`), with the
    horizontal displacement the flux vector gives it.
    """
    shape = nodes.shape
    node_w = np.zeros(shape)
    node_ux = np.zeros(shape)
    node_uy = np.zeros(shape)
    corner_shape = (shape[0] + 1, shape[1] + 1)
    corner_w = np.zeros(corner_shape)
    corner_ux = np.zeros(corner_shape)
    corner_uy = np.zeros(corner_shape)
    lost = 0.0

    def capture(cells, plate, level, w, ux_acc, uy_acc, ux, uy):
        kept = capture_fraction(plate, level)
        if not kept.any():
            return
        caught = kept * cells
        w += caught
        if ux is not None:
            ux_acc += kept * ux
            uy_acc += kept * uy
        cells -= caught

    plate = start
    if plate % 2:
        raise AssertionError("the march starts on a node-centred plate")
    _place(nodes, shares, plate)
    capture(nodes, plate, node_level, node_w, node_ux, node_uy, None, None)
    while plate < summit:
        corners, below, pair_x = climb_up(nodes, grow=True)
        plate += 1
        ux, uy = flux(below, pair_x, kappa)
        capture(corners, plate, corner_level, corner_w, corner_ux, corner_uy, ux, uy)
        lost += ring_loss(corners)
        nodes, below, pair_x = climb_up(corners, grow=False)
        plate += 1
        ux, uy = flux(below, pair_x, kappa)
        _place(nodes, shares, plate)
        capture(nodes, plate, node_level, node_w, node_ux, node_uy, ux, uy)
    if nodes.any():
        raise AssertionError("cavity left above the summit plate")
    return node_w, node_ux, node_uy, corner_w, corner_ux, corner_uy, lost


#: What a process prints (once, on standard error) when it compiles an engine
#: kernel that numba's on-disk cache does not hold: the first run after a plain
#: ``pip install`` stalls on it for some seconds otherwise unannounced.
FIRST_COMPILE_MESSAGE = (
    "landlab-subsidence: compiling the engine's numba kernels into numba's "
    "cache, once after an install (some seconds); `landlab-subsidence warm-up` "
    "does it ahead of a first run"
)


class FirstCompileNotice(numba_event.Listener):
    """Prints :data:`FIRST_COMPILE_MESSAGE` at a process's first compile of a kernel.

    The engine registers one, when it is imported, for numba's
    ``"numba:compile"`` events, which numba broadcasts only when it compiles
    (a kernel its cache holds is loaded without one), so the message means a
    stall; kernels numba does not cache (they compile in every process, and
    no warm-up helps) and other packages' say nothing.
    """

    #: Whether the process has said it (or ``warm-up``, which says more, runs).
    said = False

    def on_start(self, event):
        if FirstCompileNotice.said:
            return
        dispatcher = event.data["dispatcher"]
        module = getattr(dispatcher.py_func, "__module__", "") or ""
        if not module.startswith("landlab_subsidence.engine"):
            return
        if type(getattr(dispatcher, "_cache", None)).__name__ == "NullCache":
            return
        FirstCompileNotice.said = True
        print(FIRST_COMPILE_MESSAGE, file=sys.stderr, flush=True)

    def on_end(self, event):
        pass


def warm_up() -> float:
    """Compile, or load from numba's on-disk cache, every compiled kernel.

    The first run after an install compiles the engine's kernels (several
    seconds) and every later process loads them (a few tenths of a second)
    at its first call; calling this first, for instance while installing,
    moves that cost out of a run's first step. Returns the seconds it took.

    Examples
    --------
    >>> warm_up() >= 0.0
    True
    """
    import time

    start = time.perf_counter()
    y, x = np.mgrid[0:24, 0:24]
    rugged = 3.0 * np.sin(x / 3.0) + 2.0 * np.cos(y / 4.0)
    void = np.zeros((2, *rugged.shape))
    void[:, 8:16, 8:16] = 1.0
    inside = np.zeros((2, *rugged.shape))
    inside[:, 11:13, 11:13] = 1.0
    for rule in SURFACE_RULES:
        for surface in (np.zeros(rugged.shape), rugged):
            # deep voids at two depths take the FFT path, shallow ones the
            # climb alone
            for depth in (40.0, 6.0):
                roof = np.ones(void.shape) * (surface.min() - depth)
                roof[1] -= depth
                propagate(surface, void, roof, 1.0, surface_rule=rule)
            # a window inside the grid is a view of the surface, not a copy
            propagate(surface, inside, surface.min() - 2.0, 1.0, surface_rule=rule)
    # Knothe's plates graded from the ground above, in one sweep and in strips
    propagate(rugged, void, rugged.min() - 40.0, None, tan_beta=8.0)
    plan = Medium.over(rugged, None, tan_beta=8.0).plan(
        rugged, Voids.from_arrays(void[0] + 1.0, rugged.min() - 40.0)
    )
    shape = plan.level.shape
    _local_compiled(
        plan, plan.in_window(plan.shares), np.zeros((shape[0] + 2, shape[1] + 2)),
        np.zeros(shape), plan.medium.plate_elevation(np.arange(plan.first,
                                                               plan.summit + 1)),
        np.ascontiguousarray(plan.ground), strips=2, min_call=0,
    )  # fmt: skip
    return time.perf_counter() - start
