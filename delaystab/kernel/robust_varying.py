"""The robust claim's time-varying functional (``"functional": "jensen-rcc-vertices"``): one
Lyapunov-Krasovskii functional for every point of a box of parameters and every combination
of independent time-varying delays tau_k(t) in [0, h_k] with tau_k'(t) <= mu_k, proven at
the box's vertices.

The system. x' = A(theta) x + sum_k B_k(theta) x(t - tau_k(t)), theta in the box, A and B_k
multi-affine in theta (`delaystab.kernel.robust`), h_k = r c_k, each tau_k absolutely
continuous with tau_k' <= mu_k almost everywhere (a "constant" delay: mu_k = 0; a rate
``unbounded``: no bound). Only the upper bound of the rate is used, so the theorem holds for
|tau_k'| <= mu_k a fortiori.

The functional (Jensen's inequality with the reciprocally convex combination: P. Park,
J. W. Ko, C. Jeong, "Reciprocally convex approach to stability of systems with time-varying
delays", Automatica 47(1), 2011, Theorem 1 there, here with one block per independent
delay):

    V = x^T P x + sum_{k: mu_k < 1} int_{t-tau_k(t)}^t x^T S_k x + sum_k int_{t-h_k}^t x^T Q_k x
        + sum_k h_k int_{-h_k}^0 int_{t+s}^t x'^T R_k x' du ds.

With xi = [x; x(t - tau_1(t)); x(t - h_1); ...; x(t - tau_K(t)); x(t - h_K)], x' = F xi,
F = [A, B_1, 0, ..., B_K, 0], a_k = x - x(t - tau_k), b_k = x(t - tau_k) - x(t - h_k):

- d/dt int_{t-tau_k}^t x^T S_k x = x^T S_k x - (1 - tau_k') x_tk^T S_k x_tk
  <= x^T S_k x - (1 - mu_k) x_tk^T S_k x_tk (S_k > 0, tau_k' <= mu_k; mu_k < 1 keeps the
  term; for mu_k >= 1 or an unbounded rate there is no S_k);
- h_k int_{t-h_k}^t x'^T R_k x' = h_k int_{t-tau_k}^t + h_k int_{t-h_k}^{t-tau_k}
  >= (1/alpha) |a_k|^2_{R_k} + (1/(1 - alpha)) |b_k|^2_{R_k}  (Jensen, alpha = tau_k/h_k)
  >= [a_k; b_k]^T [[R_k, X_k], [X_k^T, R_k]] [a_k; b_k]        (Park et al., Lemma 1)

  whenever [[R_k, X_k], [X_k^T, R_k]] >= 0 (at tau_k = 0, a_k = 0 and at tau_k = h_k,
  b_k = 0: Jensen's inequality on the other piece gives the same bound);

so V' <= xi^T [He(E_0^T P F) + sum_k (E_0^T (S_k + Q_k) E_0 - (1 - mu_k) E_tk^T S_k E_tk
- E_hk^T Q_k E_hk - [a_k; b_k]^T [[R_k, X_k], [X_k^T, R_k]] [a_k; b_k]) + F^T H F] xi with
H = sum_k h_k^2 R_k. F^T H F = max_w (2 w^T H F xi - w^T H w) (one Schur vector w, G_W z = w,
z = [xi; w]), so the bracket is negative when

    Phi = He(G_0^T P G_F) + sum_k (G_0^T (S_k + Q_k) G_0 - (1 - mu_k) G_tk^T S_k G_tk
          - G_hk^T Q_k G_hk - G_ak^T R_k G_ak - G_bk^T R_k G_bk - He(G_ak^T X_k G_bk))
          + sum_k h_k^2 (He(G_W^T R_k G_F) - G_W^T R_k G_W) < 0,

which does not depend on tau_k(t) and is affine in F for fixed decision matrices, hence
multi-affine in theta: Phi < 0 at the 2^m vertices gives Phi < 0 on the box (the argument of
`delaystab.kernel.robust`). With P, S_k, Q_k, R_k > 0 and the reciprocally convex blocks
[[R_k, X_k], [X_k^T, R_k]] > 0, V >= x^T P x and V' <= -eps |x|^2, and the system is
uniformly asymptotically stable for every such choice of delays (the Lyapunov-Krasovskii
theorem for time-varying delays; E. Fridman, Introduction to Time-Delay Systems, 2014,
Theorem 3.1 and section 3.6.2). Blocks: one "vertex j" of (2 K + 2) n rows per vertex; P,
S_k, Q_k, R_k; "reciprocally convex k" of 2 n rows.
"""

from __future__ import annotations

from fractions import Fraction

from .program import Block, Program, Term, Var

#: the rate of a delay with no bound on its derivative
UNBOUNDED = "unbounded"


def keeps_s(rate) -> bool:
    """Whether delay k has its S_k term: a constant delay (rate None) or a rate below 1."""
    return rate is None or (rate != UNBOUNDED and rate < 1)


def decision_names(system) -> list[str]:
    """The decision matrices, in order: P, then per delay S_k (`keeps_s`), Q_k, R_k, X_k
    (X_k full, the others symmetric)."""
    out = ["P"]
    for k, rate in enumerate(system.rates):
        out += ([f"S{k}"] if keeps_s(rate) else []) + [f"Q{k}", f"R{k}", f"X{k}"]
    return out


def rows(system) -> int:
    """The rows of one vertex block: (2 K + 2) n."""
    return (2 * len(system.c) + 2) * system.n


def program(system, ops) -> Program:
    """The blocks of the time-varying robust claim at the factor r (the Schur terms carry
    r^2: h_k^2 = r^2 c_k^2); module docstring."""
    n, K = system.n, len(system.c)
    m = 2 * K + 2                                    # x, (x(t - tau_k), x(t - h_k)), w
    G = [ops.selector(i, m, n) for i in range(m)]
    G0, GW = G[0], G[m - 1]
    variables = [Var("P", n)]
    for name in decision_names(system)[1:]:
        variables.append(Var(name, n, symmetric=not name.startswith("X")))
    common = []
    for k, rate in enumerate(system.rates):
        Gt, Gh = G[1 + 2 * k], G[2 + 2 * k]
        a, b = ops.add(G0, ops.scale(-1, Gt)), ops.add(Gt, ops.scale(-1, Gh))
        if keeps_s(rate):
            mu = Fraction(0) if rate is None else rate
            common += [Term(0, G0, f"S{k}", G0), Term(0, ops.scale(-(1 - mu), Gt), f"S{k}", Gt)]
        c2 = system.c[k] * system.c[k]
        common += [Term(0, G0, f"Q{k}", G0), Term(0, ops.scale(-1, Gh), f"Q{k}", Gh),
                   Term(0, ops.scale(-1, a), f"R{k}", a), Term(0, ops.scale(-1, b), f"R{k}", b),
                   Term(0, ops.scale(-1, a), f"X{k}", b, sym=True)]
        common.append(Term(2, ops.scale(-c2, GW), f"R{k}", GW))
    blocks = []
    zero = ops.zeros(n, n)
    for j, point in enumerate(system.vertices()):
        A, Bs = system.at(point)
        row = [ops.mat(A)]
        for B in Bs:
            row += [ops.mat(B), zero]
        GF = ops.blocks([row + [zero]])
        terms = [Term(0, G0, "P", GF, sym=True)] + common + [
            Term(2, ops.scale(system.c[k] * system.c[k], GW), f"R{k}", GF, sym=True)
            for k in range(K)]
        blocks.append(Block(f"vertex {j}", m * n, tuple(terms), "neg", role="delay"))
    E = [ops.selector(i, 2, n) for i in range(2)]
    for k in range(K):
        blocks.append(Block(f"reciprocally convex {k}", 2 * n, (
            Term(0, E[0], f"R{k}", E[0]), Term(0, E[1], f"R{k}", E[1]),
            Term(0, E[0], f"X{k}", E[1], sym=True)), "pos", role="static"))
    eye = ops.eye(n)
    for v in variables:
        if v.symmetric:
            blocks.append(Block(v.name, n, (Term(0, eye, v.name, eye),), "pos", role="static"))
    return Program("robust-jensen-rcc", tuple(variables), tuple(blocks),
                   {"rates": [None if r is None else str(r) for r in system.rates]})
