"""A run's files: inside its output folder, never replaced unasked, one run at a time.

Issue 21: ``[output] name`` is a name, not a path (the schema refuses one,
and every path a run joins is checked to lie inside its folder); the files
of a run written before are replaced only with ``overwrite`` (``resume``
carries on as before); and a run holds ``<name>.lock`` in its folder while
it writes, so that a second run into the same output is refused while the
first runs, and the lock of a killed run is taken over.
"""

import json
import os
import subprocess
import sys
import time

import pytest
import xarray as xr
from scenario_support import small
from scenario_support import write

from landlab_subsidence.scenario import ScenarioError
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario
from landlab_subsidence.scenario.outputs import OutputError
from landlab_subsidence.scenario.outputs import inside
from landlab_subsidence.scenario.run import OutputExistsError
from landlab_subsidence.scenario.run import OutputLockedError
from landlab_subsidence.scenario.run import ResumeError
from landlab_subsidence.scenario.run import output_files
from landlab_subsidence.scenario.run import output_lock


def everything(root):
    """Every file and folder under ``root``, as paths relative to it."""
    return sorted(p.relative_to(root).as_posix() for p in root.rglob("*"))


def contents(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


# -- names are names -------------------------------------------------------------
PATHS = {
    "../victim": "it holds a folder separator '/'",
    "sub/run": "it holds a folder separator '/'",
    "..\\victim": "it holds a folder separator '\\\\'",
    "..": "it is '..'",
    ".": "it is '.'",
    "run\0.nc": "it holds a NUL character",
    "   ": "it is empty",
    "C:victim": "it is an absolute path",
}


@pytest.mark.parametrize("name", sorted(PATHS))
def test_a_name_that_is_a_path_is_refused_naming_table_and_key(name, tmp_path):
    with pytest.raises(ScenarioError) as err:
        load_scenario(small(output__name=name))
    assert str(err.value).startswith(
        "<scenario>: [output] name: must be a name, not a path ("
        f"{PATHS[name]}), got "
    )
    assert "\n" not in str(err.value)


def test_a_relative_name_writes_nothing_outside_the_folder(tmp_path):
    (tmp_path / "victim.nc").write_text("precious")
    spec = small(output__name="../victim", output__maps=True)
    with pytest.raises(ScenarioError, match=r"\[output\] name: must be a name"):
        run_scenario(spec, output=tmp_path / "safe_out")
    assert everything(tmp_path) == ["victim.nc"]
    assert (tmp_path / "victim.nc").read_text() == "precious"


def test_an_absolute_name_is_refused(tmp_path):
    target = tmp_path / "elsewhere" / "victim"
    with pytest.raises(ScenarioError, match="it is an absolute path"):
        run_scenario(small(output__name=str(target)), output=tmp_path / "safe_out")
    assert everything(tmp_path) == []


def test_a_name_read_from_a_file_is_refused_naming_the_file(tmp_path):
    path = write(tmp_path, small(output__name="../../escaped"), name="bad.toml")
    with pytest.raises(ScenarioError, match=r"^bad\.toml: \[output\] name: must be"):
        load_scenario(path)


def test_a_folder_with_a_nul_is_refused():
    with pytest.raises(ScenarioError, match=r"\[output\] folder: must not hold a NUL"):
        load_scenario(small(output__folder="out\0put"))


def test_plain_names_are_kept():
    for name in ("run", "run.v2", "panel 1", "..run", "-x", "ünïcode"):
        assert load_scenario(small(output__name=name)).spec["output"]["name"] == name


def test_every_path_is_checked_to_lie_inside_the_folder(tmp_path):
    assert inside(tmp_path, "run.nc") == tmp_path / "run.nc"
    for name in ("../run.nc", "/tmp/run.nc", "a/b.nc", "..", "a\0b"):
        with pytest.raises(OutputError, match="is not inside the output folder"):
            inside(tmp_path, name)
    # a file of the folder that is a link to another folder's
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "small.nc").symlink_to(tmp_path / "victim.nc")
    with pytest.raises(OutputError, match="is not inside the output folder"):
        inside(tmp_path / "out", "small.nc")
    # the folder itself may be a link
    (tmp_path / "linked").symlink_to(tmp_path / "out", target_is_directory=True)
    assert inside(tmp_path / "linked", "run.nc") == tmp_path / "linked" / "run.nc"


def test_a_run_does_not_write_through_a_link_out_of_its_folder(tmp_path):
    (tmp_path / "victim.nc").write_text("precious")
    out = tmp_path / "out"
    out.mkdir()
    (out / "small.nc").symlink_to(tmp_path / "victim.nc")
    with pytest.raises(OutputError, match="small.nc is not inside the output folder"):
        run_scenario(small(), output=out, overwrite=True)
    assert (tmp_path / "victim.nc").read_text() == "precious"
    assert everything(out) == ["small.nc"]


def test_output_files_lists_what_a_run_writes(tmp_path):
    spec = small(output__maps=True)
    ds = run_scenario(spec, output=tmp_path)
    files = output_files(load_scenario(spec), tmp_path)
    assert files[0] == tmp_path / "small.nc"
    assert sorted(p.name for p in files) == everything(tmp_path)
    assert ds.sizes["time"] == 7


# -- a finished run is not replaced unasked ----------------------------------------
def test_a_second_run_is_refused_and_touches_nothing(tmp_path):
    spec = small(output__maps=True)
    run_scenario(spec, output=tmp_path)
    before = contents(tmp_path)
    stamps = {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()}
    with pytest.raises(OutputExistsError) as err:
        run_scenario(spec, output=tmp_path)
    assert str(err.value) == (
        f"cannot write the run: {tmp_path / 'small.nc'} exists (with 9 more of "
        "the run's files); run with --overwrite to replace them, or give another "
        "--output"
    )
    assert isinstance(err.value, ValueError)
    assert contents(tmp_path) == before
    assert {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()} == stamps


def test_any_one_of_the_files_is_enough_to_refuse(tmp_path):
    (tmp_path / "small_damage.tif").write_text("a map of before")
    with pytest.raises(OutputExistsError, match="small_damage.tif exists; run with"):
        run_scenario(small(), output=tmp_path)
    assert everything(tmp_path) == ["small_damage.tif"]
    # files the run does not write are not in the way
    (tmp_path / "small_damage.tif").unlink()
    (tmp_path / "small_subsidence.png").write_text("maps: false")
    run_scenario(small(), output=tmp_path)


def test_overwrite_replaces_the_run(tmp_path):
    first = run_scenario(small(), output=tmp_path)
    changed = small(subsidence__subsidence_factor=0.5)
    second = run_scenario(changed, output=tmp_path, overwrite=True)
    on_disk = xr.load_dataset(tmp_path / "small.nc")
    assert on_disk.identical(second)
    assert not on_disk.identical(first)


def test_an_unfinished_run_is_refused_with_how_to_resume(tmp_path):
    def stop(model, step):
        if step == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_scenario(small(), output=tmp_path, callback=stop)
    with pytest.raises(OutputExistsError) as err:
        run_scenario(small(), output=tmp_path)
    assert "an unfinished run of this scenario (step 2 of 6); run with --resume " in (
        str(err.value)
    )
    # --resume carries on as before, and a run through is the same file
    resumed = run_scenario(small(), output=tmp_path, resume=True)
    assert resumed.identical(run_scenario(small(), output=tmp_path, overwrite=True))


def test_resume_and_overwrite_exclude_each_other(tmp_path):
    with pytest.raises(ValueError, match="resume and overwrite exclude each other"):
        run_scenario(small(), output=tmp_path, resume=True, overwrite=True)
    assert everything(tmp_path) == []


def test_a_refused_run_into_a_new_folder_leaves_no_folder(tmp_path):
    with pytest.raises(ResumeError):
        run_scenario(small(), output=tmp_path / "new", resume=True)
    assert everything(tmp_path) == []


# -- one run at a time ---------------------------------------------------------------
@pytest.fixture
def live_pid():
    """The process id of a process that runs while the test does."""
    process = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    yield process.pid
    process.kill()
    process.wait()


@pytest.fixture
def dead_pid():
    """The process id of a process that has ended (and been reaped)."""
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait()
    return process.pid


def test_a_run_holds_the_lock_and_removes_it(tmp_path):
    seen = []

    def look(model, step):
        seen.append((tmp_path / "small.lock").read_text())

    run_scenario(small(), output=tmp_path, callback=look)
    assert set(seen) == {f"{os.getpid()}\n"}
    assert not (tmp_path / "small.lock").exists()


def test_the_lock_is_removed_when_the_run_fails(tmp_path):
    def fail(model, step):
        raise RuntimeError("stop")

    with pytest.raises(RuntimeError):
        run_scenario(small(), output=tmp_path, callback=fail)
    assert everything(tmp_path) == ["small.nc"]


def test_a_second_run_is_refused_while_a_live_process_holds_the_lock(
    tmp_path, live_pid
):
    (tmp_path / "small.lock").write_text(f"{live_pid}\n")
    with pytest.raises(OutputLockedError) as err:
        run_scenario(small(), output=tmp_path)
    assert str(err.value) == (
        f"cannot write small into {tmp_path}: another run (process {live_pid}) is "
        f"writing it; wait for it to end, or remove {tmp_path / 'small.lock'} if no "
        "run is going on"
    )
    # nothing touched, the lock left to its run; overwrite and resume alike
    assert everything(tmp_path) == ["small.lock"]
    for kwargs in ({"overwrite": True}, {"resume": True}):
        with pytest.raises(OutputLockedError):
            run_scenario(small(), output=tmp_path, **kwargs)
    assert (tmp_path / "small.lock").read_text() == f"{live_pid}\n"
    # another output in the same folder is not locked
    run_scenario(small(output__name="other"), output=tmp_path)


def test_a_run_inside_a_run_into_the_same_output_is_refused(tmp_path):
    refused = []

    def again(model, step):
        if step == 1:
            with pytest.raises(OutputLockedError, match=f"process {os.getpid()}"):
                run_scenario(small(), output=tmp_path, overwrite=True)
            refused.append(step)

    run_scenario(small(), output=tmp_path, callback=again)
    assert refused == [1]


def test_the_stale_lock_of_a_dead_process_is_taken_over(tmp_path, dead_pid):
    (tmp_path / "small.lock").write_text(f"{dead_pid}\n")
    ds = run_scenario(small(), output=tmp_path)
    assert ds.sizes["time"] == 7
    assert not (tmp_path / "small.lock").exists()


def test_a_lock_without_a_process_id_is_stale_only_when_old(tmp_path):
    lock = tmp_path / "small.lock"
    lock.write_text("")  # a run creating it has not written its id yet
    with pytest.raises(OutputLockedError, match=r"another run \(a process starting\)"):
        run_scenario(small(), output=tmp_path)
    old = time.time() - 60
    os.utime(lock, (old, old))  # a run killed before it wrote its id
    run_scenario(small(), output=tmp_path)
    assert not lock.exists()


def test_the_lock_of_another_run_is_not_removed_at_the_end(tmp_path, live_pid):
    with output_lock(tmp_path, "run") as lock:
        assert lock == tmp_path / "run.lock"
        # taken over by another process in the meantime (its lock removed by hand)
        lock.write_text(f"{live_pid}\n")
    assert lock.read_text() == f"{live_pid}\n"


def test_a_second_process_is_refused_while_the_first_runs(tmp_path):
    """Two real processes: the second run into the folder is refused."""
    spec = small(time__steps=400)
    script = (
        "import sys, json, time\n"
        "from landlab_subsidence.scenario import run_scenario\n"
        "def slow(model, step):\n"
        "    time.sleep(0.05)\n"
        "run_scenario(json.loads(sys.argv[1]), output=sys.argv[2], callback=slow)\n"
    )
    process = subprocess.Popen(
        [sys.executable, "-c", script, json.dumps(spec), str(tmp_path)],
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 60
        while not (tmp_path / "small.nc").exists():
            assert process.poll() is None and time.monotonic() < deadline
            time.sleep(0.05)
        with pytest.raises(OutputLockedError, match=f"process {process.pid}"):
            run_scenario(spec, output=tmp_path, overwrite=True)
    finally:
        process.kill()
        process.wait()
    # killed: its lock is stale, and taken over
    assert (tmp_path / "small.lock").exists()
    run_scenario(small(), output=tmp_path, overwrite=True)
    assert not (tmp_path / "small.lock").exists()
