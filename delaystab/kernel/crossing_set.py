"""The proof of a crossing-set certificate: every imaginary-axis crossing of the roots of
x' = A x + sum_k B_k x(t - r c_k) along the ray of delays r >= 0, in exact polynomial algebra
and balls (python-flint). The claims and the theorem are `crossing_claim`'s.

The delays are commensurate: c_k = m_k h (h the largest rational with every c_k / h an
integer; `ray`). With z = e^{-s r h}, det(s I - A - sum_k B_k e^{-s r c_k}) = P(s, z) for
P(s, z) = det(s I - A - sum_k B_k z^{m_k}), rational, monic of degree n in s. From the exact
system alone (and rational block bases, checked):

0. *Blocks and factors.* Rational bases T_i of subspaces invariant under A and every B_k
   with [T_1 ... T_m] invertible (G T_i = T_i G_i exactly, `blocks`) make P the product of
   the blocks' P_i. Each P_i = prod F^e over Q (the product checked exactly); each distinct
   F is analysed once, its roots counted e times. A factor of a polynomial monic in s is
   monic in s up to a constant (checked), so each F(s, e^{-s u}) is retarded.
1. *r = 0.* F(0, 1) != 0: no root at s = 0 for any delay (A + sum B_k nonsingular on what
   is analysed; a consensus mode is reduced to its disagreement first). The roots of
   F(s, 1) in the open right half-plane are counted from isolating balls; those whose ball
   meets the axis must be exactly the ones proven on it at z0 = 1 (step 2).
2. *Every crossing* (`_point`). If s = j omega is a root with |z| = 1, conj F(s, z) =
   F(-s, 1/z), so z is a root of R(z) = Res_s(F, F~), F~(s, z) = z^d F(-s, 1/z) (d = deg_z F;
   R = 0 is refused). With R = c prod g^e (the product, g squarefree and pairwise coprime,
   checked exactly; flint's squarefree factorisation, each part split by its gcd with
   F(0, z)) a root z0 on the unit circle of g is one of q = gcd(g, g*) (g* the
   reversed g): z0 = +-1 (divided out exactly), or, q being then palindromic of degree 2m,
   q(z) = z^m T(z + 1/z) and z0 = e^{-+j theta}, theta = arccos(x0 / 2) for the real roots
   x0 of T in (-2, 2) (`_circle_points`; isolated exactly by Descartes' rule of signs,
   `real_roots`: only real roots are sought). At z0 the roots of F(., z0) are isolated in disjoint balls
   D_i. Near z0, R = c' prod_{i,j} (alpha_i(z) - beta_j(z)), alpha_i the roots of F(., z) and
   beta_j those of F~(., z), which at z0 are the mirror images -conj(alpha_j(z0)). Apart from
   mirrored pairs of balls (below), only the factors of roots on the axis vanish
   at z0, and there alpha_i - beta_i restricted to |z| = 1 is 2 Re alpha_i(theta) (alpha_i as
   a function of the phase): its order of vanishing is 1 if Re alpha_i' != 0, at most 2 if
   Re alpha_i'' != 0 (alpha' = q = j z F_z / F_s; `_orders`); a pair of balls mirror images
   of each other (roots s, -conj s off the axis) has order at most 1 when the branches'
   derivatives differ (`_point`). The orders add up to e. So when every candidate (a ball
   meeting the axis, or a mirrored pair) has a proven bound u_i with sum u_i = e, every
   candidate vanishes with order exactly u_i: on the axis, u_i = 1 a crossing and u_i = 2 a
   tangency (Re alpha' = 0 exactly, without deciding it in balls). A root s = 0 at z0 != 1
   (F(0, z0) = 0 exactly: g divides F(0, z)) is counted but reached by no delay
   (z = e^{-s u} = 1 there). Anything else is refused. Each (omega > 0,
   theta) is reached at the factors r_k = (theta + 2 pi k) / (omega h), k >= 0 (k >= 1 when
   theta = 0: k = 0 is r = 0 itself; `instances`).
3. *Direction.* With u = r h and f(s, u) = F(s, e^{-s u}), the implicit function theorem
   gives ds/du = omega q / (1 + j u q): sign Re ds/du = sign Re q for every k (K. L. Cooke,
   P. van den Driessche, Funkcialaj Ekvacioj 29, 1986). At a tangency Re ds/du = 0 exactly,
   and d2s/du2 = -(f_ss s'^2 + 2 f_su s' + f_uu) / f_s must have a real part of proven sign
   at every k used (`_curvature`): the root touches the axis and returns; at r = 0 that sign
   says on which side it goes.
4. *The set* (`crossing_claim.pieces`): the roots of a retarded equation depend continuously
   on r >= 0, none comes from infinity as r leaves 0, and they enter or leave the closed
   right half-plane only through the imaginary axis (W. Michiels, S.-I. Niculescu,
   Stability, Control, and Computation for Time-Delay Systems, 2nd ed., SIAM 2014, ch. 1-2;
   K. Gu, V. L. Kharitonov, J. Chen, Stability of Time-Delay Systems, Birkhauser 2003,
   ch. 2). So the count of roots in the open right half-plane, n0 at r = 0, changes by
   (roots x direction) at each crossing factor, and every crossing frequency is known.

Python-flint is trusted for exact arithmetic (products, gcds, resultants, determinants of
rational matrices, Taylor shifts) and for the enclosures of arb/acb; its factorisations
are checked, not trusted. Size: about 480 lines, 300 of them code: the five steps above are one proof
(each step's balls feed the next), its claims and theorem being `crossing_claim`'s.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import reduce as fold
from math import comb, factorial, gcd, lcm

from flint import (acb, acb_poly, arb, ctx, fmpq, fmpq_mat, fmpq_mpoly_ctx, fmpq_poly,
                   fmpz_poly)

from .real_roots import IsolationError, enclose, isolate
from .system import fmpq_of

VARS = fmpq_mpoly_ctx.get(("s", "z"), "lex")
#: the working precisions [bits], tried in turn when balls do not separate
PRECISIONS = (256, 512, 1024)
#: the size budget: states of one block, delay multiples, degree in z of one block's P,
#: and deg_s F x deg_z F of one factor (the resultant's degree is at most twice that)
MAX_STATES, MAX_MULTIPLE, MAX_Z_DEGREE, MAX_FACTOR = 24, 64, 100, 600
#: at most this many crossing factors of one crossing frequency up to the limit
MAX_INSTANCES = 10_000


class Refused(ValueError):
    """A step of the proof that cannot be completed (the certificate is not proven)."""


class _Imprecise(Refused):
    """A step whose balls did not separate: tried again at a higher precision."""


@dataclass(frozen=True)
class Crossing:
    """Roots +-j omega on the axis at z = e^{-j theta}, reached at the factors
    r_k = (theta + 2 pi k)/(omega h); direction +1 (into the right half-plane as r grows), -1,
    or 0 (a tangency); ``roots``: how many (2 per conjugate pair, times the multiplicity)."""

    omega: arb
    theta: arb
    direction: int
    roots: int
    factor: object = None       # the `_Factor`, and the root s, for a tangency's curvature
    s: acb = None


@dataclass(frozen=True)
class Proof:
    """What `derive` proves: h and the multiples m_k, the roots in the open right half-plane
    at r = 0 and just after it (on (0, r_1)), and every crossing frequency."""

    h: Fraction
    multiples: tuple
    unstable_at_zero: int
    unstable_after_zero: int
    crossings: tuple


def ray(delays) -> tuple[Fraction, tuple[int, ...]]:
    """(h, (m_k)): the common base of the exact delays c_k = m_k h, the m_k coprime."""
    den = fold(lcm, (c.denominator for c in delays))
    h = Fraction(fold(gcd, (c.numerator * (den // c.denominator) for c in delays)), den)
    return h, tuple(int(c / h) for c in delays)


def _fq(v: Fraction) -> fmpq:
    return fmpq(v.numerator, v.denominator)


def char_poly(A: fmpq_mat, Bs, multiples):
    """P(s, z) = det(s I - A - sum_k B_k z^{m_k}) exactly (fraction-free elimination,
    E. H. Bareiss, Math. Comp. 22, 1968)."""
    s, z = VARS.gens()
    n = A.nrows()
    M = [[(s if i == j else 0) - A[i, j] - sum((B[i, j] * z ** m for B, m in zip(Bs, multiples)),
                                               VARS.constant(0)) for j in range(n)]
         for i in range(n)]
    prev, sign = VARS.constant(1), 1
    for k in range(n - 1):
        if M[k][k] == 0:
            p = next((i for i in range(k + 1, n) if M[i][k] != 0), None)
            if p is None:
                return VARS.constant(0)
            M[k], M[p], sign = M[p], M[k], -sign
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                M[i][j] = (M[i][j] * M[k][k] - M[i][k] * M[k][j]) / prev
        prev = M[k][k]
    return sign * M[n - 1][n - 1]


def blocks(gens, bases) -> list:
    """[[G_i for G in gens]] for the rational bases T_i (Fractions, n x n_i), after proving
    exactly that [T_1 ... T_m] is invertible and G T_i = T_i G_i for every G in ``gens``
    (fmpq_mat: A and the B_k)."""
    n = gens[0].nrows()
    if sum(T.shape[1] for T in bases) != n or any(T.shape[0] != n or not T.shape[1]
                                                  for T in bases):
        raise Refused("the blocks' bases are not n x n_i matrices with sum n_i = n")
    whole, col, out = fmpq_mat(n, n), 0, []
    for T in bases:
        Tq = fmpq_of(T)
        for i in range(n):
            for j in range(T.shape[1]):
                whole[i, col + j] = Tq[i, j]
        col += T.shape[1]
        G = Tq.transpose() * Tq
        if G.rank() != T.shape[1]:
            raise Refused("a block's basis is not of full column rank")
        mats = [G.solve(Tq.transpose() * M * Tq) for M in gens]
        if any(M * Tq != Tq * R for M, R in zip(gens, mats)):
            raise Refused("a block's subspace is not invariant under A and every B_k")
        out.append(mats)
    if whole.rank() != n:
        raise Refused("the blocks' subspaces do not span the state space")
    return out


def _rows(terms: dict, n: int, d: int) -> list:
    rows = [[fmpq(0)] * (d + 1) for _ in range(n + 1)]
    for (a, b), v in terms.items():
        rows[a][b] += v
    return rows


def _integer(coeffs) -> fmpz_poly:
    """The primitive-up-to-sign integer multiple of a polynomial with rational coefficients."""
    den = fold(lcm, (int(c.q) for c in coeffs), 1)
    return fmpz_poly([int(c.p) * (den // int(c.q)) for c in coeffs])


class _Factor:
    """A factor F(s, z) of P, monic in s, with its partial derivatives as rows: the
    coefficient of s^a, a polynomial in z (fmpq, lowest first), for a = 0, 1, ..."""

    def __init__(self, F):
        self.n, self.d = F.degrees()
        terms = F.to_dict()
        if self.n < 1 or any(a == self.n and b > 0 for a, b in terms):
            raise Refused("a factor of P(s, z) is not monic in s")
        if self.n * self.d > MAX_FACTOR:
            raise Refused(f"a factor of degree {self.n} in s and {self.d} in z: beyond the "
                          f"size budget (degrees' product {MAX_FACTOR})")
        self.F = F / terms[(self.n, 0)]
        ds, dz = self.F.derivative("s"), self.F.derivative("z")
        self.terms = {"F": self.F.to_dict(), "Fs": ds.to_dict(), "Fz": dz.to_dict(),
                      "Fss": ds.derivative("s").to_dict(), "Fsz": ds.derivative("z").to_dict(),
                      "Fzz": dz.derivative("z").to_dict()}
        self.rows = {k: _rows(t, self.n, self.d) for k, t in self.terms.items()}

    def at(self, name, s, z):
        """The partial derivative ``name`` at (s, z), balls (Horner's rule in z, then s)."""
        out = acb(0)
        for row in reversed(self.rows[name]):
            value = acb(0)
            for c in reversed(row):
                value = value * z + c
            out = out * s + value
        return out

    def coefficient(self, a: int) -> list:
        """The coefficient of s^a, a polynomial in z (fmpq list, lowest first)."""
        return list(self.rows["F"][a])

    def in_s(self, z) -> acb_poly:
        """F(., z) with ball coefficients."""
        return acb_poly([sum((acb(arb(v)) * z ** b for b, v in enumerate(self.coefficient(a))),
                             acb(0)) for a in range(self.n + 1)])

    def resultant(self) -> fmpz_poly:
        """R(z) = Res_s(F, F~), F~(s, z) = z^d F(-s, 1/z), as an integer polynomial (up to a
        constant factor): its values at z = 1 .. N (N = 2 n d + 1 > deg R; there both keep
        their degree n in s, so the resultant of the values is the value of R) interpolated
        exactly (Lagrange on a subproduct tree)."""
        den = fold(lcm, (int(v.q) for v in self.terms["F"].values()), 1)
        rows = [_integer([c * den for c in self.coefficient(a)]) for a in range(self.n + 1)]
        mirror = [fmpz_poly((list(r.coeffs()) + [0] * (self.d + 1 - len(r.coeffs())))[::-1])
                  * (-1) ** a for a, r in enumerate(rows)]
        N = 2 * self.n * self.d + 1
        values = [fmpz_poly([r(x) for r in rows]).resultant(fmpz_poly([m(x) for m in mirror]))
                  for x in range(1, N + 1)]
        R = _interpolate(values)
        if R.is_zero():
            raise Refused("F(s, z) and F(-s, 1/z) have a common factor: roots mirrored "
                          "across the imaginary axis for every delay")
        return R


def _interpolate(values) -> fmpz_poly:
    """The polynomial of degree < N through (i, values[i - 1]), i = 1 .. N, when its
    coefficients are integers (checked): R = sum_i y_i / w_i M(z) / (z - i) with
    M = prod (z - i) and w_i = prod_{j != i} (i - j) = (-1)^(N-i) (i-1)! (N-i)!, i.e. y_i / w_i
    = v_i / (N-1)! for the integers v_i = (-1)^(N-i) C(N-1, i-1) y_i."""
    N = len(values)
    level = [(fmpz_poly([int(y) * (-1) ** (N - i) * comb(N - 1, i - 1)]), fmpz_poly([-i, 1]))
             for i, y in enumerate(values, start=1)]
    while len(level) > 1:                   # (sum v_i M / (z - i), M) on each subtree
        level = [(a[0] * b[1] + b[0] * a[1], a[1] * b[1]) if b else a
                 for a, b in zip(level[::2], level[1::2] + [None])]
    S, scale = level[0][0], factorial(N - 1)
    if any(int(c) % scale for c in S.coeffs()):
        raise Refused("the interpolation of the resultant is not integral")
    return fmpz_poly([int(c) // scale for c in S.coeffs()])


def _squarefree_parts(R: fmpz_poly, F0: fmpz_poly) -> list:
    """[(g, e)] with R = c prod g^e, each g squarefree, the g pairwise coprime, and each g
    either a divisor of F0 or coprime to it (flint's squarefree factorisation, each part
    split by its gcd with F0; checked)."""
    content, parts = R.factor_squarefree()
    parts = [(p, e) for g, e in parts
             for p in ((g,) if F0.is_zero() else (g.gcd(F0), g // g.gcd(F0))) if p.degree() > 0]
    product = fmpz_poly([content])
    for g, e in parts:
        product *= g ** e
    if product != R or any(g.gcd(g.derivative()).degree() > 0 for g, _ in parts) or any(
            a.gcd(b).degree() > 0 for i, (a, _) in enumerate(parts) for b, _ in parts[i + 1:]):
        raise Refused("the factorisation of the resultant does not check")
    return parts


def _circle_parts(R: fmpz_poly, F0: fmpz_poly) -> list:
    """[(g, e, ends, T, intervals)] per squarefree part g of R of multiplicity e: ``ends`` its
    roots among z = 1, -1 (exactly), T the polynomial with q(z) = z^m T(z + 1/z) for the rest
    q of gcd(g, g*), palindromic of degree 2 m (None when q is constant), and ``intervals``
    the isolating intervals of the real roots of T in (-2, 2) (`real_roots.isolate`, exact:
    x0 = z0 + 1/z0 = 2 cos theta is real in (-2, 2) exactly when z0 != +-1 is on the unit
    circle; T(+-2) != 0, since q(+-1) != 0)."""
    out = []
    for g, e in _squarefree_parts(R, F0):
        q, ends = g.gcd(fmpz_poly(g.coeffs()[::-1])), []
        for x in (1, -1):
            if q(x) == 0:
                ends.append(x)
                q = q // fmpz_poly([-x, 1])
        c, T = q.coeffs(), None
        if q.degree() >= 1:
            if c != c[::-1] or q.degree() % 2:
                raise Refused("the unit-circle part of the resultant is not palindromic")
            m = q.degree() // 2
            x = fmpz_poly([0, 1])
            D = [fmpz_poly([2]), x]              # z^k + z^-k = D_k(z + 1/z) (Dickson)
            for _ in range(m - 1):
                D.append(x * D[-1] - D[-2])
            T = fmpz_poly([c[m]]) + sum((c[m + k] * D[k] for k in range(1, m + 1)), fmpz_poly([]))
        try:
            intervals = isolate(T, -2, 2) if T is not None else []
        except IsolationError as err:
            raise Refused(f"the unit-circle roots of the resultant: {err}") from None
        out.append((g, e, ends, T, intervals))
    return out


def _circle_points(parts) -> list:
    """[(theta, exact, e, g)]: the roots z0 = e^{-j theta} on the unit circle of the parts of
    `_circle_parts`, theta in [0, 2 pi) a ball at the working precision (``exact`` 0 or 1 for
    theta = 0 or pi exactly), of the squarefree part g of multiplicity e."""
    out = []
    for g, e, ends, T, intervals in parts:
        out += [(arb(0) if x == 1 else arb.pi(), 0 if x == 1 else 1, e, g) for x in ends]
        for a, b in intervals:
            theta = (enclose(T, a, b) / 2).acos()
            if not theta.is_finite():
                raise _Imprecise("a root of the resultant could not be placed off z = +-1")
            out += [(theta, None, e, g), (2 * arb.pi() - theta, None, e, g)]
    return out


def _orders(f: _Factor, s: acb, z: acb) -> tuple:
    """(q, u): q = d alpha/d theta of the root branch alpha(theta) of F(., e^{-j theta}) through
    s at z, and u, a proven bound on the order of the zero of Re alpha if s is on the axis:
    1 when Re q != 0, 2 when Re alpha'' != 0, else None."""
    Fs, Fz = f.at("Fs", s, z), f.at("Fz", s, z)
    if Fs.contains(0):
        return None, None
    dz = acb(0, -1) * z
    q = acb(0, 1) * z * Fz / Fs
    if not q.real.contains(0):
        return q, 1
    Fss, Fsz, Fzz = (f.at(k, s, z) for k in ("Fss", "Fsz", "Fzz"))
    q2 = acb(0, 1) * ((dz * Fz + z * (Fsz * q + Fzz * dz)) / Fs
                      - z * Fz * (Fss * q + Fsz * dz) / (Fs * Fs))
    return q, (None if q2.real.contains(0) else 2)


def _point(f: _Factor, theta: arb, exact, e: int, g) -> tuple[list, list]:
    """([(s, direction)], roots of F(., z0)) at z0 = e^{-j theta}, a root of g of
    multiplicity e in R: every root s = j omega, omega > 0, of F(., z0), direction +-1 or 0
    (a tangency); step 2 of the module docstring. A pair of roots mirror images of each
    other (s and -conj s, off the axis) is a factor of R vanishing at z0 too: of order 1 when
    the branches' derivatives differ, alpha_i'(z0) != conj(alpha_k'(z0)) / z0^2 (on |z| = 1
    the mirror branch is beta(z) = -conj(alpha_k(1/conj z))), counted in the sum."""
    zero_root = fmpq_poly(f.coefficient(0)) % fmpq_poly(g.coeffs()) == 0
    z0 = acb(theta.cos(), -theta.sin()) if exact is None else acb(1 if exact == 0 else -1)
    try:
        roots = f.in_s(z0).roots(tol=arb(2) ** (-ctx.prec // 2))
    except ValueError:
        raise _Imprecise("the roots of F(., z0) could not be isolated") from None
    cands = [r for r in roots if r.real.contains(0)]
    orders = [_orders(f, r, z0) for r in cands]
    slopes = [-f.at("Fz", r, z0) / f.at("Fs", r, z0) for r in roots]      # d alpha / dz
    mirrored = [(i, k) for i, r in enumerate(roots) for k, o in enumerate(roots)
                if i != k and acb(-r.real, r.imag).overlaps(o)]
    if any(u is None for _, u in orders) or any(
            (slopes[i] - slopes[k].conjugate() / (z0 * z0)).contains(0) for i, k in mirrored) \
            or sum(u for _, u in orders) + len(mirrored) != e \
            or any(r.imag.contains(0) and not (zero_root and exact != 0) for r in cands):
        raise _Imprecise(f"the roots on the imaginary axis at the phase theta ~ "
                         f"{float(theta.mid()):.6g} could not be proven (a degenerate "
                         "crossing, or balls that do not separate)")
    return [(r, 0 if u == 2 else 1 if q.real > 0 else -1)
            for r, (q, u) in zip(cands, orders) if r.imag > 0], roots


def _curvature(f: _Factor, s: acb, u: arb) -> int:
    """sign Re d2s/du2 of the root s(u) of F(s, e^{-s u}) through s at u, 0 if undecided."""
    z = (-s * u).exp()
    Fs, Fz, Fss, Fsz, Fzz = (f.at(k, s, z) for k in ("Fs", "Fz", "Fss", "Fsz", "Fzz"))
    fs = Fs - u * z * Fz
    if fs.contains(0):
        return 0
    fss = Fss - 2 * u * z * Fsz + u * u * z * z * Fzz + u * u * z * Fz
    fsu = -s * z * Fsz - z * Fz + u * s * z * Fz + u * s * z * z * Fzz
    fuu = s * s * z * Fz + s * s * z * z * Fzz
    d1 = s * z * Fz / fs
    d2 = -(fss * d1 * d1 + 2 * fsu * d1 + fuu) / fs
    return 1 if d2.real > 0 else -1 if d2.real < 0 else 0


def analyse(F, multiplicity: int) -> tuple[int, list]:
    """(roots in the open right half-plane at r = 0, [Crossing]) of the factor F counted
    ``multiplicity`` times, at the first of `PRECISIONS` at which the balls separate."""
    f = _Factor(F)
    if sum(f.coefficient(0), fmpq(0)) == 0:
        raise Refused("a root at s = 0 for every delay (A + sum B_k singular): a consensus "
                      "mode, certified on its disagreement (a reduction basis W)")
    parts = _circle_parts(f.resultant(), _integer(f.coefficient(0)))
    for prec in PRECISIONS:
        ctx.prec = prec
        try:
            return _crossings(f, parts, multiplicity)
        except _Imprecise as err:
            if prec == PRECISIONS[-1]:
                raise Refused(str(err)) from None


def _crossings(f: _Factor, parts, multiplicity: int):
    crossings, on_axis = [], 0
    for theta, exact, e, g in _circle_points(parts):
        found, roots = _point(f, theta, exact, e, g)
        if exact == 0:
            on_axis = sum(1 for r in roots if r.real.contains(0))
        crossings += [Crossing(s.imag, theta, d, 2 * multiplicity, f, s) for s, d in found]
    at1 = [sum(f.coefficient(a), fmpq(0)) for a in range(f.n + 1)]
    roots = _integer(at1).complex_roots()
    if sum(m for r, m in roots if r.real.contains(0)) != on_axis:
        raise _Imprecise("the roots without delay could not be placed off the imaginary axis")
    return multiplicity * sum(m for r, m in roots if r.real > 0), crossings


def instances(omega: arb, theta: arb, zero: bool, h: Fraction, limit: Fraction) -> list:
    """The factors r_k = (theta + 2 pi k) / (omega h) as balls, from k = 0 (k = 1 when theta
    is exactly 0, ``zero``) up to the first one beyond ``limit``."""
    period = 2 * arb.pi() / (omega * arb(_fq(h)))
    r = theta / (omega * arb(_fq(h))) + (period if zero else 0)
    out = [r]
    while not r.lower() > arb(_fq(limit)):
        if len(out) > MAX_INSTANCES:
            raise Refused(f"more than {MAX_INSTANCES} crossing factors below the limit")
        r = r + period
        out.append(r)
    return out


def derive(A, Bs, delays, bases, limit: Fraction) -> Proof:
    """The proof of the module docstring for the exact system (A, [B_k] Fractions, nominal
    delays c_k), with rational block bases ``bases`` (or None) and the tangencies checked up
    to the first crossing beyond ``limit``; `Refused` names the step that fails."""
    h, multiples = ray(delays)
    if max(multiples) > MAX_MULTIPLE:
        raise Refused(f"the delays are multiples of h = {h} up to {max(multiples)} (at most "
                      f"{MAX_MULTIPLE}): beyond the size budget")
    gens = [fmpq_of(A)] + [fmpq_of(B) for B in Bs]
    factors: dict = {}
    for g in (blocks(gens, bases) if bases else [gens]):
        n = g[0].nrows()
        if n > MAX_STATES or n * max(multiples) > MAX_Z_DEGREE:
            raise Refused(f"a block of {n} states with delay multiples up to {max(multiples)}: "
                          f"beyond the size budget ({MAX_STATES} states, degree {MAX_Z_DEGREE} "
                          "in z)")
        P = char_poly(g[0], g[1:], multiples)
        content, parts = P.factor()
        product = VARS.constant(content)
        for F, e in parts:
            product *= F ** e
            F = _Factor(F).F
            factors[str(F)] = (F, factors.get(str(F), (F, 0))[1] + e)
        if product != P:
            raise Refused("the factorisation of P(s, z) does not check")
    saved = ctx.prec
    try:
        n0, crossings = 0, []
        for F, e in factors.values():
            k, found = analyse(F, e)
            n0, crossings = n0 + k, crossings + found
        c0 = n0
        ctx.prec = PRECISIONS[0]
        for c in crossings:
            zero = c.theta.is_zero()
            if zero:                 # on the axis at r = 0: which side just after
                side = c.direction or _curvature(c.factor, c.s, arb(0))
                if not side:
                    raise Refused("the side of a tangency at r = 0 could not be decided")
                c0 += c.roots * (side > 0)
            if c.direction == 0 and not all(_curvature(c.factor, c.s, r * arb(_fq(h)))
                                            for r in instances(c.omega, c.theta, zero, h, limit)):
                raise Refused("the curvature of a tangency could not be decided")
        return Proof(h, multiples, n0, c0, tuple(crossings))
    finally:
        ctx.prec = saved
