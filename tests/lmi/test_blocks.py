"""Certificates found block by block (delaystab.lmi.blocks): the rebuilt matrices make the
whole programme the direct sum of the blocks', the certified delays agree with one solve of
the whole system, every certificate is proven by the kernel on the whole system, and a wrong
decomposition can only make a proof fail."""

from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest

import delaystab
from delaystab.lmi.blocks import BlockCertifier, Plan, certifier, plan_of, rebuild, structured
from delaystab.lmi.certificate import builder
from delaystab.lmi.ops import FloatOps
from delaystab.lmi.search import Certifier
from delaystab.lmi.system import cert_system
from delaystab.lmi.table import certify


def _ring(p, seed=0, several=False):
    """p two-state agents on a ring, coupled without delay, each delayed on itself; the
    states mixed by a random orthogonal matrix (no structure visible in the basis)."""
    L = 2 * np.eye(p) - np.roll(np.eye(p), 1, 0) - np.roll(np.eye(p), -1, 0)
    A = np.kron(np.eye(p), [[0.0, 1.0], [-2.0, -1.0]]) - np.kron(L, [[0.0, 0.0], [0.3, 0.1]])
    B = np.kron(np.eye(p), [[0.0, 0.0], [-0.5, 0.0]])
    Q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((2 * p, 2 * p)))
    terms = [(Q.T @ B @ Q, 1.0)]
    if several:
        terms.append((Q.T @ np.kron(L, [[0.0, 0.0], [0.05, 0.0]]) @ Q, 2.0))
    return delaystab.LinearDDE.from_matrices(Q.T @ A @ Q, terms)


PATH = """
name: weighted path, self-delayed
dof: 1
agents: [a, b, c, d, e, f]
coupling:
  scheme: self-delayed
  edges:
    - {between: [a, b], weight: 1.0}
    - {between: [b, c], weight: 2.0}
    - {between: [c, d], weight: 0.5}
    - {between: [d, e], weight: 1.5}
    - {between: [e, f], weight: 1.0}
delay: {tau: 0.1}
"""


def _sizes(plan):
    return sorted((s.n, len(copies)) for s, copies in plan.blocks)


def test_plans_of_mixed_and_reduced_systems():
    plan = plan_of(cert_system(_ring(5)))
    assert plan is not None and sum(s.n * len(c) for s, c in plan.blocks) == 10
    assert max(s.n for s, _ in plan.blocks) == 2
    # the disagreement dynamics of a path (a consensus mode, non-orthogonal rational basis W):
    # one-state blocks, every eigenvalue of the Laplacian its own
    path = cert_system(delaystab.derive(delaystab.loads(PATH)))
    assert path.reduction == "disagreement"
    assert _sizes(plan_of(path)) == [(1, 1)] * 5
    # nothing to split: no plan, the plain certifier
    one = delaystab.LinearDDE.from_matrices([[0.0, 1.0], [-2.0, -1.0]], [([[0, 0], [-0.5, 0]], 1.0)])
    assert plan_of(cert_system(one)) is None
    assert type(certifier(cert_system(one), builder("jensen"), 1)) is Certifier


@pytest.mark.parametrize("source", ["ring", "path"])
@pytest.mark.parametrize("order", [0, 2])
def test_rebuilt_matrices_make_the_whole_programme_the_direct_sum(source, order):
    """Random definite block matrices, rebuilt: every block of the whole programme is
    congruent, through I (x) T (T the copies' columns side by side; orthogonal unless the
    system is the disagreement dynamics), to the direct sum of the blocks' programmes: its
    congruence back has exactly the blocks' eigenvalues, with the copies' multiplicities."""
    system = cert_system(_ring(4) if source == "ring" else
                         delaystab.derive(delaystab.loads(PATH)))
    plan = plan_of(system)
    build = builder("bessel-legendre")
    rng = np.random.default_rng(order)
    values, eigs = [], {}
    for s, copies in plan.blocks:
        prog = build(s, FloatOps(), order=order)
        vals = {}
        for v in prog.variables:
            M = rng.standard_normal((v.size, v.size))
            vals[v.name] = M @ M.T + np.eye(v.size)
        values.append(vals)
        for blk in prog.blocks:
            M = _value(blk, vals, 0.7)
            eigs.setdefault(blk.name, []).extend(list(np.linalg.eigvalsh(M)) * len(copies))
    full = rebuild(values, plan, system.n)
    whole = build(system, FloatOps(), order=order)
    Tinv = np.linalg.inv(np.hstack([Q for _, copies in plan.blocks for Q in copies]))
    if source == "ring":
        assert Tinv == pytest.approx(np.hstack([Q for _, c in plan.blocks for Q in c]).T, abs=1e-12)
    for blk in whole.blocks:
        K = np.kron(np.eye(blk.size // system.n), Tinv)
        got = np.sort(np.linalg.eigvalsh(K @ _value(blk, full, 0.7) @ K.T))
        want = np.sort(eigs[blk.name])
        assert got == pytest.approx(want, rel=1e-9, abs=1e-9 * np.abs(want).max())


def _value(block, X, r):
    coeff = {0: 1.0, 1: r, 2: r * r, -1: 1 / r}
    total = 0
    for t in block.terms:
        M = t.left if t.var is None else t.left.T @ X[t.var] @ t.right
        if t.var is not None and t.sym:
            M = M + M.T
        total = total + coeff[t.power] * M
    return 0.5 * (total + total.T)


def _certified(result, kind):
    row = next(r for r in result.rows if r.kind == kind and r.certificate is not None)
    return row.certificate


@pytest.mark.parametrize("case", ["ring", "path", "several"])
def test_block_certificates_agree_with_one_solve_and_are_proven(case):
    source = {"ring": lambda: _ring(4), "several": lambda: _ring(3, several=True),
              "path": lambda: delaystab.derive(delaystab.loads(PATH))}[case]()
    method = ("coupled-bessel-legendre", 0) if case == "several" else ("jensen", None)
    kinds = ("point",) if case == "several" else ("point", "range")
    system = cert_system(source)
    assert plan_of(system) is not None
    assert isinstance(certifier(system, builder(method[0]), 1, params={} if method[1] is None
                                else {"order": method[1]}), BlockCertifier)
    blocks = certify(source, methods=[method], kinds=kinds, rtol=1e-5)
    dense = certify(source, methods=[method], kinds=kinds, rtol=1e-5, structure=False)
    for kind in kinds:
        b, d = _certified(blocks, kind), _certified(dense, kind)
        assert b.tau_certified == pytest.approx(d.tau_certified, rel=1e-4)
        for cert in (b, d):
            (v,) = delaystab.verify(cert.to_json())
            assert v.verified, [w for w, ok in v.checks if not ok]


def test_decay_and_time_varying_rows_through_blocks():
    r = certify(_ring(4), methods=[("jensen", None)], kinds=("time-varying",), decay=0.05)
    proven = [row for row in r.rows if row.certificate is not None]
    assert {row.claim.value for row in proven} >= {"time-varying", "decay-rate", "decay"}
    for row in proven:
        (v,) = delaystab.verify(row.certificate.to_json())
        assert v.verified, [w for w, ok in v.checks if not ok]


def test_a_wrong_decomposition_only_fails_the_proof():
    """Blocks solved for the wrong matrices (every block's delayed term dropped): near the
    limit their solutions, rebuilt, do not solve the whole programme. The attempt is proven
    block by block (for the wrong blocks) and only provisional; confirming it fails: the
    kernel proves the whole system, the decomposition is not trusted."""
    from delaystab.lmi.search import largest
    system = cert_system(_ring(5))
    plan = plan_of(system)
    good = BlockCertifier(system, builder("jensen"), 1, plan=plan)
    best = largest(lambda r: good.attempt([Fraction(r).limit_denominator(10 ** 8)]), 2.0,
                   rtol=1e-3)
    r = best.points[0]
    bad = Plan(tuple((replace(s, Bs=tuple(0 * B for B in s.Bs)), c) for s, c in plan.blocks),
               plan.residual)
    wrong = BlockCertifier(system, builder("jensen"), 1, plan=bad)
    a = wrong.attempt([r])
    assert a.margin is not None and a.margin < 0       # the wrong blocks solve...
    assert a.provisional and a.parts                   # ...and are proven as blocks...
    c = wrong.confirm(a)
    assert not c.verified and c.failed and c.values is None   # ...but not the whole system
    assert not c.provisional
    # the right blocks' attempt confirms, and confirming twice is a no-op
    g = good.confirm(good.attempt([r]))
    assert g.verified and not g.provisional and good.confirm(g) is g


def test_structure_off_uses_one_programme():
    system = cert_system(_ring(5))
    with structured(False):
        assert type(certifier(system, builder("jensen"), 1)) is Certifier
    assert isinstance(certifier(system, builder("jensen"), 1), BlockCertifier)
    # an L2-gain programme (input and output not decomposed): one programme
    assert type(certifier(system, builder("jensen"), 1, params={"l2": True})) is Certifier
    # a decay view keeps the plan, with the decay on every block
    view = replace(system, decay=(Fraction(1, 20), Fraction(1)))
    assert all(s.decay == view.decay for s, _ in plan_of(view).blocks)


def test_the_orthogonal_coordinates_are_computed_once_per_system():
    """The table's exact analysis and its block plan both ask for a disagreement system's
    orthonormal coordinates (an eigendecomposition at the system's size): the second call
    returns the first's read-only arrays, equal to a fresh computation."""
    import delaystab
    import numpy as np
    from delaystab.lmi import blocks
    from delaystab.lmi.system import cert_system
    from conftest import EXAMPLES
    system = cert_system(delaystab.derive(EXAMPLES / "paper_three_arms.yaml"))
    assert system.reduction == "disagreement"
    first = blocks.orthogonal_coordinates(system)
    second = blocks.orthogonal_coordinates(system)
    assert second[0] is first[0] and all(a is b for a, b in zip(second[1], first[1]))
    assert not first[0].flags.writeable
    fresh = blocks._orthogonal_coordinates(system)
    assert np.array_equal(fresh[0], first[0])


def test_a_lower_order_found_block_by_block_is_embedded_block_by_block(monkeypatch):
    """The point search of a higher Bessel-Legendre order starts from the lower order's
    certificate: when both are solved block by block on one plan, the embedding is proven
    block by block (the whole system's proof comes once, with the certificate kept), and
    the higher order still certifies at least the lower order's delay."""
    from delaystab.exact_analysis.analysis import stability_set
    from delaystab.lmi import claims
    from delaystab.lmi.blocks import analysed
    system = cert_system(_ring(6))
    exact = stability_set(analysed(system), check=False)
    low = claims.search_window(system, "wirtinger", None, "point", exact, 4.0, "auto", 1e-3)
    assert isinstance(low.certificate.pieces[0].matrices, claims.Rebuilt)
    whole = []
    real = BlockCertifier._prove_whole
    monkeypatch.setattr(BlockCertifier, "_prove_whole",
                        lambda self, v, p: whole.append(p) or real(self, v, p))
    cert = certifier(system, builder("bessel-legendre"), 1, "auto", {"order": 2})
    start = claims._embedded(cert, "bessel-legendre", 2, low.certificate)
    assert start is not None and start.verified and start.provisional and not whole
    assert cert.confirm(start).verified and len(whole) == 1
    high = claims.search_window(system, "bessel-legendre", 2, "point", exact, 4.0, "auto", 1e-3,
                                start=low.certificate)
    assert high.certificate.factors[0] >= low.certificate.factors[0]
