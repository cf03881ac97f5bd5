"""Compiled lattice loops for the engine (numba), fused one pass per plate.

The plate-by-plate climb with capture is the one part of the method that is
not a convolution: at every plate, each cell gathers a quarter of the four
cells below it, is captured if its plate holds or lies above the local land
surface, and, if captured, takes the flux-vector horizontal displacement.
Written with numpy that is a dozen full-window passes per plate; here it is
one pass over the cells that still hold cavity. The numbers are the same as those of the
numpy march in :mod:`landlab_subsidence.engine`, which the tests compare.

Arrays (row = y, column = x) of a window of ``R x C`` nodes:

* ``nodes``: node-centred cavity, padded with a ring of zeros, ``(R+2, C+2)``;
* ``corners``: corner-centred cavity, ``(R+1, C+1)``; corner ``(i, j)`` lies
  at ``(i - 1/2, j - 1/2)`` in node units;
* ``node_plate``, ``corner_plate``: capture level of the local land surface
  (see :func:`surface_levels`);
* ``w``, ``ux``, ``uy``: what the node cells captured, ``(R, C)``;
* ``cw``, ``cux``, ``cuy``: what the corner cells captured, ``(R+1, C+1)``.
"""

from __future__ import annotations

import concurrent.futures
import os
import threading

import numba
import numpy as np

__all__ = [
    "climb",
    "compact_gradient",
    "continuum_band",
    "flat_top",
    "local_capture",
    "local_rows",
    "local_sweep",
    "local_sweep_rows",
    "lower_surface",
    "scale_outer",
    "scatter_add",
    "share_corners",
    "surface_levels",
]

_OPTIONS = {"cache": True, "nogil": True}
_FAST = {"cache": True, "nogil": True, "fastmath": True}


@numba.njit(**_OPTIONS)
def surface_levels(z, top, cell_height, linear):
    """Capture levels of the land surface at the nodes and corners of ``z``.

    ``z`` is the window's land surface already extended by one node on every
    side (edge values), shape ``(R+2, C+2)``. A corner's surface is the mean
    of its four nodes. A cell of plate ``k`` captures the fraction
    ``clip(k + 1 - level, 0, 1)`` of the cavity that arrives in it: with
    ``linear`` the level is the surface's height in plates,
    ``(z - top) / b``; otherwise it is rounded to the nearest plate (the
    rule of ``docs/method.md``), and cells capture all or nothing.
    """
    rows, cols = z.shape
    node_level = np.empty((rows - 2, cols - 2))
    corner_level = np.empty((rows - 1, cols - 1))
    inv = 1.0 / cell_height
    for i in range(rows - 1):
        for j in range(cols - 1):
            mean = 0.25 * (z[i, j] + z[i, j + 1] + z[i + 1, j] + z[i + 1, j + 1])
            level = (mean - top) * inv
            corner_level[i, j] = level if linear else np.floor(level + 0.5)
            if 0 < i and 0 < j:
                level = (z[i, j] - top) * inv
                node_level[i - 1, j - 1] = level if linear else np.floor(level + 0.5)
    return node_level, corner_level


@numba.njit(**_OPTIONS)
def _caught(plate, level):
    # the fraction of arriving cavity a cell of this plate keeps
    return min(max(plate + 1.0 - level, 0.0), 1.0)


# one signature of any-layout arrays: the fields' views and the movement's
# come contiguous or not, and no variant is compiled in a run's first step
@numba.njit("float64(" + ", ".join(["float64[:, :]"] * 8) + ")", **_OPTIONS)
def lower_surface(elevation, subsidence, increment, shift_x, shift_y, w, ux, uy):
    """Apply a movement to a surface's arrays in one pass; return ``w``'s sum.

    ``elevation -= w``, ``subsidence += w``, ``increment = w``,
    ``shift_x += ux`` and ``shift_y += uy``, all of the same shape (a
    ValueError if not: the loop indexes every array with ``w``'s).
    """
    rows, cols = w.shape
    for a in (elevation, subsidence, increment, shift_x, shift_y, ux, uy):
        if a.shape[0] != rows or a.shape[1] != cols:
            raise ValueError("lower_surface: the arrays differ in shape")
    total = 0.0
    for i in range(rows):
        for j in range(cols):
            v = w[i, j]
            elevation[i, j] -= v
            subsidence[i, j] += v
            increment[i, j] = v
            shift_x[i, j] += ux[i, j]
            shift_y[i, j] += uy[i, j]
            total += v
    return total


@numba.njit(**_OPTIONS)
def flat_top(nodes, kappa, w, ux, uy):
    """The last two plates over flat ground in a node-centred plate; return loss.

    ``nodes`` holds the cavity (padded) two plates below the surface plate.
    It climbs to the corner-centred plate between, which captures nothing,
    and on to the surface plate, whose every node captures all that arrives
    with the flux-vector displacement: :func:`climb`'s arithmetic, term for
    term, written into ``w, ux, uy`` instead of added to zeros, so the same
    numbers. Returns what the corner plate's rim sends beyond the window.
    """
    rows, cols = w.shape
    width = cols + 1
    below = np.empty(width)
    above = np.empty(width)
    lost = 0.0
    for r in range(rows + 1):
        src_a = nodes[r]
        src_b = nodes[r + 1]
        for j in range(width):
            above[j] = 0.25 * ((src_a[j] + src_a[j + 1]) + (src_b[j] + src_b[j + 1]))
        if r == 0 or r == rows:
            total = 0.0
            for j in range(width):
                total += above[j]
            lost += 0.5 * total + 0.25 * (above[0] + above[width - 1])
        else:
            lost += 0.5 * (above[0] + above[width - 1])
        if r > 0:
            i = r - 1
            for j in range(cols):
                a = below[j]
                b = below[j + 1]
                c = above[j]
                d = above[j + 1]
                w[i, j] = 0.25 * ((a + b) + (c + d))
                ux[i, j] = kappa * ((b + d) - (a + c))
                uy[i, j] = kappa * ((c + d) - (a + b))
        below, above = above, below
    return lost


@numba.njit(**_OPTIONS)
def scale_outer(spectrum, by_row, by_col):
    """Multiply ``spectrum[i, j]`` by ``by_row[i] * by_col[j]`` in place, one pass."""
    rows, cols = spectrum.shape
    for i in range(rows):
        f = by_row[i]
        for j in range(cols):
            spectrum[i, j] *= f * by_col[j]


@numba.njit(**_OPTIONS)
def scatter_add(target, rows, cols, values, offset):
    """Add ``values`` at ``(rows + offset, cols + offset)``; repeats add up."""
    for k in range(values.size):
        target[rows[k] + offset, cols[k] + offset] += values[k]


@numba.njit(**_OPTIONS)
def _ring_loss(corners):
    # Cavity that corner cells on the window's rim send to nodes beyond it:
    # an edge cell loses half, each of the four end cells three quarters.
    rows, cols = corners.shape
    edges = 0.0
    for j in range(cols):
        edges += corners[0, j] + corners[rows - 1, j]
    for i in range(1, rows - 1):
        edges += corners[i, 0] + corners[i, cols - 1]
    ends = (
        corners[0, 0]
        + corners[0, cols - 1]
        + corners[rows - 1, 0]
        + corners[rows - 1, cols - 1]
    )
    return 0.5 * edges + 0.25 * ends


# Rows of each plate kept during the sweep. Each plate makes at most one row
# per pass of the sweep, so a plate is never more than two rows ahead of the
# plate above it that reads them; four leaves a margin.
_SLOTS = 4


@numba.njit(**_OPTIONS)
def _odd_row(src_a, src_b, dest, r, n_last, plate, corner_plate, kappa, cw, cux, cuy):
    """Corner row ``r`` of a corner-centred plate from node rows ``r, r+1``."""
    # Branch-free: a cell adds the fraction m it captures (0 or 1 under the
    # nearest-plate rule) of its cavity and flux to the accumulators and
    # passes the rest on; the loop vectorises.
    width = corner_plate.shape[1]
    surface = corner_plate[r]
    cw_r = cw[r]
    cux_r = cux[r]
    cuy_r = cuy[r]
    for j in range(width):
        a = src_a[j]
        b = src_a[j + 1]
        c = src_b[j]
        d = src_b[j + 1]
        s = 0.25 * ((a + b) + (c + d))
        m = _caught(plate, surface[j])
        cw_r[j] += m * s
        cux_r[j] += m * (kappa * ((b + d) - (a + c)))
        cuy_r[j] += m * (kappa * ((c + d) - (a + b)))
        dest[j] = s - m * s
    # corner cells on the window's rim send part of their cavity beyond it
    if r == 0 or r == n_last:
        total = 0.0
        for j in range(width):
            total += dest[j]
        return 0.5 * total + 0.25 * (dest[0] + dest[width - 1])
    return 0.5 * (dest[0] + dest[width - 1])


@numba.njit(**_OPTIONS)
def _even_row(src_a, src_b, dest, r, plate, node_plate, kappa, w, ux, uy):
    """Padded node row ``r`` (node row ``r - 1``) from corner rows ``r-1, r``."""
    width = node_plate.shape[1]
    i = r - 1
    surface = node_plate[i]
    w_i = w[i]
    ux_i = ux[i]
    uy_i = uy[i]
    for j in range(width):
        a = src_a[j]
        b = src_a[j + 1]
        c = src_b[j]
        d = src_b[j + 1]
        s = 0.25 * ((a + b) + (c + d))
        m = _caught(plate, surface[j])
        w_i[j] += m * s
        ux_i[j] += m * (kappa * ((b + d) - (a + c)))
        uy_i[j] += m * (kappa * ((c + d) - (a + b)))
        dest[j + 1] = s - m * s
    dest[0] = 0.0
    dest[width + 1] = 0.0


@numba.njit(**_OPTIONS)
def _capture_in_place(nodes, plate, node_plate, w):
    rows, cols = w.shape
    for i in range(rows):
        for j in range(cols):
            m = _caught(plate, node_plate[i, j])
            if m > 0.0 and nodes[i + 1, j + 1] != 0.0:
                w[i, j] += m * nodes[i + 1, j + 1]
                nodes[i + 1, j + 1] -= m * nodes[i + 1, j + 1]


@numba.njit(**_OPTIONS)
def climb(
    nodes,
    start,
    summit,
    lowest,
    node_plate,
    corner_plate,
    kappa,
    v_plate,
    v_row,
    v_col,
    v_t,
    w,
    ux,
    uy,
    cw,
    cux,
    cuy,
):
    """Climb from node plate ``start`` to ``summit`` with capture; return loss.

    ``nodes`` holds the cavity at plate ``start`` and on return the cavity
    at ``summit``. ``v_*`` are the voids of plates in ``[start, summit]``,
    sorted by plate and then row; those of ``start`` are placed after its
    cells have captured. ``lowest``
    is the lowest plate of the land surface in the window: below it nothing is
    captured. Captures accumulate into ``w, ux, uy`` (node cells) and
    ``cw, cux, cuy`` (corner cells). Returns the cavity that left the window.

    All plates are climbed in one sweep down the rows: as soon as two rows of
    a plate exist, the row of the plate above that they feed is made, so the
    working set is a few rows per plate and stays in cache, instead of a pass
    over the whole window per plate.
    """
    rows, cols = w.shape
    if start >= lowest:
        _capture_in_place(nodes, start, node_plate, w)
    v = 0
    while v < v_plate.size and v_plate[v] == start:
        i = v_row[v]
        j = v_col[v]
        m = _caught(start, node_plate[i, j])
        w[i, j] += m * v_t[v]
        nodes[i + 1, j + 1] += v_t[v] - m * v_t[v]
        v += 1
    levels = summit - start
    if levels <= 0:
        return 0.0
    ring = np.zeros((levels + 1, _SLOTS, cols + 2))
    made = np.zeros(levels + 1, dtype=np.int64)  # rows made at each plate
    # where each node plate's voids start in the sorted void arrays
    first_void = np.empty(levels + 1, dtype=np.int64)
    k = 0
    for level in range(levels + 1):
        while k < v_plate.size and v_plate[k] < start + level:
            k += 1
        first_void[level] = k
    lost = 0.0
    q = 0
    while made[levels] < rows + 2:
        made[0] = min(q + 1, rows + 2)
        q += 1
        for level in range(1, levels + 1):
            odd = level % 2 == 1
            r = made[level]
            if r == (rows + 1 if odd else rows + 2):
                continue
            need = r + 1 if odd else (r if r <= rows else r - 1)
            if need >= made[level - 1]:
                continue
            plate = start + level
            dest = ring[level, r % _SLOTS]
            if not odd and (r == 0 or r == rows + 1):
                dest[:] = 0.0
            else:
                ra, rb = (r, r + 1) if odd else (r - 1, r)
                if level == 1:
                    src_a = nodes[ra]
                    src_b = nodes[rb]
                else:
                    src_a = ring[level - 1, ra % _SLOTS]
                    src_b = ring[level - 1, rb % _SLOTS]
                if odd:
                    lost += _odd_row(
                        src_a, src_b, dest[: cols + 1], r, rows, plate,
                        corner_plate, kappa, cw, cux, cuy,
                    )  # fmt: skip
                else:
                    _even_row(
                        src_a, src_b, dest, r, plate, node_plate, kappa, w, ux, uy
                    )
                    # voids opened in this plate, on this row
                    v = first_void[level]
                    while v < v_plate.size and v_plate[v] == plate:
                        if v_row[v] > r - 1:
                            break
                        if v_row[v] == r - 1:
                            j = v_col[v]
                            m = _caught(plate, node_plate[r - 1, j])
                            w[r - 1, j] += m * v_t[v]
                            dest[j + 1] += v_t[v] - m * v_t[v]
                        v += 1
                    first_void[level] = v
            if level == levels:
                # the top plate is the result: write it back in place (the
                # rows of `nodes` it overwrites are no longer read)
                nodes[r, :] = dest
            made[level] = r + 1
    return lost


@numba.njit(**_OPTIONS)
def share_corners(cw, cux, cuy, w, ux, uy):
    """Share what corner cells captured equally among their four nodes.

    Adds into ``w, ux, uy`` in place and returns the part of ``cw`` that falls
    on nodes beyond the window.
    """
    rows, cols = w.shape
    for i in range(rows):
        for j in range(cols):
            w[i, j] += 0.25 * (
                (cw[i, j] + cw[i, j + 1]) + (cw[i + 1, j] + cw[i + 1, j + 1])
            )
            ux[i, j] += 0.25 * (
                (cux[i, j] + cux[i, j + 1]) + (cux[i + 1, j] + cux[i + 1, j + 1])
            )
            uy[i, j] += 0.25 * (
                (cuy[i, j] + cuy[i, j + 1]) + (cuy[i + 1, j] + cuy[i + 1, j + 1])
            )
    return _ring_loss(cw)


# The continuum band's sweep: ``_BAND_PLATES`` plates are climbed per pass down
# the rows, each keeping ``_SLOTS`` rows of shares (and one more that stays
# zero, the row beyond a strip's ends); the cavity rows are stored
# column-padded by two zeros each side, the shares' by one. The loops take
# flat arrays and offsets, not views: a view's reference count is an atomic
# operation, and a dozen views for each row of each plate cost a quarter of
# the band. The offsets are unsigned where a loop indexes with them: a signed
# index is checked for wrapping around at each use, which keeps the loop from
# vectorising (four times slower).
_BAND_PLATES = 16
# At most this many strips (threads), and only for a band of at least this
# many cell-plates.
_BAND_MAX_STRIPS = 8
_BAND_MIN_WORK = 2_000_000
# Columns of a row whose levels are looked at together for capture.
_BAND_BLOCK = 32


@numba.njit(**_FAST)
def _band_shares(x, x0, cols, r, rows, lo, hi, h, h0, old_lo, old_hi):
    """The padded row at ``x[x0:]`` (row ``r`` of the window, live on
    ``[lo, hi)``) stepped along itself into the slot at ``h[h0:]``.

    The slot gets the step's ``[1/8, 3/4, 1/8]`` along the row, live on
    ``[lo, hi + 2)`` (columns ``lo - 1`` to ``hi``), which the rows below, at
    and above take down the column (:func:`_band_gather`); what it held on
    ``[old_lo, old_hi)`` beyond that is cleared. Returns the cavity sent
    beyond the window's edges.
    """
    if lo >= hi:
        _band_zero(h, h0 + old_lo, h0 + old_hi)
        return 0.0
    _band_zero(h, h0 + old_lo, h0 + min(old_hi, lo))
    _band_zero(h, h0 + max(old_lo, hi + 2), h0 + old_hi)
    # column j - 1 of the slot from x's padded columns j - 1 to j + 1
    hb = np.uint64(h0 + lo)
    xa, xb, xc = np.uint64(x0 + lo), np.uint64(x0 + lo + 1), np.uint64(x0 + lo + 2)
    for k in range(np.uint64(hi + 2 - lo)):
        h[hb + k] = 0.125 * (x[xa + k] + x[xc + k]) + 0.75 * x[xb + k]
    lost = 0.0
    # what reached a column beyond an edge leaves whichever row it goes to
    if lo == 0:
        lost += h[h0]
    if hi == cols:
        lost += h[h0 + cols + 1]
    # and an eighth of the rest of the first and last rows leaves by its row
    if r == 0 or r == rows - 1:
        edge = 0.0
        for k in range(h0 + max(lo, 1), h0 + min(hi + 2, cols + 1)):
            edge += h[k]
        both = (1.0 if r == 0 else 0.0) + (1.0 if r == rows - 1 else 0.0)
        lost += 0.125 * edge * both
    return lost


@numba.njit(**_FAST)
def _band_gather(x, x0, h, m0, d0, u0, n):
    # x[x0 + k] from the slots at h[m0:] (the row's), h[d0:] and h[u0:]
    xb, mb, db, ub = np.uint64(x0), np.uint64(m0), np.uint64(d0), np.uint64(u0)
    for k in range(np.uint64(n)):
        x[xb + k] = 0.75 * h[mb + k] + 0.125 * (h[db + k] + h[ub + k])


@numba.njit(**_FAST)
def _band_zero(x, a, b):
    if a >= b:
        return
    ab = np.uint64(a)
    for k in range(np.uint64(b - a)):
        x[ab + k] = 0.0


@numba.njit(**_OPTIONS)
def _band_kept(plate, level):
    # lattice.band_capture_fraction, the same arithmetic
    t = min(max(plate + 1.0 - level, -0.5), 1.5)
    if t == 1.5:
        # the formula's own value there, exactly
        return 1.0
    if t <= 0.5:
        v = t + 0.5
        return 0.5 * (v * v)
    u = t - 0.5
    return (1.0 + 2.0 * u - 2.0 * (u * u)) / (2.0 - u * u)


@numba.njit(**_FAST)
def _band_capture(x, x0, level, l0, l1, w, w0, n):
    # n cells of a row from x[x0], level[l0] and w[w0]. A cell of plate l1
    # keeps the fraction band_capture_fraction(l1, level): _band_kept,
    # branch-free so that the loop vectorises (both pieces computed,
    # 2 - u * u in [1, 2], one chosen)
    xb, lb, wb = np.uint64(x0), np.uint64(l0), np.uint64(w0)
    for k in range(np.uint64(n)):
        t = min(max(l1 + 1.0 - level[lb + k], -0.5), 1.5)
        v = t + 0.5
        u = t - 0.5
        rest = (1.0 + 2.0 * u - 2.0 * (u * u)) / (2.0 - u * u)
        kept = 0.5 * (v * v) if t <= 0.5 else rest
        w[wb + k] += kept * x[xb + k]
        x[xb + k] -= kept * x[xb + k]


@numba.njit(**_FAST)
def _band_take(x, x0, w, w0, n):
    # cells half a plate or more above their level keep all they hold
    xb, wb = np.uint64(x0), np.uint64(w0)
    for k in range(np.uint64(n)):
        w[wb + k] += x[xb + k]
        x[xb + k] = 0.0


@numba.njit(**_FAST)
def _band_kept_by_block(x, x0, a, b, level, l0, low, high, b0, l1, w, w0):
    """Capture on the columns ``[a, b)`` of a row of plate ``l1``: the row's
    column ``j`` at ``x[x0 + j]``, ``level[l0 + j]`` and ``w[w0 + j]``.

    ``low[b0:]``, ``high[b0:]``: the lowest and highest level of each block
    of ``_BAND_BLOCK`` columns of the row. No cell of a plate one and a half
    plates or more below its level captures, and one half a plate or more
    above it captures all; only the blocks between take the fraction. Runs
    of blocks alike are taken in one loop.
    """
    blk = a // _BAND_BLOCK
    last = (b - 1) // _BAND_BLOCK
    while blk <= last:
        kind = _band_block_kind(low[b0 + blk], high[b0 + blk], l1)
        end = blk + 1
        while end <= last and (
            _band_block_kind(low[b0 + end], high[b0 + end], l1) == kind
        ):
            end += 1
        c0 = max(a, blk * _BAND_BLOCK)
        c1 = min(b, end * _BAND_BLOCK)
        if kind == 1:
            _band_take(x, x0 + c0, w, w0 + c0, c1 - c0)
        elif kind == 2:
            _band_capture(x, x0 + c0, level, l0 + c0, l1, w, w0 + c0, c1 - c0)
        blk = end


@numba.njit(**_OPTIONS)
def _band_block_kind(low, high, l1):
    # 0: no cell captures; 1: every cell captures all; 2: some fraction
    if low >= l1 + 1.5:
        return 0
    if high <= l1 - 0.5:
        return 1
    return 2


@numba.njit(**_FAST)
def _band_start(nodes, level, low, high, l1, w):
    # the capture at the band's first plate, which the cavity has reached
    rows, cols = w.shape
    nb = low.shape[1]
    x, lv, wf = nodes.reshape(-1), level.reshape(-1), w.reshape(-1)
    lw, hg = low.reshape(-1), high.reshape(-1)
    for i in range(rows):
        _band_kept_by_block(
            x, (i + 1) * (cols + 2) + 1, 0, cols, lv, i * cols, lw, hg, i * nb,
            l1, wf, i * cols,
        )  # fmt: skip


@numba.njit(**_OPTIONS)
def _band_blocks(level):
    """The lowest and highest level of each block of columns of each row."""
    rows, cols = level.shape
    n = (cols + _BAND_BLOCK - 1) // _BAND_BLOCK
    low = np.full((rows, n), np.inf)
    high = np.full((rows, n), -np.inf)
    for i in range(rows):
        for j in range(cols):
            k = j // _BAND_BLOCK
            low[i, k] = min(low[i, k], level[i, j])
            high[i, k] = max(high[i, k], level[i, j])
    return low, high


@numba.njit(**_FAST)
def _band_open(nodes, r0, r1):
    """Cavity rows ``[r0, r1)`` of the padded ``nodes``, padded by two
    columns each side, and their live columns."""
    cols = nodes.shape[1] - 2
    n = r1 - r0
    u = np.zeros((n, cols + 4))
    lo = np.full(n, cols, dtype=np.int64)
    hi = np.zeros(n, dtype=np.int64)
    for k in range(n):
        for j in range(cols):
            x = nodes[r0 + k + 1, j + 1]
            u[k, j + 2] = x
            if x != 0.0:
                lo[k] = min(lo[k], j)
                hi[k] = max(hi[k], j + 1)
    return u, lo, hi


@numba.njit(**_FAST)
def _band_pass(
    u, lo, hi, r0, o0, o1, base, levels, level, low, high,
    v_plate, v_row, v_col, v_t, order, w, lost_rows,
    ring, old_lo, old_hi, made, next_void, out, junk,
):  # fmt: skip
    """One sweep of ``levels`` plates up from plate ``base`` over a strip of rows.

    ``u`` (padded by two columns each side, live on ``[lo, hi)``) holds the
    cavity of the rows ``[r0, r0 + n)`` of the window at plate ``base``; the
    strip is climbed as if the window ended at its first and last rows. A row
    ``levels`` rows or more from an end that is not the window's is climbed
    as in the whole window: only the strip's own rows ``[o0, o1)`` write what
    they capture (into ``w``) and what leaves the window (into
    ``lost_rows``). ``ring[g, slot]`` holds a row of plate ``base + g``
    stepped along itself (:func:`_band_shares`), live on
    ``[old_lo, old_hi)``; ``ring[g, _SLOTS]`` stays zero. ``out`` (one row)
    holds a row between plates, ``junk`` (one row) what rows that are not
    the strip's own capture.
    """
    rows, cols = level.shape
    n = u.shape[0]
    n_void = v_plate.size
    # flat, so that the loops below take offsets, not views (see above)
    width = ring.shape[2]
    uf, hf, of = u.reshape(-1), ring.reshape(-1), out.reshape(-1)
    wf, jf, lf = w.reshape(-1), junk.reshape(-1), level.reshape(-1)
    lw, hg = low.reshape(-1), high.reshape(-1)
    nb = low.shape[1]
    pitch = cols + 4
    for g in range(levels + 1):
        made[g] = 0
        k = 0
        while k < n_void and v_plate[order[k]] < base + g:
            k += 1
        next_void[g] = k
    while made[levels] < n:
        r = made[0]
        if r < n:
            gr = r0 + r
            slot = r % _SLOTS
            lost = _band_shares(
                uf, r * pitch, cols, gr, rows, lo[r], hi[r],
                hf, slot * width, old_lo[0, slot], old_hi[0, slot],
            )  # fmt: skip
            if o0 <= gr < o1:
                lost_rows[gr] += lost
            if lo[r] < hi[r]:
                old_lo[0, slot] = lo[r]
                old_hi[0, slot] = hi[r] + 2
                _band_zero(uf, r * pitch + lo[r] + 2, r * pitch + hi[r] + 2)
            else:
                old_lo[0, slot] = cols + 2
                old_hi[0, slot] = 0
            made[0] = r + 1
        for g in range(1, levels + 1):
            i = made[g]
            if i >= n or made[g - 1] < min(i + 2, n):
                continue
            gi = r0 + i
            own = o0 <= gi < o1
            p = g - 1
            plate = base + g
            sm = i % _SLOTS
            # the three rows below reach columns [first - 1, last - 1)
            first = old_lo[p, sm]
            last = old_hi[p, sm]
            sd = _SLOTS
            if i > 0:
                sd = (i - 1) % _SLOTS
                first = min(first, old_lo[p, sd])
                last = max(last, old_hi[p, sd])
            su = _SLOTS
            if i + 1 < n:
                su = (i + 1) % _SLOTS
                first = min(first, old_lo[p, su])
                last = max(last, old_hi[p, su])
            top = g == levels
            # column j of the row at x[x0 + j], its shares at h0 + j + 1
            x = uf if top else of
            x0 = i * pitch + 2 if top else 2
            wt = wf if own else jf
            w0 = gi * cols if own else 0
            a = cols
            b = 0
            if first < last:
                a = max(first - 1, 0)
                b = min(last - 1, cols)
                h0 = (p * (_SLOTS + 1)) * width + a + 1
                _band_gather(
                    x, x0 + a, hf, h0 + sm * width, h0 + sd * width,
                    h0 + su * width, b - a,
                )  # fmt: skip
                _band_kept_by_block(
                    x, x0, a, b, lf, gi * cols, lw, hg, gi * nb, float(plate),
                    wt, w0,
                )  # fmt: skip
            # voids opened in this plate, on this row
            v = next_void[g]
            if plate % 2 == 0:
                while v < n_void and v_plate[order[v]] == plate:
                    o = order[v]
                    if v_row[o] > gi:
                        break
                    if v_row[o] == gi:
                        j = v_col[o]
                        # a void is in this plate's cell, which keeps its
                        # share of it
                        kept = _band_kept(float(plate), level[gi, j])
                        wt[w0 + j] += kept * v_t[o]
                        if kept < 1.0:
                            # beyond the made columns the row holds zero
                            a = min(a, j)
                            b = max(b, j + 1)
                            x[x0 + j] += (1.0 - kept) * v_t[o]
                    v += 1
                next_void[g] = v
            # the live columns of the row now
            j0 = a
            while j0 < b and x[x0 + j0] == 0.0:
                j0 += 1
            j1 = b
            while j1 > j0 and x[x0 + j1 - 1] == 0.0:
                j1 -= 1
            if j0 >= j1:
                j0 = cols
                j1 = 0
            if top:
                lo[i] = j0
                hi[i] = j1
            else:
                slot = i % _SLOTS
                lost = _band_shares(
                    of, 0, cols, gi, rows, j0, j1, hf,
                    (g * (_SLOTS + 1) + slot) * width,
                    old_lo[g, slot], old_hi[g, slot],
                )  # fmt: skip
                if own:
                    lost_rows[gi] += lost
                if j0 < j1:
                    old_lo[g, slot] = j0
                    old_hi[g, slot] = j1 + 2
                else:
                    old_lo[g, slot] = cols + 2
                    old_hi[g, slot] = 0
                _band_zero(of, a + 2, b + 2)
            made[g] = i + 1


def _band_threads():
    try:
        n = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        n = os.cpu_count() or 1
    return max(min(n, _BAND_MAX_STRIPS), 1)


_pool = None
_pool_lock = threading.Lock()


def _band_pool():
    """The threads that climb the band's strips, started on first use."""
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = concurrent.futures.ThreadPoolExecutor(
                max_workers=_band_threads() - 1,
                thread_name_prefix="landlab_subsidence-band",
            )
        return _pool


def continuum_band(
    nodes, start, summit, level,
    v_plate, v_row, v_col, v_t, w,
):  # fmt: skip
    """The ``"continuum"`` rule's climb of the relief band, one plate a step.

    ``nodes`` (padded, ``(R+2, C+2)``) holds the cavity that has reached
    node plate ``start``, before that plate's capture; the capture there
    and, for each plate up to ``summit``, one
    :func:`~landlab_subsidence.engine.lattice.continuum_step` with the
    capture that follows it. ``v_*``: the voids of the plates in
    ``(start, summit]``, sorted by plate, placed when their plate is reached
    (the cell there keeping its share). Returns the
    cavity that left the window; the numbers are those of the numpy march.

    As :func:`climb`, up to ``_BAND_PLATES`` plates are climbed in one sweep
    down the rows (a row of a plate is made as soon as the three rows below
    it exist), over only the columns that hold cavity. A large window is cut
    into strips of rows, one a thread, each climbed with a margin of
    ``_BAND_PLATES`` rows of its neighbours' cavity (copied between sweeps);
    every number, what left the window included (summed by row), is the
    same whatever the number of strips.
    """
    rows, cols = w.shape
    if rows == 0 or cols == 0:
        return 0.0
    low, high = _band_blocks(level)
    _band_start(nodes, level, low, high, float(start), w)
    steps = summit - start
    if steps <= 0:
        return 0.0
    group = min(_BAND_PLATES, steps)
    # the voids of even plates, in order of plate and then row
    order = np.argsort(v_plate * (rows + 1) + v_row, kind="mergesort")
    strips = 1
    if rows * cols * steps >= _BAND_MIN_WORK:
        strips = max(min(_band_threads(), rows // (4 * group)), 1)
    # strip k owns rows [cut[k], cut[k + 1]) and holds `group` more each side
    cut = [k * rows // strips for k in range(strips + 1)]
    # rows of a length that is no multiple of 4 KiB apart, lest they share
    # cache sets and store buffers
    width = cols + 4
    width += (152 - width) % 512
    lost_rows = np.zeros(rows)
    parts = []
    for k in range(strips):
        o0, o1 = cut[k], cut[k + 1]
        r0, r1 = max(o0 - group, 0), min(o1 + group, rows)
        u, lo, hi = _band_open(nodes, r0, r1)
        parts.append((u, lo, hi, r0, r1, o0, o1, [
            np.zeros((group, _SLOTS + 1, width)),
            # each slot's live range, empty at first
            np.full((group, _SLOTS), cols + 2, dtype=np.int64),
            np.zeros((group, _SLOTS), dtype=np.int64),
            np.zeros(group + 1, dtype=np.int64),
            np.zeros(group + 1, dtype=np.int64),
            np.zeros((1, cols + 4)),
            np.zeros((1, cols)),
        ]))  # fmt: skip
    pool = _band_pool() if strips > 1 else None
    done = 0
    while done < steps:
        levels = min(group, steps - done)
        base = start + done  # the plate of the sweep's cavity u
        calls = [
            (
                u, lo, hi, r0, o0, o1, base, levels, level, low, high,
                v_plate, v_row, v_col, v_t, order, w, lost_rows,
                *state,
            )
            for u, lo, hi, r0, r1, o0, o1, state in parts
        ]  # fmt: skip
        futures = [pool.submit(_band_pass, *call) for call in calls[1:]]
        _band_pass(*calls[0])
        for future in futures:
            future.result()
        # each strip's margins from its neighbours' own rows
        for k in range(strips - 1):
            u, lo, hi, r0, r1, _, o1, _ = parts[k]
            un, lon, hin, rn0, _, on0, _, _ = parts[k + 1]
            # rows [on0, r1) of strip k from strip k + 1; [rn0, o1) the other way
            for dst, src in ((u, un), (lo, lon), (hi, hin)):
                dst[on0 - r0 : r1 - r0] = src[on0 - rn0 : r1 - rn0]
            for dst, src in ((un, u), (lon, lo), (hin, hi)):
                dst[: o1 - rn0] = src[rn0 - r0 : o1 - r0]
        done += levels
    for u, _, _, r0, _, o0, o1, _ in parts:
        nodes[o0 + 1 : o1 + 1, 1 : cols + 1] = u[o0 - r0 : o1 - r0, 2 : cols + 2]
    return float(lost_rows.sum())


@numba.njit(**_OPTIONS)
def _thomas_factors(n):
    """Factors of ``[1/8, 3/4, 1/8]`` (zero beyond the ends) for the Thomas
    algorithm: the upper factors and the reciprocal pivots."""
    upper = np.empty(n)
    pivot = np.empty(n)
    m = 0.75
    for i in range(n):
        if i > 0:
            m = 0.75 - 0.125 * upper[i - 1]
        pivot[i] = 1.0 / m
        upper[i] = 0.125 / m
    return upper, pivot


@numba.njit(**_OPTIONS)
def compact_gradient(w, kappa, ux, uy):
    """``kappa`` times the central difference of ``[1/8, 3/4, 1/8]**-1 w``
    along x into ``ux`` and along y into ``uy`` (beyond the window ``w`` and
    the solution are nil): what
    :func:`~landlab_subsidence.engine.lattice.gradient_displacement` gives.

    The tridiagonal solves run as the Thomas algorithm: along x row by row,
    along y over whole rows at a time (in memory order).
    """
    rows, cols = w.shape
    s = np.empty(cols)
    if cols > 1:
        upper, pivot = _thomas_factors(cols)
        for i in range(rows):
            s[0] = w[i, 0] * pivot[0]
            for j in range(1, cols):
                s[j] = (w[i, j] - 0.125 * s[j - 1]) * pivot[j]
            for j in range(cols - 2, -1, -1):
                s[j] -= upper[j] * s[j + 1]
            ux[i, 0] = kappa * s[1]
            for j in range(1, cols - 1):
                ux[i, j] = kappa * (s[j + 1] - s[j - 1])
            ux[i, cols - 1] = -kappa * s[cols - 2]
    else:
        ux[:, :] = 0.0
    if rows > 1:
        upper, pivot = _thomas_factors(rows)
        t = np.empty((rows, cols))
        for j in range(cols):
            t[0, j] = w[0, j] * pivot[0]
        for i in range(1, rows):
            for j in range(cols):
                t[i, j] = (w[i, j] - 0.125 * t[i - 1, j]) * pivot[i]
        for i in range(rows - 2, -1, -1):
            for j in range(cols):
                t[i, j] -= upper[i] * t[i + 1, j]
        for j in range(cols):
            uy[0, j] = kappa * t[1, j]
            uy[rows - 1, j] = -kappa * t[rows - 2, j]
        for i in range(1, rows - 1):
            for j in range(cols):
                uy[i, j] = kappa * (t[i + 1, j] - t[i - 1, j])
    else:
        uy[:, :] = 0.0


@numba.njit(**_FAST)
def _local_parts(u, ub, ground, gb, n, z0, z1, inv, per_side, p0, p1, p2, pb):
    # n cells from u[ub] (their ground from ground[gb]): each cell's
    # [s, c, s] x [s, c, s] as p0 = c c u, p1 = c s u, p2 = s s u, from p[pb]
    ub, gb, pb = np.uint64(ub), np.uint64(gb), np.uint64(pb)
    for k in range(np.uint64(n)):
        d0 = max(ground[gb + k] - z0, 0.0)
        d1 = max(ground[gb + k] - z1, 0.0)
        side = per_side * min((0.5 * (d0 * d0 - d1 * d1)) * inv, 1.0)
        keep = 1.0 - 2.0 * side
        x = u[ub + k]
        p0[pb + k] = keep * keep * x
        p1[pb + k] = keep * side * x
        p2[pb + k] = side * side * x


@numba.njit(**_FAST)
def _local_parts_captured(u, ub, ground, gb, n, z0, z1, inv, per_side, p0, p1, p2,
                          pb, plate, level, w, own):  # fmt: skip
    # as _local_parts, each cell first keeping what the "continuum" rule's
    # capture at `plate` gives its level (into w where the row is `own`):
    # the local climb's capture then step, without writing u
    for k in range(n):
        x = u[ub + k]
        t = plate + 1.0 - level[gb + k]
        if t > -0.5:
            c = _band_kept(plate, level[gb + k]) * x
            x -= c
            if own:
                w[gb + k] += c
        d0 = max(ground[gb + k] - z0, 0.0)
        d1 = max(ground[gb + k] - z1, 0.0)
        side = per_side * min((0.5 * (d0 * d0 - d1 * d1)) * inv, 1.0)
        keep = 1.0 - 2.0 * side
        p0[pb + k] = keep * keep * x
        p1[pb + k] = keep * side * x
        p2[pb + k] = side * side * x


@numba.njit(**_FAST)
def _local_sums(p0, p1, p2, pb, row0, rows_s, rb, n):
    # the parts summed along the row: row0 stays in it, rows_s goes to each
    # neighbouring row; n columns from the one left of p[pb]
    left, mid, right = np.uint64(pb - 1), np.uint64(pb), np.uint64(pb + 1)
    rb = np.uint64(rb)
    for k in range(np.uint64(n)):
        row0[rb + k] = p0[mid + k] + (p1[left + k] + p1[right + k])
        rows_s[rb + k] = p1[mid + k] + (p2[left + k] + p2[right + k])


@numba.njit(**_FAST)
def _local_gather(u, ub, row0, mb, rows_s, db, ab, n):
    ub, mb, db, ab = np.uint64(ub), np.uint64(mb), np.uint64(db), np.uint64(ab)
    for k in range(np.uint64(n)):
        u[ub + k] = row0[mb + k] + (rows_s[db + k] + rows_s[ab + k])


@numba.njit(**_FAST)
def _local_clear(x, a, n):
    a = np.uint64(a)
    for k in range(np.uint64(n)):
        x[a + k] = 0.0


@numba.njit(**_OPTIONS)
def local_capture(nodes, w, level, plate, r_lo, r_hi, c_lo, c_hi):
    """The ``"continuum"`` rule's capture at ``plate`` over the box (padded
    rows ``r_lo..r_hi``, columns ``c_lo..c_hi``), as the climb's
    (:func:`~landlab_subsidence.engine.migration.local_climb`)."""
    for i in range(r_lo, r_hi + 1):
        for j in range(c_lo, c_hi + 1):
            t = plate + 1.0 - level[i - 1, j - 1]
            if t > -0.5:
                x = _band_kept(plate, level[i - 1, j - 1]) * nodes[i, j]
                w[i - 1, j - 1] += x
                nodes[i, j] -= x


@numba.njit(**_OPTIONS)
def local_rows(
    src, dst, i0, i1, r_lo, r_hi, c_lo, c_hi, ground, z0, z1, top, per_side,
    p0, p1, p2, row0, rows_s, plate, level, w, capture,
):  # fmt: skip
    """Rows ``i0`` to ``i1 - 1`` (padded) of one step of the local climb
    (:func:`~landlab_subsidence.engine.migration.local_climb`),
    from ``src`` into ``dst``: the cavity of the box (source rows ``r_lo..r_hi``,
    columns ``c_lo..c_hi``) stepped, with the same arithmetic, after (with
    ``capture``) the ``"continuum"`` rule's capture at ``plate``, which goes
    into ``w`` for the source rows ``i0..i1 - 1`` only. Returns what its
    rows sent beyond the window."""
    rows, cols = ground.shape
    u, out = src.reshape(-1), dst.reshape(-1)
    g, lv, wf = ground.reshape(-1), level.reshape(-1), w.reshape(-1)
    inv = _local_inverse(z0, z1, top)
    lost = 0.0
    for i in range(i0 - 2, i1):
        lost += _local_row(u, out, rows, cols, i, i0, i1, r_lo, r_hi, c_lo, c_hi,
                           g, z0, z1, inv, per_side, p0, p1, p2, row0, rows_s,
                           plate, lv, wf, capture)  # fmt: skip
    return lost


#: Steps of the local climb :func:`local_sweep` takes in one sweep down the rows.
LOCAL_FUSED = 4


@numba.njit(**_OPTIONS)
def local_sweep(
    nodes, n_steps, step, plate, r_lo, r_hi, c_lo, c_hi, ground, level, w,
    elevation, top, p0, p1, p2, row0, rows_s, lost,
):  # fmt: skip
    """``n_steps`` steps of ``step`` plates of the local climb from
    ``plate`` (no void placed between them), in one sweep down the rows, in
    place: step ``k`` (from ``elevation[k step]`` to ``elevation[(k + 1)
    step]``) makes its row ``i - k`` as soon as step ``k - 1`` has made row
    ``i - k + 1``, so each row is read from memory once for all the steps.
    In the band (``step`` 1) each step first takes the ``"continuum"``
    rule's capture at its plate into ``w``. Each step is
    :func:`local_rows`'s arithmetic, in the same order for every cell, on
    the box grown by a cell a step: the numbers are those of ``n_steps``
    calls of it, bit for bit. ``p0``..``rows_s`` hold a row of buffers a
    step. Returns ``lost`` plus what each step sent beyond the window,
    added step by step as those calls would."""
    rows = ground.shape[0]
    gone = _sweep(nodes.reshape(-1), 0, 0, rows + 2, n_steps, step, plate, r_lo,
                  r_hi, c_lo, c_hi, ground, level, w, elevation, top, p0, p1, p2,
                  row0, rows_s)  # fmt: skip
    for k in range(n_steps):
        lost += gone[k]
    return lost


@numba.njit(**_OPTIONS)
def local_sweep_rows(
    src, work, dst, a, b, n_steps, step, plate, r_lo, r_hi, c_lo, c_hi, ground,
    level, w, elevation, top, p0, p1, p2, row0, rows_s,
):  # fmt: skip
    """Rows ``a`` to ``b - 1`` (padded) of :func:`local_sweep`'s result, from
    ``src`` into ``dst`` (the same numbers), so that strips of rows can be
    swept at once: ``src``'s rows the steps need (``n_steps`` more on each
    side) are copied into ``work`` (at least ``b - a + 2 n_steps`` rows),
    each step makes there the rows the next needs, and the last step's rows
    ``a..b - 1`` go to ``dst``; only the capture of source rows ``a..b - 1``
    goes into ``w``. Returns what each step sent beyond the window from
    rows ``a..b - 1``."""
    rows, cols = ground.shape
    lo = max(a - n_steps, 0)
    hi = min(b + n_steps, rows + 2)
    for r in range(lo, hi):
        for c in range(cols + 2):
            work[r - lo, c] = src[r, c]
    gone = _sweep(work.reshape(-1), lo, a, b, n_steps, step, plate, r_lo, r_hi,
                  c_lo, c_hi, ground, level, w, elevation, top, p0, p1, p2, row0,
                  rows_s)  # fmt: skip
    for r in range(a, b):
        for c in range(cols + 2):
            dst[r, c] = work[r - lo, c]
    return gone


@numba.njit(**_OPTIONS)
def _sweep(
    u, shift, a, b, n_steps, step, plate, r_lo, r_hi, c_lo, c_hi, ground, level,
    w, elevation, top, p0, p1, p2, row0, rows_s,
):  # fmt: skip
    # local_sweep's steps on the padded rows of u from `shift` on, each step
    # making the rows a..b - 1 and those the steps after it need from them
    # (not fastmath: what leaves the window adds up row by row, as in
    # local_rows)
    rows, cols = ground.shape
    g = ground.reshape(-1)
    lv = level.reshape(-1)
    wf = w.reshape(-1)
    gone = np.zeros(n_steps)
    box = np.empty((n_steps, 6), dtype=np.int64)
    inv = np.empty(n_steps)
    for k in range(n_steps):
        box[k, 0] = max(r_lo - k, 1)
        box[k, 1] = min(r_hi + k, rows)
        box[k, 2] = max(c_lo - k, 1)
        box[k, 3] = min(c_hi + k, cols)
        # step k makes the rows the steps after it need, within its reach
        box[k, 4] = max(a - (n_steps - 1 - k), box[k, 0] - 1)
        box[k, 5] = min(b + (n_steps - 1 - k), box[k, 1] + 2)
        inv[k] = _local_inverse(elevation[k * step], elevation[(k + 1) * step], top)
    for i in range(box[0, 4] - 2, box[n_steps - 1, 5] + n_steps - 1):
        for k in range(n_steps):
            j = i - k
            if j < box[k, 4] - 2 or j >= box[k, 5]:
                continue
            here = plate + k * step
            gone[k] += _local_row(u, u, rows, cols, j, box[k, 4], box[k, 5],
                                  box[k, 0], box[k, 1], box[k, 2], box[k, 3], g,
                                  elevation[k * step], elevation[(k + 1) * step],
                                  inv[k], 0.125 * step, p0[k], p1[k], p2[k],
                                  row0[k], rows_s[k], here, lv, wf, step == 1,
                                  shift, a, b)  # fmt: skip
    return gone


@numba.njit(**_FAST)
def _local_inverse(z0, z1, top):
    # 1 / the lattice's spread from z0 to z1 (Medium.spread_ratio's)
    span = (top - 0.5 * (z0 + z1)) * (z1 - z0)
    return 1.0 / span if span > 0.0 else 0.0


@numba.njit(inline="always", **_FAST)
def _local_row(
    u, out, rows, cols, i, i0, i1, r_lo, r_hi, c_lo, c_hi, g, z0, z1, inv,
    per_side, p0, p1, p2, row0, rows_s, plate, lv, wf, capture, shift=0,
    own_lo=-1, own_hi=-1,
):  # fmt: skip
    # one row of local_rows' sweep (flat arrays of the padded cavity u and
    # out, of the window's ground g, levels lv and capture wf): the parts of
    # source row i + 1 into the row slots (its capture into wf if it is one
    # of rows i0..i1 - 1), then (from i0 on) output row i from the slots of
    # rows i - 1, i and i + 1; returns what row i sent beyond the window.
    # u and out may hold the padded rows from `shift` on only; what leaves
    # the window counts only from rows own_lo..own_hi - 1 (all by default)
    pw = cols + 2
    if own_hi < 0:
        own_lo, own_hi = 0, rows + 2
    own = own_lo <= i < own_hi
    width = cols + 4
    n_src = c_hi - c_lo + 1
    n_out = n_src + 2
    lost = 0.0
    s = i + 1
    k = s % 3
    if r_lo <= s <= r_hi:
        gb = (s - 1) * cols + c_lo - 1
        if capture:
            mine = i0 <= s < i1 and own_lo <= s < own_hi
            _local_parts_captured(u, (s - shift) * pw + c_lo, g, gb, n_src, z0, z1,
                                  inv, per_side, p0, p1, p2, c_lo + 1, plate, lv,
                                  wf, mine)  # fmt: skip
        else:
            _local_parts(u, (s - shift) * pw + c_lo, g, gb, n_src, z0, z1, inv,
                         per_side, p0, p1, p2, c_lo + 1)  # fmt: skip
        _local_sums(p0, p1, p2, c_lo, row0, rows_s, k * width + c_lo - 1,
                    n_out)  # fmt: skip
    else:
        _local_clear(row0, k * width + c_lo - 1, n_out)
        _local_clear(rows_s, k * width + c_lo - 1, n_out)
    if i < i0:
        return lost
    m = (i % 3) * width
    d = ((i - 1) % 3) * width
    a = k * width
    if i == 0 or i == rows + 1:
        if own:
            for j in range(c_lo - 1, c_hi + 2):
                lost += row0[m + j] + (rows_s[d + j] + rows_s[a + j])
        return lost
    at = (i - shift) * pw
    _local_gather(out, at + c_lo - 1, row0, m + c_lo - 1, rows_s,
                  d + c_lo - 1, a + c_lo - 1, n_out)  # fmt: skip
    for j in (c_lo - 1, c_hi + 1):
        if j == 0 or j == cols + 1:
            if own:
                lost += out[at + j]
            out[at + j] = 0.0
    return lost
