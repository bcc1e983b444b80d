"""Rational invariant subspaces of a delay system: blocks a proof in exact arithmetic can use.

`delaystab.model.decomposition` finds the finest *orthogonal* block-diagonalisation of A and the
B_k numerically; its blocks have irrational entries (the eigenvectors of a ring's Laplacian
are cosines), so an exact proof cannot take them. Over the rationals the finest blocks are
coarser, but often still small: for a matrix X with rational entries that commutes with A
and every B_k, the primary components ker f(X)^e (f an irreducible factor over Q of the
characteristic polynomial of X, e its multiplicity) are rational subspaces invariant under
A and every B_k, and R^n is their direct sum. Inside a component where f(X) = 0 already
(X has no Jordan chain there: ker f(X) has dimension d e, d = deg f), the Krylov spaces
span{v, X v, ..., X^{d-1} v} are X-invariant of dimension d; when each is also invariant under every B_k (as when A and the B_k are
polynomials in X, e.g. the self-delayed scheme x' = -(L (x) I) x(t - tau)), the component
splits into such blocks, and in the Krylov bases every copy has the same matrices (X acts as
the companion matrix of f), so its characteristic polynomial is analysed once.

X is a combination, with distinct small integer weights, of the generators (A, B_k) that are
not multiples of I and commute exactly with every generator; when there is none, no blocks
are returned (the system is analysed whole). Everything is exact (python-flint rationals);
the kernel re-checks the invariance and the spanning (`delaystab.kernel.crossing_set.blocks`),
so nothing here has to be trusted. This is a search, not a decomposition theorem: it can
miss splittings (then the blocks are only coarser).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from flint import fmpq_mat

from ..kernel import fmpq_of, fractions_from_fmpq, in_span, rational_nullspace


def _scalar(G: fmpq_mat) -> bool:
    n = G.nrows()
    return all(G[i, j] == (G[0, 0] if i == j else 0) for i in range(n) for j in range(n))


def _evaluate(coeffs, X: fmpq_mat) -> fmpq_mat:
    """sum_i c_i X^i by Horner's rule (coefficients lowest first)."""
    n = X.nrows()
    eye = fmpq_mat(n, n)
    for i in range(n):
        eye[i, i] = 1
    out = fmpq_mat(n, n)
    for c in reversed(coeffs):
        out = out * X + eye * c
    return out


def _columns(M: fmpq_mat, cols) -> fmpq_mat:
    out = fmpq_mat(M.nrows(), len(cols))
    for j, c in enumerate(cols):
        for i in range(M.nrows()):
            out[i, j] = M[i, c]
    return out


def _join(a: fmpq_mat, b: fmpq_mat) -> fmpq_mat:
    out = fmpq_mat(a.nrows(), a.ncols() + b.ncols())
    for i in range(a.nrows()):
        for j in range(a.ncols()):
            out[i, j] = a[i, j]
        for j in range(b.ncols()):
            out[i, a.ncols() + j] = b[i, j]
    return out


def _krylov(U: fmpq_mat, X: fmpq_mat, degree: int, gens) -> list | None:
    """U (a basis of a component on which f(X) = 0, deg f = ``degree``) as a direct sum of
    Krylov spaces of X invariant under every generator, or None."""
    m = U.ncols()
    if m == degree:
        return [U]
    if m % degree:
        return None
    blocks, chosen = [], fmpq_mat(U.nrows(), 0)
    for j in range(m):
        v = _columns(U, [j])
        if chosen.ncols() and in_span(v, chosen):
            continue
        K = v
        for _ in range(degree - 1):
            K = _join(K, X * _columns(K, [K.ncols() - 1]))
        both = _join(chosen, K)
        if both.rank() != both.ncols() or not all(in_span(G * K, K) for G in gens):
            return None
        blocks.append(K)
        chosen = both
        if chosen.ncols() == m:
            return blocks
    return None


def rational_blocks(A, Bs) -> list | None:
    """Rational bases (numpy object arrays of Fractions, n x n_i) of subspaces invariant
    under A and every B_k whose direct sum is R^n, at least two of them; None when no split
    is found (module docstring)."""
    gens = [fmpq_of(A)] + [fmpq_of(B) for B in Bs]
    central = [G for G in gens if not _scalar(G) and all(G * H == H * G for H in gens)]
    if not central:
        return None
    X = central[0]
    for w, G in enumerate(central[1:], start=2):
        X = X + G * w
    parts = []
    for f, e in X.charpoly().factor()[1]:
        Y = _evaluate(f.coeffs(), X)
        U = rational_nullspace(Y)
        if U.ncols() == f.degree() * e:      # f(X) = 0 on the component: split it
            parts += _krylov(U, X, f.degree(), gens) or [U]
            continue
        P = Y
        for _ in range(e - 1):
            P = P * Y
        parts.append(rational_nullspace(P))
    if len(parts) < 2:
        return None
    return [fractions_from_fmpq(U) for U in parts]


#: the primes `largest_block_at_least` reduces modulo (word-sized, so flint's nmod arithmetic)
PRIMES = (1_000_003, 2_147_483_647, 998_244_353)


def largest_block_at_least(A, Bs, primes=PRIMES, beyond: int | None = None) -> int:
    """A lower bound on the largest block of *every* split of R^n into rational subspaces
    invariant under A and every B_k (numpy arrays of Fractions): the largest degree of an
    irreducible factor over F_p of the characteristic polynomial of X = A + sum_k (k+1) B_k
    modulo p (weights k+1 for B_1, B_2, ...: any rational combination would do), over the ``primes`` not dividing a denominator of X (1 when none is usable).

    Why it bounds: a rational subspace V invariant under A and the B_k is invariant under
    X, and in rational bases of the blocks V_i of a split, charpoly(X) = prod_i
    charpoly(X|V_i), each factor monic with p-integral coefficients (Gauss's lemma over
    Z_(p)), so reducing modulo p every irreducible factor over F_p of charpoly(X mod p)
    divides some charpoly(X|V_i) mod p, of degree dim V_i. Cheap (a word-sized dense
    characteristic polynomial: seconds at 1,000 states) where the exact search of
    `rational_blocks` costs minutes, and nothing has to be trusted: it only says when the
    search cannot give blocks small enough for the kernel."""
    from flint import nmod_mat
    n = np.shape(A)[0]
    entries = {}
    for w, M in enumerate([A, *Bs], start=0):
        M = np.asarray(M, dtype=object)
        for i, j in zip(*np.nonzero(M != 0)):
            entries[(i, j)] = entries.get((i, j), 0) + (w + 1) * Fraction(M[i, j])
    best = 1
    for p in primes:
        if any(getattr(v, "denominator", 1) % p == 0 for v in entries.values()):
            continue
        X = nmod_mat(n, n, p)
        for (i, j), v in entries.items():
            v = Fraction(v)
            X[int(i), int(j)] = v.numerator * pow(v.denominator, -1, p) % p
        best = max([best] + [f.degree() for f, _ in X.charpoly().factor()[1]])
        if beyond is not None and best > beyond:
            break
    return best


#: the commutant is computed exactly up to this many states (n^2 unknowns: about 1.5 s at 30)
MAX_COMMUTANT_STATES = 32


def indecomposable(A, Bs) -> bool | None:
    """True when no split into blocks exists at all: the matrices X with X G = G X for A and
    every B_k are the multiples of I, computed exactly (the rank of the linear system in the
    n^2 entries of X is n^2 - 1). A direct sum of two invariant subspaces would give the
    projection onto one along the other, which commutes with every G (over any field: the
    rank of a rational system does not depend on it). False when other matrices commute;
    None beyond `MAX_COMMUTANT_STATES` states (not computed)."""
    gens = [fmpq_of(A)] + [fmpq_of(B) for B in Bs]
    n = gens[0].nrows()
    if n > MAX_COMMUTANT_STATES:
        return None
    M, row = fmpq_mat(len(gens) * n * n, n * n), 0
    for G in gens:
        for i in range(n):              # (X G - G X)_ij = sum_k X_ik G_kj - G_ik X_kj
            for j in range(n):
                for k in range(n):
                    if G[k, j] != 0:
                        M[row, i * n + k] += G[k, j]
                    if G[i, k] != 0:
                        M[row, k * n + j] -= G[i, k]
                row += 1
    return M.rank() == n * n - 1


def block_sizes(bases) -> list[int]:
    """The sizes of the blocks (for messages)."""
    return [int(np.shape(T)[1]) for T in bases]
