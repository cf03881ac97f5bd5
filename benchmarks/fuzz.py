"""The seeded fuzz of issue 21 over more seeds than ``make test`` runs.

Each seed draws 1,000 scenario mutations and 400 broken files (DEMs, plans,
surveys, members files) with ``tests/fuzz_support.py`` and runs them in two
worker processes, each case under a time limit and a memory limit. It prints
the counts: cases, clean errors (the package's own one-line errors), valid
cases, runs (cases built, stepped or written), raw exceptions and hangs, and
then each raw exception and hang with its case. First it times the
validation of a plan polygon of 100,000 vertices (simple, and with two
vertices swapped so that its edges cross): it took over 300 s when every
edge was tested against every other.

Usage::

    python benchmarks/fuzz.py [first seed] [seeds]   # seeds 1..5 by default
"""

from __future__ import annotations

import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests")]

from fuzz_support import counts  # noqa: E402
from fuzz_support import make_cases  # noqa: E402
from fuzz_support import report  # noqa: E402
from fuzz_support import run_cases  # noqa: E402


def polygon_timing(n: int = 100_000) -> None:
    """Print how long :func:`as_polygon` takes on a polygon of ``n`` vertices."""
    import numpy as np

    from landlab_subsidence.sources.geometry import as_polygon

    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1000.0 + 50.0 * np.sin(37 * t)
    poly = np.c_[r * np.cos(t), r * np.sin(t)]
    for what in ("simple", "crossing"):
        if what == "crossing":
            poly[[100, n // 2]] = poly[[n // 2, 100]]
        start = time.perf_counter()
        try:
            as_polygon(poly)
            verdict = "accepted"
        except ValueError as err:
            verdict = f"refused ({err})"
        seconds = time.perf_counter() - start
        print(f"polygon of {n} vertices, {what}: {verdict} in {seconds:.3f} s")


def main(argv: list[str]) -> int:
    polygon_timing()
    first = int(argv[0]) if argv else 1
    seeds = int(argv[1]) if len(argv) > 1 else 5
    total: dict[str, int] = {}
    bad = []
    for seed in range(first, first + seeds):
        start = time.perf_counter()
        cases = make_cases(seed)
        outcomes = run_cases(cases)
        found = counts(cases, outcomes)
        seconds = time.perf_counter() - start
        print(
            f"seed {seed}: "
            + ", ".join(f"{k} {v}" for k, v in found.items())
            + f" ({seconds:.0f} s)",
            flush=True,
        )
        for key, n in found.items():
            total[key] = total.get(key, 0) + n
        if report(outcomes):
            bad.append(f"seed {seed}:\n{report(outcomes)}")
    print("all seeds: " + ", ".join(f"{k} {v}" for k, v in total.items()))
    for lines in bad:
        print(lines)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
