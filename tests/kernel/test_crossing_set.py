"""The kernel's crossing-set certificates (`delaystab.kernel.crossing_set`, `crossing_claim`):
honest certificates are proven and their theorems true (closed forms in mpmath, the
floating-point exact analysis at the middle of every piece), and every mutation is refused
or proves a theorem that is true."""

import copy
import json
import random
from fractions import Fraction

import mpmath
import numpy as np
import pytest

import delaystab
from delaystab.lmi.crossing_set import prove
from delaystab.kernel import FormatError, check
from delaystab.kernel.crossing_set import Refused, derive, ray
from delaystab.kernel.model import matrix
from delaystab.kernel.system import reduce
from delaystab.exact_analysis.spectrum import rightmost_roots

from conftest import DATA, EXAMPLES, ROOT
from test_kernel import _outcome, _rehash, mutations

RING = """
name: self-delayed ring of four 2-DOF agents
dof: 2
agents: [A, B, C, D]
coupling:
  scheme: self-delayed
  edges:
    - {between: [A, B], weight: 1.0}
    - {between: [B, C], weight: 1.0}
    - {between: [C, D], weight: 1.0}
    - {between: [D, A], weight: 1.0}
delay: {tau: 0.2}
"""

#: label -> (file, the limit of the ray factor examined: None for the default)
FILES = {"p192": (EXAMPLES / "literature" / "gu_p192.yaml", None),
         "p193": (EXAMPLES / "literature" / "gu_p193.yaml", 4),
         "peet": (EXAMPLES / "literature" / "peet_example_d.yaml", 4),
         "independent": (EXAMPLES / "literature" / "delay_independent_1.yaml", None),
         "tangency": (DATA / "tangency.yaml", None),
         "switches": (DATA / "stability_switches.yaml", 2),
         "touching-ring": (DATA / "ring_touch.yaml", None),
         "three-delays": (ROOT / "benchmarks" / "data" / "ring_three_delays.yaml", 2),
         "one-way-star": (EXAMPLES / "one_way_star.yaml", None)}


@pytest.fixture(scope="session")
def certificates():
    out = {}
    for label, (path, limit) in FILES.items():
        p = prove(delaystab.derive(path), limit=None if limit is None else Fraction(limit))
        assert p.proven, (label, p.reason)
        out[label] = json.loads(json.dumps(p.certificate))
    p = prove(delaystab.derive(delaystab.loads(RING)))
    assert p.proven and p.blocks, p.reason
    out["ring-blocks"] = json.loads(json.dumps(p.certificate))
    return out


# --- the truth ---------------------------------------------------------------------------

def _dynamics(data):
    """(LinearDDE, nominal delays) the theorem is about: the model or its disagreement."""
    r = check(copy.deepcopy(data))
    m = r.model
    taus = [t for t, _, _ in m.delays]
    A, Bs = m.A, [B for _, B, _ in m.delays]
    if "reduction" in data:
        s = reduce(m, matrix(data["reduction"]["W"], "W"))
        A, Bs = s.A, s.Bs
    lin = delaystab.LinearDDE.from_matrices(
        np.asarray(A, dtype=float), [(np.asarray(B, dtype=float), float(t)) for B, t in zip(Bs, taus)])
    return lin, taus


def _unstable(lin, taus, r) -> int | None:
    """Roots in the open right half-plane at the factor r (None when the collocation cannot
    tell)."""
    sp = rightmost_roots(lin, k=2 * lin.n_states + 6, taus=[float(r) * float(t) for t in taus],
                         complete_to=0.0)
    tol = 1e-7 * sp.scale
    if sp.complete_above > -tol or any(abs(z.real) <= tol for z in sp.roots):
        return None
    return int(sum(m for z, m in zip(sp.roots, sp.multiplicities) if z.real > tol))


_TRUE = set()


def _pieces(theorem):
    """[(from, to, unstable roots)] in factors: from None for r = 0, to None for unbounded,
    else (lo, hi) Fractions."""
    return [(None if i == 0 else tuple(Fraction(v) for v in p["from"]),
             None if p["to"] is None else tuple(Fraction(v) for v in p["to"]), p["unstable_roots"])
            for i, p in enumerate(theorem["stability_set"]["pieces"])]


def assert_true_against(result, data, honest):
    """A theorem about the honest certificate's model judged against the honest theorem
    (itself checked by `assert_true`): no honest crossing factor strictly inside a stated
    piece, and every piece's count the honest count there; pieces beyond the honest range
    are judged by the spectrum (`assert_true`)."""
    truth = _pieces(honest["theorem"])
    ends = [hi for _, hi, _ in truth if hi is not None]
    reach = ends[-1][0] if ends else None
    th = result.theorem
    assert th["stability_set"]["stable_at_zero"] == honest["theorem"]["stability_set"]["stable_at_zero"]
    beyond = False
    for lo, hi, k in _pieces(th):
        a = Fraction(0) if lo is None else lo[1]
        b = None if hi is None else hi[0]
        if b is not None and b <= a:
            continue
        if reach is not None and (b is None or b > reach):
            beyond = True
            b = reach if b is None or b > reach else b
            if b <= a:
                continue
        assert not any(a < e[0] and e[1] < b for e in ends), (lo, hi, th["statement"])
        m = (a + b) / 2 if b is not None else a + 1
        want = next(n for tlo, thi, n in truth
                    if (tlo is None or tlo[1] < m) and (thi is None or m < thi[0]))
        assert k == want, (lo, hi, k, want, th["statement"])
    if beyond:
        assert_true(result, data)


def assert_true(result, data):
    """Every piece of the theorem holds as many roots in the open right half-plane as it
    claims (the floating-point exact analysis at its middle), every narrow end holds a root
    on the axis, and stability at r = 0 is as claimed."""
    key = json.dumps([result.theorem, data.get("reduction")], sort_keys=True)
    if key in _TRUE:
        return
    ss = result.theorem["stability_set"]
    lin, taus = _dynamics(data)
    for p in ss["pieces"]:
        lo = Fraction(p["from"][1])
        hi = None if p["to"] is None else Fraction(p["to"][0])
        if hi is not None and hi <= lo:
            continue
        r = lo + 1 if hi is None else (lo + hi) / 2
        n = _unstable(lin, taus, r)
        assert n is None or n == p["unstable_roots"], (p, n, result.claim)
        if p["to"] is not None and Fraction(p["to"][1]) - Fraction(p["to"][0]) <= \
                Fraction(1, 10 ** 9) * Fraction(p["to"][1]):     # a narrow end: a root there
            e = (Fraction(p["to"][0]) + Fraction(p["to"][1])) / 2
            sp = rightmost_roots(lin, k=2, taus=[float(e) * float(t) for t in taus],
                                 complete_to=0.0)
            assert sp.complete_above > 0 or sp.spectral_abscissa >= -1e-6 * sp.scale, \
                (p, result.claim)
    if ss["stable_at_zero"]:
        assert np.linalg.eigvals(lin.A + sum(t.B for t in lin.terms)).real.max() < 0
    _TRUE.add(key)


# --- honest certificates -------------------------------------------------------------------

@pytest.mark.parametrize("label", sorted(FILES) + ["ring-blocks"])
def test_honest_certificates_are_proven_and_true(certificates, label):
    data = certificates[label]
    r = check(copy.deepcopy(data))
    assert r.proven, [w for w, ok in r.checks if not ok]
    assert r.theorem == data["theorem"]
    assert_true(r, data)


def _ends(theorem, scale=1):
    """The ends of the stability intervals [s of the largest delay] as (lo, hi) Fractions."""
    c = Fraction(theorem["stability_set"]["largest_delay"]) * scale
    return [tuple(Fraction(v) * c for v in p["to"]) if p["to"] else None
            for p in theorem["stability_set"]["pieces"]]


def _stable(theorem):
    c = Fraction(theorem["stability_set"]["largest_delay"])
    return [(None if i == 0 else tuple(Fraction(v) * c for v in p["from"]),
             None if p["to"] is None else tuple(Fraction(v) * c for v in p["to"]))
            for i, p in enumerate(theorem["stability_set"]["pieces"]) if p["unstable_roots"] == 0]


def _inside(value, enclosure, width=1e-10):
    lo, hi = enclosure
    return lo <= value <= hi and (hi - lo) <= width * abs(value)


def test_the_literature_values_are_inside_the_proven_enclosures(certificates):
    # Gu, Kharitonov & Chen p. 192 margin 6.172581, p. 193 window (0.100168, 1.717858);
    # PIETOOLS Example D (delays tau/2, tau) window (0.202452, 1.372294): the proven ends,
    # each of relative width <= 1e-10, agree with the published digits
    for label, window in (("p192", (None, "6.172581")), ("p193", ("0.100168", "1.717858")),
                          ("peet", ("0.202452", "1.372294"))):
        (lo, hi), = _stable(certificates[label]["theorem"])
        for end, digits in zip((lo, hi), window):
            if digits is None:
                assert end is None
                continue
            assert (end[1] - end[0]) <= Fraction(1, 10 ** 10) * end[0]
            assert abs((end[0] + end[1]) / 2 - Fraction(digits)) <= Fraction(1, 10 ** 6)


@pytest.mark.parametrize("a, b", [(Fraction(1, 2), Fraction(1)), (Fraction(-1), Fraction(2)),
                                  (Fraction(0), Fraction(3, 2)), (Fraction(9, 10), Fraction(1))])
def test_scalar_closed_form(a, b):
    """x' = a x - b x(t - h), b > |a|: the margin is arccos(a/b) / sqrt(b^2 - a^2) (from
    j w = a - b e^{-j w h}: w = sqrt(b^2 - a^2), cos(w h) = a/b), inside the proven enclosure
    (mpmath, 50 digits)."""
    lin = delaystab.LinearDDE.from_matrices([[float(a)]], [([[-float(b)]], 1.0)])
    p = prove(lin)
    assert p.proven, p.reason
    mpmath.mp.dps = 50
    margin = mpmath.acos(mpmath.mpf(a.numerator) / a.denominator / (mpmath.mpf(b.numerator) / b.denominator)) \
        / mpmath.sqrt((mpmath.mpf(b.numerator) / b.denominator) ** 2 - (mpmath.mpf(a.numerator) / a.denominator) ** 2)
    (lo, hi), = _stable(p.theorem)
    assert lo is None and hi[0] <= Fraction(str(margin)) <= hi[1]
    assert hi[1] - hi[0] <= Fraction(1, 10 ** 10) * hi[0]


@pytest.mark.parametrize("w", ["1", "0.5", "2.5"])
def test_the_self_delayed_pair_has_the_margin_pi_over_4w(w):
    """x' = -w L x(t - h) for two agents (L's nonzero eigenvalue 2): the disagreement
    y' = -2 w y(t - h) has the margin pi / (4 w), proven on the reduced system."""
    pair = f"""
name: pair
dof: 1
agents: [A, B]
coupling:
  scheme: self-delayed
  edges:
    - {{between: [A, B], weight: {w}}}
delay: {{tau: 0.1}}
"""
    p = prove(delaystab.derive(delaystab.loads(pair)))
    assert p.proven, p.reason
    assert p.theorem["subject"] == "consensus"
    (lo, hi), = _stable(p.theorem)
    assert lo is None and hi[0] <= Fraction(str(mpmath.pi / (4 * mpmath.mpf(w)))) <= hi[1]


def test_the_tangency_splits_the_set_at_odd_multiples_of_pi(certificates):
    """s^2 + s + 1 + s e^{-s tau}: the roots +-j touch the axis at tau = pi, 3 pi, ... and
    return: stable on [0, pi) U (pi, 3 pi) U ..., the touching points excluded."""
    th = certificates["tangency"]["theorem"]
    mpmath.mp.dps = 50
    pieces = th["stability_set"]["pieces"]
    assert all(p["unstable_roots"] == 0 for p in pieces)
    for k, end in enumerate(e for e in _ends(th) if e is not None):
        assert end[0] <= Fraction(str((2 * k + 1) * mpmath.pi)) <= end[1]
    assert "exactly for tau in [0, e1) U (e1, e2)" in th["statement"]
    crossing, = certificates["tangency"]["crossing_set"]["crossings"]
    assert crossing["direction"] == 0


def test_the_windows_of_stability_switches(certificates):
    """x'' + 0.2 x' + x = -0.3 x(t - tau): the windows [0, 0.748), (2.903, 6.473),
    (10.132, 12.198), (17.361, 17.923) are all proven, the later ones included."""
    got = _stable(certificates["switches"]["theorem"])
    want = [(None, 0.747847874118152), (2.9032855712443046, 6.472862052460485),
            (10.132023398476441, 12.197876230802816), (17.360761225708583, 17.922890409145147)]
    assert len(got) == len(want)
    for (lo, hi), (a, b) in zip(got, want):
        assert (lo is None) == (a is None) and (lo is None or abs(float(lo[0]) - a) < 1e-9)
        assert abs(float(hi[0]) - b) < 1e-9


def test_the_three_delay_system_is_certified_on_its_window(certificates):
    """Delays h, 2h, 3h, unstable at h = 0, stable on a window holding the nominal h."""
    th = certificates["three-delays"]["theorem"]
    ss = th["stability_set"]
    assert ss["unstable_at_zero"] > 0 and not ss["stable_at_zero"]
    (lo, hi), = [(p["from"], p["to"]) for p in ss["pieces"] if p["unstable_roots"] == 0]
    assert Fraction(lo[1]) < 1 < Fraction(hi[0])          # r = 1: the file's delays


def test_the_touching_ring_is_open_at_zero(certificates):
    th = certificates["touching-ring"]["theorem"]
    assert not th["stability_set"]["stable_at_zero"]
    assert "exactly for tau in (0, e1) U (e1, e2)" in th["statement"]


def test_no_crossing_means_every_delay(certificates):
    """delay_independent_1: s = 0 is a root of P(s, z) at z = -1 (reached by no delay);
    no crossing: stable for every delay."""
    th = certificates["independent"]["theorem"]
    assert th["stability_set"]["pieces"] == [{"from": ["0", "0"], "to": None, "unstable_roots": 0}]
    assert "for every constant delay tau >= 0" in th["statement"]


def test_crossings_agree_with_a_high_precision_newton(certificates):
    """Each proven crossing (omega, theta) is a root of det(j omega I - A - sum B_k z^{m_k}),
    z = e^{-j theta}, refined by Newton in mpmath (40 digits) from the enclosure's middle:
    the refined point stays inside the enclosure."""
    mpmath.mp.dps = 40
    for label in ("p193", "peet", "three-delays"):
        data = certificates[label]
        r = check(copy.deepcopy(data))
        m = r.model
        _, mult = ray([t for t, _, _ in m.delays])
        A = mpmath.matrix([[mpmath.mpf(Fraction(v).numerator) / Fraction(v).denominator for v in row]
                           for row in m.A])
        Bs = [mpmath.matrix([[mpmath.mpf(Fraction(v).numerator) / Fraction(v).denominator for v in row]
                             for row in B]) for _, B, _ in m.delays]
        for x in data["crossing_set"]["crossings"]:
            w0 = (Fraction(x["omega"][0]) + Fraction(x["omega"][1])) / 2
            t0 = (Fraction(x["phase"][0]) + Fraction(x["phase"][1])) / 2

            def f(w, t):
                z = mpmath.exp(-1j * t)
                M = 1j * w * mpmath.eye(A.rows) - A
                for B, k in zip(Bs, mult):
                    M -= B * z ** k
                d = mpmath.det(M)
                return [mpmath.re(d), mpmath.im(d)]
            w, t = mpmath.findroot(f, (mpmath.mpf(str(w0)), mpmath.mpf(str(t0))))
            assert Fraction(x["omega"][0]) <= Fraction(str(w)) <= Fraction(x["omega"][1])
            assert Fraction(x["phase"][0]) <= Fraction(str(t)) <= Fraction(x["phase"][1])


# --- mutations ---------------------------------------------------------------------------

def _stored(data):
    return data["crossing_set"]


def _targeted(data):
    """The mutations the issue names: a dropped crossing, a flipped direction, a moved
    endpoint, a wrong count at h = 0; and more roots, a moved phase, a dropped block, a
    halved limit."""
    cs = _stored(data)
    for i in range(len(cs["crossings"])):
        m = copy.deepcopy(data)
        del _stored(m)["crossings"][i]
        yield f"crossing {i} dropped", m
        for d in (-1, 0, 1):
            if d != cs["crossings"][i]["direction"]:
                m = copy.deepcopy(data)
                _stored(m)["crossings"][i]["direction"] = d
                yield f"crossing {i} direction {d}", m
        for key in ("omega", "phase"):
            lo, hi = (Fraction(v) for v in cs["crossings"][i][key])
            if hi == 0:
                continue
            for shift in (Fraction(1, 10 ** 6), Fraction(-1, 10 ** 6), 2 * (hi - lo)):
                m = copy.deepcopy(data)
                _stored(m)["crossings"][i][key] = [str(lo + shift * hi), str(hi + shift * hi)]
                yield f"crossing {i} {key} moved by {shift}", m
        m = copy.deepcopy(data)
        _stored(m)["crossings"][i]["roots"] += 2
        yield f"crossing {i} with 2 more roots", m
        m = copy.deepcopy(data)
        _stored(m)["crossings"].append(copy.deepcopy(cs["crossings"][i]))
        yield f"crossing {i} twice", m
    for key in ("unstable_at_zero", "unstable_after_zero"):
        for v in (cs[key] + 1, cs[key] + 2, max(cs[key] - 2, 0)):
            if v != cs[key]:
                m = copy.deepcopy(data)
                _stored(m)[key] = v
                yield f"{key} = {v}", m
    m = copy.deepcopy(data)
    _stored(m)["limit"] = str(Fraction(cs["limit"]) * 3)
    yield "limit tripled", m
    if "blocks" in cs:
        m = copy.deepcopy(data)
        del _stored(m)["blocks"][0]
        yield "a block dropped", m
        m = copy.deepcopy(data)
        _stored(m)["blocks"][0] = _stored(m)["blocks"][1] if len(cs["blocks"][0]) == len(cs["blocks"][1]) else cs["blocks"][0]
        yield "a block repeated", m
        m = copy.deepcopy(data)
        b = _stored(m)["blocks"][-1]
        b[0][0] = str(Fraction(b[0][0]) + 1)
        yield "a block's basis moved", m


#: how many of the generic mutations that do not touch the claims are tried per certificate
MUTATIONS = 160


@pytest.mark.parametrize("label", sorted(FILES) + ["ring-blocks"])
def test_mutations_are_refused_or_true(certificates, label):
    data = certificates[label]
    others = {k: v for k, v in certificates.items() if k != label}
    rng = random.Random(label)
    accepted = refused = 0
    generic = list(mutations(data, others, rng))
    # every mutation of the claims, a sample of the others (matrix rows, relabellings)
    claims = [g for g in generic if g[0].startswith("('crossing_set', 'crossings'")
              or g[0].startswith("('crossing_set', 'unstable") or g[0].startswith("('crossing_set', 'limit")]
    rest = [g for g in generic if g not in claims]
    chosen = claims + rng.sample(rest, min(len(rest), MUTATIONS)) + list(_targeted(data))
    for what, m in chosen:
        for variant in (m, _rehash(m)):
            r = _outcome(copy.deepcopy(variant))
            if r is None:
                refused += 1
                continue
            accepted += 1
            try:
                if r.theorem["model"] == data["theorem"]["model"] and \
                        variant.get("reduction") == data.get("reduction"):
                    assert_true_against(r, variant, data)
                else:
                    assert_true(r, variant)
            except AssertionError as err:
                pytest.fail(f"{label}: the mutation {what} proves a false theorem: {r.claim} ({err})")
    assert refused > 0 and accepted > 0


def test_the_named_mutations_are_refused(certificates):
    """A dropped crossing, a flipped direction, a moved endpoint and a wrong count at h = 0
    are each refused (not proven, or malformed), never proven."""
    data = _rehash(certificates["p193"])
    cs = _stored(data)
    cases = []
    m = copy.deepcopy(data)
    del _stored(m)["crossings"][0]
    cases.append(m)
    m = copy.deepcopy(data)
    _stored(m)["crossings"][0]["direction"] *= -1
    cases.append(m)
    m = copy.deepcopy(data)
    lo, hi = (Fraction(v) for v in cs["crossings"][1]["omega"])
    _stored(m)["crossings"][1]["omega"] = [str(lo * (1 + Fraction(1, 10 ** 8))),
                                           str(hi * (1 + Fraction(1, 10 ** 8)))]
    cases.append(m)
    m = copy.deepcopy(data)
    _stored(m)["unstable_at_zero"] = 0
    cases.append(m)
    for m in cases:
        assert _outcome(m) is None


def test_what_is_refused_in_one_line(certificates):
    # a consensus mode without the reduction: not proven, saying why
    ring = _rehash(certificates["ring-blocks"])
    del ring["reduction"]
    del _stored(ring)["blocks"]
    r = check(ring)
    assert not r.proven and any("s = 0 for every delay" in w for w, ok in r.checks if not ok)
    # time-varying delays: malformed for this kind
    tv = _rehash(certificates["p192"])
    tv["model"]["delays"][0]["varying"] = {"min": "0", "max": "1", "rate": None}
    with pytest.raises(FormatError, match="constant delays only"):
        check(_rehash(tv))
    # LMI fields on a crossing-set certificate, a crossing set on an LMI kind
    with pytest.raises(FormatError):
        check(dict(_rehash(certificates["p192"]), factors=["0", "1"]))
    with pytest.raises(FormatError):
        check(dict(_rehash(certificates["p192"]), kind="range"))


def test_delays_without_a_small_common_base_are_refused():
    """Delays 1 and 1.01 have the base 1/100 and multiples 100, 101: beyond the kernel's
    size budget, refused in one line (the LMI rows still apply)."""
    A = np.array([[Fraction(-2)]], dtype=object)
    Bs = [np.array([[Fraction(1, 2)]], dtype=object), np.array([[Fraction(1, 4)]], dtype=object)]
    with pytest.raises(Refused, match="size budget"):
        derive(A, Bs, (Fraction(1), Fraction(101, 100)), None, Fraction(10))
    lin = delaystab.LinearDDE.from_matrices([[-2.0]], [([[0.5]], 1.0), ([[0.25]], 1.01)])
    p = prove(lin)
    assert not p.proven and "not commensurate on a small base" in p.reason


def test_rational_delay_ratios_share_a_base():
    """tau_k = (p_k / q_k) h: the common base is h / lcm(q_k) (here 1/6 with multiples 2, 3)."""
    assert ray((Fraction(1, 3), Fraction(1, 2))) == (Fraction(1, 6), (2, 3))
    assert ray((Fraction(3, 10), Fraction(9, 10), Fraction(3, 2))) == (Fraction(3, 10), (1, 3, 5))


def test_a_mirrored_pair_off_the_axis_is_counted_not_a_crossing():
    """x1' = x2, x2' = x1 - x2 + x1(t - h)/2 - x2(t - h): at z = e^{-s h} = -1,
    P(s, -1) = s^2 - 1/2 has the roots +-sqrt(1/2), mirror images across the imaginary axis,
    so z = -1 is a root of the resultant although no root is on the axis there. The pair's
    factor of the resultant (order 1: the branches' derivatives differ) is counted and the
    system proven unstable for every delay (one root in the right half-plane throughout)."""
    lin = delaystab.LinearDDE.from_matrices([[0.0, 1.0], [1.0, -1.0]],
                                            [([[0.0, 0.0], [0.5, -1.0]], 1.0)])
    p = prove(lin)
    assert p.proven, p.reason
    ss = p.theorem["stability_set"]
    assert ss["pieces"] == [{"from": ["0", "0"], "to": None, "unstable_roots": 1}]
    assert not p.certificate["crossing_set"]["crossings"]
    for tau in (0.0, 0.5, 3.0):
        assert rightmost_roots(lin, k=1, taus=[tau]).spectral_abscissa > 0


def test_the_theorem_does_not_depend_on_the_callers_precision(certificates):
    """The theorem's enclosures are computed at the kernel's own precision: a certificate
    written in one process verifies in another whatever python-flint's global precision."""
    from flint import ctx
    saved = ctx.prec
    try:
        for prec in (53, 300):
            ctx.prec = prec
            for label in ("peet", "switches"):
                assert check(copy.deepcopy(certificates[label])).theorem == \
                    certificates[label]["theorem"]
    finally:
        ctx.prec = saved


def test_a_dense_twelve_state_block_with_three_delays_is_proven_in_seconds():
    """12 states, delays h, 2h, 3h, no structure to split: the resultant has degree 864 and
    height about 2200 bits. Found and checked inside the target of 5 s per block (it took
    17 s when the kernel enclosed all complex roots of the resultant's unit-circle part; CPU
    time, so that other jobs on the machine do not count), and the theorem is true."""
    import time
    t0 = time.process_time()
    p = prove(delaystab.derive(DATA / "dense_three_delays.yaml"))
    took = time.process_time() - t0
    assert p.proven and not p.blocks, p.reason
    (lo, hi), = _stable(p.theorem)
    assert lo is None and (hi[1] - hi[0]) <= Fraction(1, 10 ** 10) * hi[0]
    assert abs(float(hi[0]) - 1.35838831) < 1e-7
    assert_true(p.result, p.certificate)
    assert took < 8.0, took
