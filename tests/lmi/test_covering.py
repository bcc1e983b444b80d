"""A range's covering (`delaystab.lmi.covering`): point solutions widened to pieces, the
pieces contiguous, inside the exact window, each proven at both ends by the kernel."""

from fractions import Fraction

import numpy as np
import pytest

from delaystab import LinearDDE
from delaystab.crossings import stability_intervals
from delaystab.kernel import check
from delaystab.lmi.certificate import Certificate, Piece, builder
from delaystab.lmi.covering import _coefficients, _worst, cover, validity, widen
from delaystab.lmi.search import Certifier, rational_up, rational
from delaystab.lmi.system import cert_system


def _scalar():
    # x' = -2 x + x(t - h) - 2 x(t - 2h): exact margin h = 3 pi / 2 (the delay factor r is h)
    return LinearDDE.from_matrices(np.array([[-2.0]]), [(np.array([[1.0]]), 1.0),
                                                         (np.array([[-2.0]]), 2.0)])


def _g4():
    # Peet's Example D: delays tau/2 and tau, stable for tau in (0.2025, 1.3723) only
    return LinearDDE.from_matrices(np.array([[0.0, 1.0], [-1.0, 0.1]]),
                                   [(np.array([[0.0, 0.0], [-1.0, 0.0]]), 0.5),
                                    (np.array([[0.0, 0.0], [1.0, 0.0]]), 1.0)])


def _point(system, order=1):
    return Certifier(system, builder("coupled-bessel-legendre"), 1, "clarabel", {"order": order})


def test_validity_is_an_interval_around_the_point_where_the_blocks_hold():
    system = cert_system(_g4())
    cert = _point(system)
    c = Fraction(1)
    a = cert.attempt([c])
    assert a.verified
    lo, hi = validity(cert.float_program, a.values, 1.0, 0.21, 1.37)
    assert 0.21 <= lo < 1.0 < hi <= 1.37
    blocks = [(b, p) for b, p in _coefficients(cert.float_program, a.values) if b.role == "delay"]
    for s in np.linspace(lo, hi, 9):
        assert all(_worst(p, b.sense, s) < 0 for b, p in blocks)
    # just outside (where the bounds do not stop it) the kept slack is lost
    outside = [s for s in (lo * 0.97, hi * 1.03) if 0.21 < s < 1.37]
    assert outside
    w0 = max(_worst(p, b.sense, 1.0) for b, p in blocks)
    for s in outside:
        assert max(_worst(p, b.sense, s) for b, p in blocks) > 0.1 * w0 - 1e-15


def test_widen_gives_a_piece_proven_at_both_ends():
    system = cert_system(_g4())
    cert = _point(system)
    a = cert.attempt([Fraction(1)])
    piece = widen(cert, a, 0.21, 1.37)
    assert piece is not None and piece.verified
    p, q = piece.points
    assert p < 1 < q
    c = Certificate(system, "coupled-bessel-legendre", 1, "range", (p, q),
                    (Piece(piece.points, piece.values, piece.margin, piece.solver),), True)
    assert check(c.to_json()).proven


@pytest.mark.parametrize("dde, start, limit", [
    (_scalar, Fraction(1, 2), 3 * np.pi / 4),                  # upwards, to half the margin
    (_g4, Fraction(1), 0.2024524 * (1 + 1e-9)),                # downwards to the window's end
])
def test_cover_is_contiguous_inside_the_window_and_proven(dde, start, limit):
    d = dde()
    system = cert_system(d)
    exact = stability_intervals(d, check=False)
    window = exact.intervals[0] if exact.intervals[0][0] == 0 else exact.intervals[0]
    cert = _point(system)
    pieces, failed = cover(cert, start, limit, 2.5e-4)
    assert pieces and all(p.verified and len(p.points) == 2 for p in pieces)
    up = limit > start
    ordered = pieces if up else pieces[::-1]
    assert (ordered[0].points[0] == start) if up else (ordered[-1].points[1] == start)
    for p, q in zip(ordered, ordered[1:]):
        assert p.points[1] == q.points[0]                        # contiguous
    lo, hi = ordered[0].points[0], ordered[-1].points[1]
    assert window[0] < lo and (window[1] is None or hi < window[1])
    # every piece is a claim the kernel proves
    c = Certificate(system, "coupled-bessel-legendre", 1, "range", (lo, hi),
                    tuple(Piece(p.points, p.values, p.margin, p.solver) for p in ordered), True)
    assert check(c.to_json()).proven
    # the covering gets well beyond its start; a failed point lies beyond its end
    assert abs(float(hi if up else lo) - float(start)) > 0.3 * abs(limit - float(start))
    if failed is not None:
        assert failed > hi if up else failed < lo
        assert not cert.attempt([failed]).verified


def test_cover_stops_at_once_where_the_criterion_cannot_go_further():
    """At a point certificate's own limit the first try and the one 4 stop beyond it fail,
    and the covering stops after those two solves (not a series of halvings)."""
    system = cert_system(_scalar())
    cert = _point(system)
    from delaystab.lmi.search import largest
    top = 3 * np.pi / 2 * (1 - 1e-9)
    best = largest(lambda r: cert.attempt([rational(r)]), top, rtol=1e-5, open_top=True)
    assert best.points[0] < 0.9 * top                 # order 1 stops well short of exact
    solves = cert.solves
    pieces, failed = cover(cert, best.points[0], top, 2.5e-4)
    assert pieces == [] and failed is not None and cert.solves - solves == 2


def test_round_up_is_above_and_short():
    for x in (0.123456789123, 2.5e-3, 0.99999999999, 7.0, 3.3333333333333335):
        q = rational_up(x)
        assert q >= Fraction(x) and q - Fraction(x) <= Fraction(x) * Fraction(1, 10 ** 7)
        assert rational(x) <= Fraction(x)
