"""The kernel's robust claim (`delaystab.kernel.robust`) by mutation: every field of an honest
robust certificate mutated (another type, a hostile number, a tweaked rational, a key
dropped or added) is refused (`FormatError`), not proven, or proven with a theorem that is
true: the exact spectral abscissa is negative at every vertex of the mutant's box and at its
delays (all zero, all at their bounds, and random combinations)."""

import copy
import json
from fractions import Fraction

import numpy as np
import pytest

from delaystab.exact_analysis.spectrum import spectral_abscissa
from delaystab.kernel import FormatError, robust_check, robust_read
from delaystab.lmi.robust import certify_robust
from delaystab.model.dde import DelayTerm, LinearDDE
from delaystab.model.delay import Delay
from delaystab.spec.network_file import load
from delaystab.symbolic.uncertain import derive_uncertain

from conftest import DATA


@pytest.fixture(scope="module")
def honest():
    """The certificates of a 1-state and a 3-state box (2 and 16 vertices)."""
    out = {}
    for name in ("scalar_interval", "pinned_self_delayed", "seed_measurement"):
        report = certify_robust(derive_uncertain(load(DATA / "robust" / f"{name}.yaml")))
        assert report.certificate is not None
        out[name] = report.certificate
    return out


_TRUTH: dict = {}


def true_theorem(data) -> bool:
    """The theorem of ``data`` checked independently of the kernel's proof (samples; one
    check per distinct model, box and delays)."""
    system, r, _ = robust_read(data)
    key = json.dumps([data["box"], data["model"], data["delays"], str(r)], sort_keys=True)
    if key not in _TRUTH:
        _TRUTH[key] = _sampled_truth(system, r)
    return _TRUTH[key]


def _sampled_truth(system, r) -> bool:
    rng = np.random.default_rng(0)
    # the consensus functional (r None) claims every delay: sampled up to twice the bounds
    bounds = [float(r * c) if r is not None else 2 * float(c) for c in system.c]
    for point in system.vertices():
        A, Bs = system.at(point)
        A = np.array(A, dtype=float)
        Bs = [np.array(B, dtype=float) for B in Bs]
        for taus in ([0.0] * len(Bs), bounds, list(rng.random(len(Bs)) * bounds)):
            A0 = A + sum(B for B, t in zip(Bs, taus) if t == 0)
            terms = tuple(DelayTerm(B, Delay(t)) for B, t in zip(Bs, taus) if t > 0)
            if spectral_abscissa(LinearDDE(A=A0, terms=terms)) >= 0:
                return False
    return True


def leaves(tree, path=()):
    """Every (path, value) of a JSON tree, containers included."""
    yield path, tree
    if isinstance(tree, dict):
        for k, v in tree.items():
            yield from leaves(v, path + (k,))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            yield from leaves(v, path + (i,))


def replaced(tree, path, value):
    out = copy.deepcopy(tree)
    node = out
    for k in path[:-1]:
        node = node[k]
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return out


DELETE = object()


def variants(value):
    """Hostile and near-honest replacements of one value."""
    out = [None, True, "x", [], {}, DELETE]
    if isinstance(value, str):
        try:
            q = Fraction(value)
        except ValueError:
            return out + [value + "?", ""]
        out += [str(q * 2), str(q + Fraction(1, 10)), str(-q), str(q / 2), "1/0", "1e400",
                float(q)]
    if isinstance(value, float):
        out += [value * 1.01, value + 1e-3, -value, 0.0, float("inf")]
    if isinstance(value, int) and not isinstance(value, bool):
        out += [value + 1, 0, -1, 10 ** 9]
    if isinstance(value, list) and value:
        out += [value[:-1], value + value[-1:], list(reversed(value))]
    if isinstance(value, dict):
        out += [dict(value, extra=1)]
    return out


def judge(mutant) -> str:
    text = json.dumps(mutant, allow_nan=True)
    data = json.loads(text)
    try:
        result = robust_check(data)
    except FormatError as err:
        assert "\n" not in str(err)
        return "refused"
    if not result.verified:
        return "not proven"
    assert true_theorem(data), "a proven mutant states a false theorem"
    return "proven true"


def mutants(cert, every=1):
    paths = [p for p, _ in leaves(cert) if p]
    for k, path in enumerate(paths):
        if k % every:
            continue
        value = leaves_value(cert, path)
        for v in variants(value):
            yield path, replaced(cert, path, v)


def leaves_value(tree, path):
    for k in path:
        tree = tree[k]
    return tree


def test_the_honest_certificates_are_proven_and_true(honest):
    for cert in honest.values():
        assert robust_check(cert).verified and true_theorem(cert)


def test_every_field_of_the_scalar_certificate_mutated(honest):
    seen = {"refused": 0, "not proven": 0, "proven true": 0}
    for path, mutant in mutants(honest["scalar_interval"]):
        seen[judge(mutant)] += 1
    assert seen["refused"] > 0 and seen["not proven"] > 0


def test_every_field_of_the_consensus_certificate_mutated(honest):
    """The seed's measurement errors (the y = Delta x functional): mutants refused, not
    proven, or true."""
    seen = {"refused": 0, "not proven": 0, "proven true": 0}
    for path, mutant in mutants(honest["seed_measurement"], every=41):
        seen[judge(mutant)] += 1
    assert seen["refused"] > 0 and seen["not proven"] > 0


def test_a_consensus_certificate_whose_model_is_not_of_the_measured_form(honest):
    """A B_k whose delta monomial is not B_k0 E_i (the error on the wrong columns), or a
    box reaching -1: not proven."""
    cert = honest["seed_measurement"]
    wrong = copy.deepcopy(cert)
    mono = next(m for m in wrong["model"]["B"][0] if m["monomial"])
    mono["matrix"] = [list(reversed(row)) for row in mono["matrix"]]
    assert not robust_check(wrong).verified
    reach = replaced(cert, ("box", 0, "lo"), "-1")
    assert not robust_check(reach).verified
    masks = copy.deepcopy(cert)
    masks["decision"]["masks"][0], masks["decision"]["masks"][1] = \
        masks["decision"]["masks"][1], masks["decision"]["masks"][0]
    assert not robust_check(masks).verified


def test_the_fields_of_a_sixteen_vertex_certificate_mutated(honest):
    seen = {"refused": 0, "not proven": 0, "proven true": 0}
    for path, mutant in mutants(honest["pinned_self_delayed"], every=29):
        seen[judge(mutant)] += 1
    assert seen["refused"] > 0 and seen["not proven"] > 0


def test_a_widened_box_or_longer_delay_is_not_proven(honest):
    """The claims a forger wants: a wider interval, a longer delay, a larger factor."""
    cert = honest["pinned_self_delayed"]
    wider = replaced(cert, ("box", 0, "hi"), "3")
    longer = replaced(cert, ("delays", 0, "bound"), "3")
    bigger = replaced(cert, ("factor",), str(Fraction(cert["factor"]) * 3))
    for forged in (wider, longer, bigger):
        assert not robust_check(forged).verified


def test_a_monomial_dropped_or_its_parameter_repeated(honest):
    cert = honest["pinned_self_delayed"]
    dropped = copy.deepcopy(cert)
    dropped["model"]["A"] = [m for m in dropped["model"]["A"] if m["monomial"]]
    assert judge(dropped) in ("not proven", "proven true")
    repeated = copy.deepcopy(cert)
    mono = next(m for m in repeated["model"]["A"] if m["monomial"])
    mono["monomial"] = mono["monomial"] * 2
    with pytest.raises(FormatError, match="repeated"):
        robust_check(repeated)


def test_a_certificate_too_large_to_prove_is_refused_before_any_work(honest):
    """16 parameters and 400 states: refused at reading, in well under a second."""
    import time
    cert = copy.deepcopy(honest["scalar_interval"])
    cert["box"] = [{"name": f"p{i}", "lo": "0", "hi": "1"} for i in range(16)]
    cert["model"]["n"] = 400
    t0 = time.perf_counter()
    with pytest.raises(FormatError, match="MAX_"):
        robust_check(cert)
    assert time.perf_counter() - t0 < 1


SCALAR_FINITE = ("name: scalar with a finite margin\nsystem:\n  A: [[-1]]\n  delays:\n"
                 "    - {B: [[{range: [-3, -1.2]}]], tau: [0, 1]}\n")


@pytest.fixture(scope="module")
def moments():
    """Proven certificates of the moment functionals (order 1 and 2) of a scalar box with a
    finite robust margin (exact: arccos(-1/3)/sqrt(8) = 0.6755 s at b = -3)."""
    from delaystab.kernel import robust_program
    from delaystab.lmi.robust import _certificate
    from delaystab.certificates.robust import robust_system
    from delaystab.lmi.search import Certifier
    from delaystab.spec.network_file import loads
    system = robust_system(derive_uncertain(loads(SCALAR_FINITE, file="scalar.yaml")))
    out = {}
    for order, r in ((1, "0.6"), (2, "0.64")):
        attempt = Certifier(system, robust_program, npoints=1,
                            params={"order": order}).attempt([Fraction(r)])
        assert attempt.verified
        out[order] = _certificate(system, Fraction(r), attempt.values, "scalar", order)
    return out


def test_the_moment_certificates_prove_beyond_jensen_and_are_true(moments):
    """Jensen stops at 0.5639 on this box; the Wirtinger and N = 2 certificates prove 0.6
    and 0.64 (exact 0.6755), and their theorems are true."""
    for order, cert in moments.items():
        result = robust_check(cert)
        assert result.verified and true_theorem(cert)
        assert f"N = {order}" in result.theorem["statement"]
        assert result.theorem["vertices"] == 4           # 2 corners x 2 delay ends


def test_every_field_of_a_moment_certificate_mutated(moments):
    """The order and functional fields included: refused, not proven, or true."""
    for order, cert in moments.items():
        seen = {"refused": 0, "not proven": 0, "proven true": 0}
        for path, mutant in mutants(cert, every=3):
            seen[judge(mutant)] += 1
        assert seen["refused"] > 0 and seen["not proven"] > 0


@pytest.mark.parametrize("value", [0, 3, -1, True, "1", 1.0, None])
def test_a_moment_certificates_order_is_read_strictly(moments, value):
    cert = replaced(moments[1], ("order",), value)
    with pytest.raises(FormatError, match="order"):
        robust_check(cert)


def test_a_moment_certificate_read_as_another_functional_is_not_proven(moments):
    """Order 1 read as order 2 (the decision's sizes differ), its order dropped, or read as
    Jensen: refused; a factor beyond the exact margin: not proven."""
    with pytest.raises(FormatError):
        robust_check(replaced(moments[1], ("order",), 2))
    with pytest.raises(FormatError, match="order"):
        robust_check(replaced(moments[1], ("functional",), "jensen-vertices"))
    with pytest.raises(FormatError):
        robust_check(replaced(moments[1], ("order",), DELETE))
    assert not robust_check(replaced(moments[2], ("factor",), "0.7")).verified
