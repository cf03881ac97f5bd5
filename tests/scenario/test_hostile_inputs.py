"""Hostile inputs to the scenario loader: each a clean, one-line error.

Files that are not what they claim (Latin-1 text, a CSV as a plan, a run's
own output as a DEM, an untagged no-data value of -3e38), nesting that would
exhaust the recursion limit, and sizes that would exhaust the memory (a grid
of 10^10 nodes, a DEM resampled to 1 cm, 10^9 steps, an ensemble of 10^6
members): each is a :class:`ScenarioError` (for an ensemble's members file,
the ValueError of :func:`read_members`) naming the file, the table and the
key, raised before anything is built or allocated, with no traceback from
inside numpy, GDAL or Landlab chained to it.
"""

import copy
import traceback

import numpy as np
import pytest
from landlab import RasterModelGrid
from scenario_support import small
from scenario_support import toml_text
from scenario_support import write

from landlab_subsidence.ensemble import read_members
from landlab_subsidence.io.raster import write_geotiff
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import build_model
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario
from landlab_subsidence.scenario.schema import MAX_NODES
from landlab_subsidence.scenario.schema import MAX_STEPS
from landlab_subsidence.scenario.schema import make_source
from landlab_subsidence.sources import Seam

ORIGIN = (500000.0, 5540000.0)


def assert_clean(err, *words):
    """One line naming ``words``; raised from the package, nothing chained."""
    message = str(err)
    assert "\n" not in message, message
    for word in words:
        assert word in message, (word, message)
    frames = traceback.extract_tb(err.__traceback__)
    assert "landlab_subsidence" in frames[-1].filename, frames[-1]
    assert err.__cause__ is None
    assert err.__context__ is None or err.__suppress_context__
    # as a user sees it: no frame of numpy, GDAL or Landlab
    shown = "".join(traceback.format_exception(err))
    for package in ("numpy", "landlab/", "rasterio", "xarray", "pydantic"):
        assert f"site-packages/{package}" not in shown, shown


def on_dem(folder, values=None, kind="raster", nodata=None, fill=np.nan, **topo):
    """The small scenario on a 20 x 24 DEM of 10 m cells, its panel inside."""
    grid = RasterModelGrid((20, 24), xy_spacing=10.0, xy_of_lower_left=ORIGIN)
    z = np.full(grid.number_of_nodes, 50.0) if values is None else values(grid)
    path = folder / "dem.tif"
    write_geotiff(path, grid, z, crs="EPSG:32633", nodata=nodata, fill=fill)
    spec = small()
    spec.pop("grid")
    spec["topography"] = {"kind": kind, "file": str(path), **topo}
    spec["sources"]["p1"]["x"] = [ORIGIN[0] + 60.0, ORIGIN[0] + 160.0]
    spec["sources"]["p1"]["y"] = [ORIGIN[1] + 50.0, ORIGIN[1] + 140.0]
    return spec


def own_output(folder):
    """The small scenario's own NetCDF output, as its topography."""
    spec = small()
    spec["output"]["folder"] = str(folder / "run")
    run_scenario(load_scenario(spec))
    spec = small()
    spec.pop("grid")
    spec["topography"] = {"kind": "netcdf", "file": str(folder / "run" / "small.nc")}
    return spec


def nested(depth):
    value = []
    for _ in range(depth):
        value = [value]
    return value


def latin_1(folder):
    path = folder / "latin.toml"
    # (toml_text escapes what is not ASCII)
    text = toml_text(small()).replace('"small"', '"Zeche Zollverein, Förderturm"', 1)
    assert "Förderturm" in text
    path.write_bytes(text.encode("latin-1"))
    return path


def deep_toml(folder):
    path = folder / "deep.toml"
    text = toml_text(small()) + "\n[extra]\nx = " + "[" * 5000 + "]" * 5000 + "\n"
    path.write_text(text)
    return path


def csv_plan(folder):
    (folder / "plan.csv").write_text("NAME,RATE\nLW,60\n")
    spec = small()
    for key in ("x", "y"):
        del spec["sources"]["p1"][key]
    spec["sources"]["p1"]["file"] = str(folder / "plan.csv")
    return spec


def untagged_nodata(folder):
    def values(grid):
        z = np.full(grid.number_of_nodes, 50.0)
        z[: grid.shape[1]] = -3.4e38  # the south row: a no-data value, no tag
        return z

    return on_dem(folder, values)


def self_holding(folder):
    spec = small()
    loop = []
    loop.append(loop)
    spec["sources"]["p1"]["polygon"] = loop
    return spec


#: (id, what to load from tmp_path, words the message names); each a
#: ScenarioError from load_scenario or build_model.
CASES = [
    ("latin-1 file", latin_1, ["latin.toml", "not UTF-8", "0xf6", "line 1"]),
    ("nesting in TOML", deep_toml, ["deep.toml", "nested too deeply"]),
    (
        "nesting in a dict",
        lambda folder: small(title=nested(5000)),
        ["title", "nested more than 32 deep"],
    ),
    (
        "list holding itself",
        self_holding,
        ["[sources.p1] polygon", "nested more than 32 deep"],
    ),
    (
        "NUL in folder",
        lambda folder: small(output__folder="out\0put"),
        ["[output] folder", "NUL"],
    ),
    (
        "NUL in name",
        lambda folder: small(output__name="sm\0all"),
        ["[output] name", "NUL"],
    ),
    (
        "NUL in a DEM's file",
        lambda folder: dict(
            on_dem(folder), topography={"kind": "raster", "file": "dem\0.tif"}
        ),
        ["[topography] file", "NUL"],
    ),
    (
        "NUL in a plan's file",
        lambda folder: dict(
            csv_plan(folder),
            sources={"p1": dict(csv_plan(folder)["sources"]["p1"], file="p\0.csv")},
        ),
        ["[sources.p1] file", "NUL"],
    ),
    ("CSV as a plan", csv_plan, ["[sources.p1] file", "plan.csv", "no geometries"]),
    (
        "own output as a DEM",
        own_output,
        ["[topography]", "small.nc", "time: 7", "a DEM is one field"],
    ),
    (
        "untagged no-data value",
        untagged_nodata,
        ["[topography]", "dem.tif", "-3.4e+38", "no-data value"],
    ),
    (
        "a DEM resampled to 1 cm",
        lambda folder: on_dem(folder, spacing=0.01),
        ["[topography] spacing", "dem.tif", "1e+08"],
    ),
    (
        "a grid of 10^10 nodes",
        lambda folder: small(grid__shape=[100_000, 100_000]),
        ["[grid] shape", "1e+10 nodes", "1e+08"],
    ),
    (
        "10^9 steps",
        lambda folder: small(time__steps=10**9),
        ["[time] steps", "1000000000", str(MAX_STEPS)],
    ),
    (
        "10^8 steps by the end",
        lambda folder: small(time={"dt": 1e-3, "end": 1e5}),
        ["[time]", "end", "1e+07 steps"],
    ),
]


@pytest.mark.parametrize(
    "make, words", [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_a_hostile_input_is_a_clean_scenario_error(tmp_path, make, words):
    given = make(tmp_path)
    if isinstance(given, dict):
        given = copy.copy(given)
    with pytest.raises(ScenarioError) as err:
        build_model(load_scenario(given))
    assert_clean(err.value, *words)


def test_the_limits_are_what_the_messages_say():
    assert MAX_NODES == 10**8 and MAX_STEPS == 10**7
    # as many as the limits allow is not refused by them
    load_scenario(small(time__steps=MAX_STEPS))
    load_scenario(small(grid__shape=[10_000, 10_000]))  # only checked, not built


def test_a_dict_scenario_nesting_within_the_limit_is_read():
    # a polygon's vertex is 4 deep; 30 levels of arrays are still only wrong
    with pytest.raises(ScenarioError, match=r"\[sources.p1\] polygon"):
        load_scenario(small(sources__p1__polygon=nested(30)))


def test_a_tagged_no_data_value_of_minus_3e38_is_no_data(tmp_path):
    def values(grid):
        z = np.full(grid.number_of_nodes, 50.0)
        z[: grid.shape[1]] = -3.4e38
        return z

    def mask(grid):
        return np.arange(grid.number_of_nodes) < grid.shape[1]

    grid = RasterModelGrid((20, 24), xy_spacing=10.0, xy_of_lower_left=ORIGIN)
    spec = on_dem(tmp_path, values, nodata=mask(grid), fill=-3.4e38)
    model = build_model(load_scenario(spec))
    assert np.count_nonzero(model.nodata) == 24
    assert model.grid.at_node["topographic__elevation"][~model.nodata].min() == 50.0


def test_a_longwall_without_direction_advances_east():
    # the schema's default is what the builder reads, also from a table the
    # schema never saw
    spec = small()
    spec["sources"]["p1"] = {
        "type": "longwall",
        "seam": "main",
        "x": [60.0, 160.0],
        "y": [50.0, 140.0],
        "advance_rate": 20.0,
    }
    model = build_model(load_scenario(spec))
    (longwall,) = model.schedule.sources
    np.testing.assert_allclose(longwall.direction, [1.0, 0.0], atol=1e-15)
    table = {
        "type": "longwall",
        "x": [0.0, 50.0],
        "y": [0.0, 20.0],
        "advance_rate": 10.0,
        "start": 0.0,
        "extraction_ratio": 1.0,
    }
    face = make_source("lw", table, Seam(-50.0, 2.0))
    np.testing.assert_allclose(face.direction, [1.0, 0.0], atol=1e-15)


@pytest.mark.parametrize(
    "sample, words",
    [
        (
            'rule = "uniform"\nsize = 1000000\nseed = 1\n',
            ["members.toml", "size must be at most 100000", "1000000"],
        ),
        (
            'rule = "grid"\n',
            ["members.toml", "1000000 combinations", "at most 100000"],
        ),
    ],
    ids=["size", "grid"],
)
def test_an_ensemble_too_large_is_refused_before_drawing(tmp_path, sample, words):
    path = tmp_path / "members.toml"
    if "grid" in sample:
        ranges = "".join(f'"k.a{i}" = {list(range(10))}\n' for i in range(6))
    else:
        ranges = '"subsidence.cell_height" = [8.0, 12.0]\n'
    path.write_text(f"[sample]\n{sample}[sample.ranges]\n{ranges}")
    with pytest.raises(ValueError) as err:
        read_members(path)
    assert_clean(err.value, *words)


def test_a_scenario_file_too_large_is_refused_from_a_file_too(tmp_path):
    path = write(tmp_path, small(grid__shape=[20_000, 20_000]))
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert_clean(err.value, "scenario.toml", "[grid] shape", "4e+08 nodes")


def test_a_run_of_tiny_subsidence_writes_its_maps(tmp_path):
    # subsidence_factor = 1e-300: subsidence of ~1e-300 m, which round_levels
    # used to cut into levels of 0, failing the maps after the NetCDF file
    spec = small(subsidence__subsidence_factor=1e-300, time__steps=3)
    spec["output"] |= {"maps": True, "folder": str(tmp_path / "out")}
    ds = run_scenario(load_scenario(spec))
    w = float(ds["topographic__subsidence"].max())
    assert 0.0 < w < 1e-290
    names = {p.name for p in (tmp_path / "out").iterdir()}
    assert {"small.nc", "small_subsidence.png", "small_topography.png"} <= names


def test_a_roof_file_of_another_shape_is_refused_from_its_header(tmp_path):
    # a header claiming 10^10 cells: refused by its shape, never read whole
    (tmp_path / "roof.asc").write_text(
        "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 10\n"
        "-30 -30 -30\n"
    )
    spec = small()
    spec["seams"]["main"]["roof_elevation"] = {"file": str(tmp_path / "roof.asc")}
    with pytest.raises(ScenarioError) as err:
        build_model(load_scenario(spec))
    assert_clean(err.value, "[seams.main]", "roof.asc", "(100000, 100000)")
