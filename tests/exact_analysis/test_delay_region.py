"""The exact two-delay region (`delaystab.exact_analysis.delay_region`): a box touching the
region's boundary (the closed form on the diagonal), a box crossing into the unstable region
(and the worst-case search finding its unstable point), delay-independent stability, and the
decision against a grid of spectrum evaluations on three systems."""

import json
import math

import numpy as np
import pytest

from delaystab.cli import main
from delaystab.exact_analysis.delay_region import TOL, delay_region, uncertain_region
from delaystab.exact_analysis.spectrum import spectral_abscissa
from delaystab.exact_analysis.worst_case import comparison_margin, worst_case
from delaystab.lmi.robust import certify_robust
from delaystab.model.dde import DelayTerm, LinearDDE
from delaystab.model.delay import Delay
from delaystab.spec.network_file import loads
from delaystab.symbolic.uncertain import derive_uncertain

TWO = """name: two delays
system:
  A: [[{a}]]
  delays:
    - {{B: [[{b1}]], tau: [{lo1}, {hi1}]}}
    - {{B: [[{b2}]], tau: [{lo2}, {hi2}]}}
"""

NETWORK = """dof: 1
agents: [a, b, c]
coupling:
  scheme: {scheme}
  edges:
    - {{between: [a, b], weight: 1.0, tau: [0, {h1}]}}
    - {{between: [b, c], weight: 2.0, tau: [0, {h2}]}}
  pinning: {{a: 1.0}}
"""


def two(a=-1, b1=-1, b2=-0.8, lo1=0, hi1=1, lo2=0, hi2=1):
    return derive_uncertain(loads(TWO.format(a=a, b1=b1, b2=b2, lo1=lo1, hi1=hi1, lo2=lo2,
                                             hi2=hi2), file="two.yaml"))


def dde(A, B1, B2):
    return LinearDDE(A=np.atleast_2d(np.array(A, dtype=float)),
                     terms=(DelayTerm(np.atleast_2d(np.array(B1, dtype=float)), Delay(1.0)),
                            DelayTerm(np.atleast_2d(np.array(B2, dtype=float)), Delay(1.0))))


def diagonal_margin(a, b):
    """x' = -a x - b x(t - tau) (b > a >= 0): the delay margin arccos(-a/b)/sqrt(b^2 - a^2),
    the two-delay scalar on its diagonal tau1 = tau2 (b = b1 + b2)."""
    return math.acos(-a / b) / math.sqrt(b * b - a * a)


def abscissa(system, t1, t2):
    return spectral_abscissa(system.with_delays([t1, t2]))


def test_a_box_touching_the_boundary_has_the_boundary_as_margin_and_no_certificate_above():
    """x' = -x - x(t - tau1) - 0.8 x(t - tau2): the square box's first unstable point is on
    the diagonal, at the scalar closed form with b = 1.8; the box [0, m]^2 touches it."""
    m = diagonal_margin(1, 1.8)
    touching = uncertain_region(two(hi1=m, hi2=m))
    assert touching.factor == pytest.approx(1.0, abs=10 * TOL)
    assert touching.factor_tolerance <= 10 * TOL
    assert touching.verdict != "stable"             # on the boundary: never called stable
    near = uncertain_region(two(hi1=m * (1 - TOL / 3), hi2=m * (1 - TOL / 3)))
    assert near.verdict == "undecided"              # within the tolerance: not decided
    assert uncertain_region(two(hi1=m * (1 - 1e-4), hi2=m * (1 - 1e-4))).verdict == "stable"
    assert uncertain_region(two(hi1=m * (1 + 1e-4), hi2=m * (1 + 1e-4))).verdict == "unstable"
    u = two()
    exact = comparison_margin(u)
    assert exact.quantity == "exact margin" and exact.value == pytest.approx(m, rel=1e-6)
    report = certify_robust(u, worst=exact)
    assert report.box_certified
    assert report.certified_margin <= exact.value * (1 + TOL)
    assert "exact" in report.to_text().splitlines()[2]
    assert report.gap == pytest.approx(report.certified_margin / m)


def test_a_box_crossing_into_the_unstable_region_is_unstable_and_the_search_finds_it():
    spec = loads(TWO.format(a=-1, b1=-1, b2=-0.8, lo1=0, hi1=3, lo2=0, hi2=3), file="two.yaml")
    result = worst_case(spec, tau_max=4.0)
    region = result.region
    assert region.verdict == "unstable" and not result.ok
    assert result.abscissa.unstable                  # the search's point, computed exactly
    point = result.abscissa.point
    assert abscissa(derive_uncertain(spec).at(), point["tau[1]"], point["tau[2]"]) > 0
    t1, t2 = region.entry["tau"]                     # a root on the axis, on the box's edge
    assert 0 <= t1 <= 3 + 1e-9 and 0 <= t2 <= 3 + 1e-9
    assert min(abs(t1 - 3), abs(t2 - 3), t1, t2) < 1e-9
    omega = region.entry["omega"]
    z = np.exp(-1j * omega * np.array([t1, t2]))
    assert abs(1j * omega + 1 + z[0] + 0.8 * z[1]) < 1e-8
    assert region.factor == pytest.approx(diagonal_margin(1, 1.8) / 3, rel=1e-6)


def test_exact_worst_prints_the_exact_verdict_and_exits_by_it(tmp_path, capsys):
    stable = tmp_path / "stable.yaml"
    stable.write_text(TWO.format(a=-1, b1=-1, b2=-0.8, lo1=0, hi1=1, lo2=0, hi2=1))
    assert main(["exact", str(stable), "--worst", "--json", "--tau-max", "2"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "stable (exact)" and data["region"]["verdict"] == "stable"
    assert data["region"]["margin"] == pytest.approx(diagonal_margin(1, 1.8), rel=1e-6)
    assert data["region"]["box"] == [[0.0, 1.0], [0.0, 1.0]]
    unstable = tmp_path / "unstable.yaml"
    unstable.write_text(TWO.format(a=-1, b1=-1, b2=-0.8, lo1=1, hi1=3, lo2=0, hi2=3))
    assert main(["exact", str(unstable), "--worst", "--tau-max", "4"]) == 1
    out = capsys.readouterr().out
    assert "Exact two-delay region" in out and "UNSTABLE" in out


@pytest.mark.parametrize("box", [((0, 0.1), (0, 0.1)), ((0.5, 5), (0, 20)), ((0, 40), (3, 3))])
def test_a_delay_independent_stable_system_is_stable_for_every_box(box):
    """|b1| + |b2| < -a: stable for all delays; and the seed's cross-coupled scheme (every
    root of the pinned line at the left for every delay)."""
    region = delay_region(dde(-2, 1, -0.7), box)
    assert region.verdict == "stable" and math.isinf(region.factor)
    net = derive_uncertain(loads(NETWORK.format(scheme="cross-coupled", h1=box[0][1],
                                                h2=box[1][1]), file="n.yaml"))
    assert uncertain_region(net).verdict == "stable"


SYSTEMS = {
    "scalar": dde(-1, -1, -0.8),
    "oscillator": dde([[0, 1], [-1, -0.5]], [[0, 0], [-0.6, 0]], [[0, 0], [0, -0.4]]),
    "network": derive_uncertain(loads(NETWORK.format(scheme="self-delayed", h1=0.4, h2=0.6),
                                      file="n.yaml")).at(),
}


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_the_decision_agrees_with_a_grid_of_spectra(name):
    """Just inside r*: every grid point of the box stable; just outside: the point where the
    boundary is touched, moved out by 2 %, unstable; the file's own box by its grid."""
    system = SYSTEMS[name]
    box = ((0.0, 0.4), (0.0, 0.6))
    region = delay_region(system, box)
    r = region.factor
    assert math.isfinite(r) and region.margin_known
    inner = [abscissa(system, t1, t2) for t1 in np.linspace(0, 0.99 * r * 0.4, 5)
             for t2 in np.linspace(0, 0.99 * r * 0.6, 5)]
    assert max(inner) < 0
    t = np.array(region.factor_point["tau"])
    assert abscissa(system, *(1.02 * t)) > 0
    grid = max(abscissa(system, t1, t2) for t1 in np.linspace(0, 0.4, 4)
               for t2 in np.linspace(0, 0.6, 4))
    assert (region.verdict == "stable") == (grid < 0) or region.verdict == "undecided"
    assert region.verdict == ("stable" if r > 1 else "unstable")
