"""Running a scenario: the time loop, its NetCDF frames and its maps.

:func:`run_scenario` reads a scenario
(:func:`~landlab_subsidence.scenario.schema.load_scenario`), builds its model
(:func:`~landlab_subsidence.scenario.build.build_model`), steps it with a
progress bar (the engine's compiled kernels loaded before the bar's clock
starts, so that its first estimate is a step's own), appends a frame to a
NetCDF file at every output time (so a run stopped half-way leaves a readable
file, marked ``run_status = "unfinished"`` until its last frame is written),
draws PNG maps of the final subsidence and topography, writes GeoTIFFs
and a GeoPackage of the final state in the DEM's CRS
(:func:`~landlab_subsidence.io.gis.write_gis`), each into a temporary name
renamed into place once it is complete, and returns the run as an
:class:`xarray.Dataset`. With no scenario it runs the embedded default,
``data/default.toml``, which ``make demo`` and ``landlab-subsidence run`` run
too.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import pathlib
import re
import sys
import time
import tomllib
from collections.abc import Callable

import numpy as np
import xarray as xr

from landlab_subsidence.engine import warm_up
from landlab_subsidence.io.atomic import disk_error
from landlab_subsidence.io.atomic import same_error
from landlab_subsidence.io.gis import GIS_KINDS
from landlab_subsidence.io.gis import gis_path
from landlab_subsidence.io.gis import write_gis
from landlab_subsidence.io.netcdf import RECORDED
from landlab_subsidence.io.netcdf import CorruptFileError
from landlab_subsidence.io.netcdf import NetCDFAppender
from landlab_subsidence.io.netcdf import check_file
from landlab_subsidence.io.netcdf import frame_state
from landlab_subsidence.io.netcdf import last_frame
from landlab_subsidence.io.netcdf import output_frame
from landlab_subsidence.io.netcdf import with_state
from landlab_subsidence.plot import round_levels
from landlab_subsidence.progress import bar_class
from landlab_subsidence.scenario.build import Model
from landlab_subsidence.scenario.build import build_model
from landlab_subsidence.scenario.outputs import MAP_KINDS
from landlab_subsidence.scenario.outputs import OutputError
from landlab_subsidence.scenario.outputs import inside
from landlab_subsidence.scenario.outputs import map_path
from landlab_subsidence.scenario.outputs import write_history
from landlab_subsidence.scenario.outputs import write_maps
from landlab_subsidence.scenario.schema import Scenario
from landlab_subsidence.scenario.schema import ScenarioError
from landlab_subsidence.scenario.schema import load_scenario

__all__ = [
    "InputChangedError",
    "OutputError",
    "OutputExistsError",
    "OutputLockedError",
    "ResumeError",
    "budget_summary",
    "check_input_digests",
    "horizontal_label",
    "input_digests",
    "output_files",
    "output_lock",
    "run_scenario",
]


class ResumeError(ValueError):
    """A run cannot be resumed from its file; the message says why.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     try:
    ...         run_scenario(output=folder, resume=True)
    ...     except ResumeError as err:
    ...         print(str(err).replace(folder, "FOLDER"))
    cannot resume: FOLDER/default.nc does not exist (run without --resume)
    """


class InputChangedError(ResumeError, ScenarioError):
    """A file the run read (the scenario, a DEM, a roof, a plan) changed since
    the run's file was written: resuming would not give the same run.

    A :class:`ResumeError` and a
    :class:`~landlab_subsidence.scenario.schema.ScenarioError`.
    """


def run_scenario(
    scenario: str | os.PathLike | dict | Scenario | None = None,
    output: str | pathlib.Path | None = None,
    progress: bool = False,
    callback: Callable | None = None,
    resume: bool = False,
    overwrite: bool = False,
) -> xr.Dataset:
    """Run a scenario; write its NetCDF file, PNG maps and GIS files; return it.

    Parameters
    ----------
    scenario : path, dict, Scenario or None
        A TOML file, the same structure as a dict, a :class:`Scenario`, or
        None for the embedded default.
    output : path, optional
        Folder to write into, instead of the scenario's own ``[output]
        folder`` (which is taken from the current directory).
    progress : bool
        Show a progress bar over the time loop: tqdm's widget in a Jupyter
        kernel that has ipywidgets, its text bar anywhere else (and no
        warning about the missing widget). The engine's compiled kernels are
        loaded (or, if nothing compiled them at install, compiled) before
        the bar's clock starts.
    callback : callable, optional
        Called as ``callback(model, step)`` after every step (``step`` from
        1); an exception it raises stops the run, leaving the file with the
        frames written so far.
    resume : bool
        Carry on a run that stopped (an error, Ctrl-C, a killed process)
        from the last complete frame of its NetCDF file, which records with
        every frame what the model needs to carry on (``state__*``
        variables: the subsidence still pending, the volume budget, the
        step). The file is appended to; it ends up the same, bit for bit,
        as the file of a run that never stopped. A run that had finished is
        left as it is (its maps are drawn again). Refused if a file the run
        read has changed since (the file records the sha256 of each:
        :func:`input_digests`), or if the file is cut short or corrupt (its
        header's sizes against the file's, each frame's sha256).
    overwrite : bool
        Replace the files of a run written before into the same folder
        under the same name. Without it (or ``resume``) a run whose files
        are there is refused, and nothing is touched.

    Every file the run writes lies inside the output folder (``[output]
    name`` is a name, not a path). While it runs the folder holds the lock
    ``<name>.lock`` (:func:`output_lock`): a second run into the same
    output is refused.

    The NetCDF file says whether the run finished: its global attribute
    ``run_status`` is ``"unfinished"`` while frames are appended and
    ``"finished"`` once the last is, with ``frames_expected`` and
    ``frames_written`` (:func:`~landlab_subsidence.io.netcdf.run_status`
    reads it; :func:`~landlab_subsidence.io.netcdf.read_run` warns when it
    loads an unfinished file). The maps and GIS files are written into
    temporary names in the output folder, each renamed into place once it
    is complete; those of a run written before (with ``overwrite``, or
    ``resume``) are removed before the time loop starts, so that the folder
    never holds a mix of two runs.

    Raises
    ------
    ScenarioError
        If the scenario is wrong (before anything runs).
    ResumeError
        With ``resume``, if there is no file to resume from, or it was
        written by another scenario or grid, holds no state to resume from,
        or is cut short or corrupt.
    InputChangedError
        With ``resume``, if a file the run read changed since (a
        :class:`ScenarioError` too), naming it.
    OutputExistsError
        Without ``overwrite`` or ``resume``, if a file the run writes exists.
    OutputLockedError
        If another run (a live process) is writing the same output.

    Returns
    -------
    xarray.Dataset
        The frames at every output time (dims ``time``, ``y``, ``x``; the
        first frame is the initial state at time 0), the volume budget as
        ``budget__*`` variables along ``time``, and the scenario, its sources
        and the component's parameters as attributes; CF 1.8, with the DEM's
        CRS in ``spatial_ref``, and NaN at its no-data nodes. It is what the
        NetCDF file holds, loaded into memory.

    Examples
    --------
    A panel mined over two years under a flat surface, as a dict (a TOML
    file with the same tables does the same):

    >>> import tempfile
    >>> scenario = {
    ...     "grid": {"shape": [30, 40], "spacing": 10.0},
    ...     "topography": {"kind": "flat", "base": 100.0},
    ...     "subsidence": {"cell_height": 10.0, "subsidence_factor": 0.9},
    ...     "time": {"dt": 1.0, "steps": 4},
    ...     "sources": {"p1": {"type": "panel", "x": [100.0, 300.0],
    ...                        "y": [100.0, 200.0], "roof_elevation": 20.0,
    ...                        "thickness": 2.0, "start": 0.0, "end": 2.0}},
    ...     "output": {"name": "panel", "maps": False},
    ... }
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     ds = run_scenario(scenario, output=folder)
    >>> ds["topographic__subsidence"].dims
    ('time', 'y', 'x')
    >>> ds.time.values
    array([0., 1., 2., 3., 4.])
    >>> float(ds["budget__void"][-1])
    40000.0

    A run stopped after its third frame, resumed, gives the file of the run
    that went through:

    >>> def stop(model, step):
    ...     if step == 3:
    ...         raise KeyboardInterrupt
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     try:
    ...         run_scenario(scenario, output=folder, callback=stop)
    ...     except KeyboardInterrupt:
    ...         print(xr.load_dataset(f"{folder}/panel.nc").sizes["time"])
    ...     resumed = run_scenario(scenario, output=folder, resume=True)
    ...     try:
    ...         run_scenario(scenario, output=folder)
    ...     except OutputExistsError as err:
    ...         print(str(err).replace(folder, "FOLDER"))
    ...     again = run_scenario(scenario, output=folder, overwrite=True)
    3
    cannot write the run: FOLDER/panel.nc exists (with 4 more of the run's
    files); run with --overwrite to replace them, or give another --output
    >>> resumed.identical(ds), again.identical(ds)
    (True, True)
    """
    if resume and overwrite:
        raise ValueError("resume and overwrite exclude each other: give one")
    raw = scenario if isinstance(scenario, dict) else None
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    model = build_model(scenario)
    spec = scenario.spec["output"]
    folder = pathlib.Path(output if output is not None else spec["folder"])
    files = output_files(scenario, folder)
    with output_lock(folder, spec["name"]):
        if not resume and not overwrite:
            _refuse_existing(model, files)
        digests = input_digests(scenario, raw)
        return _run(model, folder, files, progress, callback, resume, digests)


def _run(model, folder, files, progress, callback, resume, digests) -> xr.Dataset:
    """The time loop, the NetCDF file, the maps and GIS files (the lock held)."""
    scenario = model.scenario
    spec = scenario.spec["output"]
    every = spec["every"]
    steps = scenario.steps
    path = files[0]

    first = _resume(model, path, digests) if resume else 0
    # the maps and GIS files of a run written before, and what a killed run
    # left half-written: gone before this run writes anything
    _remove_previous(folder, spec["name"], files[1:])
    attrs = {
        **model.attrs,
        "frames_expected": 1
        + sum(1 for k in range(1, steps + 1) if k % every == 0 or k == steps),
        "input_sha256": json.dumps(digests, sort_keys=True),
    }
    with _writing(path), NetCDFAppender(path, attrs, resume=resume) as out:
        if not resume:
            out.append(_frame(model, 0))
        with bar_class()(
            total=steps,
            initial=first,
            disable=not progress,
            desc=spec["name"],
            unit="step",
        ) as bar:
            if progress:
                # numba's start-up and the kernels' loading happen once per
                # process: counted in the first step they would make the
                # bar's first estimate several times too long
                bar.set_postfix_str("loading the compiled engine")
                warm_up()
                bar.set_postfix_str("", refresh=False)
                bar.reset()
                # the steps a resumed run starts after, as tqdm's `initial`
                bar.n = bar.last_print_n = first
            for step in range(first + 1, steps + 1):
                model.step()
                if callback is not None:
                    callback(model, step)
                if step % every == 0 or step == steps:
                    out.append(_frame(model, step))
                bar.update()
        out.finish()
    ds = xr.load_dataset(path)
    try:
        with _writing(folder):
            if spec["maps"]:
                with _continued_surface(model):
                    write_maps(
                        model.grid,
                        folder,
                        spec["name"],
                        time=model.time,
                        title=model.attrs.get("title"),
                        horizontal=horizontal_label(model.subsidence),
                        crs=model.crs,
                    )
                write_history(ds, folder, spec["name"], model.attrs.get("title"))
            if spec["gis"]:
                _write_gis(model, folder, spec["name"])
    except BaseException as err:
        # (a full disk, Ctrl-C) after the last frame: the NetCDF file is
        # whole and marked finished, but half a set of maps beside it would
        # look like a finished run's; they go, and the message says so
        _remove_previous(folder, spec["name"], files[1:])
        if not isinstance(err, OSError):
            raise
        reason = err.strerror if err.errno is not None else str(err)
        raise _os_error(
            err.errno,
            f"{reason} (writing the maps and GIS files; {path.name} is "
            "complete, none of its maps or GIS files was kept: free space, then "
            "run again with --overwrite)",
            err.filename if err.errno is not None else None,
        ) from None
    return ds


@contextlib.contextmanager
def _writing(path):
    """A full disk (or any OSError) while writing ``path``: an OSError naming
    the file and its errno, whichever library wrote it, with nothing chained
    (:func:`~landlab_subsidence.io.atomic.disk_error`)."""
    try:
        yield
    except Exception as err:  # the writing libraries' own error types
        error = disk_error(err, path)
        if error is None or same_error(error, err):
            raise
        raise error from None


def _os_error(code: int | None, strerror: str, filename) -> OSError:
    """An OSError naming ``filename`` (without an errno: no "[Errno None]")."""
    if code is None:
        return OSError(f"{strerror}: {str(filename)!r}")
    return OSError(code, strerror, filename)


def _write_gis(model: Model, folder: pathlib.Path, name: str) -> None:
    """:func:`write_gis` into temporary names, each renamed into place once
    they are all written (none is left half-written)."""
    temporary = f".{name}.{os.getpid()}.tmp"
    try:
        written = write_gis(
            model.grid,
            folder,
            temporary,
            contour_levels(model),
            crs=model.crs,
            nodata=model.nodata,
        )
        for kind, path in zip(GIS_KINDS, written, strict=True):
            os.replace(path, inside(folder, gis_path(folder, name, kind).name))
    except BaseException:
        for path in folder.glob(f"{_glob_escape(temporary)}_*"):
            with contextlib.suppress(OSError):
                path.unlink()
        raise


def _glob_escape(text: str) -> str:
    """``text`` with the characters :meth:`pathlib.Path.glob` reads escaped."""
    return re.sub(r"([*?\[])", r"[\1]", text)


def _remove_previous(folder: pathlib.Path, name: str, files) -> None:
    """Remove ``files`` (a run's maps and GIS files) and the temporary files a
    run of ``name`` that is gone left in ``folder``."""
    for path in files:
        if path.is_file() or path.is_symlink():
            path.unlink()
    pattern = re.compile(
        rf"\.(?:{re.escape(name)}_.+\.(\d+)\.tmp|{re.escape(name)}\.(\d+)\.tmp_.+)"
    )
    for path in folder.iterdir():
        match = pattern.fullmatch(path.name)
        if match is None:
            continue
        pid = int(match.group(1) or match.group(2))
        if pid == os.getpid() or not _alive(pid):
            with contextlib.suppress(OSError):
                path.unlink()


#: Files beside a named input that its reader reads too, by the input's suffix.
_SIDECARS = {
    ".asc": (".prj",),
    ".shp": (".shx", ".dbf", ".prj", ".cpg"),
}


def input_digests(scenario: Scenario, raw: dict | None = None) -> dict[str, str]:
    """The sha256 of every file a run of ``scenario`` reads, by name.

    The scenario's own file (if it was read from one), and every ``file`` it
    names (the DEM, a seam's roof, a source's mine plan), with the files
    their readers read beside them (an ESRI ASCII DEM's ``.prj``, a
    shapefile's ``.shx``, ``.dbf``, ``.prj`` and ``.cpg``), named as the
    scenario names them (relative to its folder). ``raw`` is the scenario
    as given, if it was a dict (its mine plans' files, which the checked
    scenario no longer names). A run records them in its NetCDF file
    (``input_sha256``); ``resume`` recomputes them.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "roof.asc").write_text("ncols 1")
    >>> scenario = Scenario({"seams": {"s": {"roof_elevation": {"file": "roof.asc"}}}},
    ...                     "<scenario>", folder)
    >>> input_digests(scenario)
    {'roof.asc': '5eb5451702194f1c848b44bd25f30c023b61a611eb3df3ec0969437c252f618c'}
    """
    folder = pathlib.Path(scenario.folder)
    digests = {}
    own = folder / scenario.name
    if own.is_file():
        text = own.read_bytes()
        digests[scenario.name] = hashlib.sha256(text).hexdigest()
        if raw is None:
            with contextlib.suppress(ValueError, UnicodeDecodeError):
                raw = tomllib.loads(text.decode("utf-8"))
    names = sorted(_named_files(scenario.spec) | _named_files(raw or {}))
    for name in names:
        pure = pathlib.PurePath(name)
        beside = [
            str(pure.with_suffix(s)) for s in _SIDECARS.get(pure.suffix.lower(), ())
        ]
        for label in [name, *beside]:
            path = folder / label
            if label not in digests and (path.is_file() or path.is_dir()):
                digests[label] = _sha256(path)
    return digests


def _named_files(table) -> set[str]:
    """Every ``file = "..."`` in a scenario's tables, at any depth."""
    found = set()
    if isinstance(table, dict):
        for key, value in table.items():
            if key == "file" and isinstance(value, str):
                found.add(value)
            else:
                found |= _named_files(value)
    elif isinstance(table, list):
        for value in table:
            found |= _named_files(value)
    return found


def _sha256(path: pathlib.Path) -> str:
    """The sha256 of a file, or of a folder (a Zarr store): of its files'
    names, relative to it, and contents, in order."""
    digest = hashlib.sha256()
    files = [path]
    if path.is_dir():
        files = sorted(p for p in path.rglob("*") if p.is_file())
    for file in files:
        if file != path:
            digest.update(file.relative_to(path).as_posix().encode() + b"\0")
        with open(file, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
    return digest.hexdigest()


def check_input_digests(
    scenario: Scenario, path: pathlib.Path, attrs, digests, changed_only=False
) -> None:
    """Refuse a resume if a file the run read changed since ``path`` was written.

    ``attrs`` are the attributes of what ``path`` holds, its ``input_sha256``
    the digests (:func:`input_digests`) recorded when it was written;
    ``digests`` are the files' digests now. With ``changed_only``, only the
    files both runs read are compared (and a file recording no digests
    passes).

    Raises
    ------
    ResumeError
        If ``path`` records no digests (and not ``changed_only``).
    InputChangedError
        Naming the first file that changed, is gone or is new.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "roof.asc").write_text("ncols 1")
    >>> scenario = Scenario({"seams": {"s": {"roof_elevation": {"file": "roof.asc"}}}},
    ...                     "<scenario>", folder)
    >>> attrs = {"input_sha256": json.dumps(input_digests(scenario))}
    >>> _ = (folder / "roof.asc").write_text("ncols 2")
    >>> try:
    ...     check_input_digests(scenario, "run.nc", attrs, input_digests(scenario))
    ... except InputChangedError as err:
    ...     print(str(err).replace(str(folder), "FOLDER"))
    cannot resume: FOLDER/roof.asc changed since run.nc was written (the run would
    not be the same); rerun with --overwrite to start again
    """
    recorded = attrs.get("input_sha256")
    try:
        recorded = json.loads(recorded) if recorded is not None else None
    except ValueError:
        recorded = None
    if not isinstance(recorded, dict):
        if changed_only:
            return
        raise ResumeError(
            f"cannot resume: {path} records no digests of the files its run read "
            "(written by an older version); rerun with --overwrite to start again"
        )
    folder = pathlib.Path(scenario.folder)
    for label in sorted(set(recorded) | set(digests)):
        if recorded.get(label) == digests.get(label):
            continue
        if changed_only and (label not in digests or label not in recorded):
            continue
        what = (
            "is gone"
            if label not in digests
            else "is new"
            if label not in recorded
            else "changed"
        )
        raise InputChangedError(
            f"cannot resume: {folder / label} {what} since {path} was written (the "
            "run would not be the same); rerun with --overwrite to start again"
        )


class OutputExistsError(OutputError):
    """A run's files are in its output folder already (give ``overwrite``)."""


class OutputLockedError(OutputError):
    """Another run is writing the same output (its lock is held)."""


def output_files(scenario: Scenario, folder) -> list[pathlib.Path]:
    """The files a run of ``scenario`` writes into ``folder``, its NetCDF file first.

    Every one inside ``folder`` (:func:`~landlab_subsidence.scenario.outputs.inside`);
    the PNG maps if ``[output] maps``, the GIS files if ``[output] gis``.

    Examples
    --------
    >>> scenario = load_scenario()
    >>> [p.as_posix() for p in output_files(scenario, "out")][:3]
    ['out/default.nc', 'out/default_subsidence.png', 'out/default_topography.png']
    >>> len(output_files(scenario, "out"))
    10
    """
    spec = scenario.spec["output"]
    name = spec["name"]
    files = [inside(folder, f"{name}.nc")]
    if spec["maps"]:
        files += [map_path(folder, name, kind) for kind in MAP_KINDS]
    if spec["gis"]:
        files += [
            inside(folder, gis_path(folder, name, kind).name) for kind in GIS_KINDS
        ]
    return files


def _refuse_existing(model: Model, files: list[pathlib.Path]) -> None:
    """Raise :class:`OutputExistsError` naming the first of ``files`` there."""
    there = [p for p in files if p.exists() or p.is_symlink()]
    if not there:
        return
    more = f" (with {len(there) - 1} more of the run's files)" if len(there) > 1 else ""
    unfinished = _unfinished(model, files[0]) if there[0] == files[0] else None
    if unfinished is not None:
        raise OutputExistsError(
            f"cannot write the run: {there[0]} exists{more}, an unfinished run of "
            f"this scenario (step {unfinished} of {model.scenario.steps}); run "
            "with --resume to carry it on, or --overwrite to start again"
        )
    raise OutputExistsError(
        f"cannot write the run: {there[0]} exists{more}; run with --overwrite "
        f"to replace {'them' if more else 'it'}, or give another --output"
    )


def _unfinished(model: Model, path: pathlib.Path) -> int | None:
    """The step an unfinished run of this scenario in ``path`` stopped at, or None."""
    try:
        frame = last_frame(path)
        step = int(frame_state(frame)["step"])
        same = frame.attrs.get("scenario") == model.attrs["scenario"]
    except Exception:  # noqa: BLE001 - not a file to resume: no hint
        return None
    return step if same and step < model.scenario.steps else None


def _lock_holder(lock: pathlib.Path) -> int | None:
    """The process id a lock file holds, or None if it holds none (yet)."""
    try:
        text = lock.read_text(encoding="ascii").split()
        return int(text[0]) if text else None
    except (OSError, ValueError, UnicodeDecodeError):
        return None


def _alive(pid: int) -> bool:
    """Whether process ``pid`` runs (on this machine)."""
    if pid == os.getpid():
        return True
    if pid <= 0 or sys.platform == "win32":
        # signal 0 would terminate the process on Windows: held as live
        return pid > 0
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # PermissionError: another user's, alive
        return True
    return True


#: How long (seconds) a lock file without a process id may be one being
#: written before it is taken for a stale one.
_UNWRITTEN_LOCK = 10.0


def _stale(lock: pathlib.Path) -> tuple[bool, int | None]:
    """Whether ``lock`` is left by a run that is gone, and the process it names."""
    pid = _lock_holder(lock)
    if pid is not None:
        return not _alive(pid), pid
    try:
        age = time.time() - lock.stat().st_mtime
    except FileNotFoundError:
        return True, None
    return age > _UNWRITTEN_LOCK, None


@contextlib.contextmanager
def output_lock(folder, name: str):
    """Hold ``<folder>/<name>.lock`` while a run writes ``name``'s files.

    The lock file is created exclusively (``O_CREAT | O_EXCL``) and holds
    the process id; it is removed at the end, however the run ends. A lock
    whose process is gone (a killed run) is taken over; one whose process
    runs refuses the second run with :class:`OutputLockedError`. The folder
    is created if needed (and removed again if the run wrote nothing in it).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     with output_lock(folder, "run"):
    ...         try:
    ...             with output_lock(folder, "run"):
    ...                 pass
    ...         except OutputLockedError as err:
    ...             print(str(err).replace(folder, "FOLDER").replace(
    ...                 str(os.getpid()), "PID"))
    cannot write run into FOLDER: another run (process PID) is writing it; wait
    for it to end, or remove FOLDER/run.lock if no run is going on
    """
    folder = pathlib.Path(folder)
    lock = inside(folder, f"{name}.lock")
    created = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    try:
        _take(lock, name, folder)
    except BaseException:
        _remove_if_empty(folder, created)
        raise
    try:
        yield lock
    finally:
        if _lock_holder(lock) == os.getpid():
            with contextlib.suppress(FileNotFoundError):
                lock.unlink()
        _remove_if_empty(folder, created)


def _take(lock: pathlib.Path, name: str, folder: pathlib.Path) -> None:
    for _ in range(5):
        try:
            fd = os.open(lock, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            stale, pid = _stale(lock)
            if not stale:
                who = f"process {pid}" if pid is not None else "a process starting"
                raise OutputLockedError(
                    f"cannot write {name} into {folder}: another run ({who}) is "
                    f"writing it; wait for it to end, or remove {lock} if no run "
                    "is going on"
                ) from None
            # a killed run's: removed if it is still that one, and taken
            if _lock_holder(lock) == pid:
                with contextlib.suppress(FileNotFoundError):
                    lock.unlink()
            continue
        try:
            with os.fdopen(fd, "w", encoding="ascii") as f:
                f.write(f"{os.getpid()}\n")
        except BaseException:
            # (a full disk): an empty lock would refuse the next run
            with contextlib.suppress(OSError):
                lock.unlink()
            raise
        return
    raise OutputLockedError(f"cannot write {name} into {folder}: cannot take {lock}")


def _remove_if_empty(folder: pathlib.Path, created: bool) -> None:
    if created:
        with contextlib.suppress(OSError):
            folder.rmdir()


def contour_levels(model: Model) -> np.ndarray:
    """The levels of the GeoPackage's subsidence contours.

    The scenario's ``[output] contours``, or round levels (1, 2, 2.5 or 5
    times a power of ten apart, about eight) below the largest subsidence
    of the valid nodes.

    Examples
    --------
    >>> from landlab_subsidence.scenario import build_model, load_scenario
    >>> model = build_model(load_scenario())
    >>> model.grid.at_node["topographic__subsidence"][0] = 2.372
    >>> contour_levels(model)
    array([0.25, 0.5 , 0.75, 1.  , 1.25, 1.5 , 1.75, 2.  , 2.25])
    """
    given = model.scenario.spec["output"].get("contours")
    if given is not None:
        return np.asarray(given, dtype=float)
    w = model.grid.at_node["topographic__subsidence"]
    if model.nodata is not None:
        w = w[~model.nodata]
    return round_levels(float(w.max()), 8)


@contextlib.contextmanager
def _continued_surface(model: Model):
    """While the PNG maps are drawn, the no-data nodes show the land surface
    the lattice met there (the nearest valid node's), not the no-data value."""
    if model.nodata is None:
        yield
        return
    z = model.grid.at_node["topographic__elevation"]
    kept = z[model.nodata]
    z[model.nodata] = model.subsidence.lattice_surface[model.nodata]
    try:
        yield
    finally:
        z[model.nodata] = kept


def _frame(model: Model, step: int) -> xr.Dataset:
    """The output at the model's current time (see :func:`output_frame`), with
    the state to resume from after it."""
    frame = output_frame(
        model.grid,
        model.time,
        model.subsidence.volume_budget,
        nodata=model.nodata,
        crs=model.crs,
    )
    return with_state(frame, {"step": np.array(step), **model.subsidence.get_state()})


def _resume(model: Model, path: pathlib.Path, digests: dict) -> int:
    """Put the model in the state of the last complete frame of ``path``.

    Returns the step of that frame. Everything is checked before the model
    changes: the file (its sizes, every frame's digest), its scenario, the
    files its run read (``digests``), its grid and its state.
    """
    if not path.exists():
        raise ResumeError(
            f"cannot resume: {path} does not exist (run without --resume)"
        )
    try:
        check_file(path, frames="all")
        frame = last_frame(path)
    except CorruptFileError as err:
        raise ResumeError(
            f"cannot resume: {err}; the file cannot be resumed, rerun with "
            "--overwrite to start again"
        ) from None
    except ValueError as err:
        raise ResumeError(f"cannot resume: {err}") from None
    # a file the run read that changed is named, even if the scenario it
    # makes changed too (a mine plan's outlines); then another scenario
    check_input_digests(model.scenario, path, frame.attrs, digests, changed_only=True)
    if frame.attrs.get("scenario") != model.attrs["scenario"]:
        raise ResumeError(
            f"cannot resume: {path} was written by another scenario (or another "
            "version of it); run with --overwrite instead of --resume to start "
            "again"
        )
    check_input_digests(model.scenario, path, frame.attrs, digests)
    grid = model.grid
    shape = grid.shape
    x = grid.x_of_node.reshape(shape)[0]
    y = grid.y_of_node.reshape(shape)[:, 0]
    if (frame.sizes.get("y"), frame.sizes.get("x")) != shape or not (
        np.array_equal(frame["x"].values, x) and np.array_equal(frame["y"].values, y)
    ):
        raise ResumeError(f"cannot resume: {path} is not on the scenario's grid")
    state = frame_state(frame)
    if "step" not in state:
        raise ResumeError(
            f"cannot resume: {path} holds no state to resume from (written by an "
            "older version)"
        )
    step = int(state.pop("step"))
    time = float(frame["time"].values[0])
    if not 0 <= step <= model.scenario.steps:
        raise ResumeError(f"cannot resume: {path} is at step {step}, not in the run")
    fields = [name for name in RECORDED if name in grid.at_node]
    missing = [name for name in fields if name not in frame]
    if missing:
        raise ResumeError(f"cannot resume: {path} has no {missing[0]}")
    try:
        model.subsidence.set_state(state)
    except ValueError as err:
        raise ResumeError(f"cannot resume from {path}: {err}") from None
    # in place: the components hold these arrays
    for name in fields:
        grid.at_node[name][:] = frame[name].values[0].reshape(-1)
    model.time = time
    for drop in model.drops:
        drop.current_time = time
    return step


def budget_summary(budget: dict) -> str:
    """The volume budget as ``landlab-subsidence run`` prints it.

    Each term of :data:`~landlab_subsidence.fields.BUDGET` in m3, to four
    significant figures; a term at the round-off of the void's volume
    (1e-12 of it) prints as 0.

    Examples
    --------
    >>> budget_summary({"void": 7e5, "slipped": 0.0, "absorbed": 7e4,
    ...                 "subsided": 6.2e5, "outside": 1e4, "nodata": 0.0,
    ...                 "pending": -1e-11})
    'void 7e+05 m3, slipped 0 m3, absorbed 7e+04 m3, subsided 6.2e+05 m3, outside 1e+04 m3, nodata 0 m3, pending 0 m3'
    """  # noqa: E501
    from landlab_subsidence.fields import BUDGET

    scale = 1e-12 * max(abs(budget["void"]), 1.0)
    shown = {k: float(budget[k]) for k in BUDGET}
    shown = {k: (v if abs(v) > scale else 0.0) for k, v in shown.items()}
    return ", ".join(f"{k} {v:.4g} m3" for k, v in shown.items())


def horizontal_label(component) -> str:
    """What sideways movement of the ground a component's damage categories
    assume, in words for a map's reader (the stretching it makes often sets
    the category).

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> from landlab_subsidence import FiniteCellSubsidence
    >>> grid = RasterModelGrid((3, 3))
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> horizontal_label(FiniteCellSubsidence(grid, horizontal_coefficient=0.3))
    'sideways movement: 0.3 x the radius of influence x the slope of the trough'
    >>> horizontal_label(FiniteCellSubsidence(grid))
    'sideways movement: as the finite-cell model moves the ground'
    """
    b = component.horizontal_coefficient
    if b is None:
        return "sideways movement: as the finite-cell model moves the ground"
    return (
        f"sideways movement: {b:g} x the radius of influence x the slope of the trough"
    )
