"""Tests of the command line."""

import re
import subprocess
import sys
import tomllib

import numpy as np
import pytest
import xarray as xr
from scenario_support import printed_values
from scenario_support import small
from scenario_support import write

from landlab_subsidence.cli import main
from landlab_subsidence.io.raster import raster_to_grid
from landlab_subsidence.io.raster import read_raster
from landlab_subsidence.io.raster import write_geotiff
from landlab_subsidence.scenario import DEFAULT_SCENARIO
from landlab_subsidence.scenario import build_model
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
    assert capsys.readouterr().out == "scenario.toml: valid (6 steps of 1 yr)\n"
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


def test_infer_finds_the_void_of_a_surveyed_run_again(tmp_path, capsys):
    # the scenario's own run, complete at its end (no time function),
    # levelled at 200 nodes with 5 mm of noise: the void at its seam comes
    # back in volume, the misfit is the noise's, and the three files are
    # written, once
    spec = small(**{"subsidence__time_constant": None})
    survey = survey_of_run(tmp_path, spec)
    path = write(tmp_path, spec)
    out = tmp_path / "out"
    args = ["infer", str(path), str(survey), "--noise", "0.005", "--output", str(out)]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert printed.startswith(
        "scenario.toml: the void at seam 'main' that explains 200 values of "
        "survey.csv: "
    )
    assert "(discrepancy)" in printed
    assert " m3 (standard error " in printed and " from the noise), " in printed
    model = build_model(load_scenario(spec))
    (panel,) = model.schedule.sources
    volume = panel.total(model.grid).volume(model.grid)
    grid, thickness = raster_to_grid(read_raster(out / "small_inferred.tif"))
    assert grid.shape == model.grid.shape
    assert thickness.min() >= 0.0
    assert thickness.sum() * 100.0 == pytest.approx(volume, rel=0.05)
    ds = xr.load_dataset(out / "small_inferred.nc")
    assert ds["void__thickness"].attrs["units"] == "m"
    assert ds.attrs["smoothing_rule"] == "discrepancy"
    assert ds.attrs["chi_square"] == pytest.approx(1.0, abs=0.03)
    assert (out / "small_inferred.png").stat().st_size > 0
    # not replaced unasked; an unknown seam is named
    assert main(args) == 2
    assert "small_inferred.tif exists; run with --overwrite" in capsys.readouterr().err
    assert main([*args, "--overwrite", "--seam", "roof"]) == 2
    assert "--seam: no seam 'roof' (the scenario's: main)" in capsys.readouterr().err


def test_infer_shows_its_stages_on_a_terminal_unless_told_not_to(
    tmp_path, capsys, monkeypatch
):
    spec = small(**{"subsidence__time_constant": None})
    survey = survey_of_run(tmp_path, spec, count=50)
    path = write(tmp_path, spec)
    args = ["infer", str(path), str(survey), "--smoothing", "1e-3", "--noise",
            "0.005", "--output", str(tmp_path / "out"), "--overwrite"]  # fmt: skip
    # standard error captured is no terminal: no bar
    assert main(args) == 0
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(args) == 0
    err = capsys.readouterr().err
    assert err.startswith("infer: loading the scenario's model and the observations")
    assert "inversion: 100%" in err and "1/1 [" in err
    assert "standard error: " in err and "iteration" in err
    assert main([*args, "--no-progress"]) == 0
    assert capsys.readouterr().err == ""


def test_infer_a_line_of_sight_map(tmp_path, capsys):
    # the scenario's own run with a horizontal coefficient, seen by an
    # ascending track (incidence 38 degrees, heading -12) with 5 mm of noise
    # at every node, as a GeoTIFF on its grid: the void comes back in volume
    # and the misfit is the noise's
    spec = small(**{"subsidence__time_constant": None,
                    "subsidence__horizontal_coefficient": 0.3})  # fmt: skip
    ds = run_scenario(spec, output=tmp_path / "truth").isel(time=-1)
    assert float(ds.y[0]) < float(ds.y[-1])  # rows from the south: node order
    i, h = np.radians(38.0), np.radians(-12.0)
    east, north, up = -np.sin(i) * np.cos(h), np.sin(i) * np.sin(h), np.cos(i)
    los = (east * ds["topographic__horizontal_displacement_x"].values
           + north * ds["topographic__horizontal_displacement_y"].values
           - up * ds["topographic__subsidence"].values).reshape(-1)  # fmt: skip
    rng = np.random.default_rng(3)
    model = build_model(load_scenario(spec))
    observed = tmp_path / "track.tif"
    write_geotiff(observed, model.grid, los + rng.normal(0.0, 0.005, los.size))
    path = write(tmp_path, spec)
    out = tmp_path / "out"
    args = ["infer", str(path), str(observed), "--line-of-sight", "38", "-12",
            "--noise", "0.005", "--output", str(out)]  # fmt: skip
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert printed.startswith(
        "scenario.toml: the void at seam 'main' that explains 480 values of track.tif: "
    )
    assert " m3 (standard error " in printed
    (panel,) = model.schedule.sources
    volume = panel.total(model.grid).volume(model.grid)
    _, thickness = raster_to_grid(read_raster(out / "small_inferred.tif"))
    assert thickness.sum() * 100.0 == pytest.approx(volume, rel=0.05)
    ds = xr.load_dataset(out / "small_inferred.nc")
    assert ds.attrs["chi_square"] == pytest.approx(1.0, abs=0.03)
    # without a horizontal coefficient the option is refused, naming it,
    # before anything is written
    plain = write(tmp_path, small(**{"subsidence__time_constant": None}),
                  name="plain.toml")  # fmt: skip
    elsewhere = tmp_path / "elsewhere"
    args = ["infer", str(plain), str(observed), "--line-of-sight", "38", "-12",
            "--output", str(elsewhere)]  # fmt: skip
    assert main(args) == 2
    assert capsys.readouterr().err == (
        "error: --line-of-sight: the scenario's [subsidence] has no "
        "horizontal_coefficient (the medium's horizontal displacement is part "
        "of what the satellite sees)\n"
    )
    assert not elsewhere.exists()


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
            "block": {
                "type": "bedrock_drop",
                "x": [72.5, 200.0],
                "y": [-10, 200.0],
                "throw": 2.0,
                "start": 1.0,
            }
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


# -- issue 21: outputs inside their folder, not replaced unasked, one run at a time
@pytest.mark.parametrize("name", ["../victim", "/tmp/victim"])
def test_check_refuses_an_output_name_that_is_a_path(tmp_path, capsys, name):
    path = write(tmp_path, small(output__name=name), name="bad.toml")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ScenarioError: bad.toml: [output] name: must be a name, ")
    assert err.count("\n") == 1


def test_run_with_a_name_that_is_a_path_writes_nothing(tmp_path, capsys):
    (tmp_path / "victim.nc").write_text("precious")
    path = write(tmp_path, small(output__name="../victim"), name="bad.toml")
    safe = tmp_path / "safe_out"
    assert main(["run", str(path), "--output", str(safe), "--no-progress"]) == 2
    assert "[output] name: must be a name, not a path" in capsys.readouterr().err
    assert (tmp_path / "victim.nc").read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "victim.nc"]


def test_a_second_run_is_refused_unless_overwrite(tmp_path, capsys):
    path = write(tmp_path, small())
    out = tmp_path / "out"
    run = ["run", str(path), "--output", str(out), "--no-progress"]
    assert main(run) == 0
    capsys.readouterr()
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert main(run) == 2
    err = capsys.readouterr().err
    assert err == (
        f"error: cannot write the run: {out / 'small.nc'} exists (with 4 more of "
        "the run's files); run with --overwrite to replace them, or give another "
        "--output\n"
    )
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert main([*run, "--overwrite"]) == 0
    assert f"written: {out / 'small.nc'}" in capsys.readouterr().out
    # --resume carries on (here: a finished run, left as it is)
    assert main([*run, "--resume"]) == 0
    with pytest.raises(SystemExit) as stop:
        main([*run, "--resume", "--overwrite"])
    assert stop.value.code == 2
    assert "not allowed with argument --resume" in capsys.readouterr().err


def test_a_run_into_a_locked_output_exits_2(tmp_path, capsys):
    path = write(tmp_path, small())
    process = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (tmp_path / "small.lock").write_text(f"{process.pid}\n")
        run = ["run", str(path), "--output", str(tmp_path), "--no-progress"]
        assert main(run) == 2
        err = capsys.readouterr().err
        assert err.startswith(
            f"error: cannot write small into {tmp_path}: another run (process "
            f"{process.pid}) is writing it"
        )
        assert not (tmp_path / "small.nc").exists()
    finally:
        process.kill()
        process.wait()
    # the process is gone: its lock is stale
    assert main(run) == 0
    assert not (tmp_path / "small.lock").exists()


def interrupt_at_step(monkeypatch, stop):
    """Ctrl-C (a KeyboardInterrupt) in the ``stop``-th step of the time loop."""
    from landlab_subsidence.scenario.build import Model

    step = Model.step
    calls = []

    def interrupted(self):
        calls.append(1)
        if len(calls) == stop:
            raise KeyboardInterrupt
        step(self)

    monkeypatch.setattr(Model, "step", interrupted)


def test_ctrl_c_is_one_line_saying_how_to_resume_with_status_130(
    tmp_path, capsys, monkeypatch
):
    import shlex

    path = write(tmp_path, small())
    out = tmp_path / "out dir"  # quoted in the command it prints
    run = ["run", str(path), "--output", str(out), "--no-progress"]
    assert main([*run, "--output", str(tmp_path / "through")]) == 0
    capsys.readouterr()
    with monkeypatch.context() as patch:
        interrupt_at_step(patch, 4)
        assert main(run) == 130
    captured = capsys.readouterr()
    assert captured.out == ""
    command = shlex.join(["landlab-subsidence", *run, "--resume"])
    assert captured.err == (
        f"interrupted: {out / 'small.nc'} holds the frames written so far; carry "
        f"the run on with: {command}\n"
    )
    assert not (out / "small.lock").exists()
    # the line's own command carries it on, to the file of the run through
    printed = shlex.split(captured.err.split("with: ")[1])
    assert printed[0] == "landlab-subsidence"
    assert main(printed[1:]) == 0
    resumed = xr.load_dataset(out / "small.nc")
    assert resumed.identical(xr.load_dataset(tmp_path / "through" / "small.nc"))


def test_ctrl_c_before_the_first_frame(tmp_path, capsys, monkeypatch):
    from landlab_subsidence.scenario import run as run_module

    path = write(tmp_path, small())

    def interrupted(model, step):
        raise KeyboardInterrupt

    monkeypatch.setattr(run_module, "_frame", interrupted)
    run = ["run", str(path), "--output", str(tmp_path / "out"), "--no-progress"]
    assert main(run) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("interrupted before the run wrote its first frame into ")
    assert err.endswith("--no-progress --overwrite\n")


def _sigint_as_a_terminal_gives_it():
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_of_a_real_process_is_one_line(tmp_path):
    import os
    import signal
    import struct
    import time

    # steps enough that the run is far from done when the signal comes, on
    # an idle machine too (2,000 steps were done in time there)
    spec = small(time__steps=10**6)
    spec["grid"] = {"shape": [60, 80], "spacing": 10.0}
    path = write(tmp_path, spec)
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "landlab_subsidence", "run", str(path), "--output",
         str(out), "--no-progress"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # a run that does not stop can be made to print where it is
        env={**os.environ, "PYTHONFAULTHANDLER": "1"},
        # SIGINT as a terminal's command gets it: a suite started in the
        # background of a shell without job control ignores SIGINT, and a
        # run started from it would ignore its Ctrl-C too
        preexec_fn=_sigint_as_a_terminal_gives_it,
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        frames = 0
        while frames < 2:  # the number of records in the file's header
            assert process.poll() is None and time.monotonic() < deadline
            time.sleep(0.05)
            if (out / "small.nc").exists():
                with open(out / "small.nc", "rb") as f:
                    head = f.read(8)
                if len(head) == 8:
                    frames = struct.unpack(">i", head[4:])[0]
        process.send_signal(signal.SIGINT)
        try:
            stdout, stderr = process.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            # (twice on 24 December in suites started in the background,
            # before the run was given SIGINT's default, and once earlier
            # that day in a loaded suite): its threads' stacks, to say where
            process.send_signal(signal.SIGABRT)
            _, stacks = process.communicate(timeout=30)
            pytest.fail(f"the run went on 60 s after Ctrl-C; its stacks:\n{stacks}")
    finally:
        process.kill()
        process.wait()
    assert process.returncode == 130, stderr
    assert stdout == ""
    assert stderr.startswith(f"interrupted: {out / 'small.nc'} holds the frames")
    assert stderr.count("\n") == 1
    assert stderr.endswith("--no-progress --resume\n")
    assert not (out / "small.lock").exists()


def test_version(capsys):
    import importlib.metadata

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    version = importlib.metadata.version("landlab-subsidence")
    assert capsys.readouterr().out == f"landlab-subsidence {version}\n"
    proc = subprocess.run(
        [sys.executable, "-m", "landlab_subsidence", "--version"],
        capture_output=True,
        text=True,
    )
    assert (proc.returncode, proc.stdout) == (0, f"landlab-subsidence {version}\n")


# -- a command line that answers at once --------------------------------------------
#: What help, ``default`` and ``--version`` must not load: Landlab, the engine
#: (and numba under it), and the scientific stack the commands run on.
HEAVY = ("landlab", "numba", "numpy", "xarray", "scipy", "dask")

QUICK_COMMANDS = """
import contextlib, io, sys
from landlab_subsidence.cli import COMMANDS, main
calls = [["--help"], ["--version"], ["default"]]
calls += [[command.name, "--help"] for command in COMMANDS]
for argv in calls:
    with contextlib.redirect_stdout(io.StringIO()):
        try:
            main(argv)
        except SystemExit:
            pass
heavy = {heavy!r}
print(" ".join(sorted(m for m in sys.modules if m.split(".")[0] in heavy
                      or m.startswith("landlab_subsidence.engine"))))
"""


def test_help_default_and_version_load_neither_landlab_nor_the_engine():
    proc = subprocess.run(
        [sys.executable, "-c", QUICK_COMMANDS.format(heavy=HEAVY)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == ""
    # the checker can fail: the package's own names still import them
    proc = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys; from landlab_subsidence import FiniteCellSubsidence; "
            "print('landlab' in sys.modules, 'numba' in sys.modules)",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.stdout.split() == ["True", "True"], proc.stderr


def helps():
    """Each command's ``--help``, by its name."""
    from landlab_subsidence.cli import parser

    commands = parser()._subparsers._group_actions[0].choices
    return {name: sub.format_help() for name, sub in commands.items()}


def test_every_command_says_in_a_line_what_it_does():
    from landlab_subsidence.cli import COMMANDS

    texts = helps()
    assert list(texts) == [c.name for c in COMMANDS]
    for command in COMMANDS:
        description = texts[command.name].split("\n\n")[1]
        first = command.help[0].upper() + command.help[1:] + "."
        assert " ".join(description.split()).startswith(first), command.name
    top = subprocess.run(
        [sys.executable, "-m", "landlab_subsidence", "--help"],
        capture_output=True,
        text=True,
    ).stdout
    # (argparse wraps the lines to the terminal's width)
    listed = " ".join(top.split())
    for command in COMMANDS:
        assert f" {command.name} {command.help} " in listed, command.name


def test_each_choice_list_is_printed_once():
    from landlab_subsidence.calibrate import PARAMETERS

    text = " ".join(helps()["calibrate"].split())
    assert "{" not in text
    for name in PARAMETERS[3:]:
        # (--prior's help names "inflection_offset/depth", another key)
        assert len(re.findall(rf"\b{name}\b(?!/)", text)) == 1, name
    assert ", ".join(PARAMETERS) in text

@pytest.mark.parametrize(
    "times, message",
    [
        (["-1", "-1"], "1 time(s), -1 to -1"),
        (["0", "0"], "1 time(s), 0 to 0"),
        (["1e9", "1"], "2 time(s), 1 to 1e+09"),
    ],
)
def test_infer_refuses_a_survey_of_times(tmp_path, capsys, times, message):
    # their times were ignored, where calibrate refuses them
    path = write(tmp_path, small(**{"subsidence__time_constant": None}))
    survey = tmp_path / "s.csv"
    rows = [f"{50 + 10 * k},50,{t},0.1" for k, t in enumerate(times)]
    survey.write_text("x,y,time,subsidence\n" + "\n".join(rows) + "\n")
    assert main(["infer", str(path), str(survey), "--output", str(tmp_path)]) == 2
    assert capsys.readouterr().err == (
        f"error: s.csv: observed: the survey has a time column ({message}); the "
        "inversion explains one map of the subsidence the void has made in all: "
        "give the survey without it\n"
    )


def test_infer_names_the_survey_once_and_refuses_a_value_beyond_sense(
    tmp_path, capsys
):
    # "s.csv: s.csv: ..."; 1e300 ran to "void 0 m3, rms residual inf", status 0
    path = write(tmp_path, small(**{"subsidence__time_constant": None}))
    survey = tmp_path / "s.csv"
    survey.write_text("x,y,subsidence\n50,50,1e300\n60,50,0.1\n")
    assert main(["infer", str(path), str(survey), "--output", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: s.csv: subsidence must be at most 10000, got 1e+300")
    assert not list(tmp_path.glob("*_inferred*"))


def test_calibrate_bounds_its_steps_as_a_scenario_does(tmp_path, capsys):
    # a survey time of 1e9 asked for 7.45 GiB of step ends
    path = write(tmp_path, small())
    survey = tmp_path / "s.csv"
    rows = "".join(f"{50 + 10 * k},50,{t},0.1\n" for k, t in enumerate([1, 2, 1e9]))
    survey.write_text("x,y,time,subsidence\n" + rows)
    assert main(["calibrate", str(path), str(survey), "--output", str(tmp_path)]) == 2
    assert capsys.readouterr().err == (
        "error: s.csv: times: the last observation (1e+09) is 1e+09 steps of dt (1) "
        "after t0 (0); a fit runs at most 1e+07 steps, as a scenario does\n"
    )

def test_calibrate_with_a_prior_prints_it_with_intervals(tmp_path, capsys):
    # a prior from practice on q, a robust loss and the profile interval:
    # the prior is printed beside q, and the interval holds its value
    spec = small(**{"subsidence__cell_height": 10.0})
    survey = survey_of_run(tmp_path, spec, count=60)
    path = write(tmp_path, spec)
    argv = ["calibrate", str(path), str(survey), "--output", str(tmp_path),
            "--prior", "subsidence_factor=0.9,0.05", "--intervals",
            "--noise", "0.005", "--loss", "soft_l1",
            "--parameters", "subsidence_factor"]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "(prior 0.9, sd 0.05" in printed
    values = printed_values(printed)
    lines = printed.split("95 % profile-likelihood intervals:\n")[1].splitlines()
    for name, line in zip(["subsidence_factor"], lines, strict=False):
        label, ends = line.split(": ")
        low, high = (float(v.split()[0]) for v in ends.split(" to "))
        assert label.strip() == name and low < values[name][0] < high
    assert main(argv[:5] + ["--prior", "subsidence_factor=0.9", "--overwrite"]) == 2
    assert "--prior subsidence_factor=0.9: give NAME=MEAN,SD" in capsys.readouterr().err


def test_calibrate_warns_of_what_the_survey_cannot_determine(tmp_path, capsys):
    # five benchmarks in a corner the trough barely reaches: q is not
    # determined (0.90 +/- 0.45), which a warning line says; the fit
    # converged, so the exit status is still 0
    spec = small()
    path = write(tmp_path, spec)
    grid = build_model(load_scenario(path)).grid
    x0, y0 = float(grid.x_of_node.min()), float(grid.y_of_node.min())
    survey = tmp_path / "corner.csv"
    rows = [f"{x0 + k * grid.dx},{y0},0.0" for k in range(5)]
    survey.write_text("x,y,subsidence\n" + "\n".join(rows) + "\n")
    argv = ["calibrate", str(path), str(survey), "--output", str(tmp_path),
            "--parameters", "subsidence_factor"]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr()
    assert "warning: the data do not determine subsidence_factor" in printed.err
    assert "(not determined)" in printed.out
