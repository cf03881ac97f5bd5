"""Tests of the output frames and the NetCDF appender."""

import numpy as np
import pytest
import xarray as xr
from landlab import RasterModelGrid
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.fields import FIELDS
from landlab_subsidence.io.netcdf import NetCDFAppender
from landlab_subsidence.io.netcdf import output_frame


def model_grid():
    grid = RasterModelGrid((4, 5), xy_spacing=2.0, xy_of_lower_left=(10.0, 20.0))
    grid.add_zeros("topographic__elevation", at="node")
    return grid, FiniteCellSubsidence(grid)


def test_frame_holds_fields_coordinates_and_budget():
    grid, sub = model_grid()
    grid.at_node["topographic__subsidence"][:] = np.arange(20.0)
    frame = output_frame(grid, 3.5, sub.volume_budget)
    assert frame.sizes == {"time": 1, "y": 4, "x": 5}
    assert_array_equal(frame.x, [10, 12, 14, 16, 18])
    assert_array_equal(frame.y, [20, 22, 24, 26])
    assert_array_equal(
        frame["topographic__subsidence"][0], np.arange(20.0).reshape(4, 5)
    )
    assert frame["topographic__subsidence"].attrs["units"] == "m"
    assert set(k for k in frame if k.startswith("budget__")) == {
        "budget__void",
        "budget__absorbed",
        "budget__subsided",
        "budget__outside",
        "budget__nodata",
        "budget__pending",
    }
    assert "soil__depth" not in frame
    # a copy, not a view of the field
    grid.at_node["topographic__subsidence"][:] = 0.0
    assert frame["topographic__subsidence"].values.max() == 19.0


def test_frame_records_optional_fields_when_present():
    grid, sub = model_grid()
    grid.add_ones("soil__depth", at="node")
    assert "soil__depth" in output_frame(grid, 0.0)


def test_frame_needs_the_subsidence_fields():
    grid = RasterModelGrid((3, 3))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(ValueError, match="no topographic__subsidence"):
        output_frame(grid, 0.0)


def test_appender_writes_frames_in_order(tmp_path):
    grid, sub = model_grid()
    path = tmp_path / "a" / "run.nc"
    with NetCDFAppender(
        path, {"title": "t", "flag": True, "n": 3, "none": None, "list": [1, 2]}
    ) as out:
        for t in range(4):
            grid.at_node["topographic__elevation"][:] = -t
            out.append(output_frame(grid, float(t), sub.volume_budget))
            assert out.frames == t + 1
            # readable while the appender is still open
            with xr.open_dataset(path) as ds:
                assert ds.sizes["time"] == t + 1
    with xr.open_dataset(path) as ds:
        assert_array_equal(ds.time, [0, 1, 2, 3])
        assert_array_equal(ds["topographic__elevation"][:, 0, 0], [0, -1, -2, -3])
        assert ds.attrs["title"] == "t" and ds.attrs["flag"] == 1
        assert ds.attrs["list"] == "[1, 2]"
        assert "none" not in ds.attrs


def test_appender_replaces_an_old_file(tmp_path):
    path = tmp_path / "run.nc"
    path.write_text("old")
    grid, _ = model_grid()
    with NetCDFAppender(path) as out:
        out.append(output_frame(grid, 0.0))
    with xr.open_dataset(path) as ds:
        assert ds.sizes["time"] == 1


def test_appender_rejects_mismatched_frames(tmp_path):
    grid, sub = model_grid()
    with NetCDFAppender(tmp_path / "run.nc") as out:
        out.append(output_frame(grid, 0.0))
        with pytest.raises(ValueError, match="differ from the first frame"):
            out.append(output_frame(grid, 1.0, sub.volume_budget))
        two = xr.concat([output_frame(grid, 1.0), output_frame(grid, 2.0)], "time")
        with pytest.raises(ValueError, match="one time"):
            out.append(two)
        assert out.frames == 1


def test_frame_holds_the_deformation_indices():
    grid, _ = model_grid()
    # a tilted plane of subsidence: tilt 0.003 (category II), no curvature
    grid.at_node["topographic__subsidence"][:] = 0.003 * grid.x_of_node
    frame = output_frame(grid, 0.0)
    # differences of a plane: exact but for the round-off of the values
    assert_allclose(frame["topographic__tilt"][0], 0.003, rtol=0, atol=1e-15)
    assert_allclose(frame["topographic__curvature"][0], 0.0, rtol=0, atol=1e-15)
    assert frame["subsidence__damage_category"].dtype == np.int8
    assert_array_equal(frame["subsidence__damage_category"][0], 2)
    # CF spells dimensionless "1"
    assert frame["topographic__curvature"].attrs["units"] == "1/m"
    assert frame["topographic__tilt"].attrs["units"] == "1"


def test_fields_table_names_the_component_outputs():
    for name in FiniteCellSubsidence.output_var_names:
        assert name in FIELDS


# -- CF 1.8 and the CRS ---------------------------------------------------------
def georeferenced_run(path, crs="EPSG:32613", nodata=None):
    grid = RasterModelGrid((6, 8), xy_spacing=10.0, xy_of_lower_left=(5e5, 4e6))
    grid.add_full("topographic__elevation", 100.0, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=10.0, keep_indices=True)
    sub.add_void(np.where(np.abs(grid.x_of_node - 500035.0) < 20.0, 1.0, 0.0), 60.0)
    with NetCDFAppender(path, {"title": "cf"}) as out:
        out.append(output_frame(grid, 0.0, sub.volume_budget, nodata, crs))
        sub.run_one_step(1.0)
        out.append(output_frame(grid, 1.0, sub.volume_budget, nodata, crs))
    return grid


def test_output_is_cf_with_a_grid_mapping(tmp_path):
    import cf_xarray  # noqa: F401 (the .cf accessor)
    import rioxarray
    from pyproj import CRS

    path = tmp_path / "run.nc"
    grid = georeferenced_run(path)
    with xr.open_dataset(path) as ds:
        assert ds.attrs["Conventions"] == "CF-1.8"
        assert ds.cf.axes == {"X": ["x"], "Y": ["y"], "T": ["time"]}
        assert ds.cf.grid_mapping_names == {"transverse_mercator": ["spatial_ref"]}
        assert ds["x"].attrs["standard_name"] == "projection_x_coordinate"
        assert ds["y"].attrs["standard_name"] == "projection_y_coordinate"
        assert ds["x"].attrs["units"] == ds["y"].attrs["units"] == "m"
        assert ds["time"].attrs["units"] == "yr"
        for name, var in ds.data_vars.items():
            if name == "spatial_ref":
                continue
            assert var.attrs["long_name"] and var.attrs["units"], name
            if var.dims[-2:] == ("y", "x"):
                assert var.attrs["grid_mapping"] == "spatial_ref", name
                assert ds.cf[name].cf.grid_mapping_name == "transverse_mercator"
        assert CRS.from_cf(ds["spatial_ref"].attrs) == CRS("EPSG:32613")
        assert ds.rio.crs == CRS("EPSG:32613")
        assert ds["topographic__subsidence"].rio.crs == CRS("EPSG:32613")
    # GDAL reads the CRS and the cells back, north up
    raster = rioxarray.open_rasterio(f"netcdf:{path}:topographic__subsidence")
    with raster:
        assert raster.rio.crs == CRS("EPSG:32613")
        assert raster.rio.transform().c == 5e5 - 5.0
        assert raster.rio.transform().f == 4e6 + 55.0
        w = grid.at_node["topographic__subsidence"].reshape(grid.shape)
        assert_array_equal(raster.isel(time=-1).values, w[::-1])


def test_output_without_a_crs_is_cf_without_a_grid_mapping(tmp_path):
    import cf_xarray  # noqa: F401 (the .cf accessor)

    path = tmp_path / "run.nc"
    georeferenced_run(path, crs=None)
    with xr.open_dataset(path) as ds:
        assert ds.attrs["Conventions"] == "CF-1.8"
        assert ds.cf.axes == {"X": ["x"], "Y": ["y"], "T": ["time"]}
        assert ds.cf.grid_mapping_names == {}
        assert "spatial_ref" not in ds.variables
        assert not any("grid_mapping" in v.attrs for v in ds.variables.values())
        assert ds.rio.crs is None


def test_nodata_nodes_are_fill_values(tmp_path):
    path = tmp_path / "run.nc"
    nodata = np.zeros(48, dtype=bool)
    nodata[[0, 1, 9, 47]] = True
    georeferenced_run(path, nodata=nodata)
    mask = nodata.reshape(6, 8)
    with xr.open_dataset(path, mask_and_scale=False) as raw:
        assert np.isnan(raw["topographic__subsidence"].attrs["_FillValue"])
        damage = raw["subsidence__damage_category"]
        assert damage.dtype == np.int8 and damage.attrs["_FillValue"] == -1
        assert_array_equal(damage.values[:, mask], -1)
        assert np.all(damage.values[:, ~mask] >= 0)
    with xr.open_dataset(path) as ds:
        for name, var in ds.data_vars.items():
            if var.dims == ("time", "y", "x"):
                assert np.all(np.isnan(var.values[:, mask])), name
                assert not np.any(np.isnan(var.values[:, ~mask])), name
