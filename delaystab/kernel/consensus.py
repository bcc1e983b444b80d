"""Convergence to consensus when the disagreement does not decouple: an explicit
non-strict Lyapunov–Krasovskii certificate and the Krasovskii–LaSalle invariance principle.

For the seed's cross-coupled scheme (A = -sum_k D_k - K, B_k the delayed coupling blocks
Lambda_ij of the edges with delay tau_k, D_k = blockdiag(sum_{j: tau_ij = tau_k} Lambda_ij)),
V = |x|^2 + sum_k int_{t-tau_k}^t x^T D_k x gives V' = xi^T M xi with

    M = [[A + A^T + sum D_k, B_1, ..., B_K], [B_1^T, -D_1, ...], ..., [B_K^T, ..., -D_K]],
    xi^T M xi = -sum_k sum_{edges ij of delay k} (|x_i - y_j|^2 + |x_j - y_i|^2)_{Lambda_ij}
                - 2 x^T K x <= 0        (y_k = x(t - tau_k)),

for every graph and every set of constant delays. The certificate proves, exactly in
rational arithmetic and for the given system:
(a) M <= 0 (a rational LDL^T with zero pivots allowed only on zero rows);
(b) every xi in ker M has F xi = A x + sum_k B_k y_k = 0, so a solution along which V' = 0
    is constant;
(c) {x : (x, x, ..., x) in ker M} = ker(A + sum B_k), so a constant such solution is in the
    consensus subspace.
With V >= |x|^2, solutions are bounded, and by the Krasovskii–LaSalle invariance principle
for retarded equations (J. K. Hale, S. M. Verduyn Lunel, Introduction to Functional
Differential Equations, 1993, sec. 5.3) every solution tends to the largest invariant set
in {V' = 0}, which (b) and (c) show consists of constant consensus states: every solution
converges to the consensus subspace, for every set of constant delays. When that subspace is
{0} (a pinned network: K > 0 makes A + sum B_k nonsingular) every solution tends to 0, and
|x(t)|^2 <= V(x_t) <= V(x_0) bounds it by its initial history: the system is asymptotically
stable for every set of constant delays. (proofs/
cross_coupled_delay_independence.py derives the sum-of-squares identity in general.)
"""

from __future__ import annotations

from flint import fmpq_mat

from .system import fmpq_of, rational_nullspace


def psd_exact(M: fmpq_mat) -> bool:
    """Whether the rational symmetric matrix M is positive semidefinite, exactly."""
    n = M.nrows()
    a = [[M[i, j] for j in range(n)] for i in range(n)]
    for k in range(n):
        p = a[k][k]
        if p < 0:
            return False
        if p == 0:
            if any(a[k][j] != 0 for j in range(k + 1, n)):
                return False
            continue
        for i in range(k + 1, n):
            f = a[i][k] / p
            if f != 0:
                for j in range(k + 1, n):
                    a[i][j] -= f * a[k][j]
    return True


def lyapunov_matrix(A: fmpq_mat, Bs, Ds) -> fmpq_mat:
    N, K = A.nrows(), len(Bs)
    M = fmpq_mat((K + 1) * N, (K + 1) * N)
    top = A + A.transpose()
    for D in Ds:
        top = top + D
    blocks = {(0, 0): top}
    for k, (B, D) in enumerate(zip(Bs, Ds), start=1):
        blocks[(0, k)] = B
        blocks[(k, 0)] = B.transpose()
        blocks[(k, k)] = -D
    for (bi, bj), blk in blocks.items():
        for i in range(N):
            for j in range(N):
                M[bi * N + i, bj * N + j] = blk[i, j]
    return M


def check(A, Bs, Ds) -> list[tuple[str, bool]]:
    """The exact checks (a), (b), (c) of the module docstring for exact matrices."""
    Aq, Bq, Dq = fmpq_of(A), [fmpq_of(B) for B in Bs], [fmpq_of(D) for D in Ds]
    N, K = Aq.nrows(), len(Bq)
    symmetric = all(D == D.transpose() for D in Dq)
    M = lyapunov_matrix(Aq, Bq, Dq)
    out = [("Q_k = D_k symmetric", symmetric), ("M <= 0 (exact)", psd_exact(-M))]
    kernel = rational_nullspace(M)
    F = fmpq_mat(N, (K + 1) * N)
    for b, blk in enumerate([Aq] + Bq):
        for i in range(N):
            for j in range(N):
                F[i, b * N + j] = blk[i, j]
    out.append(("V' = 0 only where the state does not move (F ker M = 0)",
                (F * kernel) == fmpq_mat(N, kernel.ncols())))
    E = fmpq_mat((K + 1) * N, N)
    for b in range(K + 1):
        for i in range(N):
            E[b * N + i, i] = 1
    S = Aq
    for B in Bq:
        S = S + B
    still = rational_nullspace(M * E)
    cons = rational_nullspace(S)
    same = still.ncols() == cons.ncols() and (S * still) == fmpq_mat(N, still.ncols())
    out.append(("constant states with V' = 0 are exactly the consensus subspace", same))
    return out
