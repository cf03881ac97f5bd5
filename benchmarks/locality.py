"""How far ground beyond a trough's reach moves it, against resolution.

The random cases of ``tests/engine/test_locality.py`` (a small panel 80 to
160 m under rolling ground, a plateau, a pit or noise added beyond the
window its climb reaches plus two nodes), at node spacings of 10, 5 and
2.5 m: the largest change inside the reach, as a fraction of the peak, for
plates of one height (``cell_height`` 10 m at 10 m spacing, scaled with the
spacing) and Knothe's plates graded from the ground above (``tan_beta`` 2).
The change is the lattice's discretisation, whose steps the far ground
shifts (``docs/ground.md``, "Locality"): it falls as the trough is resolved.
With ``--datum`` the medium is given a datum (``MediumSpec``'s ``top`` 60 m
above the ground and ``band_floor`` 60 m below it, the far ground's change
kept within them): the reach is then that medium's, and the change should
be nil.

Usage::

    python benchmarks/locality.py [--seeds 12] [--datum]
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

from landlab_subsidence.engine import Medium
from landlab_subsidence.engine import MediumSpec
from landlab_subsidence.engine import Voids
from landlab_subsidence.engine import propagate_at

sys.path[:0] = [str(pathlib.Path(__file__).resolve().parents[1] / "tests")]

from locality_support import beyond  # noqa: E402
from locality_support import rolling  # noqa: E402


def change(seed, options, scale, kind, datum=False):
    """The largest change inside the reach, of the peak (None: no far ground)."""
    rng = np.random.default_rng(seed)
    spacing = 10.0 / scale
    shape = (64 * scale, 96 * scale)
    surface = 300.0 + rolling(shape, rng, rng.uniform(2.0, 30.0), scale)
    r0, r1 = int(rng.integers(18, 26)) * scale, int(rng.integers(30, 38)) * scale
    c0, c1 = int(rng.integers(18, 26)) * scale, int(rng.integers(30, 40)) * scale
    thickness = np.zeros(shape)
    thickness[r0:r1, c0:c1] = rng.uniform(1.0, 3.0)
    voids = Voids.from_arrays(thickness, 300.0 - rng.uniform(80.0, 160.0))
    kw = dict(options)
    cell_height = kw.pop("cell_height", None)
    if cell_height is not None:
        cell_height /= scale

    spec = None
    if datum:
        spec = MediumSpec(cell_height, top=surface.max() + 60.0,
                          band_floor=surface.min() - 60.0, **kw)  # fmt: skip

    def medium(ground):
        if spec is not None:
            return spec.over(ground, spacing)
        return Medium.over(ground, cell_height, spacing, **kw)

    m = medium(surface)
    win, _ = m.window(surface, m.shares(voids, surface))
    rows = slice(max(win.row0 - 2, 0), min(win.row0 + win.shape[0] + 2, shape[0]))
    cols = slice(max(win.col0 - 2, 0), min(win.col0 + win.shape[1] + 2, shape[1]))
    far = np.ones(shape, dtype=bool)
    far[rows, cols] = False
    if not far.any():
        return None
    changed = beyond(surface, far, rng, kind)
    if datum:
        changed = np.clip(changed, surface.min() - 60.0, surface.max() + 60.0)
    a = propagate_at(surface, voids, m).subsidence
    b = propagate_at(changed, voids, medium(changed)).subsidence
    return float(np.abs(a - b)[rows, cols].max() / a.max())


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=12)
    parser.add_argument("--datum", action="store_true")
    args = parser.parse_args()
    print("| medium | spacing (m) | trough sigma (cells) | largest change, of peak |")
    print("|---|---|---|---|")
    for name, options in (("cell_height 10 m at 10 m", {"cell_height": 10.0}),
                          ("tan_beta 2", {"tan_beta": 2.0})):  # fmt: skip
        for scale in (1, 2, 4):
            worst = max(
                (e for seed in range(args.seeds)
                 for kind in ("plateau", "pit", "noise")
                 if (e := change(seed, options, scale, kind, args.datum))
                 is not None),
                default=0.0,
            )  # fmt: skip
            # r = H / tan(beta) for 80 to 160 m, sigma = r / sqrt(2 pi)
            sigma = f"{1.6 * scale:.1f} to {3.2 * scale:.1f}" if "tan" in name else "-"
            print(f"| {name} | {10 / scale:g} | {sigma} | {worst:.2e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
