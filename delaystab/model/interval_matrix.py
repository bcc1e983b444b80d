"""Positive definiteness of a symmetric interval matrix, decided exactly in rationals.

The set is every symmetric W with |W - W_c| <= Delta entrywise (W_c the centre, Delta >= 0
the radius, both symmetric): the box of a matrix weight whose (i, j) and (j, i) entries are
one parameter. Two tests, both exact (Fraction arithmetic, no rounding):

- sufficient: W_c - ||Delta||_inf I positive definite. For every W of the set, E = W - W_c
  has |E| <= Delta, so ||E||_2 <= rho(|E|) <= rho(Delta) <= ||Delta||_inf (Perron-Frobenius
  monotonicity of the spectral radius of nonnegative matrices), hence lambda_min(W) >=
  lambda_min(W_c) - ||Delta||_inf > 0 (Rohn 1994, the bound lambda_min(A_c) > rho(Delta) of
  section 3, with rho(Delta) over-bounded by the largest row sum);
- exact: the set is positive definite iff W_c - T_z Delta T_z is for every sign vector z in
  {-1, 1}^n, T_z = diag(z) (J. Rohn, "Positive definiteness and stability of interval
  matrices", SIAM J. Matrix Anal. Appl. 15(1), 1994, 175-184). T_z Delta T_z depends on z
  only through z_i z_j on the off-diagonal nonzeros of Delta, so one z per sign pattern of
  the connected components of that graph suffices: 2^(n - c) matrices, c the number of
  components (a diagonal Delta: the one matrix W_c - Delta).

`positive_definite_box` runs the sufficient test, then the exact one when its matrices cost
at most `MAX_WORK` entry operations, and otherwise answers "undecided" (None): the caller
refuses rather than guess.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

#: the exact test's budget: (matrices) x n^3 rational operations
MAX_WORK = 2 * 10 ** 6


def is_positive_definite(M) -> bool:
    """Whether the symmetric Fraction matrix ``M`` (list of rows) is positive definite:
    every pivot of its LDL^T factorisation positive (exact)."""
    A = [list(row) for row in M]
    n = len(A)
    for k in range(n):
        if A[k][k] <= 0:
            return False
        for i in range(k + 1, n):
            if A[i][k]:
                f = A[i][k] / A[k][k]
                for j in range(k, n):
                    A[i][j] -= f * A[k][j]
    return True


def _components(radius) -> list[list[int]]:
    """The connected components of the graph of the off-diagonal nonzeros of ``radius``."""
    n = len(radius)
    parent = list(range(n))

    def root(i):
        while parent[i] != i:
            i = parent[i]
        return i
    for i in range(n):
        for j in range(i + 1, n):
            if radius[i][j] and root(i) != root(j):
                parent[root(j)] = root(i)
    roots = sorted({root(i) for i in range(n)})
    return [[i for i in range(n) if root(i) == c] for c in roots]


def count_matrices(radius) -> int:
    """How many matrices the exact test checks: 2^(n - c)."""
    return 2 ** sum(len(g) - 1 for g in _components(radius))


def _sign_patterns(radius):
    """One sign vector z per distinct T_z Delta T_z: within each component every sign of
    its nodes but the first (z and -z give the same matrix), +1 elsewhere; a generator."""
    groups = [g for g in _components(radius) if len(g) > 1]
    free = [i for g in groups for i in g[1:]]
    for signs in itertools.product((1, -1), repeat=len(free)):
        z = [1] * len(radius)
        for i, s in zip(free, signs):
            z[i] = s
        yield z


def positive_definite_box(center, radius) -> tuple[bool | None, list | None]:
    """(True, None) when every symmetric matrix within ``radius`` of ``center`` (Fraction
    matrices, lists of rows) is positive definite; (False, W) with a matrix W of the set
    that is not; (None, None) when the sufficient test fails and the exact one is beyond
    `MAX_WORK`."""
    n = len(center)
    shift = max((sum(row) for row in radius), default=Fraction(0))
    if is_positive_definite([[center[i][j] - (shift if i == j else 0) for j in range(n)]
                             for i in range(n)]):
        return True, None
    if count_matrices(radius) * max(n, 1) ** 3 > MAX_WORK:
        return None, None
    for z in _sign_patterns(radius):
        W = [[center[i][j] - z[i] * z[j] * radius[i][j] for j in range(n)] for i in range(n)]
        if not is_positive_definite(W):
            return False, W
    return True, None
