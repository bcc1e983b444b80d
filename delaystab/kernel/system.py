"""The certified system: exact rational matrices as the criteria see them, and the exact
reduction of a system with a consensus mode to its disagreement dynamics.

When A + sum B_k is singular, its kernel C (the consensus subspace) is an eigenvector set of
root 0 for every delay, so only convergence to C can be certified. If C and a complement
span W are invariant under A and every B_k, the coordinates y of x = W y + C a obey the
autonomous DDE y' = A_W y + sum B_W,k y(t - tau_k) with M W = W M_W for each matrix M, and
y -> 0 is exactly convergence of x to C. `reduce` checks all of this exactly (python-flint
rationals) for a given W and returns the reduced system.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from flint import fmpq, fmpq_mat


def fmpq_of(M: np.ndarray) -> fmpq_mat:
    r, c = M.shape
    return fmpq_mat(r, c, [fmpq(v.numerator, v.denominator) for v in M.ravel()])


def fractions_from_fmpq(M: fmpq_mat) -> np.ndarray:
    out = np.empty((M.nrows(), M.ncols()), dtype=object)
    for i in range(M.nrows()):
        for j in range(M.ncols()):
            q = M[i, j]
            out[i, j] = Fraction(int(q.p), int(q.q))
    return out


def rational_nullspace(M: fmpq_mat) -> fmpq_mat:
    """An exact basis (columns) of ker M, from the reduced row echelon form."""
    R, rank = M.rref()
    n = M.ncols()
    pivots, row = [], 0
    for j in range(n):
        if row < rank and R[row, j] != 0:
            pivots.append(j)
            row += 1
    free = [j for j in range(n) if j not in pivots]
    basis = fmpq_mat(n, len(free))
    for c, f in enumerate(free):
        basis[f, c] = 1
        for r, p in enumerate(pivots):
            basis[p, c] = -R[r, f]
    return basis


def in_span(Y: fmpq_mat, W: fmpq_mat) -> bool:
    """Whether every column of Y lies in the column span of W (exactly)."""
    if W.ncols() == 0:
        return all(Y[i, j] == 0 for i in range(Y.nrows()) for j in range(Y.ncols()))
    G = W.transpose() * W
    coeff = G.solve(W.transpose() * Y)
    return W * coeff == Y


@dataclass(frozen=True, eq=False)
class CertSystem:
    """x' = A x + sum_k B_k x(t - r c_k): exact data for certificates.

    Attributes
    ----------
    name: a title.
    A, Bs: exact matrices (numpy object arrays of Fractions), of the disagreement dynamics
        when ``reduction`` is ``disagreement``.
    delays: the nominal delays c_k [s] (exact, ascending, > 0), a factor r means delays r c_k.
    time_varying: per delay, its (min, max, rate) bounds when time-varying (exact Fractions;
        rate None when unknown), else None.
    reduction: ``none`` or ``disagreement``.
    full_states: the number of states of the original system.
    consensus_dimension: dim ker(A + sum B_k) of the original system.
    original: for a reduced system, the original exact {"A", "Bs", "W"} (W the rational basis
        of the invariant disagreement subspace with A W = W A_reduced).
    model: the original exact `delaystab.kernel.model.Model` (before any reduction).
    io: (E, C) exact, for an L2-gain certificate of x' = ... + E w, z = C x: E = C = I for a
        system, and for the disagreement dynamics E = P (the first m rows of [W C]^{-1}; that
        is (W^T W)^{-1} W^T when W is orthogonal to C), C = W, so that w is the original
        forcing d and z = W y the disagreement part of the original state.
        For a model with a reference forcing (a tracking claim) E is a tuple of (s_m, E_m),
        one per forcing term of ``model.forcing`` (input delays s_m [s]):
        x' = ... + sum_m E_m w(t - s_m) with E_m = F_m (or (W^T W)^{-1} W^T F_m), w = q_d.
    decay: (alpha, r) exact: the criteria then see z = e^{alpha t} x, the system
        z' = (A + alpha I) z + sum_k e^{alpha r c_k} B_k z(t - r c_k) at the factor r, whose
        stability means every solution of the original decays at least like e^{-alpha t}
        (exactly equivalent for constant delays); see `matrices`.
    """

    name: str
    A: np.ndarray
    Bs: tuple[np.ndarray, ...]
    delays: tuple[Fraction, ...]
    reduction: str = "none"
    full_states: int = 0
    consensus_dimension: int = 0
    time_varying: tuple = ()
    original: dict | None = None
    decay: tuple | None = None
    io: tuple | None = None
    model: object = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def tau_max(self) -> Fraction:
        return max(self.delays)

    def matrices(self, ops):
        """A and the B_k in the backend ``ops``, transformed for a decay rate if one is set
        (e^{alpha r c_k} computed by the backend: a float, or a rigorous ball). The
        conversions of the exact matrices into the numpy backends (``float``, ``interval``,
        whose operations never write into their operands) are made once per system: a
        table builds a criterion's programme for the same system many times, and at 1,000
        states each conversion of the exact rationals costs seconds."""
        kept = ops.name in ("float", "interval")
        cache = self.__dict__.setdefault("_converted", {}) if kept else {}
        if ops.name not in cache:
            cache[ops.name] = (ops.mat(self.A), [ops.mat(B) for B in self.Bs])
        A, Bs = cache[ops.name]
        Bs = list(Bs)
        if self.decay is not None:
            alpha, r = self.decay
            A = ops.add(A, ops.scale(alpha, ops.eye(self.n)))
            Bs = [ops.scale_exp(alpha * r * c, B) for c, B in zip(self.delays, Bs)]
        return A, Bs


def _bounds(model) -> tuple:
    """The time-varying bounds (min, max, rate) per delay, exact (rate None when unknown)."""
    return tuple(v for _, _, v in model.delays)


def consensus_basis(A, Bs) -> fmpq_mat:
    """An exact basis (columns) of the consensus subspace ker(A + sum B_k)."""
    S = fmpq_of(A)
    for B in Bs:
        S = S + fmpq_of(B)
    return rational_nullspace(S)


def reduce(model, W: np.ndarray, name: str = "", cls=CertSystem) -> CertSystem:
    """The disagreement dynamics of ``model`` in the basis W (exact Fractions, n x m), after
    proving exactly: W has full column rank m = n - dim C, W and C are complementary
    ([W C] is invertible: C^T W = 0 for the orthogonal complement, or an oblique one, e.g.
    the kernel of the left null vectors of A + sum B_k for a directed graph), and W and C
    are invariant under A and every B_k. Then x = W y + C a with y = P x, P the first m rows
    of [W C]^{-1}, and y obeys an autonomous DDE. Raises ValueError naming the first
    condition that fails."""
    mats = [model.A] + [B for _, B, _ in model.delays]
    C = consensus_basis(model.A, [B for _, B, _ in model.delays])
    Wq = fmpq_of(W)
    n, m = W.shape
    if C.ncols() == 0:
        raise ValueError("the model has no consensus mode: there is nothing to reduce")
    if m == 0 or Wq.rank() != m or m != n - C.ncols():
        raise ValueError(f"the basis W is not of full column rank {n - C.ncols()} "
                         f"(n - dim ker(A + sum B_k))")
    WC = fmpq_mat(n, n)
    for i in range(n):
        for j in range(m):
            WC[i, j] = Wq[i, j]
        for j in range(C.ncols()):
            WC[i, m + j] = C[i, j]
    if WC.rank() != n:
        raise ValueError("W and the consensus subspace are not complementary")
    G = Wq.transpose() * Wq
    reduced = []
    for k, M in enumerate(mats):
        Mq = fmpq_of(M)
        R = G.solve(Wq.transpose() * Mq * Wq)
        if Mq * Wq != Wq * R or not in_span(Mq * C, C):
            raise ValueError(f"{'A' if k == 0 else f'B_{k}'} does not leave W and the consensus "
                             "subspace invariant: the disagreement is not an autonomous DDE")
        reduced.append(fractions_from_fmpq(R))
    inverse = WC.inv()
    E = fmpq_mat(m, n)                   # P: the y-coordinates of x = W y + C a
    for i in range(m):
        for j in range(n):
            E[i, j] = inverse[i, j]
    if model.forcing:
        E = tuple((s, fractions_from_fmpq(E * fmpq_of(F))) for s, F in model.forcing)
    else:
        E = fractions_from_fmpq(E)
    return cls(name, reduced[0], tuple(reduced[1:]), tuple(t for t, _, _ in model.delays),
               "disagreement", n, C.ncols(), _bounds(model),
               {"A": model.A, "Bs": mats[1:], "W": W}, io=(E, W), model=model)


def full(model, name: str = "", cls=CertSystem) -> CertSystem:
    """The model itself as a certified system (no reduction; E = C = I for L2 gains, or
    E = (F_m)_m for a model with a reference forcing)."""
    n = model.n
    eye = np.array([[Fraction(int(i == j)) for j in range(n)] for i in range(n)], dtype=object)
    E = tuple(model.forcing) if model.forcing else eye
    return cls(name, model.A, tuple(B for _, B, _ in model.delays),
               tuple(t for t, _, _ in model.delays), "none", n, 0, _bounds(model), io=(E, eye),
               model=model)
