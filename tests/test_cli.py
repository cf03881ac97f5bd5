"""Tests of the command line."""

import subprocess
import sys
import tomllib

import numpy as np
import pytest
import xarray as xr
from scenario_support import small
from scenario_support import write

from landlab_subsidence.cli import main
from landlab_subsidence.scenario import DEFAULT_SCENARIO
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario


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


# -- calibrate ---------------------------------------------------------------------
def survey_of_run(tmp_path, spec, times=None, count=200, noise=0.005, seed=0):
    """A CSV survey of the scenario's own run, ``count`` nodes at each time."""
    ds = run_scenario(spec, output=tmp_path / "truth")
    rng = np.random.default_rng(seed)
    lines = ["x,y,time,subsidence" if times else "x,y,subsidence"]
    for t in times or [float(ds.time[-1])]:
        w = ds["topographic__subsidence"].sel(time=t)
        ny, nx = w.shape
        for k in rng.choice(ny * nx, count, replace=False):
            i, j = divmod(int(k), nx)
            value = float(w[i, j]) + rng.normal(0.0, noise)
            x, y = float(ds.x[j]), float(ds.y[i])
            lines.append(f"{x},{y},{t},{value}" if times else f"{x},{y},{value}")
    path = tmp_path / "survey.csv"
    path.write_text("\n".join(lines) + "\n")
    return path


def printed_values(text):
    values = {}
    for line in text.splitlines():
        if " +/- " in line:
            name, rest = line.split(" = ")
            value, err = rest.split(" +/- ")
            values[name.strip()] = (float(value), float(err.split()[0]))
    return values


def test_calibrate_a_scenario_to_a_survey(tmp_path, capsys):
    # the scenario's own run, surveyed at its end with 5 mm of noise, from a
    # start 30 % off: the medium comes back, and the plot is written
    spec = small(**{"subsidence__cell_height": 10.0})
    truth = dict(spec["subsidence"])
    survey = survey_of_run(tmp_path, spec)
    start = small(
        **{"subsidence__cell_height": 13.0, "subsidence__subsidence_factor": 0.7}
    )
    path = write(tmp_path, start)
    out = tmp_path / "out"
    assert main(["calibrate", str(path), str(survey), "--output", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith(
        "scenario.toml fitted to 200 surveyed points of survey.csv at the "
        "scenario's end (6 yr): "
    )
    values = printed_values(printed)
    assert sorted(values) == ["cell_height", "subsidence_factor"]
    for name, (value, err) in values.items():
        assert abs(value - truth[name]) <= 3 * err
        assert abs(value - truth[name]) <= 0.03 * truth[name]
    assert f"written: {out / 'small_calibration.png'}" in printed
    assert (out / "small_calibration.png").stat().st_size > 0


def test_calibrate_to_a_time_series_fits_the_time_constant(tmp_path, capsys):
    spec = small()
    truth = dict(spec["subsidence"])
    survey = survey_of_run(tmp_path, spec, times=[1.0, 2.0, 4.0], count=100)
    path = write(tmp_path, small(**{"subsidence__time_constant": 1.0}))
    assert main(["calibrate", str(path), str(survey), "--output", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "at their times" in printed
    values = printed_values(printed)
    assert sorted(values) == ["cell_height", "subsidence_factor", "time_constant"]
    for name, (value, err) in values.items():
        assert abs(value - truth[name]) <= 3 * err
        assert abs(value - truth[name]) <= 0.03 * truth[name]
    assert "time_constant     = " in printed and printed.count("1/yr") == 1


def test_calibrate_reports_bad_input(tmp_path, capsys):
    path = write(tmp_path, small())
    outside = tmp_path / "outside.csv"
    outside.write_text("x,y,subsidence\n50,50,0.1\n1000,50,0.2\n")
    assert main(["calibrate", str(path), str(outside)]) == 2
    assert capsys.readouterr().err == (
        "error: outside.csv: observed: 1 survey point(s) lie outside the grid "
        "(x from 0 to 230, y from 0 to 190), first point 1 at (1000, 50)\n"
    )
    columns = tmp_path / "columns.csv"
    columns.write_text("x,y,w\n50,50,0.1\n")
    assert main(["calibrate", str(path), str(columns)]) == 2
    assert "error: columns.csv: no column 'subsidence'" in capsys.readouterr().err
    bad = write(tmp_path, small(**{"grid__spacing": 0}), name="bad.toml")
    assert main(["calibrate", str(bad), str(outside)]) == 2
    assert capsys.readouterr().err.startswith("ScenarioError: bad.toml: [grid]")
    fault = write(tmp_path, tectonic(), name="fault.toml")
    assert main(["calibrate", str(fault), str(outside)]) == 2
    assert "this scenario drops bedrock under a [cover]" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        main(["calibrate", str(path), str(outside), "--parameters", "cell_size"])
    assert stop.value.code == 2
    assert "invalid choice: 'cell_size'" in capsys.readouterr().err
    assert not (tmp_path / "output").exists()


def tectonic():
    return {
        "grid": {"shape": [24, 30], "spacing": 5.0},
        "topography": {"kind": "flat", "base": 50.0},
        "subsidence": {"cell_height": 5.0},
        "time": {"dt": 1.0, "steps": 5},
        "cover": {"soil_depth": 40.0},
        "sources": {
            "block": {"type": "bedrock_drop", "x": [72.5, 200.0], "y": [-10, 200.0],
                      "throw": 2.0, "start": 1.0}
        },
        "output": {"name": "fault", "maps": False},
    }


def test_a_killed_run_resumes_to_the_file_of_a_run_through(tmp_path, capsys):
    import copy
    import os
    import signal
    import struct
    import time

    from numpy.testing import assert_array_equal

    spec = copy.deepcopy(DEFAULT_SCENARIO)
    spec["grid"] = {"shape": [61, 81], "spacing": 20.0}
    spec["time"] = {"dt": 0.5, "steps": 60}
    spec["output"] = {"name": "run", "maps": False}
    path = write(tmp_path, spec)
    run = ["run", str(path), "--no-progress", "--output"]
    assert main([*run, str(tmp_path / "through")]) == 0
    killed = tmp_path / "killed"
    process = subprocess.Popen(
        [sys.executable, "-m", "landlab_subsidence", *run, str(killed)],
        stderr=subprocess.DEVNULL,
    )
    frames = 0
    try:
        while frames < 3 and process.poll() is None:
            time.sleep(0.02)
            if (killed / "run.nc").exists():
                with open(killed / "run.nc", "rb") as f:
                    head = f.read(8)
                if len(head) == 8:
                    frames = struct.unpack(">i", head[4:])[0]
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait()
    assert process.returncode == -signal.SIGKILL  # it was killed mid-run
    with xr.open_dataset(killed / "run.nc") as ds:
        assert 3 <= ds.sizes["time"] < 61
    capsys.readouterr()
    assert main([*run, str(killed), "--resume"]) == 0
    assert "written: " in capsys.readouterr().out
    with (
        xr.open_dataset(killed / "run.nc") as ds,
        xr.open_dataset(tmp_path / "through" / "run.nc") as ref,
    ):
        assert ds.attrs == ref.attrs
        assert set(ds.variables) == set(ref.variables)
        for name in ref.variables:
            assert_array_equal(ds[name].values, ref[name].values, err_msg=name)


def test_resume_without_a_run_exits_2(tmp_path, capsys):
    path = write(tmp_path, small())
    assert main(["run", str(path), "--output", str(tmp_path), "--resume"]) == 2
    assert "small.nc does not exist" in capsys.readouterr().err
