"""Vector maps of a run: subsidence contours and damage-category areas, as a GeoPackage.

What planners draw on their maps: :func:`contour_lines` traces the contours
of the subsidence at given levels (contourpy, linear between nodes, the
no-data nodes masked), :func:`category_polygons` outlines the areas of
each mining-area damage category (:func:`rasterio.features.shapes` on the
nodes' cells, so the outlines follow the cells of the category GeoTIFF
exactly), and :func:`write_geopackage` writes both as the layers
``subsidence_contours`` (one MultiLineString per level) and
``damage_categories`` (one MultiPolygon per category present) of a
GeoPackage in the grid's CRS (pyogrio, shapely).
"""

from __future__ import annotations

import os
import warnings

import numpy as np
from landlab import RasterModelGrid

__all__ = [
    "CONTOUR_LAYER",
    "CATEGORY_LAYER",
    "category_polygons",
    "contour_lines",
    "write_geopackage",
]

#: The GeoPackage's layers.
CONTOUR_LAYER = "subsidence_contours"
CATEGORY_LAYER = "damage_categories"

_CATEGORY_NAMES = ("0", "I", "II", "III", "IV", "V")


def contour_lines(
    grid: RasterModelGrid, values, levels, nodata: np.ndarray | None = None
) -> list:
    """The contours of values at node at each level, as shapely MultiLineStrings.

    Parameters
    ----------
    grid : RasterModelGrid
    values : array at node
    levels : sequence of float
    nodata : array of bool at node, optional
        Nodes masked out: no contour crosses their cells.

    Returns
    -------
    list of shapely.MultiLineString
        One per level (empty where the level is not reached), in the grid's
        coordinates.

    Examples
    --------
    A cone 10 high: its contour at 5 is a ring of radius 50 about the apex.

    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((21, 21), xy_spacing=10.0)
    >>> r = np.hypot(grid.x_of_node - 100.0, grid.y_of_node - 100.0)
    >>> [ring] = contour_lines(grid, 10.0 - r / 10.0, [5.0])
    >>> ring.geom_type, round(ring.length / (2 * np.pi), 1)
    ('MultiLineString', 49.9)
    """
    import contourpy
    import shapely

    shape = grid.shape
    z = np.asarray(values, dtype=float).reshape(shape)
    if nodata is not None:
        z = np.ma.masked_array(z, mask=np.asarray(nodata, dtype=bool).reshape(shape))
    generator = contourpy.contour_generator(
        grid.x_of_node.reshape(shape)[0],
        grid.y_of_node.reshape(shape)[:, 0],
        z,
        line_type=contourpy.LineType.Separate,
    )
    return [
        shapely.MultiLineString([line for line in generator.lines(float(level))])
        for level in levels
    ]


def category_polygons(
    grid: RasterModelGrid, categories, nodata: np.ndarray | None = None
) -> dict:
    """The area of each damage category, as shapely MultiPolygons.

    Parameters
    ----------
    grid : RasterModelGrid
    categories : array of int at node
        Damage categories 0 to 5.
    nodata : array of bool at node, optional
        Nodes left out.

    Returns
    -------
    dict of int to shapely.MultiPolygon
        The union of the cells of the nodes in each category present (a
        node's cell is the square of the grid's spacing about it).

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> areas = category_polygons(grid, np.where(grid.x_of_node < 15, 2, 0))
    >>> {k: v.area for k, v in areas.items()}
    {0: 600.0, 2: 600.0}
    """
    import shapely
    from rasterio.features import shapes

    from landlab_subsidence.io.cf import CATEGORY_FILL
    from landlab_subsidence.io.raster import grid_to_raster

    raster = grid_to_raster(
        grid, np.asarray(categories).astype(np.uint8), fill=CATEGORY_FILL
    )
    valid = None
    if nodata is not None:
        valid = ~np.asarray(nodata, dtype=bool).reshape(grid.shape)[::-1]
    parts: dict[int, list] = {}
    for geometry, value in shapes(
        raster.values, mask=valid, transform=raster.rio.transform()
    ):
        parts.setdefault(int(value), []).append(shapely.geometry.shape(geometry))
    return {k: shapely.MultiPolygon([p for p in parts[k]]) for k in sorted(parts)}


def write_geopackage(
    path: str | os.PathLike,
    grid: RasterModelGrid,
    subsidence,
    levels,
    categories,
    crs=None,
    nodata: np.ndarray | None = None,
) -> None:
    """Write the subsidence contours and the damage-category areas as a GeoPackage.

    Parameters
    ----------
    path : path
        The file (replaced if it exists).
    grid : RasterModelGrid
    subsidence : array at node
    levels : sequence of float
        Contour levels (field ``level``, m).
    categories : array of int at node
        Damage categories (fields ``category``, 0 to 5, and ``name``, 0 to V).
    crs : pyproj.CRS or str, optional
    nodata : array of bool at node, optional

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import pyogrio
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((21, 21), xy_spacing=10.0)
    >>> r = np.hypot(grid.x_of_node - 100.0, grid.y_of_node - 100.0)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "run.gpkg"
    >>> write_geopackage(path, grid, 10.0 - r / 10.0, [2.5, 5.0],
    ...                  np.where(r < 50, 3, 0), crs="EPSG:32613")
    >>> pyogrio.list_layers(path).tolist()
    [['subsidence_contours', 'MultiLineString'], ['damage_categories', 'MultiPolygon']]
    """
    from pyproj import CRS

    from landlab_subsidence.io.atomic import atomic_write

    wkt = None if crs is None else CRS.from_user_input(crs).to_wkt()
    # whole or not at all: a full disk leaves no truncated GeoPackage
    with warnings.catch_warnings(), atomic_write(path) as temporary:
        # a synthetic grid has no CRS: its layers are in its own coordinates
        warnings.filterwarnings("ignore", "'crs' was not provided", UserWarning)
        _write_layers(
            os.fspath(temporary), grid, subsidence, levels, categories, wkt, nodata
        )


def _write_layers(path, grid, subsidence, levels, categories, wkt, nodata):
    import pyogrio.raw
    import shapely

    levels = np.asarray(levels, dtype=float).reshape(-1)
    lines = contour_lines(grid, subsidence, levels, nodata)
    pyogrio.raw.write(
        path,
        np.asarray(shapely.to_wkb(lines), dtype=object).reshape(-1),
        [levels],
        ["level"],
        layer=CONTOUR_LAYER,
        driver="GPKG",
        geometry_type="MultiLineString",
        crs=wkt,
    )
    areas = category_polygons(grid, categories, nodata)
    keys = np.array(sorted(areas), dtype=np.int32)
    pyogrio.raw.write(
        path,
        np.asarray(shapely.to_wkb([areas[k] for k in keys]), dtype=object).reshape(-1),
        [keys, np.array([_CATEGORY_NAMES[k] for k in keys], dtype=object)],
        ["category", "name"],
        layer=CATEGORY_LAYER,
        driver="GPKG",
        geometry_type="MultiPolygon",
        crs=wkt,
    )
