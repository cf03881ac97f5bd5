"""Tests of rasters in and out: rioxarray reading, orientation, resampling, GeoTIFFs."""

import numpy as np
import pytest
import rasterio
import xarray as xr
from landlab import RasterModelGrid
from numpy.testing import assert_array_equal
from pyproj import CRS
from pyproj import Transformer
from rasterio.transform import from_origin

from landlab_subsidence.io.raster import raster_to_grid
from landlab_subsidence.io.raster import read_raster
from landlab_subsidence.io.raster import reproject
from landlab_subsidence.io.raster import square_spacing
from landlab_subsidence.io.raster import write_geotiff

#: An asymmetric DEM as a GIS holds it: row 0 is the northern one.
NORTH_UP = np.arange(12, dtype=np.float32).reshape(3, 4) * 10.0 + 100.0


def write_tif(path, data, transform, crs="EPSG:32613", nodata=None):
    data = np.asarray(data)
    if data.ndim == 2:
        data = data[np.newaxis]
    with rasterio.open(
        path,
        "w",
        driver="GTiff",
        height=data.shape[1],
        width=data.shape[2],
        count=data.shape[0],
        dtype=data.dtype,
        crs=crs,
        transform=transform,
        nodata=nodata,
    ) as dst:
        dst.write(data)


def test_a_north_up_raster_lands_the_right_way_round(tmp_path):
    path = tmp_path / "dem.tif"
    write_tif(path, NORTH_UP, from_origin(500000.0, 4100030.0, 10.0, 10.0))
    grid, z = raster_to_grid(read_raster(path))
    assert grid.shape == (3, 4)
    assert grid.dx == grid.dy == 10.0
    # the file's first cell is its north-west one: its centre
    assert grid.xy_of_lower_left == (500005.0, 4100005.0)
    nw = np.flatnonzero((grid.x_of_node == 500005.0) & (grid.y_of_node == 4100025.0))
    assert z[nw] == NORTH_UP[0, 0]
    se = np.flatnonzero((grid.x_of_node == 500035.0) & (grid.y_of_node == 4100005.0))
    assert z[se] == NORTH_UP[-1, -1]
    assert_array_equal(z.reshape(grid.shape), NORTH_UP[::-1])


def test_a_south_up_raster_is_not_flipped():
    da = xr.DataArray(
        NORTH_UP.astype(float), dims=("y", "x"),
        coords={"y": [5.0, 15.0, 25.0], "x": [5.0, 15.0, 25.0, 35.0]},
    )
    grid, z = raster_to_grid(da)
    assert_array_equal(z.reshape(grid.shape), NORTH_UP)


def test_nodata_cells_are_nan_and_bands_are_chosen(tmp_path):
    data = np.stack([NORTH_UP, NORTH_UP + 1000.0])
    data[1, 1, 2] = -32768.0
    path = tmp_path / "two.tif"
    write_tif(path, data, from_origin(0.0, 30.0, 10.0, 10.0), nodata=-32768.0)
    first, second = read_raster(path, 1), read_raster(path, 2)
    assert_array_equal(first.values, NORTH_UP)
    assert np.isnan(second.values[1, 2])
    assert np.count_nonzero(np.isnan(second.values)) == 1
    with pytest.raises(ValueError, match=r"band 3 does not exist \(the file has 2\)"):
        read_raster(path, 3)


def test_geotiff_round_trip_keeps_values_crs_and_cells(tmp_path):
    grid = RasterModelGrid((4, 6), xy_spacing=25.0, xy_of_lower_left=(6e5, 5e6))
    values = np.arange(24.0) * 1.5
    nodata = np.zeros(24, dtype=bool)
    nodata[[0, 7]] = True
    path = tmp_path / "out.tif"
    write_geotiff(path, grid, values, crs="EPSG:32632", nodata=nodata)
    with rasterio.open(path) as src:
        assert src.crs == CRS.from_epsg(32632)
        assert src.transform == from_origin(6e5 - 12.5, 5e6 + 87.5, 25.0, 25.0)
        band = src.read(1)
    assert_array_equal(np.isnan(band[::-1].ravel()), nodata)
    assert_array_equal(band[::-1].ravel()[~nodata], values[~nodata])
    back, z = raster_to_grid(read_raster(path))
    assert back.xy_of_lower_left == grid.xy_of_lower_left
    assert_array_equal(z[~nodata], values[~nodata])


def test_cells_must_be_square_and_regular():
    square = {"y": [25.0, 15.0, 5.0], "x": [5.0, 15.0, 25.0, 35.0]}
    oblong = xr.DataArray(
        NORTH_UP, dims=("y", "x"), coords={**square, "y": [50.0, 30.0, 10.0]}
    )
    with pytest.raises(ValueError, match=r"not square \(10 x 20\); give a spacing"):
        raster_to_grid(oblong)
    uneven = xr.DataArray(
        NORTH_UP, dims=("y", "x"), coords={**square, "x": [0.0, 10.0, 20.0, 35.0]}
    )
    with pytest.raises(ValueError, match="not evenly spaced in x"):
        raster_to_grid(uneven)


def geographic_plane():
    """A plane in longitude and latitude, 0.0005 degree cells (39 x 56 m)."""
    lon = 9.0 + 0.0005 * np.arange(40)
    lat = 45.02 - 0.0005 * np.arange(30)
    z = 300.0 + 1000.0 * (lon[np.newaxis] - 9.0) - 500.0 * (lat[:, np.newaxis] - 45.0)
    da = xr.DataArray(z, dims=("y", "x"), coords={"y": lat, "x": lon})
    return da.rio.write_crs("EPSG:4326").rio.write_nodata(np.nan)


def plane(lon, lat):
    return 300.0 + 1000.0 * (lon - 9.0) - 500.0 * (lat - 45.0)


def test_reprojection_keeps_a_plane():
    da = geographic_plane()
    # cells finer than the source's: bilinear resampling gives a plane back
    # exactly but for GDAL's round-off (about 4e-4 of a source cell here)
    grid, values = raster_to_grid(reproject(da, "EPSG:32632", spacing=20.0))
    assert grid.dx == grid.dy == 20.0
    to_geo = Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True)
    lon, lat = to_geo.transform(grid.x_of_node, grid.y_of_node)
    x, y = da.x.values, da.y.values
    # cells a source cell or more inside the source's centres
    inside = (lon > x[1]) & (lon < x[-2]) & (lat < y[1]) & (lat > y[-2])
    assert inside.sum() > 2000
    expected = plane(lon, lat)
    np.testing.assert_allclose(values[inside], expected[inside], rtol=0, atol=1e-3)


def test_reprojection_spacing_rule():
    da = geographic_plane()
    out = reproject(da, "EPSG:32632")
    spacing = square_spacing(da, "EPSG:32632")
    assert out.rio.resolution() == (spacing, -spacing)
    # GDAL's rule: as many cells along the diagonal as the source has
    to_utm = Transformer.from_crs("EPSG:4326", "EPSG:32632", always_xy=True)
    left, bottom, right, top = da.rio.bounds()
    xs, ys = to_utm.transform([left, right], [bottom, top])
    diagonal = np.hypot(xs[1] - xs[0], ys[1] - ys[0])
    assert spacing == pytest.approx(diagonal / np.hypot(40, 30), rel=0.01)


@pytest.mark.parametrize("b, d", [(2.0, 0.0), (0.0, 1.5), (3.0, -3.0)])
def test_a_rotated_or_sheared_raster_is_refused(tmp_path, b, d):
    from affine import Affine

    path = tmp_path / "rotated.tif"
    transform = Affine(10.0, b, 5e5, d, -10.0, 4e6)
    with rasterio.open(
        path, "w", driver="GTiff", height=3, width=4, count=1, dtype="float64",
        transform=transform, crs="EPSG:32613",
    ) as dst:
        dst.write(np.arange(12.0).reshape(3, 4), 1)
    with pytest.raises(ValueError, match=r"rotated or sheared .* b = .*, d = ") as err:
        read_raster(path)
    assert "rotated.tif" in str(err.value)
    assert f"b = {b:g}, d = {d:g}" in str(err.value)
