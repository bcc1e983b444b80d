"""certify's own verdicts (issue 11): the dynamics inside the consensus subspace, --rate
overrides against the file's bound, and safe rounding of every number it prints."""

import json
import math
import re
from fractions import Fraction

import pytest

import delaystab
from delaystab import exact
from delaystab.cli import main
from delaystab.lmi.table import certify
from delaystab.lmi.search import float_down, float_up, fmt_down, fmt_exact, fmt_up

from conftest import DATA, EXAMPLES

CHEAP = [("delay-independent", None)]


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def _kernel_system(tmp_path, tau):
    """x1' = x1 - x1(t - tau) beside x2' = -x2: A + B = diag(0, -1) is singular, both
    coordinate axes are invariant, the disagreement (x2) is stable for every delay, and the
    kernel (x1) converges for tau < 1 only (a real root crosses zero at tau = 1)."""
    return _write(tmp_path, f"kernel_{tau}.yaml", f"""
name: decoupled, kernel dynamics x1' = x1 - x1(t - tau)
system:
  A: [[1, 0], [0, -1]]
  delays:
    - {{B: [[-1, 0], [0, 0]], tau: {tau}}}
""")


def test_growing_dynamics_inside_the_kernel_are_not_certified(tmp_path, capsys):
    path = _kernel_system(tmp_path, 2)
    r = certify(delaystab.derive(path), methods=CHEAP)
    assert r.system.reduction == "disagreement"
    assert r.disagreement_by is not None          # the disagreement alone is certified ...
    assert not r.nominal_certified                # ... but not the file's system
    assert r.consensus.how == "block" and not r.consensus.converges
    assert r.consensus.abscissa > 0.7
    assert "NOT certified" in r.verdict_text() and "grow" in r.verdict_text()
    assert not exact(delaystab.derive(path)).nominal_stable
    assert main(["certify", str(path), "--method", "delay-independent"]) == 1
    out = capsys.readouterr().out
    assert "Verdict: the nominal delay 2 s is NOT certified" in out
    claim = "stable for every constant delay (exact)"
    assert out.count(claim) == out.count("the disagreement: " + claim)      # never unqualified
    assert main(["certify", str(path), "--method", "delay-independent", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["nominal_certified"] is False
    assert data["consensus_mode"]["converges_at_nominal"] is False
    assert main(["exact", str(path)]) == 1
    capsys.readouterr()


def test_convergent_kernel_is_an_equilibrium_not_asymptotic_stability(tmp_path):
    path = _kernel_system(tmp_path, "0.5")
    r = certify(delaystab.derive(path), methods=CHEAP)
    assert r.nominal_certified and r.consensus.converges and r.consensus.semisimple
    text = r.verdict_text()
    assert "converges to an equilibrium" in text and "not asymptotically stable" in text
    assert r.consensus.stable_intervals[0][0] == 0
    assert r.consensus.stable_intervals[0][1] == pytest.approx(1.0, rel=1e-6)
    assert exact(delaystab.derive(path)).nominal_stable


def test_non_semisimple_zero_root_inside_the_kernel_is_not_certified(tmp_path):
    # at tau = 1 exactly, 1 - tau = 0: the zero root of x1' = x1 - x1(t - 1) is double
    r = certify(delaystab.derive(_kernel_system(tmp_path, 1)), methods=CHEAP)
    assert r.consensus.semisimple is False and not r.nominal_certified
    assert "not semisimple" in r.verdict_text()


def test_network_verdict_names_the_common_mode():
    r = certify(delaystab.derive(DATA / "report_pair.yaml"), methods=CHEAP)
    if r.consensus is None:
        pytest.skip("no consensus mode")
    text = r.verdict_text()
    assert "common (consensus) mode" in text and "not asymptotically stable" in text
    assert f"multiplicity {r.consensus.dimension}" in text
    if r.nominal_certified:
        assert "common constant offset of the agents (consensus)" in text


# --------------------------------------------------------------------------- --rate

SCALAR_TV = """
name: scalar, time-varying delay{title}
system:
  A: -2
  delays:
    - {{B: -1, tau: {{max: 1{rate}}}}}
"""


def test_rate_override_on_a_delay_of_unknown_rate_is_not_the_files_certificate(tmp_path, capsys):
    path = _write(tmp_path, "unknown.yaml", SCALAR_TV.format(title=", unknown rate", rate=""))
    r = certify(delaystab.derive(path), kinds=("time-varying",), methods=[], rate=0)
    tv = [row for row in r.rows if row.kind == "time-varying"]
    assert tv and all(not row.applies for row in tv)
    assert any(row.certificate is not None for row in tv)        # shown, labelled ...
    assert not r.nominal_certified                               # ... and not the verdict
    assert any("--rate" in n and "unknown" in n for n in r.notes)
    args = ["certify", str(path), "--kind", "time-varying", "--rate", "0",
            "--method", "delay-independent"]
    assert main(args) == 1
    out = capsys.readouterr().out
    assert "yes*" in out and "NOT certified" in out
    # without the override: the unknown-rate criteria decide, and they apply
    r = certify(delaystab.derive(path), kinds=("time-varying",), methods=[])
    assert r.nominal_certified and all(row.applies for row in r.rows)


@pytest.mark.parametrize("override, applies", [("0.1", False), ("0.2", True), ("0.3", True)])
def test_rate_override_against_the_files_bound(tmp_path, override, applies):
    path = _write(tmp_path, "rate.yaml", SCALAR_TV.format(title="", rate=", rate: 0.2"))
    r = certify(delaystab.derive(path), kinds=("time-varying",), methods=[],
                rate=Fraction(override))
    tv = [row for row in r.rows if row.kind == "time-varying"]
    assert all(row.applies is applies for row in tv)
    assert r.nominal_certified is applies
    assert all(Fraction(row.rate) == Fraction(override) for row in tv)


def test_rate_override_on_a_constant_delay_is_labelled(tmp_path):
    path = _write(tmp_path, "const.yaml", "system:\n  A: -2\n  delays:\n    - {B: -1, tau: 1}\n")
    r = certify(delaystab.derive(path), kinds=("time-varying",), methods=[], rate=Fraction(1, 10))
    assert all(not row.applies for row in r.rows) and not r.nominal_certified


def test_the_files_rate_and_delay_are_used_exactly(tmp_path):
    path = _write(tmp_path, "fine.yaml", SCALAR_TV.format(
        title="", rate=", rate: 0.2000000000004").replace("max: 1", "max: 1.0000000000004"))
    r = certify(delaystab.derive(path), kinds=("time-varying",), methods=[])
    file_rate = Fraction("0.2000000000004")
    assert r.system.delays == (Fraction("1.0000000000004"),)
    assert r.system.time_varying[0][2] == file_rate
    tv = [row for row in r.rows if row.certificate is not None]
    assert tv
    for row in tv:
        assert Fraction(row.rate) >= file_rate
        assert Fraction(row.certificate.extra["rate"]) >= file_rate
        assert row.applies
    assert r.nominal_certified
    split = [row for row in tv if row.method == "tv-wirtinger-split"]
    assert split and "0.2000000000004" in split[0].note


# --------------------------------------------------------------------------- rounding

def test_directed_rounding_helpers():
    for q in (Fraction(2, 3), Fraction(-2, 3), Fraction(10**9, 3), Fraction(1, 7 * 10**8),
              Fraction(61725022, 10**7), Fraction(1, 10), Fraction(5)):
        assert Fraction(fmt_down(q)) <= q <= Fraction(fmt_up(q))
        assert Fraction(float_down(q)) <= q <= Fraction(float_up(q))
    assert fmt_down(Fraction(2, 3)) == "0.66666666" and fmt_up(Fraction(2, 3)) == "0.66666667"
    assert fmt_down(Fraction("6.1725022")) == "6.1725022"
    assert Fraction(fmt_exact(Fraction("0.2000000000004"))) == Fraction("0.2000000000004")
    assert fmt_exact(Fraction(1, 3)) == "1/3"


def _check_rounding(report):
    for row, cells in zip(report.rows, report.table):
        iv = row.exact_interval
        if iv is None:
            continue
        assert Fraction(cells["h"].removeprefix(">= ")) <= iv[1]
        j = row.to_json()
        assert Fraction(j["tau_certified"]) <= iv[1] and Fraction(j["interval"][1]) <= iv[1]
        assert Fraction(j["interval"][0]) >= iv[0]
        if cells["from"] is not None:
            assert iv[0] <= Fraction(cells["from_text"]) <= iv[1]
            assert Fraction(cells["from"]) >= iv[0] and f"{cells['from']:.8g}" == cells["from_text"]


def test_printed_delays_never_above_the_certified_fraction(capsys):
    path = EXAMPLES / "literature" / "gu_p192.yaml"
    r = certify(delaystab.derive(path), methods=[("jensen", None)])
    assert any(row.certificate is not None for row in r.rows)
    _check_rounding(r)
    assert main(["certify", str(path), "--method", "jensen"]) == 0
    out = capsys.readouterr().out
    rows = [row for row in r.rows if row.exact_interval is not None]
    printed = re.findall(r"(?:range \[0, h\]|point h)\s+(\d[\d.e+-]*)", out)
    assert len(printed) == len(rows)
    for text in printed:     # each run finds its own numbers; all must be short decimals
        assert Fraction(text) == Fraction(fmt_down(Fraction(text)))


def test_lowest_point_certificate_is_backed():
    """A system unstable without delay: the lowest point-certified delay is either its own
    certificate (a row at exactly that point) or inside the range certificate."""
    r = certify(delaystab.derive(EXAMPLES / "literature" / "gu_p193.yaml"),
                methods=[("wirtinger", None)])
    _check_rounding(r)
    notes = [row for row in r.rows if row.lowest is not None]
    ranges = [row.exact_interval for row in r.rows
              if row.kind == "range" and row.certificate is not None]
    assert notes and ranges
    for row in notes:
        shown = Fraction(row.lowest)
        assert row.note.startswith(f"lowest delay with a point certificate: {row.lowest} s")
        own = row.exact_interval is not None and row.exact_interval[0] == row.exact_interval[1] == shown
        inside = any(a <= shown <= b for a, b in ranges)
        assert own or inside, row.note


# --------------------------------------------------------------------------- against exact

#: the dense 12-state block with three delays (the exact kernel's crossing-set benchmark) is
#: left out: near Jensen's limit each of its solves runs Clarabel to its iteration limit
#: (10-15 s), and its search alone took 504 s of CI; every other data file is here
CASES = sorted((EXAMPLES / "literature").glob("*.yaml")) + sorted(
    p for p in DATA.glob("*.yaml") if p.name != "dense_three_delays.yaml")


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
def test_certified_implies_exact_stable_at_the_nominal_delay(path):
    dde = delaystab.derive(path)
    r = certify(dde, methods=[("delay-independent", None), ("jensen", None)], kinds=("point",))
    if r.nominal_certified:
        assert exact(dde).nominal_stable, r.verdict_text()


@pytest.mark.parametrize("tau", [2, "0.5", 1])
def test_kernel_systems_agree_with_exact(tmp_path, tau):
    dde = delaystab.derive(_kernel_system(tmp_path, tau))
    r = certify(dde, methods=CHEAP)
    assert r.nominal_certified == exact(dde).nominal_stable


@pytest.mark.parametrize("a, tau", [("-1.5", "2"), ("0.8", "1"), ("0.8", "1.5"), ("2", "0.25"),
                                    ("3", "0.5")])
def test_rotated_kernel_systems_agree_with_exact(tmp_path, a, tau):
    """The kernel block x' = a x - a x(t - tau) (converges iff a < 0 or a tau < 1) beside
    y' = -y + y(t - tau)/2, in the rotated basis T = [[3, 4], [4, -3]]/5 (orthogonal,
    T^-1 = T; not the coordinate axes)."""
    a = Fraction(a)
    T = [[Fraction(3, 5), Fraction(4, 5)], [Fraction(4, 5), Fraction(-3, 5)]]

    def conj(d):            # T diag(d) T
        return [[sum(T[i][k] * d[k] * T[k][j] for k in range(2)) for j in range(2)]
                for i in range(2)]

    def yaml(M):
        return "[" + ", ".join("[" + ", ".join(str(v) for v in row) + "]" for row in M) + "]"
    A, B = conj([a, Fraction(-1)]), conj([-a, Fraction(1, 2)])
    text = f"system:\n  A: {yaml(A)}\n  delays:\n    - {{B: {yaml(B)}, tau: {tau}}}\n"
    dde = delaystab.derive(_write(tmp_path, "rotated.yaml", text))
    r = certify(dde, methods=CHEAP)
    assert r.system.reduction == "disagreement" and r.disagreement_by is not None
    expected = a < 0 or a * Fraction(tau) < 1
    assert r.consensus.converges is expected
    assert r.nominal_certified is expected
    assert bool(exact(dde).nominal_stable) is expected


@pytest.mark.parametrize("override, code", [("0.2", 1), ("0.2000000000004", 0), ("1/4", 0)])
def test_cli_rate_is_read_exactly_and_compared_with_the_files(tmp_path, capsys, override, code):
    """--rate 0.2 is below the file's 0.2000000000004 (by 4e-13): not the file's certificate;
    the file's own value, read exactly (not as a float, which could fall below it), is."""
    path = _write(tmp_path, "fine.yaml", SCALAR_TV.format(title="", rate=", rate: 0.2000000000004"))
    args = ["certify", str(path), "--kind", "time-varying", "--rate", override,
            "--method", "delay-independent", "--json"]
    assert main(args) == code
    data = json.loads(capsys.readouterr().out)
    tv = [c for c in data["certificates"] if c["kind"] == "time-varying"]
    assert tv and all(c["applies_to_file"] is (code == 0) for c in tv)
    assert all(Fraction(c["rate"]) <= Fraction(override) for c in tv if c["rate"] is not None)


def test_delay_labels_are_not_rounded():
    import sympy as sp

    from delaystab.model.delay import Delay, format_value
    assert format_value(sp.Rational("0.2000000000004")) == "0.2000000000004"
    label = Delay(sp.Rational(1, 2), rate=sp.Rational("0.2000000000004"), varying=True).label()
    assert label == "tau(t) in [0, 0.5], |tau'| <= 0.2000000000004"


RING = """name: ring of four 6-DOF agents, per-link delays
dof: 6
agents: [R1, R2, R3, R4]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [R1, R2], weight: 2.0, tau: 0.1}
    - {between: [R2, R3], weight: 2.0, tau: 0.2}
    - {between: [R3, R4], weight: 2.0, tau: 0.15}
    - {between: [R4, R1], weight: 2.0, tau: 0.25}
"""


def test_certify_exact_column_is_exact_s_stability_set(tmp_path):
    """A cross-coupled ring whose disagreement does not decouple (only the explicit
    certificate applies): the exact column is the stability set `exact` computes (block by
    block): every constant delay, as the explicit certificate proves. (The whole 24-state
    system's crossing sweep finds a spurious crossing at a ray factor of 3e6, omega 2e-5
    rad/s, beyond its own range; the column used to show that 779580 s margin beside a proof
    of every delay.)"""
    path = tmp_path / "ring.yaml"
    path.write_text(RING)
    dde = delaystab.derive(path)
    result = delaystab.certify(dde)
    assert delaystab.exact(dde.numeric()).delay_margin == math.inf
    assert result.exact.delay_independent and result.ok
    assert not any("contradicts" in n for n in result.notes)


def test_a_finite_spectral_margin_beside_a_proof_of_every_delay_is_said():
    """When a proven certificate of every constant delay meets a finite spectral margin of
    the same system, the table says the proof stands and the spectral side is wrong."""
    from types import SimpleNamespace
    from delaystab.lmi.result import ClaimKind
    from delaystab.lmi.table import _contradicted
    crossing = SimpleNamespace(scale=4.0, omega=0.5)
    finite = SimpleNamespace(delay_independent=False, crossings=[crossing], tau_scale=0.25)
    proof = SimpleNamespace(certificate=object(), applies=True, label="explicit (LaSalle)",
                            claim=ClaimKind.DELAY_INDEPENDENT)
    text = _contradicted(finite, [proof])
    assert "explicit (LaSalle)" in text and "1 s" in text and "the proof stands" in text
    assert _contradicted(SimpleNamespace(delay_independent=True, crossings=[]), [proof]) is None
    assert _contradicted(finite, [SimpleNamespace(certificate=None, applies=True, label="x",
                                                  claim=ClaimKind.DELAY_INDEPENDENT)]) is None
