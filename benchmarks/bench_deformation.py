"""Time the deformation indices and a vertical section against references.

Ratios in one process, best of five: ``deformation_fields`` against the same
indices built from Landlab's link machinery (``calc_grad_at_link`` and the
mean-of-links mappers, which give the same numbers), and
``section.vertical_section`` against the engine's plate-by-plate march of the
same voids. Run from the project's root:
``.venv/bin/python benchmarks/bench_deformation.py``.
"""

import time

import numpy as np
from landlab import RasterModelGrid

from landlab_subsidence.analysis.deformation import _dominant_eigenvalue
from landlab_subsidence.analysis.deformation import deformation_fields
from landlab_subsidence.datasets.section import vertical_section
from landlab_subsidence.engine import propagate
from landlab_subsidence.scenario import synthetic_topography


def best(function, repeat=5):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def landlab_indices(grid, w, ux, uy):
    """Tilt, curvature and strain from Landlab's link gradients and mappers."""

    def gradient(values):
        links = grid.calc_grad_at_link(values)
        return (
            grid.map_mean_of_horizontal_links_to_node(links),
            grid.map_mean_of_vertical_links_to_node(links),
        )

    def second(values, axis):
        links = grid.calc_grad_at_link(values)
        n_rows, n_cols = grid.shape
        if axis == 1:
            per = links[grid.horizontal_links].reshape(n_rows, n_cols - 1)
            inner, pad = np.diff(per, axis=1) / grid.dx, [(0, 0), (1, 1)]
        else:
            per = links[grid.vertical_links].reshape(n_rows - 1, n_cols)
            inner, pad = np.diff(per, axis=0) / grid.dy, [(1, 1), (0, 0)]
        return np.pad(inner, pad, mode="edge").reshape(-1)

    gx, gy = gradient(w)
    wxy = 0.5 * (gradient(gx)[1] + gradient(gy)[0])
    (dux, duy), (dvx, dvy) = gradient(ux), gradient(uy)
    return (
        np.hypot(gx, gy),
        _dominant_eigenvalue(second(w, 1), second(w, 0), wxy),
        _dominant_eigenvalue(dux, dvy, 0.5 * (duy + dvx)),
    )


def main():
    for shape in [(121, 161), (1001, 1001)]:
        grid = RasterModelGrid(shape, xy_spacing=10.0)
        x, y = grid.x_of_node - 500.0, grid.y_of_node - 500.0
        w = np.exp(-(x**2 + y**2) / 1e5)
        ux, uy = -1e-2 * x * w, -1e-2 * y * w
        ours = best(lambda: deformation_fields(grid, w, ux, uy))  # noqa: B023
        theirs = best(lambda: landlab_indices(grid, w, ux, uy))  # noqa: B023
        print(
            f"{shape}: deformation_fields {ours * 1e3:.1f} ms, from Landlab's "
            f"link machinery {theirs * 1e3:.1f} ms (ratio {theirs / ours:.0f})"
        )

    grid = RasterModelGrid((121, 161), xy_spacing=10.0)
    z = synthetic_topography(grid, "hills", base=300, relief=40, seed=1)
    z = z.reshape(grid.shape)
    x, y = grid.x_of_node, grid.y_of_node
    seam = ((x >= 500) & (x <= 1100) & (y >= 400) & (y <= 800)).reshape(grid.shape)
    t, roof = np.where(seam, 3.0, 0.0), float(z.min()) - 200.0
    march = best(lambda: propagate(z, t, roof, 10.0, 10.0, method="march"))
    section = best(lambda: vertical_section(z, t, roof, 10.0, 10.0, row=60))
    print(
        f"default scenario's panel: vertical_section {section * 1e3:.1f} ms, "
        f"engine march {march * 1e3:.1f} ms (ratio {section / march:.1f})"
    )


if __name__ == "__main__":
    main()
