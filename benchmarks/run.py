"""Benchmark suite: ``make bench`` prints a table of ratios measured in one process.

Each row times the component's ``run_one_step`` (or, where said, the engine's
``propagate``) next to the reference, ``scipy.signal.fftconvolve`` of the same
void with the exact finite-cell kernel (the outer product of binomials,
``mode="same"``), and, on sizes where it finishes, the literal plate-by-plate
march in numpy (``propagate(..., method="march")``, the naive method). Times
are medians over repeats, component and reference interleaved. Peak memory is
measured in a fresh subprocess from the resident set size.

Usage::

    python benchmarks/run.py            # the full suite (several minutes)
    python benchmarks/run.py --quick    # the 1000 x 1000 target cases only
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import time

import numpy as np
from landlab import RasterModelGrid
from scipy.signal import fftconvolve

from landlab_subsidence import FiniteCellSubsidence
from landlab_subsidence.engine import binomial_kernel
from landlab_subsidence.engine import propagate

RELIEF_PLATES = 60


def surface(n_nodes: int, relief_plates: int, cell_height: float = 1.0) -> np.ndarray:
    """A smooth landscape of hills spanning ``relief_plates`` plates, top at 0."""
    if relief_plates == 0:
        return np.zeros((n_nodes, n_nodes))
    y, x = np.mgrid[0:n_nodes, 0:n_nodes] / n_nodes
    z = np.sin(2 * np.pi * 3.1 * x + 0.4) * np.cos(2 * np.pi * 2.3 * y + 1.1)
    z += 0.5 * np.sin(2 * np.pi * 7.3 * (x + y))
    z = (z - z.min()) / (z.max() - z.min())
    return (z - 1.0) * relief_plates * cell_height


def block_void(n_nodes: int) -> np.ndarray:
    """A rectangular panel over the middle half of the grid in each direction."""
    void = np.zeros((n_nodes, n_nodes))
    q = n_nodes // 4
    void[q : n_nodes - q, q : n_nodes - q] = 1.0
    return void


def timed(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def component_step(
    z: np.ndarray,
    void: np.ndarray,
    roof: float,
    time_constant: float | None = None,
    surface_rule: str = "continuum",
):
    """Return a callable that builds a fresh component and runs one step."""
    n_rows, n_cols = z.shape

    def setup():
        grid = RasterModelGrid((n_rows, n_cols))
        grid.add_field("topographic__elevation", z.reshape(-1).copy(), at="node")
        sub = FiniteCellSubsidence(
            grid,
            cell_height=1.0,
            time_constant=time_constant,
            surface_rule=surface_rule,
        )
        sub.add_void(void.reshape(-1), roof)
        return sub

    return setup


def measure_case(
    n_nodes: int,
    depth: int,
    relief: int,
    repeats: int,
    naive: bool,
    surface_rule: str = "continuum",
) -> dict:
    z = surface(n_nodes, relief)
    void = block_void(n_nodes)
    roof = -float(depth)
    kernel = binomial_kernel(depth)
    kernel2d = np.outer(kernel, kernel)
    setup = component_step(z, void, roof, surface_rule=surface_rule)

    ref_times, comp_times = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        fftconvolve(void, kernel2d, mode="same")
        ref_times.append(time.perf_counter() - start)
        sub = setup()
        start = time.perf_counter()
        sub.run_one_step(1.0)
        comp_times.append(time.perf_counter() - start)
    row = {
        "grid": f"{n_nodes}^2",
        "depth": depth,
        "relief": relief,
        "rule": surface_rule,
        "component_s": statistics.median(comp_times),
        "fftconvolve_s": statistics.median(ref_times),
    }
    row["ratio"] = row["component_s"] / row["fftconvolve_s"]
    if naive:
        start = time.perf_counter()
        march = propagate(
            z, void, roof, 1.0, method="march", surface_rule=surface_rule
        )
        row["march_s"] = time.perf_counter() - start
        fast = propagate(z, void, roof, 1.0, surface_rule=surface_rule)
        row["max_rel_diff"] = float(
            np.abs(fast.subsidence - march.subsidence).max() / march.subsidence.max()
        )
    return row


def measure_longwall(n_nodes: int = 1000, depth: int = 300, steps: int = 50) -> dict:
    """A face advancing across a panel: each step opens a narrow strip of void."""
    z = np.zeros((n_nodes, n_nodes))
    grid = RasterModelGrid((n_nodes, n_nodes))
    grid.add_field("topographic__elevation", z.reshape(-1).copy(), at="node")
    sub = FiniteCellSubsidence(grid, cell_height=1.0)
    width, strip = n_nodes // 4, 4
    row0, col0 = n_nodes // 2 - width // 2, n_nodes // 4
    kernel = binomial_kernel(depth)
    full = block_void(n_nodes)
    ref = timed(lambda: fftconvolve(full, np.outer(kernel, kernel), mode="same"), 3)
    times = []
    for k in range(steps):
        void = np.zeros((n_nodes, n_nodes))
        void[row0 : row0 + width, col0 + k * strip : col0 + (k + 1) * strip] = 1.0
        sub.add_void(void.reshape(-1), -float(depth))
        start = time.perf_counter()
        sub.run_one_step(1.0)
        times.append(time.perf_counter() - start)
    mean = statistics.fmean(times[1:])  # the first step includes compilation
    return {
        "case": f"longwall {steps} steps, {n_nodes}^2, depth {depth}",
        "step_s": mean,
        "fftconvolve_s": ref,
        "ratio": mean / ref,
    }


def measure_time_constant(n_nodes: int = 1000, depth: int = 300, repeats: int = 3):
    z = np.zeros((n_nodes, n_nodes))
    void = block_void(n_nodes)
    kernel = binomial_kernel(depth)
    ref = timed(
        lambda: fftconvolve(void, np.outer(kernel, kernel), mode="same"), repeats
    )
    setup = component_step(z, void, -float(depth), time_constant=0.3)
    times = []
    for _ in range(repeats):
        sub = setup()
        start = time.perf_counter()
        for _ in range(5):
            sub.run_one_step(1.0)
        times.append((time.perf_counter() - start) / 5)
    mean = statistics.median(times)
    return {
        "case": f"time constant, 5 steps, {n_nodes}^2, depth {depth}",
        "step_s": mean,
        "fftconvolve_s": ref,
        "ratio": mean / ref,
    }


def memory_child(n_nodes: int, depth: int) -> None:
    """Print the peak extra resident memory of one step, in field copies."""
    z = np.zeros((n_nodes, n_nodes))
    void = block_void(n_nodes)
    grid = RasterModelGrid((n_nodes, n_nodes))
    grid.add_field("topographic__elevation", z.reshape(-1), at="node")
    sub = FiniteCellSubsidence(grid, cell_height=1.0)
    sub.add_void(void.reshape(-1), -float(depth))
    del void, z
    # warm the compiled code on a small case so compilation is not counted
    small = RasterModelGrid((40, 40))
    small.add_zeros("topographic__elevation", at="node")
    warm = FiniteCellSubsidence(small)
    warm.add_void(1.0, -30.0)
    warm.run_one_step(1.0)
    before = _rss_now()
    # reset the kernel's high-water mark so the peak is that of this step only
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    sub.run_one_step(1.0)
    peak = _peak_rss()
    field = n_nodes * n_nodes * 8
    print(json.dumps({"peak_extra_copies": (peak - before) / field}))


def _peak_rss() -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _rss_now() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def measure_memory(n_nodes: int, depth: int) -> dict:
    out = subprocess.run(
        [sys.executable, __file__, "--memory-child", str(n_nodes), str(depth)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    copies = json.loads(out.strip().splitlines()[-1])["peak_extra_copies"]
    return {
        "case": f"peak extra memory, flat {n_nodes}^2, depth {depth}",
        "copies": copies,
    }


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--memory-child", nargs=2, type=int, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.memory_child:
        memory_child(*args.memory_child)
        return 0

    # compile the lattice loops once, outside every measurement
    for rule in ("continuum", "nearest"):
        warm = component_step(surface(64, 10), block_void(64), -40.0, None, rule)()
        warm.run_one_step(1.0)

    print(f"machine: {machine()}")
    if args.quick:
        grids, depths = [1000], [300]
    else:
        grids, depths = [500, 1000, 2000, 4000], [100, 300, 1000]
    print(
        "\n| grid | depth (plates) | relief (plates) | surface rule "
        "| run_one_step (s) | fftconvolve (s) | ratio | naive march (s) "
        "| march / fftconvolve |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for n in grids:
        for depth in depths:
            # flat ground is the same lattice under every rule; with relief
            # the default (continuum) and the paper's literal rule (nearest)
            cases = [(0, "continuum")]
            cases += [(RELIEF_PLATES, rule) for rule in ("continuum", "nearest")]
            for relief, rule in cases:
                repeats = 5 if n <= 1000 else (3 if n <= 2000 else 1)
                naive = n * n * depth <= 1000 * 1000 * 100 or (
                    n == 500 and depth <= 300
                )
                row = measure_case(n, depth, relief, repeats, naive, rule)
                march = "- | -"
                if naive:
                    slow = row["march_s"]
                    march = f"{slow:.2f} | {slow / row['fftconvolve_s']:.1f}"
                print(
                    f"| {row['grid']} | {depth} | {relief} | {rule} "
                    f"| {row['component_s']:.3f} | {row['fftconvolve_s']:.3f} "
                    f"| **{row['ratio']:.2f}** | {march} |",
                    flush=True,
                )
                if naive and row["max_rel_diff"] > 1e-9:
                    raise SystemExit(f"fast path differs from the march: {row}")
    print("\n| case | per step (s) | fftconvolve (s) | ratio |")
    print("|---|---|---|---|")
    for row in (measure_longwall(), measure_time_constant()):
        print(
            f"| {row['case']} | {row['step_s']:.4f} | {row['fftconvolve_s']:.3f} "
            f"| **{row['ratio']:.3f}** |",
            flush=True,
        )
    mem = measure_memory(4000 if not args.quick else 2000, 300)
    print(
        f"\n{mem['case']}: **{mem['copies']:.1f}** field copies "
        f"(one field = n_nodes x 8 bytes)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
