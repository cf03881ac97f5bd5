"""Scenarios on real data: DEMs through rioxarray, CRSs, no-data nodes, GIS output."""

import pathlib

import numpy as np
import pytest
import rasterio
import xarray as xr
from landlab import RasterModelGrid
from numpy.testing import assert_array_equal
from pyproj import CRS
from rasterio.transform import from_origin
from scenario_support import small
from scenario_support import write

from landlab_subsidence.io.gis import GIS_KINDS
from landlab_subsidence.io.gis import gis_path
from landlab_subsidence.io.raster import read_raster
from landlab_subsidence.io.raster import square_spacing
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import build_model
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario

DATA = pathlib.Path(__file__).parent.parent / "data"
UTM = CRS("EPSG:32613")


def dem_scenario(kind, file, **topography):
    spec = small()
    spec.pop("grid")
    spec["topography"] = {"kind": kind, "file": file, **topography}
    spec["seams"]["main"]["roof_elevation"] = 20.0
    return spec


def write_tif(path, data, transform, crs="EPSG:32613", nodata=None):
    data = np.asarray(data, dtype=np.float32)
    data = data[np.newaxis] if data.ndim == 2 else data
    with rasterio.open(
        path, "w", driver="GTiff", height=data.shape[1], width=data.shape[2],
        count=data.shape[0], dtype=data.dtype, crs=crs, transform=transform,
        nodata=nodata,
    ) as dst:
        dst.write(data)


def asymmetric_dem(rows=20, cols=24):
    """North-up: higher to the north and the east, a bump in the north-west."""
    r, c = np.mgrid[0:rows, 0:cols]
    z = 100.0 + 0.5 * c + 1.0 * (rows - 1 - r)
    z[1, 1] = 150.0
    return z


def test_a_geotiff_dem_runs_in_its_crs(tmp_path):
    dem = asymmetric_dem()
    transform = from_origin(500000.0, 4100200.0, 10.0, 10.0)
    write_tif(tmp_path / "dem.tif", dem, transform)
    spec = dem_scenario("raster", "dem.tif")
    spec["sources"]["p1"].update(x=[500060.0, 500160.0], y=[4100050.0, 4100140.0])
    ds = run_scenario(write(tmp_path, spec), output=tmp_path / "out")
    # the file's rows, south-up; the bump at the north-west corner
    z0 = ds["topographic__elevation"].isel(time=0).values
    assert_array_equal(z0, dem[::-1])
    assert z0[-2, 1] == 150.0
    assert_array_equal(ds.x, 500005.0 + 10.0 * np.arange(24))
    assert_array_equal(ds.y, 4100005.0 + 10.0 * np.arange(20))
    assert ds.rio.crs == UTM
    assert float(ds["topographic__subsidence"][-1].max()) > 0.5
    # the GeoTIFFs sit on the DEM's cells, in its CRS, with the final state
    out = tmp_path / "out"
    final = {
        "subsidence.tif": ds["topographic__subsidence"][-1].values,
        "topography.tif": ds["topographic__elevation"][-1].values,
        "damage.tif": ds["subsidence__damage_category"][-1].values,
    }
    for kind, values in final.items():
        with rasterio.open(gis_path(out, "small", kind)) as src:
            assert src.crs == UTM and src.transform == transform, kind
            assert_array_equal(src.read(1)[::-1], values.astype(src.dtypes[0]))
    assert gis_path(out, "small", "contours.gpkg").stat().st_size > 0


def test_band_and_crs_errors(tmp_path):
    transform = from_origin(500000.0, 4100200.0, 10.0, 10.0)
    dem = asymmetric_dem()
    write_tif(tmp_path / "two.tif", np.stack([dem, dem + 50.0]), transform)
    spec = dem_scenario("raster", "two.tif", band=2)
    spec["sources"]["p1"].update(x=[500060.0, 500160.0], y=[4100050.0, 4100140.0])
    model = build_model(load_scenario(write(tmp_path, spec)))
    assert model.grid.at_node["topographic__elevation"].max() == dem.max() + 50.0
    assert model.crs == UTM
    spec["topography"]["band"] = 3
    with pytest.raises(
        ScenarioError,
        match=r"\[topography\] band: band 3 does not exist \(the file has 2\)",
    ):
        build_model(load_scenario(write(tmp_path, spec)))
    for crs, message in [
        ("EPSG:999999", r'crs: not a CRS pyproj knows \(.*\), got "EPSG:999999"'),
        ("EPSG:4326", r"crs: WGS 84 is geographic \(degrees\)"),
        ("EPSG:2227", r"crs: NAD83 / California zone 3 \(ftUS\) is in US survey foot"),
    ]:
        spec["topography"].update(band=1, crs=crs)
        with pytest.raises(ScenarioError, match=r"\[topography\] " + message):
            load_scenario(spec)


def geographic_dem(path):
    # 0.0005 degree cells (about 40 m x 56 m) near 105.5 W, 37.1 N (UTM 13)
    lon0, lat0, cell = -105.5, 37.1, 0.0005
    r, c = np.mgrid[0:30, 0:40]
    lon = lon0 + cell * (c + 0.5)
    lat = lat0 - cell * (r + 0.5)
    z = 2000.0 + 2000.0 * (lon - lon0) + 1000.0 * (lat - lat0)
    write_tif(path, z, from_origin(lon0, lat0, cell, cell), crs="EPSG:4326")


def test_a_geographic_dem_is_refused_or_reprojected(tmp_path):
    geographic_dem(tmp_path / "geo.tif")
    spec = dem_scenario("raster", "geo.tif")
    spec["seams"]["main"]["roof_elevation"] = 1900.0
    with pytest.raises(
        ScenarioError,
        match=r"\[topography\] file 'geo.tif' is in EPSG:4326, which is geographic "
        r"\(degrees\); .* give crs = \"EPSG:...\"",
    ):
        build_model(load_scenario(write(tmp_path, spec)))
    spec["topography"]["crs"] = "EPSG:32613"
    scenario = load_scenario(write(tmp_path, spec))
    from pyproj import Transformer

    to_utm = Transformer.from_crs("EPSG:4326", "EPSG:32613", always_xy=True)
    x, y = to_utm.transform(-105.49, 37.093)
    spec["sources"]["p1"].update(x=[x - 150.0, x + 150.0], y=[y - 100.0, y + 100.0])
    model = build_model(load_scenario(write(tmp_path, spec)))
    assert model.crs == UTM
    spacing = square_spacing(read_raster(tmp_path / "geo.tif"), "EPSG:32613")
    assert model.grid.dx == model.grid.dy == pytest.approx(spacing, rel=1e-12)
    assert scenario.spec["topography"]["crs"] == "EPSG:32613"
    spec["topography"]["spacing"] = 25.0
    model = build_model(load_scenario(write(tmp_path, spec)))
    assert model.grid.dx == 25.0


def test_netcdf_and_esri_ascii_dems_keep_their_crs(tmp_path):
    import rioxarray  # noqa: F401 (the .rio accessor)

    grid = RasterModelGrid((20, 24), xy_spacing=10.0, xy_of_lower_left=(5e5, 4.1e6))
    z = 60.0 + 0.05 * (grid.x_of_node - 5e5)
    da = xr.DataArray(
        z.reshape(grid.shape),
        dims=("y", "x"),
        coords={"y": grid.y_of_node[::24], "x": grid.x_of_node[:24]},
        name="topographic__elevation",
    ).rio.write_crs("EPSG:2180")
    da.to_dataset().to_netcdf(tmp_path / "dem.nc")
    spec = dem_scenario("netcdf", "dem.nc")
    spec["sources"]["p1"].update(x=[500060.0, 500160.0], y=[4100050.0, 4100140.0])
    model = build_model(load_scenario(write(tmp_path, spec)))
    assert model.crs == CRS("EPSG:2180")
    assert_array_equal(model.grid.at_node["topographic__elevation"], z)

    from landlab.io import esri_ascii

    grid.add_field("topographic__elevation", z, at="node")
    with open(tmp_path / "dem.asc", "w") as stream:
        esri_ascii.dump(grid, stream, name="topographic__elevation", at="node")
    # GIS software writes the CRS of an ESRI ASCII grid beside it, in ESRI WKT
    (tmp_path / "dem.prj").write_text(UTM.to_wkt("WKT1_ESRI"))
    spec["topography"] = {"kind": "esri_ascii", "file": "dem.asc"}
    model = build_model(load_scenario(write(tmp_path, spec)))
    assert model.crs.to_epsg() == 32613
    # without a .prj it has the scenario's
    (tmp_path / "dem.prj").unlink()
    spec["topography"]["crs"] = "EPSG:2180"
    assert build_model(load_scenario(write(tmp_path, spec))).crs == CRS("EPSG:2180")


# -- a catchment DEM with no-data ----------------------------------------------------
def hugo_spec(tmp_path):
    (tmp_path / "hugo_site.asc").write_text((DATA / "hugo_site.asc").read_text())
    spec = dem_scenario("esri_ascii", "hugo_site.asc", crs="EPSG:32613")
    # under the west of the catchment, reaching into the no-data outside it
    spec["sources"]["p1"] = {
        "type": "panel", "x": [100.0, 400.0], "y": [150.0, 350.0],
        "roof_elevation": 1500.0, "thickness": 2.0, "start": 0.0, "end": 2.0,
    }
    spec["seams"] = {}
    spec["processes"] = {
        "flow": {
            "flow_director": "D8",
            "depression_finder": "DepressionFinderAndRouter",
        },
        "diffusion": {"linear_diffusivity": 0.05},
    }
    spec["output"]["maps"] = True
    return spec


def test_a_catchment_dem_with_nodata_runs(tmp_path):
    from landlab.io import esri_ascii

    raw = esri_ascii.loads((DATA / "hugo_site.asc").read_text(), name="z")
    nodata = raw.at_node["z"] == -9999.0
    assert nodata.sum() == 2028
    spec = hugo_spec(tmp_path)
    path = write(tmp_path, spec)
    model = build_model(load_scenario(path))
    assert_array_equal(model.nodata, nodata)
    grid = model.grid
    assert np.all(grid.status_at_node[nodata] == grid.BC_NODE_IS_CLOSED)
    assert model.subsidence.nodata_value == -9999.0

    ds = run_scenario(path, output=tmp_path / "out")
    mask = nodata.reshape(grid.shape)
    for name, var in ds.data_vars.items():
        # the state a run resumes from is the model's own, exact everywhere
        if var.dims == ("time", "y", "x") and not name.startswith("state__"):
            assert np.all(np.isnan(var.values[:, mask])), name
            assert not np.any(np.isnan(var.values[:, ~mask])), name
    # the budget closes with its no-data term, and each term is what the
    # maps hold; the panel's void is all there although part lies outside
    # the catchment
    b = {k[8:]: float(ds[k][-1]) for k in ds.data_vars if k.startswith("budget__")}
    assert b["nodata"] > 0.0
    assert b["void"] == pytest.approx(300.0 * 200.0 * 2.0, rel=1e-12)
    total = b["absorbed"] + b["subsided"] + b["outside"] + b["nodata"] + b["pending"]
    assert total == pytest.approx(b["void"], rel=1e-12)
    w = ds["topographic__subsidence"][-1].values
    assert np.nansum(w) * 100.0 == pytest.approx(b["subsided"], rel=1e-12)
    z0 = ds["topographic__elevation"][0].values
    assert_array_equal(z0[~mask], raw.at_node["z"].reshape(grid.shape)[~mask])
    # the GIS files hold no data there too
    out = tmp_path / "out"
    with rasterio.open(gis_path(out, "small", "subsidence.tif")) as src:
        band = src.read(1)[::-1]
        assert_array_equal(np.isnan(band), mask)
        assert src.crs == UTM
    with rasterio.open(gis_path(out, "small", "damage.tif")) as src:
        assert src.nodata == 255
        assert_array_equal(src.read(1)[::-1] == 255, mask)
    for kind in GIS_KINDS:
        assert gis_path(out, "small", kind).exists()
    assert (out / "small_topography.png").stat().st_size > 0


def test_a_cover_needs_a_dem_without_nodata(tmp_path):
    spec = hugo_spec(tmp_path)
    spec["cover"] = {"soil_depth": 20.0}
    spec["sources"] = {"drop": {"type": "bedrock_drop", "x": [100.0, 300.0],
                                "y": [100.0, 300.0], "throw": 1.0}}
    spec["processes"] = {}
    with pytest.raises(ScenarioError, match=r"\[cover\] the DEM has 2028 no-data"):
        build_model(load_scenario(write(tmp_path, spec)))


def test_documented_geotiff_examples_build(tmp_path):
    """docs/guide/gis.md's [topography] tables of a GeoTIFF DEM, on DEMs made here."""
    import tomllib

    text = (pathlib.Path(__file__).parents[2] / "docs/guide/gis.md").read_text()
    blocks = [b.split("```", 1)[0] for b in text.split("```toml\n")[1:]]
    tables = [tomllib.loads(b)["topography"] for b in blocks if 'kind = "raster"' in b]
    assert [t["file"] for t in tables] == ["dem.tif", "srtm.tif"]
    write_tif(
        tmp_path / "dem.tif",
        asymmetric_dem(),
        from_origin(400000.0, 5000200.0, 10.0, 10.0),
        crs="EPSG:32633",
    )
    # 15.0 E, 45.1 N, in UTM 33N
    write_tif(
        tmp_path / "srtm.tif",
        asymmetric_dem(40, 60),
        from_origin(15.0, 45.1, 0.0003, 0.0003),
        crs="EPSG:4326",
    )
    for table, dx in zip(tables, (10.0, 30.0), strict=True):
        spec = dem_scenario(**table)
        spec["sources"] = {}
        model = build_model(load_scenario(write(tmp_path, spec)))
        assert model.crs == CRS("EPSG:32633")
        assert model.grid.dx == dx


def test_contour_levels_and_no_gis_files(tmp_path):
    import pyogrio.raw

    spec = small(**{"output__contours": [0.05, 0.5]})
    run_scenario(spec, output=tmp_path / "a")
    layer = pyogrio.raw.read(
        gis_path(tmp_path / "a", "small", "contours.gpkg"), layer="subsidence_contours"
    )
    assert layer[3][0].tolist() == [0.05, 0.5]
    spec = small(**{"output__gis": False})
    run_scenario(spec, output=tmp_path / "b")
    assert sorted(p.name for p in (tmp_path / "b").iterdir()) == ["small.nc"]
    with pytest.raises(ScenarioError, match=r"\[output\] contours\[0\]: Input should "):
        load_scenario(small(**{"output__contours": [-1.0]}))
