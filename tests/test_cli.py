"""Tests of the command line."""

import subprocess
import sys
import tomllib

import xarray as xr
from scenario_support import small
from scenario_support import write

from landlab_subsidence.cli import main
from landlab_subsidence.scenario import DEFAULT_SCENARIO
from landlab_subsidence.scenario import load_scenario


def test_run_a_scenario_file(tmp_path, capsys):
    path = write(tmp_path, small(**{"output__maps": True}))
    assert (
        main(["run", str(path), "--output", str(tmp_path / "out"), "--no-progress"])
        == 0
    )
    printed = capsys.readouterr().out
    assert printed.startswith("6 steps of 1 yr on a 20 x 24 grid; maximum subsidence")
    assert "void 1.8e+04 m3" in printed  # 100 m x 90 m x 2 m
    # every file written, by its path
    out = tmp_path / "out"
    maps = ("subsidence", "topography", "profile", "damage", "history")
    gis = ("subsidence.tif", "damage.tif", "topography.tif", "contours.gpkg")
    names = ("small.nc", *(f"small_{kind}.png" for kind in maps))
    for name in names + tuple(f"small_{kind}" for kind in gis):
        assert str(out / name) in printed
        assert (out / name).stat().st_size > 0
    with xr.open_dataset(tmp_path / "out" / "small.nc") as ds:
        assert ds.sizes["time"] == 7
    assert (tmp_path / "out" / "small_subsidence.png").exists()
    assert (tmp_path / "out" / "small_topography.png").exists()


def test_bad_scenario_exits_2_naming_file_and_key(tmp_path, capsys):
    path = write(tmp_path, small(**{"grid__spacing": 0}), name="bad.toml")
    assert main(["run", str(path), "--output", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err == (
        "ScenarioError: bad.toml: [grid] spacing: Input should be greater than 0, "
        "got 0\n"
    )
    assert not (tmp_path / "out").exists()


def test_check_and_default(tmp_path, capsys):
    path = write(tmp_path, small())
    assert main(["check", str(path)]) == 0
    assert capsys.readouterr().out == "scenario.toml: valid (6 steps of 1.0)\n"
    assert main(["default"]) == 0
    assert tomllib.loads(capsys.readouterr().out) == DEFAULT_SCENARIO


def test_python_dash_m(tmp_path):
    path = write(tmp_path, small())
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "landlab_subsidence",
            "run",
            str(path),
            "--output",
            str(tmp_path),
            "--no-progress",
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert f"written: {tmp_path / 'small.nc'}" in proc.stdout
    assert (tmp_path / "small.nc").exists()


def test_output_that_is_a_file_is_refused_before_running(tmp_path, capsys):
    path = write(tmp_path, small())
    taken = tmp_path / "taken"
    taken.write_text("not a folder")
    assert main(["run", str(path), "--output", str(taken), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err == f"error: --output {taken} is a file; give a folder to write into\n"
    assert taken.read_text() == "not a folder"


def test_a_copy_of_the_default_names_its_output_after_its_file(tmp_path, capsys):
    # written by the command, or through the shell's redirection
    assert main(["default", str(tmp_path / "mine.toml")]) == 0
    assert "its output will be named 'mine'" in capsys.readouterr().out
    assert main(["default"]) == 0
    (tmp_path / "other.toml").write_text(capsys.readouterr().out)
    for stem in ("mine", "other"):
        scenario = load_scenario(tmp_path / f"{stem}.toml")
        assert scenario.spec["output"]["name"] == stem
    # the embedded default keeps its own name
    assert load_scenario().spec["output"]["name"] == "default"
    # and an existing file is not overwritten
    assert main(["default", str(tmp_path / "mine.toml")]) == 2
    assert "mine.toml exists" in capsys.readouterr().err
