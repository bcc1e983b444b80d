"""Criteria for a time-varying delay 0 <= tau(t) <= h with a bound on its rate, by the
reciprocally convex combination (P. Park, J. W. Ko, C. Jeong, "Reciprocally convex approach
to stability of systems with time-varying delays", Automatica 47(1), 2011) applied to Jensen's
or Wirtinger's inequality on the two pieces [t - h, t - tau(t)] and [t - tau(t), t]
(A. Seuret, F. Gouaisbaut, Automatica 49(9), 2013, section 4).

x' = A x + B x(t - tau(t)); xi = [x; x(t - tau); x(t - h); nu_1; nu_2] with nu_1, nu_2 the
means of x over [t - tau, t] and [t - h, t - tau] (Wirtinger only). Functional:

    V = eta^T P eta + int_{t-tau}^t x^T Q x + int_{t-h}^t x^T S x + h int_{-h}^0 int_{t+s}^t x'^T R x'

with, by ``augmentation``:
- ``none``:  eta = x;
- ``whole``: eta = [x; int_{t-h}^t x], eta' = [x'; x - x(t - h)] (no tau' in it);
- ``split``: eta = [x; int_{t-tau}^t x; int_{t-h}^{t-tau} x],
  eta' = [x'; x - (1 - tau') x(t - tau); (1 - tau') x(t - tau) - x(t - h)].

V' <= xi^T Phi(tau, tau') xi with Phi = He(G(tau)^T P H(tau')) + x^T (Q + S) x
- (1 - tau') x_tau^T Q x_tau - x_h^T S x_h + h^2 F^T R F - [a; b]^T [[Rt, X], [X^T, Rt]] [a; b],
where a, b are the Jensen (Rt = R) or Wirtinger (Rt = diag(R, 3R)) vectors of the two pieces
and [[Rt, X], [X^T, Rt]] >= 0 makes the reciprocally convex bound valid. Phi is affine in
tau, and multi-affine in (tau, tau') for ``split``, so it is required at the vertices:
tau in {0, h}, and tau' = mu (one-sided rate bound tau' <= mu: ``none`` and ``whole``, with
Q >= 0 turning -(1 - tau') into -(1 - mu)) or tau' in {-mu, mu} (``split``, two-sided
|tau'| <= mu). An unknown rate (``rate=None``) drops Q. Positivity: P + diag(0, S/h, ..) > 0,
S, R > 0, Q > 0 (Jensen's inequality on the integral terms).
"""

from __future__ import annotations

from fractions import Fraction

from .program import Block, Program, Term, Var


def program(system, ops, inequality: str = "wirtinger", augmentation: str = "whole",
            rate=None) -> Program:
    if len(system.delays) != 1:
        raise ValueError("the time-varying criteria handle one delay")
    if inequality not in ("jensen", "wirtinger"):
        raise ValueError("inequality must be jensen or wirtinger")
    if augmentation not in ("none", "whole", "split"):
        raise ValueError("augmentation must be none, whole or split")
    if augmentation == "split" and rate is None:
        raise ValueError("the split augmentation needs a known rate bound")
    mu = None if rate is None else Fraction(rate)
    n = system.n
    wirt = inequality == "wirtinger"
    m = 5 if wirt or augmentation != "none" else 3
    if augmentation != "none" and not wirt:
        m = 5

    def e(i):
        return ops.selector(i, m, n)

    A, Bs = system.matrices(ops)
    # the delay factor r scales the single nominal delay c: h = r c
    c = Fraction(system.delays[0])
    F = ops.add(ops.mul(A, e(0)), ops.mul(Bs[0], e(1)))
    zero = ops.zeros(n, m * n)
    vertices_tau = ("0", "h")
    vertices_rate = [mu] if augmentation != "split" else [-mu, mu]

    if augmentation == "none":
        mz = 1
        G = {v: (ops.blocks([[e(0)]]), None) for v in vertices_tau}
    elif augmentation == "whole":
        mz = 2
        # tau = 0: int_{t-h}^t x = h nu_2; tau = h: = h nu_1
        G = {"0": (ops.blocks([[e(0)], [zero]]), ops.blocks([[zero], [ops.scale(c, e(4))]])),
             "h": (ops.blocks([[e(0)], [zero]]), ops.blocks([[zero], [ops.scale(c, e(3))]]))}
    else:
        mz = 3
        G = {"0": (ops.blocks([[e(0)], [zero], [zero]]),
                   ops.blocks([[zero], [zero], [ops.scale(c, e(4))]])),
             "h": (ops.blocks([[e(0)], [zero], [zero]]),
                   ops.blocks([[zero], [ops.scale(c, e(3))], [zero]]))}

    def H(rate_value):
        if augmentation == "none":
            return ops.blocks([[F]])
        if augmentation == "whole":
            return ops.blocks([[F], [ops.add(e(0), ops.scale(-1, e(2)))]])
        k = 1 - rate_value
        return ops.blocks([[F], [ops.add(e(0), ops.scale(-k, e(1)))],
                           [ops.add(ops.scale(k, e(1)), ops.scale(-1, e(2)))]])

    # the inequality vectors of the two pieces
    a_rows = [ops.add(e(0), ops.scale(-1, e(1)))]
    b_rows = [ops.add(e(1), ops.scale(-1, e(2)))]
    weights = [1]
    if wirt:
        a_rows.append(ops.add(ops.add(e(0), e(1)), ops.scale(-2, e(3))))
        b_rows.append(ops.add(ops.add(e(1), e(2)), ops.scale(-2, e(4))))
        weights.append(3)
    a = ops.blocks([[r] for r in a_rows])
    b = ops.blocks([[r] for r in b_rows])
    q = len(a_rows)

    variables = [Var("P", mz * n), Var("S", n), Var("R", n), Var("X", q * n, symmetric=False)]
    if mu is not None:
        variables.append(Var("Q", n))

    base = [Term(0, e(0), "S", e(0)), Term(0, ops.scale(-1, e(2)), "S", e(2)),
            Term(2, ops.scale(c, F), "R", ops.scale(c, F)),
            Term(0, ops.scale(-1, a), "X", b, sym=True)]
    for rows in (a_rows, b_rows):
        for w, row in zip(weights, rows):
            base.append(Term(0, ops.scale(-w, row), "R", row))
    blocks = []
    for v in vertices_tau:
        G0, G1 = G[v]
        for rv in vertices_rate:
            Hv = H(rv if rv is not None else 0)
            terms = list(base) + [Term(0, G0, "P", Hv, sym=True)]
            if G1 is not None:
                terms.append(Term(1, G1, "P", Hv, sym=True))
            if mu is not None:
                terms += [Term(0, e(0), "Q", e(0)), Term(0, ops.scale(-(1 - rv), e(1)), "Q", e(1))]
            label = f"Phi[tau={v}, rate={'unknown' if rv is None else rv}]"
            blocks.append(Block(label, m * n, tuple(terms), "neg", "delay"))
    # positivity: P + diag(0, S/h, ...)
    Iz = ops.eye(mz * n)
    pos = [Term(0, Iz, "P", Iz)]
    for j in range(1, mz):
        sel = ops.selector(j, mz, n)
        pos.append(Term(-1, ops.scale(Fraction(1) / c, sel), "S", sel))
    blocks.append(Block("positivity", mz * n, tuple(pos), "pos", "upper"))
    # the reciprocally convex block [[Rt, X], [X^T, Rt]] > 0
    E = [ops.selector(i, 2 * q, n) for i in range(2 * q)]
    rcc = []
    for half in (0, q):
        for j, w in enumerate(weights):
            rcc.append(Term(0, ops.scale(w, E[half + j]), "R", E[half + j]))
    top = ops.blocks([[E[j]] for j in range(q)])
    bottom = ops.blocks([[E[q + j]] for j in range(q)])
    rcc.append(Term(0, top, "X", bottom, sym=True))
    blocks.append(Block("reciprocally-convex", 2 * q * n, tuple(rcc), "pos", "static"))
    I = ops.eye(n)
    for name in ("S", "R") + (("Q",) if mu is not None else ()):
        blocks.append(Block(name, n, (Term(0, I, name, I),), "pos", "static"))
    return Program(f"time-varying-{inequality}-{augmentation}", tuple(variables), tuple(blocks),
                   {"rate": None if mu is None else str(mu)})
