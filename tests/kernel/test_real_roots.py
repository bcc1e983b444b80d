"""The kernel's real root isolation (`delaystab.kernel.real_roots`): every real root in the
interval found once, each alone in its interval, enclosed in a narrow ball; judged against
flint's complete complex root enclosures and against roots known exactly."""

import random
import time
from fractions import Fraction

import pytest
from flint import arb, ctx, fmpz_poly

from delaystab.kernel.real_roots import IsolationError, enclose, isolate


def _real_roots_in(P: fmpz_poly, lo: int, hi: int) -> list:
    """The real roots of P in (lo, hi) from all its complex roots (slow, independent: flint
    gives the real roots an imaginary part exactly 0)."""
    out = []
    for r, m in P.complex_roots():
        assert m == 1
        if r.imag.is_zero() and r.real > lo and r.real < hi:
            out.append(r.real)
        assert r.imag.is_zero() or not (r.real > lo and r.real < hi) or not r.imag.contains(0)
    return sorted(out, key=lambda x: float(x.mid()))


def _check(P, lo, hi):
    intervals = isolate(P, lo, hi)
    truth = _real_roots_in(P, lo, hi)
    assert len(intervals) == len(truth), (P, intervals, truth)
    for (a, b), r in zip(intervals, truth):
        assert lo <= a <= b <= hi
        ball = enclose(P, a, b)
        assert ball.overlaps(r), (a, b, ball, r)
        assert ball.rad() < arb(2) ** (-ctx.prec // 2) * (abs(ball.mid()) + 1)
    assert all(b1 <= a2 for (_, b1), (a2, _) in zip(intervals, intervals[1:]))


@pytest.mark.parametrize("seed", range(12))
def test_random_products_of_known_roots(seed):
    rng = random.Random(seed)
    roots = {Fraction(rng.randint(-199, 199), rng.choice([7, 16, 100, 3])) for _ in range(6)}
    P = fmpz_poly([1])
    for q in roots:
        P *= fmpz_poly([-q.numerator, q.denominator])
    P *= fmpz_poly([rng.randint(1, 9), rng.randint(-3, 3), rng.randint(1, 9)]) ** 1  # complex pair or two reals
    P *= fmpz_poly([rng.randint(-5, 5) or 1, 0, 0, 1])                              # z^3 + c
    if P.gcd(P.derivative()).degree() > 0:
        pytest.skip("not squarefree")
    lo, hi = -30, 30
    if P(lo) == 0 or P(hi) == 0:
        pytest.skip("a root at an end")
    _check(P, lo, hi)


def test_a_root_exactly_at_a_bisection_midpoint_is_found_once():
    P = fmpz_poly([0, -1, 0, 1])          # x^3 - x: roots -1, 0, 1 in (-2, 2); 0 is a midpoint
    intervals = isolate(P, -2, 2)
    assert len(intervals) == 3
    assert (Fraction(0), Fraction(0)) in intervals
    assert enclose(P, Fraction(0), Fraction(0)).is_zero()


def test_close_roots_are_separated():
    eps = Fraction(1, 10 ** 30)
    P = fmpz_poly([-1, 1]) * fmpz_poly([-(1 + eps).numerator, (1 + eps).denominator]) \
        * fmpz_poly([1, 0, 1])
    intervals = isolate(P, -2, 2)
    assert len(intervals) == 2
    (a1, b1), (a2, b2) = intervals
    assert a1 < 1 < b1 <= a2 < 1 + eps < b2 or (a1 <= 1 <= b1 and a2 <= 1 + eps <= b2)


def test_complex_roots_near_the_interval_are_not_counted():
    eps = 10 ** 12                        # roots 1 +- 1e-12 j: near, not real
    P = fmpz_poly([eps ** 2 + 1, -2 * eps ** 2, eps ** 2]) * fmpz_poly([1, 3])   # and -1/3
    intervals = isolate(P, -2, 2)
    assert len(intervals) == 1 and intervals[0][0] <= Fraction(-1, 3) <= intervals[0][1]


def test_what_cannot_be_isolated_is_refused():
    with pytest.raises(IsolationError):
        isolate(fmpz_poly([-1, 1]) ** 2 * fmpz_poly([2, 1]), -3, 3)      # not squarefree
    with pytest.raises(IsolationError):
        isolate(fmpz_poly([-2, 1]), -2, 2)                               # a root at an end
    with pytest.raises(IsolationError):
        enclose(fmpz_poly([1, 0, 1]), Fraction(-1), Fraction(1))         # no sign change


def test_a_high_degree_part_with_huge_coefficients_is_fast():
    """A product of 60 random quadratics and 12 linear factors (degree 132, coefficients of
    hundreds of bits): isolated and enclosed at 256 bits in well under a second."""
    rng = random.Random(3)
    P = fmpz_poly([1])
    for _ in range(60):
        P *= fmpz_poly([rng.randint(1, 10 ** 6), rng.randint(-10 ** 6, 10 ** 6), rng.randint(1, 10 ** 6)])
    for _ in range(12):
        P *= fmpz_poly([rng.randint(-10 ** 6, 10 ** 6), rng.randint(10 ** 5, 10 ** 6)])
    saved, ctx.prec = ctx.prec, 256
    try:
        t0 = time.perf_counter()
        intervals = isolate(P, -2, 2)
        balls = [enclose(P, a, b) for a, b in intervals]
        took = time.perf_counter() - t0
        truth = _real_roots_in(P, -2, 2)
        assert len(balls) == len(truth) and all(b.overlaps(r) for b, r in zip(balls, truth))
    finally:
        ctx.prec = saved
    assert took < 2.0, took
