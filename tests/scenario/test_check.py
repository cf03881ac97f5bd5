"""``landlab-subsidence check`` refuses what ``build_model`` refuses, without
Landlab or the engine, and the cache of what it needs of Landlab.

Every refusal of ``build_model`` goes through :func:`check_model` (the build
runs it first); tests/scenario/conftest.py holds every other test's builds to
that, and here each kind of refusal is made through ``check`` itself.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from scenario_support import esri_dem
from scenario_support import small
from scenario_support import tectonic_spec
from scenario_support import write

from landlab_subsidence.cli import main
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import build_model
from landlab_subsidence.scenario import landlab_cache
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario.check import check_model
from landlab_subsidence.scenario.validate import check_scenario


def _roof_file(folder, shape=(20, 24), spacing=10.0):
    rows = "\n".join(" ".join(["-30"] * shape[1]) for _ in range(shape[0]))
    (folder / "roof.asc").write_text(
        f"ncols {shape[1]}\nnrows {shape[0]}\nxllcenter 0\nyllcenter 0\n"
        f"cellsize {spacing}\nnodata_value -9999\n{rows}\n"
    )
    return small(**{"seams__main__roof_elevation": {"file": "roof.asc"}})


def _tectonic(**cover):
    spec = tectonic_spec()
    spec["cover"] = cover or spec["cover"]
    return spec


def _moved_block(folder):
    spec = _tectonic()
    spec["sources"]["block"].update(x=[500.0, 600.0])
    return spec


def _nodata_cover(folder):
    spec = esri_dem(folder, {(0, 0): "-9999"})
    spec["sources"] = {}
    spec["seams"] = {}
    spec["cover"] = {"soil_depth": 5.0}
    return spec


#: (a scenario in ``folder``, what the refusal says): a case of each check
#: ``build_model`` made on the grid.
REFUSALS = {
    "unreadable DEM": (
        lambda f: esri_dem(f, ncols="six"),
        r"\[topography\] cannot read esri_ascii file .*'six' is not a number",
    ),
    "DEM too big from its header": (
        lambda f: esri_dem(f, ncols="100000", nrows="100000"),
        r"\[topography\] file: file .* would have 100000 x 100000 = 1e\+10 nodes",
    ),
    "elevation beyond MAX_ELEVATION": (
        lambda f: esri_dem(f, {(2, 2): "-3.4e38"}),
        r"\[topography\] file .* holds elevations beyond \+-1e\+07 m",
    ),
    "DEM with no data": (
        lambda f: esri_dem(f, {(r, c): "-9999" for r in range(5) for c in range(6)}),
        r"\[topography\] file .* has no data at all",
    ),
    "roof above the land surface": (
        lambda f: small(**{"seams__main__roof_elevation": 60.0}),
        r"\[sources.p1\] the roof of \[seams.main\] lies above the land surface",
    ),
    "panel off the grid": (
        lambda f: small(**{"sources__p1__x": [1000.0, 1200.0]}),
        r"\[sources.p1\] the panel lies outside the grid",
    ),
    "void deeper than MAX_PLATES": (
        lambda f: small(
            **{"seams__main__roof_elevation": -14950.0, "subsidence__cell_height": 0.01}
        ),
        r"\[sources.p1\] the void lies 1.5e\+06 plates \(cell_height 0.01\) below",
    ),
    "relief beyond MAX_RELIEF_PLATES": (
        lambda f: small(
            **{
                "topography": {"kind": "slope", "base": 50.0, "relief": 2e5},
                "subsidence__cell_height": 1.0,
            }
        ),
        r"\[topography\] the land surface's relief \(200000 m\) spans 2e\+05 plates",
    ),
    "a propagation_seam without a dip": (
        lambda f: small(
            **{"subsidence__propagation_seam": "main", "subsidence__propagation_k": 0.5}
        ),
        r"\[subsidence\] propagation_seam: seam 'main' has no dip",
    ),
    "a propagation angle the component refuses": (
        lambda f: small(
            **{
                "seams__main__roof_elevation": {
                    "elevation": -30.0, "dip": 89.5, "dip_direction": 0.0,
                },
                "subsidence__propagation_seam": "main",
                "subsidence__propagation_k": 1.0,
            }
        ),
        r"\[subsidence\] propagation_angle must be at least 1, got 0.5",
    ),
    "a diffusivity of too many substeps": (
        lambda f: small(
            **{"processes__diffusion": {"linear_diffusivity": 100.0}, "time__dt": 1e5}
        ),
        r"\[processes.diffusion\] linear_diffusivity 100 with dt 100000 .* needs "
        r"5e\+05 substeps",
    ),
    "an unknown key of a Landlab process": (
        lambda f: small(**{"processes__diffusion": {"diffusivity": 0.1}}),
        r"\[processes.diffusion\] unknown key 'diffusivity' \(known: "
        r"linear_diffusivity, method, deposit\)",
    ),
    "a value Landlab refuses": (
        lambda f: small(**{"processes__flow": {"flow_director": "Sideways"}}),
        r"\[processes.flow\] ",
    ),
    "bedrock above the land surface": (
        lambda f: _tectonic(bedrock_elevation=60.0),
        r"\[cover\] bedrock_elevation 60.0 lies above the land surface",
    ),
    "a block off the grid": (
        _moved_block,
        r"\[sources.block\] the block lies outside the grid",
    ),
    "a cover over no-data nodes": (
        _nodata_cover,
        r"\[cover\] the DEM has 1 no-data node\(s\); a cover needs",
    ),
    "a datum top below the land surface": (
        lambda f: small(**{"subsidence__top": 40.0}),
        r"\[subsidence\] top must lie at or above the highest node \(50.0\), got 40.0",
    ),
    "a datum floor above the land surface": (
        lambda f: small(**{"subsidence__band_floor": 55.0}),
        r"\[subsidence\] band_floor must lie at or below the lowest node \(50.0\)",
    ),
    "a datum floor above its top": (
        lambda f: small(**{"subsidence__top": 60.0, "subsidence__band_floor": 70.0}),
        r"\[subsidence\] band_floor \(70.0\) must lie at or below top \(60.0\)",
    ),
    "a datum floor under the nearest rule": (
        lambda f: small(
            **{"subsidence__band_floor": 0.0, "subsidence__surface_rule": "nearest"}
        ),
        r"\[subsidence\] band_floor is the continuum rule's, not 'nearest''s",
    ),
    "a roof file of another shape": (
        lambda f: _roof_file(f, shape=(5, 5)),
        r"\[seams.main\] roof_elevation file 'roof.asc' has shape \(5, 5\)",
    ),
    "a roof file of another spacing": (
        lambda f: _roof_file(f, spacing=5.0),
        r"\[seams.main\] roof_elevation file 'roof.asc' has its lower-left node",
    ),
}


@pytest.mark.parametrize("case", list(REFUSALS))
def test_check_refuses_what_the_build_refuses(tmp_path, capsys, case):
    make, match = REFUSALS[case]
    path = write(tmp_path, make(tmp_path), name="bad.toml")
    with pytest.raises(ScenarioError, match=r"^bad\.toml: " + match) as built:
        build_model(load_scenario(path))
    assert main(["check", str(path)]) == 2
    assert capsys.readouterr().err == f"ScenarioError: {built.value}\n"


def test_a_datum_in_subsidence_is_the_mediums(tmp_path):
    spec = small(**{"subsidence__top": 80.0, "subsidence__band_floor": 20.0})
    model = build_model(load_scenario(write(tmp_path, spec)))
    medium = model.subsidence.medium
    assert (medium.top, medium.band_floor, medium.cell_height) == (80.0, 20.0, 10.0)
    assert model.subsidence.time_constant == 0.5
    assert check_model(load_scenario(write(tmp_path, spec))).datum == {
        "top": 80.0, "band_floor": 20.0,
    }  # fmt: skip


def test_check_accepts_what_the_build_builds(tmp_path, capsys):
    datum = small(**{"subsidence__top": 80.0, "subsidence__band_floor": 20.0})
    for spec in (small(), _roof_file(tmp_path), esri_dem(tmp_path), _tectonic(), datum):
        path = write(tmp_path, spec)
        scenario = load_scenario(path)
        model = build_model(scenario)
        checked = check_model(scenario)
        assert checked.ground.nodes.shape == model.grid.shape
        assert checked.ground.nodes.xy_of_lower_left == model.grid.xy_of_lower_left
        np.testing.assert_array_equal(
            checked.ground.z, model.grid.at_node["topographic__elevation"]
        )
        assert main(["check", str(path)]) == 0
        assert "valid" in capsys.readouterr().out


# -- the cache of Landlab's signatures ---------------------------------------------
@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(landlab_cache.CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache" / "landlab.json"


def test_a_missing_cache_is_made(cache):
    assert not cache.exists()
    names = landlab_cache.landlab_parameters("LinearDiffuser")
    assert "linear_diffusivity" in names
    written = json.loads(cache.read_text())
    assert written["landlab"] == landlab_cache.landlab_version()
    assert written["parameters"]["LinearDiffuser"] == names


@pytest.mark.parametrize(
    "text",
    [
        "{not json",
        "[]",
        '{"landlab": "%s", "parameters": {"LinearDiffuser": [1]}, "accepted": []}',
        '{"landlab": "%s", "parameters": {}, "accepted": []}',
    ],
    ids=["not JSON", "not a table", "names not text", "a component missing"],
)
def test_a_corrupt_cache_is_ignored_and_remade(cache, text):
    cache.parent.mkdir()
    cache.write_text(text.replace("%s", landlab_cache.landlab_version()))
    assert "linear_diffusivity" in landlab_cache.landlab_parameters("LinearDiffuser")
    assert json.loads(cache.read_text())["parameters"]["LinearDiffuser"][0] == (
        "linear_diffusivity"
    )


def test_a_cache_of_another_landlab_is_ignored(cache):
    cache.parent.mkdir()
    forged = landlab_cache._signatures() | {"landlab": "0.0.1"}
    forged["parameters"]["LinearDiffuser"] = ["forged"]
    forged["accepted"] = [landlab_cache._key({"flow": {"flow_director": "D9"}}, False)]
    cache.write_text(json.dumps(forged))
    flow = {"flow": {"flow_director": "D9"}}
    assert not landlab_cache.processes_accepted(flow, cover=False)
    assert landlab_cache.landlab_parameters("LinearDiffuser")[0] == "linear_diffusivity"
    assert json.loads(cache.read_text())["landlab"] == landlab_cache.landlab_version()


def test_processes_are_accepted_once_landlab_built_them(cache, tmp_path):
    spec = small(**{"processes__diffusion": {"linear_diffusivity": 0.02}})
    processes = load_scenario(spec).spec["processes"]
    assert not landlab_cache.processes_accepted(processes, cover=False)
    check_scenario(load_scenario(spec))  # builds the model: Landlab's verdict
    assert landlab_cache.processes_accepted(processes, cover=False)
    assert not landlab_cache.processes_accepted(processes, cover=True)


def test_an_unwritable_cache_folder_is_no_error(tmp_path, monkeypatch):
    blocked = tmp_path / "file"
    blocked.write_text("")
    monkeypatch.setenv(landlab_cache.CACHE_ENV, str(blocked / "cache"))
    assert "linear_diffusivity" in landlab_cache.landlab_parameters("LinearDiffuser")


def test_the_cache_folder_follows_xdg(tmp_path, monkeypatch):
    monkeypatch.delenv(landlab_cache.CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert landlab_cache.cache_path() == tmp_path / "landlab_subsidence/landlab.json"


# -- without Landlab or the engine ---------------------------------------------------
LOADED = """
import contextlib, io, sys
from landlab_subsidence.cli import main
with contextlib.redirect_stdout(io.StringIO()) as out:
    status = main(["check", sys.argv[1]])
loaded = [m for m in sys.modules if m.split(".")[0] in ("landlab", "numba")
          or m.startswith("landlab_subsidence.engine")]
print(status, out.getvalue().strip(), *sorted(loaded))
"""


def _geotiff(folder):
    import rasterio
    from rasterio.transform import from_origin

    with rasterio.open(
        folder / "dem.tif", "w", driver="GTiff", height=5, width=6, count=1,
        dtype="float32", crs="EPSG:32633", transform=from_origin(0, 100, 20, 20),
    ) as dst:  # fmt: skip
        dst.write(np.full((1, 5, 6), 50.0, dtype="float32"))
    spec = esri_dem(folder)
    spec["topography"] = {"kind": "raster", "file": "dem.tif"}
    return spec


def _real_dem(folder):
    spec = small(**{"seams__main__roof_elevation": 1500.0})
    del spec["grid"]
    data = os.path.join(os.path.dirname(__file__), "..", "data", "DEM_10m.asc")
    spec["topography"] = {"kind": "esri_ascii", "file": os.path.abspath(data)}
    spec["sources"]["p1"] |= {"x": [317400.0, 317600.0], "y": [3808600.0, 3808800.0]}
    return spec


@pytest.mark.parametrize(
    "make",
    [None, _real_dem, _geotiff],
    ids=["default scenario", "ESRI ASCII DEM", "GeoTIFF DEM"],
)
def test_check_loads_neither_landlab_nor_the_engine(tmp_path, cache, make):
    if make is None:
        path = tmp_path / "default.toml"
        assert main(["default", str(path)]) == 0
    else:
        path = write(tmp_path, make(tmp_path))
    # the cache primed, as warm-up primes it (the default's processes too)
    landlab_cache.write_cache()
    check_scenario(load_scenario(path))
    proc = subprocess.run(
        [sys.executable, "-c", LOADED, str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        env=os.environ | {landlab_cache.CACHE_ENV: str(cache.parent)},
    )
    assert proc.returncode == 0, proc.stderr
    steps = load_scenario(path).steps
    # nothing after the status and the line `check` prints: no module loaded
    assert proc.stdout.strip() == f"0 {path.name}: valid ({steps} steps of 1 yr)"
