"""Where the first step's time goes in a new process (issue 12).

``python benchmarks/first_step.py demo [--bar]``: the default scenario (what
``make demo`` runs), each model step timed, and with ``--bar`` the load of the
compiled kernels the runner does before its progress bar starts.

``python benchmarks/first_step.py engine``: numba's own start-up, then the
first ``run_one_step`` of ``FiniteCellSubsidence`` on a 40 x 50 grid (the
kernels' loads from numba's cache), then :func:`engine.warm_up` for the rest.

Run each in a new process; the machine's load changes every figure, so
compare runs made one after the other.
"""

import sys
import tempfile
import time


def demo(bar: bool) -> str:
    import landlab_subsidence.scenario.run as run
    from landlab_subsidence.scenario.build import Model

    steps, load = [], []
    real_step, real_warm = Model.step, run.warm_up

    def step(self):
        start = time.perf_counter()
        real_step(self)
        steps.append(time.perf_counter() - start)

    def warm():
        start = time.perf_counter()
        real_warm()
        load.append(time.perf_counter() - start)

    Model.step, run.warm_up = step, warm
    with tempfile.TemporaryDirectory() as folder:
        run.run_scenario(None, output=folder, progress=bar)
    rest = sorted(steps[1:])
    return (
        f"load before the bar {sum(load):.3f} s; first step {steps[0]:.3f} s; "
        f"later steps median {rest[len(rest) // 2]:.3f} s "
        f"(min {rest[0]:.3f}, max {rest[-1]:.3f})"
    )


def engine() -> str:
    import numpy as np
    from landlab import RasterModelGrid
    from numba.core.registry import cpu_target

    from landlab_subsidence import FiniteCellSubsidence
    from landlab_subsidence.engine import warm_up

    start = time.perf_counter()
    cpu_target.target_context.refresh()
    cpu_target.typing_context.refresh()
    numba_start = time.perf_counter() - start
    grid = RasterModelGrid((40, 50), xy_spacing=10.0)
    grid.add_full("topographic__elevation", 100.0, at="node")
    sub = FiniteCellSubsidence(grid, cell_height=5.0)
    x, y = grid.x_of_node, grid.y_of_node
    sub.add_void(np.where((abs(x - 250) < 60) & (abs(y - 200) < 50), 2.0, 0.0), 40.0)
    start = time.perf_counter()
    sub.run_one_step(1.0)
    first = time.perf_counter() - start
    start = time.perf_counter()
    warm_up()
    rest = time.perf_counter() - start
    return (
        f"numba's start-up {numba_start:.3f} s; first run_one_step after it "
        f"{first:.3f} s; warm_up (the other kernels) {rest:.3f} s"
    )


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "demo"
    print(demo("--bar" in sys.argv) if what == "demo" else engine(), file=sys.stderr)
