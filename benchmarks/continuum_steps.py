"""Step convergence of the continuum reference in Knothe's local medium.

Runs ``tests/continuum_reference.py``'s local Knothe process with the steps
``(kappa, dz_min)`` and with both halved, on flat ground (a point void and a
panel, also against Knothe's closed form), a uniform slope and the 10 m DEM
(``knothe_dem_case``), and prints the rms change of the field between the two
(both runs' counting noise removed, % of the field's maximum) beside the
smallest rms the noise lets one see (twice the estimator's standard error),
the same for the means over blocks of 4 x 4 nodes (a step error is smooth on
the trough's scale, the noise is not) and the change of the mean over the
7 x 7 central nodes (the slope: over its interior, and its difference
to the closed form).

Usage::

    python benchmarks/continuum_steps.py    # about two minutes on two threads
"""

from __future__ import annotations

import math
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests"), str(ROOT / "tests" / "engine")]

from continuum_reference import continuum_subsidence  # noqa: E402
from continuum_reference import knothe_flat  # noqa: E402
from continuum_reference import noise_variance  # noqa: E402
from continuum_reference import systematic_rms  # noqa: E402
from continuum_reference import systematic_rms_between  # noqa: E402
from test_real_ground import knothe_dem_case  # noqa: E402

QUANTA = 1_000_000
STEPS = ((0.25, 50.0), (0.125, 100.0), (0.0625, 200.0))  # kappa, b / dz_min
BLOCK = 4


def flat(point):
    a, tan_beta, depth = 10.0, 1.0, 200.0  # sigma 8 cells
    z = np.zeros((81, 81))
    void = np.zeros(z.shape)
    if point:
        void[40, 40] = 1.0
    else:
        void[36:45, 36:45] = 1.0
    return z, void, -depth, 5.0, a, tan_beta


def slope(s=1.0, tan_beta=2.0, depth=20.0):
    """A uniform void under a uniform slope ``s`` (a = 1), ``depth`` below
    the surface at column 16, and its interior (rows 15 to 45, columns 2 to
    36), where the local medium lowers the ground by ``1 + s**2 / (2 pi
    tan(beta)**2)`` (1.040 here)."""
    z = np.tile(s * np.arange(64, dtype=float), (61, 1))
    inner = np.zeros(z.shape, bool)
    inner[15:46, 2:37] = True
    return z, np.ones(z.shape), z[0, 16] - depth, 1.0, 1.0, tan_beta, inner


def floor(nv):
    """Twice the standard error of the noise-removed mean square, as an rms."""
    return math.sqrt(2.0 * math.sqrt(2.0 * np.sum(nv**2)) / nv.size)


def blocks(w, k=BLOCK):
    """Means over ``k`` x ``k`` blocks of nodes (the edge's remainder dropped)."""
    rows, cols = (w.shape[0] // k) * k, (w.shape[1] // k) * k
    return w[:rows, :cols].reshape(rows // k, k, cols // k, k).mean(axis=(1, 3))


def change(w1, w2, unit, top):
    """The rms change of the field and of its block means, both runs' noise
    removed, and the noise floors, in % of ``top``."""
    out = [100 * systematic_rms_between(w1, w2, unit) / top]
    out.append(100 * floor(noise_variance(w1 + w2, unit)) / top)
    b1, b2 = blocks(w1), blocks(w2)
    # the variance of a block mean is the block's mean variance / k**2
    d2 = np.mean((b1 - b2) ** 2) - np.mean(noise_variance(b1 + b2, unit)) / BLOCK**2
    out.append(100 * math.sqrt(max(d2, 0.0)) / top)
    out.append(100 * floor(noise_variance(b1 + b2, unit) / BLOCK**2) / top)
    return out


def main() -> int:
    cases = {
        "flat, point void 200 m down, tan beta 1": flat(True),
        "flat, 9 x 9 panel 200 m down, tan beta 1": flat(False),
        "uniform slope 1, void 20 m below column 16, tan beta 2": slope(),
        "DEM_10m.asc, 200 m below the top, tan beta 1": knothe_dem_case(
            "DEM_10m.asc", 1.0, 200.0
        ),
        "DEM_10m.asc, 300 m below the top, tan beta 1.5": knothe_dem_case(
            "DEM_10m.asc", 1.5, 300.0
        ),
    }
    print(f"| case | steps (kappa, dz_min) -> halved | rms change / noise floor "
          f"(% of max) | of {BLOCK} x {BLOCK} block means | interior mean "
          "change (+- 2 se) | seconds |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    for label, (z, void, roof, b, a, tan_beta, *mask) in cases.items():
        runs = []
        for k, (kappa, per) in enumerate(STEPS):
            t0 = time.perf_counter()
            w, info = continuum_subsidence(
                z, void, roof, b, a, quanta=QUANTA, seed=11 + k,
                tan_beta=tan_beta, kappa=kappa, dz_min=b / per,
            )  # fmt: skip
            runs.append((w, info, time.perf_counter() - t0))
        r, c = z.shape[0] // 2, z.shape[1] // 2
        inner = np.zeros(z.shape, bool)
        inner[r - 3 : r + 4, c - 3 : c + 4] = True
        if mask:
            inner = mask[0]
            expected = 1.0 + 1.0 / (2.0 * math.pi * tan_beta**2)
            for (kappa, per), (w, info, _) in zip(STEPS, runs, strict=True):
                se = math.sqrt(np.sum(noise_variance(w, info["unit"])[inner]))
                se /= inner.sum()
                bias = 100 * (w[inner].mean() - expected)
                print(f"| {label}: interior mean less 1 + s**2 / (2 pi tan(beta)**2)"
                      f" | {kappa}, b/{per:g} | | | {bias:+.3f} +- {200 * se:.3f} % "
                      "| |")  # fmt: skip
        if label.startswith("flat"):
            exact = knothe_flat(void, roof, tan_beta, a)
            for (kappa, per), (w, info, _) in zip(STEPS, runs, strict=True):
                rms = systematic_rms(exact, w, info["unit"]) / exact.max()
                print(f"| {label}: against Knothe's closed form | "
                      f"{kappa}, b/{per:g} | {100 * rms:.3f} % | | | |")  # fmt: skip
        for k in range(len(STEPS) - 1):
            (w1, info, _), (w2, _, sec) = runs[k], runs[k + 1]
            unit, top = info["unit"], w2.max()
            cells = change(w1, w2, unit, top)
            mean = 100 * (w2 - w1)[inner].mean() / top
            se = 100 * math.sqrt(np.sum(noise_variance(w1 + w2, unit)[inner]))
            se /= inner.sum() * top
            steps = (f"{STEPS[k][0]}, b/{STEPS[k][1]:g} -> "
                     f"{STEPS[k + 1][0]}, b/{STEPS[k + 1][1]:g}")  # fmt: skip
            print(f"| {label} | {steps} | {cells[0]:.3f} / {cells[1]:.3f} % | "
                  f"{cells[2]:.3f} / {cells[3]:.3f} % | {mean:+.3f} +- "
                  f"{2 * se:.3f} % | {sec:.1f} |")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
