"""A run's files say whether it finished, and ``--resume`` gives the run or nothing.

Issue 21 (hardening): the NetCDF file is marked ``run_status = "unfinished"``
until its last frame is written; the maps and GIS files are written into
temporary names and renamed into place once complete, and those of a run
written before are removed before a run starts over; ``--resume`` refuses a
file whose inputs (the scenario, a roof file...) changed since, or that is
cut short or corrupt, with a one-line error saying so, and never resumes from
a zeroed state or allocates what a corrupt header says.
"""

import os
import shutil
import struct
import subprocess
import sys
import textwrap
import warnings

import netCDF4
import numpy as np
import pytest
import xarray as xr
from landlab import RasterModelGrid
from landlab.io import esri_ascii
from scenario_support import small
from scenario_support import write

from landlab_subsidence.cli import main
from landlab_subsidence.io.netcdf import CHECKSUM
from landlab_subsidence.io.netcdf import UnfinishedRunWarning
from landlab_subsidence.io.netcdf import read_run
from landlab_subsidence.io.netcdf import run_status
from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import build
from landlab_subsidence.scenario import run_scenario
from landlab_subsidence.scenario.run import InputChangedError
from landlab_subsidence.scenario.run import ResumeError
from landlab_subsidence.scenario.run import output_files


class Killed(Exception):
    pass


def kill_at(monkeypatch, step):
    """Make the model's step raise at its ``step``-th call, as a kill would stop it."""
    original = build.Model.step
    calls = {"n": 0}

    def step_or_die(self, *args, **kwargs):
        calls["n"] += 1
        if calls["n"] == step:
            raise Killed
        return original(self, *args, **kwargs)

    monkeypatch.setattr(build.Model, "step", step_or_die)


def leftovers(folder):
    """Temporary files in ``folder`` (hidden ``.tmp`` names)."""
    return sorted(p.name for p in folder.iterdir() if ".tmp" in p.name)


# -- the unfinished mark -----------------------------------------------------------
def test_a_finished_run_is_marked_finished(tmp_path):
    run_scenario(small(output__name="run"), output=tmp_path)
    path = tmp_path / "run.nc"
    with xr.open_dataset(path) as ds:
        assert ds.attrs["run_status"] == "finished"
        assert ds.attrs["frames_expected"] == ds.attrs["frames_written"] == 7
        assert ds.sizes["time"] == 7
    assert run_status(path) == "finished"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_run(path)


def test_a_run_killed_mid_way_is_marked_unfinished(tmp_path, monkeypatch):
    spec = small(output__name="run")
    kill_at(monkeypatch, 4)
    with pytest.raises(Killed):
        run_scenario(spec, output=tmp_path)
    path = tmp_path / "run.nc"
    with xr.open_dataset(path) as ds:
        assert ds.attrs["run_status"] == "unfinished"
        assert ds.attrs["frames_expected"] == 7
        assert ds.sizes["time"] == 4
    assert run_status(path) == "unfinished"
    with pytest.warns(UnfinishedRunWarning, match=r"run.nc is unfinished: .* 4 frame"):
        ds = read_run(path)
    assert ds.attrs["run_status"] == "unfinished"
    monkeypatch.undo()
    run_scenario(spec, output=tmp_path, resume=True)
    assert run_status(path) == "finished"


def test_a_finished_file_cut_back_reads_as_unfinished(tmp_path):
    run_scenario(small(output__name="run"), output=tmp_path)
    path = tmp_path / "run.nc"
    with open(path, "r+b") as f:
        f.seek(4)
        f.write(struct.pack(">i", 3))
    assert run_status(path) == "unfinished"


# -- maps and GIS files: whole or absent -------------------------------------------
def test_maps_and_gis_files_leave_no_temporary_file(tmp_path):
    spec = small(output__name="run", output__maps=True, output__gis=True)
    run_scenario(spec, output=tmp_path)
    files = output_files(build.build_model(_load(spec)).scenario, tmp_path)
    assert all(p.stat().st_size > 0 for p in files)
    assert leftovers(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in files)


def _load(spec):
    from landlab_subsidence.scenario import load_scenario

    return load_scenario(spec)


def test_a_map_that_fails_half_way_is_not_left(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    original = Figure.savefig

    def half_then_fail(self, fname, *args, **kwargs):
        if "history" in str(fname):
            with open(fname, "wb") as f:
                f.write(b"\x89PNG half")
            raise OSError("disk full")
        return original(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", half_then_fail)
    spec = small(output__name="run", output__maps=True)
    with pytest.raises(OSError, match="disk full"):
        run_scenario(spec, output=tmp_path)
    assert not (tmp_path / "run_history.png").exists()
    assert leftovers(tmp_path) == []
    # the maps drawn before it go too: half a set beside a finished NetCDF
    # file would look like a finished run's (tests/scenario/test_full_disk.py)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]


def test_gis_files_that_fail_half_way_are_not_left(tmp_path, monkeypatch):
    from landlab_subsidence.io import vector

    def half_then_fail(path, *args, **kwargs):
        path.write_bytes(b"SQLite format 3\0 half")
        raise OSError("disk full")

    monkeypatch.setattr(vector, "write_geopackage", half_then_fail)
    spec = small(output__name="run", output__gis=True)
    with pytest.raises(OSError, match="disk full"):
        run_scenario(spec, output=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]


def test_a_run_starting_over_removes_the_previous_maps_first(tmp_path, monkeypatch):
    spec = small(output__name="run", output__maps=True, output__gis=True)
    run_scenario(spec, output=tmp_path)
    assert len(list(tmp_path.iterdir())) == 10
    # what a killed run left half-written, and another process's file
    (tmp_path / f".run_profile.png.{2**22 + 7}.tmp").write_bytes(b"half")
    (tmp_path / f".run.{2**22 + 7}.tmp_contours.gpkg").write_bytes(b"half")
    (tmp_path / "notes.txt").write_text("mine")
    kill_at(monkeypatch, 2)
    with pytest.raises(Killed):
        run_scenario(spec, output=tmp_path, overwrite=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", "run.nc"]
    assert run_status(tmp_path / "run.nc") == "unfinished"


# -- resume: the run or nothing ----------------------------------------------------
def roof_scenario(folder, roof=-30.0):
    grid = RasterModelGrid((20, 24), xy_spacing=10.0)
    grid.add_field("roof", np.full(grid.number_of_nodes, roof), at="node")
    with open(folder / "roof.asc", "w") as stream:
        esri_ascii.dump(grid, stream, name="roof", at="node")
    spec = small(output__name="run")
    spec["seams"]["main"]["roof_elevation"] = {"file": "roof.asc"}
    return write(folder, spec)


def stop_after(frame):
    def callback(model, step):
        if step == frame:
            raise Killed

    return callback


def test_the_inputs_digests_are_recorded(tmp_path):
    scenario = roof_scenario(tmp_path)
    run_scenario(scenario, output=tmp_path / "out")
    with xr.open_dataset(tmp_path / "out" / "run.nc") as ds:
        digests = ds.attrs["input_sha256"]
    assert '"roof.asc": "' in digests and '"scenario.toml": "' in digests


def test_a_resume_after_a_roof_file_changed_is_refused_naming_it(tmp_path):
    scenario = roof_scenario(tmp_path)
    out = tmp_path / "out"
    with pytest.raises(Killed):
        run_scenario(scenario, output=out, callback=stop_after(3))
    before = (out / "run.nc").read_bytes()
    roof_scenario(tmp_path, roof=-30.5)
    with pytest.raises(InputChangedError) as err:
        run_scenario(scenario, output=out, resume=True)
    message = str(err.value)
    assert message.startswith(f"cannot resume: {tmp_path / 'roof.asc'} changed since ")
    assert "--overwrite" in message and "\n" not in message
    assert isinstance(err.value, ScenarioError) and isinstance(err.value, ResumeError)
    assert (out / "run.nc").read_bytes() == before
    # and through the command line: one line, exit status 2
    roof_scenario(tmp_path, roof=-30.5)
    assert main(["run", str(scenario), "--output", str(out), "--resume"]) == 2


def test_a_resume_after_the_scenario_file_changed_is_refused_naming_it(tmp_path):
    scenario = roof_scenario(tmp_path)
    out = tmp_path / "out"
    with pytest.raises(Killed):
        run_scenario(scenario, output=out, callback=stop_after(2))
    scenario.write_text("# edited\n" + scenario.read_text())
    with pytest.raises(InputChangedError, match=r"scenario.toml changed since"):
        run_scenario(scenario, output=out, resume=True)
    # put back as it was, the run carries on to the file of the run through
    scenario.write_text(scenario.read_text().removeprefix("# edited\n"))
    run_scenario(scenario, output=out, resume=True)
    run_scenario(scenario, output=tmp_path / "through")
    assert (out / "run.nc").read_bytes() == (
        tmp_path / "through" / "run.nc"
    ).read_bytes()


def test_the_command_line_says_which_file_changed(tmp_path, capsys):
    scenario = roof_scenario(tmp_path)
    out = tmp_path / "out"
    with pytest.raises(Killed):
        run_scenario(scenario, output=out, callback=stop_after(2))
    roof_scenario(tmp_path, roof=-31.0)
    assert main(["run", str(scenario), "--output", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ScenarioError: cannot resume: ")
    assert "roof.asc changed since" in err and err.count("\n") == 1


@pytest.fixture(scope="module")
def stopped(tmp_path_factory):
    """A run of a bigger grid stopped after its fourth frame (its file, unfinished)."""
    folder = tmp_path_factory.mktemp("stopped")
    spec = small(output__name="run", grid__shape=[60, 80])
    with pytest.raises(Killed):
        run_scenario(spec, output=folder, callback=stop_after(4))
    return spec, folder / "run.nc"


def copy_of(stopped, folder):
    spec, path = stopped
    folder.mkdir(exist_ok=True)
    shutil.copy(path, folder / "run.nc")
    return spec, folder / "run.nc"


@pytest.mark.parametrize("cut", [1, 100, 1024, 5000, 20_000, 40_000, 100_000])
def test_a_resume_of_a_file_cut_short_is_refused(stopped, tmp_path, cut):
    spec, path = copy_of(stopped, tmp_path / "out")
    os.truncate(path, path.stat().st_size - cut)
    before = path.read_bytes()
    with pytest.raises(ResumeError) as err:
        run_scenario(spec, output=tmp_path / "out", resume=True)
    message = str(err.value)
    assert message.startswith(f"cannot resume: {path} is cut short or corrupt: ")
    assert message.endswith(
        "; the file cannot be resumed, rerun with --overwrite to start again"
    )
    assert "\n" not in message
    assert path.read_bytes() == before


def test_a_resume_of_a_file_cut_inside_its_header_is_refused(stopped, tmp_path):
    spec, path = copy_of(stopped, tmp_path / "out")
    for size in (200, 40, 5):
        os.truncate(path, size)
        with pytest.raises(ResumeError, match="cannot be resumed|cut short"):
            run_scenario(spec, output=tmp_path / "out", resume=True)


def _dimension_length_offset(data, name):
    """Where the length of dimension ``name`` lies in a classic NetCDF header."""
    encoded = name.encode()
    padded = encoded + b"\0" * (-len(encoded) % 4)
    at = data.index(struct.pack(">i", len(encoded)) + padded, 12)
    return at + 4 + len(padded)


@pytest.mark.parametrize("dim", ["x", "y"])
def test_a_resume_of_a_corrupt_header_is_refused_without_allocating(
    stopped, tmp_path, dim
):
    spec, path = copy_of(stopped, tmp_path / "out")
    data = bytearray(path.read_bytes())
    at = _dimension_length_offset(data, dim)
    data[at : at + 4] = struct.pack(">i", 2**31 - 1)
    path.write_bytes(bytes(data))
    with pytest.raises(
        ResumeError, match=r"is cut short or corrupt: its header gives \d+ bytes"
    ):
        run_scenario(spec, output=tmp_path / "out", resume=True)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS")
def test_a_corrupt_header_allocates_nothing(stopped, tmp_path):
    # a header saying 8 GiB a variable, read by a process that may allocate
    # 1 GiB more than it holds: a clean error, not a MemoryError
    spec, path = copy_of(stopped, tmp_path / "out")
    data = bytearray(path.read_bytes())
    at = _dimension_length_offset(data, "x")
    data[at : at + 4] = struct.pack(">i", 2**24)
    path.write_bytes(bytes(data))
    script = textwrap.dedent(
        f"""
        import resource, sys
        import netCDF4, xarray
        import landlab_subsidence.engine
        from landlab_subsidence.scenario import run_scenario
        from landlab_subsidence.scenario.run import ResumeError
        with open("/proc/self/status") as status:
            held = next(int(line.split()[1]) for line in status
                        if line.startswith("VmSize:")) * 1024
        resource.setrlimit(resource.RLIMIT_AS, (held + (1 << 30),) * 2)
        try:
            run_scenario({spec!r}, output={str(tmp_path / "out")!r}, resume=True)
        except ResumeError as err:
            print(err)
            sys.exit(0)
        sys.exit(1)
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert "is cut short" in result.stdout and "cannot be resumed" in result.stdout


def test_a_resume_of_a_frame_whose_values_changed_is_refused(stopped, tmp_path):
    # the same size, the header whole: the last frame's digest catches it
    spec, path = copy_of(stopped, tmp_path / "out")
    with netCDF4.Dataset(path, "a") as nc:
        var = nc.variables["state__pending_subsidence"]
        values = var[-1]
        values[10, 10] += 1.0
        var[-1] = values
    with pytest.raises(ResumeError) as err:
        run_scenario(spec, output=tmp_path / "out", resume=True)
    assert str(err.value) == (
        f"cannot resume: {path} is corrupt: frame 3 of 4 does not hold the values "
        "it was written with (its sha256 differs); the file cannot be resumed, "
        "rerun with --overwrite to start again"
    )


def test_a_resume_of_zeroed_records_is_refused(stopped, tmp_path):
    # what a file cut short reads as once a tool pads it back: zeros
    spec, path = copy_of(stopped, tmp_path / "out")
    size = path.stat().st_size
    os.truncate(path, size - 3000)
    os.truncate(path, size)
    with pytest.raises(ResumeError, match=r"frame 3 of 4 does not hold the values"):
        run_scenario(spec, output=tmp_path / "out", resume=True)


def test_every_frame_carries_its_digest(stopped):
    _, path = stopped
    with netCDF4.Dataset(path) as nc:
        digests = nc.variables[CHECKSUM][:]
    assert digests.shape == (4, 64)
    assert len({bytes(d) for d in np.asarray(digests)}) == 4


def test_an_intact_stopped_run_resumes_to_the_run_through(stopped, tmp_path):
    spec, path = copy_of(stopped, tmp_path / "out")
    run_scenario(spec, output=tmp_path / "out", resume=True)
    run_scenario(spec, output=tmp_path / "through")
    assert path.read_bytes() == (tmp_path / "through" / "run.nc").read_bytes()


def plan_scenario(folder, x1=160.0):
    import pyogrio.raw
    import shapely

    ring = [(60.0, 50.0), (x1, 50.0), (x1, 140.0), (60.0, 140.0)]
    pyogrio.raw.write(
        folder / "plan.geojson",
        np.array([shapely.to_wkb(shapely.Polygon(ring))], dtype=object),
        [np.array(["P-1"], dtype=object)],
        ["NAME"],
        geometry_type="Polygon",
        crs="EPSG:32633",
        driver="GeoJSON",
    )
    spec = small(output__name="run", grid__crs="EPSG:32633")
    source = spec["sources"]["p1"]
    del source["x"], source["y"]
    source.update(file="plan.geojson", name_field="NAME")
    return spec


@pytest.mark.parametrize("given", ["dict", "file"])
def test_a_resume_after_a_plan_file_changed_is_refused_naming_it(
    tmp_path, given, monkeypatch
):
    monkeypatch.chdir(tmp_path)  # a dict's files are the current folder's
    spec = plan_scenario(tmp_path)
    scenario = spec if given == "dict" else write(tmp_path, spec)
    out = tmp_path / "out"
    with pytest.raises(Killed):
        run_scenario(scenario, output=out, callback=stop_after(2))
    with xr.open_dataset(out / "run.nc") as ds:
        assert '"plan.geojson": "' in ds.attrs["input_sha256"]
    plan_scenario(tmp_path, x1=170.0)
    # the outlines changed the scenario too: the file is named all the same
    with pytest.raises(InputChangedError, match=r"plan.geojson changed since"):
        run_scenario(scenario, output=out, resume=True)


def test_a_process_killed_mid_run_leaves_an_unfinished_file(tmp_path):
    import signal
    import time

    spec = small(output__name="run", time__steps=400, output__maps=True)
    spec["grid"] = {"shape": [60, 80], "spacing": 10.0}
    path = write(tmp_path, spec)
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "landlab_subsidence", "run", str(path), "--output",
         str(out), "--no-progress"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )  # fmt: skip
    frames = 0
    try:
        deadline = time.monotonic() + 120
        while frames < 3 and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
            if (out / "run.nc").exists():
                with open(out / "run.nc", "rb") as f:
                    head = f.read(8)
                if len(head) == 8:
                    frames = struct.unpack(">i", head[4:])[0]
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait()
    assert process.returncode == -signal.SIGKILL
    assert run_status(out / "run.nc") == "unfinished"
    with pytest.warns(UnfinishedRunWarning):
        ds = read_run(out / "run.nc")
    assert 3 <= ds.sizes["time"] < ds.attrs["frames_expected"] == 401
    assert not any(p.suffix == ".png" for p in out.iterdir())
