"""A full disk is one clean error, and leaves nothing that looks complete.

Issue 21: a full disk gave netCDF4's ``RuntimeError: No space left on
device``, pyogrio's errors while writing the GeoPackage, and left truncated
GeoTIFFs and PNGs beside a finished run's files. Now a full disk is an
:class:`OSError` (``ENOSPC``) naming the file, whichever library was
writing; a NetCDF file cut short by it is marked unfinished; if the disk
fills after the last frame, the NetCDF file is whole and marked finished and
none of the run's maps or GIS files is kept (half a set would look like a
finished run's); no lock or temporary file is left behind.

The writers are made to fail as a full disk makes them (the errors their
libraries raise, after writing part of their file), so that this runs
anywhere; where the tests may mount a tmpfs (root on Linux), the same runs
go into a small real one filled to several levels.
"""

import errno
import os
import pathlib
import shutil
import subprocess
import sys

import matplotlib.figure
import pytest
from scenario_support import small
from scenario_support import write

from landlab_subsidence.cli import main
from landlab_subsidence.io import netcdf
from landlab_subsidence.io import raster
from landlab_subsidence.io import vector
from landlab_subsidence.io.netcdf import run_status
from landlab_subsidence.scenario import load_scenario
from landlab_subsidence.scenario import run_scenario

NO_SPACE = os.strerror(errno.ENOSPC)


def with_files(**changes):
    spec = small(time__steps=3, **changes)
    spec["output"] |= {"maps": True, "gis": True}
    return spec


def left(folder):
    return sorted(p.name for p in folder.iterdir()) if folder.exists() else []


def assert_nothing_looks_complete(folder, name="small"):
    """The NetCDF file unfinished, or finished with no map or GIS file; no
    lock or temporary file either way."""
    names = left(folder)
    assert f"{name}.lock" not in names, names
    assert not [n for n in names if n.endswith(".tmp") or ".tmp_" in n], names
    if f"{name}.nc" in names:
        if run_status(folder / f"{name}.nc") == "finished":
            assert names == [f"{name}.nc"], names
        else:
            assert run_status(folder / f"{name}.nc") == "unfinished"
            assert names == [f"{name}.nc"], names


def fail_on_call(n, error, partial=None):
    """A writer that works n - 1 times, then writes ``partial`` bytes into its
    file (as a full disk leaves them) and raises ``error``."""
    calls = []

    def wrap(original, path_of):
        def writer(*args, **kwargs):
            calls.append(1)
            if len(calls) == n:
                if partial is not None:
                    pathlib.Path(path_of(args, kwargs)).write_bytes(partial)
                raise error
            return original(*args, **kwargs)

        return writer

    return wrap


def test_the_netcdf_file_cut_by_a_full_disk_is_unfinished(tmp_path, monkeypatch):
    # netCDF4 reports the C library's ENOSPC as a RuntimeError
    wrap = fail_on_call(3, RuntimeError(f"NetCDF: HDF error: {NO_SPACE}"))
    monkeypatch.setattr(
        netcdf.NetCDFAppender,
        "append",
        wrap(netcdf.NetCDFAppender.append, None),
    )
    out = tmp_path / "out"
    with pytest.raises(OSError) as err:
        run_scenario(load_scenario(with_files()), output=out)
    assert err.value.errno == errno.ENOSPC
    assert err.value.filename == str(out / "small.nc")
    assert err.value.__cause__ is None and err.value.__suppress_context__
    assert left(out) == ["small.nc"]
    assert run_status(out / "small.nc") == "unfinished"
    assert_nothing_looks_complete(out)


def test_a_png_cut_by_a_full_disk_leaves_no_map(tmp_path, monkeypatch):
    # matplotlib's OSError names no file; the second map fails half-written
    wrap = fail_on_call(2, OSError(errno.ENOSPC, NO_SPACE), partial=b"\x89PNG\r\n")
    monkeypatch.setattr(
        matplotlib.figure.Figure,
        "savefig",
        wrap(matplotlib.figure.Figure.savefig, lambda a, k: a[1]),
    )
    out = tmp_path / "out"
    with pytest.raises(OSError) as err:
        run_scenario(load_scenario(with_files()), output=out)
    assert err.value.errno == errno.ENOSPC
    message = str(err.value)
    assert "small.nc is complete, none of its maps or GIS files was kept" in message
    assert err.value.filename == str(out / "small_topography.png")  # the second
    assert left(out) == ["small.nc"]
    assert run_status(out / "small.nc") == "finished"
    assert_nothing_looks_complete(out)


def test_a_geotiff_cut_by_a_full_disk_leaves_no_gis_file_nor_map(tmp_path, monkeypatch):
    from rasterio.errors import RasterioIOError

    wrap = fail_on_call(
        2,
        RasterioIOError(f"Write error: {NO_SPACE}"),
        partial=b"II*\x00\x08\x00\x00\x00",
    )
    monkeypatch.setattr(
        raster, "write_geotiff", wrap(raster.write_geotiff, lambda a, k: a[0])
    )
    out = tmp_path / "out"
    with pytest.raises(OSError) as err:
        run_scenario(load_scenario(with_files()), output=out)
    assert err.value.errno == errno.ENOSPC
    assert left(out) == ["small.nc"]
    assert_nothing_looks_complete(out)


def test_a_geopackage_cut_by_a_full_disk_leaves_no_gis_file_nor_map(
    tmp_path, monkeypatch
):
    from pyogrio.errors import FeatureError

    # SQLite's words, through GDAL's and pyogrio's error
    error = FeatureError(
        "Could not add feature to layer at index 0: failed to execute insert : "
        "database or disk is full"
    )
    wrap = fail_on_call(1, error, partial=b"SQLite format 3\x00")
    monkeypatch.setattr(
        vector, "write_geopackage", wrap(vector.write_geopackage, lambda a, k: a[0])
    )
    out = tmp_path / "out"
    with pytest.raises(OSError) as err:
        run_scenario(load_scenario(with_files()), output=out)
    assert err.value.errno == errno.ENOSPC
    assert left(out) == ["small.nc"]
    assert_nothing_looks_complete(out)


def test_another_writer_error_is_not_taken_for_a_full_disk(tmp_path, monkeypatch):
    # only a full disk is reported as one; the maps go all the same
    wrap = fail_on_call(1, RuntimeError("GEOS exploded"))
    monkeypatch.setattr(
        vector, "write_geopackage", wrap(vector.write_geopackage, lambda a, k: a[0])
    )
    out = tmp_path / "out"
    with pytest.raises(RuntimeError, match="GEOS exploded"):
        run_scenario(load_scenario(with_files()), output=out)
    assert_nothing_looks_complete(out)


def test_the_cli_reports_a_full_disk_in_one_line(tmp_path, monkeypatch, capsys):
    wrap = fail_on_call(2, RuntimeError(f"NetCDF: HDF error: {NO_SPACE}"))
    monkeypatch.setattr(
        netcdf.NetCDFAppender,
        "append",
        wrap(netcdf.NetCDFAppender.append, None),
    )
    path = write(tmp_path, with_files())
    out = tmp_path / "out"
    assert main(["run", str(path), "--output", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"error: cannot write the output: [Errno {errno.ENOSPC}] {NO_SPACE}: "
        f"'{out / 'small.nc'}'"
    ), err
    assert_nothing_looks_complete(out)


# -- a real full disk -----------------------------------------------------------------
@pytest.fixture(scope="module")
def tmpfs(tmp_path_factory):
    """A 2 MiB tmpfs, where this process may mount one (root on Linux)."""
    if not sys.platform.startswith("linux") or os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root on Linux")
    point = tmp_path_factory.mktemp("tmpfs")
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(point)],
        capture_output=True,
    )
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs: {done.stderr.decode().strip()}")
    yield point
    subprocess.run(["umount", str(point)], check=True)


# free space (KiB): nothing; the NetCDF file's first frames; all of it but
# not the maps; the maps but not the GeoPackage (measured: the NetCDF file
# takes 175 KiB, the PNGs 300 more, the GIS files 130 more)
FREE = [0, 20, 150, 250, 400, 560, 640]


@pytest.mark.parametrize("free", FREE)
def test_a_run_on_a_real_full_disk(tmpfs, free):
    for path in tmpfs.iterdir():
        shutil.rmtree(path) if path.is_dir() else path.unlink()
    st = os.statvfs(tmpfs)
    (tmpfs / "filler").write_bytes(b"\0" * (st.f_bavail * st.f_frsize - free * 1024))
    out = tmpfs / "out"
    with pytest.raises(OSError) as err:
        run_scenario(load_scenario(with_files()), output=out)
    assert err.value.errno == errno.ENOSPC, err.value
    assert "\n" not in str(err.value)
    assert_nothing_looks_complete(out)


def test_the_same_run_with_room_on_the_tmpfs_is_complete(tmpfs):
    for path in tmpfs.iterdir():
        shutil.rmtree(path) if path.is_dir() else path.unlink()
    out = tmpfs / "out"
    run_scenario(load_scenario(with_files()), output=out)
    assert run_status(out / "small.nc") == "finished"
    assert {"small_subsidence.png", "small_contours.gpkg", "small_damage.tif"} <= set(
        left(out)
    )
    assert "small.lock" not in left(out)


def test_the_cli_on_a_real_full_disk_exits_2_without_a_crash(tmpfs, tmp_path):
    # netCDF-C frees a file whose close failed; netCDF4 closed it again when
    # the object was collected: a segfault (status 139) after the message
    for path in tmpfs.iterdir():
        shutil.rmtree(path) if path.is_dir() else path.unlink()
    st = os.statvfs(tmpfs)
    (tmpfs / "filler").write_bytes(b"\0" * (st.f_bavail * st.f_frsize - 20 * 1024))
    scenario = write(tmp_path, with_files())
    done = subprocess.run(
        [sys.executable, "-m", "landlab_subsidence", "run", str(scenario),
         "--output", str(tmpfs / "out"), "--no-progress"],
        capture_output=True,
        text=True,
    )  # fmt: skip
    assert done.returncode == 2, done.stderr[-2000:]
    assert done.stderr.strip() == (
        f"error: cannot write the output: [Errno {errno.ENOSPC}] {NO_SPACE}: "
        f"'{tmpfs / 'out' / 'small.nc'}'"
    )
    assert_nothing_looks_complete(tmpfs / "out")


# -- the writers on their own ---------------------------------------------------------
def small_grid():
    from landlab import RasterModelGrid

    from landlab_subsidence import FiniteCellSubsidence

    grid = RasterModelGrid((5, 6), xy_spacing=10.0)
    grid.add_zeros("topographic__elevation", at="node")
    FiniteCellSubsidence(grid)
    grid.at_node["topographic__subsidence"][:] = grid.x_of_node / 100.0
    return grid


def small_ensemble():
    import xarray as xr

    return xr.Dataset(
        {"w": ("member", [1.0, 2.0], {"units": "m", "long_name": "w"})},
        coords={
            "member": [0, 1],
            "time.steps": ("member", [3, 4]),
            "overrides": ("member", ['{"time.steps": 3}', '{"time.steps": 4}']),
            "error": ("member", ["", ""]),
        },
    )


def write_tiff(path):
    grid = small_grid()
    raster.write_geotiff(path, grid, grid.x_of_node, crs="EPSG:32633")


def write_gpkg(path):
    grid = small_grid()
    w = grid.at_node["topographic__subsidence"]
    vector.write_geopackage(path, grid, w, [0.1, 0.2], (w > 0.2).astype(int))


def write_png(path):
    from landlab_subsidence.analysis.deformation import deformation_fields
    from landlab_subsidence.scenario.outputs import save_damage_category_map

    grid = small_grid()
    categories = deformation_fields(grid)["subsidence__damage_category"]
    save_damage_category_map(grid, path, categories=categories)


def write_members(path):
    from landlab_subsidence.ensemble import write_ensemble

    write_ensemble(small_ensemble(), path)


def library_calls():
    """Where each writer hands its file to its library, and that library's
    error on a full disk (the stand-ins write part of the file first)."""
    import rioxarray.raster_array
    import xarray as xr
    from pyogrio.errors import FeatureError
    from rasterio.errors import RasterioIOError

    return {
        "dem.tif": (
            write_tiff,
            rioxarray.raster_array.RasterArray,
            "to_raster",
            lambda a, k: a[1],
            RasterioIOError(f"TIFFAppendToStrip: Write error: {NO_SPACE}"),
        ),
        "run.gpkg": (
            write_gpkg,
            vector,
            "_write_layers",
            lambda a, k: a[0],
            FeatureError("failed to execute insert : database or disk is full"),
        ),
        "run.png": (
            write_png,
            matplotlib.figure.Figure,
            "savefig",
            lambda a, k: a[1],
            OSError(errno.ENOSPC, NO_SPACE),
        ),
        "ensemble.nc": (
            write_members,
            xr.Dataset,
            "to_netcdf",
            lambda a, k: a[1],
            RuntimeError(f"NetCDF: HDF error: {NO_SPACE}"),
        ),
    }


@pytest.mark.parametrize("name", ["dem.tif", "run.gpkg", "run.png", "ensemble.nc"])
def test_a_writer_on_a_full_disk_leaves_the_old_file_and_no_part(
    tmp_path, monkeypatch, name
):
    write, owner, attribute, path_of, error = library_calls()[name]
    path = tmp_path / name
    write(path)  # a file written before, whole
    before = path.read_bytes()
    assert len(before) > 100
    wrap = fail_on_call(1, error, partial=b"half a file")
    monkeypatch.setattr(owner, attribute, wrap(getattr(owner, attribute), path_of))
    with pytest.raises(OSError) as err:
        write(path)
    assert err.value.errno == errno.ENOSPC, err.value
    assert err.value.filename in (str(path), path), err.value
    assert path.read_bytes() == before
    assert left(tmp_path) == [name]


@pytest.mark.parametrize("name", ["dem.tif", "run.gpkg", "run.png", "ensemble.nc"])
def test_a_writer_on_a_real_full_disk(tmpfs, name):
    write = library_calls()[name][0]
    for path in tmpfs.iterdir():
        shutil.rmtree(path) if path.is_dir() else path.unlink()
    st = os.statvfs(tmpfs)
    (tmpfs / "filler").write_bytes(b"\0" * (st.f_bavail * st.f_frsize))
    with pytest.raises(OSError) as err:
        write(tmpfs / name)
    assert err.value.errno == errno.ENOSPC, err.value
    assert left(tmpfs) == ["filler"]
