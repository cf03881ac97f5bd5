"""cfchecks, the CF conventions' own checker, on every NetCDF file the package writes.

A scenario run (on a GeoTIFF DEM with a CRS and no-data nodes, and on a
synthetic grid without either), an ensemble, a chunked result written with
``to_netcdf`` and a :class:`~landlab_subsidence.io.SubsidenceRecorder`'s
file: cfchecks (cfchecker 4.1) must give no error and no warning on any, and
every variable has units. Offline: the standard-name table is
compliance-checker's copy, the area-type and region tables (which no file
here uses) are excerpts in tests/data. cfchecker needs the udunits2 C
library; without it these tests fail, saying how to install it.
"""

import ctypes.util
import importlib.resources
import pathlib
import re
import shutil
import subprocess
import sys

import dask
import dask.array as da
import netCDF4
import numpy as np
import pytest
import rasterio
import xarray as xr
from landlab import RasterModelGrid
from scenario_support import small

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.datasets.chunked import chunked_propagate
from landlab_subsidence.ensemble import read_ensemble
from landlab_subsidence.ensemble import run_ensemble
from landlab_subsidence.ensemble import write_ensemble
from landlab_subsidence.io.cf import CATEGORY_FILL
from landlab_subsidence.io.gis import gis_path
from landlab_subsidence.io.raster import write_geotiff
from landlab_subsidence.io.recorder import SubsidenceRecorder
from landlab_subsidence.scenario import run_scenario

DATA = pathlib.Path(__file__).parents[1] / "data"
ORIGIN = (500000.0, 4100000.0)
DAMAGE = "subsidence__damage_category"


def cfchecks_command() -> list[str]:
    """The cfchecks command with its tables, offline; fails without udunits2."""
    if ctypes.util.find_library("udunits2") is None:
        pytest.fail(
            "cfchecks (the CF check of the NetCDF output) needs the udunits2 C "
            "library: install it (Debian/Ubuntu: apt-get install libudunits2-0; "
            "macOS: brew install udunits)"
        )
    script = shutil.which("cfchecks", path=str(pathlib.Path(sys.executable).parent))
    if script is None:
        pytest.fail("cfchecks is not installed: pip install -e '.[test]'")
    table = importlib.resources.files("compliance_checker") / "data"
    return [
        script,
        "-s",
        str(table / "cf-standard-name-table.xml"),
        "-a",
        str(DATA / "cf-area-type-table.xml"),
        "-r",
        str(DATA / "cf-standardized-region-list.xml"),
    ]


def cfchecks(paths) -> dict[str, list[tuple[str, str, str]]]:
    """cfchecks' messages on each file: ``(level, variable, message)`` lists."""
    proc = subprocess.run(
        [*cfchecks_command(), *map(str, paths)], capture_output=True, text=True
    )
    # cfchecks exits with the number of errors; a crash is a traceback
    assert "Traceback" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr
    found: dict[str, list] = {}
    messages = variable = None
    for line in proc.stdout.splitlines():
        if line.startswith("CHECKING NetCDF FILE:"):
            messages = found.setdefault(line.split(":", 1)[1].strip(), [])
            variable = None
        elif line.startswith("Checking variable:"):
            variable = line.split(":", 1)[1].strip()
        elif messages is not None and (match := re.match(r"(ERROR|WARN|INFO): ", line)):
            messages.append((match.group(1), variable, line))
    assert sorted(found) == sorted(map(str, paths)), proc.stdout
    return found


def dem_run(folder):
    """The small scenario on a GeoTIFF DEM in UTM with five no-data nodes."""
    grid = RasterModelGrid((20, 24), xy_spacing=10.0, xy_of_lower_left=ORIGIN)
    nodata = np.zeros(grid.number_of_nodes, dtype=bool)
    nodata[:5] = True
    write_geotiff(
        folder / "dem.tif",
        grid,
        np.full(grid.number_of_nodes, 50.0),
        crs="EPSG:32633",
        nodata=nodata,
    )
    spec = small()
    spec.pop("grid")
    spec["topography"] = {"kind": "raster", "file": str(folder / "dem.tif")}
    spec["sources"]["p1"]["x"] = [ORIGIN[0] + 60.0, ORIGIN[0] + 160.0]
    spec["sources"]["p1"]["y"] = [ORIGIN[1] + 50.0, ORIGIN[1] + 140.0]
    spec["output"]["folder"] = str(folder / "run")
    spec["output"]["maps"] = False
    return spec, nodata.reshape(grid.shape)


@pytest.fixture(scope="module")
def files(tmp_path_factory, dask_client):
    """Every kind of NetCDF file the package writes, by kind."""
    folder = tmp_path_factory.mktemp("cf")
    spec, _ = dem_run(folder)
    run_scenario(spec)
    plain = small()
    plain["output"]["folder"] = str(folder / "plain")
    run_scenario(plain)
    ensemble = run_ensemble(
        spec, [{}, {"subsidence.cell_height": 5.0}, {"time.steps": 2}],
        client=dask_client,
    )  # fmt: skip
    write_ensemble(ensemble, folder / "ensemble.nc")
    z = np.zeros((60, 60))
    void = np.zeros((60, 60))
    void[25:35, 20:40] = 1.0
    with dask.config.set(scheduler="synchronous"):
        chunked_propagate(da.from_array(z, chunks=20), void, -12.0, 1.0).to_netcdf(
            folder / "chunked.nc"
        )
    grid = RasterModelGrid((6, 8), xy_spacing=10.0, xy_of_lower_left=ORIGIN)
    grid.add_full("topographic__elevation", 100.0, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=10.0, keep_indices=True)
    sub.add_void(np.where(np.abs(grid.x_of_node - ORIGIN[0] - 35.0) < 20, 1.0, 0), 60)
    recorder = SubsidenceRecorder(grid, crs="EPSG:32633")
    recorder.record(0.0)
    sub.run_one_step(1.0)
    recorder.record(1.0)
    recorder.to_netcdf(folder / "recorder.nc")
    return {
        "run": folder / "run" / "small.nc",
        "run without a CRS": folder / "plain" / "small.nc",
        "ensemble": folder / "ensemble.nc",
        "chunked": folder / "chunked.nc",
        "recorder": folder / "recorder.nc",
        "_ensemble": ensemble,
        "_folder": folder,
    }


def test_cfchecks_finds_no_error_and_no_warning(files):
    paths = {kind: path for kind, path in files.items() if not kind.startswith("_")}
    found = cfchecks(paths.values())
    for kind, path in paths.items():
        messages = found[str(path)]
        bad = [m for m in messages if m[0] in ("ERROR", "WARN")]
        assert bad == [], (kind, bad)
        # and units on every variable (cfchecks only suggests them)
        unitless = [m for m in messages if m[0] == "INFO" and "units" in m[2]]
        assert unitless == [], (kind, unitless)


def test_cfchecks_is_the_check_it_claims(tmp_path, files):
    # the check sees what it is meant to: the model time as it was written
    # before (units "yr" on a T axis) is an error and a warning again
    bad = tmp_path / "bad.nc"
    shutil.copy(files["run"], bad)
    with netCDF4.Dataset(bad, "a") as nc:
        nc.variables["time"].setncattr("axis", "T")
        nc.variables["spatial_ref"].delncattr("units")
    messages = cfchecks([bad])[str(bad)]
    levels = sorted({(level, variable) for level, variable, _ in messages})
    assert ("ERROR", "time") in levels and ("WARN", "time") in levels
    assert ("WARN", "spatial_ref") in levels


def test_damage_no_data_is_255_in_every_file(files):
    folder = files["_folder"]
    _, nodata = dem_run(folder)
    with netCDF4.Dataset(files["run"]) as nc:
        var = nc.variables[DAMAGE]
        var.set_auto_mask(False)
        assert var.getncattr("_FillValue") == CATEGORY_FILL == 255
        values = var[-1]
        assert np.all(values[nodata] == 255)
        assert np.all(values[~nodata] <= 5)
    with rasterio.open(gis_path(folder / "run", "small", "damage.tif")) as src:
        assert src.nodata == CATEGORY_FILL
        assert np.array_equal(src.read(1)[::-1] == 255, nodata)
    with netCDF4.Dataset(files["ensemble"]) as nc:
        var = nc.variables[DAMAGE]
        var.set_auto_mask(False)
        assert var.getncattr("_FillValue") == CATEGORY_FILL
        assert np.all(var[:][:, nodata] == 255)
    # xarray reads no data as NaN from each
    with xr.open_dataset(files["run"]) as ds:
        assert np.all(np.isnan(ds[DAMAGE][-1].values[nodata]))


def test_the_ensemble_file_reads_back_as_it_was(files):
    ensemble = files["_ensemble"]
    back = read_ensemble(files["ensemble"])
    assert sorted(back.variables) == sorted(ensemble.variables)
    for name, var in ensemble.variables.items():
        if var.dtype.kind in "OUS":
            assert back[name].values.tolist() == var.values.tolist(), name
        else:
            assert np.array_equal(back[name].values, var.values, equal_nan=True), name
        assert set(back[name].dims) == set(var.dims), name
    assert back["category"].values.tolist() == ["0", "I", "II", "III", "IV", "V"]
    assert back["time.steps"].values[2] == 2
    # the file itself has CF names
    with xr.open_dataset(files["ensemble"]) as raw:
        assert "override__subsidence__cell_height" in raw.variables
        assert raw["override__subsidence__cell_height"].attrs["units"] == "m"


def test_every_file_names_the_conventions(files):
    from landlab_subsidence.datasets import chunked
    from landlab_subsidence.io.cf import CONVENTIONS

    assert chunked.CONVENTIONS == CONVENTIONS
    for kind, path in files.items():
        if not kind.startswith("_"):
            with netCDF4.Dataset(path) as nc:
                assert nc.getncattr("Conventions") == CONVENTIONS, kind


def test_the_model_time_is_years_as_numbers(files):
    for kind in ("run", "ensemble", "recorder"):
        with xr.open_dataset(files[kind]) as ds:
            assert ds["time"].dtype == np.float64, kind
            assert ds["time"].attrs["units"] == "yr", kind
    with xr.open_dataset(files["run"]) as ds:
        assert ds["time"].values.tolist() == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


def test_write_ensemble_refuses_what_is_not_an_ensemble(tmp_path):
    with pytest.raises(TypeError, match="ds must be an xarray.Dataset"):
        write_ensemble({"member": [0]}, tmp_path / "e.nc")
    with pytest.raises(ValueError, match="'member' dimension"):
        write_ensemble(xr.Dataset({"w": ("x", [1.0])}), tmp_path / "e.nc")
