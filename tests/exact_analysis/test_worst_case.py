"""The worst case of an uncertainty box (`delaystab.exact_analysis.worst_case`): the scalar
closed form x' = -a x + b x(t - tau), b in an interval, and a box with an unstable point that
the search must find."""

import math

import pytest

from delaystab.exact_analysis.worst_case import worst_abscissa, worst_case, worst_margin
from delaystab.spec.network_file import load, loads
from delaystab.symbolic.uncertain import derive_uncertain

from conftest import DATA


def margin(a, c):
    """x' = -a x - c x(t - tau), c > a >= 0: the exact delay margin arccos(-a/c)/sqrt(c^2-a^2)."""
    return math.acos(-a / c) / math.sqrt(c * c - a * a)


SCALAR = """
system:
  A: [[{a}]]
  delays:
    - {{B: [[{{range: [{lo}, {hi}]}}]], tau: [0, {tau}]}}
"""


@pytest.mark.parametrize("a, lo, hi", [(1, -3, -1.2), (0.5, -2, -1), (0, -1.5, -0.5)])
def test_the_worst_margin_is_the_closed_form_at_the_largest_gain(a, lo, hi):
    u = derive_uncertain(loads(SCALAR.format(a=-a, lo=lo, hi=hi, tau=1), file="s.yaml"))
    w = worst_margin(u, starts=2)
    assert w.value == pytest.approx(margin(a, -lo), rel=1e-7)
    assert w.point["B1[1,1]"] == pytest.approx(lo)


def test_a_box_with_an_unstable_vertex_is_found_unstable():
    """b = -3, tau = 1 > 0.6755: the vertex the search must find."""
    u = derive_uncertain(load(DATA / "robust" / "scalar_unstable_vertex.yaml"))
    w = worst_abscissa(u, starts=2)
    assert w.unstable and w.value > 0.2
    assert w.point == pytest.approx({"B1[1,1]": -3.0, "tau[1]": 1.0})


def test_a_weight_interval_making_one_vertex_unstable_is_found():
    """The self-delayed ring of six (zeta' = -L zeta(t - tau), margin pi / (2 lambda_max(L)),
    lambda_max = 4 w): at tau = 0.3 stable for w < pi / 2.4 = 1.309, so w in [0.8, 1.4]
    holds an unstable vertex, w = 1.4 (the zero root of the consensus mode excluded)."""
    edges = "\n".join(f"    - {{between: [A{i}, A{i % 6 + 1}], weight: {{range: [0.8, 1.4]}}}}"
                      for i in range(1, 7))
    text = f"dof: 1\nagents: [A1, A2, A3, A4, A5, A6]\ncoupling:\n  scheme: self-delayed\n" \
           f"  edges:\n{edges}\ndelay: {{tau: 0.3}}\n"
    u = derive_uncertain(loads(text, file="ring.yaml"))
    w = worst_abscissa(u, starts=0)
    assert w.unstable
    assert all(v == pytest.approx(1.4) for v in w.point.values())


def test_a_stable_box_reports_no_unstable_point():
    result = worst_case(load(DATA / "robust" / "scalar_interval.yaml"))
    assert result.ok and not result.abscissa.unstable
    assert math.isinf(result.margin.value)      # |b| < a: stable for every delay
    assert result.to_json()["margin"]["value"] is None
