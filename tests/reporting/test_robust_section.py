"""The report's robust section (`delaystab.reporting.content.robust_section`): a file
stating uncertainty shows how each parameter enters, the certified robust bound beside the
worst case found, their ratio and gap, and the vertex count; a file without none."""

import math

import pytest

from delaystab.reporting import build, render
from delaystab.reporting.content import robust_section
from delaystab.spec.network_file import load

from conftest import DATA


def test_the_robust_section_states_certified_worst_gap_and_vertices():
    section = robust_section(load(DATA / "robust" / "scalar_unstable_vertex.yaml"), None, True)
    exact = math.acos(-1 / 3) / math.sqrt(8)        # x' = -x + b x(t - tau), b = -3
    assert section["worst"] == pytest.approx(exact, rel=1e-6)
    assert 0.9 * exact <= section["certified"] < section["worst"]
    assert section["gap"] == pytest.approx(section["certified"] / exact, rel=1e-6)
    assert section["gap_seconds"] > 0 and section["vertices"] == 4
    assert not section["box_certified"] and section["functional"] != "Jensen"
    assert section["entering"][0]["how"].startswith("affinely")


def test_a_file_without_uncertainty_has_no_robust_section():
    assert robust_section(load(DATA / "report_pair.yaml"), None, True) is None


def test_the_page_shows_the_robust_section():
    data = build(str(DATA / "robust" / "scalar_unstable_vertex.yaml"), quick=True)
    page = render(data)
    start = page.index('id="robust"')
    part = page[start:start + 4000]
    assert "certified / worst" in part and "NOT certified" in part
    assert f"{data.sections['robust']['gap']:.3g}" in part
    assert "enters" in part and "affinely in B_1" in part


def test_a_two_delay_box_is_compared_with_its_exact_margin(tmp_path):
    """Two uncertain delays and nothing else: the section compares the certificate with the
    exact margin along the box's scaling (the region's), so its ratio is the true gap."""
    from delaystab.spec.network_file import loads
    text = """name: two delays
system:
  A: [[-1]]
  delays:
    - {B: [[-1]], tau: [0, 3]}
    - {B: [[-0.8]], tau: [0, 3]}
"""
    section = robust_section(loads(text, file="two.yaml"), None, True)
    assert section["compared"] == "exact"
    assert 0 < section["certified"] <= section["worst"]
    path = tmp_path / "two.yaml"
    path.write_text(text)
    assert "certified / exact" in render(build(str(path), quick=True))


def test_a_time_varying_box_names_its_functional_and_what_the_worst_case_is_over(tmp_path):
    """A delay with a rate bound: the section names the time-varying functional and says that
    the worst case is over constant delays (an upper bound, not a true gap)."""
    text = """name: one time-varying delay
system:
  A: [[-1]]
  delays:
    - {B: [[-0.5]], tau: {range: [0, 1], rate: 0.5}}
"""
    path = tmp_path / "varying.yaml"
    path.write_text(text)
    section = robust_section(load(path), None, True)
    assert section["varying"] and section["functional"] == "Jensen + reciprocally convex"
    page = render(build(str(path), quick=True))
    assert "found over constant delays" in page
    constant = tmp_path / "constant.yaml"
    constant.write_text(text.replace("{range: [0, 1], rate: 0.5}", "[0, 1]"))
    assert not robust_section(load(constant), None, True)["varying"]
