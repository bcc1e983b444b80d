"""Robust certificates (`delaystab.lmi.robust`): never above the worst case found, never for
a box with an unstable point, and every sample of a certified box stable by the exact
analysis."""

import math

import numpy as np
import pytest

from delaystab.exact_analysis.spectrum import spectral_abscissa
from delaystab.exact_analysis.worst_case import worst_margin
from delaystab.certificates.robust import verify_robust
from delaystab.lmi.robust import certify_robust, write_certificate
from delaystab.spec.network_file import load, loads
from delaystab.symbolic.uncertain import derive_uncertain

from conftest import DATA


def test_the_scalar_closed_form_is_not_certified_beyond_its_exact_margin():
    """x' = -x + b x(t - tau), b in [-3, -1.2]: exact robust margin arccos(-1/3)/sqrt(8) =
    0.6755 s at b = -3; the box asks tau in [0, 1]: never certified."""
    u = derive_uncertain(load(DATA / "robust" / "scalar_unstable_vertex.yaml"))
    exact = math.acos(-1 / 3) / math.sqrt(8)
    report = certify_robust(u, worst=worst_margin(u, starts=2))
    assert not report.box_certified and not report.ok
    assert 0.5 * exact < report.certified_margin < exact
    assert report.gap == pytest.approx(report.certified_margin / exact, rel=1e-6)


def test_a_delay_independent_scalar_box_is_certified():
    u = derive_uncertain(load(DATA / "robust" / "scalar_interval.yaml"))
    report = certify_robust(u)
    assert report.box_certified and report.theorem["vertices"] == 2


def test_the_seed_with_measurement_errors_is_certified_for_every_delay():
    """The seed's arms, independent link delays, +-20 % measurement gain on every agent:
    the consensus functional in y = Delta x proves every constant delay; the worst case
    found has no finite margin either (ratio 1)."""
    u = derive_uncertain(load(DATA / "robust" / "seed_measurement.yaml"))
    report = certify_robust(u, worst=worst_margin(u, starts=0))
    assert report.box_certified and math.isinf(report.certified_margin)
    assert math.isinf(report.worst.value) and report.gap == 1.0
    assert "consensus subspace" in report.theorem["statement"]


@pytest.mark.parametrize("change, words", [
    ("scheme: self-delayed", "cross-coupled network only"),
    ("weight: {range: [1.8, 2.2]}", "measurement gain errors"),
])
def test_a_consensus_mode_beyond_measurement_errors_is_refused_in_one_line(change, words):
    text = (DATA / "robust" / "seed_measurement.yaml").read_text()
    text = text.replace("scheme: cross-coupled", change) if "scheme" in change else \
        text.replace("weight: 2.0", change, 1)
    u = derive_uncertain(loads(text, file="x.yaml"))
    report = certify_robust(u)
    assert not report.ok and "consensus" in report.refused and words in report.refused
    assert "\n" not in report.refused


@pytest.fixture(scope="module")
def pinned():
    """The pinned self-delayed line's robust report (its Wirtinger certificate: 64 vertex
    blocks, about 30 s), shared by the tests that read it."""
    u = derive_uncertain(load(DATA / "robust" / "pinned_self_delayed.yaml"))
    return u, certify_robust(u)


def test_every_sample_of_a_certified_box_is_stable(pinned):
    """The pinned self-delayed line: certified over its box; every vertex and random point of
    the parameters, at delays anywhere in the certified bounds, has a negative exact
    spectral abscissa."""
    u, report = pinned
    assert report.box_certified
    bounds = [h for _, h in report.bounds]
    rng = np.random.default_rng(1)
    params = u.uncertainty.matrix_parameters
    points = list(u.uncertainty.vertices(params))
    points += [{p.name: float(p.lo + (p.hi - p.lo) * rng.random()) for p in params}
               for _ in range(10)]
    for point in points:
        for taus in ([0.0] * len(bounds), bounds, list(rng.random(len(bounds)) * bounds)):
            dde = u.at(point).with_delays(taus) if min(taus) > 0 else _folded(u.at(point), taus)
            assert spectral_abscissa(dde) < 0, (point, taus)


def _folded(dde, taus):
    from delaystab.model.dde import DelayTerm, LinearDDE
    from delaystab.model.delay import Delay
    A = dde.A + sum(t.B for t, tau in zip(dde.terms, taus) if tau == 0)
    terms = tuple(DelayTerm(t.B, Delay(tau)) for t, tau in zip(dde.terms, taus) if tau > 0)
    return LinearDDE(A=A, terms=terms)


def test_verify_proves_it_and_binds_it_to_its_file(tmp_path, pinned):
    file = DATA / "robust" / "pinned_self_delayed.yaml"
    report = pinned[1]
    path = tmp_path / "robust.json"
    assert write_certificate(report, path)
    alone = verify_robust(path)
    assert alone.ok and alone.about is None
    assert verify_robust(path, file).ok
    other = verify_robust(path, DATA / "robust" / "pinned_weights.yaml")
    assert not other.ok and other.about is False


def test_the_moment_functionals_close_the_scalar_gap_to_a_tenth():
    """x' = -x + b x(t - tau), b in [-3, -1.2]: Jensen certifies 0.834 x the exact robust
    margin; Wirtinger and N = 2 (tried after it, the best kept) reach >= 0.9 x, never above
    it, and the report says which functional it kept and what each reached."""
    u = derive_uncertain(load(DATA / "robust" / "scalar_unstable_vertex.yaml"))
    exact = math.acos(-1 / 3) / math.sqrt(8)
    report = certify_robust(u, worst=worst_margin(u, starts=2))
    assert 0.9 * exact <= report.certified_margin < exact
    assert report.order >= 1 and report.vertices == 4
    tried = {o: r for o, r, _ in report.tried}
    assert tried[0] is not None and tried[report.order] > tried[0]
    data = report.to_json()
    assert data["functional"] in ("Wirtinger", "Bessel-Legendre N=2")
    assert [t["order"] for t in data["tried"]][:2] == [0, 1]
    assert "functionals: Jensen" in report.to_text()


# --------------------------------------------------------------- time-varying delays

def _scalar(a, b, tau) -> str:
    """x' = a x + b x(t - tau(t)) as a raw system file (b a number or an interval)."""
    return (f"name: scalar\nsystem:\n  A: [[{a}]]\n  delays:\n    - {{B: [[{b}]], "
            f"tau: {tau}}}\n")


def _certified(text) -> float:
    report = certify_robust(derive_uncertain(loads(text, file="s.yaml")))
    assert report.certificate is not None, report.to_text()
    return report.certified_margin


def test_a_time_varying_delay_is_certified_below_the_three_halves_and_the_constant_margin():
    """x' = -x(t - tau(t)): for delays varying at any rate the sharp bound is tau_max < 3/2
    (Myshkis 1949, Yorke 1970, the "3/2-stability" theorem: J. I. Stavroulakis, "Stability
    and oscillation of linear delay differential equations", arXiv, its sharp 3/2
    constant); for a constant delay the exact margin pi/2. The certified bound never
    exceeds them, and it does not grow with the rate."""
    unbounded = _certified(_scalar(0, -1, "{range: [0, 1], rate: unbounded}"))
    assert 1.0 < unbounded < 1.5
    previous = math.inf
    for mu in (0, 0.1, 0.5, 0.9, 2):
        bound = _certified(_scalar(0, -1, f"{{range: [0, 1], rate: {mu}}}"))
        assert unbounded * (1 - 2e-3) <= bound < math.pi / 2
        assert bound <= previous * (1 + 2e-3)
        previous = bound


def test_a_rate_of_zero_certifies_no_more_than_the_constant_delay_claim():
    """Rate 0 is a constant delay: the time-varying functional (Jensen + reciprocally
    convex) certifies no more than the constant-delay robust claim (the best of Jensen,
    Wirtinger, Bessel-Legendre N=2) on the scalar boxes, and both stay below the exact
    robust margin arccos(-a/c)/sqrt(c^2 - a^2) (x' = -a x + b x(t - tau), c the largest
    |b|)."""
    for a, lo, hi in ((1, -3, -1.2), (0, -1.5, -0.5)):
        b = f"{{range: [{lo}, {hi}]}}"
        c = -lo
        exact = math.acos(-a / c) / math.sqrt(c * c - a * a)
        constant = _certified(_scalar(-a, b, "[0, 1]"))
        varying = _certified(_scalar(-a, b, "{range: [0, 1], rate: 0}"))
        assert varying <= constant * (1 + 2e-3) and constant < exact


def test_a_time_varying_box_whose_constant_version_is_unstable_is_never_certified():
    """b in [-3, -1.2], tau(t) in [0, 1]: unstable at b = -3 for the constant delay 1 >
    0.6755 s (exact), so at every rate the box is not certified, its certified bound below
    the exact constant margin, and the worst case (constant delays) is marked as an upper
    bound of the time-varying margin."""
    exact = math.acos(-1 / 3) / math.sqrt(8)
    for rate in ("0", "0.3", "unbounded"):
        u = derive_uncertain(loads(_scalar(-1, "{range: [-3, -1.2]}",
                                           f"{{range: [0, 1], rate: {rate}}}"), file="s.yaml"))
        report = certify_robust(u, worst=worst_margin(u, starts=0))
        assert not report.box_certified and report.certified_margin < exact
        assert report.worst.value == pytest.approx(exact, rel=1e-3)
        assert "CONSTANT delays" in report.to_text()
        data = report.to_json()
        assert data["time_varying"][0]["rate"] == ("0" if rate == "0" else
                                                   "3/10" if rate == "0.3" else "unbounded")
        assert data["functional"] == "Jensen + reciprocally convex"


def test_a_time_varying_certificate_is_sampled_stable_and_verified_against_its_file(tmp_path):
    """Two links, one time-varying (rate 0.2), one constant, a weight interval: every corner
    and random constant delays of the certified box are stable by the exact analysis; verify
    proves it about its file, and refuses it for the file with a larger rate or with the
    constant delay made time-varying."""
    text = ("name: two links\nsystem:\n  A: [[-2, 0.5], [0, -1.5]]\n  delays:\n"
            "    - {B: [[-0.5, 0], [0.2, -0.4]], tau: {range: [0, 0.6], rate: 0.2}}\n"
            "    - {B: [[{range: [-0.5, -0.3]}, 0], [0, -0.6]], tau: [0, 0.4]}\n")
    u = derive_uncertain(loads(text, file="two.yaml"))
    report = certify_robust(u)
    assert report.box_certified
    rng = np.random.default_rng(1)
    h = [hk for _, hk in report.bounds]
    for point in list(u.uncertainty.vertices(u.uncertainty.matrix_parameters)):
        for taus in ([0, 0], h, list(rng.random(2) * h)):
            names = {"tau[1]": taus[0], "tau[2]": taus[1]}
            assert spectral_abscissa(u.at({**point, **names})) < 0
    cert = tmp_path / "c.json"
    assert write_certificate(report, cert)
    file = tmp_path / "two.yaml"
    file.write_text(text)
    assert verify_robust(cert, file).ok
    faster = tmp_path / "faster.yaml"
    faster.write_text(text.replace("rate: 0.2", "rate: 0.5"))
    result = verify_robust(cert, faster)
    assert not result.ok and "rate" in result.mismatch
    varying = tmp_path / "varying.yaml"
    varying.write_text(text.replace("tau: [0, 0.4]", "tau: {range: [0, 0.4], rate: 0.1}"))
    assert not verify_robust(cert, varying).ok
    # the constant-delay certificate of the same box does not cover the time-varying file
    constant = tmp_path / "constant.yaml"
    constant.write_text(text.replace("tau: {range: [0, 0.6], rate: 0.2}", "tau: [0, 0.6]"))
    ccert = tmp_path / "cc.json"
    assert write_certificate(certify_robust(derive_uncertain(load(constant))), ccert)
    result = verify_robust(ccert, file)
    assert not result.ok and "constant" in result.mismatch


def test_a_known_time_varying_delay_is_certified_as_time_varying():
    """The network grammar's {max, rate} beside an uncertain entry: the robust claim is the
    time-varying one (its rate, [0, max]), never the constant one."""
    u = derive_uncertain(loads(_scalar(-1, "{range: [-0.8, -0.2]}", "{max: 0.5, rate: 0.3}"),
                               file="s.yaml"))
    report = certify_robust(u)
    assert report.varying and report.certificate["functional"] == "jensen-rcc-vertices"
    assert "|tau_1" in report.theorem["statement"] and "<= 0.3" in report.theorem["statement"]


def test_a_consensus_mode_with_time_varying_delays_is_refused_in_one_line():
    text = (DATA / "robust" / "seed_measurement.yaml").read_text()
    assert "tau: [0, 0.4]" in text
    u = derive_uncertain(loads(text.replace("tau: [0, 0.4]", "tau: {range: [0, 0.4], rate: 0.2}",
                                            1), file="x.yaml"))
    report = certify_robust(u)
    assert not report.ok and "constant delays only" in report.refused
    assert "\n" not in report.refused
