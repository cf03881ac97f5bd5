"""Rasters in and out: DEMs read through rioxarray (GDAL), maps written as GeoTIFFs.

:func:`read_raster` reads one band of any raster GDAL reads (GeoTIFF, ESRI
ASCII, NetCDF...) with its CRS and its no-data cells as NaN;
:func:`reproject` resamples it to another CRS on the square cells the
lattice needs; :func:`raster_to_grid` turns it into a Landlab
:class:`~landlab.RasterModelGrid` and the values at its nodes (a raster's
rows run north-down, a Landlab grid's south-up: the rows are flipped), and
:func:`grid_to_raster` and :func:`write_geotiff` go back. A raster's cells
are the grid's nodes: a cell's centre is a node.
"""

from __future__ import annotations

import math
import os
import pathlib
import warnings
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # a check of a scenario runs without Landlab
    import xarray as xr
    from landlab import RasterModelGrid

from landlab_subsidence._checks import RasterShape
from landlab_subsidence.io.cf import field_attrs

__all__ = [
    "dem_crs",
    "grid_to_raster",
    "nodata_as_nan",
    "open_raster",
    "open_zarr_dem",
    "raster_to_grid",
    "read_raster",
    "reproject",
    "reprojected_shape",
    "square_spacing",
    "write_geotiff",
]


def _xarray():
    """xarray, rioxarray's ``.rio`` accessor registered: imported when first
    needed (an ESRI ASCII DEM's check needs neither, and rioxarray brings
    Dask, a second of a check's start).

    Examples
    --------
    >>> _xarray().DataArray([[1.0]], dims=("y", "x")).rio.crs is None
    True
    """
    import rioxarray  # noqa: F401 (it registers the .rio accessor of xarray)
    import xarray

    return xarray


def dem_crs(kind: str, path: str | os.PathLike, variable: str | None = None):
    r"""The CRS a DEM file declares, read without its values; None if none.

    ``kind`` as a scenario's ``[topography] kind``: ``"raster"`` (GDAL's
    georeferencing), ``"esri_ascii"`` (the ``.prj`` beside it, as GIS
    software writes one), ``"netcdf"`` and ``"zarr"`` (the CF grid mapping
    of ``variable``).

    Returns
    -------
    pyproj.CRS or None

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "dem.asc").write_text("ncols 1\nnrows 1\nxllcorner 0\n"
    ...     "yllcorner 0\ncellsize 1\n0\n")
    >>> dem_crs("esri_ascii", folder / "dem.asc") is None
    True
    >>> _ = (folder / "dem.prj").write_text("EPSG:32613")
    >>> dem_crs("esri_ascii", folder / "dem.asc").to_epsg()
    32613
    """
    from pyproj import CRS

    path = pathlib.Path(path)
    if kind == "raster":
        import rasterio

        with rasterio.open(path) as source:
            crs = source.crs
        return None if crs is None else CRS.from_user_input(crs)
    if kind == "esri_ascii":
        from landlab_subsidence._checks import regular_file

        prj = path.with_suffix(".prj")
        regular_file(prj, "the .prj file")
        return CRS.from_user_input(prj.read_text()) if prj.exists() else None
    if kind in ("netcdf", "zarr"):
        xr = _xarray()
        opener = xr.open_zarr if kind == "zarr" else xr.open_dataset
        with opener(path, decode_coords="all") as ds:
            crs = ds[variable].rio.crs
        return None if crs is None else CRS.from_user_input(crs)
    raise ValueError(
        f"kind must be 'raster', 'esri_ascii', 'netcdf' or 'zarr', got {kind!r}"
    )


def nodata_as_nan(values, nodata, label: str) -> np.ndarray:
    """A raster's values as floats, NaN where they hold ``nodata``.

    NaN or infinite values that are not the file's no-data value are no
    data too (there is no land surface at infinity), but a file that holds
    them says nothing of it: a :class:`UserWarning` counts them. Complex
    values are refused (a real part alone is no elevation).

    Parameters
    ----------
    values : array_like
    nodata : float or None
        The file's no-data value (None if it tags none).
    label : str
        The file, for the messages.

    Raises
    ------
    ValueError
        If the values are complex or not numbers.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     out = nodata_as_nan([1.0, -9999.0, np.inf], -9999.0, "dem.asc")
    >>> out
    array([ 1., nan, nan])
    >>> print(caught[0].message)  # doctest: +NORMALIZE_WHITESPACE
    dem.asc: 1 cell(s) hold NaN or infinity, not the file's no-data value
    (-9999); they are taken as no data
    >>> nodata_as_nan(np.array([1 + 2j]), None, "dem.nc")
    Traceback (most recent call last):
    ...
    ValueError: dem.nc holds complex numbers (complex128), not elevations
    """
    values = np.asarray(values)
    if np.iscomplexobj(values):
        raise ValueError(
            f"{label} holds complex numbers ({values.dtype}), not elevations"
        )
    if values.dtype.names is not None:  # netCDF's complex numbers: fields r, i
        fields = ", ".join(values.dtype.names)
        raise ValueError(
            f"{label} holds complex numbers or records (fields {fields}), not "
            "elevations"
        )
    if not (np.issubdtype(values.dtype, np.number) or values.dtype == bool):
        raise ValueError(f"{label} holds {values.dtype} values, not numbers")
    values = values.astype(float)  # a copy
    tagged = np.zeros(values.shape, dtype=bool)
    if nodata is not None:
        nodata = float(nodata)
        tagged = np.isnan(values) if math.isnan(nodata) else values == nodata
    untagged = ~np.isfinite(values) & ~tagged
    if untagged.any():
        tag = (
            "and the file tags no no-data value"
            if nodata is None
            else f"not the file's no-data value ({nodata:g})"
        )
        warnings.warn(
            f"{label}: {np.count_nonzero(untagged)} cell(s) hold NaN or infinity, "
            f"{tag}; they are taken as no data",
            UserWarning,
            stacklevel=3,
        )
    values[tagged | untagged] = np.nan
    return values


def read_raster(path: str | os.PathLike, band: int = 1) -> xr.DataArray:
    """One band of a raster file, with its CRS, no-data cells as NaN.

    :func:`open_raster` (its parameters, result and errors), read into
    memory; a file's NaN or infinite cells that its no-data value does not
    tag are counted in a warning (:func:`nodata_as_nan`).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "dem.tif"
    >>> write_geotiff(path, grid, grid.y_of_node, crs="EPSG:32613")
    >>> dem = read_raster(path)
    >>> dem.values[:, 0]  # north first
    array([20., 10.,  0.])
    >>> dem.rio.crs.to_epsg()
    32613
    """
    _xarray()  # (the .rio accessor)
    from landlab_subsidence._checks import regular_file

    regular_file(path, "raster")
    opened = _open_band(path, int(band), None, masked=False)
    loaded = opened.load()
    nodata = opened.rio.nodata
    opened.close()
    values = nodata_as_nan(loaded.values, nodata, os.path.basename(os.fspath(path)))
    return loaded.copy(data=values).rio.write_nodata(np.nan, encoded=True)


def open_raster(
    path: str | os.PathLike, band: int = 1, chunks: int | None = None
) -> xr.DataArray:
    """One band of a raster file, lazily: read by chunk when computed.

    Parameters
    ----------
    path : path
        Any raster GDAL reads.
    band : int
        The band to read, from 1.
    chunks : int, optional
        Rows and columns of a chunk (a Dask array, each chunk read from the
        file by its own task); None: read on access, as one piece.

    Returns
    -------
    xarray.DataArray
        Dims ``("y", "x")`` as the file has them (coordinates at the cells'
        centres), float, NaN where the file has no data; ``.rio.crs`` is the
        file's CRS (None if it has none).

    Raises
    ------
    ValueError
        If the file is not a regular file (a FIFO, a device, a folder), has
        no such band, holds several variables or complex values, or its
        cells are rotated or sheared (its affine transform's rotation/shear
        terms ``b`` and ``d`` are not zero): the lattice needs north-up
        cells, and such a raster would otherwise be read as 1 m cells at
        (0, 0). Warp it north-up first (``gdalwarp``).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((30, 40), xy_spacing=10.0)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "dem.tif"
    >>> write_geotiff(path, grid, grid.y_of_node, crs="EPSG:32613")
    >>> dem = open_raster(path, chunks=16)
    >>> dem.data.chunks
    ((16, 14), (16, 16, 8))
    >>> float(dem[0, 0])
    290.0
    """
    from landlab_subsidence._checks import regular_file

    band = int(band)
    regular_file(path, "raster")
    return _open_band(path, band, chunks, masked=True)


def _open_band(path, band, chunks, masked):
    """:func:`open_raster`'s band (masked by the file's no-data tag, its
    untagged NaN and infinities too) or, unmasked, :func:`read_raster`'s."""
    xr = _xarray()
    import rioxarray

    opened = rioxarray.open_rasterio(
        path,
        masked=masked,
        chunks=None if chunks is None else {"x": chunks, "y": chunks},
    )
    if not isinstance(opened, xr.DataArray):
        raise ValueError(
            f"{os.fspath(path)!r} holds several variables; name one as GDAL does "
            "(e.g. 'netcdf:file.nc:variable')"
        )
    transform = opened.rio.transform()
    if transform.b != 0.0 or transform.d != 0.0:
        opened.close()
        raise ValueError(
            f"{os.fspath(path)!r} is rotated or sheared (its affine transform has "
            f"rotation/shear terms b = {transform.b:g}, d = {transform.d:g}; both "
            "must be 0): warp it north-up first (e.g. gdalwarp)"
        )
    bands = opened.sizes.get("band", 1)
    if not 1 <= band <= bands:
        opened.close()
        raise ValueError(f"band {band} does not exist (the file has {bands})")
    if np.issubdtype(opened.dtype, np.complexfloating):
        opened.close()
        raise ValueError(
            f"{os.path.basename(os.fspath(path))} holds complex numbers "
            f"({opened.dtype}), not elevations"
        )
    one = opened.isel(band=band - 1, drop=True)
    if not masked:
        return one
    one = one.astype(float)
    return one.where(np.isfinite(one))


def open_zarr_dem(
    path: str | os.PathLike, variable: str, chunks: int | None = None
) -> xr.DataArray:
    """A DEM's variable in a Zarr store, lazily, with its CRS (CF grid mapping).

    Parameters
    ----------
    path : path
        The store.
    variable : str
        The elevation's variable, of dims ``("y", "x")``.
    chunks : int, optional
        Rows and columns of a chunk; None: the store's own chunks.

    Returns
    -------
    xarray.DataArray
        Float, dims ``("y", "x")``; NaN where the store has no data (its
        ``_FillValue``); ``.rio.crs`` as its grid mapping says (None without
        one).

    Raises
    ------
    ValueError
        If the store has no such variable, or the variable is not on
        ``("y", "x")``.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> import xarray as xr
    >>> dem = xr.DataArray(np.arange(12.0).reshape(3, 4), dims=("y", "x"),
    ...                    coords={"y": [25.0, 15.0, 5.0], "x": [5.0, 15, 25, 35]})
    >>> dem.rio.write_crs("EPSG:32613").to_dataset(name="elevation").to_zarr(
    ...     folder / "dem.zarr", zarr_format=2)  # doctest: +ELLIPSIS
    <xarray.backends.zarr.ZarrStore object at ...>
    >>> opened = open_zarr_dem(folder / "dem.zarr", "elevation", chunks=2)
    >>> opened.data.chunks, opened.rio.crs.to_epsg()
    (((2, 1), (2, 2)), 32613)
    """
    xr = _xarray()
    ds = xr.open_zarr(path, decode_coords="all", chunks=None if chunks is None else {})
    if variable not in ds.data_vars:
        raise ValueError(
            f"it has no variable {variable!r} (it has: "
            f"{', '.join(map(str, ds.data_vars)) or 'none'})"
        )
    da = ds[variable]
    if da.dims != ("y", "x"):
        raise ValueError(f"variable {variable!r} has dims {da.dims}, not ('y', 'x')")
    if chunks is not None:
        da = da.chunk({"y": chunks, "x": chunks})
    return da.astype(float)


def square_spacing(da: xr.DataArray, crs) -> float:
    """The spacing :func:`reproject` gives by default: GDAL's, square.

    GDAL's suggested cells for the raster in ``crs``
    (:func:`rasterio.warp.calculate_default_transform`, ``gdalwarp``'s
    default) are square, with about as many cells along the raster's
    diagonal as it has; should the two sides ever differ, the narrower is
    taken, so that no detail is lost.

    Examples
    --------
    Cells of 0.001 degree at 45 N are 111 m north-south and 79 m east-west:

    >>> import xarray as xr
    >>> da = xr.DataArray(
    ...     np.zeros((3, 4)), dims=("y", "x"),
    ...     coords={"y": [45.002, 45.001, 45.0], "x": [9.0, 9.001, 9.002, 9.003]},
    ... ).rio.write_crs("EPSG:4326")
    >>> round(square_spacing(da, "EPSG:32632"), 1)
    91.7
    """
    _xarray()  # (the .rio accessor)
    from rasterio.warp import calculate_default_transform

    transform, _, _ = calculate_default_transform(
        da.rio.crs, crs, da.rio.width, da.rio.height, *da.rio.bounds()
    )
    return float(min(abs(transform.a), abs(transform.e)))


def reprojected_shape(da: xr.DataArray, crs, spacing: float | None = None):
    """The ``(rows, columns)`` :func:`reproject` would give, without making it.

    For a check of the size before anything is allocated (GDAL's suggested
    transform at ``spacing``, as :func:`reproject` asks for).

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((5, 6), xy_spacing=10.0, xy_of_lower_left=(5e5, 4e6))
    >>> da = grid_to_raster(grid, grid.x_of_node, crs="EPSG:32613")
    >>> reprojected_shape(da, "EPSG:32613", spacing=0.01)
    (5000, 6000)
    """
    _xarray()  # (the .rio accessor)
    from rasterio.warp import calculate_default_transform

    if spacing is None:
        spacing = square_spacing(da, crs)
    _, width, height = calculate_default_transform(
        da.rio.crs,
        crs,
        da.rio.width,
        da.rio.height,
        *da.rio.bounds(),
        resolution=float(spacing),
    )
    return int(height), int(width)


def reproject(da: xr.DataArray, crs, spacing: float | None = None) -> xr.DataArray:
    """Resample a raster to ``crs`` on square cells (bilinear, rioxarray).

    Parameters
    ----------
    da : xarray.DataArray
        As :func:`read_raster` returns it, with a CRS.
    crs : pyproj.CRS or str
        The CRS to resample to.
    spacing : float, optional
        The cells' width in ``crs``'s units; :func:`square_spacing` by
        default.

    Returns
    -------
    xarray.DataArray
        North-up; NaN where no cell of ``da`` with data lies under a cell.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((5, 6), xy_spacing=10.0, xy_of_lower_left=(5e5, 4e6))
    >>> da = grid_to_raster(grid, grid.x_of_node, crs="EPSG:32613")
    >>> out = reproject(da, "EPSG:32613", spacing=20.0)
    >>> out.rio.resolution(), out.shape
    ((20.0, -20.0), (3, 3))
    """
    _xarray()  # (the .rio accessor)
    from rasterio.enums import Resampling

    if spacing is None:
        spacing = square_spacing(da, crs)
    return da.rio.reproject(
        crs,
        resolution=float(spacing),
        resampling=Resampling.bilinear,
        nodata=np.nan,
        # GDAL's exact transformer at every cell, not its approximation to
        # an eighth of a cell: a DEM's values land where they belong
        tolerance=0.0,
    )


def raster_to_grid(da: xr.DataArray) -> tuple[RasterModelGrid, np.ndarray]:
    """A Landlab grid whose nodes are a raster's cells, and the values at them.

    The grid of :func:`raster_to_shape`'s nodes.

    Examples
    --------
    >>> import xarray as xr
    >>> da = xr.DataArray(
    ...     [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]], dims=("y", "x"),
    ...     coords={"y": [25.0, 15.0, 5.0], "x": [5.0, 15.0]},
    ... )
    >>> grid, values = raster_to_grid(da)
    >>> grid.shape, grid.xy_of_lower_left
    ((3, 2), (5.0, 5.0))
    """
    from landlab import RasterModelGrid

    nodes, values = raster_to_shape(da)
    grid = RasterModelGrid(
        nodes.shape,
        xy_spacing=nodes.xy_spacing,
        xy_of_lower_left=nodes.xy_of_lower_left,
    )
    return grid, values


def raster_to_shape(da: xr.DataArray) -> tuple[RasterShape, np.ndarray]:
    """The nodes of a raster's cells (without Landlab), and the values at them.

    Parameters
    ----------
    da : xarray.DataArray
        Dims ``("y", "x")``, regular square cells (either order of rows).

    Returns
    -------
    nodes : RasterShape
        Its nodes at the cells' centres (so its spacing is the cells').
    values : ndarray of float
        At node, in Landlab's order (south row first); NaN where ``da`` is.

    Raises
    ------
    ValueError
        If the cells are not square or not regular.

    Examples
    --------
    A raster's first row is its northern one; it becomes the grid's top row:

    >>> import xarray as xr
    >>> da = xr.DataArray(
    ...     [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]], dims=("y", "x"),
    ...     coords={"y": [25.0, 15.0, 5.0], "x": [5.0, 15.0]},
    ... )
    >>> nodes, values = raster_to_shape(da)
    >>> nodes.shape, nodes.xy_of_lower_left
    ((3, 2), (5.0, 5.0))
    >>> values.reshape(nodes.shape)
    array([[5., 6.],
           [3., 4.],
           [1., 2.]])
    """
    if da.dims != ("y", "x"):
        raise ValueError(f"the raster must have dims ('y', 'x'), got {da.dims}")
    x = np.asarray(da["x"].values, dtype=float)
    y = np.asarray(da["y"].values, dtype=float)
    if x.size < 2 or y.size < 2:
        raise ValueError(f"the raster must be at least 2 x 2 cells, got {da.shape}")
    values = np.asarray(da.values, dtype=float)
    if x[1] < x[0]:
        x, values = x[::-1], values[:, ::-1]
    if y[1] < y[0]:  # north-down rows: Landlab's start in the south
        y, values = y[::-1], values[::-1]
    dx, dy = np.diff(x), np.diff(y)
    spacing = float(dx[0])
    for name, steps in (("x", dx), ("y", dy)):
        if not np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
            raise ValueError(f"the raster's cells are not evenly spaced in {name}")
    if not math.isclose(dx[0], dy[0], rel_tol=1e-9):
        raise ValueError(
            f"the raster's cells are not square ({dx[0]:g} x {dy[0]:g}); give a "
            "spacing to resample them to"
        )
    nodes = RasterShape(values.shape, spacing, (x[0], y[0]))
    return nodes, values.reshape(-1).copy()


def grid_to_raster(
    grid: RasterModelGrid,
    values,
    crs=None,
    nodata: np.ndarray | None = None,
    fill=np.nan,
    field: str | None = None,
) -> xr.DataArray:
    """Values at a grid's nodes as a north-up raster with a CRS (rioxarray).

    Parameters
    ----------
    grid : RasterModelGrid
    values : array at node
    crs : pyproj.CRS or str, optional
    nodata : array of bool at node, optional
        Nodes written as ``fill``, the raster's no-data value.
    fill : scalar
        No-data value (NaN, or an integer for integer values).
    field : str, optional
        The field of :data:`~landlab_subsidence.fields.FIELDS` the values
        are: named by the array, with its ``long_name`` and ``units``
        (:func:`~landlab_subsidence.io.cf.field_attrs`).

    Returns
    -------
    xarray.DataArray
        Dims ``("y", "x")``, rows north first.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((2, 3), xy_spacing=10.0)
    >>> da = grid_to_raster(grid, grid.y_of_node, crs="EPSG:32613")
    >>> da.values[:, 0], da.rio.transform().f  # the northern edge
    (array([10.,  0.]), 15.0)
    """
    xr = _xarray()
    values = np.asarray(values)
    if values.size != grid.number_of_nodes:
        raise ValueError(
            f"values must have one value per node ({grid.number_of_nodes}), got "
            f"size {values.size}"
        )
    values = values.reshape(grid.shape).copy()
    if nodata is not None:
        values[np.asarray(nodata, dtype=bool).reshape(grid.shape)] = fill
    shape = grid.shape
    da = xr.DataArray(
        values[::-1],
        dims=("y", "x"),
        coords={
            "y": grid.y_of_node.reshape(shape)[::-1, 0].copy(),
            "x": grid.x_of_node.reshape(shape)[0].copy(),
        },
    )
    if field is not None:
        da = da.rename(field).assign_attrs(field_attrs(field))
    if crs is not None:
        da = da.rio.write_crs(crs)
    return da.rio.write_nodata(fill)


def write_geotiff(
    path: str | os.PathLike,
    grid: RasterModelGrid,
    values,
    crs=None,
    nodata: np.ndarray | None = None,
    fill=np.nan,
    field: str | None = None,
) -> None:
    """Write values at a grid's nodes as a GeoTIFF (:func:`grid_to_raster`).

    With a ``field``, the band's description is the field's ``long_name``
    and its unit the field's units (GDAL's band unit type, which QGIS shows).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import rasterio
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((2, 3), xy_spacing=10.0, xy_of_lower_left=(5e5, 4e6))
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "x.tif"
    >>> write_geotiff(path, grid, grid.x_of_node, crs="EPSG:32613",
    ...               field="topographic__elevation")
    >>> with rasterio.open(path) as src:
    ...     print(src.crs, src.bounds.left, src.read(1)[0])
    ...     print(src.descriptions, src.units)
    EPSG:32613 499995.0 [500000. 500010. 500020.]
    ('Land surface topographic elevation',) ('m',)
    """
    _xarray()  # (the .rio accessor)
    import errno

    from landlab_subsidence.io.atomic import atomic_write
    from landlab_subsidence.io.atomic import nearly_full

    da = grid_to_raster(grid, values, crs=crs, nodata=nodata, fill=fill, field=field)
    # whole or not at all: a full disk leaves no truncated GeoTIFF
    with atomic_write(path) as temporary:
        da.rio.to_raster(temporary, driver="GTiff")
        if field is not None:
            # rioxarray writes long_name as the band's description, and its
            # units only as a tag: GDAL's band unit is rasterio's to set
            import rasterio

            with rasterio.open(temporary, "r+") as dst:
                dst.set_band_unit(1, da.attrs["units"])
        # GDAL reports a failed write on stderr only (a full disk leaves an
        # empty file): the values, uncompressed, must all be there
        size, needed = temporary.stat().st_size, da.size * da.dtype.itemsize
        if size < needed:
            full = nearly_full(temporary)
            raise OSError(
                errno.ENOSPC if full else errno.EIO,
                f"{os.strerror(errno.ENOSPC if full else errno.EIO)} (the GeoTIFF "
                f"came out {size} bytes, short of its {needed} bytes of values)",
            )
