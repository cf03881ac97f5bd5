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
