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
no void, as in the engine. The plates are anchored at the highest node of the
whole surface and, under the ``"continuum"`` rule, the relief band of every
chunk starts where the whole grid's does (the lowest cell of the window all
the voids reach: one pass over the arrays finds it), so every chunk climbs
as the whole grid would and the chunked result is the in-memory one to
round-off under every rule, on any ground.
"""

from __future__ import annotations

import math

import dask
import dask.array as da
import numpy as np
import xarray as xr

from landlab_subsidence.engine import check_surface_rule
from landlab_subsidence.engine import plate_index
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine import reach
from landlab_subsidence.engine import void_plates
from landlab_subsidence.engine.lattice import cell_mean_levels
from landlab_subsidence.engine.lattice import relief_band

__all__ = ["VARIABLES", "chunked_propagate", "halo_width"]

#: The variables of :func:`chunked_propagate`'s Dataset.
VARIABLES = ("subsidence", "displacement_x", "displacement_y")


def halo_width(
    deepest_roof: float, top: float, cell_height: float, band_plates: int = 0
) -> int:
    """Cells around a chunk that hold every void and surface it depends on.

    The reach of the deepest void's migrations (a void in a corner-centred
    plate starts one plate lower), and two more cells: one for the engine's
    own window, one for the ring of nodes the surface's cell means need.
    ``band_plates`` plates of the ``"continuum"`` rule's relief band spread
    as far as that many more plates of the lattice, and widen it so.

    Examples
    --------
    >>> halo_width(-40.0, 0.0, 1.0)  # 40 plates, 40 migrations: 20 cells
    22
    >>> halo_width(-4.0, 0.0, 1.0)
    4
    """
    plates = -int(plate_index(np.array([deepest_roof]), top, cell_height)[0])
    plates = max(plates, 0) + plates % 2
    return reach(plates + int(band_plates)) + 2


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
    cell_height: float,
    spacing: float = 1.0,
    surface_rule: str = "continuum",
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
        As for :func:`~landlab_subsidence.engine.propagate`.

    Returns
    -------
    xarray.Dataset
        Lazy ``subsidence``, ``displacement_x`` and ``displacement_y`` (dims
        ``y``, ``x``, chunked as ``surface``), and the halo it used as the
        attribute ``halo``. Reading the top and the deepest roof takes one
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
    if not cell_height > 0:
        raise ValueError(f"cell_height must be positive, got {cell_height!r}")
    if not spacing > 0:
        raise ValueError(f"spacing must be positive, got {spacing!r}")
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
    top, deepest, lowest, rows_any, cols_any = dask.compute(
        z.max(),
        da.where(occupied, roof, np.inf).min(),
        # the deepest plate a void starts from is that of its roof or, if
        # lower, of the land surface over it (void_plates, which is monotone)
        da.where(occupied, da.minimum(roof, z), np.inf).min(),
        occupied.any(axis=1),
        occupied.any(axis=0),
    )
    top = float(top)
    deepest = float(deepest)
    band_start = None
    if rule == "continuum" and math.isfinite(deepest):
        plate = void_plates(np.array([lowest]), np.array([lowest]), top, cell_height)
        band_start = _whole_band_start(
            z, rows_any, cols_any, int(plate[0][0]), top, float(cell_height)
        )
    # the band ends at or below plate 2, half a plate above the highest level
    band_plates = 0 if band_start is None else 2 - band_start
    halo = (
        halo_width(deepest, top, cell_height, band_plates)
        if math.isfinite(deepest)
        else 1
    )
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
        top=top,
        cell_height=float(cell_height),
        spacing=float(spacing),
        rule=rule,
        band_start=band_start,
        new_axis=0,
        chunks=((3,), *z.chunks),
        dtype=float,
        meta=np.empty((0, 0, 0)),
    )
    variables = {name: (("y", "x"), moved[k]) for k, name in enumerate(VARIABLES)}
    ds = xr.Dataset(variables)
    if coords is not None:
        ds = ds.assign_coords(
            {k: v for k, v in coords.items() if set(v.dims) <= {"y", "x"}}
        )
    ds.attrs = {
        "halo": halo,
        "cell_height": float(cell_height),
        "spacing": float(spacing),
        "surface_rule": rule,
        "top": top,
    }
    return ds


def _whole_band_start(z, rows_any, cols_any, deepest, top, cell_height):
    """Where the engine would start the relief band for the whole grid at once.

    The window all the voids reach (:func:`~landlab_subsidence.engine.lattice.window`:
    their bounding box, the rows and columns ``rows_any`` and ``cols_any``
    mark, widened by the reach of the ``deepest`` void plate) and the lowest
    cell mean over it (:func:`~landlab_subsidence.engine.lattice.cell_mean_levels`,
    the surface continuing beyond the grid at its edge). None where that
    window is flat: there the engine climbs the lattice alone.
    """
    rows, cols = np.flatnonzero(rows_any), np.flatnonzero(cols_any)
    n_rows, n_cols = z.shape
    padded = da.pad(z, 2, mode="edge")
    band_plates = 0
    while True:
        halo = reach(band_plates - int(deepest)) + 1
        # the window's nodes and their ring, as the engine pads them: beyond
        # the grid every row (column) repeats the edge, so one extra of each
        # stands for all
        r0, r1 = rows.min() - halo, rows.max() + halo
        c0, c1 = cols.min() - halo, cols.max() + halo
        rs = slice(max(r0 - 1, -2) + 2, min(r1 + 1, n_rows + 1) + 3)
        cs = slice(max(c0 - 1, -2) + 2, min(c1 + 1, n_cols + 1) + 3)
        ring = padded[rs, cs]
        level = cell_mean_levels(ring, top, cell_height)
        low, high, lowest, highest = dask.compute(
            ring.min(), ring.max(), level.min(), level.max()
        )
        if low == high and band_plates == 0:
            return None
        # the engine widens its window by the band's plates, which may
        # reach lower ground (migration._band_window)
        start, summit = relief_band(np.array([[lowest, highest]]), [deepest])
        if summit - start == band_plates:
            return start
        band_plates = summit - start


def _block(z, thickness, roof, halo, top, cell_height, spacing, rule, band_start):
    """One widened chunk through the engine; its interior back."""
    inner = np.s_[halo:-halo, halo:-halo]
    out = np.zeros((3, z.shape[0] - 2 * halo, z.shape[1] - 2 * halo))
    nodes = np.flatnonzero(thickness)
    if nodes.size == 0:
        return out
    moved = propagate_at(
        z,
        nodes,
        roof.reshape(-1)[nodes],
        thickness.reshape(-1)[nodes],
        cell_height,
        spacing,
        crop=False,
        top=top,
        surface_rule=rule,
        band_start=band_start,
    )
    out[0] = moved.subsidence[inner]
    out[1] = moved.displacement_x[inner]
    out[2] = moved.displacement_y[inner]
    return out
