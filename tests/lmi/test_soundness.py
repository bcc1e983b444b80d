"""The soundness campaign: on 200 random stable systems (one and two delays, every criterion
of the hierarchy up to order 2, range and point claims), no certificate ever exceeds the
exact stability set; any violation is a bug in a criterion, not noise. (The search itself
also refuses such a certificate with a CertificationError, which would fail this test.)"""

import numpy as np
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from delaystab import LinearDDE
from delaystab.crossings import stability_intervals
from delaystab.lmi.table import certify


@st.composite
def stable_systems(draw):
    N = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 2 ** 32 - 1))
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(N, N))
    A -= (np.linalg.eigvals(A).real.max() + rng.uniform(0.1, 1.5)) * np.eye(N)
    B = rng.normal(size=(N, N)) * rng.uniform(0.2, 1.5)
    two = draw(st.booleans())
    delays = [(B, 1.0)]
    if two:
        delays = [(0.5 * B, 0.5), (0.5 * rng.normal(size=(N, N)), 1.0)]
    return LinearDDE.from_matrices(np.round(A, 3), [(np.round(b, 3), t) for b, t in delays])


@settings(max_examples=200, suppress_health_check=[HealthCheck.too_slow])
@given(stable_systems(), st.sampled_from([("jensen", None), ("wirtinger", None),
                                          ("bessel-legendre", 2)]))
def test_certified_never_exceeds_exact(dde, method):
    assume(not dde.has_consensus_mode)            # rounding can make A + sum B_k singular
    exact = stability_intervals(dde, check=False)
    assume(exact.intervals and exact.intervals[0][0] == 0.0)
    report = certify(dde, methods=[method], kinds=("range", "point"), tau_max=20.0)
    for row in report.rows:
        c = row.certificate
        if c is None:
            continue
        lo, hi = c.factors
        margin = exact.margin_scale
        assert margin is None or float(hi) < margin, (row.kind, float(hi), margin)
