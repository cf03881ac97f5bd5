"""Subsidence of grids too large for one process, chunk by chunk on Dask.

:func:`chunked_propagate` is :func:`~landlab_subsidence.engine.propagate` for
a void field and a land surface held as chunked :mod:`dask.array` arrays (or
xarray DataArrays backed by them). Each chunk is computed by the engine on
the chunk widened by a halo as wide as the void's reach (the cells beyond
which less than :data:`~landlab_subsidence.engine.TAIL_MASS` of the deepest
void goes, plus the ring the surface's cell means need), so every node of the
chunk receives what every void that can reach it sends, over the surface
those voids' cavity crosses. The result is a lazy Dataset; writing it
(``to_zarr``, ``to_netcdf``) computes it chunk by chunk, and no process holds
more than a few widened chunks.

Beyond the grid the surface continues at its nearest edge node and there is
no void, as in the engine. Every chunk is computed in the medium of the whole
surface (:class:`~landlab_subsidence.engine.Medium`: the plates anchored at
its highest node and, under the ``"continuum"`` rule, the relief band started
under its lowest cell; one pass over the arrays finds both, two in Knothe's
graded medium), so every chunk climbs as the whole grid would and the chunked
result is the in-memory one to round-off under every rule, on any ground.
"""

from __future__ import annotations

import dataclasses
import math

import dask
import dask.array as da
import numpy as np
import xarray as xr
from dask.array.overlap import ensure_minimum_chunksize

from landlab_subsidence._checks import positive_number
from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import check_surface_rule
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine import reach
from landlab_subsidence.engine.lattice import GRADIENT_MARGIN
from landlab_subsidence.engine.lattice import cell_mean_levels

__all__ = ["VARIABLES", "chunked_propagate", "halo_width"]

#: The variables of :func:`chunked_propagate`'s Dataset.
VARIABLES = ("subsidence", "displacement_x", "displacement_y")


def halo_width(
    deepest_roof: float, top: float, cell_height: float, band_start: int | None = None
) -> int:
    """Cells around a chunk that hold every void and surface it depends on.

    The reach of the deepest void's climb (a void between the node-centred
    plates has a share in the one below it): the lattice's plates up to
    ``band_start`` and, under the ``"continuum"`` rule, the relief band's
    from there to plate 2, at or above which every cell has captured
    everything (:func:`~landlab_subsidence.engine.reach`), and then the
    reach of its displacement's gradient
    (:data:`~landlab_subsidence.engine.lattice.GRADIENT_MARGIN`); and two
    more cells: one for the engine's own window, one for the ring of nodes
    the surface's cell means need.

    Examples
    --------
    >>> halo_width(-40.0, 0.0, 1.0)  # 40 plates, 40 migrations: 20 cells
    22
    >>> halo_width(-4.0, 0.0, 1.0)
    4
    >>> halo_width(-40.0, 0.0, 1.0, band_start=-10) > 22 + 26
    True
    """
    p = (float(deepest_roof) - float(top)) / float(cell_height)
    deepest = min(2 * math.floor(p / 2.0), 0)
    if band_start is None:
        return reach(-deepest) + 2
    lattice = max(band_start - deepest, 0)
    band = reach(lattice, band=2 - max(band_start, deepest))
    # the band's surface moves by grad(w), which depends on w this much further
    return band + GRADIENT_MARGIN + 2


def _as_dask(name, value, like=None):
    if isinstance(value, xr.DataArray):
        value = value.data
    if isinstance(value, da.Array):
        return value
    array = np.asarray(value, dtype=float)
    if like is None:
        raise TypeError(f"{name} must be a dask array or a DataArray backed by one")
    if array.ndim == 0:
        return da.full(like.shape, float(array), chunks=like.chunks)
    if array.shape != like.shape:
        raise ValueError(
            f"{name} must have the shape of the surface {like.shape}, got "
            f"{array.shape}"
        )
    return da.from_array(array, chunks=like.chunks)


def chunked_propagate(
    surface,
    thickness,
    roof_elevation,
    cell_height: float | None,
    spacing: float = 1.0,
    surface_rule: str = "continuum",
    horizontal_coefficient: float | None = None,
    propagation_angle: float = 90.0,
    propagation_direction: float = 0.0,
    tan_beta: float | None = None,
    slope_slip_coefficient: float | None = None,
) -> xr.Dataset:
    """Propagate a chunked void field to the land surface, chunk by chunk.

    Parameters
    ----------
    surface : dask.array.Array or xarray.DataArray, shape (n_rows, n_cols)
        Elevation of the land surface at nodes (row = y, column = x), chunked;
        a DataArray's coordinates are kept.
    thickness : dask.array.Array, xarray.DataArray or array_like
        Thickness of the void at nodes (zero where there is none), chunked
        like ``surface`` (it is rechunked to it otherwise).
    roof_elevation : float, dask.array.Array, xarray.DataArray or array_like
        Elevation of the void's roof at nodes.
    cell_height, spacing, surface_rule
        As for :func:`~landlab_subsidence.engine.propagate` (``cell_height``
        None with ``tan_beta``).
    horizontal_coefficient, propagation_angle, propagation_direction, tan_beta
        As for :class:`~landlab_subsidence.engine.Medium`: the halo widens
        by the gradient's reach and by the drift, and under ``tan_beta``
        counts the plates the deepest void climbs in the graded medium.
    slope_slip_coefficient
        As for :class:`~landlab_subsidence.engine.Medium` (local: the halo
        holds the slope's ring of nodes).

    Returns
    -------
    xarray.Dataset
        Lazy ``subsidence``, ``displacement_x`` and ``displacement_y`` (dims
        ``y``, ``x``, chunked as ``surface``, or wider where a chunk is
        thinner than the halo), and the halo it used as the attribute
        ``halo``. Reading the top and the deepest roof takes one
        pass over the inputs when it is called; the rest is computed when
        the Dataset is.

    Examples
    --------
    >>> import dask.array as da
    >>> import numpy as np
    >>> from landlab_subsidence.engine import propagate
    >>> z = np.zeros((60, 60))
    >>> void = np.zeros((60, 60))
    >>> void[25:35, 20:40] = 1.0
    >>> ds = chunked_propagate(da.from_array(z, chunks=20), void, -12.0, 1.0)
    >>> ds["subsidence"].data.chunksize, ds.attrs["halo"]
    ((20, 20), 8)
    >>> whole = propagate(z, void, -12.0, 1.0).subsidence
    >>> bool(np.allclose(ds["subsidence"].values, whole, rtol=0, atol=1e-15))
    True
    """
    rule = check_surface_rule(surface_rule)
    if tan_beta is None:
        cell_height = positive_number(cell_height, "cell_height")
    elif cell_height is not None:
        raise ValueError(
            "give either cell_height or tan_beta, not both (tan_beta grades "
            f"the plates by depth), got cell_height={cell_height!r}"
        )
    spacing = positive_number(spacing, "spacing")
    coords = surface.coords if isinstance(surface, xr.DataArray) else None
    z = _as_dask("surface", surface).astype(float)
    if z.ndim != 2:
        raise ValueError(f"surface must be 2-D, got shape {z.shape}")
    t = _as_dask("thickness", thickness, like=z).astype(float)
    roof = _as_dask("roof_elevation", roof_elevation, like=z).astype(float)
    for name, array in (("thickness", t), ("roof_elevation", roof)):
        if array.shape != z.shape:
            raise ValueError(
                f"{name} must have the shape of the surface {z.shape}, got "
                f"{array.shape}"
            )
    t = t.rechunk(z.chunks)
    roof = roof.rechunk(z.chunks)

    occupied = t != 0
    # the medium over the whole surface (Medium.over, in one pass): its top,
    # and under the continuum rule the lowest cell mean of the surface and
    # of its continuation beyond the edges, where the band starts
    padded = da.pad(z, 2, mode="edge")
    top, low, lowest, deepest = dask.compute(
        z.max(),
        z.min(),
        cell_mean_levels(padded, 0.0, 1.0).min() if tan_beta is None else None,
        # the deepest void is where its roof or, if lower, the land surface
        # over it lies (Medium.shares)
        da.where(occupied, da.minimum(roof, z), np.inf).min(),
    )
    top, deepest = float(top), float(deepest)
    medium = Medium(
        cell_height, spacing, rule, top,
        horizontal_coefficient=horizontal_coefficient,
        propagation_angle=propagation_angle,
        propagation_direction=propagation_direction,
        tan_beta=tan_beta,
        slope_slip_coefficient=slope_slip_coefficient,
    )  # fmt: skip
    if rule == "continuum" and low != top:
        if tan_beta is not None:
            # graded plates: the cell means are taken in plate-index space,
            # which needs the top, so a second pass
            index = padded.map_blocks(medium.index_elevation, dtype=float)
            lowest = cell_mean_levels(index, top, 1.0).min().compute()
        else:
            lowest = (float(lowest) - top) / medium.cell_height
        medium = dataclasses.replace(
            medium, band_start=Medium.band_start_for(float(lowest))
        )
    band_start = medium.band_start
    halo = (
        halo_width(
            float(medium.index_elevation(deepest)), top, medium.cell_height, band_start
        )
        if math.isfinite(deepest)
        else 1
    )
    if math.isfinite(deepest):
        if horizontal_coefficient is not None and band_start is None:
            # U = b r grad(W) reaches beyond W (gradient_displacement)
            halo += GRADIENT_MARGIN
        if medium.propagation_angle != 90.0:
            # a trough lies up to H cot(theta) from its void
            drift = (top - deepest) / math.tan(math.radians(medium.propagation_angle))
            halo += math.ceil(drift / spacing) + 1
    if halo >= min(z.shape):
        # a grid no wider than the halo is one chunk, computed at once
        return _at_once(z, t, roof, medium, coords)
    if min(min(c) for c in z.chunks) < halo:
        # a chunk's halo comes from its neighbours alone: no chunk thinner
        z = z.rechunk(tuple(ensure_minimum_chunksize(halo, c) for c in z.chunks))
        t = t.rechunk(z.chunks)
        roof = roof.rechunk(z.chunks)
    depth = {0: halo, 1: halo}
    # beyond the grid: the surface continues at its edge, and there is no void
    z_wide = da.overlap.overlap(z, depth, boundary="nearest")
    t_wide = da.overlap.overlap(t, depth, boundary=0.0)
    roof_wide = da.overlap.overlap(roof, depth, boundary="nearest")
    moved = da.map_blocks(
        _block,
        z_wide,
        t_wide,
        roof_wide,
        halo=halo,
        # the medium's fields, not the dataclass, which dask would unpack
        medium=dataclasses.astuple(medium),
        new_axis=0,
        chunks=((3,), *z.chunks),
        dtype=float,
        meta=np.empty((0, 0, 0)),
    )
    variables = {name: (("y", "x"), moved[k]) for k, name in enumerate(VARIABLES)}
    return _finish(xr.Dataset(variables), coords, halo, medium)


# the variables' CF attributes, so that to_netcdf writes a CF-clean file (the
# conventions are io.cf.CONVENTIONS, a layer above: tests/io/test_cf_files.py)
CONVENTIONS = "CF-1.8"
_ATTRS = {
    "subsidence": {"long_name": "subsidence of the land surface", "units": "m"},
    "displacement_x": {
        "long_name": "horizontal displacement of the land surface along x",
        "units": "m",
    },
    "displacement_y": {
        "long_name": "horizontal displacement of the land surface along y",
        "units": "m",
    },
}


def _finish(ds, coords, halo, medium):
    """The Dataset with the surface's coordinates and the medium's attributes."""
    if coords is not None:
        ds = ds.assign_coords(
            {k: v for k, v in coords.items() if set(v.dims) <= {"y", "x"}}
        )
    for name, attrs in _ATTRS.items():
        ds[name].attrs = dict(attrs)
    ds.attrs = {
        "Conventions": CONVENTIONS,
        "halo": halo,
        "cell_height": medium.cell_height,
        "spacing": medium.spacing,
        "surface_rule": medium.surface_rule,
        "top": medium.top,
    }
    if medium.tan_beta is not None:
        ds.attrs["tan_beta"] = medium.tan_beta
    return ds


def _at_once(z, thickness, roof, medium, coords):
    """The whole grid through the engine, as a Dataset chunked like ``z``."""
    z_now, t_now, roof_now = dask.compute(z, thickness, roof)
    nodes = np.flatnonzero(t_now)
    voids = Voids(nodes, roof_now.reshape(-1)[nodes], t_now.reshape(-1)[nodes])
    moved = propagate_at(z_now, voids, medium)
    parts = (moved.subsidence, moved.displacement_x, moved.displacement_y)
    ds = xr.Dataset(
        {
            name: (("y", "x"), da.from_array(part, chunks=z.chunks))
            for name, part in zip(VARIABLES, parts, strict=True)
        }
    )
    return _finish(ds, coords, 0, medium)


def _block(z, thickness, roof, halo, medium):
    """One widened chunk through the engine, in the whole grid's medium."""
    inner = np.s_[halo:-halo, halo:-halo]
    out = np.zeros((3, z.shape[0] - 2 * halo, z.shape[1] - 2 * halo))
    nodes = np.flatnonzero(thickness)
    if nodes.size == 0:
        return out
    voids = Voids(nodes, roof.reshape(-1)[nodes], thickness.reshape(-1)[nodes])
    moved = propagate_at(z, voids, Medium(*medium))
    out[0] = moved.subsidence[inner]
    out[1] = moved.displacement_x[inner]
    out[2] = moved.displacement_y[inner]
    return out
