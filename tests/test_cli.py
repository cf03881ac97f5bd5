"""Tests of the command line."""

import subprocess
import sys
import tomllib

import xarray as xr
from scenario_support import small
from scenario_support import write

from landlab_subsidence.cli import main
from landlab_subsidence.scenario import DEFAULT_SCENARIO


def test_run_a_scenario_file(tmp_path, capsys):
    path = write(tmp_path, small(**{"output__maps": True}))
    assert (
        main(["run", str(path), "--output", str(tmp_path / "out"), "--no-progress"])
        == 0
    )
    printed = capsys.readouterr().out
    assert printed.startswith("6 steps of 1 on a 20 x 24 grid; maximum subsidence")
    assert "void 1.8e+04 m3" in printed  # 100 m x 90 m x 2 m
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
    assert "written to" in proc.stdout
    assert (tmp_path / "small.nc").exists()
