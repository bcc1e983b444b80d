"""The searches behind the rows of ``delaystab certify``, one per kind of claim
(`delaystab.lmi.result.ClaimKind`): a range or a point inside one exact stability window
(`search_window`, with the lowest point of a window away from 0), every time-varying delay
(`time_varying_rows`), decay rates (`best_decay`, `decay_delay`), an L2-gain bound
(`l2_gain`), every constant delay (`delay_independent_row`) and the explicit consensus
certificate (`explicit_consensus`). Every solve goes through `search.Certifier`; every
certified number is checked against the exact analysis (a certificate beyond it raises
`CertificationError`). Size: about 510 lines: one search per kind of claim, each short; the
range/point search in a window, `search_window`, is a third of it; the certificates of a
system solved block by block are proven whole once a search settles, `_confirmed`.
"""

from __future__ import annotations

import time
from dataclasses import replace
from fractions import Fraction

import numpy as np

from ..errors import CertificationError, SpecError
from ..kernel import CRITERIA, EXPLICIT, criteria_for
from .certificate import Certificate, Piece, builder
from .result import ClaimKind, Row, home_window, sound_intervals
from .blocks import Rebuilt, certifier
from .covering import cover
from .hierarchy import embed, order_of
from .report_text import CAPPED_NOTE
from .rounding import float_down, fmt_down, fmt_exact, fmt_up, rational, rational_up
from .search import Attempt, Certifier, check_sound, largest
from .system import CertSystem, to_fraction

__all__ = ["search_window", "time_varying_rows", "rate_bound", "l2_gain", "io_gain", "best_decay",
           "decay_delay", "delay_independent_row", "explicit_consensus", "exact_rate", "linear"]

#: Relative tolerance of the decay-rate searches (each attempt compiles a new problem).
DECAY_RTOL = 1e-3
#: The note of a point row that proves the smallest point-certified delay of its window.
LOWEST = "lowest delay with a point certificate: "


def explicit_consensus(source) -> Row | None:
    """The explicit LaSalle certificate of a cross-coupled network (`delaystab.lmi.consensus`):
    convergence to the consensus subspace, or asymptotic stability when that subspace is {0}
    (a pinned network); None when it does not apply."""
    from ..model.exact_model import model_of
    from . import consensus
    spec = getattr(source, "spec", None)
    if getattr(spec, "scheme", None) != "cross-coupled":
        return None
    t0 = time.perf_counter()
    A, Bs, Ds = consensus.explicit_matrices(spec, source)
    checks = consensus.check(A, Bs, Ds)
    if not all(ok for _, ok in checks):
        return Row(EXPLICIT, None, ClaimKind.DELAY_INDEPENDENT, None,
                   time.perf_counter() - t0, 0, "the explicit certificate failed: " +
                   "; ".join(w for w, ok in checks if not ok))
    delays = [to_fraction(t.delay.max) for t in source.terms]
    full = CertSystem(source.name, A, tuple(Bs), tuple(delays), "lasalle", A.shape[0],
                      source.consensus_dimension, model=model_of(source))
    cert = Certificate(full, EXPLICIT, None, "delay-independent",
                       (Fraction(0), Fraction(1)), (), True, "none (explicit)",
                       time.perf_counter() - t0, 0,
                       extra={"explicit": consensus.to_json(A, Bs, Ds, delays)})
    return Row(EXPLICIT, None, ClaimKind.DELAY_INDEPENDENT, cert,
               time.perf_counter() - t0, 0,
               "exact: P = I, Q_k = D_k, Krasovskii-LaSalle (no solver)")


def time_varying_rows(system, rate, exact, cap, solver, rtol, file_tv) -> list[Row]:
    """The time-varying criteria: the largest h with 0 <= tau(t) <= h certified (for the
    given rate bound, or an unknown rate).

    A file's delay with a positive lower bound, tau(t) in [min, max], is certified by the
    same [0, h] criteria: their theorem, every tau(t) in [0, h], contains [min, max] once
    h >= max (the verdict's covering); each row's note says so, and that interval criteria
    with a positive lower bound (not implemented) could be tighter."""
    if len(system.delays) != 1:
        return [Row("tv-wirtinger", None, ClaimKind.TIME_VARYING, None, 0.0, 0,
                    "time-varying criteria are implemented for one delay only")]
    rows = _time_varying_rows(system, rate, exact, cap, solver, rtol)
    if file_tv is None or not file_tv[0] > 0:
        return rows
    lo, hi = (fmt_exact(Fraction(x)) for x in file_tv[:2])
    scope = (f"the file's tau(t) in [{lo}, {hi}] s lies in [0, h] when h >= {hi} s: a [0, h] "
             "certificate covers it (interval criteria with a positive lower bound, not "
             "implemented, could be tighter)")
    return [replace(r, note=f"{r.note}; {scope}" if r.note else scope) for r in rows]


def _time_varying_rows(system, rate, exact, cap, solver, rtol) -> list[Row]:
    methods = [c.name for c in criteria_for("time-varying")
               if rate is not None or not c.rate_required]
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
        cert = certifier(system, builder(method), 1, solver, {"rate": rate})
        best = cert.confirm(largest(lambda r: cert.attempt([rational(r)]), top, rtol=rtol,
                                    open_top=home[1] is not None))
        if best is None or not best.verified:
            rows.append(Row(method, None, ClaimKind.TIME_VARYING, None, time.perf_counter() - t0,
                            cert.solves, _not_certified(best), rate=rate))
            continue
        r = best.points[0]
        check_sound(method, 0.0, float(r), sound)      # it covers every constant delay too
        c = Certificate(system, method, None, "time-varying", (Fraction(0), r),
                        (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                        time.perf_counter() - t0, cert.solves, extra={"rate": rate})
        two_sided = CRITERIA[method].rate == "two-sided"
        note = ("rate bound |tau'| <= " if two_sided else "rate bound tau' <= ") + \
            (fmt_exact(Fraction(rate)) if rate is not None else "none (any rate)")
        capped = home[1] is None and float(r) >= top * (1 - 1e-6)
        rows.append(Row(method, None, ClaimKind.TIME_VARYING, c, time.perf_counter() - t0, cert.solves,
                        f"{note}; {CAPPED_NOTE}" if capped else note, rate=rate, capped=capped))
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
        raise SpecError(f"a rate bound cannot be negative, got {rate}", key="--rate")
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


def l2_gain(system, method, order, solver, exact: float | None = None,
            stability=None) -> Row:
    """A certified bound gamma on the L2 gain from d to the state (or the disagreement) at the
    nominal delays, beside the exact peak gain of `delaystab.exact_analysis.frequency.peak_gain`: the
    criterion's ``l2`` program, its gain g = gamma^2 minimised (`Certifier`'s ``gain``
    objective). A system whose input is the reference (``cert_system(dde, reference=True)``)
    bounds the tracking gain from q_d. ``exact``: the exact gain of the same input and
    output (default `io_gain`)."""
    t0 = time.perf_counter()
    reference = isinstance(system.io[0], tuple)
    params = {"l2": True} | ({} if order is None else {"order": order})
    used = "clarabel" if solver == "auto" else solver        # a gain needs accuracy
    cert = Certifier(system, builder(method), 1, used, params, objective="gain")
    a = cert.attempt([Fraction(1)])
    if exact is None:
        exact = io_gain(system, stability)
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
    source = "the reference q_d" if reference else "d"
    return Row(method, order, ClaimKind.L2_GAIN, c, time.perf_counter() - t0, cert.solves,
               f"L2 gain from {source} to the {out} <= {fmt_up(Fraction(gamma))} (rounded up; "
               f"exact peak gain {exact:.8g})")


def _of(system: CertSystem) -> str:
    return " of the disagreement" if system.reduction == "disagreement" else ""


def exact_rate(system: CertSystem, factor) -> float:
    """The exact decay rate -(spectral abscissa) at the delays factor * c_k."""
    from ..exact_analysis.spectrum import rightmost_roots
    return -rightmost_roots(linear(system), k=1,
                            taus=[float(factor) * float(c) for c in system.delays]).spectral_abscissa


def _settled(kept: dict, best):
    """(the decay view, the attempt confirmed for the whole system) of the search's best
    attempt, found by the certifier ``kept[id(attempt)]`` that made it; (None, None) when
    nothing was certified."""
    if best is None:
        return None, None
    cert = kept[id(best)]
    return cert.system, cert.confirm(best)


def _decay_certificate(system, method, order, alpha, factor, solver):
    params = {} if order is None else {"order": order}
    view = replace(system, decay=(Fraction(alpha), Fraction(factor)))
    cert = certifier(view, builder(method), 1, solver, params)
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
        kept[id(a)] = cert
        return a
    if rate <= 0:
        return Row(method, order, ClaimKind.DECAY_RATE, None, 0.0, 0, "no decay rate: not stable at the nominal delay")
    best = largest(at, rate * (1 - 1e-9), rtol=max(rtol, DECAY_RTOL), open_top=True)
    view, best = _settled(kept, best)
    if best is None or not best.verified:
        return Row(method, order, ClaimKind.DECAY_RATE, None, time.perf_counter() - t0, solves[0],
                   "no decay rate certified at the nominal delay" +
                   ("" if best is None else f" ({_not_certified(best)})"))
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
        kept[id(a)] = cert
        return a
    best = largest(at, cap, rtol=max(rtol, DECAY_RTOL))
    view, best = _settled(kept, best)
    if best is None or not best.verified:
        return Row(method, order, ClaimKind.DECAY, None, time.perf_counter() - t0, solves[0],
                   f"decay rate {alpha:g} 1/s certified at no delay" +
                   ("" if best is None else f" ({_not_certified(best)})"), decay=alpha)
    r = best.points[0]
    rate = exact_rate(system, r)
    if rate < alpha:
        raise CertificationError(f"soundness violation: decay {alpha} certified at factor {r} "
                                 f"where the exact rate is {rate}; a bug in {method}")
    c = Certificate(view, method, order, "point", (r, r), (Piece(best.points, best.values,
                                                                   best.margin, best.solver),),
                    True, solver, time.perf_counter() - t0, solves[0])
    return Row(method, order, ClaimKind.DECAY, c, time.perf_counter() - t0, solves[0],
               f"largest delay with a certified decay rate{_of(system)} "
               f"{fmt_down(Fraction(alpha))} 1/s (exact rate there "
               f"{rate:.6g} 1/s)", decay=alpha)


def io_gain(system: CertSystem, stability=None) -> float:
    """The exact L2 gain of the certified input-output pair of ``system`` (`CertSystem.io`:
    x' = ... + sum_m E_m w(t - s_m), z = C x), at its nominal delays: in coordinates u = R x
    of C = Q R (|z| = |u|), the peak gain of the u-system with the forcing R E_m
    (`delaystab.exact_analysis.frequency.peak_gain`; inf when not asymptotically stable).
    ``stability``: the stability set of ``system`` along its ray when known (the u-system is
    similar to it, so it has the same set)."""
    from ..model.dde import DelayTerm, ForcingTerm, LinearDDE
    from ..model.reduction import ConsensusReduction
    from ..model.delay import Delay
    from ..exact_analysis.frequency import peak_gain
    E = system.io[0]
    inputs = E if isinstance(E, tuple) else ((Fraction(0), E),)
    C = np.asarray(system.io[1], dtype=object).astype(float)
    _, R = np.linalg.qr(C)
    Ri = np.linalg.inv(R)
    u = LinearDDE(A=R @ system.A_float @ Ri,
                  terms=tuple(DelayTerm(R @ B @ Ri, Delay(float(c)))
                              for B, c in zip(system.Bs_float, system.delays)),
                  forcing=tuple(ForcingTerm(R @ np.asarray(M, dtype=object).astype(float),
                                            None if s == 0 else Delay(float(s)))
                                for s, M in inputs),
                  reduction=ConsensusReduction.none(system.n))
    return peak_gain(u, input="reference", output="state", stability=stability).value


def linear(system: CertSystem):
    from ..model.dde import LinearDDE
    return LinearDDE.from_matrices(system.A_float, list(zip(system.Bs_float,
                                                            [float(c) for c in system.delays])))


def delay_independent_row(system, solver) -> Row:
    t0 = time.perf_counter()
    cert = certifier(system, builder("delay-independent"), 1, solver)
    a = cert.confirm(cert.attempt([Fraction(1)]))
    c = None
    if a.verified:
        c = Certificate(system, "delay-independent", None, "delay-independent",
                        (Fraction(0), Fraction(1)), (Piece(a.points, a.values, a.margin, a.solver),), True,
                        solver, time.perf_counter() - t0, cert.solves)
    return Row("delay-independent", None, ClaimKind.DELAY_INDEPENDENT, c, time.perf_counter() - t0,
               cert.solves, "" if c else "not certified")


def _not_certified(attempt) -> str:
    """The note of a row whose search found nothing, or whose certificate, proven block by
    block, failed the whole system's proof (`search.Certifier.confirm`)."""
    if attempt is None or not attempt.failed:
        return "not certified"
    return ("not certified: the blocks' certificate failed the whole system's proof (" +
            ", ".join(attempt.failed[:3]) + ")")


def _confirmed(cert, pieces) -> list:
    """The contiguous pieces from the first upwards that `Certifier.confirm` proves for the
    whole system (all of them unless one fails)."""
    out = []
    for p in pieces:
        p = cert.confirm(p)
        if not p.verified:
            break
        out.append(p)
    return out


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


def _point_search(cert, lo_bound: float, top: float, open_top: bool, rtol: float,
                  start=None):
    """(the largest certified factor's attempt, the smallest's or None) of the one-point
    `Certifier` ``cert`` in the window (lo_bound, top): from 0 upwards when the window starts
    at 0, else upwards and downwards from a certified point inside it (`_seed`), both by
    `largest`. ``start``: a proven attempt of ``cert`` inside the window to search from (a
    lower order's certificate embedded, `_embedded`). (None, None) when nothing is
    certified."""
    def at(r):
        return cert.attempt([rational(r)])
    top_r = top * (1 - 1e-9) if open_top else top
    if start is not None and not lo_bound < float(start.points[0]) < top_r:
        start = None                          # not inside this window
    if lo_bound == 0:
        if start is not None:
            return largest(at, top_r, lo=float(start.points[0]), rtol=rtol, open_top=open_top,
                           lo_attempt=start), None
        return largest(at, top_r, rtol=rtol, open_top=open_top), None
    # a window away from 0: search upwards from a certified point inside it (the search
    # from the top down would leave the window)
    seed = (float(start.points[0]), start) if start is not None else _seed(at, lo_bound, top)
    if seed is None:
        return None, None
    best = largest(at, top_r, lo=seed[0], rtol=rtol, open_top=open_top, lo_attempt=seed[1])
    if best is None:
        best = seed[1]
    # downwards from the seed: the largest distance d below it still certified, the same
    # search in the mirrored variable (its tolerance relative to the factor, not to d)
    start = float(seed[1].points[0])
    span = start - lo_bound
    low = largest(lambda d: cert.attempt([rational_up(start - d)]), span * (1 - 1e-9), lo=0.0,
                  rtol=rtol * lo_bound / span, open_top=True, lo_attempt=seed[1])
    if low is None or low.points[0] >= best.points[0]:
        low = None
    return best, low


def _embedded(cert, method, order, start):
    """``start`` (a lower Bessel–Legendre order's point `Certificate`) embedded as decision
    matrices of (``method``, ``order``) and proven by the one-point certifier ``cert`` at
    its factor (`delaystab.lmi.hierarchy`): an attempt to search from, or None."""
    low, high = (None, None) if start is None else (order_of(start.method, start.order),
                                                    order_of(method, order))
    if low is None or high is None or low >= high or start.kind != "point" \
            or start.system.decay is not None or start.system.n != cert.system.n \
            or start.system.delays != cert.system.delays:
        return None
    piece = start.pieces[0]
    K = len(cert.system.delays)
    if isinstance(piece.matrices, Rebuilt) and getattr(cert, "plan", None) is piece.matrices.plan:
        # found block by block on the same plan: embedded and proven block by block (the
        # whole system's proof comes with the certificate the search settles on)
        parts, values = piece.matrices.transformed(lambda v, n: embed(v, n, K, low, high))
        attempt = Attempt(piece.points, piece.margin, "embedded", False, values,
                          provisional=True, parts=parts)
    else:
        values = embed(piece.matrices, cert.system.n, K, low, high)
        attempt = Attempt(piece.points, piece.margin, "embedded", False, values)
    a = cert.prove(attempt, piece.points)
    return a if a.verified else None


def search_window(system, method, order, kind, exact, cap, solver, rtol, window=None,
                  ends=None, start=None, sparsity=None):
    """The best certificate of one criterion and kind inside one exact stability window of
    ray factors (default: the nominal delay's, `home_window`). ``kind``: ``range`` or
    ``point``. For a point in a window away from 0, returns (the point row, the row of the
    lowest point certificate) when that lower point is proven too. ``ends``: for a range,
    the factors (lowest, largest) of this criterion's point certificates in the window when
    the point search already ran (lowest None for a window from 0); otherwise it runs here.

    A range is covered from 0 (or the lowest point raised by the relative tolerance rtol)
    to the largest point lowered by rtol (a piece ending at a criterion's limit has no
    width), by two-point pieces (`delaystab.lmi.covering.cover`). ``start``: a lower
    Bessel–Legendre order's point certificate in the window, embedded to start the point
    search from (a higher order certifies at least as much, `delaystab.lmi.hierarchy`).
    ``sparsity``: the decision matrices restricted to a pattern (`delaystab.lmi.sparsity`;
    the row is labelled with it)."""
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

    tag = None if sparsity is None else sparsity.label

    def row(*args, claim=claim, **kw):
        return Row(method, order, claim, *args, window=shown, sparsity=tag, **kw)
    top = cap if hi_bound is None else hi_bound
    label = f"{method}{'' if order is None else f' N={order}'}"
    point = certifier(system, build, 1, solver, params, sparsity=sparsity) \
        if kind == "point" or ends is None else None
    if kind == "point":
        best, low = _point_search(point, lo_bound, top, hi_bound is not None, rtol,
                                  _embedded(point, method, order, start))
        best, low = point.confirm(best), point.confirm(low)
        if low is not None and not low.verified:
            low = None
        if best is None or not best.verified:
            return row(None, time.perf_counter() - t0, point.solves, _not_certified(best))
        r = best.points[0]
        check_sound(label, float(r), float(r), sound)
        lowest = None
        if low is not None:
            # unstable without delay: the smallest delay with a point certificate too, kept
            # as a certificate of its own (the note is backed by it, and --out writes it)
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
                        time.perf_counter() - t0, point.solves)
        capped = hi_bound is None and float(r) >= top * (1 - 1e-6)
        found = row(c, time.perf_counter() - t0, point.solves, CAPPED_NOTE if capped else "",
                    capped=capped)
        return found if lowest is None else (found, lowest)
    # range: the point limits first (cheap one-point solves), then pieces between them
    if ends is None:
        best, low = _point_search(point, lo_bound, top, hi_bound is not None, rtol,
                                  _embedded(point, method, order, start))
        ends = (None if low is None else low.points[0],
                None if best is None else best.points[0])
    lowest, largest_r = ends
    if lo_bound > 0 and lowest is None:
        lowest = largest_r
    point_solves = 0 if point is None else point.solves
    if largest_r is None:
        return row(None, time.perf_counter() - t0, point_solves, "not certified")
    capped = hi_bound is None and float(largest_r) >= top * (1 - 1e-6)
    hi = Fraction(largest_r) if capped else rational(float(largest_r) * (1 - rtol))
    lo = Fraction(0) if lo_bound == 0 else rational_up(float(lowest) * (1 + rtol))
    two = certifier(system, build, 2, solver, params, sparsity=sparsity)
    pieces = cover(two, lo, hi, (lo_bound > 0, not capped), rtol)[0] if lo < hi else []
    solves = two.solves + point_solves
    pieces = _confirmed(two, pieces)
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
