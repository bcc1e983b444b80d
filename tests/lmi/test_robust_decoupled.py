"""Decoupled robust certificates (`delaystab.lmi.robust.certify_robust` splitting the states'
coupling graph, `delaystab.kernel.robust_decoupled` proving the direct sum): the same
factor as the whole system for less work, blocks that differ limited by the weakest, and a
coupled system never split."""

from fractions import Fraction

import pytest

import delaystab.lmi.robust as robust
from delaystab.certificates.robust import verify_robust
from delaystab.lmi.robust import certify_robust, groups, growth, write_certificate
from delaystab.certificates.robust import robust_system
from delaystab.spec.network_file import load, loads
from delaystab.symbolic.uncertain import derive_uncertain

from conftest import DATA

PAIR = DATA / "robust" / "pinned_pair_2dof.yaml"
DIFFER = DATA / "robust" / "two_blocks_differ.yaml"


def _whole(monkeypatch, u):
    """The report of ``u`` certified as one block (the split switched off)."""
    with monkeypatch.context() as m:
        m.setattr(robust, "groups", lambda s: (tuple(range(s.n)),))
        return certify_robust(u)


def test_scalar_weights_split_the_joints_with_the_whole_systems_factor(monkeypatch, tmp_path):
    """Two pinned 2-DOF arms, a scalar weight in [0.8, 1.2]: the joints decouple into two
    identical blocks, solved once; the factor is the whole system's (within the bisection's
    tolerance), the work smaller, and `verify` proves it against the file."""
    u = derive_uncertain(load(PAIR))
    system = robust_system(u)
    assert groups(system) == ((0, 2), (1, 3))
    split, whole = certify_robust(u), _whole(monkeypatch, u)
    assert split.certificate["functional"] == "decoupled" and split.box_certified
    assert "functional" not in whole.certificate or whole.certificate["functional"] != "decoupled"
    assert float(split.factor) == pytest.approx(float(whole.factor), rel=3 * robust.RTOL)
    assert split.certificate["parts"][0] == split.certificate["parts"][1]   # solved once
    part = robust.restrict_robust(system, (0, 2))
    assert growth(part)[0].work * 2 < growth(system)[0].work
    assert "2 decoupled blocks of 2 states (1 distinct" in split.decoupled
    assert split.to_json()["decoupled"] == split.decoupled
    path = tmp_path / "pair.cert.json"
    assert write_certificate(split, path)
    checked = verify_robust(path, PAIR)
    assert checked.ok and checked.about
    assert "direct sum of 2 decoupled blocks" in checked.result.theorem["statement"]
    assert "w[a-b] in [0.8, 1.2]" in checked.result.theorem["statement"]


def test_blocks_that_differ_are_limited_by_the_weakest():
    """x1' = b x1(t - tau), b in [-1.2, -0.8] (margin 1.309 s) beside x2' = -2 x2(t - tau)
    (margin pi/4): the claim's factor is the least block's, the second's, and below pi/4."""
    u = derive_uncertain(load(DIFFER))
    report = certify_robust(u)
    cert = report.certificate
    assert cert["functional"] == "decoupled" and cert["groups"] == [[0], [1]]
    factors = [Fraction(p["factor"]) for p in cert["parts"]]
    assert factors[0] > factors[1] and report.factor == factors[1]
    alone = certify_robust(derive_uncertain(loads(
        "name: x2\nsystem:\n  A: [[0]]\n  delays:\n    - {B: [[-2]], tau: [0, 0.5]}\n",
        file="x2.yaml")))
    assert float(report.factor) == pytest.approx(float(alone.factor), rel=3 * robust.RTOL)
    assert report.certified_margin < 3.14159265 / 4


def test_one_cross_entry_keeps_the_system_whole():
    """The same two states with one coupling entry A[0][1] = 1/10: one block, not split."""
    text = DIFFER.read_text().replace("A: [[0, 0], [0, 0]]", "A: [[0, 0.1], [0, 0]]")
    u = derive_uncertain(loads(text, file="coupled.yaml"))
    assert groups(robust_system(u)) == ((0, 1),)
    report = certify_robust(u)
    assert report.certificate is not None and report.decoupled is None
    assert report.certificate.get("functional") != "decoupled"


def test_a_time_varying_delay_is_split_and_bound_to_its_rate(tmp_path):
    """The pair with tau(t) in [0, 0.3] s, |tau'| <= 0.5: split into time-varying blocks,
    proven against the file; a constant-delay part put in its place is not (its rates are
    not the whole's)."""
    text = PAIR.read_text().replace("tau: [0, 0.3]", "tau: {range: [0, 0.3], rate: 0.5}")
    model = tmp_path / "varying.yaml"
    model.write_text(text)
    report = certify_robust(derive_uncertain(load(model)))
    cert = report.certificate
    assert report.box_certified and cert["functional"] == "decoupled"
    assert {p["functional"] for p in cert["parts"]} == {"jensen-rcc-vertices"}
    path = tmp_path / "varying.cert.json"
    write_certificate(report, path)
    assert verify_robust(path, model).ok
    constant = certify_robust(derive_uncertain(load(PAIR))).certificate["parts"][0]
    mixed = dict(cert, parts=[constant, cert["parts"][1]],
                 factor=min(constant["factor"], cert["parts"][1]["factor"], key=Fraction))
    assert not robust.robust_check(mixed).verified
