"""Polygon validation in O(n log n): the same verdicts as the pairwise test.

:func:`as_polygon` refuses a polygon two of whose edges that share no vertex
meet. It used to test every edge against every other (minutes for 10^5
vertices); it now asks GEOS, and an STRtree for the edges that cross. The
pairwise test is kept here as the reference: on random polygons, simple and
not, both give the same verdict and name the same first pair of edges; a
polygon of 10^5 vertices is accepted, or refused naming the two edges that
were made to cross (its time is measured in benchmarks/fuzz.py).
"""

import numpy as np
import pytest

from landlab_subsidence.sources.geometry import as_polygon


def pairwise_crossing(poly):
    """The first pair (i, k), i < k, of edges sharing no vertex that meet, or None."""
    n = len(poly)
    q = np.roll(poly, -1, axis=0)

    def cross(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    for i in range(n):
        for k in range(i + 2, n if i > 0 else n - 1):
            a, b, c, d = poly[i], q[i], poly[k], q[k]
            d1, d2 = cross(a, b, c), cross(a, b, d)
            d3, d4 = cross(c, d, a), cross(c, d, b)
            if d1 * d2 > 0 or d3 * d4 > 0:
                continue
            if d1 == d2 == 0:  # collinear: they meet if they overlap
                axis = 0 if abs(b[0] - a[0]) >= abs(b[1] - a[1]) else 1
                if max(c[axis], d[axis]) < min(a[axis], b[axis]) or min(
                    c[axis], d[axis]
                ) > max(a[axis], b[axis]):
                    continue
            return i, k
    return None


def star(n, rng):
    """A star-shaped (so simple) polygon of n vertices around the origin."""
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = rng.uniform(1.0, 3.0, n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def test_random_polygons_get_the_pairwise_verdict():
    rng = np.random.default_rng(21)
    refused = accepted = 0
    for trial in range(400):
        n = int(rng.integers(3, 12))
        if trial % 2:
            poly = star(n, rng)
            if trial % 4 == 1:  # two vertices swapped: often not simple
                i, k = rng.choice(n, 2, replace=False)
                poly[[i, k]] = poly[[k, i]]
        else:  # small integers: touching vertices and collinear edges
            poly = rng.integers(0, 4, (n, 2)).astype(float)
        x, y = poly[:, 0], poly[:, 1]
        area = np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)
        if np.array_equal(poly[0], poly[-1]) or area == 0:
            continue  # closed by repetition or of zero area: other checks
        expected = pairwise_crossing(poly)
        if expected is None:
            as_polygon(poly)
            accepted += 1
        else:
            with pytest.raises(
                ValueError,
                match=rf"^polygon edges cross \(edges {expected[0]} and "
                rf"{expected[1]}\)",
            ):
                as_polygon(poly)
            refused += 1
    # both verdicts were tried many times
    assert refused > 50 and accepted > 50, (refused, accepted)


def wavy(n):
    """A simple, wavy ring of n vertices."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1000.0 + 50.0 * np.sin(37 * t)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def test_a_polygon_of_100k_vertices_is_validated():
    poly = wavy(100_000)
    out = as_polygon(poly, "plan polygon")
    np.testing.assert_array_equal(out, poly)  # counter-clockwise already
    poly[[100, 50_000]] = poly[[50_000, 100]]
    with pytest.raises(
        ValueError, match=r"^plan polygon edges cross \(edges 99 and 50000\)"
    ):
        as_polygon(poly, "plan polygon")


def test_repeated_vertices_are_still_refused():
    # a zero-length edge: GEOS calls the ring valid, the pairwise test does not
    poly = np.array([[0, 0], [2, 0], [2, 0], [2, 2], [0, 2]], dtype=float)
    assert pairwise_crossing(poly) is not None
    with pytest.raises(ValueError, match="edges cross"):
        as_polygon(poly)
