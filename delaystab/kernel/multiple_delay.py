"""A coupled Bessel–Legendre criterion for commensurate delays r c_k = n_k h (h = r g, g the
greatest common divisor of the nominal delays c_k, M = c_K / g): the history on
[t - M h, t] is read as ONE vector function on [t - h, t],

    y(s) = [x(s); x(s - h); ...; x(s - (M - 1) h)]  in R^{M n},   s in [t - h, t],

and the single-delay Bessel–Legendre functional (Seuret & Gouaisbaut, Systems & Control
Letters 81, 2015) is written for y with FULL matrices over the M pieces (delay partitioning
with cross terms between the pieces, in the spirit of Gouaisbaut & Peaucelle's delay
partitioning, IFAC TDS 2006, here with the Bessel–Legendre moments of y).

Why it is needed. The complete (Kharitonov) functional of a system with delays n_k h has
double-integral kernels U(theta_1 - theta_2 + tau_k - tau_l) whose derivative jumps where
theta_1 - theta_2 is a multiple of h. `bessel_legendre` partitions [0, r c_K] at the delays
and gives each piece its own S_k, R_k: the kinks between two *different* pieces (the
diagonals of the off-diagonal squares of [-r c_K, 0]^2) are then left to the polynomial
part P, which needs a high order (on x' = -2 x + x(t - h) - 2 x(t - 2h) the order-3
criterion reaches 0.55 x exact, order 6 0.998). In the coordinates y all those kinks lie on
the diagonal of the single square [-h, 0]^2, which the S and R terms of the single-delay
functional handle when they couple the pieces.

Functional. With L_j the Legendre polynomials shifted to [t - h, t] (L_j(t) = 1,
L_j(t - h) = (-1)^j, int L_i L_j = delta_ij h / (2j + 1)), Omega_j = int_{t-h}^t L_j(s) y(s) ds
(M n each), eta = [x(t); Omega_0; ...; Omega_{N-1}], and pieces i = 1..M of y (x on
[t - i h, t - (i - 1) h]):

    V = eta^T P eta                                               (P symmetric, free)
        + int_{t-h}^t y(s)^T S y(s) ds                            (S > 0, full M n x M n)
        + int_{t-h}^t ((s - t + h) / h) y(s)^T T y(s) ds          (T > 0, full; only N >= 1)
        + V_R,

with V_R in one of two forms (``coupling``):

  ``s`` (the default):  V_R = sum_i h int_{-ih}^{-(i-1)h} int_{t+theta}^t x'^T R_i x'
        (R_i > 0, n x n: the R term of `bessel_legendre` on M pieces of length h). In the
        coordinates y it is h int_{t-h}^t y'^T [h Ra + (s - t + h) Rb] y' with
        Ra = diag(sum_{l>i} R_l), Rb = diag(R_i), and its derivative needs no x' but x'(t).
  ``full``:  V_R = h int_{t-h}^t y'(s)^T [h Ra + (s - t + h) Rb] y'(s) ds, Ra > 0, Rb > 0
        full M n x M n (derivative values x'(t - i h) then enter as free vectors, below).
        On the systems of benchmarks/several_delays.py (scalar, G4, chain3) it certified
        the same as ``s`` to the search tolerance (1e-4), at a higher cost.

The T term (``weighted_s``) is the piecewise-linear weight of the complete functional's
single integral; on those systems it changed nothing measurable either (kept as the default
since the benchmark's figures were measured with it; ``weighted_s=False`` is smaller).

``none`` makes S, T block-diagonal and drops T: exactly `bessel_legendre` for the delays
h, 2h, ..., Mh (kept for comparisons and tests).

Positivity. V >= eta^T P eta + int y^T S y (the other terms are >= 0: T > 0, and the weights
h Ra + (s - t + h) Rb >= 0 on [t - h, t]), and with the Bessel (projection) inequality
int y^T S y >= (1/h) sum_{j<N} (2j + 1) Omega_j^T S Omega_j (S >= 0; the L_j are orthogonal):

    V >= eta^T [P + (1/h) diag(0, S, 3 S, ..., (2N - 1) S)] eta >= eps |x(t)|^2     (1)

when the bracket is > 0 ("positivity" block, role ``upper``: its 1/h part is >= 0 and grows
as h decreases, so the block at the largest factor of a range gives it at every smaller
one). V <= c sup |x|^2 + c sup |x'|^2 on the window, as for every functional with an x'
term (the same class as the Jensen and Bessel–Legendre functionals).

Derivative. Write x_i = x(t - i h) (i = 0..M), y(t) = [x_0; ...; x_{M-1}],
y(t - h) = [x_1; ...; x_M], x'(t) = F xi = A x_0 + sum_k B_k x_{n_k}, and (``full`` only)
u_i = x'(t - i h) (i = 1..M), so y'(t) = [x'(t); u_1; ...; u_{M-1}], y'(t - h) = [u_1; ...;
u_M]. The u_i are derivatives of the history at interior points, NOT functions of the other
entries of xi: they enter xi as free components v_i = h u_i (free for h > 0; the scaling
keeps the criterion polynomial and convex in r, below). With the identities (integration by
parts, d/ds L_j = (2/h) sum_{i<j, i+j odd} (2i + 1) L_i)

    d/dt Omega_j = int L_j y' = y(t) - (-1)^j y(t - h)
                   - sum_{i<j} (2i + 1)(1 - (-1)^{i+j}) Omega_i / h  =: Gamma_j xi,

with xi = [x_0; ...; x_M; Omega_0/h; ...; Omega_{N-1}/h (; v_1; ...; v_M)]
(eta = G0 xi + h G1 xi, eta' = H xi, H = [F; Gamma_0; ...; Gamma_{N-1}]):

    d/dt eta^T P eta = He(xi^T (G0 + h G1)^T P H xi)
    d/dt int y^T S y = y(t)^T S y(t) - y(t-h)^T S y(t-h)
    d/dt int ((s-t+h)/h) y^T T y = y(t)^T T y(t) - (1/h) int y^T T y
                                 <= y(t)^T T y(t) - sum_{j<N} (2j+1) (Omega_j/h)^T T (Omega_j/h)
  ``s``:  d/dt V_R = h^2 x'(t)^T (sum_i R_i) x'(t) - sum_i h int_{piece i} x'^T R_i x'
                   <= h^2 (F xi)^T (sum_i R_i) (F xi)
                      - sum_i sum_{j=0}^{N} (2j+1) (Gamma_{j,i} xi)^T R_i (Gamma_{j,i} xi)
          (Gamma_{j,i}: the rows of piece i of Gamma_j, = int L_j over piece i of x');
  ``full``:  d/dt V_R = (h y'(t))^T (Ra + Rb) (h y'(t)) - (h y'(t-h))^T Ra (h y'(t-h))
                        - h int y'^T Rb y'
                   <= (D_t xi)^T (Ra + Rb) (D_t xi) - (D_b xi)^T Ra (D_b xi)
                      - sum_{j=0}^{N} (2j+1) (Gamma_j xi)^T Rb (Gamma_j xi),
          h y'(t) = D_t xi = [h F xi; v_1; ...; v_{M-1}], h y'(t - h) = D_b xi = [v_1; ...; v_M].

The inequalities are the Bessel–Legendre inequality (Seuret & Gouaisbaut 2015):
h int_{t-h}^t w^T R w >= sum_{j=0}^{N} (2j + 1) (int L_j w)^T R (int L_j w) for R >= 0 (for T
with w = y and N - 1 terms, divided by h^2; for the R terms with w = x' on a piece, or
w = y', and int L_j w = Gamma xi, which uses only Omega_i for i < j <= N). Hence
V' <= xi^T Phi(r) xi with Phi(r) the sum of the right-hand sides, and Phi(r) < 0 gives
V' <= -eps |x(t)|^2; with (1) the Lyapunov–Krasovskii theorem (for functionals of x and x'
on the window, the form every criterion of this package uses; Gu, Kharitonov & Chen 2003,
Fridman 2014) gives asymptotic stability for the delays r c_k. (V is absolutely continuous along solutions and
the identities hold almost everywhere: x' is piecewise continuous; that is all the theorem
needs.) `tests/lmi/test_multiple_delay.py` checks xi^T Phi xi = dV/dt + (the slack of the
bounds) on polynomial trajectories, with V written out from the formulas above.

The range argument. Phi(r) = Phi_0 + r Phi_1 + r^2 Phi_2 with Phi_2 = g^2 F^T (sum_i R_i) F
(``s``) or g^2 E_F^T (Ra + Rb)_{11} E_F (``full``; (.)_{11} the first n x n block): the only
r^2 term is h^2 x'(t)^T (...) x'(t) (the free v enter at powers 0 and 1: this is why xi
carries v = h u and not u). With the R matrices > 0, Phi_2 >= 0, so for every fixed vector
w, w^T Phi(r) w is a convex function of r: Phi(r_1) < 0 and Phi(r_2) < 0 give Phi(r) < 0 on
[r_1, r_2] (the same decision matrices), and the positivity block holds at r <= r_2 from
r_2 (above). The decision matrices do not depend on r and the functional is the same
formula at every r in the range, so the range claim is the pointwise theorem at each r.

Special case. S = diag(S_i), T = 0 (``none``) is the functional of `bessel_legendre` for
the delays h, 2h, ..., Mh; so is ``full`` with Rb = diag(R_i), Ra = diag(sum_{l>i} R_l)
(Ra's last block is then 0; Ra + eps I costs eps |x'(t)|^2 - eps |u_M|^2): the coupled
criteria are never weaker than the partitioned one on the same pieces, up to strictness.

Requires commensurate nominal delays with M = c_K / g <= `MAX_PIECES` (else ValueError).
"""

from __future__ import annotations

import math
from fractions import Fraction

from .program import Block, Program, Term, Var

#: The largest number of pieces M = c_K / gcd(c_k) accepted (the matrices are M n square).
MAX_PIECES = 8


def commensurate(delays) -> tuple[Fraction, list[int]]:
    """(g, [n_k]): the nominal delays c_k = n_k g, g their greatest common divisor (exact)."""
    fr = [Fraction(c) for c in delays]
    den = math.lcm(*[f.denominator for f in fr])
    nums = [int(f * den) for f in fr]
    gnum = math.gcd(*nums)
    g = Fraction(gnum, den)
    return g, [n // gnum for n in nums]


def pieces(system) -> int | None:
    """M = c_K / gcd(c_k), or None when it exceeds `MAX_PIECES` (the criterion does not
    apply: the delays are incommensurate, or their ratio needs too many pieces; note that
    float delays are taken exactly, so 0.1, 0.2, 0.3 given as binary floats are not
    commensurate, while 0.25, 0.5, 1 or the decimals of a YAML file are)."""
    if not system.delays:
        return None
    _, ns = commensurate(system.delays)
    return ns[-1] if ns[-1] <= MAX_PIECES else None


def program(system, ops, order: int = 2, coupling: str = "s", weighted_s: bool = True,
            l2: bool = False, **_) -> Program:
    """The coupled order-``order`` program of ``system`` in backend ``ops``.

    ``coupling``: ``full`` (S, T, Ra, Rb full M n x M n), ``s`` (S and T full, Rb
    block-diagonal and Ra in the telescoping form of `bessel_legendre`, which needs no
    free v), ``none`` (everything block-diagonal: for comparisons).
    ``weighted_s``: include the T term (N >= 1).
    ``l2``: not implemented (ValueError): the L2-gain variant exists for `bessel_legendre`.
    A decay rate set on the system (``system.decay``) is honoured through
    ``system.matrices``, as in the other criteria."""
    if l2:
        raise ValueError("the coupled criterion has no L2-gain variant (use bessel-legendre)")
    if order < 0:
        raise ValueError("the order must be >= 0")
    if coupling not in ("full", "s", "none"):
        raise ValueError(f"unknown coupling {coupling!r}")
    n, N = system.n, order
    if not system.delays:
        raise ValueError("no delay: nothing for a delay-dependent criterion")
    g, ns = commensurate(system.delays)
    M = ns[-1]
    if M > MAX_PIECES:
        raise ValueError(f"the delays are not commensurate with a small ratio "
                         f"(c_K / gcd = {M} > {MAX_PIECES} pieces)")
    Mn = M * n
    free_v = coupling == "full"
    w_base = M + 1                                       # x_0..x_M come first
    v_base = w_base + N * M
    m0 = v_base + (M if free_v else 0)                   # blocks of n in xi
    mz = 1 + N * M                                       # blocks of n in eta
    width = m0 * n

    def e(i):
        return ops.selector(i, m0, n)

    def stack(idx):
        return ops.blocks([[e(i)] for i in idx])

    Y0 = stack(range(0, M))                              # y(t)
    Y1 = stack(range(1, M + 1))                          # y(t - h)

    def W(j):                                            # Omega_j / h
        return stack(range(w_base + j * M, w_base + (j + 1) * M))

    A, Bs = system.matrices(ops)
    F = ops.mul(A, e(0))
    for B, nk in zip(Bs, ns):
        F = ops.add(F, ops.mul(B, e(nk)))

    def gamma(j):
        row = ops.add(Y0, ops.scale(-((-1) ** j), Y1))
        for i in range(j):
            coef = (2 * i + 1) * (1 - (-1) ** (i + j))
            if coef:
                row = ops.add(row, ops.scale(-coef, W(i)))
        return row

    H = ops.blocks([[F]] + [[gamma(j)] for j in range(N)])
    zero = ops.zeros(Mn, width)
    G0 = ops.blocks([[e(0)]] + [[zero] for _ in range(N)])
    G1 = ops.blocks([[ops.zeros(n, width)]] + [[ops.scale(g, W(j))] for j in range(N)])

    use_t = weighted_s and N >= 1
    variables = [Var("P", mz * n)]
    phi = [Term(0, G0, "P", H, sym=True), Term(1, G1, "P", H, sym=True)]
    static = []
    def piece(i):                                        # rows of piece i of an Mn vector
        return ops.selector(i, M, n)

    def add_quadratic(name, size, L, sign=1, power=0, full=True):
        """sign r^power L^T X L, X full (one Var) or block-diagonal (M Vars)."""
        if full:
            phi.append(Term(power, ops.scale(sign, L), name, L))
        else:
            for i in range(M):
                Li = ops.mul(piece(i), L)
                phi.append(Term(power, ops.scale(sign, Li), f"{name}{i}", Li))

    full_s = coupling != "none"
    for name in ["S"] + (["T"] if use_t else []):
        if full_s:
            variables.append(Var(name, Mn))
            static.append(name)
        else:
            variables += [Var(f"{name}{i}", n) for i in range(M)]
            static += [f"{name}{i}" for i in range(M)]
    add_quadratic("S", Mn, Y0, 1, 0, full_s)
    add_quadratic("S", Mn, Y1, -1, 0, full_s)
    if use_t:
        add_quadratic("T", Mn, Y0, 1, 0, full_s)
        for j in range(N):
            # -(1/h) int y^T T y <= -(1/h^2) sum (2j+1) Omega_j^T T Omega_j
            #                     = -sum (2j+1) (Omega_j/h)^T T (Omega_j/h): no power of r
            add_quadratic("T", Mn, W(j), -(2 * j + 1), 0, full_s)

    if free_v:
        variables += [Var("Ra", Mn), Var("Rb", Mn)]
        static += ["Ra", "Rb"]
        # h y'(t) = r Dt1 xi + Dt0 xi, h y'(t - h) = Db xi
        Dt1 = ops.blocks([[ops.scale(g, F)]] + [[ops.zeros(n, width)] for _ in range(M - 1)])
        Dt0 = ops.blocks([[ops.zeros(n, width)]] + [[e(v_base + i)] for i in range(M - 1)])
        Db = stack(range(v_base, v_base + M))
        for name in ("Ra", "Rb"):
            phi += [Term(2, Dt1, name, Dt1), Term(1, Dt1, name, Dt0, sym=True)]
            if M > 1:
                phi.append(Term(0, Dt0, name, Dt0))
        phi.append(Term(0, ops.scale(-1, Db), "Ra", Db))
        for j in range(N + 1):
            gj = gamma(j)
            phi.append(Term(0, ops.scale(-(2 * j + 1), gj), "Rb", gj))
    else:
        # per-piece R_i: h int_{piece i} ... the `bessel_legendre` form on the pieces of y:
        # h^2 x'^T (sum_i R_i) x' - sum_j (2j+1) Gamma_j^T diag(R_i) Gamma_j
        for i in range(M):
            variables.append(Var(f"R{i}", n))
            static.append(f"R{i}")
            phi.append(Term(2, ops.scale(g, F), f"R{i}", ops.scale(g, F)))
            for j in range(N + 1):
                gij = ops.mul(piece(i), gamma(j))
                phi.append(Term(0, ops.scale(-(2 * j + 1), gij), f"R{i}", gij))

    eye_z = ops.eye(mz * n)
    pos = [Term(0, eye_z, "P", eye_z)]
    for j in range(N):
        sel = ops.blocks([[ops.selector(1 + j * M + i, mz, n)] for i in range(M)])
        if full_s:
            pos.append(Term(-1, ops.scale(Fraction(2 * j + 1) / g, sel), "S", sel))
        else:
            for i in range(M):
                si = ops.selector(1 + j * M + i, mz, n)
                pos.append(Term(-1, ops.scale(Fraction(2 * j + 1) / g, si), f"S{i}", si))
    blocks = [Block("Phi", width, tuple(phi), "neg", "delay"),
              Block("positivity", mz * n, tuple(pos), "pos", "upper")]
    sizes = {v.name: v.size for v in variables}
    for name in static:
        I = ops.eye(sizes[name])
        blocks.append(Block(name, sizes[name], (Term(0, I, name, I),), "pos", "static"))
    return Program("coupled-bessel-legendre", tuple(variables), tuple(blocks),
                   {"order": order, "coupling": coupling, "weighted_s": weighted_s})
