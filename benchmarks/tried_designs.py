"""Two designs tried for issue 29's open figures, measured against the engine.

Neither is the engine's: each replaces one of its climbs, in this process
only, by a numpy version of the design, and prints the engine's figures
next to the design's (``docs/ground.md``, "Locality", and
``docs/benchmarks.md``, "Knothe's graded plates", give what they showed).
They reach into the engine's private climbs
(``migration._fast_band``, ``_continuum_march``, ``local_climb``), as of
the commit that added this script.

``band``: the relief band as the lattice's own two-plate steps (node to
corner and back, ``[1/4, 1/2, 1/4]`` per axis), a cell capturing every two
plates by the ``"continuum"`` rule's fraction taken in units of two plates,
instead of one plate a step on the node lattice (``[1/8, 3/4, 1/8]``). The
band's start then changes nothing where no cell captures, which is the
larger part of what far ground does to a trough under plates of one height.
Printed: the locality figure of ``benchmarks/locality.py`` (``--seeds``
random cases, plateau, pit and noise), then the real-ground checks of
``tests/engine/test_real_ground.py`` it would have to keep (subsidence
against the continuum's Monte Carlo, displacement against its closed form).

``split``: the deep part of Knothe's medium graded from the ground above
(below the band) as a laterally uniform climb (each step's spread under the
window's lowest ground, a convolution an FFT could take at once) and then
the laterally varying rest, marched in as few steps as it fits in
(``Lie``), or the uniform part halved either side of it (``Strang``), in
one to four chunks of the deep plates. Printed: its difference from the
engine's march on the four Knothe DEM cases of the real-ground tests.

Usage::

    python benchmarks/tried_designs.py band [--seeds 6]
    python benchmarks/tried_designs.py split
"""

from __future__ import annotations

import argparse
import contextlib
import math
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests"), str(ROOT / "tests" / "engine"),
                str(ROOT / "benchmarks")]  # fmt: skip

import locality  # noqa: E402
from continuum_reference import continuum_subsidence  # noqa: E402
from continuum_reference import systematic_rms  # noqa: E402
from locality_support import rolling  # noqa: E402
from test_real_ground import dem_case  # noqa: E402
from test_real_ground import fine_steps  # noqa: E402
from test_real_ground import knothe_dem_case  # noqa: E402
from test_real_ground import slope_case  # noqa: E402
from test_real_ground import strip_under_slope  # noqa: E402

import landlab_subsidence.engine.migration as migration  # noqa: E402
from landlab_subsidence.engine import Medium  # noqa: E402
from landlab_subsidence.engine import Voids  # noqa: E402
from landlab_subsidence.engine import propagate  # noqa: E402
from landlab_subsidence.engine import propagate_at  # noqa: E402
from landlab_subsidence.engine.lattice import band_capture_fraction  # noqa: E402
from landlab_subsidence.engine.lattice import climb_up  # noqa: E402
from landlab_subsidence.engine.lattice import local_step  # noqa: E402
from landlab_subsidence.engine.lattice import ring_loss  # noqa: E402


def _even_summit(level):
    # a cell at `level` has captured all of its cavity two plates above it
    top = int(math.ceil(float(level.max()) + 1.0))
    return top + top % 2


def _place_even(nodes, shares, plate):
    # (a void on an odd plate enters a plate early: the cases here have none
    # in the band)
    migration._place(nodes, shares, plate)
    migration._place(nodes, shares, plate + 1)


def _lattice_pair(plan, nodes, plate):
    # plates of one height: the lattice's two half steps, node to corner and back
    corners, _, _ = climb_up(nodes, grow=True)
    lost = ring_loss(corners)
    nodes, _, _ = climb_up(corners, grow=False)
    return nodes, lost


def _graded_pair(plan, nodes, plate):
    # graded from the ground above: each cell its own share of the spread
    ratio = plan.medium.spread_ratio(plan.ground, plate, plate + 2)
    return local_step(nodes, ratio, 2)


def two_plate_climb(plan, shares, compiled=True):
    """The climb to the summit two plates a step, capturing every two plates
    from the band's start (``compiled`` is ``local_climb``'s, unused)."""
    level, start = plan.level, plan.medium.band_start
    pair = _lattice_pair if plan.ground is None else _graded_pair
    nodes, w = np.zeros(level.shape), np.zeros(level.shape)
    lost, summit = 0.0, _even_summit(level)
    plate = plan.first - plan.first % 2
    while True:
        _place_even(nodes, shares, plate)
        if plate >= start:
            kept = band_capture_fraction(plate / 2.0, level / 2.0)
            w += kept * nodes
            nodes -= kept * nodes
            if plate >= summit:
                break
        nodes, gone = pair(plan, nodes, plate)
        lost += gone
        plate += 2
    return w, None, None, lost


@contextlib.contextmanager
def two_plate_bands():
    saved = migration._fast_band, migration._continuum_march, migration.local_climb
    migration._fast_band = lambda plan, shares, method: two_plate_climb(plan, shares)
    migration._continuum_march = two_plate_climb
    migration.local_climb = two_plate_climb
    try:
        yield
    finally:
        migration._fast_band, migration._continuum_march, migration.local_climb = saved


@contextlib.contextmanager
def two_plate_bands_on_whole_pairs():
    """The two-plate band, and plates of one height anchored at a whole number
    of plate pairs above elevation 0 (the lowest such at or above the highest
    node): where the plates fall then depends on no ground at all."""
    over = Medium.over.__func__

    def paired(cls, surface, cell_height, spacing=1.0, **kw):
        if cell_height is not None and kw.get("top") is None:
            pair = 2.0 * cell_height
            kw["top"] = pair * math.ceil(float(np.max(surface)) / pair)
        return over(cls, surface, cell_height, spacing, **kw)

    Medium.over = classmethod(paired)
    try:
        with two_plate_bands():
            yield
    finally:
        Medium.over = classmethod(over)


def raised(seed, shift):
    """The largest change of one of ``benchmarks/locality.py``'s troughs (10 m
    plates and nodes) when the whole problem is raised by ``shift``."""
    rng = np.random.default_rng(seed)
    shape = (64, 96)
    surface = 300.0 + rolling(shape, rng, rng.uniform(2.0, 30.0), 1)
    r0, r1 = int(rng.integers(18, 26)), int(rng.integers(30, 38))
    c0, c1 = int(rng.integers(18, 26)), int(rng.integers(30, 40))
    thickness = np.zeros(shape)
    thickness[r0:r1, c0:c1] = rng.uniform(1.0, 3.0)
    roof = 300.0 - rng.uniform(80.0, 160.0)
    w = [
        propagate_at(surface + up, Voids.from_arrays(thickness, roof + up),
                     Medium.over(surface + up, 10.0, 10.0)).subsidence
        for up in (0.0, shift)
    ]  # fmt: skip
    return float(np.abs(w[1] - w[0]).max() / w[0].max())


def band(seeds: int) -> None:
    designs = (("engine", contextlib.nullcontext), ("two-plate band", two_plate_bands))
    print("| medium | spacing (m) | engine | two-plate band | two-plate band, "
          "anchored at whole plate pairs |")  # fmt: skip
    print("|---|---|---|---|---|")
    for name, options in (("cell_height 10 m at 10 m", {"cell_height": 10.0}),
                          ("tan_beta 2", {"tan_beta": 2.0})):  # fmt: skip
        for scale in (1, 2):
            worst = []
            paired = ("paired", two_plate_bands_on_whole_pairs)
            for _, design in designs + ((paired,) if "cell" in name else ()):
                with design():
                    worst.append(max(
                        (e for seed in range(seeds)
                         for kind in ("plateau", "pit", "noise")
                         if (e := locality.change(seed, options, scale, kind))
                         is not None),
                        default=0.0,
                    ))  # fmt: skip
            cells = [f"{e:.2e}" for e in worst] + ["-"] * (3 - len(worst))
            print(f"| {name} | {10 / scale:g} | " + " | ".join(cells) + " |",
                  flush=True)  # fmt: skip

    # what anchoring at whole plate pairs gives up: the whole problem raised
    # by a fraction of a pair no longer gives the same trough
    print("\n| raised by (m), plates of 10 m anchored at whole pairs | largest "
          "change, of peak |")  # fmt: skip
    print("|---|---|")
    with two_plate_bands_on_whole_pairs():
        for shift in (2.5, 5.0, 7.5, 10.0, 20.0):
            worst = max(raised(seed, shift) for seed in range(seeds))
            print(f"| {shift:g} | {worst:.2e} |", flush=True)

    print("\n| real-ground check | engine | two-plate band |")
    print("|---|---|---|")

    def both(label, measure, *args):
        values = []
        for _, design in designs:
            with design():
                values.append(measure(*args))
        print(f"| {label} | " + " | ".join(f"{v:.2f} %" for v in values) + " |",
              flush=True)  # fmt: skip

    def interior_error(z, void, roof, inner):
        w = propagate(z, void, roof, 1.0).subsidence
        return 100 * np.abs(w[inner] - 1.0).max()

    def rms(ref, unit, run, *args):
        return 100 * systematic_rms(run(*args).subsidence, ref, unit) / ref.max()

    def displacement_error(slope, depth):
        u, reference = strip_under_slope(slope, depth)
        return 100 * np.abs(u - reference).max() / np.abs(reference).max()

    for slope in (0.5, 1.5, 6.0):
        both(f"uniform slope {slope}: largest interior error", interior_error,
             *slope_case(slope))  # fmt: skip
    for name in ("DEM_10m.asc", "hugo_site_filled.asc", "fractal"):
        z, void, roof, b, a = dem_case(name)
        ref, info = continuum_subsidence(
            z, void, roof, b, a, quanta=1_000_000, seed=7, **fine_steps(b)
        )
        both(f"{name}, plates of one height: rms to the continuum", rms, ref,
             info["unit"], propagate, z, void, roof, b, a)  # fmt: skip
    for name in ("DEM_10m.asc", "fractal"):
        z, void, roof, b, a, tan_beta = knothe_dem_case(name)
        ref, info = continuum_subsidence(
            z, void, roof, b, a, quanta=1_000_000, seed=7, tan_beta=tan_beta
        )
        medium = Medium.over(z, None, a, tan_beta=tan_beta)
        both(f"{name}, tan beta 1: rms to the local continuum", rms, ref,
             info["unit"], propagate_at, z, Voids.from_arrays(void, roof),
             medium)  # fmt: skip
    for slope in (0.25, 1.0, 3.0):
        for depth in (100, 200):
            both(f"displacement, slope {slope}, {depth} plates: largest error",
                 displacement_error, slope, depth)  # fmt: skip


def split_climb(plan, shares, chunks=1, strang=False):
    """The deep graded climb as a uniform part and the laterally varying rest."""
    medium, level, ground = plan.medium, plan.level, plan.ground
    start, summit, shape = medium.band_start, plan.summit, level.shape
    low = np.array([float(ground.min())])
    nodes, w = np.zeros(shape), np.zeros(shape)
    lost, marched = 0.0, 0
    deep = list(range(plan.first, start, 2))
    bounds = np.linspace(0, len(deep), chunks + 1).astype(int)

    def uniform(nodes, steps, bases, fraction, place):
        gone = 0.0
        for plate, base in zip(steps, bases, strict=True):
            if place:
                migration._place(nodes, shares, plate)
            nodes, out = local_step(nodes, np.full(shape, fraction * base), 2)
            gone += out
        return nodes, gone

    for j in range(chunks):
        steps = deep[bounds[j] : bounds[j + 1]]
        bases = [float(medium.spread_ratio(low, p, p + 2)[0]) for p in steps]
        rest = [medium.spread_ratio(ground, p, p + 2) - b
                for p, b in zip(steps, bases, strict=True)]  # fmt: skip
        nodes, gone = uniform(nodes, steps, bases, 0.5 if strang else 1.0, True)
        lost += gone
        # the rest in as few steps as it fits in (each cell's ratio at most 1)
        held = np.zeros(shape)
        for part in rest + [None]:
            if part is None or (held + part).max() > 1.0:
                if held.any():
                    nodes, gone = local_step(nodes, held, 2)
                    lost += gone
                    marched += 1
                held = np.zeros(shape)
            if part is not None:
                held = held + part
        if strang:
            nodes, gone = uniform(nodes, steps, bases, 0.5, False)
            lost += gone
    plate = start if deep else plan.first
    while True:
        migration._place(nodes, shares, plate)
        kept = band_capture_fraction(plate, level)
        w += kept * nodes
        nodes -= kept * nodes
        if plate >= summit:
            break
        ratio = medium.spread_ratio(ground, plate, plate + 1)
        nodes, gone = local_step(nodes, ratio, 1)
        lost += gone
        plate += 1
    split_climb.counts = (len(deep), marched)
    return w, None, None, lost


def split() -> None:
    print("| DEM, tan beta, depth | design | chunks | deep steps, marched | "
          "rms to the march (of peak) | largest |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    names = ("DEM_10m.asc", "hugo_site_filled.asc", "fractal")
    cases = [(name, 1.0, 200.0) for name in names]
    for name, tan_beta, depth in cases + [("DEM_10m.asc", 1.5, 300.0)]:
        z, void, roof, _, a, tan_beta = knothe_dem_case(name, tan_beta, depth)
        voids = Voids.from_arrays(void, roof)
        medium = Medium.over(z, None, a, tan_beta=tan_beta)
        march = propagate_at(z, voids, medium).subsidence
        peak = march.max()
        saved = migration.local_climb
        for strang in (False, True):
            for chunks in (1, 2, 4):
                migration.local_climb = (
                    lambda plan, shares, compiled=True, c=chunks, s=strang:
                    split_climb(plan, shares, c, s)
                )  # fmt: skip
                try:
                    w = propagate_at(z, voids, medium).subsidence
                finally:
                    migration.local_climb = saved
                deep, marched = split_climb.counts
                rms = 100 * np.sqrt(np.mean((w - march) ** 2)) / peak
                largest = 100 * np.abs(w - march).max() / peak
                design = "Strang" if strang else "Lie"
                print(f"| {name}, {tan_beta:g}, {depth:g} m | {design} | {chunks} "
                      f"| {deep}, {marched} | {rms:.2f} % | {largest:.1f} % |",
                      flush=True)  # fmt: skip


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("design", choices=("band", "split"))
    parser.add_argument("--seeds", type=int, default=6)
    args = parser.parse_args()
    if args.design == "band":
        band(args.seeds)
    else:
        split()
    return 0


if __name__ == "__main__":
    sys.exit(main())
