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


# --------------------------------------------------------------- time-varying delays

SCALAR_VARYING = ("name: scalar with a time-varying delay\nsystem:\n  A: [[-1]]\n  delays:\n"
                  "    - {B: [[{range: [-3, -1.2]}]], tau: {range: [0, 1], rate: 0.5}}\n")
TWO_VARYING = ("name: two time-varying links\nsystem:\n  A: [[-2, 0.5], [0, -1.5]]\n"
               "  delays:\n    - {B: [[-0.5, 0], [0.2, -0.4]], tau: {range: [0, 0.6], "
               "rate: 0.2}}\n    - {B: [[{range: [-0.5, -0.3]}, 0], [0, -0.6]], tau: {range: "
               "[0, 0.4], rate: unbounded}}\n")


def _simulated_decay(system, r) -> bool:
    """Euler runs of the vertices with delays that move as fast as their rates allow
    (tau_k(t) = h_k (1 + sin(2 mu_k t / h_k)) / 2; a switching sawtooth for an unbounded
    rate): every run decays (a necessary check of a time-varying theorem, independent of
    the kernel)."""
    dt, T = 0.002, 40.0
    steps = int(T / dt)
    h = [float(r * c) for c in system.c]
    for point in system.vertices():
        A, Bs = system.at(point)
        A = np.array(A, dtype=float)
        Bs = [np.array(B, dtype=float) for B in Bs]
        lag = [int(round(hk / dt)) for hk in h]
        x = np.ones((steps + max(lag) + 1, system.n))
        start = max(lag)
        for i in range(start, start + steps):
            t = (i - start) * dt
            dx = A @ x[i]
            for k, B in enumerate(Bs):
                rate = system.rates[k]
                if rate is None:
                    tau = h[k]
                elif rate == "unbounded":
                    tau = h[k] * ((t * 7.3) % 1.0)
                else:
                    w = 2 * float(rate) / h[k] if h[k] else 0.0
                    tau = h[k] * (1 + np.sin(w * t)) / 2
                dx = dx + B @ x[i - int(round(tau / dt))]
            x[i + 1] = x[i] + dt * dx
        if not np.abs(x[-1]).max() < 0.5:
            return False
    return True


def varying_truth(data) -> bool:
    """`true_theorem`'s samples of constant delays, and `_simulated_decay` (cached)."""
    system, r, _ = robust_read(data)
    key = json.dumps(["varying", data["box"], data["model"], data["delays"], str(r)],
                     sort_keys=True)
    if key not in _TRUTH:
        _TRUTH[key] = _sampled_truth(system, r) and _simulated_decay(system, r)
    return _TRUTH[key]


@pytest.fixture(scope="module")
def varying():
    """Proven certificates of the time-varying functional: a scalar box (2 vertices, rate
    0.5) and a two-link box (one rate 0.2, one unbounded)."""
    from delaystab.spec.network_file import loads
    out = {}
    for name, text in (("scalar", SCALAR_VARYING), ("two", TWO_VARYING)):
        report = certify_robust(derive_uncertain(loads(text, file=f"{name}.yaml")))
        assert report.certificate is not None, report.to_text()
        out[name] = report.certificate
    return out


def test_the_time_varying_certificates_are_proven_and_true(varying):
    for cert in varying.values():
        result = robust_check(cert)
        assert cert["functional"] == "jensen-rcc-vertices"
        assert result.verified and varying_truth(cert)
        assert result.theorem["time_varying"] and "(t) in [0, " in result.theorem["statement"]
    text = robust_check(varying["two"]).theorem["statement"]
    assert "|tau_1'(t)| <= 0.2" in text and "tau_2(t) in [0, " in text and "any rate" in text


def _judge_varying(mutant) -> str:
    data = json.loads(json.dumps(mutant, allow_nan=True))
    try:
        result = robust_check(data)
    except FormatError as err:
        assert "\n" not in str(err)
        return "refused"
    if not result.verified:
        return "not proven"
    assert varying_truth(data), "a proven mutant states a false theorem"
    return "proven true"


def test_every_field_of_a_time_varying_certificate_mutated(varying):
    """The rates and the functional included: refused, not proven, or true."""
    seen = {"refused": 0, "not proven": 0, "proven true": 0}
    for path, mutant in mutants(varying["scalar"], every=2):
        seen[_judge_varying(mutant)] += 1
    assert seen["refused"] > 0 and seen["not proven"] > 0


@pytest.mark.parametrize("rate", ["-1/2", "x", "1/0", "1e400", 0.5, True, [], {}])
def test_a_rate_is_read_strictly(varying, rate):
    with pytest.raises(FormatError, match="rate"):
        robust_check(replaced(varying["scalar"], ("delays", 0, "rate"), rate))


def test_a_rate_above_the_proven_one_is_refused_or_proven_true(varying):
    """Every rate from 0 up, and unbounded: the decision of a rate < 1 has S_0, so a rate of
    1 or more (no S term) is refused; below 1 the block has -(1 - mu) S_0 and is re-proven,
    true, or not proven."""
    cert = varying["scalar"]
    outcomes = {}
    for rate in ("0", "1/10", "1/2", "9/10", "99/100", "1", "2", "unbounded", None):
        outcomes[rate] = _judge_varying(replaced(cert, ("delays", 0, "rate"), rate))
    assert outcomes["1/2"] == "proven true"
    assert all(outcomes[r] == "refused" for r in ("1", "2", "unbounded"))
    # a certificate proven for an unbounded rate: stated for any other rate it is refused
    # (its decision has no S_0), read at a constant delay likewise
    two = varying["two"]
    assert _judge_varying(replaced(two, ("delays", 1, "rate"), "1/2")) == "refused"


def test_a_dropped_block_or_a_broken_reciprocally_convex_bound_is_not_proven(varying):
    """A decision matrix dropped, a delay dropped (with its model term), or X_0 so large
    that [[R_0, X_0], [X_0^T, R_0]] is indefinite (the reciprocally convex bound would not
    hold): refused or not proven."""
    cert = varying["scalar"]
    with pytest.raises(FormatError, match="decision"):
        robust_check(replaced(cert, ("decision", "Q0"), DELETE))
    with pytest.raises(FormatError, match="decision"):
        robust_check(replaced(cert, ("decision", "X0"), DELETE))
    two = copy.deepcopy(varying["two"])
    del two["delays"][1]
    del two["model"]["B"][1]
    assert _judge_varying(two) in ("refused", "not proven", "proven true")
    forged = copy.deepcopy(cert)
    R = np.array(forged["decision"]["R0"])
    forged["decision"]["X0"] = (3 * R).tolist()
    assert not robust_check(forged).verified
    result = robust_check(forged)
    assert any("reciprocally convex" in name for name in result.failed)


def test_a_constant_certificate_cannot_state_rates_nor_a_varying_one_omit_them(varying, honest):
    with pytest.raises(FormatError, match="rate"):
        robust_check(replaced(varying["scalar"], ("delays", 0, "rate"), DELETE))
    with pytest.raises(FormatError, match="rate"):
        robust_check(replaced(honest["scalar_interval"], ("delays", 0, "rate"), "0"))
    # the time-varying certificate read as the constant Jensen one: its decision differs
    with pytest.raises(FormatError):
        robust_check(replaced(varying["scalar"], ("functional",), "jensen-vertices"))


def test_a_longer_time_varying_delay_is_not_proven(varying):
    """Jensen + reciprocally convex stops below the constant-delay exact margin of b = -3
    (0.6755 s): the factor raised to it is not proven."""
    cert = varying["scalar"]
    assert Fraction(cert["factor"]) < Fraction("0.6755")
    assert not robust_check(replaced(cert, ("factor",), "0.68")).verified


@pytest.fixture(scope="module")
def decoupled_certs():
    """Decoupled certificates: two pinned 2-DOF arms (two identical joint blocks) and two
    scalar blocks that differ."""
    out = {}
    for name in ("pinned_pair_2dof", "two_blocks_differ"):
        report = certify_robust(derive_uncertain(load(DATA / "robust" / f"{name}.yaml")))
        assert report.certificate["functional"] == "decoupled"
        out[name] = report.certificate
    return out


def test_the_decoupled_certificates_are_proven_and_true(decoupled_certs):
    for cert in decoupled_certs.values():
        assert judge(cert) == "proven true"


def test_every_field_of_a_decoupled_certificate_mutated(decoupled_certs):
    seen = {judge(m) for _, m in mutants(decoupled_certs["two_blocks_differ"])}
    assert seen <= {"refused", "not proven", "proven true"} and "refused" in seen


@pytest.mark.parametrize("groups", [[[0, 2], [1, 2, 3]], [[0, 2], [1]], [[2, 0], [1, 3]],
                                    [[0, 1, 2, 3]], [[0, 2], [1, 3], []], [[0, 2], [1, 4]],
                                    [[0, 2], [1, True]], "x"])
def test_decoupled_groups_are_read_strictly(decoupled_certs, groups):
    """Overlapping, missing an index, unsorted, one group, an empty group, out of range."""
    cert = dict(decoupled_certs["pinned_pair_2dof"], groups=groups)
    with pytest.raises(FormatError):
        robust_check(cert)


def _set(cert, path, value):
    out = copy.deepcopy(cert)
    node = out
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return out


def test_a_cross_entry_in_the_whole_model_is_not_proven(decoupled_certs):
    """A coupling entry between the two joint groups: the parts still prove their blocks,
    the whole is not their direct sum."""
    cert = decoupled_certs["pinned_pair_2dof"]
    mutant = _set(cert, ("model", "A", 0, "matrix", 0, 1), "1/10")
    result = robust_check(mutant)
    assert not result.verified and "decouple" in " ".join(result.failed)


def test_a_part_that_is_not_the_restriction_is_not_proven(decoupled_certs):
    """A part of a milder system (its entry changed, or the whole's changed under it), of a
    narrower box or of shorter delays: each proves something else."""
    cert = decoupled_certs["two_blocks_differ"]
    part_box = ("parts", 1, "box", 0, "hi")
    for path, value in [(("parts", 1, "model", "B", 0, 0, "matrix", 0, 0), "-1"),
                        (("model", "B", 0, 0, "matrix", 1, 1), "-3"),
                        (part_box, "-1"),
                        (("parts", 1, "delays", 0, "bound"), "1/4")]:
        mutant = _set(cert, path, value)
        try:
            result = robust_check(mutant)
        except FormatError:
            continue
        assert not result.verified, path


def test_a_part_below_the_claimed_factor_or_a_dropped_part_is_refused(decoupled_certs):
    cert = decoupled_certs["two_blocks_differ"]
    low = Fraction(cert["parts"][1]["factor"])
    assert not robust_check(_set(cert, ("factor",), str(low * 2))).verified
    assert not robust_check(_set(cert, ("parts", 0, "factor"), str(low / 2))).verified
    with pytest.raises(FormatError):
        robust_check(dict(cert, parts=cert["parts"][:1]))
    nested = copy.deepcopy(cert)
    nested["parts"][0] = copy.deepcopy(cert)
    with pytest.raises(FormatError):
        robust_check(nested)
    consensus = _set(cert, ("parts", 0, "functional"), "measurement-lasalle")
    with pytest.raises(FormatError):
        robust_check(consensus)


def test_a_part_that_does_not_prove_fails_the_whole(decoupled_certs):
    """A part's decision matrix negated: that part's blocks fail, and so does the claim."""
    cert = decoupled_certs["two_blocks_differ"]
    mutant = copy.deepcopy(cert)
    P = mutant["parts"][1]["decision"]["P"]
    mutant["parts"][1]["decision"]["P"] = [[-v for v in row] for row in P]
    result = robust_check(mutant)
    assert not result.verified and any(f.startswith("part 1: ") for f in result.failed)


def test_a_decoupled_certificate_too_large_to_prove_is_refused_before_any_work():
    """Two parts of 10 states and 16 parameters: each within the kernel's work bound
    (2^16 blocks of 30 rows), together beyond it: refused before any block is proven."""
    names = [f"p{i}" for i in range(16)]
    box = [{"name": n, "lo": "0", "hi": "1"} for n in names]

    def cert(n, groups=None, parts=None):
        eye = [[str(-int(i == j)) for j in range(n)] for i in range(n)]
        zero = [["0"] * n for _ in range(n)]
        out = {"format": "delaystab-robust-certificate/1", "box": box,
               "delays": [{"label": "tau", "bound": "1"}], "factor": "1",
               "model": {"n": n, "A": [{"monomial": [], "matrix": eye}],
                         "B": [[{"monomial": [], "matrix": zero}]]}}
        if parts is None:
            out["decision"] = {k: np.eye(n).tolist() for k in ("P", "S0", "R0")}
        else:
            out.update(functional="decoupled", groups=groups, parts=parts)
        return out
    part = cert(10)
    whole = cert(20, [list(range(10)), list(range(10, 20))], [part, part])
    with pytest.raises(FormatError, match="more proof work than the kernel does"):
        robust_check(whole)
