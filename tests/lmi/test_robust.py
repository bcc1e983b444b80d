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
