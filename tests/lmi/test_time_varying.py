"""Time-varying delay criteria against shared/benchmarks/literature.md (G1)."""

import pytest

import delaystab
from delaystab.lmi.table import certify

from conftest import EXAMPLES

G1 = EXAMPLES / "benchmarks" / "gu_p192.yaml"


def tv(rate):
    report = certify(delaystab.derive(G1), kinds=("time-varying",), methods=[], rate=rate)
    return {r.method: r.tau_certified for r in report.rows}


@pytest.mark.parametrize("rate, jensen, wirtinger", [
    (0.1, 3.658, 4.703), (0.5, 2.337, 2.420), (0.8, 1.934, 2.137)])
def test_gu_p192_time_varying(rate, jensen, wirtinger):
    got = tv(rate)
    assert round(got["tv-jensen"], 3) >= jensen
    # the split functional (|tau'| <= mu) beats the augmented-Wirtinger row
    assert got["tv-wirtinger-split"] > wirtinger
    assert all(h < 6.172581 for h in got.values())


def test_unknown_rate():
    got = tv(None)
    assert round(got["tv-jensen"], 3) >= 1.868 and round(got["tv-wirtinger"], 3) >= 2.113
    assert "tv-wirtinger-split" not in got


def test_file_with_a_time_varying_delay_needs_a_time_varying_certificate(tmp_path):
    path = tmp_path / "ring.yaml"
    path.write_text("""
dof: 1
agents: [a, b, c, d]
coupling:
  edges: [{between: [a, b], weight: 1}, {between: [b, c], weight: 1},
          {between: [c, d], weight: 1}, {between: [d, a], weight: 1}]
delay: {max: 0.5, rate: 0.3}
""")
    report = certify(delaystab.derive(path), methods=[("jensen", None)], kinds=None)
    kinds = {r.kind for r in report.rows}
    assert "time-varying" in kinds and report.nominal_certified
    assert "time-varying" in report.nominal_by or "Jensen + RCC" in report.nominal_by
    assert all(r.rate == "3/10" for r in report.rows if r.kind == "time-varying")
