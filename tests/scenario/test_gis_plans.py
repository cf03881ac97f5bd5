"""Sources from GIS files in a scenario: one source per polygon, keys from columns.

The same two panels (a longwall and a panel, with their start, thickness and
advance rate as attributes) are given by their coordinates, and drawn in a
GeoJSON, a GeoPackage and a shapefile in the grid's CRS, and in a GeoJSON in
degrees and a GeoPackage in another UTM zone; each run gives the subsidence of
the coordinates, to the last bit in the grid's CRS, and to the micrometre the
reprojection moves the outlines in the others.
"""

import copy

import numpy as np
import pyogrio.raw
import pytest
import shapely
from numpy.testing import assert_allclose
from numpy.testing import assert_array_equal
from pyproj import Transformer
from scenario_support import write

from landlab_subsidence.io.plans import read_plan
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario

UTM = "EPSG:32633"
X0, Y0 = 500000.0, 5540000.0
LONGWALL = [
    (X0 + 100, Y0 + 100),
    (X0 + 400, Y0 + 120),
    (X0 + 390, Y0 + 300),
    (X0 + 110, Y0 + 280),
]
PANEL = [(X0 + 500, Y0 + 150), (X0 + 700, Y0 + 150), (X0 + 650, Y0 + 420)]
COLUMNS = {
    "NAME": np.array(["LW-1", "P-2"], dtype=object),
    "KIND_START": np.array([0.0, 2.0]),
    "THICK": np.array([2.5, 1.5]),
}

BASE = {
    "grid": {
        "shape": [30, 40],
        "spacing": 20.0,
        "xy_of_lower_left": [X0, Y0],
        "crs": UTM,
    },
    "topography": {"kind": "flat", "base": 250.0},
    "subsidence": {"cell_height": 20.0, "subsidence_factor": 0.9, "time_constant": 0.8},
    "time": {"dt": 1.0, "steps": 5},
    "seams": {"coal": {"roof_elevation": 50.0, "thickness": 2.0}},
    "output": {"name": "plan", "maps": False},
}


def by_coordinates(longwall=LONGWALL, panel=PANEL):
    spec = copy.deepcopy(BASE)
    spec["sources"] = {
        "lw": {
            "type": "longwall",
            "polygon": [list(p) for p in longwall],
            "advance_rate": 50.0,
            "start": 0.0,
            "roof_elevation": 50.0,
            "thickness": 2.5,
        },
        "p": {
            "type": "panel",
            "polygon": [list(p) for p in panel],
            "start": 2.0,
            "end": 4.0,
            "roof_elevation": 50.0,
            "thickness": 1.5,
        },
    }
    return spec


def from_files(longwall_file, panel_file, **plan):
    spec = copy.deepcopy(BASE)
    spec["sources"] = {
        "lw": {
            "type": "longwall",
            "file": longwall_file,
            "advance_rate": 50.0,
            "roof_elevation": 50.0,
            "name_field": "NAME",
            "attributes": {"start": "KIND_START", "thickness": "THICK"},
        },
        "p": {
            "type": "panel",
            "file": panel_file,
            "end": 4.0,
            "roof_elevation": 50.0,
            "attributes": {"start": "KIND_START", "thickness": "THICK"},
        },
    }
    for key, value in plan.items():
        spec["sources"]["lw"][key] = value
    return spec


def write_layer(path, shapes, columns, crs=UTM, driver="GeoJSON", **kwargs):
    geometry = np.array([shapely.to_wkb(s) for s in shapes], dtype=object)
    pyogrio.raw.write(
        path,
        geometry,
        list(columns.values()),
        list(columns),
        geometry_type="Polygon",
        crs=crs,
        driver=driver,
        **kwargs,
    )
    return path.name


def one_feature(k):
    return {key: values[k : k + 1] for key, values in COLUMNS.items()}


def write_plans(folder, suffix, crs=UTM, driver="GeoJSON", project=None):
    """The longwall and the panel, each in a file of its own."""
    project = project or (lambda ring: ring)
    names = []
    for k, ring in enumerate((LONGWALL, PANEL)):
        names.append(
            write_layer(
                folder / f"plan{k}.{suffix}",
                [shapely.Polygon(project(ring))],
                one_feature(k),
                crs,
                driver,
            )
        )
    return names


def final_subsidence(spec, folder):
    path = write(folder, spec)
    ds = run_scenario(path, output=folder / "out")
    return ds["topographic__subsidence"].values[-1], ds


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    folder = tmp_path_factory.mktemp("coordinates")
    w, ds = final_subsidence(by_coordinates(), folder)
    assert w.max() > 1.0  # the panels subside
    return w, ds


@pytest.mark.parametrize(
    "driver, suffix",
    [("GeoJSON", "geojson"), ("GPKG", "gpkg"), ("ESRI Shapefile", "shp")],
)
def test_a_plan_in_the_grids_crs_gives_the_subsidence_of_its_coordinates(
    tmp_path, reference, driver, suffix
):
    names = write_plans(tmp_path, suffix, driver=driver)
    w, ds = final_subsidence(from_files(*names), tmp_path)
    assert_array_equal(w, reference[0])
    for key in ("void", "subsided", "outside", "pending"):
        assert_array_equal(ds[f"budget__{key}"], reference[1][f"budget__{key}"])


@pytest.mark.parametrize("crs", ["EPSG:4326", "EPSG:32632"])
def test_a_plan_in_another_crs_is_reprojected(tmp_path, reference, crs):
    there = Transformer.from_crs(UTM, crs, always_xy=True)
    names = write_plans(
        tmp_path, "gpkg", crs, "GPKG", lambda ring: [there.transform(*p) for p in ring]
    )
    w, ds = final_subsidence(from_files(*names), tmp_path)
    # exactly the run of the outlines as pyproj brings them back...
    back = [read_plan(tmp_path / n, crs=UTM)[0][0].outlines[0] for n in names]
    moved = max(
        np.abs(b - np.array(r)).max()
        for b, r in zip(back, (LONGWALL, PANEL), strict=True)
    )
    assert moved < 1e-6
    (tmp_path / "back").mkdir()
    w_back, _ = final_subsidence(by_coordinates(*back), tmp_path / "back")
    assert_array_equal(w, w_back)
    # ...which is the run of the plan in metres but for what moving the
    # vertices by `moved` (an ulp or two of the coordinates) changes: a cell's
    # covered fraction by at most 2 moved / dx, so the void at a node by that
    # times the thickness, and the subsidence, an average of the void with
    # weights summing to at most 1, by no more
    bound = 2.0 * moved / BASE["grid"]["spacing"] * 2.5
    assert_allclose(w, reference[0], rtol=0, atol=bound)


def test_plan_sources_are_named_after_their_file_and_feature(tmp_path):
    names = write_plans(tmp_path, "geojson")
    scenario = load_scenario(write(tmp_path, from_files(*names)))
    sources = scenario.spec["sources"]
    assert sorted(sources) == ["lw[LW-1]", "p[0]"]
    assert sources["lw[LW-1]"]["thickness"] == 2.5
    assert sources["p[0]"]["start"] == 2.0
    assert "file" not in sources["p[0]"]


def test_a_multipolygon_gives_one_source_a_part(tmp_path):
    east = [(x, y + 200.0) for x, y in PANEL]
    shape = shapely.MultiPolygon([shapely.Polygon(PANEL), shapely.Polygon(east)])
    geometry = np.array([shapely.to_wkb(shape)], dtype=object)
    pyogrio.raw.write(
        tmp_path / "multi.geojson",
        geometry,
        [COLUMNS["THICK"][1:]],
        ["THICK"],
        geometry_type="MultiPolygon",
        crs=UTM,
    )
    spec = copy.deepcopy(BASE)
    spec["sources"] = {
        "p": {
            "type": "panel",
            "file": "multi.geojson",
            "roof_elevation": 50.0,
            "attributes": {"thickness": "THICK"},
        }
    }
    sources = load_scenario(write(tmp_path, spec)).spec["sources"]
    assert sorted(sources) == ["p[0:0]", "p[0:1]"]


def bad(tmp_path, match, **plan):
    names = write_plans(tmp_path, "geojson")
    spec = from_files(*names, **plan)
    path = write(tmp_path, spec, name="bad.toml")
    with pytest.raises(ScenarioError, match=r"^bad.toml: \[sources.lw\] " + match):
        load_scenario(path)


@pytest.mark.parametrize(
    "plan, match",
    [
        ({"file": "nowhere.geojson"}, r"file 'nowhere.geojson': cannot read"),
        (
            {"attributes": {"start": "NOPE"}},
            r"attributes.start: file 'plan0.geojson' has no column 'NOPE' \(its "
            "columns: NAME, KIND_START, THICK\\)",
        ),
        (
            {"attributes": {"colour": "NAME"}},
            r"attributes: 'colour' is not a key of a longwall",
        ),
        (
            {"attributes": {"advance_rate": "THICK"}},
            r"give advance_rate or attributes.advance_rate, not both",
        ),
        ({"name_field": "NOPE"}, r"name_field: file 'plan0.geojson' has no column"),
        ({"polygon": [[0, 0], [1, 0], [0, 1]]}, r"give file or polygon, not both"),
        ({"layer": -1}, r"layer: Input should be"),
        (
            {"attributes": {"start": "NAME"}},
            None,
        ),  # a string where a number goes: the feature's table says so
    ],
)
def test_plan_mistakes_name_the_source_and_the_key(tmp_path, plan, match):
    if match is None:
        names = write_plans(tmp_path, "geojson")
        path = write(tmp_path, from_files(*names, **plan), name="bad.toml")
        with pytest.raises(
            ScenarioError,
            match=r"^bad.toml: \[sources.lw\[LW-1\]\] start: Input should be a "
            r'valid number, got "LW-1"',
        ):
            load_scenario(path)
        return
    bad(tmp_path, match, **plan)


def test_a_null_attribute_is_refused(tmp_path):
    columns = {"THICK": np.array([np.nan])}
    write_layer(tmp_path / "p.geojson", [shapely.Polygon(PANEL)], columns)
    spec = copy.deepcopy(BASE)
    spec["sources"] = {
        "p": {
            "type": "panel",
            "file": "p.geojson",
            "roof_elevation": 50.0,
            "attributes": {"thickness": "THICK"},
        }
    }
    with pytest.raises(
        ScenarioError,
        match=r"\[sources.p\] attributes.thickness: feature 0 of 'p.geojson' has "
        r"no value in column 'THICK'",
    ):
        load_scenario(write(tmp_path, spec))


def test_a_plan_in_degrees_needs_the_grids_crs(tmp_path):
    there = Transformer.from_crs(UTM, "EPSG:4326", always_xy=True)
    names = write_plans(
        tmp_path,
        "geojson",
        "EPSG:4326",
        "GeoJSON",
        lambda ring: [there.transform(*p) for p in ring],
    )
    spec = from_files(*names)
    del spec["grid"]["crs"]
    with pytest.raises(
        ScenarioError,
        match=r"\[sources.lw\] file 'plan0.geojson': "
        r"the plan is in geographic coordinates",
    ):
        load_scenario(write(tmp_path, spec))


@pytest.mark.parametrize(
    "crs, match",
    [
        ("EPSG:4326", r"crs: WGS 84 is geographic \(degrees\)"),
        ("EPSG:99999999", r"crs: not a CRS pyproj knows"),
        (32633, r"crs: Input should be a valid string, got 32633"),
    ],
)
def test_the_grids_crs_is_checked(crs, match):
    spec = by_coordinates()
    spec["grid"]["crs"] = crs
    with pytest.raises(ScenarioError, match=r"^<scenario>: \[grid\] " + match):
        load_scenario(spec)


def test_documented_gis_plan_example_is_valid(tmp_path):
    """docs/guide/gis.md's GIS plan block, with the first scenario of
    docs/guide/scenarios.md, builds."""
    import pathlib
    import tomllib

    from landlab_subsidence.scenario import build_model

    guide = pathlib.Path(__file__).parents[2] / "docs" / "guide"
    # the scenario first, then the GIS page's blocks
    text = (guide / "scenarios.md").read_text() + (guide / "gis.md").read_text()
    blocks = [b.split("```", 1)[0] for b in text.split("```toml\n")[1:]]
    plan = tomllib.loads(next(b for b in blocks if "[sources.north]" in b))
    spec = tomllib.loads(blocks[0]) | plan
    # two longwalls drawn in degrees, 200 m by 100 m, in the grid
    to_degrees = Transformer.from_crs(UTM, "EPSG:4326", always_xy=True)
    rings = [
        [(X0 + x, Y0 + y) for x, y in [(200, 200), (400, 200), (400, 300), (200, 300)]],
        [(X0 + x, Y0 + y) for x, y in [(700, 500), (900, 500), (900, 600), (700, 600)]],
    ]
    shapes = [shapely.Polygon([to_degrees.transform(*p) for p in r]) for r in rings]
    columns = {
        "PANEL": np.array(["A", "B"], dtype=object),
        "START_YR": np.array([0.0, 4.0]),
        "RATE_M_YR": np.array([50.0, 40.0]),
    }
    write_layer(
        tmp_path / "plan.gpkg", shapes, columns, "EPSG:4326", "GPKG", layer="panels"
    )
    model = build_model(load_scenario(write(tmp_path, spec)))
    longwalls = model.schedule.sources
    assert [s.name for s in longwalls] == ["north[A]", "north[B]"]
    assert [s.start for s in longwalls] == [0.0, 4.0]
    assert [s.advance_rate for s in longwalls] == [50.0, 40.0]
    assert_allclose([s.area for s in longwalls], [20000.0, 20000.0], rtol=1e-9)


def test_documented_geotiff_dem_with_a_gis_plan_runs(tmp_path):
    """docs/guide/gis.md's GeoTIFF DEM with a plan drawn in degrees: the plan is
    reprojected to the CRS the DEM declares (the scenario names none)."""
    import pathlib
    import tomllib

    import rasterio
    from rasterio.transform import from_origin

    from landlab_subsidence.scenario import build_model

    guide = pathlib.Path(__file__).parents[2] / "docs" / "guide"
    # the scenario first, then the GIS page's blocks
    text = (guide / "scenarios.md").read_text() + (guide / "gis.md").read_text()
    blocks = [b.split("```", 1)[0] for b in text.split("```toml\n")[1:]]
    block = tomllib.loads(next(b for b in blocks if "[sources.west]" in b))
    assert "crs" not in block["topography"]
    spec = tomllib.loads(blocks[0])
    del spec["grid"]
    spec["topography"] = block["topography"]
    spec["sources"] = block["sources"]
    spec["seams"]["main"]["roof_elevation"] = 100.0
    spec["time"] = {"dt": 1.0, "steps": 2}
    spec["processes"] = {}
    spec["output"] = {"name": "west", "maps": False, "gis": False}
    # a 60 x 80 DEM of 10 m cells in UTM 33N, its north-west corner at X0, Y0
    rows, cols = 60, 80
    with rasterio.open(
        tmp_path / "dem.tif", "w", driver="GTiff", height=rows, width=cols,
        count=1, dtype="float32", crs=UTM,
        transform=from_origin(X0, Y0 + rows * 10.0, 10.0, 10.0),
    ) as dst:  # fmt: skip
        dst.write(np.full((1, rows, cols), 300.0, dtype="float32"))
    to_degrees = Transformer.from_crs(UTM, "EPSG:4326", always_xy=True)
    ring = [(X0 + x, Y0 + y) for x, y in [(200, 200), (500, 200), (500, 350),
                                           (200, 350)]]  # fmt: skip
    write_layer(
        tmp_path / "west_plan.geojson",
        [shapely.Polygon([to_degrees.transform(*p) for p in ring])],
        {"PANEL": np.array(["W1"], dtype=object), "START_YR": np.array([0.0]),
         "RATE_M_YR": np.array([100.0])},
        "EPSG:4326",
    )  # fmt: skip
    model = build_model(load_scenario(write(tmp_path, spec)))
    (longwall,) = model.schedule.sources
    assert longwall.name == "west[W1]"
    # back in the DEM's metres: 300 m by 150 m, to the reprojection's ulps
    assert_allclose(longwall.area, 45000.0, rtol=1e-9)
    for _ in range(2):
        model.step()
    assert model.subsidence.volume_budget["void"] > 0.0
