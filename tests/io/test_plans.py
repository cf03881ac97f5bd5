"""Tests of reading mine plans from vector files (pyogrio, shapely, pyproj)."""

import numpy as np
import pyogrio.raw
import pytest
import shapely
from numpy.testing import assert_array_equal
from pyproj import Transformer

from landlab_subsidence.io.plans import read_plan

UTM = "EPSG:32633"
SQUARE = [
    (500100.0, 5540100.0),
    (500300.0, 5540100.0),
    (500300.0, 5540250.0),
    (500100.0, 5540250.0),
]


def write(path, shapes, columns=None, crs=UTM, driver="GeoJSON", **kwargs):
    columns = columns or {}
    geometry = np.array([shapely.to_wkb(s) for s in shapes], dtype=object)
    kinds = {s.geom_type for s in shapes}
    pyogrio.raw.write(
        path,
        geometry,
        [np.asarray(v) for v in columns.values()],
        list(columns),
        geometry_type=kinds.pop() if len(kinds) == 1 else "Unknown",
        crs=crs,
        driver=driver,
        **kwargs,
    )
    return path


@pytest.mark.parametrize(
    "driver, suffix",
    [("GeoJSON", "geojson"), ("GPKG", "gpkg"), ("ESRI Shapefile", "shp")],
)
def test_polygons_and_attributes_come_back_as_written(tmp_path, driver, suffix):
    path = write(
        tmp_path / f"plan.{suffix}",
        [shapely.Polygon(SQUARE)],
        {"START": np.array([2.5]), "NAME": np.array(["P-1"], dtype=object)},
        driver=driver,
    )
    features, columns = read_plan(path, crs=UTM)
    assert columns == ["START", "NAME"]
    (feature,) = features
    assert feature.index == 0
    assert feature.attributes == {"START": 2.5, "NAME": "P-1"}
    (outline,) = feature.outlines
    # the same vertices (a shapefile stores its rings clockwise)
    assert sorted(map(tuple, outline)) == sorted(SQUARE)


def test_a_plan_in_degrees_is_reprojected_to_the_grid(tmp_path):
    to_degrees = Transformer.from_crs(UTM, "EPSG:4326", always_xy=True)
    lonlat = [to_degrees.transform(x, y) for x, y in SQUARE]
    path = write(tmp_path / "plan.geojson", [shapely.Polygon(lonlat)], crs="EPSG:4326")
    (feature,), _ = read_plan(path, crs=UTM)
    # what pyproj makes of the degrees the file holds
    _, _, stored, _ = pyogrio.raw.read(path)
    stored = shapely.get_coordinates(shapely.from_wkb(stored[0]))[:-1]
    back = Transformer.from_crs("EPSG:4326", UTM, always_xy=True)
    assert_array_equal(feature.outlines[0], np.column_stack(back.transform(*stored.T)))
    # and that is the plan drawn in metres, to well under a micrometre
    assert np.abs(feature.outlines[0] - np.array(SQUARE)).max() < 1e-6


def test_a_plan_in_another_utm_zone_is_reprojected(tmp_path):
    to_zone_32 = Transformer.from_crs(UTM, "EPSG:32632", always_xy=True)
    other = [to_zone_32.transform(x, y) for x, y in SQUARE]
    path = write(
        tmp_path / "plan.gpkg",
        [shapely.Polygon(other)],
        crs="EPSG:32632",
        driver="GPKG",
    )
    (feature,), _ = read_plan(path, crs=UTM)
    assert np.abs(feature.outlines[0] - np.array(SQUARE)).max() < 1e-6


def test_a_multipolygon_gives_one_outline_a_part(tmp_path):
    east = [(x + 300.0, y) for x, y in SQUARE]
    shape = shapely.MultiPolygon([shapely.Polygon(SQUARE), shapely.Polygon(east)])
    (feature,), _ = read_plan(write(tmp_path / "plan.geojson", [shape]), crs=UTM)
    assert len(feature.outlines) == 2
    assert_array_equal(feature.outlines[1].min(axis=0), [500400.0, 5540100.0])


def test_a_layer_is_chosen_by_name(tmp_path):
    path = tmp_path / "plan.gpkg"
    write(
        path,
        [shapely.Polygon(SQUARE)],
        {"K": np.array([1])},
        driver="GPKG",
        layer="first",
    )
    write(
        path,
        [shapely.Polygon(SQUARE)] * 2,
        {"K": np.array([2, 3])},
        driver="GPKG",
        layer="second",
        append=True,
    )
    features, _ = read_plan(path, layer="second", crs=UTM)
    assert [f.attributes["K"] for f in features] == [2, 3]


def test_a_null_value_comes_back_as_none(tmp_path):
    path = write(
        tmp_path / "plan.geojson",
        [shapely.Polygon(SQUARE)] * 2,
        {"T": np.array([1.5, np.nan])},
    )
    features, _ = read_plan(path, crs=UTM)
    assert [f.attributes["T"] for f in features] == [1.5, None]


def test_without_a_grid_crs_degrees_are_refused_and_metres_kept(tmp_path):
    path = write(tmp_path / "plan.geojson", [shapely.Polygon(SQUARE)])
    (feature,), _ = read_plan(path)
    assert sorted(map(tuple, feature.outlines[0])) == sorted(SQUARE)
    lonlat = [(15.0, 50.0), (15.01, 50.0), (15.0, 50.01)]
    path = write(tmp_path / "deg.geojson", [shapely.Polygon(lonlat)], crs="EPSG:4326")
    with pytest.raises(ValueError, match=r"geographic coordinates .*\[grid\] crs"):
        read_plan(path)


@pytest.mark.parametrize(
    "shape, match",
    [
        (shapely.Point(500100.0, 5540100.0), "feature 0 is a Point"),
        (shapely.LineString(SQUARE), "feature 0 is a LineString"),
        (
            shapely.Polygon(
                SQUARE,
                [[(500150, 5540150), (500200, 5540150), (500200, 5540200)]],
            ),
            r"feature 0 is a polygon with 1 hole\(s\)",
        ),
    ],
)
def test_what_is_not_a_plan_is_refused(tmp_path, shape, match):
    path = write(tmp_path / "plan.geojson", [shape])
    with pytest.raises(ValueError, match=match):
        read_plan(path, crs=UTM)


def test_a_file_that_cannot_be_read_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"cannot read '.*missing.geojson'"):
        read_plan(tmp_path / "missing.geojson")
    path = write(tmp_path / "plan.gpkg", [shapely.Polygon(SQUARE)], driver="GPKG")
    with pytest.raises(ValueError, match="cannot read"):
        read_plan(path, layer="no_such_layer")


def test_a_table_without_geometries_is_refused(tmp_path):
    # a CSV is a layer GDAL reads, with columns but no geometries at all
    path = tmp_path / "plan.csv"
    path.write_text("NAME,RATE\nLW,60\n")
    with pytest.raises(ValueError, match="plan.csv' has no geometries"):
        read_plan(path, crs=UTM)
