"""The delay-independent criterion: V = x^T P x + sum_k int_{t-tau_k}^t x^T Q_k x
(J. Hale, S. M. Verduyn Lunel, Introduction to Functional Differential Equations, 1993;
K. Gu, V. L. Kharitonov, J. Chen, Stability of Time-Delay Systems, 2003, sec. 3.4):

    [[A^T P + P A + sum Q_k, P B_1, ..., P B_K],
     [B_1^T P, -Q_1, 0, ...], ..., [B_K^T P, 0, ..., -Q_K]] < 0,   P > 0, Q_k > 0

proves stability for every set of constant delays tau_k >= 0 (not only along a ray).
"""

from __future__ import annotations

from .program import Block, Program, Term, Var


def program(system, ops) -> Program:
    n, K = system.n, len(system.delays)
    m = 1 + K

    def e(i):
        return ops.selector(i, m, n)

    A, Bs = system.matrices(ops)
    F = ops.mul(A, e(0))
    for k in range(K):
        F = ops.add(F, ops.mul(Bs[k], e(k + 1)))
    terms = [Term(0, e(0), "P", F, sym=True)]
    variables = [Var("P", n)]
    for k in range(1, K + 1):
        variables.append(Var(f"Q{k}", n))
        terms += [Term(0, e(0), f"Q{k}", e(0)), Term(0, ops.scale(-1, e(k)), f"Q{k}", e(k))]
    I = ops.eye(n)
    blocks = [Block("Phi", m * n, tuple(terms), "neg", "static"),
              Block("P", n, (Term(0, I, "P", I),), "pos", "static")]
    blocks += [Block(f"Q{k}", n, (Term(0, I, f"Q{k}", I),), "pos", "static") for k in range(1, K + 1)]
    return Program("delay-independent", tuple(variables), tuple(blocks), {})
