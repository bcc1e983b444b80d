"""The rigorous float backend of the kernel (delaystab.kernel.float_proof): every operation
encloses the exact rational result, and the definiteness test never proves a matrix (or a
box of matrices) that is not positive definite, tried on matrices made to fool it."""

from fractions import Fraction

import numpy as np
import pytest

from delaystab.kernel.float_proof import Interval, IntervalOps, positive_definite
from delaystab.kernel.ops import BallOps
from delaystab.kernel.ops import positive_definite as ball_positive_definite

OPS = IntervalOps()


def _fractions(rng, shape, den=(3, 7, 10, 1 << 60)):
    """Random exact rationals, many not binary (1/3, 1/10) and some tiny or huge."""
    out = np.empty(shape, dtype=object)
    for idx in np.ndindex(*shape):
        num = int(rng.integers(-10 ** 6, 10 ** 6))
        out[idx] = Fraction(num, int(rng.choice(den))) * Fraction(10) ** int(rng.integers(-8, 8))
    return out


def _exact_product(a, b):
    n, k = a.shape
    m = b.shape[1]
    out = np.empty((n, m), dtype=object)
    for i in range(n):
        for j in range(m):
            out[i, j] = sum((a[i, t] * b[t, j] for t in range(k)), Fraction(0))
    return out


def _encloses(iv: Interval, exact) -> bool:
    for idx in np.ndindex(*exact.shape):
        lo = Fraction(float(iv.mid[idx])) - Fraction(float(iv.rad[idx]))
        hi = Fraction(float(iv.mid[idx])) + Fraction(float(iv.rad[idx]))
        if not lo <= exact[idx] <= hi:
            return False
    return True


@pytest.mark.parametrize("seed", range(6))
def test_operations_enclose_the_exact_result(seed):
    rng = np.random.default_rng(seed)
    a, b = _fractions(rng, (5, 7)), _fractions(rng, (7, 4))
    c = _fractions(rng, (5, 4))
    A, B, C = OPS.mat(a), OPS.mat(b), OPS.mat(c)
    ab = _exact_product(a, b)
    assert _encloses(A, a) and _encloses(B, b)
    assert _encloses(OPS.mul(A, B), ab)
    assert _encloses(OPS.add(OPS.mul(A, B), C), ab + c)
    q = Fraction(-7, 3)
    assert _encloses(OPS.scale(q, OPS.mul(A, B)), ab * q)
    assert _encloses(OPS.T(A), a.T)
    sym = _fractions(rng, (4, 4))
    assert _encloses(OPS.sym(OPS.mat(sym)), (sym + sym.T) * Fraction(1, 2))
    # a product of products: radii propagate
    assert _encloses(OPS.mul(OPS.mul(OPS.T(B), OPS.T(A)), C), _exact_product(_exact_product(b.T, a.T), c))
    # zero rows, columns and inner indices are skipped exactly
    z = a.copy()
    z[:, 2] = Fraction(0)
    z[1, :] = Fraction(0)
    assert _encloses(OPS.mul(OPS.mat(z), B), _exact_product(z, b))


@pytest.mark.parametrize("seed", range(2))
def test_large_products_enclose_the_exact_result(seed):
    """Products large enough for the Cauchy-Schwarz radius (over `SMALL` entries), with and
    without radii on either side."""
    from delaystab.kernel.float_proof import SMALL
    rng = np.random.default_rng(10 + seed)
    a, b = _fractions(rng, (40, 60)), _fractions(rng, (60, 45))
    assert a.size + b.size >= SMALL
    A, B = OPS.mat(a), OPS.mat(b)
    assert np.any(A.rad) and np.any(B.rad)
    ab = _exact_product(a, b)
    assert _encloses(OPS.mul(A, B), ab)
    dyadic_a = np.vectorize(lambda q: Fraction(float(q)))(a)
    assert not np.any(OPS.mat(dyadic_a).rad)
    assert _encloses(OPS.mul(OPS.mat(dyadic_a), B), _exact_product(dyadic_a, b))
    assert _encloses(OPS.mul(A, OPS.mat(dyadic_a.T)), _exact_product(a, dyadic_a.T))
    # zero rows and columns, contiguous and scattered: the product over the support only
    z = a.copy()
    z[:10, :] = Fraction(0)
    z[:, [3, 17, 18, 40]] = Fraction(0)
    y = b.copy()
    y[:, 20:] = Fraction(0)
    for left, right in ((z, b), (a, y), (z, y)):
        assert _encloses(OPS.mul(OPS.mat(left), OPS.mat(right)), _exact_product(left, right))


@pytest.mark.parametrize("seed", range(2))
def test_sparse_factors_enclose_the_exact_product(seed):
    """A factor of mostly zeros is multiplied as a sparse matrix (`_product`): the product
    still encloses the exact one, on either side, with scattered non-zeros (no zero row or
    column to skip) and radii on the dense side."""
    from delaystab.kernel import float_proof
    rng = np.random.default_rng(20 + seed)
    n = 70
    sparse = np.full((n, n), Fraction(0), dtype=object)
    for i in range(n):
        for j in rng.choice(n, 2, replace=False):
            sparse[i, j] = _fractions(rng, (1, 1))[0, 0]
    sparse[np.arange(n), (np.arange(n) + 1) % n] = Fraction(1, 3)
    dense = _fractions(rng, (n, 12))
    S, D = OPS.mat(sparse), OPS.mat(dense)
    assert np.count_nonzero(S.mid) <= float_proof.SPARSE * S.mid.size
    assert S.mid.size >= float_proof.SMALL and np.any(D.rad)
    calls = []
    real = float_proof.csr_matrix
    float_proof.csr_matrix = lambda m: calls.append(m.shape) or real(m)
    try:
        left, right = OPS.mul(S, D), OPS.mul(OPS.T(D), OPS.T(S))
    finally:
        float_proof.csr_matrix = real
    assert len(calls) >= 2                       # the sparse path ran, on both sides
    assert _encloses(left, _exact_product(sparse, dense))
    assert _encloses(right, _exact_product(dense.T, sparse.T))


def test_scale_exp_encloses_the_exponential():
    from flint import arb, ctx
    ctx.prec = 256
    a = _fractions(np.random.default_rng(1), (3, 3))
    x = Fraction(3, 10)
    iv = OPS.scale_exp(x, OPS.mat(a))
    e = arb(3) / 10
    e = e.exp()
    for idx in np.ndindex(3, 3):
        exact = e * arb(a[idx].numerator) / a[idx].denominator
        lo = arb(float(iv.mid[idx])) - arb(float(iv.rad[idx]))
        hi = arb(float(iv.mid[idx])) + arb(float(iv.rad[idx]))
        assert lo < exact < hi


def _spd(rng, n, lam_min, cond=1e3):
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    lam = np.concatenate([[lam_min], np.geomspace(1.0, cond, n - 1)]) if n > 1 else [lam_min]
    return (Q * lam) @ Q.T


@pytest.mark.parametrize("n", [1, 2, 7, 40, 200])
def test_definite_matrices_are_proven(n):
    rng = np.random.default_rng(n)
    M = _spd(rng, n, 1e-3)
    M = (M + M.T) / 2
    assert positive_definite(Interval(M))
    # and a box of matrices around it, all definite
    assert positive_definite(Interval(M, np.full_like(M, 1e-3 / (10 * n))))


@pytest.mark.parametrize("n", [1, 2, 7, 40, 200])
def test_indefinite_semidefinite_and_boundary_matrices_are_not_proven(n):
    rng = np.random.default_rng(100 + n)
    ball = BallOps()
    for lam in (-1e-3, -1e-12, -1e-15, 0.0, 1e-14):
        M = _spd(rng, n, lam)
        M = (M + M.T) / 2
        if lam <= -1e-12:
            assert not positive_definite(Interval(M)), lam
        # at the boundary the rounded matrix is what it is: never more than the exact test
        assert not positive_definite(Interval(M)) or ball_positive_definite(ball.mat(M)), lam
    # a singular PSD matrix exactly: rank one, integer entries (exact products)
    v = rng.integers(-5, 6, size=(n, 1)).astype(float)
    v[0, 0] = 1.0
    if n > 1:
        assert not positive_definite(Interval(v @ v.T))
    assert not positive_definite(Interval(-np.eye(n)))
    assert not positive_definite(Interval(np.zeros((n, n))))


@pytest.mark.parametrize("n", [2, 7, 40])
def test_a_box_holding_an_indefinite_matrix_is_not_proven(n):
    rng = np.random.default_rng(7 * n)
    delta = 1e-4
    M = _spd(rng, n, delta)
    M = (M + M.T) / 2
    # the box holds M - 2 delta I (each diagonal entry moved by its radius): indefinite
    rad = np.zeros_like(M)
    np.fill_diagonal(rad, 2 * delta)
    assert not positive_definite(Interval(M, rad))
    # an off-diagonal radius alone can make the box indefinite too
    w = np.linalg.eigh(M)[1][:, 0]
    rad = 2 * delta * np.abs(np.outer(w, w)) + 0.0
    assert not positive_definite(Interval(M, rad))


def test_an_asymmetric_midpoint_is_judged_by_the_exact_symmetric_matrix():
    # the exact matrix is symmetric; a midpoint off by its radius must not help
    M = np.array([[1.0, 2.0], [0.0, 1.0]])        # symmetric part [[1, 1], [1, 1]]: singular
    assert not positive_definite(Interval(M))
    assert not positive_definite(Interval(M, np.full((2, 2), 0.5)))


@pytest.mark.parametrize("seed", range(40))
def test_never_more_than_the_ball_proof(seed):
    """Random symmetric matrices near the boundary: a float proof implies a ball proof (and
    well inside, the float proof succeeds too)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 12))
    lam = float(rng.choice([-1e-6, -1e-9, 0.0, 1e-9, 1e-6, 1e-2]))
    M = _spd(rng, n, lam, cond=10.0)
    M = (M + M.T) / 2
    ball = BallOps()
    proven_ball = ball_positive_definite(ball.mat(M))
    proven_float = positive_definite(Interval(M))
    assert not proven_float or proven_ball
    if lam >= 1e-6:
        assert proven_float
    if lam <= 0:
        assert not proven_float
