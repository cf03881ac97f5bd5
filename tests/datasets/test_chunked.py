"""Chunked grids on Dask against the engine's in-memory result."""

import cloudpickle
import dask
import dask.array as da
import numpy as np
import pytest
import xarray as xr
from dask.callbacks import Callback
from dask.sizeof import sizeof
from numpy.testing import assert_allclose

from landlab_subsidence.datasets.chunked import chunked_propagate
from landlab_subsidence.datasets.chunked import halo_width
from landlab_subsidence.datasets.chunked import write_zarr
from landlab_subsidence.engine import SURFACE_RULES
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import propagate

SHAPE = (90, 110)


def hills(shape, relief):
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    return relief * (np.sin(x / 7.0) * np.cos(y / 9.0) + 0.3 * np.sin((x + y) / 4.0))


def voids(shape):
    """Panels at two depths, one across chunk edges and one at the grid's edge."""
    thickness = np.zeros((2, *shape))
    roof = np.zeros((2, *shape))
    thickness[0, 20:50, 15:70] = 2.0
    roof[0] = -30.0
    thickness[1, 60:90, 80:110] = 1.5  # reaches the grid's corner
    roof[1] = -17.0  # a corner-centred plate
    return thickness.sum(axis=0), np.where(thickness[0] > 0, roof[0], roof[1])


def in_memory(surface, thickness, roof, rule):
    return propagate(surface, thickness, roof, 1.0, spacing=1.0, surface_rule=rule)


def compare(ds, moved, atol):
    for name, expected in zip(
        ("subsidence", "displacement_x", "displacement_y"),
        (moved.subsidence, moved.displacement_x, moved.displacement_y),
        strict=True,
    ):
        assert_allclose(ds[name].values, expected, rtol=0, atol=atol, err_msg=name)


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_flat_ground_equals_the_in_memory_result(rule):
    surface = np.full(SHAPE, 5.0)
    thickness, roof = voids(SHAPE)
    ds = chunked_propagate(da.from_array(surface, chunks=(30, 40)), thickness, roof,
                           1.0, surface_rule=rule)  # fmt: skip
    # round-off of FFTs of different sizes, on voids of order 1
    compare(ds, in_memory(surface, thickness, roof, rule), atol=1e-13)


@pytest.mark.parametrize("rule", ["nearest", "linear"])
def test_relief_equals_the_in_memory_result(rule):
    surface = hills(SHAPE, 6.0)
    thickness, roof = voids(SHAPE)
    ds = chunked_propagate(da.from_array(surface, chunks=(30, 40)),
                           da.from_array(thickness, chunks=(30, 40)),
                           da.from_array(roof, chunks=(30, 40)),
                           1.0, surface_rule=rule)  # fmt: skip
    compare(ds, in_memory(surface, thickness, roof, rule), atol=1e-13)


@pytest.mark.parametrize(
    "spec",
    [
        MediumSpec(cell_height=1.0, top=12.0, band_floor=-15.0),
        MediumSpec(cell_height=1.0, top=9.0),
        MediumSpec(tan_beta=2.0, top=10.0, band_floor=-10.0,
                   horizontal_coefficient=0.3),
        MediumSpec(cell_height=1.0, surface_rule="linear", top=8.0),
    ],
    ids=["datum", "top", "graded datum", "linear top"],
)  # fmt: skip
def test_a_medium_spec_equals_the_in_memory_result(spec):
    surface = hills(SHAPE, 6.0)
    thickness, roof = voids(SHAPE)
    ds = chunked_propagate(da.from_array(surface, chunks=(30, 40)), thickness,
                           roof, None, medium=spec)  # fmt: skip
    moved = propagate(surface, thickness, roof, medium=spec)
    compare(ds, moved, atol=1e-13)


def test_a_datum_that_does_not_hold_the_surface_is_refused_by_chunks():
    surface = hills(SHAPE, 6.0)
    thickness, roof = voids(SHAPE)
    chunks = da.from_array(surface, chunks=(30, 40))
    floor = MediumSpec(cell_height=1.0, band_floor=0.0)
    with pytest.raises(ValueError, match="band_floor must lie at or below"):
        chunked_propagate(chunks, thickness, roof, None, medium=floor)
    with pytest.raises(ValueError, match="top must lie at or above"):
        chunked_propagate(chunks, thickness, roof, None,
                          medium=MediumSpec(cell_height=1.0, top=0.0))  # fmt: skip
    with pytest.raises(TypeError, match="not both"):
        chunked_propagate(chunks, thickness, roof, 2.0,
                          medium=MediumSpec(cell_height=1.0))  # fmt: skip


def test_continuum_on_relief_equals_the_in_memory_result():
    # every chunk starts the relief band where the whole grid's window does
    surface = hills(SHAPE, 6.0)
    thickness, roof = voids(SHAPE)
    ds = chunked_propagate(da.from_array(surface, chunks=(30, 40)), thickness, roof,
                           1.0)  # fmt: skip
    # round-off: the FFTs' and, over the band's 16 plates, sums taken over
    # windows of other sizes (measured 1.8e-13 and 4.5e-13 for voids of 2)
    compare(ds, in_memory(surface, thickness, roof, "continuum"), atol=1e-12)
    # a chunk alone starts it at its own window's lowest cell, higher here:
    # the band start matters, so the equality above is not by chance
    chunk = np.s_[:30, :40]
    alone = propagate(surface[chunk], thickness[chunk], roof[chunk], 1.0)
    assert np.abs(alone.subsidence - ds["subsidence"].values[chunk]).max() > 1e-6


def test_zarr_written_on_two_workers_equals_the_in_memory_result(dask_client, tmp_path):
    surface = xr.DataArray(
        da.from_array(hills(SHAPE, 0.0) + 3.0, chunks=(45, 55)),
        dims=("y", "x"),
        coords={"y": np.arange(SHAPE[0]) * 10.0, "x": np.arange(SHAPE[1]) * 10.0},
    )
    thickness, roof = voids(SHAPE)
    ds = chunked_propagate(surface, thickness, roof * 10.0, 10.0, spacing=10.0)
    path = tmp_path / "subsidence.zarr"
    with dask.config.set(scheduler=dask_client):
        ds.to_zarr(path)  # computed on the workers, chunk by chunk
    back = xr.open_zarr(path).load()
    assert back["subsidence"].encoding["chunks"] == (45, 55)
    assert_allclose(back["x"], surface["x"])
    moved = propagate(surface.values, thickness, roof * 10.0, 10.0, spacing=10.0)
    compare(back, moved, atol=1e-13)
    assert back.attrs["halo"] == ds.attrs["halo"] == halo_width(-300.0, 3.0, 10.0)


def test_write_zarr_on_two_workers_equals_to_zarr(dask_client, tmp_path):
    # the blocks written by da.store a chunk at a time (six bands, the
    # halos read across their edges), the metadata by xarray
    thickness, roof = voids(SHAPE)
    surface = da.from_array(hills(SHAPE, 0.0) + 3.0, chunks=(30, 55))
    ds = chunked_propagate(surface, thickness, roof, 1.0)
    assert ds["subsidence"].data.numblocks == (3, 2)
    reports = []
    with dask.config.set(scheduler=dask_client):
        write_zarr(ds, tmp_path / "ordered.zarr", rows_at_once=1, columns_at_once=1,
                   progress=lambda *r: reports.append(r))  # fmt: skip
        ds.to_zarr(tmp_path / "xarray.zarr")
    assert reports == [("writing bands", k, 6) for k in range(7)]
    ordered = xr.open_zarr(tmp_path / "ordered.zarr").load()
    xr.testing.assert_identical(ordered, xr.open_zarr(tmp_path / "xarray.zarr").load())
    assert ordered["subsidence"].encoding["chunks"] == ds["subsidence"].data.chunksize
    assert ordered["subsidence"].max() > 0.1


def test_write_zarr_takes_a_client_or_a_scheduler_address(dask_client, tmp_path):
    # the bands written on the given cluster, not the current scheduler's
    thickness, roof = voids(SHAPE)
    surface = da.from_array(hills(SHAPE, 0.0) + 3.0, chunks=(30, 55))
    ds = chunked_propagate(surface, thickness, roof, 1.0)
    expected = ds["subsidence"].values
    for name, client in (("given.zarr", dask_client),
                         ("address.zarr", dask_client.scheduler.address)):  # fmt: skip
        write_zarr(ds, tmp_path / name, client=client)
        back = xr.open_zarr(tmp_path / name)["subsidence"].values
        assert_allclose(back, expected, rtol=0, atol=0)
    with pytest.raises(TypeError, match="client must be a distributed.Client"):
        write_zarr(ds, tmp_path / "bad.zarr", client=42)
    with pytest.raises(ValueError, match="rows_at_once must be a whole number"):
        write_zarr(ds, tmp_path / "bad.zarr", rows_at_once=0, client="tcp://x:1")
    assert not (tmp_path / "bad.zarr").exists()


def test_no_void_is_no_movement():
    ds = chunked_propagate(da.zeros((20, 20), chunks=10), np.zeros((20, 20)), -5.0, 1.0)
    assert not ds["subsidence"].values.any()


@pytest.mark.parametrize(
    "change, error, match",
    [
        ({"surface": np.zeros((20, 20))}, TypeError, "surface must be a dask array"),
        ({"thickness": np.ones((20, 21))}, ValueError, "thickness must have the shape"),
        ({"cell_height": -1.0}, ValueError, "cell_height must be a positive"),
        ({"surface_rule": "cubic"}, ValueError, "surface_rule must be"),
        ({"surface": da.zeros((2, 20, 20))}, ValueError, "surface must be 2-D"),
    ],
)
def test_bad_input_is_named(change, error, match):
    args = {
        "surface": da.zeros((20, 20), chunks=10),
        "thickness": np.ones((20, 20)),
        "roof_elevation": -5.0,
        "cell_height": 1.0,
    }
    args.update(change)
    with pytest.raises(error, match=match):
        chunked_propagate(**args)


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_a_drift_and_a_coefficient_equal_the_in_memory_result(rule):
    # the halo holds the drift H cot(theta), the gradient's reach and the
    # slope's ring of nodes
    surface = hills(SHAPE, 6.0)
    thickness, roof = voids(SHAPE)
    kw = {"horizontal_coefficient": 0.3, "propagation_angle": 60.0,
          "propagation_direction": 200.0, "slope_slip_coefficient": 0.4}  # fmt: skip
    ds = chunked_propagate(da.from_array(surface, chunks=(30, 40)), thickness, roof,
                           1.0, surface_rule=rule, **kw)  # fmt: skip
    moved = propagate(surface, thickness, roof, 1.0, spacing=1.0, surface_rule=rule,
                      **kw)  # fmt: skip
    compare(ds, moved, atol=1e-12)


@pytest.mark.parametrize("rule", SURFACE_RULES)
def test_knothes_medium_equals_the_in_memory_result(rule):
    # graded plates: the band starts, and the halo counts the deepest void's
    # plates, in plate-index space (27 plates for the void 30 below, 6 m of
    # relief spanning 4 of them near the top), on a grid whose chunks are
    # wider than the halo
    shape, chunks = (150, 170), (75, 85)
    surface = hills(shape, 6.0)
    thickness, roof = voids(shape)
    kw = {"tan_beta": 8.0, "horizontal_coefficient": 0.3}
    ds = chunked_propagate(da.from_array(surface, chunks=chunks), thickness, roof,
                           None, surface_rule=rule, **kw)  # fmt: skip
    assert ds["subsidence"].data.chunksize == chunks
    assert ds.attrs["tan_beta"] == 8.0
    moved = propagate(surface, thickness, roof, None, spacing=1.0, surface_rule=rule,
                      **kw)  # fmt: skip
    compare(ds, moved, atol=1e-12)
    # the halo is the graded medium's, not that of plates of one height
    kw["tan_beta"] = None
    plain = chunked_propagate(da.from_array(surface, chunks=chunks), thickness,
                              roof, 1.0, surface_rule=rule, **kw)  # fmt: skip
    assert ds.attrs["halo"] < plain.attrs["halo"]


def test_cell_height_and_tan_beta_are_one_or_the_other():
    with pytest.raises(ValueError, match="either cell_height or tan_beta"):
        chunked_propagate(da.zeros((20, 20), chunks=10), np.ones((20, 20)), -5.0,
                          1.0, tan_beta=2.0)  # fmt: skip


def _tile_of_hills(block_info=None):
    (y0, y1), (x0, x1) = block_info[None]["array-location"]
    y, x = np.mgrid[y0:y1, x0:x1]
    return 2.0 * (np.sin(x / 7.0) * np.cos(y / 9.0))


def _largest_task(ds):
    """The most bytes one task of ``ds``'s graph carries, and returns.

    What it carries is its pickled size (an embedded array's bytes and
    more); what it returns is measured by computing ``ds`` chunk by chunk
    into numpy arrays, as a write does (``.values`` would join the chunks
    into the whole grid in one last task).
    """
    graph = dict(ds.__dask_graph__())
    carried = {key: len(cloudpickle.dumps(task)) for key, task in graph.items()}
    returned = {}

    def record(key, result, dsk, state, worker_id):
        returned[key] = sizeof(result)

    values = {name: np.empty(ds[name].shape) for name in ds.data_vars}
    with dask.config.set(scheduler="synchronous"), Callback(posttask=record):
        da.store([ds[name].data for name in values], list(values.values()))
    return max(carried.values()), max(returned.values()), values


SMALL, SMALL_CHUNKS = (240, 320), (60, 80)


def _tiled_surface():
    # the surface generated tile by tile, as a raster read chunk by chunk is
    return da.map_blocks(
        _tile_of_hills, chunks=da.core.normalize_chunks(SMALL_CHUNKS, SMALL),
        dtype=float, meta=np.empty((0, 0)),
    )  # fmt: skip


def _panel():
    thickness = np.zeros(SMALL)
    thickness[80:160, 100:220] = 2.0
    return thickness


@pytest.mark.parametrize("given", ["dask", "numpy", "scalar"])
def test_no_task_holds_or_returns_more_than_a_few_widened_chunks(given):
    thickness = _panel()
    roof = {"dask": da.full(SMALL, -6.0, chunks=SMALL_CHUNKS),
            "numpy": np.full(SMALL, -6.0), "scalar": -6.0}[given]  # fmt: skip
    if given == "dask":
        thickness = da.from_array(thickness, chunks=SMALL_CHUNKS)
    surface = _tiled_surface()
    ds = chunked_propagate(surface, thickness, roof, 1.0)
    halo = ds.attrs["halo"]
    widened = (SMALL_CHUNKS[0] + 2 * halo) * (SMALL_CHUNKS[1] + 2 * halo) * 8
    whole = SMALL[0] * SMALL[1] * 8
    # a block's task returns its three variables' chunks (and a tuple's
    # bytes), and carries at most two inputs' windows (thickness and roof
    # given as numpy arrays: each block's task holds its own windows)
    returns = 3 * SMALL_CHUNKS[0] * SMALL_CHUNKS[1] * 8 + 1_000
    carries = 2 * widened + 10_000
    assert max(returns, carries) < whole  # a chunk's bytes, not a grid's
    carried, returned, values = _largest_task(ds)
    assert carried < carries
    assert returned <= returns
    moved = propagate(surface.compute(), np.asarray(thickness), np.asarray(roof), 1.0)
    assert_allclose(values["subsidence"], moved.subsidence, rtol=0, atol=1e-12)
    assert values["subsidence"].max() > 0.1


def test_a_whole_grid_array_in_the_graph_is_caught():
    # the bounds above are not loose: an input made as one chunk of the
    # whole grid, then cut into chunks, puts the whole grid in one task's
    # result, or (a numpy array as one chunk) in one task itself
    whole = SMALL[0] * SMALL[1] * 8
    joined = _tiled_surface().rechunk(SMALL).rechunk(SMALL_CHUNKS)
    ds = chunked_propagate(joined, _panel(), -6.0, 1.0)
    assert _largest_task(ds)[1] >= whole
    embedded = da.from_array(joined.compute(), chunks=SMALL).rechunk(SMALL_CHUNKS)
    ds = chunked_propagate(embedded, _panel(), -6.0, 1.0)
    assert _largest_task(ds)[0] > whole


def test_the_strips_hold_no_neighbours_chunk():
    # each strip a block takes from a neighbour's chunk is a copy: a view
    # would keep the neighbour's whole chunk alive on its worker (measured:
    # about 100 MB a worker more at 8000^2 nodes)
    surface = _tiled_surface()
    ds = chunked_propagate(surface, _panel(), -6.0, 1.0)
    graph = dict(ds["subsidence"].data.__dask_graph__())
    strips = [key for key in graph if "chunked-halo" in str(key[0])]
    assert strips
    chunk = surface.blocks[1, 1].compute()
    for key in strips:
        task = graph[key]
        function, args = task[0], task[1:]
        if not callable(function):  # a dask Task object
            function, args = task.func, task.args
        cut = args[-1]
        strip = function(chunk, cut)
        assert strip.base is None and strip.flags.owndata
        assert_allclose(strip, chunk[cut], rtol=0, atol=0)


def test_no_read_is_held_for_a_block_that_runs_later():
    # each input chunk is read twice: once for its own block alone, once for
    # its neighbours' strips alone, so no read waits for a block that runs
    # later, in whatever order a graph of the whole write runs the blocks
    # (xarray's to_zarr; issue 33)
    surface = _tiled_surface()
    # (a task a chunk, as a raster's reads are: from_array's chunks are data)
    thickness = 1.0 * da.from_array(_panel(), chunks=SMALL_CHUNKS)
    roof = da.full(SMALL, -6.0, chunks=SMALL_CHUNKS)
    ds = chunked_propagate(surface, thickness, roof, 1.0)
    graph = dict(ds["subsidence"].data.__dask_graph__())
    _, dependents = dask.core.get_deps(graph)

    def kind(key):
        return str(key[0]).split("-")[:2]

    n_blocks = surface.numblocks[0] * surface.numblocks[1]
    for array in (surface, thickness, roof):
        own = [key for key in graph if key[0] == array.name]
        assert len(own) == n_blocks
        for key in own:
            assert [kind(d) for d in dependents[key]] == [["chunked", "propagate"]]
    strips = [key for key in graph if "chunked-halo" in str(key[0])]
    sources = {dep for key in strips for dep in dask.core.get_dependencies(graph, key)}
    # the strips' reads: one for each input's chunk, read by strips only
    assert len(sources) == 3 * n_blocks
    assert not sources & {key for a in (surface, thickness, roof) for key in graph
                          if key[0] == a.name}  # fmt: skip
    for key in sources:
        assert {tuple(kind(d)) for d in dependents[key]} == {("chunked", "halo")}


def _stacked_void(block_info=None):
    # a chunk's thickness and roof made in one task, as the regional
    # command's voids are
    (_, _), (r0, r1), (c0, c1) = block_info[None]["array-location"]
    rows, cols = np.mgrid[r0:r1, c0:c1]
    thickness = np.where((rows >= 80) & (rows < 160) & (cols >= 100) & (cols < 220),
                         2.0, 0.0)  # fmt: skip
    return np.stack([thickness, np.full(thickness.shape, -6.0)])


@pytest.mark.parametrize("fuse", [True, False])
def test_inputs_made_by_chains_of_tasks_are_written_with_fusion_on_or_off(
    fuse, tmp_path
):
    # getitem after map_blocks after rechunk: Dask's low-level fusion joins
    # such chains, and the strips' second read of them must survive it
    chunks = ((2,), *da.core.normalize_chunks(SMALL_CHUNKS, SMALL))
    stacked = da.map_blocks(_stacked_void, chunks=chunks, dtype=float,
                            meta=np.empty((0, 0, 0)))  # fmt: skip
    thickness, roof = stacked[0].rechunk(SMALL_CHUNKS), stacked[1]
    surface = _tiled_surface()
    ds = chunked_propagate(surface, thickness, roof, 1.0)
    moved = propagate(surface.compute(), _panel(), -6.0, 1.0)
    with dask.config.set({"optimization.fuse.active": fuse}):
        write_zarr(ds, tmp_path / "bands.zarr", rows_at_once=1, columns_at_once=1)
        ds.to_zarr(tmp_path / "whole.zarr")
    for store in ("bands.zarr", "whole.zarr"):
        got = xr.open_zarr(tmp_path / store)["subsidence"].values
        assert_allclose(got, moved.subsidence, rtol=0, atol=1e-12)
    assert moved.subsidence.max() > 0.1


def test_chained_inputs_are_written_on_two_workers_with_fusion_on(
    dask_client, tmp_path
):
    # two bands in flight on a cluster share the reads at their edge
    chunks = ((2,), *da.core.normalize_chunks(SMALL_CHUNKS, SMALL))
    stacked = da.map_blocks(_stacked_void, chunks=chunks, dtype=float,
                            meta=np.empty((0, 0, 0)))  # fmt: skip
    ds = chunked_propagate(_tiled_surface(), stacked[0].rechunk(SMALL_CHUNKS),
                           stacked[1], 1.0)  # fmt: skip
    moved = propagate(_tiled_surface().compute(), _panel(), -6.0, 1.0)
    with dask.config.set({"optimization.fuse.active": True}):
        write_zarr(ds, tmp_path / "bands.zarr", rows_at_once=1, columns_at_once=2,
                   client=dask_client)  # fmt: skip
    got = xr.open_zarr(tmp_path / "bands.zarr")["subsidence"].values
    assert_allclose(got, moved.subsidence, rtol=0, atol=1e-12)
