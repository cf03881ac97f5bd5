"""Time in the method: Knothe's time function and ``[start, end)`` schedules.

The paper is kinematic; the package spreads subsidence over time with
Knothe's time function (:func:`knothe_fraction`), and voids and bedrock
drops over their schedules (:func:`interval_share`).
"""

from __future__ import annotations

import numpy as np

from landlab_subsidence._checks import finite_number

__all__ = ["check_interval", "interval_share", "knothe_fraction"]


def knothe_fraction(time_constant: float | None, dt: float) -> float:
    """Fraction of the subsidence still to come that appears in a step.

    Knothe's time function ``dw/dt = c (w_final - w)`` gives
    ``1 - exp(-c dt)``; with no time constant the subsidence is immediate.

    Examples
    --------
    >>> knothe_fraction(None, 5.0)
    1.0
    >>> round(knothe_fraction(0.5, 2.0), 6)
    0.632121
    """
    if time_constant is None:
        return 1.0
    return float(-np.expm1(-time_constant * dt))


def check_interval(t0, t1) -> tuple[float, float]:
    """``(t0, t1)`` as floats; raise unless both are finite and ``t0 <= t1``.

    Examples
    --------
    >>> check_interval(1, 2.5)
    (1.0, 2.5)
    >>> check_interval(3.0, 2.0)
    Traceback (most recent call last):
    ...
    ValueError: t1 must not be before t0, got [3.0, 2.0)
    """
    t0 = finite_number(t0, "t0")
    t1 = finite_number(t1, "t1")
    if t1 < t0:
        raise ValueError(f"t1 must not be before t0, got [{t0}, {t1})")
    return t0, t1


def interval_share(t0: float, t1: float, start: float, end: float) -> float:
    """The share of ``[start, end)`` that ``[t0, t1)`` covers.

    What is spread uniformly over ``[start, end)`` falls in ``[t0, t1)`` by
    this share.

    With ``end == start`` it happens at once, at ``start``: all of it falls
    in the interval that holds ``start``. The shares of consecutive
    intervals add up to the share of their union.

    Examples
    --------
    >>> interval_share(0.0, 3.0, start=2.0, end=6.0)
    0.25
    >>> interval_share(2.0, 3.0, start=2.0, end=2.0)
    1.0
    """
    if end == start:
        return 1.0 if t0 <= start < t1 else 0.0
    overlap = min(t1, end) - max(t0, start)
    return max(overlap, 0.0) / (end - start)
