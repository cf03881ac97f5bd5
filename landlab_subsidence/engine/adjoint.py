"""The transpose of the medium's map from voids to subsidence.

Over a given land surface the subsidence is a linear map of the voids'
thickness, ``w = G t`` (:func:`~landlab_subsidence.engine.propagate_at`, a
void at every node with its roof). :func:`subsidence_adjoint` computes
``G^T g`` for a field ``g`` at nodes without forming ``G``: the lattice
descended from the land surface to the roofs, the transpose of each plate's
step taken in reverse order. Every step of the climb is symmetric (the
lattice's two half steps, node to corner and back, are each other's
transpose; the ``"continuum"`` rule's ``[1/8, 3/4, 1/8]`` stencil is
symmetric), and a plate's capture is diagonal (node cells and, under the
``"nearest"`` and ``"linear"`` rules, corner cells, whose capture is shared
among their four nodes), so the descent runs the climb's own steps: where
the climb keeps the fraction ``K`` of the cavity arriving in a cell and
sends the rest on, the descent takes ``K g`` there plus ``1 - K`` of what
the plate above sends down.

It is the adjoint an inversion of a subsidence map for its voids needs
(least squares on ``G``): ``<G t, g> = <t, G^T g>`` to round-off
(``tests/engine/test_adjoint.py``). It uses numpy only.
"""

from __future__ import annotations

import numpy as np

from landlab_subsidence.engine.lattice import GRADIENT_MARGIN
from landlab_subsidence.engine.lattice import band_capture_fraction
from landlab_subsidence.engine.lattice import climb_up
from landlab_subsidence.engine.lattice import continuum_step
from landlab_subsidence.engine.lattice import gradient_displacement
from landlab_subsidence.engine.lattice import local_step_transpose
from landlab_subsidence.engine.medium import Medium
from landlab_subsidence.engine.medium import Voids
from landlab_subsidence.engine.migration import lattice_bands
from landlab_subsidence.engine.migration import lattice_levels
from landlab_subsidence.engine.migration import slope_slip_factor

__all__ = ["Adjoint", "displacement_adjoint", "subsidence_adjoint"]


def subsidence_adjoint(
    surface: np.ndarray, field: np.ndarray, roof_elevation, medium: Medium
) -> np.ndarray:
    """``G^T g``: the sensitivity of ``<w, g>`` to a void at each node.

    ``G`` maps the thickness of a void at every node, its roof at
    ``roof_elevation``, to the subsidence on the grid
    (:func:`~landlab_subsidence.engine.propagate_at` of
    ``Voids(all nodes, roof, t)``, before a subsidence factor); the result at
    a node is ``sum_k G[k, node] g[k]``.

    Parameters
    ----------
    surface : ndarray of float, shape (n_rows, n_cols)
        Elevation of the land surface at nodes.
    field : ndarray of float, shape (n_rows, n_cols)
        The field ``g`` at nodes (a residual, a weight).
    roof_elevation : float or ndarray of float
        The roof of the void at each node (a seam's roof).
    medium : Medium
        The medium over ``surface`` (:meth:`Medium.over`), under any
        surface rule: the ``"nearest"`` and ``"linear"`` rules' corner
        cells capture too, and what they capture is shared among their four
        nodes, whose transpose gathers a quarter of each.

    Returns
    -------
    ndarray of float, shape (n_rows, n_cols)

    Examples
    --------
    On flat ground ``G`` is a symmetric convolution, its own transpose:

    >>> import numpy as np
    >>> from landlab_subsidence.engine import Medium, Voids, propagate_at
    >>> z = np.zeros((5, 5))
    >>> g = np.zeros((5, 5))
    >>> g[2, 2] = 1.0
    >>> medium = Medium.over(z, cell_height=1.0)
    >>> adjoint = subsidence_adjoint(z, g, -2.0, medium)
    >>> forward = propagate_at(z, Voids([12], [-2.0], [1.0]), medium).subsidence
    >>> bool(np.allclose(adjoint, forward, rtol=0, atol=1e-15))
    True
    """
    return Adjoint(surface, roof_elevation, medium).subsidence(field)


def displacement_adjoint(
    surface: np.ndarray,
    field_x: np.ndarray,
    field_y: np.ndarray,
    roof_elevation,
    medium: Medium,
) -> np.ndarray:
    """``H^T (g_x, g_y)``: the transpose of the map from voids to the
    horizontal displacement, under a horizontal coefficient.

    With :attr:`Medium.horizontal_coefficient` ``b`` the surface moves by
    ``U = b r grad(W)`` void by void: the medium's climb of the voids
    weighted by their radii, then the compact gradient
    (:func:`~landlab_subsidence.engine.lattice.gradient_displacement`).
    That gradient is a central difference (antisymmetric) of a symmetric
    tridiagonal solve, solved far enough beyond the window that its ends
    are below round-off, so its transpose is minus itself; then the descent
    of :func:`subsidence_adjoint`, and the radii.

    Parameters
    ----------
    surface, roof_elevation, medium
        As for :func:`subsidence_adjoint`; the medium has a horizontal
        coefficient and no slope slip.
    field_x, field_y : ndarray of float, shape (n_rows, n_cols)
        The fields the x and y displacements are weighted by.

    Returns
    -------
    ndarray of float, shape (n_rows, n_cols)

    Examples
    --------
    The transpose of the map from voids to the horizontal displacement:
    ``<H t, g> = <t, H^T g>`` for any voids ``t`` and weights ``g``:

    >>> import numpy as np
    >>> from landlab_subsidence.engine import Medium, Voids, propagate_at
    >>> z = np.zeros((8, 8))
    >>> medium = Medium.over(z, cell_height=1.0, horizontal_coefficient=0.3)
    >>> t, gx, gy = np.random.default_rng(0).random((3, 8, 8))
    >>> voids = Voids(np.arange(64), np.full(64, -3.0), t.reshape(-1))
    >>> moved = propagate_at(z, voids, medium)
    >>> seen = np.sum(moved.displacement_x * gx + moved.displacement_y * gy)
    >>> back = np.sum(t * displacement_adjoint(z, gx, gy, -3.0, medium))
    >>> bool(abs(seen - back) < 1e-12)
    True
    """
    return Adjoint(surface, roof_elevation, medium).displacement(field_x, field_y)


class Adjoint:
    """:func:`subsidence_adjoint` and :func:`displacement_adjoint` over one
    land surface and roof, the climb of a void at every node planned once.

    An inversion takes the transpose hundreds of times over the same ground
    (an iteration each, or a row of the forward model each): the plan (the
    shares, the window, the capture levels) is the same every time, and
    worked out here once.

    Parameters
    ----------
    surface, roof_elevation, medium
        As for :func:`subsidence_adjoint`.

    Examples
    --------
    The same as :func:`subsidence_adjoint`, for any number of fields:

    >>> import numpy as np
    >>> from landlab_subsidence.engine import Medium
    >>> z = np.zeros((6, 7))
    >>> medium = Medium.over(z, cell_height=1.0)
    >>> adjoint = Adjoint(z, -3.0, medium)
    >>> g = np.random.default_rng(0).random((2, 6, 7))
    >>> once = [subsidence_adjoint(z, f, -3.0, medium) for f in g]
    >>> all(np.array_equal(adjoint.subsidence(f), w) for f, w in zip(g, once))
    True
    """

    def __init__(self, surface: np.ndarray, roof_elevation, medium: Medium) -> None:
        surface, _ = _checked(surface, surface, medium)
        self.surface, self.medium = surface, medium
        self._climb = _Climb(surface, roof_elevation, medium)
        self._slip = None
        if medium.slope_slip_coefficient is not None:
            self._slip = slope_slip_factor(surface, self._climb.on_grid, medium)
        self._radius = None

    def subsidence(self, field: np.ndarray) -> np.ndarray:
        """``G^T g`` (:func:`subsidence_adjoint`).

        Parameters
        ----------
        field : ndarray of float, shape (n_rows, n_cols)
            The field ``g`` at nodes.

        Returns
        -------
        ndarray of float, shape (n_rows, n_cols)
        """
        _, field = _checked(self.surface, field, self.medium)
        climb = self._climb
        g = np.zeros(climb.window.shape)
        g[climb.on_window] = field[climb.on_grid]
        if self._slip is not None:
            # the slip scales each node's subsidence: a diagonal
            g[climb.on_window] *= self._slip
        return climb.descend(g).reshape(self.surface.shape)

    def displacement(self, field_x: np.ndarray, field_y: np.ndarray) -> np.ndarray:
        """``H^T (g_x, g_y)`` (:func:`displacement_adjoint`).

        Parameters
        ----------
        field_x, field_y : ndarray of float, shape (n_rows, n_cols)
            The fields the x and y displacements are weighted by.

        Returns
        -------
        ndarray of float, shape (n_rows, n_cols)
        """
        surface, medium = self.surface, self.medium
        _, field_x = _checked(surface, field_x, medium)
        _, field_y = _checked(surface, field_y, medium)
        if medium.horizontal_coefficient is None:
            raise ValueError(
                "displacement_adjoint takes a medium with a horizontal_coefficient "
                "(U = b r grad(W)); the lattice's own flux vector has no adjoint here"
            )
        if medium.slope_slip_coefficient is not None:
            raise ValueError(
                "displacement_adjoint does not take the slip of sloping ground "
                "(slope_slip_coefficient)"
            )
        climb = self._climb
        m = GRADIENT_MARGIN
        shape = (climb.window.shape[0] + 2 * m, climb.window.shape[1] + 2 * m)
        rows, cols = climb.on_window
        wide = np.s_[rows.start + m : rows.stop + m, cols.start + m : cols.stop + m]
        factor = medium.horizontal_coefficient / (2.0 * medium.spacing)
        g = np.zeros(shape)
        for field, axis in ((field_x, 0), (field_y, 1)):
            weights = np.zeros(shape)
            weights[wide] = field[climb.on_grid]
            g -= gradient_displacement(weights, factor)[axis]
        if self._radius is None:
            radius = medium.influence_radius(climb.voids, surface)
            self._radius = radius.reshape(surface.shape)
        return self._radius * climb.descend(g[m:-m, m:-m]).reshape(surface.shape)


def _checked(surface, field, medium):
    surface = np.asarray(surface, dtype=float)
    field = np.asarray(field, dtype=float)
    if surface.ndim != 2:
        raise ValueError(f"surface must be 2-D, got shape {surface.shape}")
    if field.shape != surface.shape:
        raise ValueError(
            f"field must have the shape of the surface {surface.shape}, got "
            f"{field.shape}"
        )
    if not isinstance(medium, Medium):
        raise TypeError(f"medium must be a Medium, got {type(medium).__name__}")
    return surface, field


class _Climb:
    """The climb of a void at every node: its shares, window and descent."""

    def __init__(self, surface, roof_elevation, medium):
        n = surface.size
        roof = np.broadcast_to(np.asarray(roof_elevation, dtype=float), surface.shape)
        self.voids = Voids(np.arange(n), roof.reshape(-1), np.ones(n))
        # the climb of every node's void, as propagate_at's
        self.plan = plan = medium.plan(surface, self.voids)
        self.shares, self.source = plan.shares, plan.source
        self.window, self.level, self.ground = plan.window, plan.level, plan.ground
        win = self.window
        self.on_grid, self.on_window = win.overlap(surface.shape)
        self.medium = medium
        self.size = n
        # where each plate's shares lie in the window, and whose they are:
        # the same at every descent
        shares = self.shares
        rows, cols = shares.row - win.row0, shares.col - win.col0
        inside = (rows >= 0) & (rows < win.shape[0])
        inside &= (cols >= 0) & (cols < win.shape[1])
        self._gather = []
        for p in np.unique(shares.plate):
            here = np.flatnonzero(inside & (shares.plate == p))
            self._gather.append(
                (int(p), rows[here], cols[here], shares.thickness[here],
                 self.source[here])
            )  # fmt: skip

    def descend(self, g):
        """Each void's sensitivity to the window field ``g`` the climb gives."""
        if self.ground is not None:
            seen = self._descend_local(g)
        elif self.medium.rule == "continuum":
            seen = self._descend_band(g)
        else:
            seen = self._descend_lattice(g)
        out = np.zeros(self.size)
        for p, rows, cols, thickness, source in self._gather:
            out += np.bincount(source, seen[p][rows, cols] * thickness,
                               minlength=self.size)  # fmt: skip
        return out

    def _descend_band(self, g):
        """The ``"continuum"`` rule: the band's plates, then the lattice's."""
        medium, level = self.medium, self.level
        deepest = int(self.shares.plate[0])
        start, summit = medium.band_start, self.plan.summit
        a = band_capture_fraction(summit, level) * g
        seen = {summit: a}
        plate = summit
        while plate > start:
            # the climb: n -> continuum_step(n), then the plate keeps K of it
            down, _, _, _ = continuum_step(a, medium.kappa)
            plate -= 1
            kept = band_capture_fraction(plate, level)
            a = kept * g + (1.0 - kept) * down
            seen[plate] = a
        return self._descend_free(a, plate, deepest, seen)

    def _descend_local(self, g):
        """Knothe's medium graded from the ground above: the band's plates
        and the plates below it, each step the transpose of
        :func:`~landlab_subsidence.engine.lattice.local_step` with the
        spread ratios of the climb
        (:func:`~landlab_subsidence.engine.migration.local_climb`)."""
        medium, level, ground = self.medium, self.level, self.ground
        start, deepest, summit = medium.band_start, self.plan.first, self.plan.summit
        a = band_capture_fraction(summit, level) * g
        seen = {summit: a}
        plate = summit
        while plate > deepest:
            step = 1 if plate > start else 2
            ratio = medium.spread_ratio(ground, plate - step, plate)
            down = local_step_transpose(a, ratio, step)
            plate -= step
            if plate >= start:
                kept = band_capture_fraction(plate, level)
                a = kept * g + (1.0 - kept) * down
            else:
                a = down
            seen[plate] = a
        return seen

    def _descend_lattice(self, g):
        """The ``"nearest"`` and ``"linear"`` rules: node and corner plates in
        turn, each cell keeping ``clip(k + 1 - level, 0, 1)``, and what the
        corner cells capture shared among their four nodes."""
        node_level, corner_level = lattice_levels(self.window.surface, self.medium)
        lowest, _, summit = lattice_bands(node_level, self.shares.plate)
        deepest = int(self.shares.plate[0])
        # the transpose of down_share: a corner's four nodes, a quarter each
        g_corner, _, _ = climb_up(g, grow=True)
        a = _caught(summit, node_level) * g
        seen = {summit: a}
        plate = summit
        while plate > deepest and plate > lowest:
            # the climb: node plate k - 2 -> corners (k - 1) -> nodes (k),
            # each cell keeping its fraction of what arrives
            up, _, _ = climb_up(a, grow=True)
            kept = _caught(plate - 1, corner_level)
            corners = kept * g_corner + (1.0 - kept) * up
            down, _, _ = climb_up(corners, grow=False)
            plate -= 2
            kept = _caught(plate, node_level)
            a = kept * g + (1.0 - kept) * down
            seen[plate] = a
        return self._descend_free(a, plate, deepest, seen)

    def _descend_free(self, a, plate, deepest, seen):
        """Down the lattice where no cell captures, from ``a`` at ``plate``."""
        while plate > deepest:
            # the lattice's two half steps: node to corner and back
            corners, _, _ = climb_up(a, grow=True)
            a, _, _ = climb_up(corners, grow=False)
            plate -= 2
            seen[plate] = a
        return seen


def _caught(plate, level):
    """The fraction of arriving cavity a cell of ``plate`` at ``level`` keeps."""
    return np.clip(plate + 1.0 - level, 0.0, 1.0)
