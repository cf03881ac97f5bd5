"""One medium: the largest superposition and path-to-path differences over many seeds.

The property tests of ``tests/engine/test_medium.py`` draw 30 cases each in
``make test``; this sweeps many more of the same random cases (flat, sloping
and rugged ground, roofs off the plates, every surface rule) and prints the
largest difference found, as a fraction of the trough's peak:

* superposition: the trough of several voids against the sum of their own;
* the component's step, ``line_section``'s surface and the chunked path
  against the engine's ``propagate``.

It also measures the issue's own case: two 120 m panels 1,100 m apart on a
10 m grid (``cell_height`` 5), one under flat ground 60 m down, one under a
60 m deep pit, each alone and both in one step.

Usage::

    python benchmarks/one_medium.py [seeds]   # 200 seeds by default, a few minutes
"""

from __future__ import annotations

import pathlib
import sys

import dask.array as da
import numpy as np
from landlab import RasterModelGrid

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests"), str(ROOT / "tests" / "engine")]

from test_medium import GROUNDS  # noqa: E402
from test_medium import case  # noqa: E402
from test_medium import component_step  # noqa: E402
from test_medium import random_voids  # noqa: E402

from landlab_subsidence import FiniteCellSubsidence  # noqa: E402
from landlab_subsidence.datasets.chunked import chunked_propagate  # noqa: E402
from landlab_subsidence.engine import SURFACE_RULES  # noqa: E402
from landlab_subsidence.engine import propagate  # noqa: E402

NAMES = ("subsidence", "displacement_x", "displacement_y")


def superposition(seed, kind, rule):
    rng, surface, b, a = case(seed, kind)
    count = int(rng.integers(2, 5))
    thickness, roof = random_voids(surface, b, rng, count)
    together = propagate(surface, thickness, roof, b, a, surface_rule=rule)
    alone = [
        propagate(surface, thickness[k], roof[k], b, a, surface_rule=rule)
        for k in range(count)
    ]
    peak = np.abs(together.subsidence).max()
    return max(
        np.abs(getattr(together, n) - sum(getattr(m, n) for m in alone)).max()
        for n in NAMES
    ) / peak


def paths(seed, kind, rule):
    rng, surface, b, a = case(seed, kind)
    thickness, roof = random_voids(surface, b, rng, 1)
    moved = propagate(surface, thickness, roof, b, a, surface_rule=rule)
    peak = np.abs(moved.subsidence).max()
    grid, sub = component_step(surface, thickness, roof, b, a, rule)
    row = int(np.argwhere(thickness[0])[0, 0])
    n_cols = surface.shape[1]
    ds = sub.line_section(
        thickness[0].reshape(-1), roof[0].reshape(-1), (0.0, row * a),
        ((n_cols - 1) * a, row * a), num=n_cols,
    )  # fmt: skip
    section = np.abs(ds["surface_subsidence"].values - moved.subsidence[row]).max()
    chunks = tuple(max(n // 3, 4) for n in surface.shape)
    chunked = chunked_propagate(
        da.from_array(surface, chunks=chunks), thickness[0], roof[0], b, a,
        surface_rule=rule,
    )  # fmt: skip
    chunk = max(np.abs(chunked[n].values - getattr(moved, n)).max() for n in NAMES)
    sub.run_one_step(1.0)
    w = grid.at_node["topographic__subsidence"].reshape(surface.shape)
    step = np.abs(w - moved.subsidence).max()
    return section / peak, chunk / peak, step / peak


def two_panels(roof_a):
    """The issue's case: panel A under flat ground, panel B under a pit."""
    grid = RasterModelGrid((60, 180), xy_spacing=10.0)
    x, y = grid.x_of_node, grid.y_of_node
    z = np.zeros(grid.number_of_nodes)
    pit = (abs(x - 1400.0) < 150.0) & (abs(y - 300.0) < 150.0)
    z[pit] = -60.0
    a = np.where((abs(x - 300.0) <= 60.0) & (abs(y - 300.0) <= 60.0), 1.0, 0.0)
    b = np.where((abs(x - 1400.0) <= 60.0) & (abs(y - 300.0) <= 60.0), 1.0, 0.0)
    roofs = {"a": roof_a, "b": -120.0}

    def run(*panels):
        g = RasterModelGrid(grid.shape, xy_spacing=10.0)
        g.add_field("topographic__elevation", z.copy(), at="node")
        sub = FiniteCellSubsidence(g, cell_height=5.0)
        # the section of panel A over the land surface the step meets
        section = sub.line_section(
            a, roofs["a"], (0.0, 300.0), (1790.0, 300.0), num=180
        )
        for name in panels:
            sub.add_void(a if name == "a" else b, roofs[name])
        sub.run_one_step(1.0)
        return g.at_node["topographic__subsidence"].copy(), section

    both, _ = run("a", "b")
    first, section = run("a")
    alone = first + run("b")[0]
    near_a = abs(x - 300.0) < 500.0
    w = both[near_a]
    superposed = np.abs(w - alone[near_a]).max() / w.max()
    on_row = first.reshape(grid.shape)[30]
    across = np.abs(section["surface_subsidence"].values - on_row).max() / on_row.max()
    return superposed, across


def main(seeds=200):
    worst = {"superposition": 0.0, "section": 0.0, "chunked": 0.0, "step": 0.0}
    for seed in range(seeds):
        for kind in GROUNDS:
            for rule in SURFACE_RULES:
                worst["superposition"] = max(
                    worst["superposition"], superposition(seed, kind, rule)
                )
                if seed % 4 == 0:
                    s, c, st = paths(seed, kind, rule)
                    worst["section"] = max(worst["section"], s)
                    worst["chunked"] = max(worst["chunked"], c)
                    worst["step"] = max(worst["step"], st)
    cases = seeds * len(GROUNDS) * len(SURFACE_RULES)
    print(f"{cases} random cases (paths: a quarter of them); largest difference")
    print("as a fraction of the trough's peak:")
    for name, value in worst.items():
        print(f"  {name:<14} {value:.1e}")
    for roof_a in (-60.0, -200.0):
        superposed, across = two_panels(roof_a)
        print(
            f"two panels, A {-roof_a:.0f} m down: superposition {superposed:.1e}, "
            f"line_section against the step {across:.1e} of the peak"
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
