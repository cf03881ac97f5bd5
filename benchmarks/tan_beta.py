"""The cost of Knothe's graded plates (``tan_beta``) against plates of one height.

A 1000 x 1000 grid (spacing 1), the middle half a panel 300 below the top of
the land surface, on flat ground and under hills spanning 60 plates; the
component's step with ``cell_height = 1`` against the same step with the
``tan_beta`` that puts the roof 300 graded plates down (the same number of
plates at the panel's depth, so the lattice below the relief costs the same).
Each pair is timed alternately in one process, after a warm-up, and the
ratios of the medians and of the least of the repeats printed (on a shared
machine the least is the steadier measure of the work).

With ``--small``, how a step's cost grows as tan(beta) falls (issue 31's
bound of 0.3): two steps of a 31 x 41 grid of 10 m cells, a panel 100 m
below flat ground and below hills of 40 m, for tan(beta) from 3 to 0.2.

Usage::

    python benchmarks/tan_beta.py [--repeats 5]
    python benchmarks/tan_beta.py --small [--smallest 0.2]
"""

from __future__ import annotations

import argparse
import math
import pathlib
import statistics
import sys
import time

from landlab import RasterModelGrid

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from run import block_void  # noqa: E402
from run import surface  # noqa: E402

from landlab_subsidence import FiniteCellSubsidence  # noqa: E402
from landlab_subsidence.engine import warm_up  # noqa: E402

N, DEPTH = 1000, 300.0


def step(z, void, **medium):
    grid = RasterModelGrid(z.shape)
    grid.add_field("topographic__elevation", z.reshape(-1).copy(), at="node")
    sub = FiniteCellSubsidence(grid, **medium)
    sub.add_void(void.reshape(-1), float(z.max()) - DEPTH)
    start = time.perf_counter()
    sub.run_one_step(1.0)
    return time.perf_counter() - start


def small_cost(smallest: float) -> None:
    """Print two steps' times of a small grid for tan(beta) from 3 down."""
    import warnings

    import numpy as np

    from landlab_subsidence.scenario.build import synthetic_topography

    print("| ground | tan_beta | first step (s) | second step (s) |")
    print("|---|---|---|---|")
    for label, relief in (("flat", 0.0), ("hills, 40 m", 40.0)):
        for tan_beta in (3.0, 2.0, 1.0, 0.5, 0.3, 0.2):
            if tan_beta < smallest:
                continue
            grid = RasterModelGrid((31, 41), xy_spacing=10.0)
            kind = "hills" if relief else "flat"
            z = 300.0 + synthetic_topography(grid, kind, relief=relief, seed=1)
            grid.add_field("topographic__elevation", z, at="node")
            with warnings.catch_warnings():  # tan(beta) below 1 is unusual
                warnings.simplefilter("ignore", UserWarning)
                sub = FiniteCellSubsidence(
                    grid, tan_beta=tan_beta, horizontal_coefficient=0.3
                )
            x, y = grid.x_of_node, grid.y_of_node
            void = np.where((abs(x - 200) < 60) & (abs(y - 150) < 40), 2.0, 0.0)
            times = []
            for _ in range(2):
                sub.add_void(void, 200.0)
                start = time.perf_counter()
                sub.run_one_step(1.0)
                times.append(time.perf_counter() - start)
            print(f"| {label} | {tan_beta:g} | {times[0]:.3f} | {times[1]:.3f} |",
                  flush=True)  # fmt: skip


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--small", action="store_true")
    parser.add_argument("--smallest", type=float, default=0.3)
    args = parser.parse_args()
    warm_up()
    if args.small:
        small_cost(args.smallest)
        return 0
    void = block_void(N)
    # n(H) = 2 H**2 / (pi a**2 tan(beta)**2) = H plates at H = DEPTH
    tan_beta = math.sqrt(2.0 * DEPTH / math.pi)
    print(
        f"| ground | cell_height 1 (s) | tan_beta {tan_beta:.2f} (s) | ratio "
        "| least, each (s) | ratio of least |"
    )
    print("|---|---|---|---|---|---|")
    for label, relief in (("flat", 0), ("hills, 60 plates", 60)):
        z = surface(N, relief)
        step(z, void, cell_height=1.0)
        step(z, void, tan_beta=tan_beta)
        plain, graded = [], []
        for _ in range(args.repeats):
            plain.append(step(z, void, cell_height=1.0))
            graded.append(step(z, void, tan_beta=tan_beta))
        a, b = statistics.median(plain), statistics.median(graded)
        la, lb = min(plain), min(graded)
        print(
            f"| {label} | {a:.3f} | {b:.3f} | {b / a:.2f} | {la:.3f}, {lb:.3f} "
            f"| {lb / la:.2f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
