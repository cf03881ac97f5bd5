"""Tests of the vector maps: subsidence contours and damage-category areas."""

import numpy as np
import pyogrio
import pyogrio.raw
import pytest
import shapely
from landlab import RasterModelGrid
from pyproj import CRS

from landlab_subsidence.io.vector import CATEGORY_LAYER
from landlab_subsidence.io.vector import CONTOUR_LAYER
from landlab_subsidence.io.vector import category_polygons
from landlab_subsidence.io.vector import contour_lines
from landlab_subsidence.io.vector import write_geopackage


def cone_grid():
    grid = RasterModelGrid((41, 41), xy_spacing=10.0, xy_of_lower_left=(5e5, 4e6))
    r = np.hypot(grid.x_of_node - 500200.0, grid.y_of_node - 4000200.0)
    return grid, r


def test_contours_of_a_cone_are_circles():
    grid, r = cone_grid()
    lines = contour_lines(grid, 20.0 - r / 10.0, [5.0, 15.0, 25.0])
    for level, radius, line in zip((5.0, 15.0), (150.0, 50.0), lines, strict=False):
        points = shapely.get_coordinates(line)
        distance = np.hypot(points[:, 0] - 500200.0, points[:, 1] - 4000200.0)
        # linear interpolation of r along a grid line errs by at most
        # h**2 / (8 r), r being convex (h = 10 m)
        assert np.abs(distance - radius).max() <= 100.0 / (8 * radius), level
        assert line.geoms[0].is_closed
    assert lines[2].is_empty  # 25 is above the apex


def test_no_contour_crosses_nodata_cells():
    grid, r = cone_grid()
    nodata = grid.x_of_node < 500200.0
    [line] = contour_lines(grid, 20.0 - r / 10.0, [5.0], nodata=nodata)
    assert shapely.get_coordinates(line)[:, 0].min() >= 500200.0


def test_category_polygons_are_the_cells_of_each_category():
    grid, r = cone_grid()
    categories = np.select([r < 60.0, r < 120.0], [4, 2], 0)
    nodata = grid.y_of_node < 4000050.0
    areas = category_polygons(grid, categories, nodata)
    assert sorted(areas) == [0, 2, 4]
    half = 5.0
    for k, polygon in areas.items():
        nodes = np.flatnonzero((categories == k) & ~nodata)
        x, y = grid.x_of_node[nodes], grid.y_of_node[nodes]
        cells = shapely.union_all(shapely.box(x - half, y - half, x + half, y + half))
        assert polygon.is_valid
        assert polygon.area == nodes.size * 100.0
        assert polygon.symmetric_difference(cells).area == 0.0


def test_geopackage_layers_fields_and_crs(tmp_path):
    grid, r = cone_grid()
    path = tmp_path / "run.gpkg"
    categories = np.select([r < 60.0, r < 120.0], [4, 2], 0)
    write_geopackage(
        path, grid, 20.0 - r / 10.0, [5.0, 10.0], categories, crs="EPSG:32613"
    )
    layers = dict(pyogrio.list_layers(path).tolist())
    assert layers == {CONTOUR_LAYER: "MultiLineString", CATEGORY_LAYER: "MultiPolygon"}
    for layer in layers:
        assert CRS.from_user_input(pyogrio.read_info(path, layer=layer)["crs"]) == CRS(
            "EPSG:32613"
        )
    meta, _, geometry, fields = pyogrio.raw.read(path, layer=CONTOUR_LAYER)
    assert list(meta["fields"]) == ["level"]
    assert fields[0].tolist() == [5.0, 10.0]
    ring = shapely.from_wkb(geometry[1])
    assert ring.length == pytest.approx(2 * np.pi * 100.0, rel=0.01)
    meta, _, geometry, fields = pyogrio.raw.read(path, layer=CATEGORY_LAYER)
    assert fields[0].tolist() == [0, 2, 4]
    assert fields[1].tolist() == ["0", "II", "IV"]
    area = [shapely.from_wkb(g).area for g in geometry]
    assert area == [np.count_nonzero(categories == k) * 100.0 for k in (0, 2, 4)]
    # written again, it is replaced; without a CRS it has none
    write_geopackage(path, grid, 20.0 - r / 10.0, [], categories)
    assert pyogrio.read_info(path, layer=CONTOUR_LAYER)["features"] == 0
    assert pyogrio.read_info(path, layer=CATEGORY_LAYER)["crs"] is None
