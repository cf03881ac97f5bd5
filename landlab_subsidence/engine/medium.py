"""The medium: one definition of the lattice over a land surface, and its voids.

Every path that computes the medium (the engine's :func:`propagate`, the
component's step, the plates and sections, the realizations, chunked grids,
calibration's forward model) takes a :class:`Medium` and a set of
:class:`Voids` and re-derives nothing. What the medium holds is a property of
the land surface as a whole, decided once in :meth:`Medium.over`:

* the spacing ``a``, the plate height ``b`` and the surface rule;
* where the plates are anchored (``top``: plate 0, node-centred, holds the
  highest node);
* under the ``"continuum"`` rule over ground that is not flat, the plate
  where the relief band starts (``band_start``): the even plate at or below
  half a plate under the lowest capture level anywhere on the surface (and
  on its continuation beyond the edges). Below it every void climbs the
  lattice, above it the band, whichever window a set of voids reaches; so
  the trough of several voids is the sum of their troughs.

A void whose roof falls between the node-centred (even) plates is shared
between the two around it (:meth:`Medium.shares`), in the proportions that
put its mean number of migrations at its roof's depth in plates: the trough
is continuous in the roof's elevation, the thickness and the cell height, and
at an even whole plate it is the lattice's own, bit for bit.

It uses numpy only (``docs/method.md``, "One medium").
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from dataclasses import fields
from typing import NamedTuple

import numpy as np

from landlab_subsidence._checks import MAX_PLATES
from landlab_subsidence._checks import MAX_RELIEF_PLATES
from landlab_subsidence._checks import check_surface_rule
from landlab_subsidence._checks import datum_holds
from landlab_subsidence._checks import datum_parameters
from landlab_subsidence._checks import drift_parameters
from landlab_subsidence._checks import in_range
from landlab_subsidence._checks import plates_below
from landlab_subsidence._checks import plates_of
from landlab_subsidence._checks import positive_number
from landlab_subsidence.engine.lattice import GRADIENT_MARGIN
from landlab_subsidence.engine.lattice import Window
from landlab_subsidence.engine.lattice import cell_mean_levels
from landlab_subsidence.engine.lattice import even_plate_below
from landlab_subsidence.engine.lattice import halo_width
from landlab_subsidence.engine.lattice import relief_band
from landlab_subsidence.engine.lattice import window
from landlab_subsidence.engine.lattice import window_surface

__all__ = [
    "MAX_PLATES",
    "MAX_RELIEF_PLATES",
    "Medium",
    "MediumSpec",
    "Plan",
    "Shares",
    "Voids",
]

#: A roof this close to a whole plate (in plates) is on it: user values such
#: as ``b = 0.1`` put a roof on a plate only to round-off.
_ON_PLATE = 1.0e-9


def lattice_radius(depth, cell_height: float, spacing: float):
    """Knothe's radius of influence of plates of one height at a depth.

    A void ``H`` below flat ground spreads with the variance ``a**2 H / (4
    b)`` per axis, Knothe's ``r**2 / (2 pi)``: ``r = a sqrt(pi H / (2 b))``
    (:meth:`Medium.influence_radius`,
    :func:`~landlab_subsidence.calibrate.influence_radius`).

    Examples
    --------
    >>> round(float(lattice_radius(200.0, 5.0, 10.0)), 6)
    79.266546
    """
    depth = np.asarray(depth, dtype=float)
    return spacing * np.sqrt(np.pi * depth / (2.0 * cell_height))


@dataclass(frozen=True)
class Voids:
    """Voids at nodes of a grid: one entry per void, flat arrays.

    Attributes
    ----------
    nodes : ndarray of int
        Flat (row-major) index of each void's node; a node may appear more
        than once (voids at several depths).
    roof : ndarray of float
        Elevation of each void's roof.
    thickness : ndarray of float
        Thickness of each void (volume per plan area), positive.

    Examples
    --------
    >>> import numpy as np
    >>> void = np.zeros((3, 3))
    >>> void[1, 1] = 2.0
    >>> voids = Voids.from_arrays(void, -4.0)
    >>> voids.nodes, voids.roof, voids.thickness
    (array([4]), array([-4.]), array([2.]))
    >>> (voids + voids).thickness
    array([2., 2.])
    """

    nodes: np.ndarray
    roof: np.ndarray
    thickness: np.ndarray

    def __post_init__(self):
        nodes = np.asarray(self.nodes, dtype=np.int64).reshape(-1)
        roof = np.asarray(self.roof, dtype=float).reshape(-1)
        thickness = np.asarray(self.thickness, dtype=float).reshape(-1)
        if not nodes.shape == roof.shape == thickness.shape:
            raise ValueError(
                "nodes, roof_elevation and thickness must have one value per "
                f"void, got sizes {nodes.size}, {roof.size} and {thickness.size}"
            )
        keep = thickness != 0.0
        if not keep.all():
            nodes, roof, thickness = nodes[keep], roof[keep], thickness[keep]
        object.__setattr__(self, "nodes", nodes)
        object.__setattr__(self, "roof", roof)
        object.__setattr__(self, "thickness", thickness)

    @classmethod
    def from_arrays(cls, thickness, roof_elevation, shape=None) -> Voids:
        """The voids of a thickness array (one void, or a stack of them).

        Parameters
        ----------
        thickness : ndarray of float, shape (n_rows, n_cols) or (m, n_rows, n_cols)
            Thickness of the void at nodes, zero where there is none.
        roof_elevation : float or ndarray of float
            Roof elevation, broadcastable to ``thickness``.
        shape : tuple of int, optional
            The grid's shape, checked against ``thickness``.

        Examples
        --------
        >>> import numpy as np
        >>> stack = np.zeros((2, 2, 2))
        >>> stack[0, 0, 1] = stack[1, 0, 1] = 1.0
        >>> Voids.from_arrays(stack, [[[-2.0]], [[-6.0]]]).roof
        array([-2., -6.])
        """
        thickness = np.asarray(thickness, dtype=float)
        roof = np.asarray(roof_elevation, dtype=float)
        if thickness.ndim == 2:
            thickness = thickness[np.newaxis]
        grid = thickness.shape[1:] if shape is None else tuple(shape)
        if roof.ndim == 2:
            roof = roof[np.newaxis]
        if thickness.ndim != 3 or thickness.shape[1:] != grid:
            raise ValueError(
                f"thickness must have the shape of the surface {grid} (or a "
                f"leading void axis), got {thickness.shape}"
            )
        try:
            roof = np.broadcast_to(roof, thickness.shape)
        except ValueError:
            raise ValueError(
                f"roof_elevation must broadcast to the voids' shape "
                f"{thickness.shape}, got {np.shape(roof_elevation)}"
            ) from None
        layer, flat = np.nonzero(thickness.reshape(thickness.shape[0], -1))
        t = thickness.reshape(thickness.shape[0], -1)[layer, flat]
        r = roof.reshape(roof.shape[0], -1)[layer, flat]
        return cls(flat, r, t)

    def __add__(self, other: Voids) -> Voids:
        return Voids(
            np.concatenate([self.nodes, other.nodes]),
            np.concatenate([self.roof, other.roof]),
            np.concatenate([self.thickness, other.thickness]),
        )

    def __len__(self) -> int:
        return int(self.nodes.size)


class Shares(NamedTuple):
    """The voids as the lattice takes them: each in a node-centred plate.

    ``plate`` (even, counted up from the medium's ``top``), ``row``,
    ``col`` and ``thickness`` of each share, one or two per void
    (:meth:`Medium.shares`).
    """

    plate: np.ndarray
    row: np.ndarray
    col: np.ndarray
    thickness: np.ndarray

    def take(self, index) -> Shares:
        """The shares at ``index`` (a slice, a mask or an order)."""
        return Shares(*(v[index] for v in self))


@dataclass(frozen=True)
class MediumSpec:
    """What a medium is, before the land surface it lies under: built once.

    Every public path that computes the medium
    (:func:`~landlab_subsidence.engine.propagate`,
    :func:`~landlab_subsidence.engine.realize`, the component, chunked
    grids, the inversion) takes one as ``medium=``
    instead of its loose parameters, and makes the :class:`Medium` over
    each land surface with :meth:`over`. Its parameters are checked when it
    is made, before any path changes state.

    Parameters
    ----------
    cell_height : float, optional
        Plate height ``b`` (:attr:`Medium.cell_height`); give it or
        ``tan_beta``.
    tan_beta : float, optional
        Knothe's plates graded by depth (:attr:`Medium.tan_beta`).
    surface_rule : {"continuum", "nearest", "linear"}, optional
        How a cell meets the land surface.
    horizontal_coefficient, propagation_angle, propagation_direction : float, optional
        As :class:`Medium`'s attributes.
    slope_slip_coefficient : float, optional
        As :class:`Medium`'s attribute.
    top : float, optional
        The elevation plate 0 is anchored at; by default the highest node of
        each land surface the medium is made over. A datum fixed for a run
        (at or above every surface it will meet) makes the lattice's plates
        fall at the same elevations whatever ground lies elsewhere.
    band_floor : float, optional
        Under the ``"continuum"`` rule, the lowest land surface the relief
        band reaches (:attr:`Medium.band_start` is the band's start under
        it); by default the lowest cell of each surface. With ``top`` it is
        a datum: any two land surfaces between the two give a void the same
        trough, to round-off, wherever they agree within its reach
        (``docs/ground.md``, "Locality"), and every surface gets a band, a
        flat one too.

    Examples
    --------
    >>> import numpy as np
    >>> spec = MediumSpec(cell_height=1.0, top=2.0, band_floor=-10.0)
    >>> y, x = np.mgrid[0:5, 0:5]
    >>> medium = spec.over(-0.5 * x)
    >>> medium.top, medium.band_start
    (2.0, -14)
    >>> MediumSpec(cell_height=1.0, tan_beta=2.0)
    Traceback (most recent call last):
    ...
    ValueError: give either cell_height or tan_beta, not both (tan_beta grades \
the plates by depth), got cell_height=1.0
    """

    cell_height: float | None = None
    tan_beta: float | None = None
    surface_rule: str = "continuum"
    horizontal_coefficient: float | None = None
    propagation_angle: float = 90.0
    propagation_direction: float = 0.0
    slope_slip_coefficient: float | None = None
    top: float | None = None
    band_floor: float | None = None

    def __post_init__(self):
        cell_height, tan_beta = plates_of(self.cell_height, self.tan_beta)
        object.__setattr__(self, "cell_height", cell_height)
        object.__setattr__(self, "tan_beta", tan_beta)
        object.__setattr__(self, "surface_rule", check_surface_rule(self.surface_rule))
        if self.horizontal_coefficient is not None:
            name = "horizontal_coefficient"
            value = positive_number(self.horizontal_coefficient, name)
            in_range(value, name, warn=False)
            object.__setattr__(self, "horizontal_coefficient", value)
        drift = drift_parameters(
            self.propagation_angle,
            self.propagation_direction,
            self.slope_slip_coefficient,
        )
        for key, value in drift.items():
            object.__setattr__(self, key, value)
        datum = datum_parameters(self.top, self.band_floor, self.surface_rule)
        for key, value in datum.items():
            object.__setattr__(self, key, value)

    @classmethod
    def of(cls, medium: MediumSpec | None = None, **parameters) -> MediumSpec:
        """``medium``, or the spec the loose ``parameters`` make.

        A path that takes both gives its loose parameters here: ``medium``
        with any of them away from its default is refused (the two could
        disagree).

        Examples
        --------
        >>> MediumSpec.of(cell_height=2.0).cell_height
        2.0
        >>> MediumSpec.of(MediumSpec(cell_height=2.0), cell_height=3.0)
        Traceback (most recent call last):
        ...
        TypeError: give the medium as medium= or as its parameters, not both \
(got cell_height=3.0 with medium=)
        """
        if medium is None:
            return cls(**parameters)
        if not isinstance(medium, MediumSpec):
            raise TypeError(f"medium must be a MediumSpec, got {type(medium).__name__}")
        defaults = {f.name: f.default for f in fields(cls)}
        given = [k for k, v in parameters.items() if v != defaults[k]]
        if given:
            listed = ", ".join(f"{k}={parameters[k]!r}" for k in given)
            raise TypeError(
                "give the medium as medium= or as its parameters, not both "
                f"(got {listed} with medium=)"
            )
        return medium

    def over(self, surface: np.ndarray, spacing: float = 1.0) -> Medium:
        """The medium over a land surface, decided once for all of it.

        Parameters
        ----------
        surface : ndarray of float, shape (n_rows, n_cols)
            Elevation of the land surface at nodes (finite).
        spacing : float, optional
            Cell width ``a``, the raster's node spacing.

        Returns
        -------
        Medium

        Examples
        --------
        >>> import numpy as np
        >>> y, x = np.mgrid[0:5, 0:5]
        >>> MediumSpec(cell_height=1.0).over(-0.5 * x).band_start
        -4
        """
        surface = np.asarray(surface, dtype=float)
        if surface.ndim != 2 or surface.size == 0:
            raise ValueError(f"surface must be 2-D and not empty, got {surface.shape}")
        low, high = float(surface.min()), float(surface.max())
        if not (math.isfinite(low) and math.isfinite(high)):
            raise ValueError("surface has non-finite values (NaN or infinite)")

        def lowest_level(plates):
            # the lowest cell mean lies between the lowest node and the cell
            # mean at that node; where both give one start no pass over the
            # grid is needed
            levels = plates.index_elevation(surface)
            top, b = plates.top, plates.cell_height
            k = np.unravel_index(int(np.argmin(levels)), levels.shape)
            rows = np.clip(np.arange(k[0] - 1, k[0] + 2), 0, levels.shape[0] - 1)
            cols = np.clip(np.arange(k[1] - 1, k[1] + 2), 0, levels.shape[1] - 1)
            near = float(cell_mean_levels(levels[np.ix_(rows, cols)], top, b)[0, 0])
            lowest = (float(levels.min()) - top) / b
            if Medium.band_start_for(near) == Medium.band_start_for(lowest):
                return near
            # beyond the grid the surface continues at its nearest edge node:
            # two more rings of nodes hold every cell mean that continuation has
            padded = np.pad(levels, 2, mode="edge")
            return float(cell_mean_levels(padded, top, b).min())

        return self.between(low, high, spacing, lowest_level)

    def plates(self, high: float, spacing: float = 1.0) -> Medium:
        """The medium's plates under a land surface whose highest node is
        ``high``: anchored at it (or at the datum's ``top``), without a
        relief band. Enough for the lattice's depth limits and for where a
        void's plates lie; :meth:`over` gives the whole medium.

        Examples
        --------
        >>> MediumSpec(cell_height=2.0).plates(5.0).top
        5.0
        >>> MediumSpec(cell_height=2.0, top=9.0).plates(5.0).top
        9.0
        """
        top = float(high) if self.top is None else max(float(high), self.top)
        cell_height = 1.0 if self.tan_beta is not None else self.cell_height
        return Medium(cell_height, spacing, self.surface_rule, top,
                      tan_beta=self.tan_beta)  # fmt: skip

    def between(
        self,
        low: float,
        high: float,
        spacing: float,
        lowest_level: Callable[[Medium], float],
    ) -> Medium:
        """The medium over a land surface known by its extremes: where its
        plates are anchored and where its relief band starts, decided once.

        :meth:`over` takes it for a surface in memory and the chunked engine
        (:func:`~landlab_subsidence.datasets.chunked_propagate`) for one whose
        extremes it computes block by block; no other place decides them.

        Parameters
        ----------
        low, high : float
            The surface's lowest and highest nodes (finite).
        spacing : float
            Cell width ``a``.
        lowest_level : callable
            ``lowest_level(plates)``, given :meth:`plates` (the anchored
            medium without a band), returns the surface's lowest cell mean
            (its continuation beyond the edges included) in plates above
            ``plates.top`` (:func:`~landlab_subsidence.engine.lattice.cell_mean_levels`
            of :meth:`Medium.index_elevation`). Called only where the band
            starts under the lowest cell (the ``"continuum"`` rule over
            ground that is not flat, without a ``band_floor``).

        Returns
        -------
        Medium

        Examples
        --------
        >>> medium = MediumSpec(cell_height=1.0).between(-2.0, 0.0, 1.0, lambda p: -1.5)
        >>> medium.top, medium.band_start
        (0.0, -2)
        """
        rule = self.surface_rule
        datum_holds(self.top, self.band_floor, low, high)
        flat = low == high
        if self.top is not None:
            flat = flat and self.top == high
            high = self.top
        floor = self.band_floor
        if floor is not None:
            # a datum gives every surface its band, a flat one too
            flat = False
        graded = self.plates(high, spacing)
        cell_height = graded.cell_height
        relief = graded.plates_below_top(low if floor is None else floor)
        if not relief <= MAX_RELIEF_PLATES:
            what = "land surface's relief" if floor is None else "band_floor's depth"
            raise ValueError(
                f"surface: the {what} ({high - (low if floor is None else floor):.6g}) "
                f"spans {relief:.3g} plates; the lattice takes at most "
                f"{MAX_RELIEF_PLATES:.0e} (a lower relief or taller plates)"
            )
        extra = {
            "horizontal_coefficient": self.horizontal_coefficient,
            "propagation_angle": self.propagation_angle,
            "propagation_direction": self.propagation_direction,
            "tan_beta": self.tan_beta,
            "slope_slip_coefficient": self.slope_slip_coefficient,
        }
        if rule != "continuum" or flat:
            return Medium(cell_height, spacing, rule, high, **extra)
        if floor is not None:
            # the band's start under the floor's capture level: no cell mean
            # lies below the lowest node
            level = float(graded.index_elevation(np.array([floor]))[0])
            start = Medium.band_start_for((level - high) / cell_height)
        else:
            start = Medium.band_start_for(float(lowest_level(graded)))
        return Medium(cell_height, spacing, rule, high, start, **extra)


@dataclass(frozen=True)
class Plan:
    """How a set of voids climbs a medium over one land surface, worked out once.

    Made by :meth:`Medium.plan`; every path that climbs the medium (the
    engine's :func:`~landlab_subsidence.engine.propagate_at`, the adjoint,
    the realizations, the plates) takes its window, capture levels, ground
    and summit from here instead of working them out again.

    Attributes
    ----------
    medium : Medium
        The medium.
    shares : Shares
        The voids in the node-centred plates (:meth:`Medium.shares`), grid
        rows and columns.
    source : ndarray of int
        The void each share came from.
    window : Window
        The nodes the climb can reach (:meth:`Medium.window`); its surface
        in :meth:`Medium.index_elevation`.
    level : ndarray or None
        The ``"continuum"`` rule's capture levels over the window (None
        under the other rules).
    summit : int or None
        The ``"continuum"`` rule's last plate, where every cell has
        captured all (:func:`~landlab_subsidence.engine.lattice.relief_band`).
    ground : ndarray or None
        Where the locally graded medium measures depth from
        (:meth:`Medium.ground`, :attr:`Medium.local_grading`), else None.

    Examples
    --------
    >>> import numpy as np
    >>> y, x = np.mgrid[0:12, 0:12]
    >>> z = 100.0 + 2.0 * x
    >>> medium = Medium.over(z, None, 10.0, tan_beta=2.0)
    >>> plan = medium.plan(z, Voids([78], [40.0], [1.0]))
    >>> plan.window.shape == plan.level.shape == plan.ground.shape
    True
    >>> plan.first <= int(plan.shares.plate[0]) < plan.summit
    True
    """

    medium: Medium
    shares: Shares
    source: np.ndarray
    window: Window
    level: np.ndarray | None
    summit: int | None
    ground: np.ndarray | None

    @property
    def first(self) -> int:
        """The plate the climb starts from: the deepest share's, or under
        the ``"continuum"`` rule the band's start if that lies deeper."""
        deepest = int(self.shares.plate[0])
        if self.level is None:
            return deepest
        return min(deepest, self.medium.band_start)

    def in_window(self, shares: Shares) -> Shares:
        """``shares`` in the window's rows and columns."""
        return shares._replace(
            row=shares.row - self.window.row0, col=shares.col - self.window.col0
        )


@dataclass(frozen=True)
class Medium:
    """The finite-cell medium over one land surface.

    Make it with :meth:`over`; every path that computes the medium takes it.

    Attributes
    ----------
    cell_height : float
        Plate height ``b``.
    spacing : float
        Cell width ``a``, the raster's node spacing.
    surface_rule : {"continuum", "nearest", "linear"}
        How a cell meets the land surface
        (:func:`~landlab_subsidence.engine.propagate`).
    top : float
        Elevation of plate 0's centre (node-centred): the highest node.
    band_start : int or None
        Under the ``"continuum"`` rule over ground that is not flat, the even
        plate where the relief band starts for every void; None where the
        lattice alone meets the surface (another rule, or flat ground).
    horizontal_coefficient : float or None
        The probability-integral method's horizontal displacement
        coefficient ``b``: the surface moves by ``U = b r grad(W)``, void by
        void, ``r`` each void's own radius of influence in this medium
        (:meth:`influence_radius`), so that ``U_max = b W0`` over a
        supercritical panel. None (the default): the medium's own
        displacement, the flux-vector rule (the seed's; ``b = 1 / (2 pi
        tan(beta))``, 0.08 at ``tan(beta) = 2``, where field values are 0.2
        to 0.4).
    propagation_angle : float
        The angle of propagation ``theta`` of inclined seams, in degrees from
        horizontal, ``0 < theta <= 90``: the cavity drifts ``cot(theta)``
        sideways per unit of height as it climbs, so a void's trough lies
        ``H cot(theta)`` towards :attr:`propagation_direction` of it, ``H``
        its depth below the land surface (:meth:`drift`). 90 (the default):
        straight up.
    propagation_direction : float
        Where the drift goes, in degrees counter-clockwise from +x (down the
        dip, as :meth:`~landlab_subsidence.sources.Seam.inclined`'s
        ``dip_direction``).
    tan_beta : float or None
        Knothe's ``tan(beta)``, for a medium whose plates thin with depth:
        a plate ``z`` below ``top`` is ``b(z) = pi a**2 tan(beta)**2 / (4 z)``
        high, so a void ``H`` below a flat surface at ``top`` climbs
        ``n(H) = 2 H**2 / (pi a**2 tan(beta)**2)`` plates and spreads as
        Knothe's trough of radius ``r = H / tan(beta)``, at every depth
        (Litwiniszyn's ``B(z)`` in proportion to ``z**2``). The graded
        lattice is the plain lattice in plate-index space
        (:meth:`index_elevation`), so every path serves it; ``cell_height``
        is then its unit plate (1). Below a surface that is not flat the
        medium is graded from the ground above each point, not from
        ``top``: under the ``"continuum"`` rule a cell ``d`` below the land
        surface over it spreads as ``d / (pi tan(beta)**2)`` per unit of
        height, the plates (counted from ``top``) only the steps it climbs
        in (:attr:`local_grading`). The medium's own horizontal
        displacement, Litwiniszyn's ``B(0) grad(w)`` at the surface, is nil:
        give :attr:`horizontal_coefficient`. None (the default): plates of
        one height.
    slope_slip_coefficient : float or None
        The slip of sloping ground, the mountain-area extension of the
        probability-integral method: where the land surface slopes by
        ``tan(phi)``, the subsiding ground slides further down the slope by
        ``D W tan(phi)`` horizontally and ``tan(phi)`` times that
        vertically (``D W tan(phi)**2``), ``D`` this coefficient and ``W``
        the subsidence: ``U_slip = -D W grad(z)``. Nil on flat ground, and
        linear in ``W``, so troughs still add. The slope is the land
        surface's at each node (central differences, the surface continuing
        at its edge beyond the grid). None (the default): no slip.

    Examples
    --------
    >>> import numpy as np
    >>> z = np.zeros((4, 4))
    >>> z[0, 0] = -3.0
    >>> medium = Medium.over(z, cell_height=1.0)
    >>> medium.top, medium.band_start
    (0.0, -4)
    >>> Medium.over(np.zeros((4, 4)), 1.0).band_start is None
    True
    """

    cell_height: float
    spacing: float
    surface_rule: str
    top: float
    band_start: int | None = None
    horizontal_coefficient: float | None = None
    propagation_angle: float = 90.0
    propagation_direction: float = 0.0
    tan_beta: float | None = None
    slope_slip_coefficient: float | None = None

    def __post_init__(self):
        if self.tan_beta is not None:
            tan_beta = in_range(positive_number(self.tan_beta, "tan_beta"),
                                "tan_beta", warn=False)  # fmt: skip
            object.__setattr__(self, "tan_beta", tan_beta)
            # graded plates: the lattice counts in plates of unit height
            object.__setattr__(self, "cell_height", 1.0)
        object.__setattr__(
            self, "cell_height", positive_number(self.cell_height, "cell_height")
        )
        object.__setattr__(self, "spacing", positive_number(self.spacing, "spacing"))
        check_surface_rule(self.surface_rule)
        object.__setattr__(self, "top", float(self.top))
        if self.band_start is not None:
            if self.surface_rule != "continuum":
                raise ValueError(
                    f"band_start is the continuum rule's, not {self.surface_rule!r}'s"
                )
            if int(self.band_start) != self.band_start or self.band_start % 2:
                raise ValueError(
                    f"band_start must be an even plate, got {self.band_start!r}"
                )
            object.__setattr__(self, "band_start", int(self.band_start))
        if self.horizontal_coefficient is not None:
            object.__setattr__(
                self,
                "horizontal_coefficient",
                in_range(
                    positive_number(
                        self.horizontal_coefficient, "horizontal_coefficient"
                    ),
                    "horizontal_coefficient",
                    warn=False,
                ),
            )
        # the drift's rules, which the component checks too (without a medium)
        drift = drift_parameters(
            self.propagation_angle,
            self.propagation_direction,
            self.slope_slip_coefficient,
        )
        for key, value in drift.items():
            object.__setattr__(self, key, value)

    @classmethod
    def over(
        cls,
        surface: np.ndarray,
        cell_height: float | None,
        spacing: float = 1.0,
        surface_rule: str = "continuum",
        top: float | None = None,
        horizontal_coefficient: float | None = None,
        propagation_angle: float = 90.0,
        propagation_direction: float = 0.0,
        tan_beta: float | None = None,
        slope_slip_coefficient: float | None = None,
        band_floor: float | None = None,
    ) -> Medium:
        """The medium over a land surface, decided once for all of it.

        :meth:`MediumSpec.over` of the spec these parameters make.

        Parameters
        ----------
        surface : ndarray of float, shape (n_rows, n_cols)
            Elevation of the land surface at nodes (finite).
        cell_height, spacing, surface_rule
            As the attributes.
        top, band_floor : float, optional
            A datum for the lattice (:class:`MediumSpec`): where plate 0 is
            anchored (the highest node by default) and how low the relief
            band reaches (the lowest cell by default).
        horizontal_coefficient, propagation_angle, propagation_direction, tan_beta
            As the attributes; with ``tan_beta`` the ``cell_height`` is not
            used (give None).
        slope_slip_coefficient
            As the attribute.

        Returns
        -------
        Medium

        Examples
        --------
        >>> import numpy as np
        >>> y, x = np.mgrid[0:5, 0:5]
        >>> Medium.over(-0.5 * x, cell_height=1.0).band_start
        -4
        """
        spec = MediumSpec(
            cell_height, tan_beta, surface_rule, horizontal_coefficient,
            propagation_angle, propagation_direction, slope_slip_coefficient,
            top, band_floor,
        )  # fmt: skip
        return spec.over(surface, spacing)

    @staticmethod
    def band_start_for(lowest_level: float) -> int:
        """The even plate at or below half a plate under ``lowest_level``.

        A relief-band cell starts capturing half a plate under its level
        (:func:`~landlab_subsidence.engine.lattice.band_capture_fraction`).

        Examples
        --------
        >>> Medium.band_start_for(-5.5), Medium.band_start_for(0.0)
        (-6, -2)
        """
        return even_plate_below(float(lowest_level) - 0.5)

    @property
    def kappa(self) -> float:
        """``a / (8 b)``, the flux-vector rule's factor (nil for graded
        plates: see :attr:`tan_beta`)."""
        if self.tan_beta is not None:
            return 0.0
        return self.spacing / (8.0 * self.cell_height)

    def index_elevation(self, elevation):
        """Elevations where the lattice counts them: in plates above ``top``.

        ``top + (z - top) / b`` in units of ``b``: the elevations
        themselves for plates of one height; for graded plates
        (:attr:`tan_beta`) ``top - n(top - z)``, ``n(d) = 2 d**2 / (pi a**2
        tan(beta)**2)`` the plates between ``top`` and a depth ``d``. The
        lattice's rules then apply as they stand, with plates of unit
        height.

        Examples
        --------
        >>> import numpy as np
        >>> graded = Medium(None, 10.0, "nearest", top=0.0, tan_beta=2.0)
        >>> graded.index_elevation(np.array([0.0, -300.0])).round(3)
        array([  0.   , -143.239])
        """
        if self.tan_beta is None:
            return elevation
        depth = self.top - np.asarray(elevation, dtype=float)
        return self.top - plates_below(depth, 1.0, self.spacing, self.tan_beta)

    def plate_elevation(self, plate: float) -> float:
        """The elevation of a plate's centre (or an array of them), the
        inverse of :meth:`index_elevation`.

        Examples
        --------
        >>> graded = Medium(None, 10.0, "nearest", top=0.0, tan_beta=2.0)
        >>> round(graded.plate_elevation(-143.2394), 3)
        -300.0
        """
        p = np.asarray(plate, dtype=float)
        if self.tan_beta is None:
            z = self.top + p * self.cell_height
        else:
            scale = 2.0 / (math.pi * (self.spacing * self.tan_beta) ** 2)
            z = self.top - np.copysign(np.sqrt(np.abs(p) / scale), -p)
        return float(z) if z.ndim == 0 else z

    def halo(self, deepest_roof: float) -> int:
        """Cells around a part of the grid that hold every void and surface
        its climb depends on, for voids whose roof lies no deeper than
        ``deepest_roof``: the deepest void's plates' (the lattice's and the
        band's reach and the gradient's margin,
        :func:`~landlab_subsidence.engine.lattice.halo_width`), then the gradient's
        margin of a horizontal coefficient over plates of the lattice alone
        and the cells a drift carries a trough (``H cot(theta)``, ``H`` at
        most the depth below ``top``).

        Examples
        --------
        >>> medium = Medium(1.0, 1.0, "nearest", top=0.0, propagation_angle=45.0)
        >>> medium.halo(-40.0)  # 22 for the lattice, 42 for the drift of 40 cells
        64
        """
        index = float(self.index_elevation(np.array([deepest_roof]))[0])
        halo = halo_width(index, self.top, self.cell_height, self.band_start)
        if self.horizontal_coefficient is not None and self.band_start is None:
            # U = b r grad(W) reaches beyond W (gradient_displacement)
            halo += GRADIENT_MARGIN
        if self.propagation_angle != 90.0:
            # a trough lies up to H cot(theta) from its void
            drift = (self.top - deepest_roof) / math.tan(
                math.radians(self.propagation_angle)
            )
            halo += math.ceil(drift / self.spacing) + 1
        return halo

    def plates_below_top(self, elevation) -> np.ndarray | float:
        """How many plates (counted in :meth:`index_elevation`) lie between
        ``top`` and ``elevation``: the measure of the lattice's depth and
        relief limits (:data:`~landlab_subsidence._checks.MAX_PLATES`,
        :data:`~landlab_subsidence._checks.MAX_RELIEF_PLATES`).

        Examples
        --------
        >>> graded = Medium(None, 10.0, "nearest", top=0.0, tan_beta=2.0)
        >>> round(float(graded.plates_below_top(-300.0)), 3)
        143.239
        """
        below = self.top - self.index_elevation(np.asarray(elevation, dtype=float))
        below = below / self.cell_height
        return float(below) if np.ndim(below) == 0 else below

    @property
    def local_grading(self) -> bool:
        """True where the graded medium is measured from the ground above.

        Knothe's plates (:attr:`tan_beta`) under the ``"continuum"`` rule
        over ground that is not flat. Litwiniszyn's spread grows with the
        depth below the land surface over the point, not below ``top``: a
        cell whose ground lies ``d`` below it spreads by ``d / (pi
        tan(beta)**2)`` per axis per unit of height, the variance ratio
        :meth:`spread_ratio` of the lattice's (graded from ``top``), and the
        climb takes it cell by cell
        (:func:`~landlab_subsidence.engine.lattice.local_step`). Ground
        beyond a trough's reach then changes nothing but where the plates'
        steps fall; on flat ground it is the lattice itself.

        Examples
        --------
        >>> import numpy as np
        >>> y, x = np.mgrid[0:5, 0:5]
        >>> Medium.over(-2.0 * x, None, 10.0, tan_beta=1.0).local_grading
        True
        >>> Medium.over(np.zeros((5, 5)), None, 10.0, tan_beta=1.0).local_grading
        False
        """
        return self.tan_beta is not None and self.rule == "continuum"

    def ground(self, surface: np.ndarray, win: Window) -> np.ndarray:
        """The land surface's mean over each node's cell of a window.

        In the surface's own units (not :meth:`index_elevation`): where the
        locally graded medium (:attr:`local_grading`) measures the depth of
        a cell from, the mean of the bilinear surface over the cell a
        quantum in it may be anywhere in.

        Examples
        --------
        >>> import numpy as np
        >>> z = np.zeros((3, 3))
        >>> z[1, 1] = -8.0
        >>> medium = Medium.over(z, None, 10.0, tan_beta=1.0)
        >>> medium.ground(z, Window(1, 1, (1, 1), None))
        array([[-4.5]])
        """
        z_pad = window_surface(surface, win.row0, win.col0, win.shape)
        return cell_mean_levels(z_pad, 0.0, 1.0)

    def spread_ratio(self, ground: np.ndarray, lower: int, upper: int) -> np.ndarray:
        """Each cell's share of the lattice's spread from plate ``lower`` to ``upper``.

        The graded lattice's plates (:meth:`index_elevation`, from ``top``)
        spread a cavity by ``a**2 / 4`` per axis each, the variance of a
        climb through them at its depth below ``top``. Below ground ``S``
        (the cell's :meth:`ground`) Litwiniszyn's medium spreads a climb
        from ``z0`` to ``z1`` by ``int max(S - z, 0) dz`` against the
        lattice's ``int (top - z) dz`` (the spread is linear in the depth,
        and nil once the cavity has met the ground): ``(S - z) / (top - z)``
        at the climb's mid-height where all of it lies under the ground,
        less where the ground is met on the way. Clipped to ``[0, 1]``.

        Examples
        --------
        >>> import numpy as np
        >>> medium = Medium(None, 10.0, "continuum", top=0.0, tan_beta=1.0)
        >>> ratio = medium.spread_ratio(np.array([0.0, -100.0, -400.0]), -400, -398)
        >>> ratio.round(3)
        array([1.   , 0.601, 0.   ])
        """
        z0 = self.plate_elevation(lower)
        z1 = self.plate_elevation(upper)
        lattice = (self.top - 0.5 * (z0 + z1)) * (z1 - z0)
        inverse = 1.0 / lattice if lattice > 0.0 else 0.0
        # (the arithmetic of the compiled climb, _kernels._local_parts)
        ground = np.asarray(ground, dtype=float)
        start = np.maximum(ground - z0, 0.0)
        end = np.maximum(ground - z1, 0.0)
        ratio = (0.5 * (start * start - end * end)) * inverse
        return np.minimum(ratio, 1.0)

    @property
    def lattice_only(self) -> bool:
        """True where the lattice alone meets the surface (no relief band)."""
        return self.band_start is None

    @property
    def rule(self) -> str:
        """The rule the lattice climbs by: over flat ground every rule is the
        lattice's own, so the ``"continuum"`` rule without a band is
        ``"nearest"``."""
        if self.surface_rule == "continuum" and self.lattice_only:
            return "nearest"
        return self.surface_rule

    def influence_radius(self, voids: Voids, surface: np.ndarray) -> np.ndarray:
        """Each void's radius of influence in this medium, Knothe's ``r``.

        A void ``H`` below the land surface at its node spreads with the
        variance ``a**2 H / (4 b)`` per axis, Knothe's ``r**2 / (2 pi)``:
        ``r = a sqrt(pi H / (2 b))``. In graded plates (:attr:`tan_beta`),
        graded from the ground above (:attr:`local_grading`), it is
        Knothe's ``r = H / tan(beta)``, ``H`` the cover over the void: one
        radius per void, from the ground over it, not one that follows the
        cover from node to node (which would move the ground sideways over
        a panel's interior wherever the relief varies). Under the
        ``"nearest"`` and ``"linear"`` rules the graded plates are counted
        from ``top`` (the paper's rules climb the lattice as it stands): a
        void under ground ``D`` below ``top`` climbs ``n(D + H) - n(D)``
        plates, ``r = sqrt((D + H)**2 - D**2) / tan(beta)``.

        Examples
        --------
        >>> import numpy as np
        >>> medium = Medium(cell_height=5.0, spacing=10.0, surface_rule="nearest",
        ...                 top=0.0)
        >>> r = medium.influence_radius(Voids([0], [-300.0], [1.0]), np.zeros((1, 1)))
        >>> bool(np.isclose(r[0], 10.0 * np.sqrt(np.pi * 300.0 / 10.0)))
        True
        """
        cover = np.asarray(surface, dtype=float).reshape(-1)[voids.nodes]
        depth = np.maximum(cover - voids.roof, 0.0)
        if self.tan_beta is not None:
            if self.local_grading:
                return depth / self.tan_beta
            # the "nearest" and "linear" rules' plates are graded from top
            below_top = self.top - cover
            return np.sqrt(depth * (depth + 2.0 * below_top)) / self.tan_beta
        return lattice_radius(depth, self.cell_height, self.spacing)

    def drift(
        self, voids: Voids, surface: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """How far each void's trough lies from it, in cells: (rows, columns).

        ``H cot(theta)`` towards :attr:`propagation_direction`, ``H`` the
        void's depth below the land surface at its node; None when the
        cavity climbs straight up.

        Examples
        --------
        >>> import numpy as np
        >>> medium = Medium(cell_height=1.0, spacing=10.0, surface_rule="nearest",
        ...                 top=0.0, propagation_angle=45.0)
        >>> rows, cols = medium.drift(Voids([0], [-30.0], [1.0]), np.zeros((1, 1)))
        >>> float(rows[0]), round(float(cols[0]), 12)
        (0.0, 3.0)
        """
        if self.propagation_angle == 90.0:
            return None
        cover = np.asarray(surface, dtype=float).reshape(-1)[voids.nodes]
        depth = np.maximum(cover - voids.roof, 0.0)
        cells = depth / math.tan(math.radians(self.propagation_angle)) / self.spacing
        direction = math.radians(self.propagation_direction)
        return cells * math.sin(direction), cells * math.cos(direction)

    def between_plates(
        self, voids: Voids, surface: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The even plate under each void's roof and the share above it.

        A void whose roof (or, if lower, the land surface at its node) lies
        ``p`` plates above plate 0 lies between the even plates ``2k <= p``
        and ``2k + 2``; the share ``f = (p - 2k) / 2`` of it belongs in the
        upper, so that its mean plate is ``p``.

        Examples
        --------
        >>> import numpy as np
        >>> medium = Medium(cell_height=2.0, spacing=1.0, surface_rule="nearest",
        ...                 top=0.0)
        >>> medium.between_plates(Voids([0, 0], [-8.0, -9.0], [1.0, 1.0]),
        ...                       np.zeros((1, 1)))
        (array([-4., -6.]), array([0.  , 0.75]))
        """
        surface = np.asarray(surface, dtype=float)
        flat = voids.nodes
        if flat.size and (flat.min() < 0 or flat.max() >= surface.size):
            raise ValueError(
                f"nodes must lie in [0, {surface.size}), got {flat.min()}..{flat.max()}"
            )
        roof = np.minimum(voids.roof, surface.reshape(-1)[flat])
        p = -self.plates_below_top(roof)
        if p.size and not -p.min() <= MAX_PLATES:
            raise ValueError(
                f"roof_elevation: a void lies {-p.min():.3g} plates below the top "
                f"of the land surface (cell_height {self.cell_height:g}); the "
                f"lattice takes at most {MAX_PLATES:.0e}"
            )
        whole = np.round(p)
        p = np.where(np.abs(p - whole) < _ON_PLATE, whole, p)
        lower = 2.0 * np.floor(p / 2.0)
        return lower, 0.5 * (p - lower)

    def shares(self, voids: Voids, surface: np.ndarray) -> Shares:
        """Each void in the node-centred plates around its roof, sorted by plate.

        A void whose roof (or, if lower, the land surface at its node) lies
        ``p`` plates above plate 0 is shared between the even plates ``2k``
        and ``2k + 2`` around it, ``f = (p - 2k) / 2`` of it in the upper:
        its mean number of migrations is its depth in plates, and the trough
        is continuous in ``p``. A roof on an even plate is wholly in it.

        Examples
        --------
        >>> import numpy as np
        >>> medium = Medium(cell_height=1.0, spacing=1.0, surface_rule="nearest",
        ...                 top=0.0)
        >>> voids = Voids(np.array([0, 1]), np.array([-4.0, -5.5]), np.ones(2))
        >>> shares = medium.shares(voids, np.zeros((1, 2)))
        >>> shares.plate, shares.col, shares.thickness
        (array([-6, -4, -4]), array([1, 0, 1]), array([0.75, 1.  , 0.25]))
        """
        return self.shares_of(voids, surface)[0]

    def shares_of(self, voids: Voids, surface: np.ndarray) -> tuple[Shares, np.ndarray]:
        """:meth:`shares` and the void each share came from (its index in
        ``voids``), which the map's transpose needs
        (:func:`~landlab_subsidence.engine.adjoint.subsidence_adjoint`).

        Examples
        --------
        >>> import numpy as np
        >>> medium = Medium(cell_height=1.0, spacing=1.0, surface_rule="nearest",
        ...                 top=0.0)
        >>> voids = Voids(np.array([0, 1]), np.array([-4.0, -5.5]), np.ones(2))
        >>> medium.shares_of(voids, np.zeros((1, 2)))[1]
        array([1, 0, 1])
        """
        lower, upper = self.between_plates(voids, surface)
        rows, cols = np.divmod(voids.nodes, np.shape(surface)[1])
        t = voids.thickness
        source = np.arange(len(voids))
        drift = self.drift(voids, surface)
        split = upper > 0.0
        if split.any():
            plate = np.concatenate([lower, lower[split] + 2.0]).astype(np.int64)
            rows = np.concatenate([rows, rows[split]])
            cols = np.concatenate([cols, cols[split]])
            source = np.concatenate([source, source[split]])
            t = np.concatenate(
                [t * np.where(split, 1.0 - upper, 1.0), t[split] * upper[split]]
            )
            if drift is not None:
                drift = tuple(np.concatenate([d, d[split]]) for d in drift)
        else:
            plate = lower.astype(np.int64)
        if drift is not None:
            # the source rides along as a second "plate", in the same order
            source = _bilinear(source, rows, cols, t, *drift)[0]
            plate, rows, cols, t = _bilinear(plate, rows, cols, t, *drift)
        shares = Shares(plate, rows, cols, t)
        if plate.size > 1 and np.any(plate[1:] < plate[:-1]):
            order = np.argsort(plate, kind="stable")
            shares, source = shares.take(order), source[order]
        return shares, source

    def plan(
        self, surface: np.ndarray, voids: Voids | None = None, shares=None
    ) -> Plan:
        """The climb of ``voids`` (or of given ``shares``) over ``surface``.

        Parameters
        ----------
        surface : ndarray of float, shape (n_rows, n_cols)
            The land surface the medium is over.
        voids : Voids, optional
            The voids; their shares (:meth:`shares_of`) are taken.
        shares : tuple of (Shares, ndarray), optional
            Instead of ``voids``, shares and the void each came from (a
            window that must hold more than the voids: the plates').

        Returns
        -------
        Plan

        Examples
        --------
        >>> import numpy as np
        >>> z = np.zeros((9, 9))
        >>> z[0, 0] = -1.0
        >>> plan = Medium.over(z, 1.0).plan(z, Voids([40], [-4.0], [1.0]))
        >>> plan.window.shape, plan.first, plan.summit
        ((13, 13), -4, 2)
        """
        if (voids is None) == (shares is None):
            raise TypeError("give voids or shares, not both and not neither")
        shares, source = self.shares_of(voids, surface) if shares is None else shares
        win, level = self.window(surface, shares)
        summit = None
        if level is not None:
            summit = relief_band(level, shares.plate[-1:])[1]
        ground = self.ground(surface, win) if self.local_grading else None
        return Plan(self, shares, source, win, level, summit, ground)

    def _indexed(self, win):
        """The window with its surface in :meth:`index_elevation`."""
        return Window(win.row0, win.col0, win.shape, self.index_elevation(win.surface))

    def window(
        self, surface: np.ndarray, shares: Shares
    ) -> tuple[Window, np.ndarray | None]:
        """The window of nodes the shares can reach, and its capture levels.

        The shares' bounding box widened by the reach of their climb
        (:func:`~landlab_subsidence.engine.lattice.window`,
        :func:`~landlab_subsidence.engine.lattice.reach`): the lattice's
        plates up to :attr:`band_start` and the band's up to its summit, to
        :data:`~landlab_subsidence.engine.lattice.TAIL_MASS`. A wider window
        can reach higher ground and a taller band, so it widens until it
        holds. The levels
        (:func:`~landlab_subsidence.engine.lattice.cell_mean_levels`) are
        the band's, None without one.

        Examples
        --------
        >>> import numpy as np
        >>> z = np.zeros((9, 9))
        >>> shares = Shares(np.array([-4]), np.array([4]), np.array([4]),
        ...                 np.array([1.0]))
        >>> win, level = Medium.over(z, 1.0).window(z, shares)
        >>> win.shape, level
        ((7, 7), None)
        """
        deepest = int(shares.plate[0])
        win = window(surface, shares.row, shares.col, deepest)
        if self.tan_beta is not None:
            win = self._indexed(win)
        if self.rule != "continuum":
            return win, None
        start = self.band_start
        while True:
            level = cell_mean_levels(win.surface, self.top, self.cell_height)
            _, summit = relief_band(level, shares.plate[-1:])
            lattice = max(start - deepest, 0)
            band = summit - max(start, deepest)
            wider = window(surface, shares.row, shares.col, -lattice, band)
            if wider.shape == win.shape:
                return win, level
            win = wider
            if self.tan_beta is not None:
                win = self._indexed(win)


def _bilinear(plate, rows, cols, t, d_row, d_col):
    """Each share moved by (d_row, d_col) cells, split among the four nodes
    around where it lands in the bilinear proportions (its volume and its
    centroid kept exactly)."""
    r, c = rows + d_row, cols + d_col
    r0, c0 = np.floor(r), np.floor(c)
    fr, fc = r - r0, c - c0
    r0, c0 = r0.astype(np.int64), c0.astype(np.int64)
    parts = [
        (r0, c0, (1.0 - fr) * (1.0 - fc)),
        (r0 + 1, c0, fr * (1.0 - fc)),
        (r0, c0 + 1, (1.0 - fr) * fc),
        (r0 + 1, c0 + 1, fr * fc),
    ]
    keep = [w > 0.0 for _, _, w in parts]
    return (
        np.concatenate([plate[k] for k in keep]),
        np.concatenate([pr[k] for (pr, _, _), k in zip(parts, keep, strict=True)]),
        np.concatenate([pc[k] for (_, pc, _), k in zip(parts, keep, strict=True)]),
        np.concatenate([t[k] * w[k] for (_, _, w), k in zip(parts, keep, strict=True)]),
    )
