"""The continuum reference itself, in Knothe's local medium.

``tests/continuum_reference.py`` is what the engine is measured against on
real ground; here it is measured against what is known of its process:
Knothe's closed form on flat ground, volume, and the uniform lowering of a
uniform void under a uniform slope. Residuals are judged by the counting
noise of :func:`~continuum_reference.noise_variance`.
"""

import math

import numpy as np
import pytest
from continuum_reference import continuum_subsidence
from continuum_reference import knothe_flat
from continuum_reference import noise_variance
from continuum_reference import systematic_rms_between


def chi_square(w, exact, unit):
    """The residual's sum of squares over the noise's, and the 3-sigma half
    width of that ratio for pure counting noise (Gaussian per node)."""
    nv = noise_variance(exact, unit)
    ratio = np.sum((w - exact) ** 2) / np.sum(nv)
    return ratio, 3.0 * math.sqrt(2.0 * np.sum(nv**2)) / np.sum(nv)


@pytest.mark.parametrize("panel", [1, 5])
def test_flat_ground_is_knothes_trough(panel):
    # a point void and a 5 x 5 panel 100 m under flat ground, tan(beta) 1.5:
    # Knothe's trough of radius r = H / tan(beta), a Gaussian of variance
    # r**2 / (2 pi) per axis (4.2 cells), to the counting noise. The noise
    # bound is Poisson's, so the ratio lies a little below one (by the
    # capture probabilities, under 1 % here).
    a, tan_beta, depth = 6.0, 1.5, 100.0
    z = np.full((45, 45), 12.0)
    void = np.zeros(z.shape)
    lo = 22 - panel // 2
    void[lo : lo + panel, lo : lo + panel] = 2.0
    w, info = continuum_subsidence(
        z, void, 12.0 - depth, 5.0, a, quanta=400_000, seed=3, tan_beta=tan_beta
    )
    exact = knothe_flat(void, 12.0 - depth, tan_beta, a, surface=12.0)
    ratio, width = chi_square(w, exact, info["unit"])
    assert abs(ratio - 1.0) < width
    # the top-graded model is the same medium on flat ground
    top, _ = continuum_subsidence(
        z, void, 12.0 - depth, 5.0, a, quanta=400_000, seed=4, tan_beta=tan_beta,
        graded="top",
    )  # fmt: skip
    ratio, width = chi_square(top, exact, info["unit"])
    assert abs(ratio - 1.0) < width


def test_flat_ground_does_not_depend_on_the_steps():
    # on flat ground each step's variance is exact, so coarse steps give
    # Knothe's trough as well
    a, tan_beta, depth = 10.0, 1.0, 150.0
    z = np.zeros((41, 41))
    void = np.zeros(z.shape)
    void[20, 20] = 1.0
    w, info = continuum_subsidence(
        z, void, -depth, 5.0, a, quanta=200_000, seed=5, tan_beta=tan_beta,
        kappa=1.0, dz_min=20.0,
    )  # fmt: skip
    ratio, width = chi_square(w, knothe_flat(void, -depth, tan_beta, a), info["unit"])
    assert abs(ratio - 1.0) < width


def test_volume_is_conserved():
    # rough ground, voids at two depths, one panel reaching the grid's edge:
    # every quantum is captured in the grid or counted outside
    rng = np.random.default_rng(0)
    z = 30.0 * rng.random((30, 40))
    void = np.zeros(z.shape)
    void[5:15, 0:8] = 1.5
    void[18:26, 20:30] = 1.5
    roof = np.where(np.arange(40)[None, :] < 10, -80.0, -140.0)
    w, info = continuum_subsidence(
        z, void, roof, 5.0, 10.0, quanta=100_000, seed=6, tan_beta=1.2
    )
    assert info["outside"] > 0.05 * void.sum()
    assert w.sum() + info["outside"] == pytest.approx(void.sum(), rel=1e-12)


def test_uniform_void_under_a_uniform_slope_is_a_uniform_lowering():
    # a uniform void 3 m below the grid's foot, under a slope of 1
    # (a = 1 m), tan(beta) 2. The forward equation dp/dz = Laplacian(D p),
    # D = d / (2 pi tan(beta)**2) linear in x, keeps p uniform; the Ito
    # drift grad(D) carries the cavity downhill, and the surface, met at the
    # slope s, takes 1 + s**2 / (2 pi tan(beta)**2) of the void (1.040; the
    # top-graded medium's is 1 - s**2 / (2 pi tan(beta)**2), 0.960) over
    # the interior, uniformly to the counting noise. The interior lies three
    # of the trough's standard deviations (d / 5) from the sides and the
    # foot, and 0.6 d from the top (where the void beyond the grid is
    # missed, the drift being downhill)
    s, tan_beta = 1.0, 2.0
    z = np.tile(s * np.arange(48, dtype=float), (51, 1))
    w, info = continuum_subsidence(
        z, np.ones(z.shape), -3.0, 1.0, 1.0, quanta=600_000, seed=7,
        tan_beta=tan_beta,
    )  # fmt: skip
    inner = w[18:33, 4:25]
    nv = noise_variance(inner, info["unit"])
    expected = 1.0 + s**2 / (2.0 * math.pi * tan_beta**2)
    assert abs(inner.mean() - expected) < 3.0 * math.sqrt(nv.sum()) / inner.size
    # uniform: the spread over the interior is the counting noise
    ratio = np.sum((inner - inner.mean()) ** 2) / nv.sum()
    assert abs(ratio - 1.0) < 3.0 * math.sqrt(2.0 / inner.size)


def test_two_seeds_differ_by_the_counting_noise_alone():
    z = np.tile(0.3 * 10.0 * np.arange(40, dtype=float), (40, 1))
    void = np.zeros(z.shape)
    void[15:25, 15:25] = 1.0
    runs = [
        continuum_subsidence(
            z, void, -60.0, 5.0, 10.0, quanta=100_000, seed=seed, tan_beta=1.5
        )
        for seed in (1, 2)
    ]
    (w1, info), (w2, _) = runs
    assert not np.array_equal(w1, w2)
    unit = info["unit"]
    nv = noise_variance(w1 + w2, unit)
    floor = 3.0 * math.sqrt(math.sqrt(2.0 * np.sum(nv**2)) / nv.size)
    assert systematic_rms_between(w1, w2, unit) < floor


def test_the_result_does_not_depend_on_the_threads():
    z = np.tile(np.arange(20, dtype=float), (20, 1))
    void = np.zeros(z.shape)
    void[8:12, 8:12] = 1.0
    w = [
        continuum_subsidence(
            z, void, -30.0, 5.0, 5.0, quanta=20_000, seed=1, tan_beta=1.0,
            threads=k,
        )[0]  # fmt: skip
        for k in (1, 3)
    ]
    np.testing.assert_array_equal(w[0], w[1])


def test_graded_must_be_local_or_top():
    with pytest.raises(ValueError, match="graded"):
        continuum_subsidence(
            np.zeros((3, 3)), np.ones((3, 3)), -5.0, 1.0, tan_beta=1.0,
            graded="highest",
        )  # fmt: skip
