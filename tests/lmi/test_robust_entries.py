"""Robust certificates over matrix weights known per entry (`delaystab.lmi.robust`): a box
with an unstable corner is never certified and the worst-case search finds that corner; the
example file's certificate is proven and bound to it; the vertex count's growth is stated
and a box beyond `MAX_WORK` refused before any solve."""

import time
from fractions import Fraction

import pytest

from delaystab.certificates.robust import robust_system, verify_robust
from delaystab.exact_analysis.worst_case import worst_abscissa, worst_margin
from delaystab.lmi import robust
from delaystab.kernel import ROBUST_MAX_ORDER, robust_program
from delaystab.lmi.robust import certify_robust
from delaystab.lmi.search import Certifier
from delaystab.spec.network_file import load, loads
from delaystab.symbolic.uncertain import derive_uncertain

from conftest import DATA, EXAMPLES

CORNER = DATA / "robust" / "matrix_weight_unstable_corner.yaml"


def test_an_unstable_corner_of_the_entries_is_found_and_never_certified():
    """At w[1,1] = 3, w[1,2] = 0.8 the margin is 0.2532 s < the delay 0.3 s (the nominal's
    is 0.788 s): the abscissa search finds the corner unstable, the margin search finds the
    margin there, and the certified bound stays below it."""
    u = derive_uncertain(load(CORNER))
    hot = worst_abscissa(u, starts=0)
    assert hot.value > 0
    assert hot.point == {"w[R1-R2][1,1]": pytest.approx(3), "w[R1-R2][1,2]": pytest.approx(0.8)}
    low = worst_margin(u, starts=0)
    assert low.value == pytest.approx(0.2531641779, rel=1e-6)
    assert low.point["w[R1-R2][1,1]"] == pytest.approx(3)
    # at the file's box (factor r = 1) no functional is feasible and proven, whatever the
    # worst case found: the vertex LMIs themselves refuse it
    system = robust_system(u)
    for order in range(ROBUST_MAX_ORDER + 1):
        certifier = Certifier(system, robust_program, npoints=1, params={"order": order})
        assert not certifier.attempt([Fraction(1)]).verified


def test_the_examples_certificate_is_proven_and_about_the_file():
    """The certificate `delaystab certify examples/matrix_weight_entries.yaml --out` wrote
    (tests/data/robust/matrix_weight_entries.cert.json): the kernel proves it at the box's
    vertices, and it is the example's box and model, its delay bound covering the file's."""
    cert = DATA / "robust" / "matrix_weight_entries.cert.json"
    result = verify_robust(cert, EXAMPLES / "matrix_weight_entries.yaml")
    assert result.ok
    text = result.to_text()
    assert "w[R1-R2][1,2] in [0.4, 0.6]" in text and "w[R2-R3][2,2] in [0.9, 1.1]" in text


def test_a_certificate_of_another_box_is_not_about_the_example(tmp_path):
    """The same certificate against the example with a wider entry interval: refused."""
    text = (EXAMPLES / "matrix_weight_entries.yaml").read_text()
    wider = tmp_path / "wider.yaml"
    wider.write_text(text.replace("[[[1.8, 2.2], [0.4, 0.6]],\n                [[0.4, 0.6]",
                                  "[[[1.8, 2.2], [0.3, 0.6]],\n                [[0.3, 0.6]"))
    assert "[0.3, 0.6]" in wider.read_text()
    assert not verify_robust(DATA / "robust" / "matrix_weight_entries.cert.json", wider).ok


TWELVE = """
dof: 2
agents: [a, b, c]
coupling:
  scheme: self-delayed
  edges:
    - {between: [a, b], weight: {nominal: [[2, 0.5], [0.5, 1]], range: 10%}}
    - {between: [b, c], weight: {nominal: [[2, 0.5], [0.5, 1]], range: 10%}}
  pinning: {a: {nominal: [[1, 0.2], [0.2, 1]], range: 10%}}
delay: {tau: 0.2}
uncertainty:
  measurement: {all: [-0.1, 0.1]}
"""


def test_the_growth_is_stated_and_a_box_beyond_the_work_is_refused_before_solving():
    """12 parameters on 6 states, one delay: 2^12 = 4096 Jensen blocks of 18 rows, work
    4096 x 18^3 = 2.4 x 10^7 > MAX_WORK: refused in one line, at once."""
    u = derive_uncertain(loads(TWELVE, file="twelve.yaml"))
    t0 = time.perf_counter()
    notes = []
    report = certify_robust(u, note=notes.append)
    assert time.perf_counter() - t0 < 5
    assert notes == ["vertex blocks: " + "; ".join(g.text() for g in report.growth)]
    assert not report.ok and report.solves == 0 and report.certificate is None
    assert "2^12 = 4096 of 18 rows" in report.refused and "MAX_WORK" in report.refused
    assert "\n" not in report.refused
    jensen, wirtinger, legendre = report.growth
    assert (jensen.blocks, jensen.rows, jensen.work) == (4096, 18, 4096 * 18 ** 3)
    assert (wirtinger.blocks, wirtinger.rows) == (8192, 24)
    assert (legendre.blocks, legendre.rows) == (8192, 30)
    data = report.to_json()
    assert data["growth"][0] == {"functional": "Jensen", "order": 0, "parameters": 12,
                                 "delay_ends": 0, "blocks": 4096, "rows": 18,
                                 "work": 4096 * 18 ** 3,
                                 "seconds_per_solve": pytest.approx(jensen.seconds)}
    assert "vertex blocks: Jensen 2^12 = 4096 of 18 rows" in report.to_text()


def test_below_the_work_limit_it_is_solved(monkeypatch):
    """The limit is what refuses: raised above the box's work, the same solve runs."""
    u = derive_uncertain(load(DATA / "robust" / "scalar_interval.yaml"))
    monkeypatch.setattr(robust, "MAX_WORK", 1)
    assert "MAX_WORK" in certify_robust(u).refused
    monkeypatch.setattr(robust, "MAX_WORK", 10 ** 7)
    assert certify_robust(u).box_certified
