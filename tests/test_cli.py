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
    for name in ("small.nc", *(f"small_{kind}.png" for kind in maps)):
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
