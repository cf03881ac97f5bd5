"""Tests of the xarray output: one snapshot, a time series, NetCDF."""

import warnings

import numpy as np
import pytest
import xarray as xr
from landlab import HexModelGrid
from landlab import RasterModelGrid
from numpy.testing import assert_array_equal

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.analysis.deformation import INDEX_FIELDS
from landlab_subsidence.io.recorder import SubsidenceRecorder
from landlab_subsidence.io.recorder import dataset_to_grid
from landlab_subsidence.io.recorder import grid_to_dataset


def mined_grid(keep_indices=True):
    grid = RasterModelGrid((9, 12), xy_spacing=10.0, xy_of_lower_left=(500.0, 200.0))
    grid.add_field("topographic__elevation", 100.0 + 0.1 * grid.x_of_node, at="node")
    sub = FiniteCellSubsidence(
        grid, cell_height=5.0, time_constant=0.4, keep_indices=keep_indices
    )
    void = np.where(
        (np.abs(grid.x_of_node - 560) < 25) & (grid.y_of_node > 220), 2.0, 0
    )
    sub.add_void(void, 60.0)
    return grid, sub


def test_snapshot_dims_coords_units_and_dtypes():
    grid, sub = mined_grid()
    sub.run_one_step(1.0)
    ds = grid_to_dataset(grid)
    assert set(ds.data_vars) == set(grid.at_node.keys())
    w = ds["topographic__subsidence"]
    assert w.dims == ("y", "x")
    assert_array_equal(w.values.reshape(-1), grid.at_node["topographic__subsidence"])
    assert_array_equal(ds["x"], 500.0 + 10.0 * np.arange(12))
    assert_array_equal(ds["y"], 200.0 + 10.0 * np.arange(9))
    assert ds["x"].attrs["units"] == "m" and ds["y"].attrs["axis"] == "Y"
    assert w.attrs["units"] == "m"
    assert w.attrs["long_name"].startswith("Cumulative lowering")
    assert ds["topographic__curvature"].attrs["units"] == "1/m"
    assert ds["subsidence__damage_category"].dtype == np.int8
    assert_array_equal(ds.attrs["xy_spacing"], [10.0, 10.0])
    assert_array_equal(ds.attrs["xy_of_lower_left"], [500.0, 200.0])


def test_snapshot_with_time_and_from_arrays():
    grid = RasterModelGrid((3, 4), xy_spacing=2.0)
    grid.axis_units = "km"
    ds = grid_to_dataset(
        grid, {"a": np.arange(12), "topographic__tilt": np.ones(12)}, 3.5
    )
    assert ds["a"].dims == ("time", "y", "x")
    assert_array_equal(ds["time"], [3.5])
    assert ds["time"].attrs["units"] == "yr"
    assert ds["x"].attrs["units"] == "km"
    assert ds["a"].dtype == np.arange(12).dtype
    assert "units" not in ds["a"].attrs
    assert ds["topographic__tilt"].attrs["units"] == "1"  # CF: dimensionless


def test_field_units_given_on_the_grid_win():
    grid = RasterModelGrid((3, 3))
    grid.add_ones("topographic__subsidence", at="node", units="mm")
    assert grid_to_dataset(grid)["topographic__subsidence"].attrs["units"] == "mm"


@pytest.mark.parametrize(
    "fields, time, error, match",
    [
        (["nope"], None, ValueError, "fields: no field 'nope' at node"),
        ("topographic__elevation", None, TypeError, "not a str"),
        ({"a": np.ones(5)}, None, ValueError, r"fields\['a'\] must have one value"),
        (None, "1", TypeError, "time must be a real number"),
        (None, np.nan, ValueError, "time must be finite"),
    ],
)
def test_bad_snapshot_input(fields, time, error, match):
    grid = RasterModelGrid((3, 3))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(error, match=match):
        grid_to_dataset(grid, fields, time)


def test_non_raster_grid_is_refused():
    with pytest.raises(TypeError, match="RasterModelGrid"):
        grid_to_dataset(HexModelGrid((3, 3)))


def test_time_series_round_trips_through_netcdf(tmp_path):
    grid, sub = mined_grid()
    names = ["topographic__elevation", "topographic__subsidence", *INDEX_FIELDS]
    recorder = SubsidenceRecorder(grid, names, attrs={"run": "test"})
    history = []
    for step in range(1, 5):
        sub.run_one_step(1.0)
        recorder.record(step * 1.0)
        history.append(grid.at_node["topographic__subsidence"].copy())
    ds = recorder.dataset
    assert ds["topographic__subsidence"].dims == ("time", "y", "x")
    assert_array_equal(ds["time"], [1.0, 2.0, 3.0, 4.0])
    for k, w in enumerate(history):
        assert_array_equal(ds["topographic__subsidence"].values[k].reshape(-1), w)
    # the subsidence grows from step to step (Knothe's time function)
    assert np.all(np.diff(ds["topographic__subsidence"].max(("y", "x"))) > 0)
    assert ds.attrs["run"] == "test"

    path = tmp_path / "run.nc"
    recorder.to_netcdf(path)
    with xr.open_dataset(path) as back:
        back = back.load()
    xr.testing.assert_identical(back, ds)
    assert back["subsidence__damage_category"].dtype == np.int8

    rebuilt = dataset_to_grid(back)
    assert rebuilt.shape == grid.shape and rebuilt.dx == grid.dx
    assert_array_equal(rebuilt.x_of_node, grid.x_of_node)
    for name in names:
        assert_array_equal(rebuilt.at_node[name], grid.at_node[name])
    assert rebuilt.at_node.units["topographic__curvature"] == "1/m"
    first = dataset_to_grid(back, time=0)
    assert_array_equal(first.at_node["topographic__subsidence"], history[0])


def test_recorder_keeps_copies_and_checks_time():
    grid, sub = mined_grid(keep_indices=False)
    recorder = SubsidenceRecorder(grid)
    assert recorder.fields == list(grid.at_node.keys())
    sub.run_one_step(1.0)
    recorder.record(0.0)
    saved = grid.at_node["topographic__subsidence"].copy()
    sub.run_one_step(1.0)
    assert_array_equal(
        recorder.dataset["topographic__subsidence"].values[0].reshape(-1), saved
    )
    with pytest.raises(ValueError, match="time must increase"):
        recorder.record(0.0)
    assert recorder.times.size == 1  # nothing recorded by the failed call
    recorder.record(1.0)
    grid.at_node.pop("topographic__subsidence_increment")
    with pytest.raises(
        ValueError, match="no field 'topographic__subsidence_increment'"
    ):
        recorder.record(2.0)
    assert_array_equal(recorder.times, [0.0, 1.0])
    assert recorder.dataset.sizes["time"] == 2


def test_empty_recorder_has_no_times():
    grid = RasterModelGrid((3, 4))
    grid.add_zeros("topographic__elevation", at="node")
    ds = SubsidenceRecorder(grid).dataset
    assert ds.sizes["time"] == 0 and ds["topographic__elevation"].shape == (0, 3, 4)


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"fields": ["nope"]}, ValueError, "fields: no field 'nope'"),
        ({"fields": "topographic__elevation"}, TypeError, "not a str"),
        ({"fields": ["topographic__elevation"] * 2}, ValueError, "must not repeat"),
        ({"fields": [3]}, TypeError, "fields must hold field names"),
        ({"time_units": 1}, TypeError, "time_units must be a str"),
    ],
)
def test_bad_recorder_input(kwargs, error, match):
    grid = RasterModelGrid((3, 3))
    grid.add_zeros("topographic__elevation", at="node")
    with pytest.raises(error, match=match):
        SubsidenceRecorder(grid, **kwargs)


def test_dataset_to_grid_needs_coordinates():
    with pytest.raises(ValueError, match="x and y coordinates"):
        dataset_to_grid(xr.Dataset({"a": ("n", [1.0])}))


def test_datasets_are_cf_and_keep_a_crs(tmp_path):
    import cf_xarray  # noqa: F401 (the .cf accessor)
    import rioxarray  # noqa: F401 (the .rio accessor)
    from pyproj import CRS

    grid = RasterModelGrid((3, 4), xy_spacing=10.0, xy_of_lower_left=(5e5, 4e6))
    grid.add_ones("topographic__subsidence", at="node")
    recorder = SubsidenceRecorder(grid, crs="EPSG:2180")
    recorder.record(1.0)
    recorder.to_netcdf(tmp_path / "run.nc")
    with xr.open_dataset(tmp_path / "run.nc") as ds:
        assert ds.attrs["Conventions"] == "CF-1.8"
        # years elapsed, not a CF time axis of dates (io.cf.time_attrs)
        assert ds.cf.axes == {"X": ["x"], "Y": ["y"]}
        assert ds["time"].values.tolist() == [1.0]
        assert ds.cf.grid_mapping_names == {"transverse_mercator": ["spatial_ref"]}
        assert ds.rio.crs == CRS("EPSG:2180")
        assert ds["topographic__subsidence"].attrs["units"] == "m"
    plain = grid_to_dataset(grid)
    assert plain.cf.grid_mapping_names == {} and "spatial_ref" not in plain.coords


def test_a_dataset_of_an_unfinished_run_warns(tmp_path):
    # issue 21: a run's file marked unfinished says so when it is read back
    from landlab_subsidence.io.netcdf import UnfinishedRunWarning

    grid = RasterModelGrid((3, 4))
    grid.add_zeros("topographic__elevation", at="node")
    ds = grid_to_dataset(grid, time=0.0)
    ds.attrs.update(run_status="unfinished", frames_written=0)
    with pytest.warns(UnfinishedRunWarning, match="unfinished run"):
        dataset_to_grid(ds)
    ds.attrs.update(run_status="finished", frames_written=1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        dataset_to_grid(ds)
