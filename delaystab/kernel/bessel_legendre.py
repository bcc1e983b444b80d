"""The Bessel–Legendre hierarchy of Lyapunov–Krasovskii criteria, any order N >= 0, for
constant delays r c_1 < ... < r c_K (A. Seuret, F. Gouaisbaut, "Hierarchy of LMI
conditions for the stability analysis of time-delay systems", Systems & Control Letters
81, 2015; several delays by partitioning [0, r c_K] at the delays).

Functional, with delta_k = r (c_k - c_{k-1}) (c_0 = 0) the lengths of the pieces,
Omega_{k,j} = int_{t - tau_k}^{t - tau_{k-1}} L_j x  (L_j the Legendre polynomials shifted to
the piece, L_j = 1 at its right end and (-1)^j at its left end) and
z = [x; Omega_{1,0..N-1}; ...; Omega_{K,0..N-1}]:

    V = z^T P z + sum_k int_{t-tau_k}^{t-tau_{k-1}} x^T S_k x
        + sum_k delta_k int_{-tau_k}^{-tau_{k-1}} int_{t+theta}^t x'^T R_k x'.

With xi = [x(t); x(t - tau_1); ...; x(t - tau_K); Omega_{k,j}/delta_k], z = G(r) xi,
z' = H xi (d/dt Omega_{k,j} = x(t - tau_{k-1}) - (-1)^j x(t - tau_k)
- sum_{i<j} (2i+1)(1 - (-1)^{i+j}) Omega_{k,i}/delta_k), and the Bessel–Legendre inequality
delta_k int x'^T R_k x' >= sum_{j=0}^{N} (2j+1) (Gamma_{k,j} xi)^T R_k (Gamma_{k,j} xi) on
each piece (Gamma_{k,j} xi = int L_j x', the same row as d/dt Omega_{k,j}):

    V' <= xi^T Phi(r) xi,
    Phi(r) = He(G(r)^T P H) + sum_k (e_{k-1}^T S_k e_{k-1} - e_k^T S_k e_k)
             + sum_k delta_k^2 F^T R_k F - sum_k sum_{j<=N} (2j+1) Gamma_{k,j}^T R_k Gamma_{k,j},

F xi = x' = A x + sum B_k x(t - tau_k). Phi is a polynomial r Phi_1 + r^2 Phi_2 + Phi_0 with
Phi_2 = sum (c_k - c_{k-1})^2 F^T R_k F >= 0, hence convex in r: Phi < 0 at both ends of a
range of factors gives it on the whole range. Positivity of V uses the same inequality on
int x^T S_k x (the relaxed condition of the paper):

    P + sum_k (1/delta_k) diag(0, .., S_k, 3 S_k, .., (2N-1) S_k, .., 0) > 0,  S_k > 0, R_k > 0,

which gets weaker as r decreases (so it is required at the largest factor only). Order 0 is
the Jensen-based criterion, order 1 the Wirtinger-based one (Seuret & Gouaisbaut,
Automatica 49(9), 2013).
"""

from __future__ import annotations

from fractions import Fraction

from .program import Block, Program, Term, Var


def program(system, ops, order: int = 2, l2: bool = False) -> Program:
    """The order-``order`` Bessel–Legendre program of ``system`` in backend ``ops``.

    ``l2``: the L2-gain variant for x' = ... + E w, z = C x (``system.io``): xi gains the
    block w, x' = F xi gains E w, and Phi gains C^T C on x and -g w^T w, g = gamma^2 a
    decision variable; Phi < 0 gives V' + |z|^2 - g |w|^2 < 0, so the gain from w to z is
    below sqrt(g) (zero initial history).

    With a reference forcing (``system.io[0]`` a tuple of (s_m, E_m):
    x' = ... + sum_m E_m w(t - s_m), input delays s_m) xi gains one block w(t - s_m) per s_m > 0, and V the
    input's storage sum_m int_{t - s_m}^t w^T T_m w (T_m > 0 decision matrices), whose
    derivative adds w^T T_m w - w(t - s_m)^T T_m w(t - s_m) to Phi. From zero initial
    history of x and w, V + storage >= 0 starts at 0, so int |z|^2 <= g int |w|^2 again;
    the storage's derivative does not depend on the s_m, so neither does the bound."""
    if order < 0:
        raise ValueError("the order must be >= 0")
    n, K, N = system.n, len(system.delays), order
    if K == 0:
        raise ValueError("no delay: nothing for a delay-dependent criterion")
    c = [0] + list(system.delays)
    d = [c[k] - c[k - 1] for k in range(1, K + 1)]           # nominal piece lengths
    m0 = 1 + K + K * N                                      # state blocks of xi
    mz = 1 + K * N                                          # blocks of z
    inputs = ()                                             # (s_m, E_m) of the inputs
    if l2:
        E_io, C_out = system.io[0], ops.mat(system.io[1])
        if isinstance(E_io, tuple):                         # a reference forcing (tracking)
            inputs = tuple((s, ops.mat(E)) for s, E in E_io)
            q = E_io[0][1].shape[1]
        else:
            inputs = ((0, ops.mat(E_io)),)
            q = E_io.shape[1]
        delayed = [s for s, _ in inputs if s != 0]          # blocks w(t - s_m), s_m > 0
        nw = 1 + len(delayed)
        width = m0 * n + nw * q                             # xi = [state blocks; w; w(t-s_m)]
    else:
        width = m0 * n

    def e(i):
        E = ops.selector(i, m0, n)
        return ops.blocks([[E, ops.zeros(n, nw * q)]]) if l2 else E

    def e_in(j):                                            # the input block j (0: w(t))
        return ops.blocks([[ops.zeros(q, m0 * n), ops.selector(j, nw, q)]])

    def w(k, j):                                            # index of Omega_{k,j}/delta_k in xi
        return 1 + K + (k - 1) * N + j

    A, Bs = system.matrices(ops)
    F = ops.mul(A, e(0))
    for k in range(K):
        F = ops.add(F, ops.mul(Bs[k], e(k + 1)))
    for s_m, E_m in inputs:
        F = ops.add(F, ops.mul(E_m, e_in(0 if s_m == 0 else 1 + delayed.index(s_m))))

    def gamma(k, j):
        row = ops.add(e(k - 1), ops.scale(-((-1) ** j), e(k)))
        for i in range(j):
            coef = (2 * i + 1) * (1 - (-1) ** (i + j))
            if coef:
                row = ops.add(row, ops.scale(-coef, e(w(k, i))))
        return row

    H = ops.blocks([[F]] + [[gamma(k, j)] for k in range(1, K + 1) for j in range(N)])
    zero = ops.zeros(n, width)
    G0 = ops.blocks([[e(0)]] + [[zero] for _ in range(K * N)])
    G1 = ops.blocks([[zero]] + [[ops.scale(d[k - 1], e(w(k, j)))]
                                for k in range(1, K + 1) for j in range(N)])

    variables = [Var("P", mz * n)]
    for k in range(1, K + 1):
        variables += [Var(f"S{k}", n), Var(f"R{k}", n)]

    phi = [Term(0, G0, "P", H, sym=True), Term(1, G1, "P", H, sym=True)]
    for k in range(1, K + 1):
        phi += [Term(0, e(k - 1), f"S{k}", e(k - 1)), Term(0, ops.scale(-1, e(k)), f"S{k}", e(k)),
                Term(2, ops.scale(d[k - 1], F), f"R{k}", ops.scale(d[k - 1], F))]
        for j in range(N + 1):
            g = gamma(k, j)
            phi.append(Term(0, ops.scale(-(2 * j + 1), g), f"R{k}", g))

    if l2:
        variables.append(Var("g", 1))
        Cx = ops.mul(C_out, e(0))
        phi.append(Term(0, ops.mul(ops.T(Cx), Cx)))              # + z^T z
        for i in range(q):
            row = ops.blocks([[ops.zeros(1, m0 * n), ops.selector(i, nw * q, 1)]])
            phi.append(Term(0, ops.scale(-1, row), "g", row))
        for j in range(1, nw):                              # the input's storage
            variables.append(Var(f"T{j}", q))
            phi += [Term(0, e_in(0), f"T{j}", e_in(0)),
                    Term(0, ops.scale(-1, e_in(j)), f"T{j}", e_in(j))]
    eye_z = ops.eye(mz * n)
    pos = [Term(0, eye_z, "P", eye_z)]
    for k in range(1, K + 1):
        for j in range(N):
            sel = ops.selector(1 + (k - 1) * N + j, mz, n)
            pos.append(Term(-1, ops.scale(Fraction(2 * j + 1) / Fraction(d[k - 1]), sel), f"S{k}", sel))
    blocks = [Block("Phi", width, tuple(phi), "neg", "delay"),
              Block("positivity", mz * n, tuple(pos), "pos", "upper")]
    for k in range(1, K + 1):
        I = ops.eye(n)
        blocks += [Block(f"S{k}", n, (Term(0, I, f"S{k}", I),), "pos", "static"),
                   Block(f"R{k}", n, (Term(0, I, f"R{k}", I),), "pos", "static")]
    if l2:
        I = ops.eye(q)
        blocks += [Block(f"T{j}", q, (Term(0, I, f"T{j}", I),), "pos", "static")
                   for j in range(1, nw)]
    return Program("bessel-legendre" + ("-l2" if l2 else ""), tuple(variables), tuple(blocks),
                   {"order": order, "l2": l2})

