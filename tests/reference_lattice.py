"""A literal, cell-by-cell walker of the finite-cell lattice, for tests only.

It follows the rules of ``docs/method.md`` word for word, with none of the
engine's shortcuts: an unbounded lattice held in a dictionary (so nothing is
ever truncated), cells addressed in half-cell units, a void whose roof falls
between the node-centred plates shared between the two around it in the
proportions that put its mean plate at its roof, capture checked cell by cell.
It is slow and meant for small problems.
"""

from collections import defaultdict

import numpy as np


def walk(surface, voids, cell_height, spacing=1.0, rule="nearest"):
    """Return (subsidence, ux, uy, outside) for ``voids = [(row, col, roof, t)]``.

    ``rule="nearest"``: a cell captures all its cavity once its plate holds or
    lies above the local land surface (rounded to a whole plate), as
    ``docs/method.md`` (Section 3.1) says. ``rule="linear"``: a cell of plate
    ``k`` captures the fraction ``clip(k + 1 - s, 0, 1)``, ``s`` the surface's
    height in plates.
    """
    surface = np.asarray(surface, dtype=float)
    n_rows, n_cols = surface.shape
    top = surface.max()
    kappa = spacing / (8.0 * cell_height)

    def plate(z):
        return int(np.floor((z - top) / cell_height + 0.5))

    def node_z(i, j):
        return surface[min(max(i, 0), n_rows - 1), min(max(j, 0), n_cols - 1)]

    def local_z(y2, x2):
        if y2 % 2 == 0:
            return node_z(y2 // 2, x2 // 2)
        i, j = (y2 + 1) // 2, (x2 + 1) // 2
        return (
            node_z(i - 1, j - 1) + node_z(i - 1, j) + node_z(i, j - 1) + node_z(i, j)
        ) / 4.0

    def kept(y2, x2, k):
        z = local_z(y2, x2)
        if rule == "nearest":
            return 1.0 if plate(z) <= k else 0.0
        return min(max(k + 1 - (z - top) / cell_height, 0.0), 1.0)

    arrivals = defaultdict(lambda: defaultdict(float))  # plate -> cell -> mass
    for row, col, roof, t in voids:
        p = (min(roof, surface[row, col]) - top) / cell_height
        if abs(p - round(p)) < 1e-9:
            p = float(round(p))
        lower = 2 * int(np.floor(p / 2.0))
        upper = (p - lower) / 2.0
        arrivals[lower][(2 * row, 2 * col)] += t * (1.0 - upper)
        if upper > 0.0:
            arrivals[lower + 2][(2 * row, 2 * col)] += t * upper

    w = defaultdict(float)
    ux = defaultdict(float)
    uy = defaultdict(float)
    k = min(arrivals)
    sent_below = {}
    while arrivals:
        here = arrivals.pop(k, {})
        sent = {}
        for (y2, x2), arrived in here.items():
            share_kept = kept(y2, x2, k)
            mass = share_kept * arrived
            if share_kept > 0.0:
                fx = fy = 0.0
                for dy in (-1, 1):
                    for dx in (-1, 1):
                        p = sent_below.get((y2 + dy, x2 + dx), 0.0)
                        # mass moves towards the cell the cavity came from
                        fx += dx * p
                        fy += dy * p
                if y2 % 2 == 0:
                    targets = [(y2 // 2, x2 // 2)]
                else:
                    i, j = (y2 + 1) // 2, (x2 + 1) // 2
                    targets = [(i - 1, j - 1), (i - 1, j), (i, j - 1), (i, j)]
                share = 1.0 / len(targets)
                for node in targets:
                    w[node] += mass * share
                    ux[node] += kappa * fx * share_kept * share
                    uy[node] += kappa * fy * share_kept * share
            rest = arrived - mass
            if rest != 0.0:
                sent[(y2, x2)] = rest
                for dy in (-1, 1):
                    for dx in (-1, 1):
                        arrivals[k + 1][(y2 + dy, x2 + dx)] += rest / 4.0
        sent_below = sent
        k += 1

    sub = np.zeros(surface.shape)
    dx_ = np.zeros(surface.shape)
    dy_ = np.zeros(surface.shape)
    outside = 0.0
    for (i, j), mass in w.items():
        if 0 <= i < n_rows and 0 <= j < n_cols:
            sub[i, j] += mass
            dx_[i, j] += ux[(i, j)]
            dy_[i, j] += uy[(i, j)]
        else:
            outside += mass
    return sub, dx_, dy_, outside
