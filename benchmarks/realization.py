"""Seconds for a million quanta of the stochastic medium, next to the engine.

A 100 x 100 panel 200 plates down, in a 200^2 grid, flat and under hills of
6 plates (every rule), split into 10**6 quanta by ``realize``; the engine's
``propagate`` of the same void is timed in the same process for the ratio.

Usage::

    python benchmarks/realization.py
"""

import time

import numpy as np

from landlab_subsidence.engine import SURFACE_RULES
from landlab_subsidence.engine import propagate
from landlab_subsidence.engine import realize


def main():
    void = np.zeros((200, 200))
    void[50:150, 50:150] = 1.0
    x = np.mgrid[0:200, 0:200][1]
    for name, surface in (
        ("flat", np.zeros((200, 200))),
        ("hills", 3 * np.sin(x / 9.0)),
    ):
        for rule in SURFACE_RULES if name == "hills" else ("continuum",):
            propagate(surface, void, -200.0, 1.0, surface_rule=rule)
            start = time.perf_counter()
            propagate(surface, void, -200.0, 1.0, surface_rule=rule)
            engine = time.perf_counter() - start
            start = time.perf_counter()
            realize(surface, void, -200.0, 1.0, 10**6, seed=2, surface_rule=rule)
            seconds = time.perf_counter() - start
            print(
                f"{name:5} {rule:9}: 10**6 quanta {seconds:.2f} s "
                f"({seconds / engine:.1f} x the engine's propagate)"
            )


if __name__ == "__main__":
    main()
