"""A range claim's covering: pieces [a, b] of delay factors, each proven at both of its ends
with one set of decision matrices, found from point solutions widened to where their
matrices still hold.

Why this works. Every criterion that makes range claims is convex in the delay factor r
along every vector (`delaystab.lmi.criterion`; the kernel's range theorem rests on it, e.g.
`delaystab.kernel.multiple_delay`, "The range argument"): the factors at which fixed decision
matrices satisfy the ``delay`` blocks form an interval, and the ``upper`` blocks (positivity,
weaker as r grows) hold below any factor where they hold. So the matrices of a point
solution at c hold on an interval around c. `validity` finds it from the blocks' eigenvalues
in floating point (keeping a fraction `KEEP` of the slack the matrices have at c), and the
piece is then proven like every other one, at its two ends in ball arithmetic
(`delaystab.lmi.search.Certifier.prove`): the floating-point step only proposes.

Cost. A piece costs one point solve (a two-point solve of the same criterion is about twice
as large) and no failed tries when the next point's interval reaches back to the covered
end; `cover` aims the next point from the width of the last interval. On the 6-state,
three-delay network of `benchmarks/several_delays.py` this needs a third of the solves of
searching each piece's largest end (`delaystab.lmi.search.largest` per piece).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .search import Attempt, rational_up, rational

__all__ = ["KEEP", "validity", "widen", "cover"]

#: The fraction of a point solution's slack (its worst eigenvalue at c) kept at the ends of
#: the interval it is widened to: the ball-arithmetic proof there needs a strict margin.
KEEP = 0.1


def _coefficients(program, values):
    """[(block, {power: matrix})]: each block as a polynomial in r with float matrices."""
    X = {}
    for v in program.variables:
        M = np.asarray(values[v.name], dtype=float)
        X[v.name] = 0.5 * (M + M.T) if v.symmetric else M
    out = []
    for block in program.blocks:
        if block.role == "static":
            continue                          # no factor in it: proven once, at c
        parts = {}
        for term in block.terms:
            if term.var is None:
                M = np.asarray(term.left, dtype=float)
            else:
                M = np.asarray(term.left, dtype=float).T @ X[term.var] @ np.asarray(term.right, dtype=float)
                if term.sym:
                    M = M + M.T
            parts[term.power] = parts.get(term.power, 0) + M
        out.append((block, parts))
    return out


def _worst(parts, sense, s: float) -> float:
    """The block's worst eigenvalue at factor s, signed so that < 0 means it holds."""
    c = {0: 1.0, 1: s, 2: s * s, -1: 1.0 / s if s > 0 else 0.0}
    M = sum(c[p] * m for p, m in parts.items())
    e = np.linalg.eigvalsh(0.5 * (M + M.T))
    return float(e[-1]) if sense == "neg" else float(-e[0])


def validity(program, values, c: float, lo: float, hi: float, keep: float = KEEP):
    """(a, b) with lo <= a <= c <= b <= hi: the widest interval around the factor c on which
    the matrices ``values`` keep ``keep`` of their slack at c, by bisection (30 steps a side)
    on the float blocks of ``program``: the ``delay`` blocks at every factor of [a, b], the
    ``upper`` blocks at b. None when they do not hold at c."""
    blocks = _coefficients(program, values)
    delay = [(b.sense, p) for b, p in blocks if b.role == "delay"]
    upper = [(b.sense, p) for b, p in blocks if b.role == "upper"]
    if not delay:
        return None
    d0 = max(_worst(p, s, c) for s, p in delay)
    u0 = max((_worst(p, s, c) for s, p in upper), default=-1.0)
    if d0 >= 0 or u0 >= 0:
        return None

    def holds_at(s, with_upper):
        if max(_worst(p, sense, s) for sense, p in delay) > keep * d0:
            return False
        return not with_upper or max((_worst(p, sense, s) for sense, p in upper),
                                     default=-1.0) <= keep * u0

    def edge(inside, outside, with_upper):
        if holds_at(outside, with_upper):
            return outside
        for _ in range(30):
            mid = 0.5 * (inside + outside)
            if holds_at(mid, with_upper):
                inside = mid
            else:
                outside = mid
        return inside
    return edge(c, lo, False), edge(c, hi, True)


def widen(cert, attempt: Attempt, lo: float, hi: float) -> Attempt | None:
    """The proven point ``attempt`` of the `Certifier` ``cert`` widened to the piece of
    factors in [lo, hi] its matrices hold on (`validity`), proven at both ends (short
    decimals inside the interval); None when there is nothing to widen or the proof fails."""
    c = attempt.points[0]
    span = validity(cert.float_program, attempt.values, float(c), lo, hi)
    if span is None:
        return None
    ends = (min(rational_up(span[0]), c), max(rational(span[1]), c))
    if ends[0] == ends[1]:
        return None
    piece = cert.prove(attempt, ends)
    return piece if piece.verified else None


def cover(cert, start: Fraction, limit: float, stop: float, max_solves: int = 40):
    """Pieces from the covered factor ``start`` towards ``limit`` (above or below it), each
    from one point solve of the `Certifier` ``cert`` whose matrices hold on an interval
    (`validity`) reaching back to the covered end r: the piece is [r, b] (or [a, r] below),
    proven at both ends. The first point is half the way (at most r/4) beyond r; if it
    fails, the next is 4 ``stop`` (relative) beyond r, and when even that fails the
    criterion cannot go further (two solves spent; the covering stops whenever a point that
    close fails). After a piece the next
    point is aimed at 0.8 times its interval's width on the side of r; a point that is not
    proven, or whose interval leaves a gap, halves the aim. Stops at ``limit``, when the aim
    is below ``stop`` times r, or after ``max_solves`` solves.

    Returns (pieces in order from ``start`` outwards, the nearest factor beyond the last
    piece at which a point failed, or None): a piece is proven at its far end too, so no
    piece can pass a failed point."""
    up = limit > float(start)
    bounds = (float(start), limit) if up else (limit, float(start))
    r, out = Fraction(start), []
    d = min(abs(limit - float(start)) / 2, abs(float(start)) / 4)
    failed = None
    for _ in range(max_solves):
        if d < stop * abs(float(r)) or (float(r) >= limit if up else float(r) <= limit):
            break
        c = rational(min(float(r) + d, limit)) if up else rational_up(max(float(r) - d, limit))
        if c == r or (c > r) != up:
            break
        a = cert.attempt([c])
        span = None if not a.verified else validity(cert.float_program, a.values, float(c),
                                                    *bounds)
        if span is None:
            if not a.verified:
                if failed is None or (c < failed if up else c > failed):
                    failed = c
                if d <= 4 * stop * abs(float(r)):
                    break              # the point limit is within 4 stop: nothing to gain
                if not out:
                    d = 4 * stop * abs(float(r))   # none yet: try just beyond the start
                    continue
            d /= 2
            continue
        reach = float(c) - span[0] if up else span[1] - float(c)
        if (span[0] > float(r)) if up else (span[1] < float(r)):
            d = min(d / 2, 0.8 * reach)                     # a gap: aim closer
            continue
        ends = (r, max(rational(span[1]), c)) if up else (min(rational_up(span[0]), c), r)
        piece = cert.prove(a, ends)
        if not piece.verified:
            d /= 2
            continue
        out.append(piece)
        r, d = (ends[1] if up else ends[0]), 0.8 * reach
        if failed is not None and (failed <= r if up else failed >= r):
            failed = None
    return out, failed
