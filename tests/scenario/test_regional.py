"""The regional command: run's result by the chunked engine, its outputs, its resume."""

import json

import pytest
import rasterio
import xarray as xr
import zarr
from numpy.testing import assert_allclose

from landlab_subsidence.cli import main
from landlab_subsidence.fields import BUDGET
from landlab_subsidence.io.raster import write_geotiff
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import build_model
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario
from landlab_subsidence.scenario.regional import run_regional
from landlab_subsidence.scenario.run import InputChangedError
from landlab_subsidence.scenario.run import OutputExistsError
from landlab_subsidence.scenario.schema import Scenario

CHUNKS = 25  # nodes: thinner than the voids' reach (the halo, about 40 here)


def district(**changes):
    """Two seams, three panels taken out at once at the start, under hills;
    Knothe's time function over three steps (a step's propagation, then the
    shares of the pending subsidence)."""
    spec = {
        "title": "district",
        "grid": {"shape": [100, 110], "spacing": 10.0, "crs": "EPSG:32633"},
        "topography": {"kind": "hills", "base": 200.0, "relief": 20.0, "seed": 3},
        "subsidence": {
            "cell_height": 10.0,
            "subsidence_factor": 0.85,
            "time_constant": 0.6,
        },
        "time": {"dt": 1.0, "steps": 3},
        "seams": {
            "upper": {"roof_elevation": 120.0, "thickness": 2.0},
            "lower": {"roof_elevation": 60.0, "thickness": 1.5},
        },
        "sources": {
            "a": {"type": "panel", "seam": "upper", "x": [150.0, 450.0],
                  "y": [200.0, 600.0]},
            "b": {"type": "panel", "seam": "upper", "x": [600.0, 900.0],
                  "y": [150.0, 450.0]},
            "c": {"type": "panel", "seam": "lower", "x": [300.0, 800.0],
                  "y": [550.0, 800.0]},
        },  # fmt: skip
        "output": {"name": "district", "maps": False, "gis": False},
    }
    for table, values in changes.items():
        spec[table] = {**spec.get(table, {}), **values}
    return spec


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """run's final subsidence (north first, as the store has it) and budget."""
    folder = tmp_path_factory.mktemp("run")
    ds = run_scenario(district(), output=folder)
    w = ds["topographic__subsidence"].isel(time=-1).sortby("y", ascending=False)
    budget = {key: float(ds[f"budget__{key}"][-1]) for key in BUDGET}
    return w, budget


def _stored(folder, name="district"):
    return xr.open_zarr(folder / f"{name}.zarr", consolidated=False,
                        decode_coords="all")  # fmt: skip


def _dem(folder, kind, spec=None):
    """The land surface of ``spec`` (the district's) as a GeoTIFF or a Zarr
    store, and its scenario reading it."""
    spec = district() if spec is None else spec
    model = build_model(load_scenario(spec))
    grid = model.grid
    z = grid.at_node["topographic__elevation"]
    if kind == "raster":
        write_geotiff(folder / "dem.tif", grid, z, crs="EPSG:32633")
        topography = {"kind": "raster", "file": "dem.tif"}
    else:
        from landlab_subsidence.io.raster import grid_to_raster

        dem = grid_to_raster(grid, z, crs="EPSG:32633").rename("elevation")
        dem.to_dataset().to_zarr(folder / "dem.zarr")
        topography = {"kind": "zarr", "file": "dem.zarr", "name": "elevation"}
    spec = {**spec, "topography": topography}
    del spec["grid"]
    path = folder / "district.toml"
    return spec, path


def _toml(spec, path, table=()):
    """``spec`` as a TOML file (its tables of numbers, strings and lists)."""
    lines = []
    values = {k: v for k, v in spec.items() if not isinstance(v, dict)}
    if table and values:
        lines.append(f"[{'.'.join(table)}]")
    lines += [f"{key} = {json.dumps(value)}" for key, value in values.items()]
    text = "\n".join(lines) + "\n" if lines else ""
    for key, value in spec.items():
        if isinstance(value, dict):
            text += _toml(value, None, (*table, key))
    if path is None:
        return text
    path.write_text(text)
    return path


def _close_to_run(folder, reference):
    """The store's subsidence is run's to 1e-9 of the peak."""
    expected, _ = reference
    w = _stored(folder)["topographic__subsidence"]
    peak = float(expected.max())
    assert peak > 0.5
    assert_allclose(w.y.values, expected.y.values, rtol=0, atol=0)
    assert_allclose(w.values, expected.values, rtol=0, atol=1e-9 * peak)
    return w


def test_regional_equals_run_and_writes_a_cog(reference, tmp_path):
    # panels taken out at once: run propagates them in its first step over
    # the ground before mining, as the regional command does, and brings
    # the same shares up by the end; the DEM a GeoTIFF read by chunk, the
    # chunks thinner than the voids' reach
    spec, _ = _dem(tmp_path, "raster")
    scenario = Scenario(load_scenario(spec).spec, "district.toml", tmp_path)
    done = run_regional(scenario, tmp_path, chunks=CHUNKS, scheduler="synchronous")
    # the engine's blocks thinner than the grid, its chunks than the reach
    assert CHUNKS < done.halo < min(done.shape) / 2
    w = _close_to_run(tmp_path, reference)
    budget = reference[1]
    assert done.peak == pytest.approx(float(w.max()), rel=1e-12)
    # the budget as run keeps it, to round-off of the void
    for key in BUDGET:
        assert done.budget[key] == pytest.approx(
            budget[key], abs=1e-9 * budget["void"]
        ), key
    assert budget["pending"] > 0.1 * budget["void"]

    store, cog, picture = done.files
    ds = _stored(tmp_path)
    assert w.dims == ("y", "x") and w.attrs["units"] == "m"
    assert ds["x"].attrs["standard_name"] == "projection_x_coordinate"
    assert ds["y"].attrs["standard_name"] == "projection_y_coordinate"
    # the CF grid mapping as stored
    raw = zarr.open_group(str(store))
    assert raw["topographic__subsidence"].attrs["grid_mapping"] == "spatial_ref"
    assert "crs_wkt" in raw["spatial_ref"].attrs
    assert ds.rio.crs.to_epsg() == 32633
    assert ds.attrs["regional_status"] == "finished"
    assert w.encoding["chunks"] == (CHUNKS, CHUNKS)
    with rasterio.open(cog) as source:
        assert source.tags(ns="IMAGE_STRUCTURE")["LAYOUT"] == "COG"
        assert source.profile["tiled"]
        assert source.overviews(1)  # the map's source
        assert source.crs.to_epsg() == 32633
        values = source.read(1)
        bounds = source.bounds
    # north-up, the same values, placed where the nodes' cells are
    assert_allclose(values, w.values, rtol=0, atol=0)
    assert bounds.left == float(ds.x[0]) - 5.0
    assert bounds.top == float(ds.y[0]) + 5.0
    assert picture.stat().st_size > 10_000


def test_processes_are_refused(tmp_path):
    spec = district(processes={"diffusion": {"linear_diffusivity": 0.01}})
    with pytest.raises(ScenarioError, match=r"\[processes.diffusion\] .*in-memory"):
        run_regional(spec, tmp_path / "out", scheduler="synchronous")
    assert not (tmp_path / "out").exists()


def test_resume_by_band(reference, tmp_path):
    spec, path = _dem(tmp_path, "raster")
    _toml(spec, path)
    bands = []

    def stop(band):
        bands.append(band)
        if len(bands) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_regional(path, tmp_path, chunks=CHUNKS, scheduler="synchronous",
                     on_band=stop)  # fmt: skip
    attrs = zarr.open_group(str(tmp_path / "district.zarr")).attrs
    assert attrs["regional_status"] == "unfinished"
    assert [tuple(b) for b in json.loads(attrs["regional_bands"])] == bands
    with pytest.raises(OutputExistsError, match="--resume"):
        run_regional(path, tmp_path, chunks=CHUNKS, scheduler="synchronous")
    again = []
    resumed = run_regional(path, tmp_path, chunks=CHUNKS, scheduler="synchronous",
                           resume=True, on_band=again.append)  # fmt: skip
    # the bands written before are not written again, and the store is whole
    assert resumed.bands_computed == resumed.bands - 2 == len(again) > 0
    assert not set(again) & set(bands)
    _close_to_run(tmp_path, reference)
    # the DEM changed since: the bands written would not be the same
    with rasterio.open(tmp_path / "dem.tif", "r+") as dem:
        dem.write(dem.read(1) + 1.0, 1)
    with pytest.raises(InputChangedError, match="dem.tif changed"):
        run_regional(path, tmp_path, chunks=CHUNKS, scheduler="synchronous",
                     resume=True)  # fmt: skip


def test_command_on_a_running_cluster(dask_client, tmp_path, capsys):
    # one panel under flat ground (a short reach, few blocks: the cluster's
    # overhead a task is what this costs), its DEM a Zarr store
    spec = district(grid={"shape": [30, 40]},
                    topography={"kind": "flat", "base": 200.0})  # fmt: skip
    del spec["topography"]["relief"], spec["topography"]["seed"]
    spec["sources"] = {"a": {"type": "panel", "seam": "upper",
                             "x": [80.0, 250.0], "y": [60.0, 220.0]}}  # fmt: skip
    spec, path = _dem(tmp_path, "zarr", spec)
    _toml(spec, path)
    # run reads the Zarr DEM too (into memory), and records its digest
    ds = run_scenario(path, output=tmp_path / "run")
    assert "dem.zarr" in json.loads(ds.attrs["input_sha256"])
    expected = ds["topographic__subsidence"].isel(time=-1).values[::-1]
    status = main(["regional", str(path), "--chunks", "16", "--scheduler",
                   dask_client.scheduler.address, "--output", str(tmp_path / "out"),
                   "--no-progress"])  # fmt: skip
    out = capsys.readouterr().out
    assert status == 0, out
    assert "regional: 30 x 40 grid at 3 yr" in out and "pending" in out
    w = _stored(tmp_path / "out")["topographic__subsidence"].values
    assert expected.max() > 0.5
    assert_allclose(w, expected, rtol=0, atol=1e-9 * expected.max())
    assert main(["regional", str(path), "--output", str(tmp_path / "out")]) == 2
    assert "exists" in capsys.readouterr().err


def test_a_datum_in_the_scenario_is_the_regional_and_the_runs(tmp_path):
    # [subsidence] top and band_floor: the chunked engine's medium is the
    # component's, so regional is run's again (and differs from the medium
    # without a datum, which anchors at the hills' top)
    datum = {"top": 240.0, "band_floor": 160.0}
    spec = district(subsidence={**district()["subsidence"], **datum})
    ds = run_scenario(spec, output=tmp_path / "run")
    w = ds["topographic__subsidence"].isel(time=-1).sortby("y", ascending=False)
    scenario = Scenario(load_scenario(spec).spec, "district.toml", tmp_path)
    run_regional(scenario, tmp_path, chunks=CHUNKS, scheduler="synchronous")
    stored = _stored(tmp_path)["topographic__subsidence"]
    peak = float(w.max())
    assert peak > 0.5
    assert_allclose(stored.values, w.values, rtol=0, atol=1e-9 * peak)
    plain = run_scenario(district(), output=tmp_path / "plain")
    other = plain["topographic__subsidence"].isel(time=-1).sortby("y", ascending=False)
    assert float(abs(other - w).max()) > 1e-4 * peak
