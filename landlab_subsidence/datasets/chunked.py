"""Subsidence of grids too large for one process, chunk by chunk on Dask.

:func:`chunked_propagate` is :func:`~landlab_subsidence.engine.propagate` for
a void field and a land surface held as chunked :mod:`dask.array` arrays (or
xarray DataArrays backed by them). Each chunk is computed by the engine on
the chunk widened by a halo as wide as the void's reach (the cells beyond
which less than :data:`~landlab_subsidence.engine.TAIL_MASS` of the deepest
void goes, plus the ring the surface's cell means need), so every node of the
chunk receives what every void that can reach it sends, over the surface
those voids' cavity crosses. The result is a lazy Dataset; writing it
(:func:`write_zarr`, ``to_zarr``, ``to_netcdf``) computes it chunk by chunk,
one task per chunk on the chunk and its neighbours' strips, and no task
holds or returns more than a few widened chunks. Each input chunk is read
twice, once for its own block and once for its neighbours' strips, so no
read waits on a worker for a block that runs later: a worker holds its
blocks, their inputs and the strips cut for blocks still to run, whichever
order the blocks run in (:func:`write_zarr`'s bands or ``ds.to_zarr``'s one
graph of the whole write).

Beyond the grid the surface continues at its nearest edge node and there is
no void, as in the engine. Every chunk is computed in the medium of the whole
surface (:class:`~landlab_subsidence.engine.Medium`: the plates anchored at
its highest node and, under the ``"continuum"`` rule, the relief band started
under its lowest cell; one pass over the arrays finds both, two in Knothe's
graded medium), so every chunk climbs as the whole grid would and the chunked
result is the in-memory one to round-off under every rule, on any ground.
"""

from __future__ import annotations

import collections
import functools
import math
import operator
import os
from collections.abc import Callable
from collections.abc import Collection

import dask
import dask.array as da
import numpy as np
import xarray as xr
from dask.array.overlap import ensure_minimum_chunksize
from dask.highlevelgraph import HighLevelGraph

from landlab_subsidence._checks import positive_number
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at
from landlab_subsidence.engine.lattice import cell_mean_levels
from landlab_subsidence.engine.lattice import halo_width
from landlab_subsidence.progress import Progress
from landlab_subsidence.progress import check_progress
from landlab_subsidence.progress import stage

__all__ = ["VARIABLES", "band_slices", "chunked_propagate", "halo_width", "write_zarr"]

#: The variables of :func:`chunked_propagate`'s Dataset.
VARIABLES = ("subsidence", "displacement_x", "displacement_y")


def _as_dask(name, value, like=None):
    if isinstance(value, xr.DataArray):
        value = value.data
    if isinstance(value, da.Array):
        return value
    array = np.asarray(value, dtype=float)
    if like is None:
        raise TypeError(f"{name} must be a dask array or a DataArray backed by one")
    if array.ndim == 0:
        return da.full(like.shape, float(array), chunks=like.chunks)
    if array.shape != like.shape:
        raise ValueError(
            f"{name} must have the shape of the surface {like.shape}, got {array.shape}"
        )
    return da.from_array(array, chunks=like.chunks)


def chunked_propagate(
    surface,
    thickness,
    roof_elevation,
    cell_height: float | None,
    spacing: float = 1.0,
    surface_rule: str = "continuum",
    horizontal_coefficient: float | None = None,
    propagation_angle: float = 90.0,
    propagation_direction: float = 0.0,
    tan_beta: float | None = None,
    slope_slip_coefficient: float | None = None,
    *,
    medium: MediumSpec | None = None,
) -> xr.Dataset:
    """Propagate a chunked void field to the land surface, chunk by chunk.

    Parameters
    ----------
    surface : dask.array.Array or xarray.DataArray, shape (n_rows, n_cols)
        Elevation of the land surface at nodes (row = y, column = x), chunked;
        a DataArray's coordinates are kept.
    thickness : dask.array.Array, xarray.DataArray or array_like
        Thickness of the void at nodes (zero where there is none), chunked
        like ``surface`` (it is rechunked to it otherwise).
    roof_elevation : float, dask.array.Array, xarray.DataArray or array_like
        Elevation of the void's roof at nodes.
    cell_height, spacing, surface_rule
        As for :func:`~landlab_subsidence.engine.propagate` (``cell_height``
        None with ``tan_beta``).
    horizontal_coefficient, propagation_angle, propagation_direction, tan_beta
        As for :class:`~landlab_subsidence.engine.Medium`: the halo widens
        by the gradient's reach and by the drift, and under ``tan_beta``
        counts the plates the deepest void climbs in the graded medium.
    slope_slip_coefficient
        As for :class:`~landlab_subsidence.engine.Medium` (local: the halo
        holds the slope's ring of nodes).
    medium : MediumSpec, optional
        The medium built once, instead of the loose parameters above
        (:class:`~landlab_subsidence.engine.MediumSpec`). A datum (``top``,
        ``band_floor``) saves the search for the surface's lowest cell
        and gives a grid cropped anywhere around a trough's reach the same
        trough.

    Returns
    -------
    xarray.Dataset
        Lazy ``subsidence``, ``displacement_x`` and ``displacement_y`` (dims
        ``y``, ``x``, chunked as ``surface``, or wider where a chunk is
        thinner than the halo), and the halo it used as the attribute
        ``halo``. Reading the top and the deepest roof takes one
        pass over the inputs when it is called; the rest is computed when
        the Dataset is.

    Examples
    --------
    >>> import dask.array as da
    >>> import numpy as np
    >>> from landlab_subsidence.engine import propagate
    >>> z = np.zeros((60, 60))
    >>> void = np.zeros((60, 60))
    >>> void[25:35, 20:40] = 1.0
    >>> ds = chunked_propagate(da.from_array(z, chunks=20), void, -12.0, 1.0)
    >>> ds["subsidence"].data.chunksize, ds.attrs["halo"]
    ((20, 20), 8)
    >>> whole = propagate(z, void, -12.0, 1.0).subsidence
    >>> bool(np.allclose(ds["subsidence"].values, whole, rtol=0, atol=1e-15))
    True
    """
    spec = MediumSpec.of(
        medium, cell_height=cell_height, surface_rule=surface_rule,
        horizontal_coefficient=horizontal_coefficient,
        propagation_angle=propagation_angle,
        propagation_direction=propagation_direction, tan_beta=tan_beta,
        slope_slip_coefficient=slope_slip_coefficient,
    )  # fmt: skip
    tan_beta = spec.tan_beta
    spacing = positive_number(spacing, "spacing")
    coords = surface.coords if isinstance(surface, xr.DataArray) else None
    z = _as_dask("surface", surface).astype(float)
    if z.ndim != 2:
        raise ValueError(f"surface must be 2-D, got shape {z.shape}")
    t = _as_dask("thickness", thickness, like=z).astype(float)
    roof = _as_dask("roof_elevation", roof_elevation, like=z).astype(float)
    for name, array in (("thickness", t), ("roof_elevation", roof)):
        if array.shape != z.shape:
            raise ValueError(
                f"{name} must have the shape of the surface {z.shape}, got "
                f"{array.shape}"
            )
    t = t.rechunk(z.chunks)
    roof = roof.rechunk(z.chunks)

    occupied = t != 0
    # the medium over the whole surface (Medium.over, in one pass): its top,
    # and under the continuum rule the lowest cell mean of the surface and
    # of its continuation beyond the edges, where the band starts
    top, low, lowest, deepest = dask.compute(
        z.max(),
        z.min(),
        _lowest_cell_mean(z, _cell_means)
        if tan_beta is None and spec.band_floor is None
        else None,
        # the deepest void is where its roof or, if lower, the land surface
        # over it lies (Medium.shares)
        da.where(occupied, da.minimum(roof, z), np.inf).min(),
    )
    top, low, deepest = float(top), float(low), float(deepest)

    def lowest_level(plates):
        if tan_beta is not None:
            # graded plates: the cell means are taken in plate-index space,
            # which needs the top, so a second pass
            means = functools.partial(_index_cell_means, medium=plates)
            return float(_lowest_cell_mean(z, means).compute())
        return (float(lowest) - plates.top) / plates.cell_height

    # (a datum's band floor needs no pass: the medium then depends on the
    # surface only through the checks that it lies between the two)
    medium = spec.between(low, top, spacing, lowest_level)
    return _chunked(z, thickness, t, roof_elevation, roof, medium, deepest, coords)


def _chunked(z, thickness, t, roof_elevation, roof, medium, deepest, coords):
    """:func:`chunked_propagate` in a medium decided over the whole grid."""
    halo = medium.halo(deepest) if math.isfinite(deepest) else 1
    if halo >= min(z.shape):
        # a grid no wider than the halo is one chunk, computed at once
        return _at_once(z, t, roof, medium, coords)
    if min(min(c) for c in z.chunks) < halo:
        # a chunk's halo comes from its neighbours alone: no chunk thinner
        z = z.rechunk(tuple(ensure_minimum_chunksize(halo, c) for c in z.chunks))
    parts = _blocks(
        z,
        _source(thickness, t, z.chunks),
        _source(roof_elevation, roof, z.chunks),
        halo,
        medium,
    )
    return _finish(xr.Dataset(parts), coords, halo, medium)


def _lowest_cell_mean(z, means):
    """The lowest of ``means`` (the cell means of a block widened by two
    nodes) over the grid and its continuation one node beyond the edges.

    Each block widened by two nodes of its neighbours (beyond the grid, its
    edge node repeated, as the engine continues the surface) gives the
    cell means of the block and of the node around it: one task a block.
    The cell means of the whole padded array by slices of it instead
    (shifted by a node, so across every chunk's edge) made Dask rechunk
    every slice: 1,200 tasks on a grid of four chunks, 10 s on two workers.
    """
    lows = z.map_overlap(
        lambda block: np.full((1, 1), means(block).min()),
        depth=2, boundary="nearest", trim=False, chunks=(1, 1), dtype=float,
        meta=np.empty((0, 0)),
    )  # fmt: skip
    return lows.min()


def _cell_means(block):
    return cell_mean_levels(block, 0.0, 1.0)


def _index_cell_means(block, medium):
    # graded plates: the cell means are taken in plate-index space
    return cell_mean_levels(medium.index_elevation(block), medium.top, 1.0)


def write_zarr(
    ds: xr.Dataset,
    path,
    rows_at_once: int = 2,
    columns_at_once: int | None = None,
    client=None,
    progress: Progress = False,
    done: Collection[tuple[int, int, int, int]] | None = None,
    on_band: Callable[[tuple[int, int, int, int]], None] | None = None,
    **kwargs,
) -> None:
    """Write :func:`chunked_propagate`'s Dataset to a Zarr store, in order.

    As ``ds.to_zarr(path, **kwargs)`` writes it, on the current Dask
    scheduler (a :class:`distributed.Client`'s cluster if one is current),
    but a band of ``rows_at_once`` chunk rows by ``columns_at_once`` chunk
    columns at a time, each band's chunks by :func:`dask.array.store`. On
    a distributed cluster the next band is submitted before the last one
    has finished, so that its blocks start on the workers the last band's
    end leaves idle (the scheduler runs the earlier band's tasks first);
    at most two bands are in flight. On Dask's local schedulers the bands
    are computed one after the other.

    Each input chunk is read for its own block and, apart, for its
    neighbours' strips (:func:`chunked_propagate`), so what a worker holds
    does not depend on the order the blocks run in: ``ds.to_zarr``, one
    graph of the whole write, holds about what the bands hold (685 MB a
    worker at 16000^2 on two workers, against 1,025 MB before the second
    read). What the bands add is a progress bar, a resume by band
    (``done``, ``on_band``), and a bound on the strips held at once by the
    band's width. (``docs/guide/big-grids.md`` has the figures.)

    Parameters
    ----------
    ds : xarray.Dataset
        The Dataset (its variables chunked dask arrays).
    path : str or path
        The Zarr store.
    rows_at_once : int
        Chunk rows written by one computation.
    columns_at_once : int, optional
        Chunk columns written by one computation. What a worker holds is
        bounded by the band's width, not the grid's, at the cost of reading
        the inputs' chunks beside each band again. None (the default): two
        blocks per thread of the current client's cluster (or per core
        without one) in each band, and at least two columns.
    client : distributed.Client or str, optional
        The cluster to write on: a client, or a running scheduler's address
        (``"tcp://host:8786"``, connected to for the write and let go
        after). None (the default): the current Dask scheduler.
    progress : bool or callable, optional
        Count the bands as they are written (``"writing bands"``): True for
        a progress bar, a callable for ``progress(stage, done, total)``
        (:mod:`landlab_subsidence.progress`); False (the default) for none.
    done : collection of (row0, row1, column0, column1), optional
        Bands written already (as ``on_band`` gave them): the store is
        there, and neither its metadata nor these bands are written again.
        None (the default): a new store.
    on_band : callable, optional
        Called with each band's ``(row0, row1, column0, column1)`` (the rows
        and columns of the grid it holds) once it is in the store.
    **kwargs
        Passed to :meth:`xarray.Dataset.to_zarr`, which writes the
        metadata and coordinates (``mode``, ``zarr_format``, ...).

    Examples
    --------
    A panel 100 m down on a grid of four chunks, written and read back:

    >>> import tempfile
    >>> import dask.array as da
    >>> z = da.zeros((200, 200), chunks=100)
    >>> t = da.zeros((200, 200), chunks=100)
    >>> t[60:140, 40:160] = 1.5
    >>> ds = chunked_propagate(z, t, -100.0, 10.0, spacing=10.0)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     write_zarr(ds, f"{folder}/subsidence.zarr", rows_at_once=1,
    ...                on_band=print)
    ...     back = xr.open_zarr(f"{folder}/subsidence.zarr")
    ...     print(back["subsidence"].data.chunksize,
    ...           round(float(back["subsidence"].max()), 3))
    (0, 100, 0, 200)
    (100, 200, 0, 200)
    (100, 100) 1.5
    """
    for name, value in (("rows_at_once", rows_at_once),
                        ("columns_at_once", columns_at_once)):  # fmt: skip
        if value is not None and (int(value) != value or value < 1):
            raise ValueError(f"{name} must be a whole number 1 or more, got {value}")
    progress = check_progress(progress)
    again = dict(done=done, on_band=on_band)
    if client is not None:
        from distributed import Client

        if not isinstance(client, (Client, str)):
            raise TypeError(
                "client must be a distributed.Client, a scheduler address or "
                f"None, got {type(client).__name__}"
            )
        if isinstance(client, str):
            with Client(client) as connected:
                return write_zarr(ds, path, rows_at_once, columns_at_once,
                                  connected, progress, **again, **kwargs)  # fmt: skip
        with dask.config.set(scheduler=client):
            return write_zarr(
                ds,
                path,
                rows_at_once,
                columns_at_once,
                progress=progress,
                **again,
                **kwargs,
            )
    if done is None:
        kwargs["compute"] = False
        # the metadata and the coordinates now; the variables' data below
        ds.to_zarr(path, **kwargs)
    import zarr

    group = zarr.open_group(str(path), mode="r+")
    names = [name for name in ds.data_vars if isinstance(ds[name].data, da.Array)]
    if not names:
        return
    done = set() if done is None else {tuple(map(int, band)) for band in done}
    bands = band_slices(ds[names[0]].data.chunks, rows_at_once, columns_at_once)
    left = [b for b in bands if b not in done]
    with stage(progress, "writing bands", len(left), "band") as bar:

        def written(band):
            bar.update()
            if on_band is not None:
                on_band(band)

        _store_bands(ds, group, names, left, written)


def band_slices(
    chunks: tuple, rows_at_once: int = 2, columns_at_once: int | None = None
) -> list[tuple[int, int, int, int]]:
    """The bands :func:`write_zarr` writes an array of ``chunks`` in, in order.

    Each ``(row0, row1, column0, column1)``: ``rows_at_once`` chunk rows by
    ``columns_at_once`` chunk columns (None: :func:`write_zarr`'s default on
    the current scheduler), row by row.

    Examples
    --------
    >>> band_slices(((100, 100, 50), (100, 100)), rows_at_once=2, columns_at_once=1)
    [(0, 200, 0, 100), (0, 200, 100, 200), (200, 250, 0, 100), (200, 250, 100, 200)]
    """
    if columns_at_once is None:
        columns_at_once = min(_columns_for_threads(rows_at_once), len(chunks[1]))
    return [
        (rows.start, rows.stop, columns.start, columns.stop)
        for rows in _band_edges(chunks[0], int(rows_at_once))
        for columns in _band_edges(chunks[1], int(columns_at_once))
    ]


def _band_edges(chunks, step):
    """The slices of ``step`` chunks at a time along an axis."""
    edges = _edges(chunks)
    return [
        slice(edges[k][0], edges[min(k + step, len(edges)) - 1][1])
        for k in range(0, len(edges), step)
    ]


def _store_bands(ds, group, names, bands, on_band):
    """Store each band of the variables ``names`` into their Zarr arrays.

    On a distributed client, a band is submitted before the one before it
    has finished (two in flight), each reported once done, in order; on
    Dask's local schedulers, one after the other. Without Dask's low-level
    fusion, which fuses each band's graph on its own while two bands in
    flight share tasks (the reads at their edge): with it, the regional
    command on a running cluster waited forever. Every block is one engine
    task, so fusion gains nothing here.
    """
    with dask.config.set({"optimization.fuse.active": False}):
        _store_bands_in_turn(ds, group, names, bands, on_band)


def _store_bands_in_turn(ds, group, names, bands, on_band):
    client = _distributed_client()
    in_flight = collections.deque()

    def finish(band, futures=()):
        if futures:
            # (an error in a band's task is raised here)
            client.gather(futures)
        if on_band is not None:
            on_band(band)

    try:
        for band in bands:
            rows, columns = slice(*band[:2]), slice(*band[2:])
            stored = da.store(
                [ds[name].data[rows, columns] for name in names],
                [group[name] for name in names],
                regions=[(rows, columns)] * len(names),
                lock=False,
                compute=client is None,
            )
            if client is None:
                finish(band)
                continue
            # da.store gives a lazy write a target (its chunks empty), one
            # not in a tuple
            stored = stored if isinstance(stored, tuple) else (stored,)
            in_flight.append((band, client.compute(list(stored))))
            if len(in_flight) > 1:
                finish(*in_flight.popleft())
        while in_flight:
            finish(*in_flight.popleft())
    finally:
        # (an error, Ctrl-C): the bands still running are let go
        for _, futures in in_flight:
            client.cancel(futures)


def _distributed_client():
    """The distributed client Dask computes on now, or None (a local scheduler)."""
    scheduler = dask.config.get("scheduler", None)
    try:
        from distributed import Client
        from distributed import get_client
    except ImportError:
        return None
    if isinstance(scheduler, Client):
        return scheduler
    if scheduler not in (None, "dask.distributed", "distributed"):
        return None
    try:
        return get_client()
    except ValueError:  # no client
        return None


def _columns_for_threads(rows_at_once):
    """Columns in a band of two blocks per thread, at least two."""
    client = _distributed_client()
    if client is not None:
        threads = sum(client.nthreads().values())
    else:  # the local scheduler
        threads = os.cpu_count() or 1
    return max(2, math.ceil(2 * threads / max(int(rows_at_once), 1)))


# the variables' CF attributes, so that to_netcdf writes a CF-clean file (the
# conventions are io.cf.CONVENTIONS, a layer above: tests/io/test_cf_files.py)
CONVENTIONS = "CF-1.8"
_ATTRS = {
    "subsidence": {"long_name": "subsidence of the land surface", "units": "m"},
    "displacement_x": {
        "long_name": "horizontal displacement of the land surface along x",
        "units": "m",
    },
    "displacement_y": {
        "long_name": "horizontal displacement of the land surface along y",
        "units": "m",
    },
}


def _finish(ds, coords, halo, medium):
    """The Dataset with the surface's coordinates and the medium's attributes."""
    if coords is not None:
        ds = ds.assign_coords(
            {k: v for k, v in coords.items() if set(v.dims) <= {"y", "x"}}
        )
    for name, attrs in _ATTRS.items():
        ds[name].attrs = dict(attrs)
    ds.attrs = {
        "Conventions": CONVENTIONS,
        "halo": halo,
        "cell_height": medium.cell_height,
        "spacing": medium.spacing,
        "surface_rule": medium.surface_rule,
        "top": medium.top,
    }
    if medium.tan_beta is not None:
        ds.attrs["tan_beta"] = medium.tan_beta
    return ds


def _at_once(z, thickness, roof, medium, coords):
    """The whole grid through the engine, as a Dataset chunked like ``z``."""
    z_now, t_now, roof_now = dask.compute(z, thickness, roof)
    nodes = np.flatnonzero(t_now)
    voids = Voids(nodes, roof_now.reshape(-1)[nodes], t_now.reshape(-1)[nodes])
    moved = propagate_at(z_now, voids, medium)
    parts = (moved.subsidence, moved.displacement_x, moved.displacement_y)
    ds = xr.Dataset(
        {
            name: (("y", "x"), da.from_array(part, chunks=z.chunks))
            for name, part in zip(VARIABLES, parts, strict=True)
        }
    )
    return _finish(ds, coords, 0, medium)


def _source(value, array, chunks):
    """How a block's task gets an input: chunks of a dask array, windows cut
    from a numpy array, or a number.

    A numpy array is not wrapped by :func:`dask.array.from_array`, which
    would put the whole grid in the graph as one piece of data that every
    worker reading a window of it receives whole: each block's task holds
    its own window instead (the user holds the array already; the graph
    carries it once, in windows, to the scheduler).
    """
    if isinstance(value, xr.DataArray):
        value = value.data
    if isinstance(value, da.Array):
        return array.rechunk(chunks)
    value = np.asarray(value, dtype=float)
    if value.ndim == 0:
        return float(value)
    return value


def _edges(chunks):
    ends = np.cumsum((0, *chunks))
    return [(int(a), int(b)) for a, b in zip(ends[:-1], ends[1:], strict=True)]


_NEAR = {
    -1: lambda h: slice(-h, None),
    0: lambda h: slice(None),
    1: lambda h: slice(None, h),
}


def _pieces(name, array, near, i, j, halo, layer):
    """Keys of chunk ``(i, j)`` and of its neighbours' strips ``halo`` wide.

    A 3 x 3 nested list (the rows and columns beyond the grid left out) for
    :func:`numpy.block`: the chunk itself whole, and from each neighbour the
    rows and columns next to it, each a task of its own that runs as soon as
    the neighbour is read, so that what a worker holds between blocks is
    strips, not neighbours' chunks. The strips are cut from ``near``, the
    same array computed apart (:func:`_blocks`). ``layer`` collects the
    strips' tasks.
    """
    n_i, n_j = array.numblocks
    rows = []
    for di in (-1, 0, 1):
        if not 0 <= i + di < n_i:
            continue
        row = []
        for dj in (-1, 0, 1):
            if not 0 <= j + dj < n_j:
                continue
            if di == dj == 0:
                row.append((array.name, i, j))
                continue
            source = (near.name, i + di, j + dj)
            # the rows (columns) of the neighbour nearest the chunk
            cut = tuple(_NEAR[d](halo) for d in (di, dj))
            key = (name, i + di, j + dj, -di, -dj)
            layer[key] = (_strip, source, cut)
            row.append(key)
        rows.append(row)
    return rows


def _strip(chunk, cut):
    """The rows and columns ``cut`` of a neighbour's chunk, a copy: a view
    would keep the whole chunk alive on its worker until the block that
    takes the strip has run, long after the chunk's own block."""
    return np.array(chunk[cut])


def _blocks(z, thickness, roof, halo, medium):
    """The three variables, each block one task on its widened inputs.

    One task per chunk runs the engine on the chunk widened by ``halo`` and
    returns the three variables' chunks; each variable's chunk is a task of
    its own (so each is written, and let go, on its own). The inputs reach
    the task as the chunk and its neighbours' strips (:func:`_pieces`), no
    more: :func:`dask.array.overlap.overlap` builds each widened chunk as a
    task of its own, and the scheduler, which runs those cheap tasks as
    soon as it can, had them piling up on the workers ahead of the engine's
    (issue 23: 0.8 GB more per worker at 8000^2 nodes than at 2000^2).

    The strips are cut from a copy of each input's graph
    (:func:`_read_again`), so that each chunk is read
    twice: once for its own block, which then is the read's one task, and
    once for its neighbours' strips, which are the other read's only tasks,
    cut as soon as it is read. No read is then held for a block that runs
    later, in whatever order the blocks run: ``ds.to_zarr``'s one graph of
    the whole write holds what :func:`write_zarr`'s bands hold (issue 33).
    """
    token = dask.base.tokenize(z, thickness, roof, halo, medium)
    strips = f"chunked-halo-{token}"
    name = f"chunked-propagate-{token}"
    run = functools.partial(_block, halo=halo, medium=medium)
    layer, tasks = {}, {}
    inputs = [a for a in (z, thickness, roof) if isinstance(a, da.Array)]
    # (one copy of them all: an input the others derive from is read twice,
    # not once for each)
    near = dict(zip(map(id, inputs), _read_again(inputs, token), strict=True))
    dependencies = [*inputs, *near.values()]
    y_edges, x_edges = _edges(z.chunks[0]), _edges(z.chunks[1])
    ny, nx = z.shape
    for i, (y0, y1) in enumerate(y_edges):
        for j, (x0, x1) in enumerate(x_edges):
            # rows and columns of the widened window beyond the grid
            pads = (
                (max(halo - y0, 0), max(y1 + halo - ny, 0)),
                (max(halo - x0, 0), max(x1 + halo - nx, 0)),
            )
            window = np.s_[max(y0 - halo, 0) : y1 + halo, max(x0 - halo, 0) : x1 + halo]
            args = []
            for k, array in enumerate((z, thickness, roof)):
                if isinstance(array, da.Array):
                    # each input's strips named apart
                    args.append(
                        _pieces(
                            f"{strips}-{k}", array, near[id(array)], i, j, halo, layer
                        )  # fmt: skip
                    )
                elif isinstance(array, np.ndarray):
                    # a copy: the window alone, not a view of the whole array
                    args.append(array[window].copy())
                else:
                    args.append(array)
            tasks[(name, i, j)] = (run, *args, pads)
    graph = HighLevelGraph.from_collections(strips, layer, dependencies=dependencies)
    layers, deps = dict(graph.layers), dict(graph.dependencies)
    layers[name] = tasks
    deps[name] = {strips, *(d.name for d in dependencies)}
    parts = {}
    meta = np.empty((0, 0))
    for k, variable in enumerate(VARIABLES):
        key = f"{variable}-{token}"
        layer = {
            (key, i, j): (operator.getitem, (name, i, j), k)
            for i in range(len(y_edges))
            for j in range(len(x_edges))
        }
        graph = HighLevelGraph({**layers, key: layer}, {**deps, key: {name}})
        parts[variable] = (("y", "x"), da.Array(graph, key, z.chunks, meta=meta))
    return parts


def _read_again(arrays, token):
    """``arrays`` computed apart: the same tasks under keys of their own.

    Every task the arrays come from is copied under a new key (its
    dependencies the copies' keys), so that what the copies' chunks are
    cut for does not keep the originals' chunks, or any step before them,
    alive; data embedded in the graph (``from_array``'s) is shared, not
    copied. (:func:`dask.graph_manipulation.clone` renames the keys of a
    graph but, in Dask 2025.1.0 and 2026.11.0 (both tried), not those its tasks
    hold: low-level fusion then fails on them.)
    """
    from dask._task_spec import Alias
    from dask._task_spec import DataNode
    from dask._task_spec import convert_legacy_graph

    graph = HighLevelGraph.merge(*(a.__dask_graph__() for a in arrays))
    tasks = convert_legacy_graph(dict(graph))
    suffix = f"-again-{token}"

    def renamed(key):
        if isinstance(key, tuple):
            return (f"{key[0]}{suffix}", *key[1:])
        return f"{key}{suffix}"

    layer = {}
    for key, task in tasks.items():
        new = renamed(key)
        if isinstance(task, DataNode):
            # data, not a read: the copy is the same data under its key
            layer[key] = task
            layer[new] = Alias(new, key)
            continue
        layer[new] = task.substitute(
            {dep: renamed(dep) for dep in task.dependencies}, key=new
        )
    copies = []
    for a in arrays:
        # (each copy a layer of its name, the copied tasks all in it)
        name = f"{a.name}{suffix}"
        graph = HighLevelGraph({name: layer}, {name: set()})
        copies.append(da.Array(graph, name, a.chunks, meta=a._meta))
    return copies


def _window(pieces, pads, mode):
    """A block's widened input: its pieces joined, the grid's edge padded."""
    if not isinstance(pieces, list):
        # a number, or the window cut from a numpy array
        if np.ndim(pieces) == 0:
            return pieces
        return np.pad(pieces, pads, mode=mode)
    return np.pad(np.block(pieces), pads, mode=mode)


def _block(z, thickness, roof, pads, halo, medium):
    """One widened chunk through the engine, in the whole grid's medium.

    Beyond the grid the surface (and the roof) continue at their edge nodes
    and there is no void, as in the engine.
    """
    z = _window(z, pads, "edge")
    thickness = _window(thickness, pads, "constant")
    if np.ndim(thickness) == 0:
        # a void of one thickness inside the grid, and none beyond it
        inside = (z.shape[0] - sum(pads[0]), z.shape[1] - sum(pads[1]))
        thickness = np.pad(np.full(inside, float(thickness)), pads)
    inner = np.s_[halo:-halo, halo:-halo]
    shape = (z.shape[0] - 2 * halo, z.shape[1] - 2 * halo)
    nodes = np.flatnonzero(thickness)
    if nodes.size == 0:
        return np.zeros(shape), np.zeros(shape), np.zeros(shape)
    roof = _window(roof, pads, "edge")
    roof = np.broadcast_to(roof, z.shape).reshape(-1)[nodes]
    voids = Voids(nodes, roof, thickness.reshape(-1)[nodes])
    moved = propagate_at(z, voids, medium)
    # copies: a view would keep the engine's whole widened array alive
    return tuple(
        np.array(part[inner])
        for part in (moved.subsidence, moved.displacement_x, moved.displacement_y)
    )
