"""Real ground: each surface rule against the continuum medium, as a table.

Prints, for ``nearest``, ``linear`` and ``continuum``: the largest interior
error of a uniform void under uniform slopes; the rms difference to the
continuum Monte Carlo (``tests/continuum_reference.py``, counting noise
subtracted) on Landlab's tutorial DEMs and a fractal surface, and in
Knothe's medium against both the continuum graded from the highest node and
the local one (with the interior bias and the local reference's seed
scatter); the interior
standard deviation over wide panels next to the continuum's own; and the
default scenario's hills with their damage categories. The same cases are
tests in ``tests/engine/test_real_ground.py``.

Usage::

    python benchmarks/real_ground.py    # about two minutes
    python benchmarks/real_ground.py knothe    # Knothe's medium's table only
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
from landlab import RasterModelGrid

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests"), str(ROOT / "tests" / "engine")]

from continuum_reference import continuum_subsidence  # noqa: E402
from continuum_reference import systematic_rms  # noqa: E402
from continuum_reference import systematic_rms_between  # noqa: E402
from continuum_reference import systematic_std  # noqa: E402
from test_real_ground import dem_case  # noqa: E402
from test_real_ground import fine_steps  # noqa: E402
from test_real_ground import knothe_dem_case  # noqa: E402
from test_real_ground import panel_interior  # noqa: E402
from test_real_ground import slope_case  # noqa: E402
from test_real_ground import wide_panel_case  # noqa: E402

from landlab_subsidence.analysis.deformation import deformation_fields  # noqa: E402
from landlab_subsidence.engine import Medium  # noqa: E402
from landlab_subsidence.engine import Voids  # noqa: E402
from landlab_subsidence.engine import propagate  # noqa: E402
from landlab_subsidence.engine import propagate_at  # noqa: E402
from landlab_subsidence.scenario import synthetic_topography  # noqa: E402

RULES = ("nearest", "linear", "continuum")


def row(label, values, fmt="{:.2f} %"):
    print(f"| {label} | " + " | ".join(fmt.format(v) for v in values) + " |")


def slopes():
    print("\n| uniform slope (plates per cell): largest interior error | "
          + " | ".join(RULES) + " |")
    print("|---|---|---|---|")
    for slope in (0.25, 0.5, 1.0, 1.5, 3.0, 6.0):
        z, void, roof, inner = slope_case(slope)
        row(f"{slope}", [
            100 * np.abs(propagate(z, void, roof, 1.0, surface_rule=r).subsidence[inner]
                         - 1.0).max()
            for r in RULES
        ])  # fmt: skip


def dems():
    print("\n| DEM, 300 m panel: rms to the continuum (% of max) | "
          + " | ".join(RULES) + " |")
    print("|---|---|---|---|")
    for name in ("DEM_10m.asc", "hugo_site_filled.asc", "fractal"):
        z, void, roof, b, a = dem_case(name)
        ref, info = continuum_subsidence(
            z, void, roof, b, a, quanta=1_000_000, seed=7, **fine_steps(b)
        )
        row(name, [
            100 * systematic_rms(
                propagate(z, void, roof, b, a, surface_rule=r).subsidence,
                ref, info["unit"],
            ) / ref.max()
            for r in RULES
        ])  # fmt: skip


def knothe_dems(quanta=1_000_000):
    """Knothe's medium on the DEMs: the default rule against the continuum
    graded from the grid's highest node (``graded="top"``, the former
    reference) and against the local one (depth below the surface over the
    quantum, the medium of ``METHOD.md``), and the local reference's own
    scatter between two seeds, all in % of the reference's maximum."""
    print(
        "\n| Knothe's medium (tan_beta), default rule: DEM | tan(beta), panel depth "
        "below the top | rms to top-graded | rms to local (seed 7 / 8) | interior "
        "bias to top-graded | interior bias to local | local, seed 7 vs 8: rms "
        "(raw / noise removed) | interior bias |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for tan_beta, depth in ((1.0, 200.0), (1.5, 300.0)):
        for name in ("DEM_10m.asc", "hugo_site_filled.asc", "fractal"):
            z, void, roof, b, a, _ = knothe_dem_case(name, tan_beta, depth)
            inner = panel_interior(void)
            common = {"quanta": quanta, "tan_beta": tan_beta}
            top, info = continuum_subsidence(
                z, void, roof, b, a, seed=7, graded="top", **common, **fine_steps(b)
            )
            local = [
                continuum_subsidence(z, void, roof, b, a, seed=seed, **common)[0]
                for seed in (7, 8)
            ]
            unit = info["unit"]
            medium = Medium.over(z, None, a, tan_beta=tan_beta)
            w = propagate_at(z, Voids.from_arrays(void, roof), medium).subsidence
            peak = local[0].max()
            cells = [
                100 * systematic_rms(w, top, unit) / top.max(),
                "{:.2f} / {:.2f} %".format(*(
                    100 * systematic_rms(w, ref, unit) / peak for ref in local
                )),
                100 * (w - top)[inner].mean() / top.max(),
                100 * (w - local[0])[inner].mean() / peak,
                f"{100 * np.sqrt(np.mean((local[0] - local[1]) ** 2)) / peak:.2f}"
                f" / {100 * systematic_rms_between(*local, unit) / peak:.2f} %",
                100 * (local[0] - local[1])[inner].mean() / peak,
            ]  # fmt: skip
            print(f"| {name} | {tan_beta}, {depth:g} m | " + " | ".join(
                c if isinstance(c, str) else f"{c:+.2f} %" if k in (2, 3, 5)
                else f"{c:.2f} %" for k, c in enumerate(cells)
            ) + " |")  # fmt: skip


def roughness():
    print("\n| wide panel 200 m down: interior std (% of mean) | continuum's own | "
          + " | ".join(RULES) + " |")
    print("|---|---|---|---|---|")
    for name in ("DEM_10m.asc", "hugo_site_filled.asc", "fractal"):
        z, void, roof, b, a, inner = wide_panel_case(name)
        ref, info = continuum_subsidence(
            z, void, roof, b, a, quanta=8_000_000, seed=7, **fine_steps(b)
        )
        own = systematic_std(ref, info["unit"], inner) / ref[inner].mean()
        stds = []
        for r in RULES:
            w = propagate(z, void, roof, b, a, surface_rule=r).subsidence
            stds.append(100 * np.std(w[inner]) / w[inner].mean())
        row(name, [100 * own, *stds])


def hills():
    print("\n| default scenario's hills, panel at once | " + " | ".join(RULES) + " |")
    print("|---|---|---|---|")
    grid = RasterModelGrid((121, 161), xy_spacing=10.0)
    z = synthetic_topography(grid, "hills", base=300.0, relief=40.0, seed=1)
    x, y = grid.x_of_node, grid.y_of_node
    panel = (x >= 500) & (x <= 1100) & (y >= 400) & (y <= 800)
    void = np.where(panel, 2.4, 0.0).reshape(grid.shape)
    margin = 3 * 10.0 * math.sqrt(22.0) / 2
    inner = (
        (x >= 500 + margin) & (x <= 1100 - margin)
        & (y >= 400 + margin) & (y <= 800 - margin)
    )  # fmt: skip
    out = {}
    for r in RULES:
        m = propagate(z.reshape(grid.shape), void, 100.0, 10.0, 10.0, surface_rule=r)
        f = deformation_fields(
            grid, m.subsidence.reshape(-1), m.displacement_x.reshape(-1),
            m.displacement_y.reshape(-1),
        )  # fmt: skip
        w = m.subsidence.reshape(-1)[inner]
        out[r] = (
            f"{w.min():.3f} to {w.max():.3f} m",
            f"{1e3 * f['topographic__tilt'][inner].max():.2f}",
            f"{np.abs(f['topographic__curvature'][inner]).max():.2e}",
            f"{1e3 * np.abs(f['topographic__horizontal_strain'][inner]).max():.2f}",
            str(np.bincount(f["subsidence__damage_category"][inner], minlength=6)),
        )
    labels = (
        f"interior subsidence ({inner.sum()} nodes), q t = 2.4 m",
        "largest tilt (mm/m; category 0 to 0.5)",
        "largest curvature (1/m; category 0 to 2.5e-5)",
        "largest horizontal strain (mm/m; category 0 to 0.3)",
        "nodes in categories 0 to V",
    )
    for k, label in enumerate(labels):
        print(f"| {label} | " + " | ".join(out[r][k] for r in RULES) + " |")


def main() -> int:
    if sys.argv[1:] == ["knothe"]:
        knothe_dems()
        return 0
    slopes()
    dems()
    knothe_dems()
    roughness()
    hills()
    return 0


if __name__ == "__main__":
    sys.exit(main())
