"""Monte Carlo of Litwiniszyn's continuum stochastic medium, the real-ground reference.

Independent of the engine (nothing here imports ``landlab_subsidence``).

The process
-----------
A quantum of cavity starts at its void's node ``(x0, y0)`` at the void's roof
elevation ``z0`` and climbs. Its horizontal position is a Brownian motion in
the height ``z``: per unit of height climbed the variance grows by
``a**2 / (4 b)`` per axis (``a`` the node spacing, ``b`` the plate height,
the lattice's own spread, so that on flat ground both have the Gaussian
``n a**2 / 4`` per axis after ``n = depth / b`` plates). The quantum climbs
until it meets the land surface ``S(x, y)``, bilinear between the nodes;
beyond the grid the surface continues at the nearest edge node's elevation.
Where it meets the surface it is captured in the cell of the nearest node
(a quantum meeting the surface beyond the grid is counted as outside).
Subsidence at a node is the number of quanta captured there times the void
volume per quantum over ``a**2``: with ``N`` quanta per void node of
thickness ``t``, ``w = count * t / N``.

Knothe's medium (``tan_beta``) is local: in each small rise ``dz`` the
variance grows by ``d dz / (pi tan(beta)**2)`` per axis, ``d = S(X) - z``
the depth below the land surface directly over where the quantum is now
(Ito form: evaluated where it is, not along the rise). A void ``H`` below
flat ground spreads as Knothe's influence function of radius ``r = H /
tan(beta)`` (variance ``r**2 / (2 pi)`` per axis, :func:`knothe_flat`). Its
forward equation is ``dp/dz = Laplacian(D p)``, ``D = d / (2 pi
tan(beta)**2)``: under a uniform slope ``s`` ``D`` is linear in ``x``, so a
uniform void stays uniform (``p`` = 1) and its drift ``-grad D`` carries
the cavity downhill; the surface takes ``1 + s**2 / (2 pi tan(beta)**2)`` of
the void over the interior, a uniform lowering (the volume comes from the
grid's uphill edge). ``graded="top"`` is the former model, kept for
comparisons: ``d`` below the grid's highest node, the same on flat ground
(where it gives ``1 - s**2 / (2 pi tan(beta)**2)`` under a slope).

The numerics
------------
Uniform medium and ``graded="top"``:

* Below the lowest land surface of the whole surface nothing can be met, so
  the quantum jumps there in one exact Gaussian step.
* Above that it climbs in adaptive steps ``dz = clip(kappa * g, dz_min,
  dz_max)`` (defaults ``kappa = 1/2``, ``dz_min = b/100``, ``dz_max = 2 b``;
  the DEM measurements use ``1/4, b/100, b/10``) with ``g = S(X) - z`` its
  distance below the surface. Across a
  step the distance ``g`` of a Brownian path under a locally planar surface
  is itself a Brownian bridge with variance ``|grad S|**2 a**2 / (4 b)`` per
  unit height, so a path whose two ends lie below the surface has met it in
  between with probability ``exp(-2 g0 g1 / (v dz))`` (the Brownian-bridge
  crossing correction); one uniform draw decides, and such a quantum is
  captured at the start of the step (steps near the surface are short, so
  the position error is a small fraction of a cell). A quantum whose end of
  step lies above the surface is captured at the linearly interpolated
  crossing point. Step convergence, measured (research/measure.py): on flat
  ground and uniform slopes halving every step changes nothing beyond the
  counting noise; on the 10 m DEM in whole metres (kinked bilinear surface)
  halving (1/2, b/100, 2b) -> (1/4, b/200, b) moved the field by 0.56 % of its
  maximum (rms, noise removed) and (1/4, b/100, b/10) vs (1/2, b/100, b/10)
  by 0.31 %: the reference is not yet converged below ~0.3 % there.

Knothe's local medium (the rate depends on ``S(X)`` at every depth, so
there is no exact jump):

* The quantum steps from its void, ``dz = min(clip(kappa * g, dz_min,
  dz_max), g)`` with ``g = S(X) - z`` its depth below the surface over it
  (defaults ``kappa = 1/8``, ``dz_min = b/100``, ``dz_max`` unbounded): the
  steps scale with the depth, about ``log(H / (8 dz_min)) / 0.134 + 8``
  steps from ``H`` (55 from 200 m at ``b = 5 m``).
* Each step's variance is the rise-integral at fixed ``X``, ``((S(X) - z)
  dz - dz**2 / 2) / (pi tan(beta)**2)``, exact in ``z``; on flat ground the
  steps sum to Knothe's variance exactly, whatever their size. A step that
  would rise past the surface over ``X`` stops on it (``dz = g``); its end
  ``X1`` then lies below the surface (slope) and the climb goes on, or at
  or above it and the quantum is captured at the segment's crossing (on
  flat ground at ``X1``). A quantum within ``dz_min / 1000`` of the surface
  is captured where it is.
* The Brownian-bridge crossing correction, as above, with the distance's
  variance over the step ``|grad S|**2`` times the step's variance.
* Step convergence, measured (``benchmarks/continuum_steps.py``, 10**6
  quanta a run; rms change of the field between (kappa, dz_min) and both
  halved, both runs' counting noise removed, % of the maximum, against the
  smallest change the noise lets one see; and of 4 x 4 block means, where
  a smooth step error stands out of the noise):

  ===========================================  ===============  ===============
  case                                          field, floor     4 x 4 blocks
  ===========================================  ===============  ===============
  flat, point void 200 m, tan(beta) 1           0.14 / 0.22 %    0.00 / 0.11 %
  flat, 9 x 9 panel 200 m, tan(beta) 1          0.13 / 0.23 %    0.06 / 0.12 %
  slope 1, void 20 m below column 16, tan 2     0.30 / 1.39 %    0.00 / 0.70 %
  DEM_10m.asc, 200 m below the top, tan 1       0.23 / 0.50 %    0.00 / 0.26 %
  DEM_10m.asc, 300 m below the top, tan 1.5     0.00 / 0.54 %    0.00 / 0.28 %
  ===========================================  ===============  ===============

  for (1/8, b/100) -> (1/16, b/200), the defaults halved; (1/4, b/50) ->
  (1/8, b/100) is as small (at most 0.22 % against floors of 0.21 to
  1.43 %, blocks at most 0.04 %). Against Knothe's closed form on flat
  ground all three give 0.00 to 0.15 % (a single run's floor 0.15 %). The
  slope's interior mean lies within noise of ``1 + s**2 / (2 pi
  tan(beta)**2)`` at all three (-0.29, -0.08, -0.30 % +- 0.39 %, 2 se);
  the 10 m DEM's centre (7 x 7 nodes) moves -0.85 +- 0.99 % (2 se).
  With 4 x 10**6 quanta a run the 10 m DEM at 200 m gives 0.08 / 0.25 %
  (field) and 0.13 / 0.13 % (blocks): converged to about 0.1 % of the
  maximum.
  A run of 10**6 quanta from 200 m takes 3 to 8 s on two shared cores.

In both, each quantum draws from its own counter-based generator (splitmix64
keyed by the seed and the quantum's index), so results do not depend on the
number of threads.

The noise model
---------------
The ``N`` quanta of one void node fall multinomially over the cells, and the
void nodes are independent, so the count at a cell is a sum of independent
binomials: its variance is ``sum_s N p_sc (1 - p_sc) <= E[count]``, Poisson to
within the (small) ``p_sc``. The variance of ``w`` at a node is therefore at most
``w * t / N`` (:func:`noise_variance`). A systematic root-mean-square
difference between an exact field ``u`` and the Monte Carlo ``w`` is
``sqrt(max(mean((u - w)**2) - mean(noise_variance), 0))``
(:func:`systematic_rms`); between two runs of different seeds both runs'
noise is removed (:func:`systematic_rms_between`); the standard deviation
of the continuum over a region, likewise, is ``sqrt(var(w) -
mean(noise_variance))``.

Seed scatter, measured (``benchmarks/real_ground.py knothe``: the local
Knothe medium on the three DEMs at tan(beta) 1, 200 m and 1.5, 300 m below
the top, 10**6 quanta, seeds 7 and 8, % of the maximum): the two runs
differ by 1.8 to 2.3 % rms node by node (the counting noise itself), by
0.00 to 0.37 % with both runs' noise removed (the floor of that estimate,
about 0.5 %), and by -0.10 to -0.01 % in the mean over the panel's
interior (its central half each way); an engine's rms to the reference
moves by at most 0.09 % from one seed to the other.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = [
    "continuum_subsidence",
    "gaussian_flat",
    "knothe_flat",
    "noise_variance",
    "systematic_rms",
    "systematic_rms_between",
    "systematic_std",
]

_OPTIONS = {"cache": True, "nogil": True}


@numba.njit(cache=True, inline="always")
def _splitmix(state):
    state = (state + np.uint64(0x9E3779B97F4A7C15)) & np.uint64(0xFFFFFFFFFFFFFFFF)
    z = state
    z = ((z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)) & np.uint64(
        0xFFFFFFFFFFFFFFFF
    )
    z = ((z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)) & np.uint64(
        0xFFFFFFFFFFFFFFFF
    )
    z = z ^ (z >> np.uint64(31))
    return state, z


@numba.njit(cache=True, inline="always")
def _uniform(state):
    state, z = _splitmix(state)
    # 53 random bits in (0, 1)
    return state, ((z >> np.uint64(11)) + 0.5) * (1.0 / 9007199254740992.0)


@numba.njit(cache=True, inline="always")
def _normal_pair(state):
    state, u1 = _uniform(state)
    state, u2 = _uniform(state)
    r = math.sqrt(-2.0 * math.log(u1))
    return state, r * math.cos(2.0 * math.pi * u2), r * math.sin(2.0 * math.pi * u2)


@numba.njit(cache=True, inline="always")
def _first_quanta(src_n):
    """The index of each source's first quantum (and the total, last)."""
    first = np.zeros(src_n.size + 1, dtype=np.int64)
    for s in range(src_n.size):
        first[s + 1] = first[s] + src_n[s]
    return first


@numba.njit(cache=True, inline="always")
def _quantum_state(seed, q):
    """Quantum ``q``'s own generator state (splitmix64 keyed by the seed)."""
    state = np.uint64(seed) * np.uint64(0x100000001B3) + np.uint64(q)
    state, _ = _splitmix(state)
    return state


@numba.njit(cache=True, inline="always")
def _tally(counts, outside, c, x, y):
    """Count a quantum captured at ``(x, y)`` in the cell of the nearest node
    (or outside the grid), in chunk ``c``'s counts."""
    rows, cols = counts.shape[1], counts.shape[2]
    j = int(math.floor(x + 0.5))
    i = int(math.floor(y + 0.5))
    if 0 <= i < rows and 0 <= j < cols:
        counts[c, i, j] += 1
    else:
        outside[c] += 1


@numba.njit(cache=True, inline="always")
def _surface(z, x, y):
    """Bilinear land surface at (x, y) in node units, and its gradient."""
    rows, cols = z.shape
    xc = min(max(x, 0.0), cols - 1.0)
    yc = min(max(y, 0.0), rows - 1.0)
    j = min(int(xc), cols - 2)
    i = min(int(yc), rows - 2)
    fx = xc - j
    fy = yc - i
    z00 = z[i, j]
    z01 = z[i, j + 1]
    z10 = z[i + 1, j]
    z11 = z[i + 1, j + 1]
    s = (z00 * (1 - fx) + z01 * fx) * (1 - fy) + (z10 * (1 - fx) + z11 * fx) * fy
    gx = (z01 - z00) * (1 - fy) + (z11 - z10) * fy
    gy = (z10 - z00) * (1 - fx) + (z11 - z01) * fx
    # the surface is flat beyond the grid's edge
    if x != xc:
        gx = 0.0
    if y != yc:
        gy = 0.0
    return s, gx, gy


@numba.njit(cache=True, inline="always")
def _variance(z0, z1, spacing, cell_height, tan_beta, top):
    """Horizontal variance per axis, in node units squared, of a climb from
    ``z0`` to ``z1``: ``a**2 / (4 b)`` per unit height in a uniform medium;
    ``d / (pi tan(beta)**2)`` at a depth ``d`` below ``top`` in Knothe's."""
    if tan_beta <= 0.0:
        return (z1 - z0) / (4.0 * cell_height)
    d0 = max(top - z0, 0.0)
    d1 = max(top - z1, 0.0)
    return (d0 * d0 - d1 * d1) / (2.0 * math.pi * (tan_beta * spacing) ** 2)


@numba.njit(parallel=True, **_OPTIONS)
def _run(z, src_row, src_col, src_z, src_n, spacing, cell_height, seed,
         kappa, dz_min, dz_max, chunks, tan_beta, top):  # fmt: skip
    rows, cols = z.shape
    n_src = src_row.size
    first = _first_quanta(src_n)
    total = first[n_src]
    counts = np.zeros((chunks, rows, cols), dtype=np.int64)
    outside = np.zeros(chunks, dtype=np.int64)
    z_low = z.min()
    inv_a = 1.0 / spacing
    per_chunk = (total + chunks - 1) // chunks
    for c in numba.prange(chunks):
        lo = c * per_chunk
        hi = min(total, lo + per_chunk)
        s = 0
        # find the source of quantum lo
        while s < n_src and first[s + 1] <= lo:
            s += 1
        for q in range(lo, hi):
            while first[s + 1] <= q:
                s += 1
            state = _quantum_state(seed, q)
            x = float(src_col[s])
            y = float(src_row[s])
            zq = src_z[s]
            # exact jump to the lowest surface: nothing can be met below it
            if zq < z_low:
                state, n1, n2 = _normal_pair(state)
                var = _variance(zq, z_low, spacing, cell_height, tan_beta, top)
                sd = math.sqrt(var)
                x += sd * n1
                y += sd * n2
                zq = z_low
            captured = False
            while not captured:
                s0, gx, gy = _surface(z, x, y)
                g0 = s0 - zq
                if g0 <= 0.0:
                    break
                dz = min(max(kappa * g0, dz_min), dz_max)
                var = _variance(zq, zq + dz, spacing, cell_height, tan_beta, top)
                sd = math.sqrt(var)
                state, n1, n2 = _normal_pair(state)
                x1 = x + sd * n1
                y1 = y + sd * n2
                z1 = zq + dz
                s1, _, _ = _surface(z, x1, y1)
                g1 = s1 - z1
                if g1 <= 0.0:
                    f = g0 / (g0 - g1)
                    x = x + f * (x1 - x)
                    y = y + f * (y1 - y)
                    captured = True
                    break
                # Brownian-bridge crossing of the (locally planar) surface:
                # the distance's variance per unit height, in metres
                v = (gx * gx + gy * gy) * inv_a * inv_a * (var / dz) * spacing**2
                if v > 0.0:
                    p = math.exp(-2.0 * g0 * g1 / (v * dz))
                    state, u = _uniform(state)
                    if u < p:
                        captured = True
                        break
                x = x1
                y = y1
                zq = z1
            _tally(counts, outside, c, x, y)
    return counts.sum(axis=0), outside.sum()


@numba.njit(parallel=True, **_OPTIONS)
def _run_local(z, src_row, src_col, src_z, src_n, spacing, seed, kappa, dz_min,
               dz_max, chunks, tan_beta, g_end):  # fmt: skip
    """Knothe's local medium: the variance per unit height is ``d / (pi
    tan(beta)**2)``, ``d = S(X) - z`` the depth below the surface over the
    quantum, evaluated where it is (Ito), from its void to the surface."""
    rows, cols = z.shape
    n_src = src_row.size
    first = _first_quanta(src_n)
    total = first[n_src]
    counts = np.zeros((chunks, rows, cols), dtype=np.int64)
    outside = np.zeros(chunks, dtype=np.int64)
    # variance per axis, in node units squared, per (metre of depth x metre
    # of rise)
    rate = 1.0 / (math.pi * (tan_beta * spacing) ** 2)
    per_chunk = (total + chunks - 1) // chunks
    for c in numba.prange(chunks):
        lo = c * per_chunk
        hi = min(total, lo + per_chunk)
        s = 0
        while s < n_src and first[s + 1] <= lo:
            s += 1
        for q in range(lo, hi):
            while first[s + 1] <= q:
                s += 1
            state = _quantum_state(seed, q)
            x = float(src_col[s])
            y = float(src_row[s])
            zq = src_z[s]
            s0, gx, gy = _surface(z, x, y)
            while True:
                g0 = s0 - zq
                if g0 <= g_end:
                    break
                # the step scales with the depth below the surface; a step
                # that would rise past the surface over X stops on it
                dz = min(max(kappa * g0, dz_min), dz_max, g0)
                # rise-integrated variance at fixed X: exact in z
                var = rate * (g0 * dz - 0.5 * dz * dz)
                sd = math.sqrt(var)
                state, n1, n2 = _normal_pair(state)
                x1 = x + sd * n1
                y1 = y + sd * n2
                z1 = zq + dz
                s1, gx1, gy1 = _surface(z, x1, y1)
                g1 = s1 - z1
                if g1 <= 0.0:
                    # met the surface in the step: at the crossing of the
                    # segment (on flat ground g1 = 0, the step's end)
                    f = g0 / (g0 - g1)
                    x = x + f * (x1 - x)
                    y = y + f * (y1 - y)
                    break
                # Brownian-bridge crossing of the (locally planar) surface
                # by the distance g, whose variance over the step is
                # |grad S|**2 var (grad S per node, var in nodes squared)
                v = (gx * gx + gy * gy) * var
                if v > 0.0:
                    p = math.exp(-2.0 * g0 * g1 / v)
                    state, u = _uniform(state)
                    if u < p:
                        break
                x = x1
                y = y1
                zq = z1
                s0 = s1
                gx = gx1
                gy = gy1
            _tally(counts, outside, c, x, y)
    return counts.sum(axis=0), outside.sum()


def continuum_subsidence(
    surface,
    void,
    roof_elevation,
    cell_height,
    spacing=1.0,
    quanta=1_000_000,
    seed=0,
    kappa=None,
    dz_min=None,
    dz_max=None,
    threads=None,
    tan_beta=None,
    graded="local",
):
    """Expected subsidence of the continuum process, by Monte Carlo.

    Parameters
    ----------
    surface : ndarray (n_rows, n_cols)
        Land-surface elevation at nodes.
    void : ndarray (n_rows, n_cols)
        Void thickness at nodes.
    roof_elevation : float or ndarray
        Roof elevation of each void node.
    cell_height, spacing : float
        ``b`` and ``a``; with ``tan_beta``, ``cell_height`` sets only the
        default steps.
    quanta : int
        Total number of quanta, shared among the void nodes in proportion to
        thickness (at least one each).
    seed : int
        Seed of the quanta's generators.
    kappa, dz_min, dz_max : float, optional
        Adaptive step: ``dz = clip(kappa * g, dz_min, dz_max)``, ``g`` the
        depth below the surface over the quantum. Defaults: uniform medium
        and ``graded="top"`` ``kappa = 1/2``, ``dz_min = b / 100``,
        ``dz_max = 2 b``; Knothe's local medium ``kappa = 1/8``,
        ``dz_min = b / 100``, ``dz_max = inf`` (see the module's notes).
    threads : int, optional
        Threads the work is split for (the result does not depend on it).
    tan_beta : float, optional
        Knothe's medium instead of a uniform one: the variance per unit
        height ``d / (pi tan(beta)**2)`` per axis at a depth ``d``
        (Litwiniszyn's ``B(z)`` in proportion to ``z**2``), so that a void
        ``H`` below flat ground spreads with ``r**2 / (2 pi)``, ``r = H /
        tan(beta)``.
    graded : {"local", "top"}
        With ``tan_beta``, what ``d`` is measured from: ``"local"`` (the
        default, the medium of ``METHOD.md``) the land surface directly over
        the quantum, where it is; ``"top"`` the grid's highest node (the
        former model, kept for comparisons).

    Returns
    -------
    w : ndarray (n_rows, n_cols)
        Subsidence (units of ``void``).
    info : dict
        ``outside`` (volume / a**2 that left the grid), ``unit`` (thickness
        per quantum at each node, for the noise model), ``noise_var``
        (per-node noise variance, :func:`noise_variance`).
    """
    if graded not in ("local", "top"):
        raise ValueError(f"graded must be 'local' or 'top', not {graded!r}")
    surface = np.ascontiguousarray(surface, dtype=float)
    void = np.asarray(void, dtype=float)
    roof = np.broadcast_to(np.asarray(roof_elevation, dtype=float), void.shape)
    rows, cols = np.nonzero(void)
    t = void[rows, cols]
    # equal volume per quantum everywhere: N_s proportional to t_s
    n = np.maximum(np.rint(quanta * t / t.sum()).astype(np.int64), 1)
    unit = t / n  # thickness per quantum, per source
    if not np.allclose(unit, unit[0], rtol=1e-2):
        raise ValueError("void thickness too uneven for equal quanta")
    local = tan_beta is not None and graded == "local"
    if kappa is None:
        kappa = 0.125 if local else 0.5
    dz_min = cell_height / 100.0 if dz_min is None else dz_min
    if dz_max is None:
        dz_max = math.inf if local else 2.0 * cell_height
    chunks = 4 * (numba.get_num_threads() if threads is None else threads)
    sources = (
        surface, rows.astype(np.int64), cols.astype(np.int64),
        roof[rows, cols].astype(float), n, float(spacing),
    )  # fmt: skip
    if local:
        counts, outside = _run_local(
            *sources, int(seed), float(kappa), float(dz_min), float(dz_max),
            chunks, float(tan_beta), 1e-3 * float(dz_min),
        )  # fmt: skip
    else:
        counts, outside = _run(
            *sources, float(cell_height), int(seed), float(kappa),
            float(dz_min), float(dz_max), chunks,
            0.0 if tan_beta is None else float(tan_beta), float(surface.max()),
        )  # fmt: skip
    u = float(unit.mean())
    w = counts * u
    return w, {"outside": outside * u, "unit": u, "noise_var": w * u}


def noise_variance(w, unit):
    """Upper bound (Poisson) of the per-node variance of the Monte Carlo ``w``."""
    return np.asarray(w) * unit


def systematic_rms(exact, w, unit, mask=None):
    """Rms difference of ``exact`` and the Monte Carlo ``w``, counting noise removed."""
    exact = np.asarray(exact)
    w = np.asarray(w)
    if mask is not None:
        exact, w = exact[mask], w[mask]
    d2 = np.mean((exact - w) ** 2) - np.mean(noise_variance(w, unit))
    return math.sqrt(max(d2, 0.0))


def systematic_rms_between(w1, w2, unit, mask=None):
    """Rms difference of two Monte Carlo fields, both runs' counting noise removed.

    The runs must use different seeds (independent noise) and the same
    ``unit`` (volume per quantum over ``a**2``).
    """
    w1 = np.asarray(w1)
    w2 = np.asarray(w2)
    if mask is not None:
        w1, w2 = w1[mask], w2[mask]
    d2 = np.mean((w1 - w2) ** 2) - np.mean(noise_variance(w1 + w2, unit))
    return math.sqrt(max(d2, 0.0))


def systematic_std(w, unit, mask):
    """Standard deviation of the continuum over ``mask``, counting noise removed."""
    v = np.var(w[mask]) - np.mean(noise_variance(w[mask], unit))
    return math.sqrt(max(v, 0.0))


def gaussian_flat(shape, void, depth, cell_height, spacing=1.0):
    """Closed form on flat ground: the Gaussian of variance ``n a**2 / 4`` per axis.

    ``n = depth / b``; each cell integrates the Gaussian over its own width.
    Returns the subsidence in the units of ``void``.
    """
    from scipy.signal import fftconvolve
    from scipy.special import erf

    n = depth / cell_height
    sigma = math.sqrt(n) / 2.0  # in cells
    half = int(math.ceil(8 * sigma)) + 1
    k = np.arange(-half, half + 1)
    cdf = 0.5 * (1 + erf((k + 0.5) / (sigma * math.sqrt(2.0))))
    cdf_lo = 0.5 * (1 + erf((k - 0.5) / (sigma * math.sqrt(2.0))))
    p = cdf - cdf_lo
    return fftconvolve(np.asarray(void, float), np.outer(p, p), mode="same")[
        : shape[0], : shape[1]
    ]


def knothe_flat(void, roof_elevation, tan_beta, spacing=1.0, surface=0.0):
    """Closed form on flat ground in Knothe's medium.

    Each void node ``H = surface - roof`` down spreads as Knothe's influence
    function of radius ``r = H / tan(beta)``, the Gaussian of variance ``r**2
    / (2 pi)`` per axis, each cell integrating it over its own width.
    Returns the subsidence in the units of ``void``; what falls beyond the
    grid is dropped.
    """
    from scipy.special import erf

    void = np.asarray(void, float)
    roof = np.broadcast_to(np.asarray(roof_elevation, float), void.shape)
    rows, cols = void.shape
    out = np.zeros(void.shape)
    i = np.arange(rows, dtype=float)
    j = np.arange(cols, dtype=float)
    for r, c in zip(*np.nonzero(void), strict=True):
        r_knothe = (surface - roof[r, c]) / tan_beta / spacing
        s = r_knothe / math.sqrt(math.pi)  # sigma sqrt(2)
        py = 0.5 * (erf((i - r + 0.5) / s) - erf((i - r - 0.5) / s))
        px = 0.5 * (erf((j - c + 0.5) / s) - erf((j - c - 0.5) / s))
        out += void[r, c] * np.outer(py, px)
    return out
