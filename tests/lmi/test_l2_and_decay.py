import pytest

import delaystab
from delaystab.lmi import verify
from delaystab.lmi.table import certify

from conftest import EXAMPLES


@pytest.mark.parametrize("path, order", [(EXAMPLES / "benchmarks" / "gu_p192.yaml", 3),
                                         (EXAMPLES / "paper_three_arms.yaml", 2)])
def test_l2_bound_is_above_and_close_to_the_exact_peak_gain(path, order):
    r = certify(delaystab.derive(path), methods=[("bessel-legendre", order)], kinds=("point",),
                l2=True, tau_max=1.0)
    row = next(row for row in r.rows if row.certificate is not None and row.certificate.extra.get("l2"))
    gamma, exact = row.certificate.extra["gamma"], row.certificate.extra["exact_gain"]
    assert exact <= gamma < exact * 1.001
    assert verify(row.certificate.to_json())[0].verified


def test_decay_rate_is_below_the_exact_rate():
    r = certify(delaystab.derive(EXAMPLES / "benchmarks" / "scalar_hayes.yaml"),
                methods=[("bessel-legendre", 2)], kinds=("point",), decay=0.1)
    rows = [row for row in r.rows if row.decay is not None]
    assert len(rows) == 2 and all(row.certificate is not None for row in rows)
    best, at = rows
    from delaystab.spectrum import rightmost_roots
    dde = delaystab.derive(EXAMPLES / "benchmarks" / "scalar_hayes.yaml").numeric()
    exact = -rightmost_roots(dde, k=1).spectral_abscissa
    assert 0.9 * exact < best.decay <= exact
    h = at.certificate.tau_certified
    assert -rightmost_roots(dde, k=1, taus=[h]).spectral_abscissa >= 0.1
    for row in rows:
        v = verify(row.certificate.to_json())[0]
        assert v.verified and "decays at least like e^(-" in v.claim
