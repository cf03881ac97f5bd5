"""Sections through the medium inside the lattice: vertical planes and lines.

The engine returns only what reaches the land surface. The plates of
:mod:`landlab_subsidence.engine.plates` keep what it throws away: for every
plate and every cell, the cavity that passed through the cell, which is the
downward displacement of the medium there (paper, Fig. 8 and 9), and the
horizontal displacement the flux-vector rule gives it (paper, Sec. 3 and 5;
Fig. 11 and 14),

``u_x(E) = a / (8 b) * ((p_B + p_D) - (p_A + p_C))``

with A, B, C, D the four cells below E, B and D on its +x side, and ``p``
what they sent up. This module cuts through them: :func:`vertical_section`
cuts a vertical plane along a row or column of nodes, :func:`line_section`
along any straight line (paper, Fig. 22), each as an :class:`xarray.Dataset`
with coordinates in the grid's units.

It works on plain numpy arrays (row = y, column = x) and does not import
Landlab. It moves cavity with the engine's numpy lattice operators, so the
two march the same lattice; the tests hold them to the same surface numbers.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import xarray as xr
from scipy.interpolate import RegularGridInterpolator

from landlab_subsidence._checks import positive_number
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine.lattice import down_share
from landlab_subsidence.engine.lattice import gradient_displacement
from landlab_subsidence.engine.plates import Plate
from landlab_subsidence.engine.plates import check_inputs
from landlab_subsidence.engine.plates import medium_for
from landlab_subsidence.engine.plates import plates

__all__ = [
    "DISPLACEMENT_VARIABLES",
    "Plate",
    "line_section",
    "plates",
    "sample_line",
    "vertical_section",
]

#: Variables of a section Dataset that hold displacements (they scale with
#: the void's thickness).
DISPLACEMENT_VARIABLES = (
    "vertical_displacement",
    "horizontal_displacement",
    "transverse_displacement",
    "surface_subsidence",
    "surface_horizontal_displacement",
    "surface_transverse_displacement",
)

# A sample point this close (in cells) to a face between two cells takes the
# mean of both.
_FACE_TOLERANCE = 1.0e-9


def vertical_section(
    surface: np.ndarray,
    thickness: np.ndarray,
    roof_elevation: np.ndarray | float,
    cell_height: float | None = None,
    spacing: float | None = None,
    *,
    row: int | None = None,
    column: int | None = None,
    xy_of_lower_left: tuple[float, float] = (0.0, 0.0),
    units: str = "m",
    surface_rule: str | None = None,
    medium: Medium | None = None,
) -> xr.Dataset:
    """Displacement of the medium in every cell of a vertical section.

    The section is the vertical plane through a row (or a column) of nodes,
    from the deepest void's plate to the land surface (paper, Fig. 11 and 14).
    In node-centred plates its cells are centred on the nodes; in
    corner-centred plates they are centred half a cell to either side, and
    the plane runs along the face between two rows of them: the section holds
    the mean of the two (equal when the void is uniform across the section,
    so a void uniform in y gives the 2-D section of the paper exactly).

    Parameters
    ----------
    surface, thickness, roof_elevation, cell_height, spacing, xy_of_lower_left
        As for :func:`plates`.
    row, column : int
        The row (plane of constant y) or the column (constant x) of nodes;
        give exactly one.
    units : str, optional
        Length units of the coordinates and displacements.
    surface_rule : {"continuum", "nearest", "linear"}, optional
        As for :func:`plates`.
    medium : Medium, optional
        As for :func:`plates`.

    Returns
    -------
    xarray.Dataset
        Dims ``("z", "x")`` for a row, ``("z", "y")`` for a column. ``z`` is
        the elevation of each plate's centre (coordinate ``plate`` its
        index); the horizontal coordinate steps by half a cell, from half a
        cell before the first node to half a cell after the last, so that
        every cell centre of every plate is on it. Variables:

        - ``vertical_displacement``: cavity that passed through the cell, the
          downward displacement of the medium in it;
        - ``horizontal_displacement``: displacement along the section (x for
          a row, y for a column) by the flux-vector rule;
        - ``transverse_displacement``: the horizontal component across it;
        - ``surface_elevation`` (horizontal dim only): the land surface along
          the section (linear between nodes).

        NaN marks a position where a plate has no cell centre, and cells
        above the land surface (air). Cavity that stops in a cell above the
        land surface (where it drops by more than a plate between
        neighbours) lowers the surface below it and is not shown.

    Examples
    --------
    A unit cavity two plates down, uniform along y: the 2-D section of the
    paper's Fig. 8, a row of Pascal's triangle over ``2**k`` in each plate.

    >>> import numpy as np
    >>> void = np.zeros((5, 5))
    >>> void[:, 2] = 1.0
    >>> ds = vertical_section(np.zeros((5, 5)), void, -2.0, 1.0, row=2)
    >>> ds["vertical_displacement"].values * 4
    array([[nan,  0., nan,  0., nan,  4., nan,  0., nan,  0., nan],
           [ 0., nan,  0., nan,  2., nan,  2., nan,  0., nan,  0.],
           [nan,  0., nan,  1., nan,  2., nan,  1., nan,  0., nan]])
    >>> ds["horizontal_displacement"].sel(z=0.0).values[[3, 5, 7]] * 16
    array([ 2.,  0., -2.])
    """
    if (row is None) == (column is None):
        raise ValueError("give exactly one of row and column")
    surface, thickness, roof = check_inputs(surface, thickness, roof_elevation)
    if column is not None:
        # a column section is a row section of the transposed problem: the
        # lattice's rules are symmetric in x and y
        ds = vertical_section(
            surface.T,
            thickness.T,
            roof.T,
            cell_height,
            spacing,
            row=_index(column, surface.shape[1], "column"),
            xy_of_lower_left=tuple(xy_of_lower_left)[::-1],
            units=units,
            surface_rule=surface_rule,
            # x and y swap: so does a drift's direction
            medium=None
            if medium is None
            else dataclasses.replace(
                medium, propagation_direction=90.0 - medium.propagation_direction
            ),
        )
        ds = ds.rename({"x": "y"})
        ds["y"].attrs.update(long_name="y along the section")
        ds.attrs["section"] = f"column {column} (x = {ds.attrs['section_at']})"
        return ds

    row = _index(row, surface.shape[0], "row")
    n_cols = surface.shape[1]
    x0, y0 = (float(v) for v in xy_of_lower_left)
    medium = medium_for(surface, cell_height, spacing, surface_rule, medium)
    spacing_value = medium.spacing
    positions = x0 + (np.arange(2 * n_cols + 1) - 1) * 0.5 * spacing_value

    rows_out: list[tuple] = []
    halo = None
    for plate in plates(
        surface, thickness, roof, xy_of_lower_left=xy_of_lower_left, medium=medium
    ):
        if halo is None:
            halo = int(round((x0 - plate.x[0]) / spacing_value))
        if plate.corner_centred:
            cells = np.s_[row + halo : row + halo + 2, halo : halo + n_cols + 1]
            where = np.s_[0::2]
        else:
            cells = np.s_[row + halo : row + halo + 1, halo : halo + n_cols]
            where = np.s_[1::2]
        in_medium = plate.medium[cells]
        values = []
        for array in (plate.passed, plate.displacement_x, plate.displacement_y):
            full = np.full(positions.size, np.nan)
            full[where] = _mean_where(array[cells], in_medium, axis=0)
            values.append(full)
        rows_out.append((plate.index, plate.elevation, *values))

    index = np.array([r[0] for r in rows_out])
    elevation = np.array([r[1] for r in rows_out])
    stacks = [np.stack([r[k] for r in rows_out]) for k in (2, 3, 4)]
    line = surface[row]
    surface_line = np.empty(positions.size)
    surface_line[1::2] = line
    surface_line[2:-1:2] = 0.5 * (line[:-1] + line[1:])
    surface_line[0], surface_line[-1] = line[0], line[-1]

    dims = ("z", "x")
    ds = xr.Dataset(
        {
            "vertical_displacement": (dims, stacks[0], _var("vertical", units)),
            "horizontal_displacement": (dims, stacks[1], _var("along", units)),
            "transverse_displacement": (dims, stacks[2], _var("across", units)),
            "surface_elevation": (("x",), surface_line, _var("surface", units)),
        },
        coords={
            "z": ("z", elevation, _coord("elevation of the plate's centre", units)),
            "plate": ("z", index, {"long_name": "plate index (0 holds the top)"}),
            "x": ("x", positions, _coord("x along the section", units)),
        },
        attrs={
            "title": "finite-cell displacement of the medium in a vertical section",
            "section": f"row {row} (y = {y0 + row * spacing_value})",
            "section_at": y0 + row * spacing_value,
            "cell_height": medium.cell_height,
            "spacing": spacing_value,
        },
    )
    return ds


def line_section(
    surface: np.ndarray,
    thickness: np.ndarray,
    roof_elevation: np.ndarray | float,
    cell_height: float | None = None,
    spacing: float | None = None,
    *,
    start: tuple[float, float],
    end: tuple[float, float],
    num: int | None = None,
    xy_of_lower_left: tuple[float, float] = (0.0, 0.0),
    units: str = "m",
    surface_rule: str | None = None,
    medium: Medium | None = None,
) -> xr.Dataset:
    """Displacement of the medium and of the surface along a straight line.

    A vertical section under the line from ``start`` to ``end`` (paper,
    Fig. 22 shows the surface vectors along two such lines). At each sample
    point and plate the section holds the values of the cell that contains the
    point, the stepwise picture of the paper's Fig. 9; a point on the face
    between cells takes their mean. The ``surface_*`` variables are the land
    surface's own movement (what :func:`~landlab_subsidence.engine.propagate`
    gives at nodes), interpolated bilinearly between nodes.

    Parameters
    ----------
    surface, thickness, roof_elevation, cell_height, spacing, xy_of_lower_left
        As for :func:`plates`.
    start, end : tuple of float
        ``(x, y)`` of the ends of the line, inside the grid.
    num : int, optional
        Number of sample points, ends included; by default one every half
        cell.
    units : str, optional
        Length units of the coordinates and displacements.
    surface_rule : {"continuum", "nearest", "linear"}, optional
        As for :func:`plates`.
    medium : Medium, optional
        As for :func:`plates`. With a horizontal coefficient
        (:attr:`~landlab_subsidence.engine.Medium.horizontal_coefficient`)
        the surface moves sideways by ``U = b r grad(W)``, as the engine
        gives it; the medium inside keeps its flux-vector displacement.

    Returns
    -------
    xarray.Dataset
        Dims ``("z", "distance")``, coordinates ``z`` and ``plate`` as for
        :func:`vertical_section`, ``distance`` along the line and the ``x``
        and ``y`` of each point. Variables ``vertical_displacement``,
        ``horizontal_displacement`` (along the line, positive from ``start``
        to ``end``) and ``transverse_displacement`` (across it, positive to
        the left) in the medium, NaN in the air; ``surface_subsidence``,
        ``surface_horizontal_displacement``,
        ``surface_transverse_displacement`` and ``surface_elevation`` along
        the line.

    Examples
    --------
    >>> import numpy as np
    >>> void = np.zeros((7, 7))
    >>> void[3, 3] = 1.0
    >>> ds = line_section(np.zeros((7, 7)), void, -4.0, 1.0,
    ...                   start=(0.0, 3.0), end=(6.0, 3.0), num=7)
    >>> ds["surface_subsidence"].values * 256
    array([ 0.,  6., 24., 36., 24.,  6.,  0.])
    >>> ds["surface_horizontal_displacement"].values[1:3] * 256
    array([3., 6.])
    """
    surface, thickness, roof = check_inputs(surface, thickness, roof_elevation)
    medium = medium_for(surface, cell_height, spacing, surface_rule, medium)
    spacing_value = medium.spacing
    distance, x, y = _line(
        surface.shape, start, end, num, spacing_value, xy_of_lower_left
    )
    length = distance[-1]
    cos, sin = (end[0] - start[0]) / length, (end[1] - start[1]) / length

    n_rows, n_cols = surface.shape
    # what stops in each cell, summed over plates: (passed, ux, uy)
    node_caught = corner_caught = None
    band = False
    rows_out = []
    for plate in plates(
        surface, thickness, roof, xy_of_lower_left=xy_of_lower_left, medium=medium
    ):
        band = band or plate.node_lattice
        arrays = (plate.passed, plate.displacement_x, plate.displacement_y)
        cols = _containing(plate.x, x, spacing_value)
        rows = _containing(plate.y, y, spacing_value)
        values = [_sample_cells(a, plate.medium, rows, cols) for a in arrays]
        rows_out.append((plate.index, plate.elevation, *values))
        caught = plate.captured_fraction
        if plate.corner_centred:
            if corner_caught is None:
                corner_caught = np.zeros((3,) + plate.passed.shape)
            target = corner_caught
        else:
            if node_caught is None:
                node_caught = np.zeros((3,) + plate.passed.shape)
                halo = int(
                    round((float(xy_of_lower_left[0]) - plate.x[0]) / spacing_value)
                )
            target = node_caught
        for k, array in enumerate(arrays):
            target[k] += caught * array
    if corner_caught is not None:
        # a corner-centred cell shares what it captures among its four nodes
        node_caught = node_caught + np.stack([down_share(c) for c in corner_caught])
    if band:
        # over the continuum rule's relief band the surface moves as the
        # engine moves it (gradient_displacement)
        node_caught[1:] = gradient_displacement(node_caught[0], medium.kappa)
    at_nodes = node_caught[:, halo : halo + n_rows, halo : halo + n_cols]
    if medium.horizontal_coefficient is not None:
        # the surface's own movement under the coefficient is the engine's
        moved = propagate_at(
            surface, Voids.from_arrays(thickness, roof, surface.shape), medium
        )
        at_nodes = np.stack([at_nodes[0], moved.displacement_x, moved.displacement_y])

    index = np.array([r[0] for r in rows_out])
    elevation = np.array([r[1] for r in rows_out])
    w, ux, uy = (np.stack([r[k] for r in rows_out]) for k in (2, 3, 4))
    points = np.column_stack([y, x])
    grid_axes = _axes(surface.shape, spacing_value, xy_of_lower_left)
    sw, sux, suy, sz = (
        RegularGridInterpolator(grid_axes, a)(points) for a in (*at_nodes, surface)
    )
    dims = ("z", "distance")
    return xr.Dataset(
        {
            "vertical_displacement": (dims, w, _var("vertical", units)),
            "horizontal_displacement": (
                dims,
                ux * cos + uy * sin,
                _var("along", units),
            ),
            "transverse_displacement": (
                dims,
                uy * cos - ux * sin,
                _var("across", units),
            ),
            "surface_subsidence": (("distance",), sw, _var("subsidence", units)),
            "surface_horizontal_displacement": (
                ("distance",),
                sux * cos + suy * sin,
                _var("surface along", units),
            ),
            "surface_transverse_displacement": (
                ("distance",),
                suy * cos - sux * sin,
                _var("surface across", units),
            ),
            "surface_elevation": (("distance",), sz, _var("surface", units)),
        },
        coords={
            "z": ("z", elevation, _coord("elevation of the plate's centre", units)),
            "plate": ("z", index, {"long_name": "plate index (0 holds the top)"}),
            "distance": (
                "distance",
                distance,
                _coord("distance along the line", units),
            ),
            "x": ("distance", x, _coord("x of the point", units)),
            "y": ("distance", y, _coord("y of the point", units)),
        },
        attrs={
            "title": "finite-cell displacement of the medium along a line",
            "start": np.asarray(start, dtype=float),
            "end": np.asarray(end, dtype=float),
            "cell_height": medium.cell_height,
            "spacing": spacing_value,
        },
    )


def sample_line(
    values: np.ndarray,
    start: tuple[float, float],
    end: tuple[float, float],
    num: int | None = None,
    spacing: float = 1.0,
    xy_of_lower_left: tuple[float, float] = (0.0, 0.0),
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Sample values at nodes along a straight line, bilinearly.

    Parameters
    ----------
    values : ndarray of float, shape (n_rows, n_cols)
        Values at nodes.
    start, end : tuple of float
        ``(x, y)`` of the ends of the line, inside the grid.
    num : int, optional
        Number of sample points, ends included; by default one every half
        node spacing.
    spacing, xy_of_lower_left
        Node spacing and the coordinates of node (0, 0).

    Returns
    -------
    distance, x, y, sampled : ndarray of float
        Distance along the line, coordinates and values of the points.

    Examples
    --------
    >>> import numpy as np
    >>> values = np.arange(12.0).reshape(3, 4)
    >>> d, x, y, v = sample_line(values, (0.0, 1.0), (3.0, 1.0), num=4)
    >>> v
    array([4., 5., 6., 7.])
    >>> sample_line(values, (0.0, 0.0), (1.0, 1.0), num=2)[3]
    array([0., 5.])
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 2:
        raise ValueError(f"values must be 2-D, got shape {values.shape}")
    spacing = positive_number(spacing, "spacing")
    distance, x, y = _line(values.shape, start, end, num, spacing, xy_of_lower_left)
    axes = _axes(values.shape, spacing, xy_of_lower_left)
    sampled = RegularGridInterpolator(axes, values)(np.column_stack([y, x]))
    return distance, x, y, sampled


# --------------------------------------------------------------------------


def _mean_where(values, mask, axis):
    count = mask.sum(axis=axis)
    total = np.where(mask, values, 0.0).sum(axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def _containing(centres, points, spacing):
    """Index pairs and weights of the cells (of ``centres``) holding points."""
    s = (points - centres[0]) / spacing
    low = np.floor(s)
    on_face = np.abs(s - low - 0.5) <= _FACE_TOLERANCE
    nearest = np.floor(s + 0.5)
    first = np.where(on_face, low, nearest).astype(np.int64)
    second = np.where(on_face, low + 1, nearest).astype(np.int64)
    return first, second


def _sample_cells(array, medium, rows, cols):
    total = np.zeros(rows[0].size)
    count = np.zeros(rows[0].size)
    for r in rows:
        for c in cols:
            inside = medium[r, c]
            total += np.where(inside, array[r, c], 0.0)
            count += inside
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1.0), np.nan)


def _axes(shape, spacing, xy_of_lower_left):
    x0, y0 = (float(v) for v in xy_of_lower_left)
    return (y0 + np.arange(shape[0]) * spacing, x0 + np.arange(shape[1]) * spacing)


def _line(shape, start, end, num, spacing, xy_of_lower_left):
    start = _point(start, "start")
    end = _point(end, "end")
    y_axis, x_axis = _axes(shape, spacing, xy_of_lower_left)
    for point, name in ((start, "start"), (end, "end")):
        if not (
            x_axis[0] <= point[0] <= x_axis[-1] and y_axis[0] <= point[1] <= y_axis[-1]
        ):
            raise ValueError(
                f"{name} {tuple(point)} lies outside the grid "
                f"(x {x_axis[0]}..{x_axis[-1]}, y {y_axis[0]}..{y_axis[-1]})"
            )
    length = math.hypot(end[0] - start[0], end[1] - start[1])
    if length == 0.0:
        raise ValueError("start and end must differ")
    if num is None:
        num = int(math.floor(length / (0.5 * spacing) + 1e-9)) + 1
    if isinstance(num, bool) or int(num) != num or num < 2:
        raise ValueError(f"num must be an integer of at least 2, got {num!r}")
    s = np.linspace(0.0, 1.0, int(num))
    return (
        s * length,
        start[0] + s * (end[0] - start[0]),
        start[1] + s * (end[1] - start[1]),
    )


def _point(value, name):
    try:
        point = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(
            f"{name} must be a pair (x, y) of numbers, got {value!r}"
        ) from None
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise ValueError(
            f"{name} must be a pair (x, y) of finite numbers, got {value!r}"
        )
    return point


def _index(value, size, name):
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if not 0 <= value < size:
        raise ValueError(f"{name} must lie in [0, {size}), got {value}")
    return int(value)


_LONG_NAMES = {
    "vertical": (
        "downward displacement of the medium (cavity that passed through the cell)"
    ),
    "along": (
        "horizontal displacement of the medium along the section (flux-vector rule)"
    ),
    "across": "horizontal displacement of the medium across the section",
    "surface": "elevation of the land surface",
    "subsidence": "subsidence of the land surface (positive down)",
    "surface along": "horizontal displacement of the land surface along the line",
    "surface across": "horizontal displacement of the land surface across the line",
}


def _var(kind, units):
    return {"units": units, "long_name": _LONG_NAMES[kind]}


def _coord(long_name, units):
    return {"units": units, "long_name": long_name}
