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
* the compiled climb (:mod:`landlab_subsidence.engine._kernels`, numba), which takes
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
from dataclasses import dataclass

import numpy as np
import scipy.fft

from landlab_subsidence.engine import _kernels
from landlab_subsidence.engine.lattice import SURFACE_RULES
from landlab_subsidence.engine.lattice import band_capture_fraction
from landlab_subsidence.engine.lattice import binomial_transform
from landlab_subsidence.engine.lattice import capture_fraction
from landlab_subsidence.engine.lattice import cell_mean_levels
from landlab_subsidence.engine.lattice import check_surface_rule
from landlab_subsidence.engine.lattice import climb_up
from landlab_subsidence.engine.lattice import continuum_step
from landlab_subsidence.engine.lattice import down_share
from landlab_subsidence.engine.lattice import flux
from landlab_subsidence.engine.lattice import gradient_displacement
from landlab_subsidence.engine.lattice import relief_band
from landlab_subsidence.engine.lattice import ring_loss
from landlab_subsidence.engine.lattice import surface_levels
from landlab_subsidence.engine.lattice import window

__all__ = ["SurfaceMovement", "propagate", "propagate_at", "warm_up"]


# Relative costs of one full-window FFT (per cell and per log2 of the size) and
# of one compiled plate step (per cell), used only to choose between paths
# that give the same numbers. Measured roughly on this project's machine.
_FFT_COST_PER_CELL_LOG = 0.9
_STEP_COST_PER_CELL = 1.0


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

    Examples
    --------
    A unit void two plates under the middle of a 9 x 9 grid, cropped to the
    nodes it can reach; the surface on either side moves towards the trough:

    >>> import numpy as np
    >>> moved = propagate_at(np.zeros((9, 9)), np.array([40]), np.array([-2.0]),
    ...                      np.array([1.0]), cell_height=1.0, crop=True)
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


# --------------------------------------------------------------------------
# propagation
# --------------------------------------------------------------------------
def _as_voids(surface, thickness, roof):
    """Flatten the voids into (flat index, roof elevation, thickness) triples."""
    thickness = np.asarray(thickness, dtype=float)
    roof = np.asarray(roof, dtype=float)
    shape = surface.shape
    if thickness.ndim == 2:
        thickness = thickness[np.newaxis]
    if roof.ndim < 2:
        roof = np.broadcast_to(roof, thickness.shape[:1] + shape)
    elif roof.ndim == 2:
        roof = roof[np.newaxis]
    if thickness.shape[1:] != shape or roof.shape[1:] != shape:
        raise ValueError(
            f"thickness and roof_elevation must have the shape of the surface "
            f"{shape} (or a leading void axis), got {thickness.shape} and "
            f"{roof.shape}"
        )
    thickness, roof = np.broadcast_arrays(thickness, roof)
    layer, flat = np.nonzero(thickness.reshape(thickness.shape[0], -1))
    t = thickness.reshape(thickness.shape[0], -1)[layer, flat]
    r = roof.reshape(roof.shape[0], -1)[layer, flat]
    return flat, r, t


def propagate(
    surface: np.ndarray,
    thickness: np.ndarray,
    roof_elevation: np.ndarray | float,
    cell_height: float,
    spacing: float = 1.0,
    method: str = "auto",
    surface_rule: str = "continuum",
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
        whose roof lies in the surface plate subsides in place.
    cell_height : float
        Plate height ``b``.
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
    nodes, roof, t = _as_voids(surface, thickness, roof_elevation)
    return propagate_at(
        surface, nodes, roof, t, cell_height, spacing, method, surface_rule=surface_rule
    )


def propagate_at(
    surface: np.ndarray,
    nodes: np.ndarray,
    roof_elevation: np.ndarray,
    thickness: np.ndarray,
    cell_height: float,
    spacing: float = 1.0,
    method: str = "auto",
    crop: bool = False,
    top: float | None = None,
    surface_rule: str = "continuum",
    band_start: int | None = None,
) -> SurfaceMovement:
    """Propagate voids given node by node; see :func:`propagate`.

    Parameters
    ----------
    surface : ndarray of float, shape (n_rows, n_cols)
        Elevation of the land surface at nodes.
    nodes : ndarray of int
        Flat (row-major) index of the node of each void; a node may appear
        more than once (voids at several depths).
    roof_elevation, thickness : ndarray of float
        Roof elevation and thickness of each void, one value per entry of
        ``nodes``.
    cell_height, spacing, method
        As for :func:`propagate`.
    crop : bool, optional
        Return the movement only over the rows and columns the voids can
        reach (``SurfaceMovement.region``), which costs nothing elsewhere.
    top : float, optional
        Elevation that anchors the lattice's plates (plate 0, node-centred);
        the highest node of ``surface`` when omitted. Pass it when known.
    surface_rule : {"continuum", "nearest", "linear"}, optional
        As for :func:`propagate`.
    band_start : int, optional
        Under the ``"continuum"`` rule, the plate (even, relative to ``top``)
        where the relief band starts
        (:func:`~landlab_subsidence.engine.lattice.relief_band`); by default
        the even plate at or below the lowest cell of the window the voids
        reach, and over a flat window the lattice alone. Give it, and the
        ``top``, to have parts of a grid computed apart climb as the whole
        does (:mod:`landlab_subsidence.chunked`).

    Returns
    -------
    SurfaceMovement

    Examples
    --------
    >>> import numpy as np
    >>> moved = propagate_at(np.zeros((3, 3)), np.array([4]), np.array([-2.0]),
    ...                      np.array([1.0]), cell_height=1.0)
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
    rule = check_surface_rule(surface_rule)
    flat = np.asarray(nodes, dtype=np.int64).reshape(-1)
    roof = np.asarray(roof_elevation, dtype=float).reshape(-1)
    t = np.asarray(thickness, dtype=float).reshape(-1)
    if not flat.shape == roof.shape == t.shape:
        raise ValueError(
            f"nodes, roof_elevation and thickness must have one value per void, "
            f"got sizes {flat.size}, {roof.size} and {t.size}"
        )
    if flat.size and (flat.min() < 0 or flat.max() >= surface.size):
        raise ValueError(
            f"nodes must lie in [0, {surface.size}), got {flat.min()}..{flat.max()}"
        )
    keep = t != 0.0
    if not keep.all():
        flat, roof, t = flat[keep], roof[keep], t[keep]
    kappa = spacing / (8.0 * cell_height)
    n_rows, n_cols = surface.shape
    if flat.size == 0:
        shape = (0, 0) if crop else surface.shape
        region = (slice(0, 0), slice(0, 0)) if crop else (slice(None), slice(None))
        return SurfaceMovement(
            np.zeros(shape), np.zeros(shape), np.zeros(shape), 0.0, 0.0, region
        )
    area = float(spacing) ** 2

    top = float(surface.max()) if top is None else float(top)
    rows = flat // n_cols
    cols = flat - rows * n_cols
    void_plate, free = _kernels.void_plates(
        roof, surface.reshape(-1)[flat], top, float(cell_height)
    )

    deepest = int(void_plate.min())
    win = window(surface, rows, cols, deepest)
    flat = win.surface.min() == win.surface.max()
    if rule == "continuum" and band_start is None and flat:
        # over flat ground every rule is the lattice
        rule = "nearest"
    if rule == "continuum":
        win, level = _band_window(
            surface, rows, cols, deepest, win, top, cell_height, band_start
        )
        flat = win.surface.min() == win.surface.max()
    else:
        level = None
    row0, col0, z_pad = win.row0, win.col0, win.surface
    voids = (void_plate, rows - row0, cols - col0, t, free)
    del rows, cols, void_plate, free
    if method == "march":
        w, ux, uy, lost = _numpy_march(
            z_pad, top, cell_height, kappa, voids, rule, band_start
        )
    else:
        w, ux, uy, lost = _fast_climb(
            z_pad, top, cell_height, kappa, voids, method, rule, band_start, flat,
            level,
        )  # fmt: skip
    del z_pad, voids

    # the part of the window that lies on the grid
    rows_on, cols_on = win.on_grid(surface.shape)
    g0, g1, h0, h1 = rows_on.start, rows_on.stop, cols_on.start, cols_on.stop
    on_grid = np.s_[g0 - row0 : g1 - row0, h0 - col0 : h1 - col0]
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
    return SurfaceMovement(
        subsidence,
        displacement_x,
        displacement_y,
        float(t.sum()) * area,
        float(total - inside + lost) * area,
        region,
    )


def _band_window(surface, rows, cols, deepest, win, top, cell_height, band_start):
    """The window widened for the relief band's wider steps.

    A step of the band (:func:`~landlab_subsidence.engine.lattice.continuum_step`)
    is, per axis, two of the lattice's half-cell steps with probability 1/2
    and none otherwise, so ``m`` plates of it spread no further than ``2 m``
    plates of the lattice. The window of a void ``m`` plates deeper holds
    them, to :data:`~landlab_subsidence.engine.lattice.TAIL_MASS`; a wider
    window can reach lower ground and a thicker band, so widen until it holds.
    """
    while True:
        level = cell_mean_levels(win.surface, top, cell_height)
        start, summit = relief_band(level, [deepest], band_start)
        wider = window(surface, rows, cols, deepest - (summit - start))
        if wider.shape == win.shape:
            return win, level
        win = wider


def _bands(node_level):
    """Plates that bound the work: below which nothing is captured, and the top."""
    lowest = int(math.floor(node_level.min()))
    summit = int(math.ceil(node_level.max()))
    summit += summit % 2
    # Below `free_top` no cell of the window holds the land surface: nothing is
    # captured there and the migration is a plain convolution.
    free_top = lowest - 1 if lowest % 2 else lowest - 2
    return lowest, free_top, summit


def _numpy_march(z_pad, top, cell_height, kappa, voids, rule, band_start=None):
    """The literal plate-by-plate march in numpy, the reference for the rest."""
    if rule == "continuum":
        return _continuum_march(z_pad, top, cell_height, kappa, voids, band_start)
    node_level = surface_levels(z_pad[1:-1, 1:-1], top, cell_height, rule)
    corner_level = surface_levels(down_share(z_pad), top, cell_height, rule)
    _, _, summit = _bands(node_level)
    deepest = int(voids[0].min())
    nodes = np.zeros(node_level.shape)
    node_w, node_ux, node_uy, corner_w, corner_ux, corner_uy, lost = _march(
        nodes, deepest, summit, voids, node_level, corner_level, kappa
    )
    w = node_w + down_share(corner_w)
    ux = node_ux + down_share(corner_ux)
    uy = node_uy + down_share(corner_uy)
    return w, ux, uy, lost + ring_loss(corner_w)


def _continuum_march(z_pad, top, cell_height, kappa, voids, band_start=None):
    """The ``"continuum"`` rule in numpy: the lattice, then the relief band.

    Below the band (:func:`~landlab_subsidence.engine.lattice.relief_band`) no
    cell captures and the cavity climbs the ordinary lattice. Through the band
    it climbs one plate at a time on the node lattice
    (:func:`~landlab_subsidence.engine.lattice.continuum_step`), and a cell of
    plate ``k`` keeps the fraction ``clip(k + 1 - L, 0, 1)`` of what arrives,
    ``L`` its level (:func:`~landlab_subsidence.engine.lattice.cell_mean_levels`)
    as :func:`~landlab_subsidence.engine.lattice.band_capture_fraction` gives
    it, with every node in every plate.
    """
    level = cell_mean_levels(z_pad, top, cell_height)
    start, summit = relief_band(level, voids[0], band_start)
    shape = level.shape
    nodes = np.zeros(shape)
    lost = 0.0
    plate = min(int(voids[0].min()), start)
    while plate < start:
        _place(nodes, voids, plate)
        corners, _, _ = climb_up(nodes, grow=True)
        lost += ring_loss(corners)
        nodes, _, _ = climb_up(corners, grow=False)
        plate += 2
    w = np.zeros(shape)
    while True:
        # a cell of this plate keeps the fraction of the arriving cavity that
        # its level gives
        if plate % 2 == 0:
            _place(nodes, voids, plate, free=False)
        kept = band_capture_fraction(plate, level)
        w += kept * nodes
        nodes -= kept * nodes
        if plate % 2 == 0:
            _place(nodes, voids, plate, free=True)
        if plate >= summit:
            break
        nodes, _, _, gone = continuum_step(nodes, kappa)
        lost += gone
        plate += 1
    if nodes.any():
        raise AssertionError("cavity left above the summit plate")
    return w, *gradient_displacement(w, kappa), lost


def _fast_climb(
    z_pad, top, cell_height, kappa, voids, method, rule, band_start, flat=False,
    level=None,
):  # fmt: skip
    """Closed-form FFT below the land surface, compiled climb through the relief."""

    if voids[0].min() != voids[0].max():
        order = np.argsort(voids[0], kind="stable")
        voids = tuple(v[order] for v in voids)
    void_plate = voids[0]
    deepest = int(void_plate[0])
    if rule == "continuum":
        # the lattice climbs, capturing nothing, up to the band's first plate,
        # where the cells at or below their level capture; the band after it
        if level is None:
            level = cell_mean_levels(z_pad, top, cell_height)
        band_start, band_summit = relief_band(level, voids[0], band_start)
        # a cell of the band's first plate keeps band_capture_fraction of what
        # arrives; the climb's cells keep clip(start + 1 - plate, 0, 1), so
        # give each the plate that makes the two the same
        kept = band_capture_fraction(band_start, level)
        node_plate = np.where(kept > 0.0, band_start + 1.0 - kept, np.inf)
        corner_plate = np.full((level.shape[0] + 1, level.shape[1] + 1), np.inf)
        corner_lowest = np.inf
        lowest = summit = band_start
        free_top = band_start - 2
    elif flat:
        # every cell has the level of one cell: the kernel's own arithmetic on
        # one cell, spread, instead of a pass over the window
        one_node, one_corner = _kernels.surface_levels(
            np.full((3, 3), z_pad[0, 0]), top, cell_height, rule == "linear"
        )
        lowest, free_top, summit = _bands(one_node)
        moved = _flat_anchor(
            z_pad, kappa, voids, method, one_node[0, 0], one_corner[0, 0], free_top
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
        lowest, free_top, summit = _bands(node_plate)
    shape = node_plate.shape

    w = np.zeros(shape)
    ux = np.zeros(shape)
    uy = np.zeros(shape)
    corner_shape = (shape[0] + 1, shape[1] + 1)
    cw = np.zeros(corner_shape)
    cux = np.zeros(corner_shape)
    cuy = np.zeros(corner_shape)
    nodes = np.zeros((shape[0] + 2, shape[1] + 2))

    def due(start, stop):
        """The voids of plates in (start, stop], a slice of the sorted arrays."""
        lo, hi = np.searchsorted(void_plate, [start, stop], side="right")
        return slice(lo, hi)

    def climb(start, stop, first):
        # the voids of plates in (first, stop]; those of `start` itself are
        # placed after the cells of that plate have captured what they hold
        plates, rows, cols, t, free = (v[due(first, stop)] for v in voids)
        # the sweep takes each plate's voids row by row (those of `start` in
        # any order); sort only what is not in that order already
        key = (plates - start) * (shape[0] + 1) + rows
        key[plates == start] = 0
        if key.size > 1 and np.any(key[1:] < key[:-1]):
            order = np.argsort(key, kind="stable")
            plates, rows, cols, t, free = (
                v[order] for v in (plates, rows, cols, t, free)
            )
        return _kernels.climb(
            nodes, start, stop, lowest, node_plate, corner_plate, kappa,
            plates, rows, cols, t, free, w, ux, uy, cw, cux, cuy,
        )  # fmt: skip

    lost = 0.0
    split = _choose_split(void_plate, free_top, shape, method)
    if split is None:
        lost += climb(deepest, summit, deepest - 1)
    else:
        lost += climb(deepest, split, deepest - 1)
        _fft_to(nodes, split, free_top, voids)
        lost += climb(free_top, summit, free_top)
    if rule == "continuum":
        plates, rows, cols, t, free = (v[due(band_start, band_summit)] for v in voids)
        lost += _kernels.continuum_band(
            nodes, band_start, band_summit, level,
            plates, rows, cols, t, free, w,
        )  # fmt: skip
    if corner_lowest < summit:
        # a corner cell of plate k keeps clip(k + 1 - level): only a corner
        # level below the summit can have captured anything
        lost += _kernels.share_corners(cw, cux, cuy, w, ux, uy)
    if rule == "continuum":
        ux, uy = gradient_displacement(w, kappa)
    return w, ux, uy, lost


def _flat_anchor(z_pad, kappa, voids, method, node_level, corner_level, free_top):
    """The climb over flat ground in a node-centred plate, or None if it is not.

    All the voids lie in or below ``free_top``, two plates under the surface
    plate: one FFT carries them there, and the last two plates, where every
    node captures everything at once, are one compiled pass
    (:func:`~landlab_subsidence.engine._kernels.flat_top`) with the same
    arithmetic as the general climb. None when the surface is not in a
    node-centred plate, a void lies above ``free_top``, or the FFT does not pay
    (then the general climb, with the same numbers).
    """
    void_plate, rows, cols, t = voids[:4]
    level = node_level
    if not (level == corner_level and level % 2 == 0 and void_plate[-1] <= free_top):
        return None
    shape = (z_pad.shape[0] - 2, z_pad.shape[1] - 2)
    split = _choose_split(void_plate, free_top, shape, method)
    deepest = int(void_plate[0])
    if split != deepest:
        return None
    nodes = np.zeros(z_pad.shape)
    # nothing is captured this deep: the deepest plate's voids all go in
    last = np.searchsorted(void_plate, deepest, side="right")
    _kernels.scatter_add(nodes, rows[:last], cols[:last], t[:last], 1)
    _fft_to(nodes, deepest, free_top, voids)
    w = np.empty(shape)
    ux = np.empty(shape)
    uy = np.empty(shape)
    lost = _kernels.flat_top(nodes, kappa, w, ux, uy)
    return w, ux, uy, lost


def _sorted_unique(values):
    """Distinct values of a sorted array."""
    if values.size == 0:
        return values
    keep = np.empty(values.size, dtype=bool)
    keep[0] = True
    np.not_equal(values[1:], values[:-1], out=keep[1:])
    return values[keep]


def _place(nodes, voids, plate, free=None):
    """Add the voids of one (node-centred) plate into ``nodes``.

    With ``free`` True (False) only the voids moved down from a corner-centred
    plate (only the others).
    """
    void_plate, rows, cols, t = voids[:4]
    here = void_plate == plate
    if free is not None:
        here &= voids[4] == free
    if np.any(here):
        flat = rows[here] * nodes.shape[1] + cols[here]
        nodes += np.bincount(flat, weights=t[here], minlength=nodes.size).reshape(
            nodes.shape
        )


def _choose_split(void_plate, free_top, shape, method):
    """Plate up to which to climb before the FFT takes over, or None for no FFT.

    Climbing costs a pass per plate; the FFT costs one forward transform per
    distinct void plate still to add and one inverse. Any choice gives the
    same numbers; this one costs least.
    """
    if void_plate[0] > free_top:
        return None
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
        cost = (split - plates[0]) * step_cost + (len(plates) - i + 1) * fft_cost
        if cost < best_cost:
            best_split, best_cost = int(split), cost
    return best_split


def _fft_to(nodes, plate, target, voids):
    """Carry ``nodes`` (padded, at ``plate``) and deeper voids up to ``target``.

    One real FFT of the cavity and of each void plate in ``(plate, target]``,
    each multiplied by the closed-form transform of its binomial kernel, and
    one inverse FFT. Nothing leaves the window here: the periodic transform
    folds the kernel's tail back in instead, and by the choice of the window
    that tail is below :data:`~landlab_subsidence.engine.lattice.TAIL_MASS`
    of the void.
    """

    void_plate, rows, cols, t = voids[:4]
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
        n = target - group
        if n:
            _kernels.scale_outer(
                part,
                binomial_transform(n, size[0]),
                binomial_transform(n, size[1], onesided=True),
            )
        if spectrum is None:
            spectrum = part
        else:
            spectrum += part
        del part
    nodes[1:-1, 1:-1] = scipy.fft.irfft2(spectrum, s=size, workers=-1)[
        : shape[0], : shape[1]
    ]


def _march(nodes, start, summit, voids, node_level, corner_level, kappa):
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
    _place(nodes, voids, plate, free=False)
    capture(nodes, plate, node_level, node_w, node_ux, node_uy, None, None)
    _place(nodes, voids, plate, free=True)
    while plate < summit:
        corners, below, pair_x = climb_up(nodes, grow=True)
        plate += 1
        ux, uy = flux(below, pair_x, kappa)
        capture(corners, plate, corner_level, corner_w, corner_ux, corner_uy, ux, uy)
        lost += ring_loss(corners)
        nodes, below, pair_x = climb_up(corners, grow=False)
        plate += 1
        ux, uy = flux(below, pair_x, kappa)
        _place(nodes, voids, plate, free=False)
        capture(nodes, plate, node_level, node_w, node_ux, node_uy, ux, uy)
        _place(nodes, voids, plate, free=True)
    if nodes.any():
        raise AssertionError("cavity left above the summit plate")
    return node_w, node_ux, node_uy, corner_w, corner_ux, corner_uy, lost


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
    return time.perf_counter() - start
