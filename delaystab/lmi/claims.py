"""The searches behind the rows of ``delaystab certify``, one per kind of claim
(`delaystab.lmi.result.ClaimKind`): a range or a point inside one exact stability window
(`search_window`, with the lowest point of a window away from 0), every time-varying delay
(`time_varying_rows`), decay rates (`best_decay`, `decay_delay`), an L2-gain bound
(`l2_gain`), every constant delay (`delay_independent_row`) and the explicit consensus
certificate (`explicit_consensus`). Every solve goes through `search.Certifier`; every
certified number is checked against the exact analysis (a certificate beyond it raises
`CertificationError`). (About 400 lines: one search per kind of claim, each short; the
range/point search in a window, `search_window`, is a third of it.)
"""

from __future__ import annotations

import time
from dataclasses import replace
from fractions import Fraction

import numpy as np

from ..errors import CertificationError
from .certificate import Certificate, Piece, builder
from .result import ClaimKind, Row, home_window, sound_intervals
from .covering import cover, widen
from .search import (Attempt, Certifier, rational_up, approach, check_sound, float_down, fmt_down, fmt_exact,
                     fmt_up, largest, rational)
from .system import CertSystem, to_fraction

__all__ = ["search_window", "time_varying_rows", "rate_bound", "l2_gain", "best_decay",
           "decay_delay", "delay_independent_row", "explicit_consensus", "exact_rate", "linear"]

#: A range's covering by pieces stops when a piece of this length relative to its end fails
#: (`delaystab.lmi.covering.cover`).
PIECE_STOP = 2.5e-4
#: Relative tolerance of the decay-rate searches (each attempt compiles a new problem).
DECAY_RTOL = 1e-3
#: The note of a point row that proves the smallest point-certified delay of its window.
LOWEST = "lowest delay with a point certificate: "
#: The note of a search stopped by the cap tau_max (`Row.capped`).
CAPPED_NOTE = "reached the search cap tau_max (the exact margin is infinite)"


def explicit_consensus(source) -> Row | None:
    """The explicit LaSalle certificate of a cross-coupled network with a consensus mode
    (`delaystab.lmi.consensus`), or None when it does not apply."""
    from ..exact_model import model_of
    from . import consensus
    spec = getattr(source, "spec", None)
    if getattr(spec, "scheme", None) != "cross-coupled" or not source.consensus_dimension:
        return None
    t0 = time.perf_counter()
    A, Bs, Ds = consensus.explicit_matrices(spec, source)
    checks = consensus.check(A, Bs, Ds)
    if not all(ok for _, ok in checks):
        return Row("consensus-explicit", None, ClaimKind.DELAY_INDEPENDENT, None,
                   time.perf_counter() - t0, 0, "the explicit certificate failed: " +
                   "; ".join(w for w, ok in checks if not ok))
    delays = [to_fraction(t.delay.max) for t in source.terms]
    full = CertSystem(source.name, A, tuple(Bs), tuple(delays), "lasalle", A.shape[0],
                      source.consensus_dimension, model=model_of(source))
    cert = Certificate(full, "consensus-explicit", None, "delay-independent",
                       (Fraction(0), Fraction(1)), (), True, "none (explicit)",
                       time.perf_counter() - t0, 0,
                       extra={"explicit": consensus.to_json(A, Bs, Ds, delays)})
    return Row("consensus-explicit", None, ClaimKind.DELAY_INDEPENDENT, cert,
               time.perf_counter() - t0, 0,
               "exact: P = I, Q_k = D_k, Krasovskii-LaSalle (no solver)")


def time_varying_rows(system, rate, exact, cap, solver, rtol, file_tv) -> list[Row]:
    """The time-varying criteria: the largest h with 0 <= tau(t) <= h certified (for the
    given rate bound, or an unknown rate)."""
    if len(system.delays) != 1:
        return [Row("tv-wirtinger", None, ClaimKind.TIME_VARYING, None, 0.0, 0,
                    "time-varying criteria are implemented for one delay only")]
    if file_tv is not None and file_tv[0] > 0:
        return [Row("tv-wirtinger", None, ClaimKind.TIME_VARYING, None, 0.0, 0,
                    f"the file's delay has a lower bound {float(file_tv[0]):g} s > 0; the time-varying "
                    "criteria implemented cover 0 <= tau(t) <= h")]
    methods = ["tv-jensen", "tv-wirtinger"] + (["tv-wirtinger-split"] if rate is not None else [])
    rows = []
    sound = sound_intervals(exact)
    home = sound[0] if sound and sound[0][0] == 0 else None
    for method in methods:
        t0 = time.perf_counter()
        if home is None:
            rows.append(Row(method, None, ClaimKind.TIME_VARYING, None, 0.0, 0,
                            "unstable without delay: no time-varying certificate from 0", rate=rate))
            continue
        top = cap if home[1] is None else home[1] * (1 - 1e-9)
        cert = Certifier(system, builder(method), 1, solver, {"rate": rate})
        best = largest(lambda r: cert.attempt([rational(r)]), top, rtol=rtol,
                       open_top=home[1] is not None)
        if best is None:
            rows.append(Row(method, None, ClaimKind.TIME_VARYING, None, time.perf_counter() - t0,
                            cert.solves, "not certified", rate=rate))
            continue
        r = best.points[0]
        check_sound(method, 0.0, float(r), sound)      # it covers every constant delay too
        c = Certificate(system, method, None, "time-varying", (Fraction(0), r),
                        (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                        time.perf_counter() - t0, cert.solves, extra={"rate": rate})
        note = ("rate bound |tau'| <= " if method == "tv-wirtinger-split" else "rate bound tau' <= ") + \
            (fmt_exact(Fraction(rate)) if rate is not None else "none (any rate)")
        rows.append(Row(method, None, ClaimKind.TIME_VARYING, c, time.perf_counter() - t0, cert.solves,
                        note, rate=rate))
    return rows


def rate_bound(rate, file_tv):
    """The rate bound of the time-varying criteria, exact (a Fraction string or None for any
    rate), whether their certificates apply to the file's delay, and the label when not.

    ``rate``: "file" (the file's bound, exactly; unknown if it gives none), None (any rate:
    covers every delay), or a number (an override: a float is taken at its exact binary
    value, a str or Fraction exactly). An override applies to the file's delay only when it
    is at or above the file's declared bound (a more conservative certificate); below it, or
    when the file declares no rate bound (unknown, or a constant delay), it is an assumption
    the file does not make."""
    file_rate = None if file_tv is None else file_tv[2]
    if rate == "file":
        return (None if file_rate is None else str(Fraction(file_rate))), True, None
    if rate is None:
        return None, True, None
    mu = to_fraction(rate)
    if mu < 0:
        raise CertificationError(f"a rate bound cannot be negative, got {rate}")
    given = f"under the assumption |tau'| <= {fmt_down(mu, 12)} given by --rate"
    if file_tv is None:
        return str(mu), False, (f"{given}; the file's delay is constant and declares no rate "
                                "bound: not a certificate of the file's delay")
    if file_rate is None:
        return str(mu), False, (f"{given}, not the file's bound (the file's rate is unknown): "
                                "not a certificate of the file's delay")
    if mu < file_rate:
        return str(mu), False, (f"{given}, below the file's bound |tau'| <= "
                                f"{fmt_exact(file_rate)}: not a certificate of the file's delay")
    return str(mu), True, None


def l2_gain(system, method, order, solver) -> Row:
    """A certified bound gamma on the L2 gain from d to the state (or the disagreement) at the
    nominal delays, beside the exact peak gain of `delaystab.frequency.peak_gain`: the
    criterion's ``l2`` program, its gain g = gamma^2 minimised (`Certifier`'s ``gain``
    objective)."""
    from ..frequency import peak_gain
    t0 = time.perf_counter()
    params = {"l2": True} | ({} if order is None else {"order": order})
    used = "clarabel" if solver == "auto" else solver        # a gain needs accuracy
    cert = Certifier(system, builder(method), 1, used, params, objective="gain")
    a = cert.attempt([Fraction(1)])
    exact = peak_gain(linear(system)).value
    if not a.verified:
        why = ("the proof failed" if a.failed else f"solver: {a.status}")
        return Row(method, order, ClaimKind.L2_GAIN, None, time.perf_counter() - t0, cert.solves,
                   f"no L2-gain bound certified ({why})")
    gamma = float(np.sqrt(a.values["g"][0, 0])) * (1 + 1e-15)
    if gamma < exact * (1 - 1e-6):
        raise CertificationError(f"soundness violation: L2 gain bound {gamma} below the exact "
                                 f"peak gain {exact}; a bug in {method}")
    c = Certificate(system, method, order, "point", (Fraction(1), Fraction(1)),
                    (Piece(a.points, a.values, None, a.solver),), True, a.solver,
                    time.perf_counter() - t0, cert.solves,
                    extra={"l2": True, "gamma": gamma, "exact_gain": exact})
    out = "disagreement" if system.reduction == "disagreement" else "state"
    return Row(method, order, ClaimKind.L2_GAIN, c, time.perf_counter() - t0, cert.solves,
               f"L2 gain from d to the {out} <= {fmt_up(Fraction(gamma))} (rounded up; exact "
               f"peak gain {exact:.8g})")


def _of(system: CertSystem) -> str:
    return " of the disagreement" if system.reduction == "disagreement" else ""


def exact_rate(system: CertSystem, factor) -> float:
    """The exact decay rate -(spectral abscissa) at the delays factor * c_k."""
    from ..spectrum import rightmost_roots
    return -rightmost_roots(linear(system), k=1,
                            taus=[float(factor) * float(c) for c in system.delays]).spectral_abscissa


def _decay_certificate(system, method, order, alpha, factor, solver):
    params = {} if order is None else {"order": order}
    view = replace(system, decay=(Fraction(alpha), Fraction(factor)))
    cert = Certifier(view, builder(method), 1, solver, params)
    return cert, cert.attempt([Fraction(factor)])


def best_decay(system, method, order, solver, rtol) -> Row:
    """The largest decay rate certified at the nominal delays (factor 1)."""
    t0 = time.perf_counter()
    rate = exact_rate(system, Fraction(1))
    solves = [0]
    kept = {}

    def at(alpha):
        cert, a = _decay_certificate(system, method, order, rational(alpha), Fraction(1), solver)
        solves[0] += 1
        kept[id(a)] = cert.system
        return a
    if rate <= 0:
        return Row(method, order, ClaimKind.DECAY_RATE, None, 0.0, 0, "no decay rate: not stable at the nominal delay")
    best = largest(at, rate * (1 - 1e-9), rtol=max(rtol, DECAY_RTOL), open_top=True)
    if best is None:
        return Row(method, order, ClaimKind.DECAY_RATE, None, time.perf_counter() - t0, solves[0],
                   "no decay rate certified at the nominal delay")
    view = kept[id(best)]
    alpha = float_down(view.decay[0])         # never above the certified rate
    if alpha > rate:
        raise CertificationError(f"soundness violation: decay rate {alpha} certified above the "
                                 f"exact rate {rate}; a bug in {method}")
    c = Certificate(view, method, order, "point", (Fraction(1), Fraction(1)),
                    (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                    time.perf_counter() - t0, solves[0])
    return Row(method, order, ClaimKind.DECAY_RATE, c, time.perf_counter() - t0, solves[0],
               f"best certified decay rate{_of(system)} at the nominal delay: "
               f"{fmt_down(view.decay[0], 6)} 1/s "
               f"(exact {rate:.6g} 1/s)", decay=alpha)


def decay_delay(system, method, order, alpha, cap, solver, rtol) -> Row:
    """The largest delay with a point certificate of decay rate alpha."""
    t0 = time.perf_counter()
    solves = [0]
    kept = {}

    def at(r):
        cert, a = _decay_certificate(system, method, order, alpha, rational(r), solver)
        solves[0] += 1
        kept[id(a)] = cert.system
        return a
    best = largest(at, cap, rtol=max(rtol, DECAY_RTOL))
    if best is None:
        return Row(method, order, ClaimKind.DECAY, None, time.perf_counter() - t0, solves[0],
                   f"decay rate {alpha:g} 1/s certified at no delay", decay=alpha)
    r = best.points[0]
    rate = exact_rate(system, r)
    if rate < alpha:
        raise CertificationError(f"soundness violation: decay {alpha} certified at factor {r} "
                                 f"where the exact rate is {rate}; a bug in {method}")
    view = kept[id(best)]
    c = Certificate(view, method, order, "point", (r, r), (Piece(best.points, best.values,
                                                                   best.margin, best.solver),),
                    True, solver, time.perf_counter() - t0, solves[0])
    return Row(method, order, ClaimKind.DECAY, c, time.perf_counter() - t0, solves[0],
               f"largest delay with a certified decay rate{_of(system)} "
               f"{fmt_down(Fraction(alpha))} 1/s (exact rate there "
               f"{rate:.6g} 1/s)", decay=alpha)


def linear(system: CertSystem):
    from ..dde import LinearDDE
    return LinearDDE.from_matrices(system.A_float, list(zip(system.Bs_float,
                                                            [float(c) for c in system.delays])))


def delay_independent_row(system, solver) -> Row:
    t0 = time.perf_counter()
    cert = Certifier(system, builder("delay-independent"), 1, solver)
    a = cert.attempt([Fraction(1)])
    c = None
    if a.verified:
        c = Certificate(system, "delay-independent", None, "delay-independent",
                        (Fraction(0), Fraction(1)), (Piece(a.points, a.values, a.margin, a.solver),), True,
                        solver, time.perf_counter() - t0, cert.solves)
    return Row("delay-independent", None, ClaimKind.DELAY_INDEPENDENT, c, time.perf_counter() - t0,
               cert.solves, "" if c else "not certified")


def _last_piece(cert, end: Fraction, limit: float, failed, rtol: float) -> list:
    """The largest piece from the covering's ``end`` towards ``limit`` (above or below it)
    of one two-point solve each try (`largest`): near a criterion's limit a point solution
    has little slack to widen, while a piece solved for at both its ends still gets
    further. Not beyond ``failed`` (a factor where a point failed: a piece there would prove
    that point too). [] if none."""
    up = limit > float(end)
    if failed is not None:
        limit = float(failed)
    if end <= 0 or abs(limit - float(end)) <= rtol * float(end):
        return []
    if up:
        best = largest(lambda r: cert.attempt([end, rational(r)]), limit, lo=float(end),
                       rtol=rtol, open_top=failed is not None)
    else:
        span = float(end) - limit
        best = largest(lambda d: cert.attempt([rational_up(float(end) - d), end]), span,
                       rtol=rtol, open_top=failed is not None)
    ok = best is not None and (best.points[-1] > end if up else best.points[0] < end)
    return [best] if ok else []


def _seed(attempt_at, lo: float, top: float):
    """A certified factor inside the window (lo, top): the nominal delay first when it is
    inside, then points spread over the window (a window away from 0 has no certified end
    to start a search from). Returns (factor, attempt) or None."""
    fractions = (0.5, 0.75, 0.25, 0.9, 0.1, 0.6, 0.4)
    tries = ([1.0] if lo < 1.0 < top else []) + [lo + f * (top - lo) for f in fractions]
    for r in tries:
        a = attempt_at(r)
        if a.verified:
            return r, a
    return None


def search_window(system, method, order, kind, exact, cap, solver, rtol, window=None,
                  inside=None):
    """The best certificate of one criterion and kind inside one exact stability window of
    ray factors (default: the nominal delay's, `home_window`). ``kind``: ``range`` or
    ``point``. For a point in a window away from 0, returns (the point row, the row of the
    lowest point certificate) when that lower point is proven too. ``inside``: the factors
    (a, b) of a range this criterion already certified in the window: a point search starts
    from them (every point of the range is certified), upwards from b and down from a."""
    claim = ClaimKind(kind)
    t0 = time.perf_counter()
    params = {} if order is None else {"order": order}
    build = builder(method)
    sound = sound_intervals(exact)
    home = window if window is not None else home_window(exact)
    if home is None:
        return Row(method, order, claim, None, time.perf_counter() - t0, 0,
                   "unstable for every delay examined: nothing to certify")
    lo_bound, hi_bound = home
    c_max = float(system.tau_max)
    shown = (lo_bound * c_max, None if hi_bound is None else hi_bound * c_max)

    def row(*args, claim=claim, **kw):
        return Row(method, order, claim, *args, window=shown, **kw)
    top = cap if hi_bound is None else hi_bound
    label = f"{method}{'' if order is None else f' N={order}'}"
    if kind == "point":
        cert = Certifier(system, build, 1, solver, params)

        def at(r):
            return cert.attempt([rational(r)])
        top_r = top * (1 - 1e-9) if hi_bound is not None else top
        if inside is not None:
            best = largest(at, top_r, lo=float(inside[1]), rtol=rtol,
                           open_top=hi_bound is not None)
        elif lo_bound == 0:
            best = largest(at, top_r, rtol=rtol, open_top=hi_bound is not None)
        else:
            # a window away from 0: search upwards from a certified point inside it (the
            # search from the top down would leave the window)
            seed = _seed(at, lo_bound, top)
            best = None if seed is None else largest(at, top_r, lo=seed[0], rtol=rtol,
                                                     open_top=hi_bound is not None)
        if best is None:
            return row(None, time.perf_counter() - t0, cert.solves, "not certified")
        r = best.points[0]
        check_sound(label, float(r), float(r), sound)
        lowest = None
        if lo_bound > 0:
            # unstable without delay: the smallest delay with a point certificate too, kept
            # as a certificate of its own (the note is backed by it, and --out writes it)
            from_r = float(r) if inside is None else min(float(r), float(inside[0]))
            low = approach(lambda x: cert.attempt([rational(x, down=False)]), from_r,
                           lo_bound, rtol)
            if low is not None and low.points[0] < r:
                p = low.points[0]
                check_sound(label, float(p), float(p), sound)
                lc = Certificate(system, method, order, "point", (p, p),
                                 (Piece(low.points, low.values, low.margin, low.solver),), True,
                                 solver, 0.0, 0)
                low_s = fmt_exact(p * system.tau_max)
                lowest = row(lc, 0.0, 0, f"{LOWEST}{low_s} s (its own point certificate)",
                             claim=ClaimKind.LOWEST_POINT, lowest=low_s)
        c = Certificate(system, method, order, "point", (r, r),
                        (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                        time.perf_counter() - t0, cert.solves)
        capped = hi_bound is None and float(r) >= top * (1 - 1e-6)
        found = row(c, time.perf_counter() - t0, cert.solves, CAPPED_NOTE if capped else "",
                    capped=capped)
        return found if lowest is None else (found, lowest)
    # range: pieces [r_0, r_1], [r_1, r_2], ... each proven at both ends; a window from 0
    # starts with the largest piece [0, r_1], one away from 0 with a point certificate inside
    # it (the nominal delay first) widened to a piece; point solutions widened to pieces
    # (`delaystab.lmi.covering`) extend it to the window's ends
    cert = Certifier(system, build, 2, solver, params)
    point = Certifier(system, build, 1, solver, params)
    limit = top * (1 - 1e-9) if hi_bound is not None else top
    low = lo_bound * (1 + 1e-9)
    pieces: list[Attempt] = []
    covered = None                           # the factors (a, b) covered so far
    if lo_bound == 0:
        best = largest(lambda r: cert.attempt([Fraction(0), rational(r)]), limit, rtol=rtol,
                       open_top=hi_bound is not None)
        if best is not None:
            pieces, covered = [best], best.points
    else:
        upper = top if hi_bound is not None else min(top, 2 * lo_bound + 1)
        seed = _seed(lambda r: point.attempt([rational(r)]), lo_bound, upper)
        if seed is not None:
            grown = widen(point, seed[1], low, limit)
            pieces = [] if grown is None else [grown]
            covered = seed[1].points * 2 if grown is None else grown.points
    if covered is not None:
        a, b = covered
        up, failed = cover(point, b, limit, PIECE_STOP)
        pieces += up
        pieces += _last_piece(cert, pieces[-1].points[-1] if pieces else b, limit, failed, rtol)
        if lo_bound > 0:
            down, failed = cover(point, a, low, PIECE_STOP)
            down = down[::-1]
            end = down[0].points[0] if down else (pieces[0].points[0] if pieces else a)
            pieces = _last_piece(cert, end, low, failed, rtol) + down + pieces
    solves = cert.solves + point.solves
    pieces = [Piece(p.points, p.values, p.margin, p.solver) for p in pieces]
    if not pieces:
        return row(None, time.perf_counter() - t0, solves, "not certified")
    factors = (pieces[0].points[0], pieces[-1].points[-1])
    check_sound(label, float(factors[0]), float(factors[1]), sound)
    c = Certificate(system, method, order, "range", factors, tuple(pieces), True, solver,
                    time.perf_counter() - t0, solves)
    capped = hi_bound is None and float(factors[1]) >= top * (1 - 1e-6)
    return row(c, time.perf_counter() - t0, solves, CAPPED_NOTE if capped else "",
               capped=capped)
