"""CF-1.8 metadata of the package's NetCDF output: coordinates, units, grid mapping.

Both writers (:mod:`~landlab_subsidence.io.netcdf` for scenario runs and
:mod:`~landlab_subsidence.io.recorder` for Datasets of fields) label what
they write with these, so that CF tools (cf-xarray, GDAL, QGIS, rioxarray)
find the axes, the units and, when the grid has one, the coordinate
reference system: ``x`` and ``y`` are projection coordinates of the nodes,
every map variable names the grid-mapping variable :data:`GRID_MAPPING`,
which holds the CRS as WKT (:meth:`pyproj.CRS.to_cf`), and Landlab's unit
``"-"`` of a dimensionless field is written as CF's ``"1"``.
"""

from __future__ import annotations

import numpy as np
from landlab import RasterModelGrid

__all__ = [
    "CONVENTIONS",
    "GRID_MAPPING",
    "cf_units",
    "grid_mapping_attrs",
    "node_coords",
    "time_attrs",
]

#: The value of the global ``Conventions`` attribute.
CONVENTIONS = "CF-1.8"

#: Name of the grid-mapping variable (rioxarray's and GDAL's usual name).
GRID_MAPPING = "spatial_ref"


def cf_units(units: str | None) -> str:
    """CF (UDUNITS) spelling of a Landlab unit: ``"-"`` (dimensionless) is ``"1"``.

    Examples
    --------
    >>> cf_units("-"), cf_units("m"), cf_units(None)
    ('1', 'm', '1')
    """
    if units in (None, "-", "?", ""):
        return "1"
    return str(units)


def node_coords(grid: RasterModelGrid, units=("m", "m")) -> dict:
    """The ``y`` and ``x`` coordinates of a raster's nodes, with CF attributes.

    Parameters
    ----------
    grid : RasterModelGrid
    units : (str, str)
        Units of y and x.

    Returns
    -------
    dict
        ``{"y": (dim, values, attrs), "x": ...}`` for an xarray constructor:
        ``standard_name`` ``projection_y_coordinate`` and
        ``projection_x_coordinate``, ``axis``, ``long_name`` and ``units``.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> coords = node_coords(RasterModelGrid((2, 3), xy_spacing=5.0))
    >>> coords["x"][1], coords["x"][2]["standard_name"]
    (array([ 0.,  5., 10.]), 'projection_x_coordinate')
    """
    shape = grid.shape
    y_units, x_units = units
    return {
        "y": (
            "y",
            grid.y_of_node.reshape(shape)[:, 0].copy(),
            {
                "standard_name": "projection_y_coordinate",
                "long_name": "y of node",
                "units": y_units,
                "axis": "Y",
            },
        ),
        "x": (
            "x",
            grid.x_of_node.reshape(shape)[0].copy(),
            {
                "standard_name": "projection_x_coordinate",
                "long_name": "x of node",
                "units": x_units,
                "axis": "X",
            },
        ),
    }


def time_attrs(units: str = "yr") -> dict:
    """CF attributes of the model time.

    A run's time counts from its start and has no calendar date, so its
    units are a plain unit of time (UDUNITS ``"yr"``), not ``"<unit> since
    <date>"``; xarray then keeps it as numbers.

    Examples
    --------
    >>> time_attrs()["axis"]
    'T'
    """
    return {"units": units, "long_name": "model time since the start", "axis": "T"}


def grid_mapping_attrs(crs) -> dict:
    """Attributes of the grid-mapping variable of a CRS (CF ``crs_wkt`` and more).

    Parameters
    ----------
    crs : pyproj.CRS or anything :meth:`pyproj.CRS.from_user_input` takes

    Returns
    -------
    dict
        :meth:`pyproj.CRS.to_cf`, with ``spatial_ref`` (the WKT again, which
        GDAL reads) and a ``long_name``.

    Examples
    --------
    >>> attrs = grid_mapping_attrs("EPSG:32613")
    >>> attrs["grid_mapping_name"], attrs["crs_wkt"].startswith("PROJCRS")
    ('transverse_mercator', True)
    """
    from pyproj import CRS

    crs = CRS.from_user_input(crs)
    attrs = {
        key: (np.asarray(value) if isinstance(value, (list, tuple)) else value)
        for key, value in crs.to_cf().items()
    }
    attrs["spatial_ref"] = attrs["crs_wkt"]
    attrs["long_name"] = "coordinate reference system"
    return attrs
