"""The real roots of an integer polynomial in an interval, isolated exactly and enclosed in
balls: what the crossing-set proof needs of the resultant's unit-circle part.

`isolate` finds disjoint intervals with rational ends, each holding exactly one root, by
Descartes' rule of signs: the number V of sign changes of the coefficients of
(1 + t)^n P(1 / (1 + t)) exceeds the number of roots of P in (0, 1) by an even number >= 0,
so V = 0 proves no root there and V = 1 exactly one; otherwise the interval is halved
(G. E. Collins, A. G. Akritas, "Polynomial real root isolation using Descartes' rule of
signs", SYMSAC 1976). For a squarefree polynomial the halving ends (the two-circle theorem:
an interval whose circles hold no other root has V <= 1; W. Krandick, K. Mehlhorn, J.
Symbolic Comput. 41, 2006). Every step is exact integer arithmetic (python-flint's fmpz_poly:
Taylor shifts and scalings), so the isolation does not depend on a working precision, and
only real roots are sought: the complex roots need not be found (a degree-432 part of a
resultant takes tens of milliseconds here, against 15 s for all its complex roots).

`enclose` narrows an isolating interval to a ball at the working precision: Newton's
iteration kept inside a bracket that the proven signs of P narrow (halving when a step
would leave it), then a ball whose ends have proven opposite signs of P. The root being the
only one in the isolating interval, any sign change inside it encloses that root: nothing
about Newton's convergence needs to be proven.
"""

from __future__ import annotations

from fractions import Fraction

from flint import arb, ctx, fmpq, fmpz_poly

#: at most this many intervals examined by one isolation
MAX_NODES = 20_000

_SHIFT = fmpz_poly([1, 1])


class IsolationError(ValueError):
    """The roots could not be isolated (not squarefree, a root at an end, too many nodes)."""


def _changes(coeffs) -> int:
    signs = [c > 0 for c in coeffs if c != 0]
    return sum(a != b for a, b in zip(signs, signs[1:]))


def _primitive(P: fmpz_poly) -> fmpz_poly:
    c = P.content()
    return P if c == 1 else P // c


def isolate(P: fmpz_poly, lo: int, hi: int) -> list[tuple[Fraction, Fraction]]:
    """[(a, b)]: the real roots of the squarefree integer polynomial P in the open interval
    (lo, hi) (integers, P(lo) P(hi) != 0), increasing, each alone in its (a, b) (a < b, with
    P(a) P(b) < 0), or a = b for a root found exactly (module docstring)."""
    if P.degree() < 1:
        return []
    if P(lo) == 0 or P(hi) == 0:
        raise IsolationError("a root at an end of the interval")
    if P.gcd(P.derivative()).degree() > 0:
        raise IsolationError("the polynomial is not squarefree")
    n = P.degree()
    width = hi - lo
    out, stack, nodes = [], [(_primitive(P(fmpz_poly([lo, width]))), 0, 0)], 0
    while stack:
        Q, c, k = stack.pop()   # roots of Q in (0, 1) = roots of P in lo + width (c + (0, 1)) / 2^k
        nodes += 1
        if nodes > MAX_NODES:
            raise IsolationError(f"more than {MAX_NODES} intervals to isolate the real roots")
        coeffs = Q.coeffs() + [0] * (n + 1 - len(Q.coeffs()))
        v = _changes(fmpz_poly(coeffs[::-1])(_SHIFT).coeffs())
        if v == 0:
            continue
        end = Fraction(lo) + Fraction(width * c, 2 ** k), Fraction(lo) + Fraction(width * (c + 1), 2 ** k)
        if v == 1:
            out.append(end)
            continue
        left = _primitive(fmpz_poly([q * 2 ** (n - i) for i, q in enumerate(coeffs)]))
        right = _primitive(left(_SHIFT))
        if right.coeffs()[0] == 0:              # a root exactly at the midpoint
            mid = (end[0] + end[1]) / 2
            out.append((mid, mid))
        stack += [(left, 2 * c, k + 1), (right, 2 * c + 1, k + 1)]
    return sorted(out)


def enclose(P: fmpz_poly, a: Fraction, b: Fraction) -> arb:
    """A ball of relative radius about 2^-p (p the working precision) of the only root of P
    in [a, b] (an interval of `isolate`), the values of P computed at p plus P's height and
    degree in bits (its coefficients are exact; the cancellation near a root costs up to
    that many bits)."""
    if a == b:
        return arb(fmpq(a.numerator, a.denominator))
    left = P(fmpq(a.numerator, a.denominator)) > 0
    if left == (P(fmpq(b.numerator, b.denominator)) > 0):
        raise IsolationError("no sign change across an isolating interval")
    saved = ctx.prec
    try:
        goal = arb(2) ** (8 - saved)
        ctx.prec = saved + P.height_bits() + 2 * P.degree()
        return _narrowed(P, a, b, left, goal)
    finally:
        ctx.prec = saved


def _narrowed(P: fmpz_poly, a: Fraction, b: Fraction, left: bool, goal: arb) -> arb:
    """Newton's iteration kept inside a bracket (lo, hi) of the root, which each proven sign
    of P narrows (halving when a step would leave it); then each end of the bracket moved to
    within ``goal`` of the last iterate where the sign of P there proves it."""
    dP = P.derivative()
    lo, hi = (arb(fmpq(v.numerator, v.denominator)) for v in (a, b))
    x = ((lo + hi) / 2).mid()
    for _ in range(ctx.prec):
        value = P(x)
        if value.contains(0):
            break
        if (value > 0) == left:
            lo = x
        else:
            hi = x
        if hi - lo < goal * (abs(x) + 1):
            break
        slope = dP(x)
        y = None if slope.contains(0) else (x - value / slope).mid()
        if y is None or not (y > lo and y < hi):
            y = ((lo + hi) / 2).mid()
        elif abs(y - x) < goal * (abs(x) + 1) / 16:
            x = y
            break
        x = y
    delta = goal * (abs(x) + 1) / 4
    below, above = (x - delta).mid(), (x + delta).mid()
    if below > lo and _sign(P(below)) == (1 if left else -1):
        lo = below
    if above < hi and _sign(P(above)) == (-1 if left else 1):
        hi = above
    return lo.union(hi)


def _sign(v: arb) -> int:
    return 1 if v > 0 else -1 if v < 0 else 0
