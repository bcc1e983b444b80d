"""The crossings of the whole (not decomposed) system (`delaystab.exact_analysis.crossings`):
the root s = 0 seen through rounding is no crossing, and the whole system's stability set is
the one found block by block."""

import numpy as np
import pytest

import delaystab
from delaystab.exact_analysis.analysis import exact
from delaystab.exact_analysis.crossing_candidates import zero_root_point
from delaystab.exact_analysis.crossings import deflated, stability_intervals
from delaystab.exact_analysis.root_tendency import ray_of

#: four 6-DOF agents on a cross-coupled ring, four link delays: the disagreement does not
#: decouple, and M(phi) = A + sum B_k e^{-j phi c_k} is singular at the half period (z = -1,
#: a six-fold eigenvalue 0), where the branch of that eigenvalue is tangent to the axis
RING = """
name: four 6-DOF agents on a cross-coupled ring, four link delays
dof: 6
agents: [R1, R2, R3, R4]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [R1, R2], weight: 2.0, tau: 0.1}
    - {between: [R2, R3], weight: 2.0, tau: 0.2}
    - {between: [R3, R4], weight: 2.0, tau: 0.15}
    - {between: [R4, R1], weight: 2.0, tau: 0.25}
"""


@pytest.fixture(scope="module")
def ring():
    return delaystab.derive(delaystab.loads(RING))


def test_no_crossing_of_the_whole_system_is_the_zero_root(ring):
    st = stability_intervals(ring.numeric())
    assert all(c.scale <= st.scale_max or c.omega > 1e-3 for c in st.crossings), st.crossings
    for lo, hi in st.intervals:
        assert hi is None or hi <= st.scale_max or any(c.scale == hi for c in st.crossings)
    assert st.consistent
    # the block-by-block answer: stable for every constant delay
    blocks = exact(ring, roots=1, check=False).stability
    assert blocks.delay_independent
    assert st.intervals == blocks.intervals == ((0.0, None),)
    assert st.delay_independent


def test_the_zero_root_point_is_told_from_a_crossing(ring):
    dde = deflated(ring.numeric())
    ray = ray_of(dde)
    scale = np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs)
    half = 0.5 * ray.period
    M = dde.A + sum(B * np.exp(-1j * half * c) for B, c in zip(dde.Bs, ray.c))
    assert np.linalg.svd(M, compute_uv=False)[-1] < 1e-12 * scale       # singular at z = -1
    # the branch through 0 there moves along the axis: j omega at half + omega / kappa
    h = 1e-6
    Mh = dde.A + sum(B * np.exp(-1j * (half + h) * c) for B, c in zip(dde.Bs, ray.c))
    lam = np.linalg.eigvals(Mh)
    kappa = lam[np.argmin(np.abs(lam))].imag / h
    omega = 2e-5
    assert zero_root_point(dde, ray, half + omega / kappa, omega, scale)
    # a point far from any singular phase, or a frequency that is not small, is not
    assert not zero_root_point(dde, ray, 0.3 * ray.period, 2e-5, scale)
    assert not zero_root_point(dde, ray, half + 0.5 / kappa, 0.5, scale)


def test_a_genuine_crossing_is_kept():
    # x' = -x(t - tau) crosses at omega = 1, tau = pi / 2: nothing near s = 0 to confuse
    dde = delaystab.LinearDDE.from_matrices(np.array([[0.0]]), [(np.array([[-1.0]]), 1.0)])
    st = stability_intervals(dde, scale_max=4.0)
    assert abs(st.delay_margin - np.pi / 2) < 1e-12
