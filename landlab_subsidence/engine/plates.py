"""The medium inside the lattice, plate by plate.

:func:`plates` marches voids up through the same lattice as the engine, by
the same rules (``docs/method.md``), and yields every plate on the way as a
:class:`Plate`: for every cell the cavity that passed through it, which is
the downward displacement of the medium there (paper, Fig. 8 and 9), and the
horizontal displacement the flux-vector rule gives it (paper, Sec. 3 and 5),
with the land surface each cell meets. The sections of
:mod:`landlab_subsidence.datasets.section` cut through these plates. It works
on plain numpy arrays and moves cavity with the engine's own lattice
operators, so the two march the same lattice.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from landlab_subsidence.engine.lattice import band_capture_fraction
from landlab_subsidence.engine.lattice import capture_fraction
from landlab_subsidence.engine.lattice import climb_up
from landlab_subsidence.engine.lattice import continuum_step
from landlab_subsidence.engine.lattice import down_share
from landlab_subsidence.engine.lattice import even_plate_above
from landlab_subsidence.engine.lattice import flux
from landlab_subsidence.engine.lattice import local_step
from landlab_subsidence.engine.lattice import plate_index
from landlab_subsidence.engine.lattice import surface_levels
from landlab_subsidence.engine.medium import Medium
from landlab_subsidence.engine.medium import Shares
from landlab_subsidence.engine.medium import Voids

__all__ = ["Plate", "check_inputs", "medium_for", "plates"]


@dataclass(frozen=True)
class Plate:
    """One plate of the lattice as the march leaves it.

    Attributes
    ----------
    index : int
        Plate number counted up from the plate (0) that holds the highest node
        of the land surface; even plates are node-centred.
    elevation : float
        Elevation of the plate's centre.
    x, y : ndarray of float
        Coordinates of the centres of the plate's columns and rows of cells.
        The plate covers the grid and a margin beyond it, wide enough that
        less than ``engine.TAIL_MASS`` of the void ever leaves it.
    passed : ndarray of float, shape (y.size, x.size)
        Cavity that passed through each cell (or stopped in it), in the units
        of the void's thickness: the downward displacement of the medium in
        the cell. A void's own cells hold its thickness.
    displacement_x, displacement_y : ndarray of float
        Horizontal displacement of the medium in each cell by the flux-vector
        rule (zero in the plate a void starts from).
    surface_plate : ndarray of int
        Plate that holds the land surface over each cell: the node's, or for
        a corner-centred cell that of the mean of its four nodes.
    surface_level : ndarray of float
        The capture level of each cell (``engine.surface_levels``): its
        ``surface_plate`` under the nearest-plate rule, the surface's height
        in plates under the linear rule, and under the continuum rule the
        mean height of the land surface over a node's cell
        (``engine.lattice.cell_mean_levels``).
    captured_fraction : ndarray of float
        Fraction of the arriving cavity each cell captures: it stops there
        and lowers the land surface.
    node_lattice : bool
        True for a plate of the continuum rule's relief band, whose cells sit
        at the nodes whatever its index.

    Examples
    --------
    :func:`plates` yields them. A unit void two plates under the middle of a
    3 x 3 grid: the plate above it is corner-centred (its cells sit between
    the nodes) and spreads the void over four cells; the top plate holds the
    land surface, so all of its cells capture what arrives:

    >>> import numpy as np
    >>> void = np.zeros((3, 3))
    >>> void[1, 1] = 1.0
    >>> _, middle, top = plates(np.zeros((3, 3)), void, -2.0, cell_height=1.0)
    >>> middle.index, middle.elevation, middle.corner_centred
    (-1, -1.0, True)
    >>> middle.x
    array([-2.5, -1.5, -0.5,  0.5,  1.5,  2.5,  3.5,  4.5])
    >>> middle.passed[3:5, 3:5] * 4
    array([[1., 1.],
           [1., 1.]])
    >>> top.passed.shape == (top.y.size, top.x.size), bool(top.captured.all())
    (True, True)
    """

    index: int
    elevation: float
    x: np.ndarray
    y: np.ndarray
    passed: np.ndarray
    displacement_x: np.ndarray
    displacement_y: np.ndarray
    surface_plate: np.ndarray
    surface_level: np.ndarray
    captured_fraction: np.ndarray
    node_lattice: bool = False

    @property
    def corner_centred(self) -> bool:
        """True for a corner-centred plate (odd index, not in a node band)."""
        return bool(self.index % 2) and not self.node_lattice

    @property
    def medium(self) -> np.ndarray:
        """Cells at least partly at or below the land surface (the rest is air)."""
        return self.surface_level > self.index - 1

    @property
    def captured(self) -> np.ndarray:
        """Cells that capture some of the cavity arriving there (all of it
        under the nearest-plate rule): it stops and lowers the surface."""
        return self.captured_fraction > 0.0


def medium_for(
    surface: np.ndarray,
    cell_height: float | None = None,
    spacing: float | None = None,
    surface_rule: str | None = None,
    medium: Medium | None = None,
) -> Medium:
    """The medium a march or a section takes: ``medium``, or one made of the rest.

    Without ``medium``, :meth:`Medium.over` the surface with ``cell_height``,
    ``spacing`` (1 by default) and ``surface_rule`` (``"continuum"`` by
    default). With it, the loose values may be left out; one that is given
    must be the medium's own, so that the two cannot disagree (a section's
    coordinates are its spacing's).

    Examples
    --------
    >>> import numpy as np
    >>> z = np.zeros((3, 3))
    >>> medium = Medium.over(z, 2.0, 10.0)
    >>> medium_for(z, medium=medium) is medium
    True
    >>> medium_for(z, 2.0, 5.0, medium=medium)
    Traceback (most recent call last):
    ...
    ValueError: spacing: 5.0 is not the medium's own (10.0); give one or the other
    """
    if medium is None:
        return Medium.over(
            surface,
            cell_height,
            1.0 if spacing is None else spacing,
            "continuum" if surface_rule is None else surface_rule,
        )
    if not isinstance(medium, Medium):
        raise TypeError(f"medium must be a Medium, got {type(medium).__name__}")
    own = None if medium.tan_beta is not None else medium.cell_height
    for name, given, mine in (
        ("cell_height", cell_height, own),
        ("spacing", spacing, medium.spacing),
        ("surface_rule", surface_rule, medium.surface_rule),
    ):
        if given is not None and given != mine:
            raise ValueError(
                f"{name}: {given!r} is not the medium's own ({mine!r}); give one "
                "or the other"
            )
    return medium


def plates(
    surface: np.ndarray,
    thickness: np.ndarray,
    roof_elevation: np.ndarray | float,
    cell_height: float | None = None,
    spacing: float | None = None,
    xy_of_lower_left: tuple[float, float] = (0.0, 0.0),
    surface_rule: str | None = None,
    *,
    medium: Medium | None = None,
) -> Iterator[Plate]:
    """March voids up through the lattice, yielding every plate on the way.

    The rules are those of :func:`landlab_subsidence.engine.propagate`: plate
    indices from rounding elevation differences to whole plates, anchored at
    the highest node; a void whose own plate is corner-centred starts one
    plate lower at its node; cavity arriving in a cell whose plate holds or
    lies above the local land surface stops there; beyond the grid the land
    surface continues at the elevation of the nearest edge node.

    Parameters
    ----------
    surface : ndarray of float, shape (n_rows, n_cols)
        Elevation of the land surface at nodes.
    thickness : ndarray of float, shape (n_rows, n_cols)
        Thickness of the void at nodes, zero where there is none.
    roof_elevation : float or ndarray of float, shape (n_rows, n_cols)
        Elevation of the void's roof; not above the land surface.
    cell_height : float, optional
        Plate height ``b``, unless ``medium`` is given.
    spacing : float, optional
        Cell width ``a`` (the raster's node spacing), 1 by default.
    xy_of_lower_left : tuple of float, optional
        Coordinates of node (0, 0).
    surface_rule : {"continuum", "nearest", "linear"}, optional
        How cells meet the land surface, as for
        :func:`landlab_subsidence.engine.propagate` (``"continuum"`` by
        default).
    medium : Medium, optional
        The medium over ``surface`` with all it holds (a drift for inclined
        seams, graded plates, say); its cell height, spacing and rule are
        then the plates', and the three above are left out or must be its
        own (:func:`medium_for`). :meth:`Medium.over` of them by default.

    Yields
    ------
    Plate
        From the deepest void's plate up to the plate of the highest node.

    Examples
    --------
    A unit cavity climbs two plates, a quarter into each cell above it and
    again (paper, Fig. 16):

    >>> import numpy as np
    >>> void = np.zeros((3, 3))
    >>> void[1, 1] = 1.0
    >>> for plate in plates(np.zeros((3, 3)), void, -2.0, cell_height=1.0):
    ...     print(plate.index, plate.corner_centred, plate.passed.sum())
    -2 False 1.0
    -1 True 1.0
    0 False 1.0
    >>> *_, top = plates(np.zeros((3, 3)), void, -2.0, cell_height=1.0)
    >>> top.passed[2:5, 2:5] * 16
    array([[1., 2., 1.],
           [2., 4., 2.],
           [1., 2., 1.]])
    """
    surface, thickness, roof = check_inputs(surface, thickness, roof_elevation)
    medium = medium_for(surface, cell_height, spacing, surface_rule, medium)
    cell_height, spacing = medium.cell_height, medium.spacing
    x0, y0 = (float(v) for v in xy_of_lower_left)

    voids = Voids.from_arrays(thickness, roof, surface.shape)
    if len(voids) == 0:
        raise ValueError("thickness holds no void (all values are zero)")
    shares = medium.shares(voids, surface)
    n_rows, n_cols = surface.shape
    top = medium.top
    # the window voids anywhere on the grid can reach: the whole grid and a
    # halo around it
    # (as far beyond it on every side as a drift carried any share)
    beyond = max(
        0,
        -int(shares.row.min()),
        -int(shares.col.min()),
        int(shares.row.max()) - (n_rows - 1),
        int(shares.col.max()) - (n_cols - 1),
    )
    whole = Shares(
        shares.plate[[0, -1]],
        np.array([-beyond, n_rows - 1 + beyond]),
        np.array([-beyond, n_cols - 1 + beyond]),
        np.ones(2),
    )
    plan = medium.plan(surface, shares=(whole, np.zeros(2, dtype=np.int64)))
    win, band_level = plan.window, plan.level
    halo = -win.row0
    z = win.surface[1:-1, 1:-1]
    corner_z = down_share(win.surface)
    node_plate = plate_index(z, top, cell_height)
    corner_plate = plate_index(corner_z, top, cell_height)
    rule = medium.rule
    continuum = rule == "continuum"
    if continuum:
        node_level = band_level
        corner_level = surface_levels(corner_z, top, cell_height, "linear")
        summit, start = plan.summit, medium.band_start
    else:
        node_level = surface_levels(z, top, cell_height, rule)
        corner_level = surface_levels(corner_z, top, cell_height, rule)
        summit = even_plate_above(max(node_level.max(), shares.plate[-1]))
        start = summit
    kappa = medium.kappa
    rows, cols, t, void_plate = shares.row, shares.col, shares.thickness, shares.plate

    x_node = x0 + (np.arange(z.shape[1]) - halo) * spacing
    y_node = y0 + (np.arange(z.shape[0]) - halo) * spacing
    x_corner = np.append(x_node - 0.5 * spacing, x_node[-1] + 0.5 * spacing)
    y_corner = np.append(y_node - 0.5 * spacing, y_node[-1] + 0.5 * spacing)

    def seed(cells, plate):
        here = void_plate == plate
        if np.any(here):
            cells = cells.copy()
            np.add.at(cells, (rows[here] + halo, cols[here] + halo), t[here])
        return cells

    def fraction(plate, corner):
        # what the cells of a plate capture: under the continuum rule nothing
        # below its band
        level = corner_level if corner else node_level
        if continuum:
            if plate < start:
                return np.zeros(level.shape)
            return band_capture_fraction(plate, level)
        return capture_fraction(plate, level)

    def make(plate, cells, ux, uy, band=False):
        corner = plate % 2 == 1 and not band
        return Plate(
            index=plate,
            elevation=medium.plate_elevation(plate),
            x=x_corner if corner else x_node,
            y=y_corner if corner else y_node,
            passed=cells,
            displacement_x=ux,
            displacement_y=uy,
            surface_plate=corner_plate if corner else node_plate,
            surface_level=corner_level if corner else node_level,
            captured_fraction=fraction(plate, corner),
            node_lattice=band,
        )

    plate = min(int(void_plate[0]), start)
    nodes = seed(np.zeros(z.shape), plate)
    if medium.local_grading:
        yield from _local_plates(medium, plan.ground, nodes, plate, start, summit,
                                 seed, make)  # fmt: skip
        return
    made = make(plate, nodes, np.zeros(z.shape), np.zeros(z.shape))
    yield made
    nodes = nodes * (1.0 - made.captured_fraction)
    while plate < start:
        corners, ux, uy = _climb(nodes, True, kappa)
        plate += 1
        made = make(plate, corners, ux, uy)
        yield made
        corners = corners * (1.0 - made.captured_fraction)

        nodes, ux, uy = _climb(corners, False, kappa)
        plate += 1
        nodes = seed(nodes, plate)
        made = make(plate, nodes, ux, uy)
        yield made
        nodes = nodes * (1.0 - made.captured_fraction)
    # the continuum rule's relief band: one plate a step on the node lattice
    while plate < summit:
        nodes, ux, uy, _ = continuum_step(nodes, kappa)
        plate += 1
        nodes = seed(nodes, plate)
        made = make(plate, nodes, ux, uy, band=True)
        yield made
        nodes = nodes * (1.0 - made.captured_fraction)


def _local_plates(medium, ground, nodes, plate, start, summit, seed, make):
    """Knothe's medium graded from the ground above, as the engine climbs it
    (:func:`~landlab_subsidence.engine.migration.local_climb`): on the node
    lattice from the deepest void, two plates a step below the band (the
    node-centred plates only) and one in it, each cell spreading by its own
    :meth:`~landlab_subsidence.engine.medium.Medium.spread_ratio`. The
    medium's own horizontal displacement is nil (:attr:`Medium.kappa`)."""
    nil = np.zeros(nodes.shape)
    while True:
        made = make(plate, nodes, nil, nil, band=True)
        yield made
        nodes = nodes * (1.0 - made.captured_fraction)
        if plate >= summit:
            return
        step = 2 if plate < start else 1
        nodes, _ = local_step(nodes, medium.spread_ratio(ground, plate, plate + step),
                              step)  # fmt: skip
        plate += step
        nodes = seed(nodes, plate)


def _climb(cells: np.ndarray, grow: bool, kappa: float):
    """Move cavity up one plate, with the flux-vector displacement above.

    The engine's own lattice operators, so that both march the same lattice.
    """
    above, below, pair_x = climb_up(cells, grow)
    return (above, *flux(below, pair_x, kappa))


def check_inputs(surface, thickness, roof_elevation):
    """The surface, thickness and roof as float arrays, checked for every cut.

    Examples
    --------
    >>> import numpy as np
    >>> check_inputs(np.zeros((2, 2)), np.ones((2, 2)), 1.0)
    Traceback (most recent call last):
    ...
    ValueError: roof_elevation lies above the surface where there is void, ...
    """
    surface = np.asarray(surface, dtype=float)
    if surface.ndim != 2:
        raise ValueError(f"surface must be 2-D, got shape {surface.shape}")
    thickness = np.asarray(thickness, dtype=float)
    if thickness.shape != surface.shape:
        raise ValueError(
            f"thickness must have the shape of the surface {surface.shape}, "
            f"got {thickness.shape}"
        )
    roof = np.asarray(roof_elevation, dtype=float)
    if roof.ndim and roof.shape != surface.shape:
        raise ValueError(
            f"roof_elevation must be a float or have the shape of the surface "
            f"{surface.shape}, got {roof.shape}"
        )
    roof = np.broadcast_to(roof, surface.shape)
    for array, name in (
        (surface, "surface"),
        (thickness, "thickness"),
        (roof, "roof_elevation"),
    ):
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name} has non-finite values (NaN or infinite)")
    if np.any(thickness < 0.0):
        raise ValueError(f"thickness must not be negative (min {thickness.min()})")
    above = (thickness > 0.0) & (roof > surface)
    if np.any(above):
        i, j = np.argwhere(above)[0]
        raise ValueError(
            f"roof_elevation lies above the surface where there is void, first at "
            f"row {i}, column {j} ({roof[i, j]} > {surface[i, j]})"
        )
    return surface, thickness, roof
