"""Time and accuracy of ``calibrate.infer_voids`` on a 500 x 500 grid.

Two panels (2 m and 1.5 m) 300 m down under flat ground, 10 m cells, plates
of 10 m, subsidence factor 0.8, forward-modelled by the component and
measured at every node with 5 mm of noise; inverted with a given smoothing
(one solve) or by the discrepancy principle (a solve per trial smoothing).
The time of ``infer_voids`` holds that of the total volume's standard error
(one conjugate-gradient solve), which is also timed on its own, with the
volume and standard error of each panel's half of the grid. Memory is the
process's peak resident set (Linux's ``VmHWM``) during ``infer_voids``,
over its resident set before it, in copies of one field at node.

Usage::

    python benchmarks/inversion.py [--rule given|discrepancy] [--size 500]
"""

from __future__ import annotations

import argparse
import resource
import sys
import time

import numpy as np
from landlab import RasterModelGrid

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.calibrate import infer_voids

NOISE = 0.005


def resident_mb(field="VmRSS"):
    """The process's resident set (``VmRSS``) or its peak (``VmHWM``), MB."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def reset_peak():
    # Linux: the peak starts again from the current resident set
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")


def flat(n):
    grid = RasterModelGrid((n, n), xy_spacing=10.0)
    grid.add_zeros("topographic__elevation", at="node")
    return grid


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rule", choices=("given", "discrepancy"), default="given")
    parser.add_argument("--size", type=int, default=500)
    args = parser.parse_args()
    n = args.size
    truth = flat(n)
    x, y = truth.x_of_node / n * 500, truth.y_of_node / n * 500
    one = np.where((abs(x - 1500) < 400) & (abs(y - 2500) < 300), 2.0, 0.0)
    two = np.where((abs(x - 3300) < 300) & (abs(y - 2000) < 700), 1.5, 0.0)
    t = one + two
    sub = FiniteCellSubsidence(truth, cell_height=10.0, subsidence_factor=0.8)
    sub.add_void(t, -300.0)
    sub.run_one_step(1.0)
    rng = np.random.default_rng(0)
    observed = truth.at_node["topographic__subsidence"] + rng.normal(0, NOISE, n * n)
    choice = {"smoothing": 1e-4} if args.rule == "given" else {"noise": NOISE}
    grid = flat(n)
    reset_peak()
    before = resident_mb()
    start = time.perf_counter()
    found = infer_voids(grid, observed, -300.0, cell_height=10.0,
                        subsidence_factor=0.8, **choice)  # fmt: skip
    seconds = time.perf_counter() - start
    extra = resident_mb("VmHWM") - before
    print(
        f"{n}^2, {found.smoothing_rule} (mu {found.smoothing:.2g}): {seconds:.0f} s; "
        f"volume {found.volume / (t.sum() * 100.0):.4f} of the truth; rms "
        f"{found.rms * 1e3:.2f} mm (noise {NOISE * 1e3:.0f} mm); converged "
        f"{found.converged}; peak memory {extra:.0f} MB over the "
        f"{before:.0f} MB before ({extra * 2**20 / (8 * n * n):.0f} fields at node)"
    )
    everywhere = np.ones(n * n, dtype=bool)
    start = time.perf_counter()
    volume, error = found.volume_in(everywhere)
    seconds = time.perf_counter() - start
    print(
        f"volume {volume:.6g} m3 +/- {error:.3g} (truth {t.sum() * 100.0:.6g}): "
        f"its standard error alone {seconds:.1f} s; "
        f"{(found.thickness > 0).sum()} of {n * n} nodes free"
    )
    west = x < 2400
    for name, region, true in (("west", west, one), ("east", ~west, two)):
        start = time.perf_counter()
        volume, error = found.volume_in(region)
        seconds = time.perf_counter() - start
        print(
            f"{name} half: {volume:.6g} m3 +/- {error:.3g} (truth "
            f"{true.sum() * 100.0:.6g}), {seconds:.1f} s"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
