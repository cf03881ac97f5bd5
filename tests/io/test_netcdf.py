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
        "budget__slipped",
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
        # the model time is years elapsed (numbers), not a CF time axis of
        # dates (io.cf.time_attrs)
        assert ds.cf.axes == {"X": ["x"], "Y": ["y"]}
        assert ds["time"].dtype == np.float64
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
        assert ds.cf.axes == {"X": ["x"], "Y": ["y"]}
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
        # 255, the GeoTIFF's no-data value: a short (a classic byte is signed)
        assert damage.dtype == np.int16 and damage.attrs["_FillValue"] == 255
        assert damage.attrs["flag_values"].dtype == np.int16
        assert_array_equal(damage.values[:, mask], 255)
        assert np.all(damage.values[:, ~mask] >= 0)
    with xr.open_dataset(path) as ds:
        for name, var in ds.data_vars.items():
            if var.dims == ("time", "y", "x"):
                assert np.all(np.isnan(var.values[:, mask])), name
                assert not np.any(np.isnan(var.values[:, ~mask])), name


# -- issue 21: the unfinished mark, the frames' digests, the file's sizes ------
def appended(path, frames=3, finish=False):
    grid, sub = model_grid()
    with NetCDFAppender(path, {"title": "t"}) as out:
        for k in range(frames):
            grid.at_node["topographic__subsidence"][:] = k * 0.1
            out.append(output_frame(grid, float(k), sub.volume_budget))
        if finish:
            out.finish()
    return path


def test_a_file_is_unfinished_until_finish(tmp_path):
    from landlab_subsidence.io.netcdf import run_status

    path = appended(tmp_path / "run.nc")
    with xr.open_dataset(path) as ds:
        assert ds.attrs["run_status"] == "unfinished"
        assert ds.attrs["frames_written"] == 0
    assert run_status(path) == "unfinished"
    appended(path, finish=True)
    with xr.open_dataset(path) as ds:
        assert ds.attrs["run_status"] == "finished"
        assert ds.attrs["frames_written"] == 3
        assert run_status(ds) == "finished"


def test_finishing_rewrites_the_header_in_place(tmp_path):
    import netCDF4

    from landlab_subsidence.io.netcdf import _classic_layout

    path = appended(tmp_path / "run.nc")
    before = path.read_bytes()
    with NetCDFAppender(path, resume=True) as out:
        out.finish()
    after = path.read_bytes()
    assert len(after) == len(before)
    changed = [k for k in range(len(before)) if before[k] != after[k]]
    with netCDF4.Dataset(path) as nc:
        assert nc.run_status == "finished"
    # only the header changed (shorter, in place): no frame's data moved
    header, needed = _classic_layout(path, before, len(before))
    assert max(changed) < header
    assert needed == len(before)
    assert after[header:] == before[header:]


def test_reading_an_unfinished_file_warns(tmp_path):
    from landlab_subsidence.io.netcdf import UnfinishedRunWarning
    from landlab_subsidence.io.netcdf import read_run

    path = appended(tmp_path / "run.nc")
    with pytest.warns(UnfinishedRunWarning, match="run.nc is unfinished"):
        ds = read_run(path)
    assert ds.sizes["time"] == 3


def test_each_frame_carries_its_sha256(tmp_path):
    import hashlib

    import netCDF4

    from landlab_subsidence.io.netcdf import CHECKSUM

    path = appended(tmp_path / "run.nc")
    with netCDF4.Dataset(path) as nc:
        nc.set_auto_maskandscale(False)
        nc.set_auto_chartostring(False)
        stored = bytes(np.asarray(nc.variables[CHECKSUM][1]).tobytes()).decode()
        digest = hashlib.sha256()
        for name in sorted(nc.variables):
            var = nc.variables[name]
            if name != CHECKSUM and var.dimensions[:1] == ("time",):
                values = np.asarray(var[1]).astype(var.dtype.newbyteorder(">"))
                digest.update(name.encode() + b"\0" + values.tobytes())
    assert stored == digest.hexdigest()


@pytest.mark.parametrize("cut", [1, 8, 500, 2000])
def test_a_file_cut_short_fails_its_check(tmp_path, cut):
    import os

    from landlab_subsidence.io.netcdf import CorruptFileError
    from landlab_subsidence.io.netcdf import check_file
    from landlab_subsidence.io.netcdf import last_frame

    path = appended(tmp_path / "run.nc")
    check_file(path)
    os.truncate(path, path.stat().st_size - cut)
    with pytest.raises(
        CorruptFileError, match=r"run.nc is cut short or corrupt: its header gives"
    ):
        check_file(path)
    with pytest.raises(CorruptFileError):
        last_frame(path)


def test_a_corrupt_header_fails_its_check_and_nothing_else(tmp_path):
    # every byte of the header made 0xFF in turn: a clean ValueError, or a
    # file that still checks (an attribute's text), never another exception
    from landlab_subsidence.io.netcdf import check_file

    path = appended(tmp_path / "run.nc")
    data = path.read_bytes()
    header = data.index(b"frames_written") + 16
    failed = 0
    for k in range(4, header):
        corrupt = bytearray(data)
        corrupt[k] = 0xFF
        path.write_bytes(bytes(corrupt))
        try:
            check_file(path)
        except ValueError:
            failed += 1
    assert failed > header // 4


def test_a_frame_changed_in_place_fails_its_check(tmp_path):
    import netCDF4

    from landlab_subsidence.io.netcdf import CorruptFileError
    from landlab_subsidence.io.netcdf import check_file

    path = appended(tmp_path / "run.nc")
    with netCDF4.Dataset(path, "a") as nc:
        nc.variables["budget__void"][1] = 5.0
    check_file(path, frames="last")
    with pytest.raises(CorruptFileError, match=r"frame 1 of 3 does not hold"):
        check_file(path)


def test_a_frame_stopped_half_way_is_not_counted(tmp_path, monkeypatch):
    # Ctrl-C between two of a frame's variables: netCDF counts the record it
    # began; the appender puts the count back when it closes
    from landlab_subsidence.io import netcdf
    from landlab_subsidence.io.netcdf import check_file
    from landlab_subsidence.io.netcdf import last_frame

    grid, sub = model_grid()
    path = tmp_path / "run.nc"
    original = netcdf._digest_update
    calls = {"n": 0}

    def interrupted(*args):
        calls["n"] += 1
        if calls["n"] == 40:
            raise KeyboardInterrupt
        return original(*args)

    monkeypatch.setattr(netcdf, "_digest_update", interrupted)
    with pytest.raises(KeyboardInterrupt), NetCDFAppender(path) as out:
        for k in range(5):
            out.append(output_frame(grid, float(k), sub.volume_budget))
    frames = out.frames
    assert 0 < frames < 5
    check_file(path)
    assert last_frame(path).attrs["frames"] == frames
