"""``validate`` on a file stating uncertainty (`delaystab.validation.robust`): runs of the
linear error DDE at the corners and random points of the certified robust box decay at
their exact rates; a box claimed beyond the exact margin is caught by a corner."""

import dataclasses
import json
import math
import subprocess
import sys

import pytest

from delaystab.lmi.robust import certify_robust
from delaystab.spec.network_file import load
from delaystab.symbolic.uncertain import derive_uncertain
from delaystab.validation.robust import RANDOM_POINTS, run_point, validate_robust

from conftest import DATA

#: x' = -x + b x(t - tau), b in [-3, -1.2]: exact robust margin arccos(-1/3)/sqrt(8)
EXACT = math.acos(-1 / 3) / math.sqrt(8)


@pytest.fixture(scope="module")
def scalar():
    u = derive_uncertain(load(DATA / "robust" / "scalar_unstable_vertex.yaml"))
    return u, certify_robust(u)


def test_every_run_in_the_certified_box_decays_at_its_exact_rate(scalar):
    u, report = scalar
    result = validate_robust(u, report)
    assert result.ok and result.certified and not result.box_certified
    assert result.corners == 4 and len(result.runs) == 4 + RANDOM_POINTS
    assert {r.taus[0] for r in result.runs if r.kind == "corner"} == \
        {0.0, report.bounds[0][1]}
    for r in result.runs:
        assert r.rate < 0 and r.abscissa < 0 and r.agrees
    data = json.loads(json.dumps(result.to_json()))
    assert data["status"] == "agrees" and len(data["runs"]) == len(result.runs)


def test_a_box_claimed_beyond_the_exact_margin_is_caught_at_a_corner(scalar):
    """The same report with its delay bound 10 % beyond the exact robust margin: the corner
    b = -3, tau = bound grows, and the validation disagrees."""
    u, report = scalar
    forged = dataclasses.replace(report, bounds=((report.bounds[0][0], 1.1 * EXACT),))
    result = validate_robust(u, forged)
    assert not result.ok
    bad = [r for r in result.runs if not r.agrees]
    assert any(r.kind == "corner" and r.point["B1[1,1]"] == -3 for r in bad)


def test_equal_delays_of_two_links_are_both_simulated():
    """Two links at the same delay: both terms integrated (summed into one), so the run's
    rate is the exact abscissa of the point (a pinned line at a corner of its box)."""
    u = derive_uncertain(load(DATA / "robust" / "pinned_self_delayed.yaml"))
    r = run_point(u, {"w[a-b]": 0.8, "w[b-c]": 1.2, "k[a]": 1.2, "delta[b]": 0.1}, (0.4, 0.4))
    assert r.abscissa < 0 and r.agrees
    assert r.rate == pytest.approx(r.abscissa, rel=0.05)


def test_the_cli_validates_the_box_and_refuses_a_table():
    path = str(DATA / "robust" / "scalar_unstable_vertex.yaml")
    run = subprocess.run([sys.executable, "-m", "delaystab", "validate", path, "--format",
                          "json"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["ok"] and data["certified"] and data["runs"]
    table = subprocess.run([sys.executable, "-m", "delaystab", "validate", path, "--format",
                            "csv"], capture_output=True, text=True, timeout=120)
    assert table.returncode == 2 and len(table.stderr.strip().splitlines()) == 1
    assert "--format" in table.stderr
