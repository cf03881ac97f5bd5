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

import numba
import numpy as np

__all__ = [
    "climb",
    "continuum_band",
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
    v_free,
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
    cells have captured. A void with ``v_free`` set came down from the
    corner-centred plate above and is not captured in the plate it is
    placed in. ``lowest``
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
        m = 0.0 if v_free[v] else _caught(start, node_plate[i, j])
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
                            m = (
                                0.0
                                if v_free[v]
                                else _caught(plate, node_plate[r - 1, j])
                            )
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


@numba.njit(**_FAST)
def _shares(u, level, l0, r, lo, hi, k0, k1, k2):
    # the shares each live cell of row r keeps and sends (continuum_step);
    # returns what goes beyond the window's edges
    rows, cols = u.shape
    for j in range(lo, hi):
        phi = min(max(level[r, j] - l0, 0.0), 1.0)
        s = 0.125 * phi
        keep = 1.0 - 2.0 * s
        x = u[r, j]
        k0[j + 1] = keep * keep * x
        k1[j + 1] = s * keep * x
        k2[j + 1] = s * s * x
    lost = 0.0
    top = r == 0
    bottom = r == rows - 1
    if top or bottom:
        edge = 0.0
        for j in range(lo, hi):
            edge += k1[j + 1] + 2.0 * k2[j + 1]
        lost += edge * ((1.0 if top else 0.0) + (1.0 if bottom else 0.0))
    # a corner target beyond both edges is counted once
    both = (1.0 if top else 0.0) + (1.0 if bottom else 0.0)
    if lo == 0:
        lost += k1[1] + 2.0 * k2[1] - k2[1] * both
    if hi == cols:
        lost += k1[cols] + 2.0 * k2[cols] - k2[cols] * both
    return lost


@numba.njit(**_FAST)
def continuum_band(
    nodes, start, summit, level, kappa,
    v_plate, v_row, v_col, v_t, v_free, w, ux, uy,
):  # fmt: skip
    """The ``"continuum"`` rule's climb of the relief band, one plate a step.

    ``nodes`` (padded, ``(R+2, C+2)``) holds the cavity at node plate
    ``start``; each plate up to ``summit`` is one
    :func:`~landlab_subsidence.engine.lattice.continuum_step` with the
    capture that follows it. ``v_*``: the voids of the plates in
    ``(start, summit]``, sorted by plate, placed when their plate is reached
    (captured there if not free and at or above ground). The rows are swept
    once per plate with three rows of shares in cache, and only over the
    columns that hold cavity. Returns the cavity that left the window; the
    numbers are those of the numpy march.
    """
    rows, cols = w.shape
    u = np.empty((rows, cols))
    lo = np.full(rows, cols, dtype=np.int64)
    hi = np.zeros(rows, dtype=np.int64)
    for i in range(rows):
        for j in range(cols):
            x = nodes[i + 1, j + 1]
            u[i, j] = x
            if x != 0.0:
                lo[i] = min(lo[i], j)
                hi[i] = max(hi[i], j + 1)
    new_lo = np.empty(rows, dtype=np.int64)
    new_hi = np.empty(rows, dtype=np.int64)
    # shares of three consecutive rows (ring buffers), padded by a column
    k0 = np.zeros((3, cols + 2))
    k1 = np.zeros((3, cols + 2))
    k2 = np.zeros((3, cols + 2))
    written_lo = np.zeros(3, dtype=np.int64)
    written_hi = np.zeros(3, dtype=np.int64)
    zero = np.zeros(cols + 2)
    value = np.zeros(cols)
    scale = 8.0 * kappa
    lost = 0.0
    v = 0
    plate = start
    while plate < summit:
        l0 = float(plate)
        l1 = l0 + 1.0
        for slot in range(3):
            _clear(k0[slot], k1[slot], k2[slot], written_lo[slot], written_hi[slot])
            written_lo[slot] = 0
            written_hi[slot] = 0
        if lo[0] < hi[0]:
            lost += _shares(u, level, l0, 0, lo[0], hi[0], k0[0], k1[0], k2[0])
            written_lo[0] = lo[0]
            written_hi[0] = hi[0]
        for i in range(rows):
            # the shares of row i + 1, from its cavity before this plate
            if i + 1 < rows:
                slot = (i + 1) % 3
                _clear(
                    k0[slot], k1[slot], k2[slot], written_lo[slot], written_hi[slot]
                )
                written_lo[slot] = 0
                written_hi[slot] = 0
                if lo[i + 1] < hi[i + 1]:
                    lost += _shares(
                        u, level, l0, i + 1, lo[i + 1], hi[i + 1],
                        k0[slot], k1[slot], k2[slot],
                    )  # fmt: skip
                    written_lo[slot] = lo[i + 1]
                    written_hi[slot] = hi[i + 1]
            # the columns row i can receive cavity in
            first = lo[i]
            last = hi[i]
            if i > 0:
                first = min(first, lo[i - 1])
                last = max(last, hi[i - 1])
            if i + 1 < rows:
                first = min(first, lo[i + 1])
                last = max(last, hi[i + 1])
            new_lo[i] = cols
            new_hi[i] = 0
            if first >= last:
                continue
            first = max(first - 1, 0)
            last = min(last + 1, cols)
            mid0 = k0[i % 3]
            mid1 = k1[i % 3]
            down1 = k1[(i - 1) % 3] if i > 0 else zero
            down2 = k2[(i - 1) % 3] if i > 0 else zero
            up1 = k1[(i + 1) % 3] if i + 1 < rows else zero
            up2 = k2[(i + 1) % 3] if i + 1 < rows else zero
            for j in range(first, last):
                c = j + 1
                value[j] = (
                    mid0[c]
                    + (mid1[c - 1] + mid1[c + 1])
                    + (down1[c] + up1[c])
                    + ((down2[c - 1] + down2[c + 1]) + (up2[c - 1] + up2[c + 1]))
                )
            for j in range(first, last):
                x = value[j]
                if level[i, j] <= l1:
                    c = j + 1
                    plus_x = mid1[c + 1] + down2[c + 1] + up2[c + 1]
                    minus_x = mid1[c - 1] + down2[c - 1] + up2[c - 1]
                    plus_y = up1[c] + up2[c - 1] + up2[c + 1]
                    minus_y = down1[c] + down2[c - 1] + down2[c + 1]
                    w[i, j] += x
                    ux[i, j] += scale * (plus_x - minus_x)
                    uy[i, j] += scale * (plus_y - minus_y)
                    x = 0.0
                u[i, j] = x
            # the live columns of the row now
            j0 = first
            while j0 < last and u[i, j0] == 0.0:
                j0 += 1
            j1 = last
            while j1 > j0 and u[i, j1 - 1] == 0.0:
                j1 -= 1
            if j0 < j1:
                new_lo[i] = j0
                new_hi[i] = j1
        for i in range(rows):
            lo[i] = new_lo[i]
            hi[i] = new_hi[i]
        plate += 1
        if plate % 2 == 0:
            while v < v_plate.size and v_plate[v] <= plate:
                if v_plate[v] == plate:
                    i = v_row[v]
                    j = v_col[v]
                    if not v_free[v] and level[i, j] <= plate:
                        w[i, j] += v_t[v]
                    else:
                        u[i, j] += v_t[v]
                        lo[i] = min(lo[i], j)
                        hi[i] = max(hi[i], j + 1)
                v += 1
    for i in range(rows):
        for j in range(cols):
            nodes[i + 1, j + 1] = u[i, j]
    return lost


@numba.njit(**_OPTIONS)
def _clear(k0, k1, k2, lo, hi):
    for j in range(lo, hi):
        k0[j + 1] = 0.0
        k1[j + 1] = 0.0
        k2[j + 1] = 0.0
