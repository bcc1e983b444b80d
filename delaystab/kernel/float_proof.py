"""A rigorous floating-point backend of the criteria, for programmes too large for balls.

`IntervalOps` has the interface of `delaystab.kernel.ops.BallOps` (mat, zeros, eye, blocks,
mul, T, scale, add, scale_exp, selector, neg, positive_definite) on `Interval` matrices: a
float64 midpoint m and radius r >= 0 with the exact matrix inside [m - r, m + r] entrywise.
Every operation runs in numpy's round-to-nearest arithmetic and widens the radius by an a
priori bound of the rounding errors (S. M. Rump, "Fast and parallel interval arithmetic",
BIT 39, 1999; N. J. Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed.,
SIAM 2002, Lemma 3.1 and Section 3.1 (inner products), Section 2.1 (gradual underflow)):

* a float matrix product of inner dimension k: |fl(A B) - A B| <= gamma_k |A| |B| + k eta,
  gamma_k = k u / (1 - k u), u = 2^-53, in any order of summation (so for BLAS, and for a
  sparse product, which sums the non-zero terms only: the others are exact zeros), eta the
  smallest subnormal; the radius of the product is
  |m_A| (r_B + gamma_k |m_B|) + r_A (|m_B| + r_B), itself a sum of non-negative products
  computed in floats and so raised by the factor `_up` and an absolute `_tiny`;
* an exact rational c as a float: m = fl(c), |c - m| <= u |m| (+ eta).

Positive definiteness (Rump, "Verification of positive definiteness", BIT 46, 2006, the
idea of Theorem 2.3, here with the a posteriori form of the bound): for the symmetric exact
X in [m +- r], take m_s = (m + m^T)/2 (symmetric as computed) and R >= |X - m_s|; with
rho >= ||R||_inf >= ||R||_2, s >= 0 a float, Y = fl(m_s - s I) and L the floating-point
Cholesky factor of Y (LAPACK's dpotrf; it must run to completion with positive pivots),
Higham's Theorem 10.3 gives L L^T = Y + Delta with |Delta| <= gamma_{n+1} |L| |L^T|. Its
proof rests on Lemma 8.4, which holds "no matter what the order of evaluation" of each
l_ij = (y_ij - sum_k l_ik l_jk) / l_jj, so for a blocked or recursive factorisation that
subtracts partial sums computed by matrix products; a division done as a multiplication
by a computed reciprocal (optimised triangular solves do this) is one more rounding per
entry, so the bound used is gamma_{n+3}: ||Delta||_2 <= gamma_{n+3} ||L||_F^2, and
Y = m_s - s I + D with |D_ii| <= u |Y_ii|. Hence

    X = L L^T + (s I - Delta - D + (X - m_s))  is positive definite when
    s > rho + gamma_{n+3} ||L||_F^2 + u max |Y_ii| (+ an underflow allowance),

all terms bounded above in floats. An undecided test is a failure, never a proof.
A proof costs O(n^3) float operations (milliseconds at n = 500), against O(n^3) ball
operations at 256 bits for `BallOps` (seconds to minutes); it needs a margin of a few
n u ||X|| where balls need almost none, so the kernel uses it for large programmes only
(`delaystab.kernel.program.proof_ops`).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from scipy.linalg.lapack import dpotrf
from scipy.sparse import csr_matrix

U = 2.0 ** -53
ETA = 2.0 ** -1074
REALMIN = 2.0 ** -1022
#: Products of fewer entries than this are computed densely (selecting the non-zero rows and
#: columns costs more than it saves).
SMALL = 4096
#: A factor with at most this fraction of non-zero entries is multiplied as a sparse matrix
#: (a criterion's selectors, a network's A and B_k): O(nnz n) instead of O(n^3).
SPARSE = 0.05


def _gamma(k: int) -> float:
    """gamma_k = k u / (1 - k u), rounded up generously (a float)."""
    ku = k * U
    if ku >= 0.01:
        raise ArithmeticError("the inner dimension is too large for the a priori bound")
    return 1.01 * ku / (1.0 - ku)


def _up(x: np.ndarray, ops: int) -> np.ndarray:
    """An upper bound of the exact value of ``x``, a non-negative quantity computed in
    floats with at most ``ops`` roundings per entry (relative error (1 - u)^ops each)."""
    return x * (1.0 + 2.0 * _gamma(ops + 2)) + (ops + 2) * REALMIN


def _tiny(k: int) -> float:
    """The underflow allowance of an inner product of length k."""
    return (k + 2) * REALMIN


class Interval:
    """A real matrix enclosed entrywise: exact in [mid - rad, mid + rad]."""

    __slots__ = ("mid", "rad", "_support")

    def __init__(self, mid, rad=None):
        self.mid = np.asarray(mid, dtype=float)
        self.rad = np.zeros_like(self.mid) if rad is None else np.asarray(rad, dtype=float)
        if self.mid.shape != self.rad.shape or self.mid.ndim != 2:
            raise ValueError("an interval matrix needs 2-D midpoint and radius of one shape")
        if not (np.all(np.isfinite(self.mid)) and np.all(np.isfinite(self.rad))):
            raise ArithmeticError("an interval matrix overflowed or holds a non-finite value")
        if np.any(self.rad < 0):
            raise ValueError("an interval matrix needs a non-negative radius")
        self._support = None

    def support(self):
        """(rows, columns) that are not identically zero, as boolean masks (computed once:
        a criterion's constant matrices are used in every evaluation)."""
        if self._support is None:
            nz = (self.mid != 0) | (self.rad != 0)
            self._support = (nz.any(axis=1), nz.any(axis=0))
        return self._support

    @property
    def shape(self):
        return self.mid.shape

    def nrows(self) -> int:
        return self.mid.shape[0]

    def ncols(self) -> int:
        return self.mid.shape[1]


def _index(mask: np.ndarray):
    """The indices of a boolean mask: a slice when they are contiguous, None when none."""
    idx = np.flatnonzero(mask)
    if len(idx) == 0:
        return None
    if idx[-1] - idx[0] + 1 == len(idx):
        return slice(int(idx[0]), int(idx[-1]) + 1)
    return idx


def _array(index, n: int) -> np.ndarray:
    return np.arange(n)[index] if isinstance(index, slice) else index


def _scalar(c) -> tuple[float, float]:
    """(midpoint, radius) of an exact rational (or float) c: radius 0 for a dyadic rational
    a float holds exactly, else 2 u |fl(c)| + 2 eta (fl rounds to nearest)."""
    if isinstance(c, float):
        return c, 0.0
    q = c if isinstance(c, Fraction) else Fraction(c)
    num, den = q.numerator, q.denominator
    if den & (den - 1) == 0 and abs(num) < 2 ** 53 and den < 2 ** 1000:
        return num / den, 0.0            # both exact in binary: the quotient is exact
    m = float(q)
    return m, 2.0 * U * abs(m) + 2.0 * ETA


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """fl(a b), through scipy.sparse when a factor of at least `SMALL` entries is mostly
    zeros: each entry is then the float sum of its non-zero terms, one order of summation of
    the module docstring's bound."""
    if a.size >= SMALL and np.count_nonzero(a) <= SPARSE * a.size:
        return np.asarray(csr_matrix(a) @ b)
    if b.size >= SMALL and np.count_nonzero(b) <= SPARSE * b.size:
        return np.asarray((csr_matrix(b.T) @ a.T).T)
    return a @ b


class IntervalOps:
    """Rigorous float64 interval matrices (see the module docstring)."""

    name = "interval"

    def mat(self, M) -> Interval:
        if isinstance(M, np.ndarray) and M.dtype == np.float64:
            return Interval(M.copy())           # floats are exact
        M = np.asarray(M, dtype=object)
        mid = np.empty(M.shape, dtype=float)
        rad = np.zeros(M.shape, dtype=float)
        for idx, v in np.ndenumerate(M):
            mid[idx], rad[idx] = _scalar(v)
        return Interval(mid, rad)

    def zeros(self, r: int, c: int) -> Interval:
        return Interval(np.zeros((r, c)))

    def eye(self, n: int) -> Interval:
        return Interval(np.eye(n))

    def selector(self, i: int, m: int, n: int) -> Interval:
        E = np.zeros((n, m * n))
        E[:, i * n:(i + 1) * n] = np.eye(n)
        return Interval(E)

    def blocks(self, rows) -> Interval:
        return Interval(np.block([[b.mid for b in row] for row in rows]),
                        np.block([[b.rad for b in row] for row in rows]))

    def T(self, a: Interval) -> Interval:
        out = Interval(a.mid.T, a.rad.T)
        if a._support is not None:
            out._support = a._support[::-1]
        return out

    def mul(self, a: Interval, b: Interval) -> Interval:
        """a b, over the rows of a, the columns of b and the inner indices that are not
        identically zero (exact zeros contribute exactly 0; the criteria's matrices are
        mostly selectors)."""
        if a.mid.size + b.mid.size < SMALL:
            return self._mul(a.mid, a.rad, b.mid, b.rad)
        (rows_a, cols_a), (rows_b, cols_b) = a.support(), b.support()
        rows, cols, inner = _index(rows_a), _index(cols_b), _index(cols_a & rows_b)
        if rows is None or cols is None or inner is None:
            return Interval(np.zeros((a.mid.shape[0], b.mid.shape[1])))
        full_rows = isinstance(rows, slice) and rows == slice(0, a.mid.shape[0])
        full_cols = isinstance(cols, slice) and cols == slice(0, b.mid.shape[1])

        def pick(M, r, c):
            return M[r][:, c] if not (isinstance(r, slice) and isinstance(c, slice)) else M[r, c]
        part = self._mul(pick(a.mid, rows, inner), pick(a.rad, rows, inner),
                         pick(b.mid, inner, cols), pick(b.rad, inner, cols))
        if full_rows and full_cols:
            return part
        mid = np.zeros((a.mid.shape[0], b.mid.shape[1]))
        rad = np.zeros_like(mid)
        if isinstance(rows, slice) and isinstance(cols, slice):
            mid[rows, cols], rad[rows, cols] = part.mid, part.rad
        else:
            mid[np.ix_(_array(rows, mid.shape[0]), _array(cols, mid.shape[1]))] = part.mid
            rad[np.ix_(_array(rows, mid.shape[0]), _array(cols, mid.shape[1]))] = part.rad
        return Interval(mid, rad)

    @staticmethod
    def _mul(am, ar, bm, br) -> Interval:
        """The product of [am +- ar] and [bm +- br]. Its radius is
        gamma_k |am| |bm| + |am| br + ar (|bm| + br); for large factors each of these
        products of non-negative matrices is bounded by Cauchy-Schwarz,
        (|x| |y|)_ij <= ||x_i,:||_2 ||y_:,j||_2, which costs O(n^2) instead of a matrix
        product (one matrix product per product, the midpoint's)."""
        k = am.shape[1]
        if k == 0:
            return Interval(np.zeros((am.shape[0], bm.shape[1])))
        g = _gamma(k)
        mid = _product(am, bm)
        exact_a, exact_b = not np.any(ar), not np.any(br)
        if am.size + bm.size < SMALL:
            abs_a, abs_b = np.abs(am), np.abs(bm)
            # + ETA: g |bm| may underflow (absolute error eta / 2), and is then multiplied by
            # |am|, which may be huge: the error must be relative to |am|, not absolute
            r = abs_a @ (br + (g * abs_b + ETA))
            if not exact_a:
                r = r + ar @ (abs_b + br)
            return Interval(mid, _up(r, k + 4) + _tiny(k))

        # the squares may underflow (k eta / 2 in the sum of squares), which the square root
        # turns into up to sqrt(k eta / 2), far above REALMIN: allowed for absolutely
        sq_tiny = 2.0 * math.sqrt(k * ETA)

        def rows(x):                       # upper bounds of the 2-norms of the rows of x
            return _up(np.sqrt(np.einsum("ij,ij->i", x, x)), k + 3) + sq_tiny

        def cols(y):
            return _up(np.sqrt(np.einsum("ij,ij->j", y, y)), k + 3) + sq_tiny
        na, nb = rows(am), cols(bm)
        r = g * np.outer(na, nb)
        if not exact_b:
            r = r + np.outer(na, cols(br))
        if not exact_a:
            r = r + np.outer(rows(ar), _up(nb + (0.0 if exact_b else cols(br)), 2))
        return Interval(mid, _up(r, 6) + _tiny(k))

    def add(self, a: Interval, b: Interval) -> Interval:
        mid = a.mid + b.mid
        return Interval(mid, _up(a.rad + b.rad + U * np.abs(mid), 3))

    def scale(self, c, a: Interval) -> Interval:
        cm, cr = _scalar(c)
        mid = cm * a.mid
        rad = abs(cm) * a.rad + U * np.abs(mid)
        if cr:
            rad = rad + cr * (np.abs(a.mid) + a.rad)
        return Interval(mid, _up(rad, 4) + 2.0 * ETA)

    def neg(self, a: Interval) -> Interval:
        return Interval(-a.mid, a.rad)

    def scale_exp(self, x, a: Interval) -> Interval:
        """e^x a, e^x enclosed by an arb ball turned into a float midpoint and radius."""
        from .ops import ball
        e = ball(x).exp()
        m = float(e.mid())
        r = float(e.rad()) * (1.0 + 4.0 * U) + 4.0 * U * abs(m) + 2.0 * ETA
        mid = m * a.mid
        rad = abs(m) * a.rad + r * (np.abs(a.mid) + a.rad) + U * np.abs(mid)
        return Interval(mid, _up(rad, 6) + 2.0 * ETA)

    def sym(self, a: Interval) -> Interval:
        """(a + a^T) / 2, exactly symmetric midpoint."""
        return self.scale(Fraction(1, 2), self.add(a, self.T(a)))

    def positive_definite(self, M: Interval) -> bool:
        return positive_definite(M)


def _cholesky(Y: np.ndarray) -> np.ndarray | None:
    """The floating-point Cholesky factor of Y (lower; LAPACK dpotrf, blocked: the module
    docstring's bound holds for any order of evaluation), or None when a pivot is not
    positive."""
    L, info = dpotrf(Y, lower=1, clean=1, overwrite_a=0)
    return None if info != 0 else L


def positive_definite(M: Interval) -> bool:
    """True only if every symmetric matrix in the interval matrix M is positive definite
    (the module docstring's test)."""
    n = M.nrows()
    if n != M.ncols():
        return False
    if n == 0:
        return True
    if not np.all(M.rad >= 0):        # a negative radius would lower rho (row sums)
        return False
    m_s = (M.mid + M.mid.T) * 0.5
    R = _up((M.rad + M.rad.T) * 0.5 + U * np.abs(m_s), 4) + 2.0 * ETA
    rho = float(_up(np.max(R.sum(axis=1), keepdims=True).reshape(1, 1), n + 2)[0, 0])
    diag = np.diag(m_s)
    if not np.all(diag > 0.0):
        return False
    g = _gamma(n + 3)
    trace = float(_up(np.array([[diag.sum()]]), n + 2)[0, 0])
    s = 2.0 * (rho + g * trace + U * float(diag.max())) + _tiny(n)
    Y = m_s - s * np.eye(n)
    if not math.isfinite(s):
        return False
    L = _cholesky(Y)
    if L is None or not np.all(np.isfinite(L)):
        return False
    frob = float(_up(np.array([[np.sum(L * L)]]), n * n + 2)[0, 0])
    lmax = float(np.max(np.abs(L)))
    underflow = 4.0 * n * n * (n + 1) * ETA * (2.0 + lmax)
    bound = rho + g * frob + U * float(np.max(np.abs(np.diag(Y)))) + underflow
    bound = float(_up(np.array([[bound]]), 6)[0, 0])
    return s > bound
