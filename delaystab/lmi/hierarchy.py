"""``delaystab certify``: the criteria's certified delays beside the exact margin.

`certify` runs, for one system, a criterion (or by default the hierarchy delay-independent,
Jensen, Wirtinger, Bessel–Legendre of orders 2 and 3) for the requested kinds of claim:

- ``range``: the delay margin certificate, every constant delay in [0, h] (for a system
  unstable without delay, an interval [h1, h2] around the nominal delay), covered by pieces
  each proven at both of its ends;
- ``point``: the largest single delay h proven (what the literature's tables report);
- ``delay-independent``: every constant delay.

Every certified number is checked against the exact analysis: a certificate beyond the
exact stability set is a bug and raises `CertificationError` instead of being reported.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from fractions import Fraction

from ..crossings import stability_intervals
from ..errors import CertificationError
from .certificate import Certificate, Piece, builder
from .search import RTOL, Certifier, approach, check_sound, largest, rational
from .system import CertSystem, cert_system

#: The default hierarchy: (method, order).
DEFAULT = (("delay-independent", None), ("jensen", None), ("wirtinger", None),
           ("bessel-legendre", 2), ("bessel-legendre", 3))
#: At most this many pieces cover a range; growth below 1% stops the covering.
MAX_PIECES, MIN_GAIN = 12, 0.002
#: Relative tolerance of the decay-rate searches (each attempt compiles a new problem).
DECAY_RTOL = 1e-3
#: The default table stops raising the order for a kind of claim once a certificate of that
#: kind is within this (relative) of the exact margin.
TIGHT = 1e-4


def _row_label(method: str, order: int | None) -> str:
    """A criterion's name as printed."""
    if method.startswith("tv-"):
        return {"tv-jensen": "Jensen + RCC", "tv-wirtinger": "Wirtinger + RCC",
                "tv-wirtinger-split": "Wirtinger + RCC, split"}[method]
    if method == "bessel-legendre":
        return f"Bessel-Legendre N={order}"
    if method == "consensus-explicit":
        return "explicit (LaSalle)"
    return {"jensen": "Jensen (BL N=0)", "wirtinger": "Wirtinger (BL N=1)",
            "delay-independent": "delay-independent"}.get(method, method)


@dataclass(frozen=True, eq=False)
class Row:
    """One line of the table: a criterion, a kind of claim, what it certified."""

    method: str
    order: int | None
    kind: str
    certificate: Certificate | None
    seconds: float
    solves: int
    note: str = ""
    decay: float | None = None

    rate: str | None = None

    @property
    def label(self) -> str:
        return _row_label(self.method, self.order)

    @property
    def tau_certified(self) -> float | None:
        if self.certificate is None:
            return None
        if self.kind == "delay-independent":
            return float("inf")
        return self.certificate.tau_certified

    def to_json(self) -> dict:
        c = self.certificate
        return {"method": self.method, "order": self.order, "kind": self.kind,
                "tau_certified": None if c is None or self.kind == "delay-independent"
                else c.tau_certified,
                "interval": None if c is None else ([0.0, None] if self.kind == "delay-independent"
                                                    else list(c.interval)),
                "rate": None if self.rate is None else float(Fraction(self.rate)),
                "decay": self.decay, "verified": c is not None and c.verified,
                "seconds": self.seconds, "solves": self.solves, "note": self.note}


@dataclass(frozen=True, eq=False)
class Report:
    """What `certify` found: the rows, the exact analysis, the nominal verdict."""

    name: str
    system: CertSystem
    nominal_tau: float
    exact: object
    rows: tuple[Row, ...]
    nominal_certified: bool
    nominal_by: str | None
    seconds: float
    notes: tuple[str, ...] = ()

    def to_json(self) -> dict:
        ex = self.exact
        return {
            "name": self.name,
            "nominal_tau": self.nominal_tau,
            "nominal_certified": self.nominal_certified,
            "nominal_certified_by": self.nominal_by,
            "consensus": self.system.reduction == "disagreement",
            "certified_states": self.system.n,
            "exact": {"delay_margin": ex.delay_margin, "delay_independent": ex.delay_independent,
                      "stable_intervals": ex.intervals_tau()},
            "certificates": [r.to_json() for r in self.rows],
            "seconds": self.seconds,
            "notes": list(self.notes),
        }

    def _repr_html_(self) -> str:
        from ..notebook import report_html
        return report_html(self)

    def exact_text(self) -> str:
        """The exact stability set in words."""
        ex = self.exact
        if ex.delay_independent:
            return "stable for every constant delay (exact)"
        if ex.stable_at_zero:
            return f"exact delay margin {ex.delay_margin:.8g} s"
        return "exact stability set " + ", ".join(
            f"({lo:.8g}, {'inf' if hi is None else f'{hi:.8g}'})" for lo, hi in ex.intervals_tau())

    def table(self) -> list[dict]:
        """The rows as printed: criterion, kind, certified h, exact, ratio, verified (text
        cells), solves, seconds, note, and the piecewise lower end ``from`` of an [h1, h]
        range (or None). "exact" is the exact margin, or without stability at zero delay the
        upper end of the exact stability interval around the nominal delay; "ratio" is the
        certified h over it; ">= h" marks a search stopped by the cap tau_max."""
        ex = self.exact
        if ex.stable_at_zero:
            exact_h = ex.delay_margin
            ex_text = "inf" if exact_h is None else f"{exact_h:.8g}"
        else:
            home = next((hi for lo, hi in ex.intervals_tau()
                         if lo <= self.nominal_tau and (hi is None or self.nominal_tau < hi)), None)
            ex_text = "-" if home is None else f"{home:.8g}"
        out = []
        for row in self.rows:
            c = row.certificate
            kind = {"range": "range [0, h]" if c is None or c.factors[0] == 0 else "range [h1, h]",
                    "point": "point h", "delay-independent": "all delays",
                    "time-varying": "tau(t) in [0, h]"}[row.kind]
            if row.decay is not None:
                kind = f"decay {row.decay:.4g}/s at h"
            if c is not None and c.extra.get("l2"):
                kind = "L2 gain at h"
            if c is None:
                h, ratio, ver = "not certified", "-", "-"
            elif row.kind == "delay-independent":
                h, ratio, ver = "inf", "1" if ex.delay_independent else "-", "yes"
            else:
                h = f"{c.tau_certified:.8g}"
                if "search cap" in row.note:
                    h = ">= " + h
                ref = exact_h if ex.stable_at_zero else next(
                    (hi for lo, hi in ex.intervals_tau()
                     if lo <= c.tau_certified and (hi is None or c.tau_certified < hi)), None)
                ratio = "-" if not ref else f"{c.tau_certified / ref:.5f}"
                ver = "yes"
            lower = c.interval[0] if c is not None and c.kind == "range" and c.factors[0] > 0 else None
            out.append({"criterion": row.label, "kind": kind, "h": h, "exact": ex_text,
                        "ratio": ratio, "verified": ver, "solves": row.solves,
                        "seconds": row.seconds, "note": row.note, "from": lower, "row": row})
        return out


def _sound_intervals(exact):
    return [(lo, hi) for lo, hi in exact.intervals]


def certify(source, *, methods=None, kinds=None, solver: str = "auto",
            tau_max: float | None = None, rtol: float = RTOL, decay: float | None = None,
            rate="file", l2: bool = False, progress=None) -> Report:
    """Certify a system (`ErrorDDE`, `LinearDDE` or a prepared `CertSystem`).

    Parameters
    ----------
    methods: [(method, order)] (default `DEFAULT`).
    kinds: the claims to search for: ``range``, ``point``, ``time-varying`` (default range and
        point, and time-varying too when the file's delay is time-varying).
    rate: the bound mu on the delay's rate for time-varying claims: a number, None (unknown
        rate), or "file" (the file's, unknown if it gives none).
    l2: also certify a bound on the L2 gain from the forcing d(t) to the state (to the
        disagreement for a consensus mode) at the nominal delay, beside the exact peak gain.
    tau_max: the largest delay [s] searched when the exact margin is infinite (default the
        larger of 10 s and ten times the nominal delay).
    decay: a decay rate alpha [1/s]: also find the largest delay at which every solution is
        certified to decay like e^{-alpha t}, and the best rate certified at the nominal
        delay. Without it, these two rows are added when the system is stable for every
        delay (then the margin says nothing), with alpha half the exact rate at the nominal
        delay.
    progress: called with (the row just finished, fraction of the planned rows done).
    """
    t_start = time.perf_counter()
    explicit = _explicit_consensus(source)
    try:
        system = source if isinstance(source, CertSystem) else cert_system(source)
    except CertificationError:
        if explicit is None:
            raise
        return _lasalle_only(source, explicit, t_start)
    exact = stability_intervals(_linear(system), check=False)
    c_max = float(system.tau_max)
    if tau_max is None:
        tau_max = max(10.0, 10.0 * c_max)
    cap = tau_max / c_max
    file_tv = next((tv for tv in system.time_varying if tv is not None), None)
    if kinds is None:
        kinds = ("range", "point") + (("time-varying",) if file_tv else ())
    if rate == "file":
        rate = None if file_tv is None or file_tv[2] is None else file_tv[2]
    rate = None if rate is None else str(rational(float(rate), digits=12, down=False))
    default = methods is None
    methods = DEFAULT if methods is None else methods
    skipped, tight = [], []
    rows = [] if explicit is None else [explicit]
    delay_dependent = [(m, o) for m, o in methods if m != "delay-independent"]
    with_decay = bool(delay_dependent) and (decay is not None or exact.delay_independent)
    decay_note = None
    if with_decay and decay is None and len(system.delays) > 1:
        # the automatic decay rows: with several delays each search takes minutes
        with_decay = False
        decay_note = ("decay-rate rows not computed by default for several delays (each "
                      "search takes minutes); ask with --decay ALPHA")
    planned = (("time-varying" in kinds) + sum(1 if m == "delay-independent" else
                                               len([k for k in kinds if k != "time-varying"])
                                               for m, _ in methods)
               + bool(l2) + 2 * with_decay)

    finished = []

    def add(new_rows):
        rows.extend(new_rows)
        finished.append(1)
        if progress is not None and new_rows:
            progress(new_rows[-1].label, min(1.0, len(finished) / planned))

    if "time-varying" in kinds:
        add(_time_varying(system, rate, exact, cap, solver, rtol, file_tv))
        kinds = tuple(k for k in kinds if k != "time-varying")
    notes = []
    for method, order in methods:
        if method == "delay-independent":
            add([_delay_independent(system, solver)])
            continue
        if default and kinds and any(r.kind == "delay-independent" and r.certificate is not None
                                     for r in rows):
            # every constant delay is certified: a delay-dependent criterion could only add
            # "certified up to the search cap", at a cost that grows fast with the delays
            finished.extend([1] * len(kinds))
            skipped.append(_row_label(method, order))
            continue
        done = {}
        for kind in kinds:
            if default and _tight_already(rows, kind, exact):
                finished.append(1)
                tight.append(f"{_row_label(method, order)} ({kind})")
                continue
            row = _search(system, method, order, kind, exact, cap, solver, rtol)
            done[kind] = row
            add([row])
        _merge_lowest(done, system)
    if l2:
        method, order = delay_dependent[-1] if delay_dependent else ("bessel-legendre", 2)
        add([_l2_gain(system, method, order, solver)])
    if with_decay:
        method, order = delay_dependent[-1]
        if method == "bessel-legendre" and order > 2:
            order = 2          # decay rows: order 2 is nearly as tight, and twice as fast
        best = _best_decay(system, method, order, solver, rtol)
        add([best])
        alpha = decay
        if alpha is None and best.decay:
            alpha = float(rational(0.5 * _exact_rate(system, Fraction(1)), digits=3))
        if alpha:
            add([_decay_delay(system, method, order, alpha, cap, solver, rtol)])
    nominal_by, widest = None, None
    for row in rows:
        c = row.certificate
        if c is None:
            continue
        lo, hi = c.factors
        if file_tv is not None and row.kind != "time-varying":
            continue           # a time-varying delay needs a time-varying certificate
        if row.kind == "delay-independent":
            nominal_by, widest = f"{row.label}: every constant delay", float("inf")
            break
        covers = (row.kind in ("range", "time-varying") and lo <= 1 <= hi) or \
            (row.kind == "point" and hi == 1)
        if covers and (widest is None or float(hi - lo) > widest):
            nominal_by, widest = f"{row.label}, {row.kind} {list(c.interval)} s", float(hi - lo)
    if decay_note:
        notes.append(decay_note)
    if tight:
        notes.append(f"{', '.join(tight)}: not searched, since a lower order already "
                     f"certifies within {TIGHT:g} (relative) of the exact margin; ask for it "
                     "with --method")
    if skipped:
        notes.append(f"{', '.join(skipped)}: not searched, since every constant delay is "
                     "already certified (delay-independent); ask for one with --method")
    return Report(system.name, system, c_max, exact, tuple(rows), nominal_by is not None,
                  nominal_by, time.perf_counter() - t_start, tuple(notes))


def _tight_already(rows, kind: str, exact) -> bool:
    """Whether a row of this kind already certifies within TIGHT of the exact margin, so
    that a higher order cannot improve on it by more than the search's tolerance."""
    margin = exact.delay_margin
    if margin is None or not exact.stable_at_zero:
        return False
    return any(r.kind == kind and r.certificate is not None and r.decay is None
               and r.tau_certified is not None and r.tau_certified >= (1 - TIGHT) * margin
               for r in rows)


def _merge_lowest(done: dict, system: CertSystem) -> None:
    """A range certificate [a, b] proves every point in it, so for a system unstable without
    delay the smallest point-certified delay is at most its lower end."""
    rng, pt = done.get("range"), done.get("point")
    if not (rng and pt and rng.certificate and pt.certificate) or rng.certificate.factors[0] == 0:
        return
    low = float(rng.certificate.factors[0]) * float(system.tau_max)
    prefix = "lowest delay with a point certificate: "
    current = float(pt.note[len(prefix):-2]) if pt.note.startswith(prefix) else float("inf")
    if low < current:
        object.__setattr__(pt, "note", f"{prefix}{low:.8g} s (the lower end of the range certificate)")


def _explicit_consensus(source) -> Row | None:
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
        return Row("consensus-explicit", None, "delay-independent", None,
                   time.perf_counter() - t0, 0, "the explicit certificate failed: " +
                   "; ".join(w for w, ok in checks if not ok))
    delays = [to_fraction_delay(t.delay) for t in source.terms]
    full = CertSystem(source.name, A, tuple(Bs), tuple(delays), "lasalle", A.shape[0],
                      source.consensus_dimension, model=model_of(source))
    cert = Certificate(full, "consensus-explicit", None, "delay-independent",
                       (Fraction(0), Fraction(1)), (), True, "none (explicit)",
                       time.perf_counter() - t0, 0,
                       extra={"explicit": consensus.to_json(A, Bs, Ds, delays)})
    return Row("consensus-explicit", None, "delay-independent", cert, time.perf_counter() - t0, 0,
               "exact: P = I, Q_k = D_k, Krasovskii-LaSalle (no solver)")


def to_fraction_delay(delay):
    from .system import to_fraction
    return to_fraction(delay.max)


def _lasalle_only(source, explicit: Row, t_start) -> Report:
    """The report for a network whose disagreement does not decouple: only the explicit
    certificate applies (a strict LMI on a reduced system would be wrong)."""
    from ..dde import LinearDDE
    num = source.numeric()
    exact = stability_intervals(num, check=False)
    system = explicit.certificate.system
    note = ("the disagreement does not decouple (consensus subspace not invariant under A and "
            "every B_k): delay-dependent criteria would need a reduction that does not exist")
    rows = [explicit, Row("bessel-legendre", 2, "range", None, 0.0, 0, note)]
    varying = any(t.delay.varying for t in num.terms)
    if varying:
        rows.append(Row("tv-wirtinger", None, "time-varying", None, 0.0, 0,
                        "the delay is time-varying: the explicit certificate covers constant "
                        "delays only, and the time-varying criteria need the reduction too"))
    by = None if varying else f"{explicit.label}: every constant delay"
    del LinearDDE
    return Report(source.name, system, float(max(num.taus)), exact, tuple(rows), by is not None,
                  by, time.perf_counter() - t_start)


def _time_varying(system, rate, exact, cap, solver, rtol, file_tv) -> list[Row]:
    """The time-varying criteria: the largest h with 0 <= tau(t) <= h certified (for the
    given rate bound, or an unknown rate)."""
    if len(system.delays) != 1:
        return [Row("tv-wirtinger", None, "time-varying", None, 0.0, 0,
                    "time-varying criteria are implemented for one delay only")]
    if file_tv is not None and file_tv[0] > 0:
        return [Row("tv-wirtinger", None, "time-varying", None, 0.0, 0,
                    f"the file's delay has a lower bound {file_tv[0]:g} s > 0; the time-varying "
                    "criteria implemented cover 0 <= tau(t) <= h")]
    methods = ["tv-jensen", "tv-wirtinger"] + (["tv-wirtinger-split"] if rate is not None else [])
    rows = []
    sound = _sound_intervals(exact)
    home = sound[0] if sound and sound[0][0] == 0 else None
    for method in methods:
        t0 = time.perf_counter()
        if home is None:
            rows.append(Row(method, None, "time-varying", None, 0.0, 0,
                            "unstable without delay: no time-varying certificate from 0", rate=rate))
            continue
        top = cap if home[1] is None else home[1] * (1 - 1e-9)
        cert = Certifier(system, builder(method), 1, solver, {"rate": rate})
        best = largest(lambda r: cert.attempt([rational(r)]), top, rtol=rtol,
                       open_top=home[1] is not None)
        if best is None:
            rows.append(Row(method, None, "time-varying", None, time.perf_counter() - t0,
                            cert.solves, "not certified", rate=rate))
            continue
        r = best.points[0]
        check_sound(method, 0.0, float(r), sound)      # it covers every constant delay too
        c = Certificate(system, method, None, "time-varying", (Fraction(0), r),
                        (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                        time.perf_counter() - t0, cert.solves, extra={"rate": rate})
        note = ("rate bound |tau'| <= " if method == "tv-wirtinger-split" else "rate bound tau' <= ") + \
            (f"{float(Fraction(rate)):g}" if rate is not None else "none (any rate)")
        rows.append(Row(method, None, "time-varying", c, time.perf_counter() - t0, cert.solves,
                        note, rate=rate))
    return rows


def _l2_gain(system, method, order, solver) -> Row:
    """A certified bound gamma on the L2 gain from d to the state (or the disagreement) at the
    nominal delays, beside the exact peak gain of `delaystab.frequency.peak_gain`."""
    import numpy as np

    from ..frequency import peak_gain
    from .criterion import compile_problem, evaluate_blocks
    from .ops import BallOps, FloatOps
    from .verify import check_blocks
    t0 = time.perf_counter()
    params = {"l2": True} | ({} if order is None else {"order": order})
    build = builder(method)
    fprog, bprog = build(system, FloatOps(), **params), build(system, BallOps(), **params)
    compiled = compile_problem(fprog, 1, objective="gain")
    compiled.set_points([Fraction(1)])
    import warnings
    from .search import SOLVER_OPTIONS, SOLVERS
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        used = "clarabel" if solver == "auto" else solver        # a gain needs accuracy
        compiled.problem.solve(solver=SOLVERS[used], **SOLVER_OPTIONS[used])
    values = {k: v.value for k, v in compiled.variables.items()}
    exact = peak_gain(_linear(system)).value
    if compiled.problem.status not in ("optimal", "optimal_inaccurate") or values["g"] is None:
        return Row(method, order, "point", None, time.perf_counter() - t0, 1,
                   f"no L2-gain bound certified (solver: {compiled.problem.status})")
    g = float(values["g"][0, 0])
    for factor in (1e-6, 1e-4, 1e-2):                 # a little slack helps the proof
        trial = dict(values, g=np.array([[g * (1 + factor) + 1e-12]]))
        if all(ok for _, ok in check_blocks(evaluate_blocks(bprog, trial, [Fraction(1)]))):
            break
    else:
        return Row(method, order, "point", None, time.perf_counter() - t0, 1,
                   "no L2-gain bound certified (the proof failed)")
    gamma = float(np.sqrt(trial["g"][0, 0])) * (1 + 1e-15)
    if gamma < exact * (1 - 1e-6):
        raise CertificationError(f"soundness violation: L2 gain bound {gamma} below the exact "
                                 f"peak gain {exact}; a bug in {method}")
    c = Certificate(system, method, order, "point", (Fraction(1), Fraction(1)),
                    (Piece((Fraction(1),), trial, None, used),), True, used,
                    time.perf_counter() - t0, 1, extra={"l2": True, "gamma": gamma,
                                                        "exact_gain": exact})
    out = "disagreement" if system.reduction == "disagreement" else "state"
    return Row(method, order, "point", c, time.perf_counter() - t0, 1,
               f"L2 gain from d to the {out} <= {gamma:.8g} (exact peak gain {exact:.8g})")


def _exact_rate(system: CertSystem, factor) -> float:
    """The exact decay rate -(spectral abscissa) at the delays factor * c_k."""
    from ..spectrum import rightmost_roots
    return -rightmost_roots(_linear(system), k=1,
                            taus=[float(factor) * float(c) for c in system.delays]).spectral_abscissa


def _decay_certificate(system, method, order, alpha, factor, solver):
    params = {} if order is None else {"order": order}
    view = replace(system, decay=(Fraction(alpha), Fraction(factor)))
    cert = Certifier(view, builder(method), 1, solver, params)
    return cert, cert.attempt([Fraction(factor)])


def _best_decay(system, method, order, solver, rtol) -> Row:
    """The largest decay rate certified at the nominal delays (factor 1)."""
    t0 = time.perf_counter()
    exact_rate = _exact_rate(system, Fraction(1))
    solves = [0]
    kept = {}

    def at(alpha):
        cert, a = _decay_certificate(system, method, order, rational(alpha), Fraction(1), solver)
        solves[0] += 1
        kept[id(a)] = cert.system
        return a
    if exact_rate <= 0:
        return Row(method, order, "point", None, 0.0, 0, "no decay rate: not stable at the nominal delay")
    best = largest(at, exact_rate * (1 - 1e-9), rtol=max(rtol, DECAY_RTOL), open_top=True)
    if best is None:
        return Row(method, order, "point", None, time.perf_counter() - t0, solves[0],
                   "no decay rate certified at the nominal delay")
    view = kept[id(best)]
    alpha = float(view.decay[0])
    if alpha > exact_rate:
        raise CertificationError(f"soundness violation: decay rate {alpha} certified above the "
                                 f"exact rate {exact_rate}; a bug in {method}")
    c = Certificate(view, method, order, "point", (Fraction(1), Fraction(1)),
                    (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                    time.perf_counter() - t0, solves[0])
    return Row(method, order, "point", c, time.perf_counter() - t0, solves[0],
               f"best certified decay rate at the nominal delay: {alpha:.6g} 1/s "
               f"(exact {exact_rate:.6g} 1/s)", decay=alpha)


def _decay_delay(system, method, order, alpha, cap, solver, rtol) -> Row:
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
        return Row(method, order, "point", None, time.perf_counter() - t0, solves[0],
                   f"decay rate {alpha:g} 1/s certified at no delay", decay=alpha)
    r = best.points[0]
    exact_rate = _exact_rate(system, r)
    if exact_rate < alpha:
        raise CertificationError(f"soundness violation: decay {alpha} certified at factor {r} "
                                 f"where the exact rate is {exact_rate}; a bug in {method}")
    view = kept[id(best)]
    c = Certificate(view, method, order, "point", (r, r), (Piece(best.points, best.values,
                                                                   best.margin, best.solver),),
                    True, solver, time.perf_counter() - t0, solves[0])
    return Row(method, order, "point", c, time.perf_counter() - t0, solves[0],
               f"largest delay with a certified decay rate {alpha:g} 1/s (exact rate there "
               f"{exact_rate:.6g} 1/s)", decay=alpha)


def _linear(system: CertSystem):
    from ..dde import LinearDDE
    return LinearDDE.from_matrices(system.A_float, list(zip(system.Bs_float,
                                                            [float(c) for c in system.delays])))


def _delay_independent(system, solver) -> Row:
    t0 = time.perf_counter()
    cert = Certifier(system, builder("delay-independent"), 1, solver)
    a = cert.attempt([Fraction(1)])
    c = None
    if a.verified:
        c = Certificate(system, "delay-independent", None, "delay-independent",
                        (Fraction(0), Fraction(1)), (Piece(a.points, a.values, a.margin, a.solver),), True,
                        solver, time.perf_counter() - t0, cert.solves)
    return Row("delay-independent", None, "delay-independent", c, time.perf_counter() - t0,
               cert.solves, "" if c else "not certified")


def _search(system, method, order, kind, exact, cap, solver, rtol) -> Row:
    t0 = time.perf_counter()
    params = {} if order is None else {"order": order}
    build = builder(method)
    sound = _sound_intervals(exact)
    # the exact interval of factors around the nominal delay (factor 1), or starting at 0
    home = next(((lo, hi) for lo, hi in sound if lo <= 1 and (hi is None or 1 < hi)), None)
    if home is None:
        home = sound[0] if sound else None
    if home is None:
        return Row(method, order, kind, None, time.perf_counter() - t0, 0,
                   "unstable for every delay examined: nothing to certify")
    lo_bound, hi_bound = home
    top = cap if hi_bound is None else hi_bound
    label = f"{method}{'' if order is None else f' N={order}'}"
    if kind == "point":
        cert = Certifier(system, build, 1, solver, params)

        def at(r):
            return cert.attempt([rational(r)])
        best = largest(at, top * (1 - 1e-9) if hi_bound is not None else top, rtol=rtol,
                       open_top=hi_bound is not None)
        if best is None:
            return Row(method, order, kind, None, time.perf_counter() - t0, cert.solves,
                       "not certified")
        r = best.points[0]
        check_sound(label, float(r), float(r), sound)
        note = ""
        if lo_bound > 0:
            # unstable without delay: the smallest delay with a point certificate too
            low = approach(lambda x: cert.attempt([rational(x, down=False)]), float(r),
                           lo_bound, rtol)
            if low is not None:
                check_sound(label, float(low.points[0]), float(low.points[0]), sound)
                note = (f"lowest delay with a point certificate: "
                        f"{float(low.points[0]) * float(system.tau_max):.8g} s")
        c = Certificate(system, method, order, "point", (r, r),
                        (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                        time.perf_counter() - t0, cert.solves)
        if hi_bound is None and float(r) >= top * (1 - 1e-6):
            note = (note + "; " if note else "") + "reached the search cap tau_max (the exact margin is infinite)"
        return Row(method, order, kind, c, time.perf_counter() - t0, cert.solves, note)
    # range: pieces [r_0, r_1], [r_1, r_2], ... from the lower end of the exact interval
    cert = Certifier(system, build, 2, solver, params)
    if lo_bound == 0:
        start = Fraction(0)
    else:
        # unstable without delay: start at a point certificate inside the interval
        point = Certifier(system, build, 1, solver, params)
        mid = rational(0.5 * (lo_bound + (top if hi_bound is not None else min(top, 2 * lo_bound + 1))))
        a = point.attempt([mid])
        cert.solves += point.solves
        if not a.verified:
            return Row(method, order, kind, None, time.perf_counter() - t0, cert.solves,
                       "not certified")
        start = mid
    pieces: list[Piece] = []
    lo_r = start
    for _ in range(MAX_PIECES):
        base = lo_r

        def at(r, base=base):
            return cert.attempt([base, rational(r)])
        best = largest(at, top * (1 - 1e-9) if hi_bound is not None else top,
                       lo=None, rtol=rtol, open_top=hi_bound is not None and base == 0)
        if best is None or best.points[-1] <= base:
            break
        pieces.append(Piece(best.points, best.values, best.margin, best.solver))
        gain = float(best.points[-1] - base) / max(float(base), 1e-300)
        lo_r = best.points[-1]
        if (base > 0 and gain < MIN_GAIN) or float(lo_r) >= top * (1 - 1e-6):
            break
    if lo_bound > 0 and pieces:
        # extend downwards from the start too
        low_pieces: list[Piece] = []
        hi_r = start
        for _ in range(MAX_PIECES):
            base = hi_r

            def at_low(r, base=base):
                return cert.attempt([rational(float(base) - r, down=False), base])
            span = float(base) - lo_bound
            best = largest(at_low, span * (1 - 1e-9), rtol=rtol)
            if best is None:
                break
            low_pieces.insert(0, Piece(best.points, best.values, best.margin, best.solver))
            gain = float(base - best.points[0]) / float(base)
            hi_r = best.points[0]
            if gain < MIN_GAIN:
                break
        pieces = low_pieces + pieces
    if not pieces:
        return Row(method, order, kind, None, time.perf_counter() - t0, cert.solves,
                   "not certified")
    factors = (pieces[0].points[0], pieces[-1].points[-1])
    check_sound(label, float(factors[0]), float(factors[1]), sound)
    c = Certificate(system, method, order, "range", factors, tuple(pieces), True, solver,
                    time.perf_counter() - t0, cert.solves)
    note = ("reached the search cap tau_max (the exact margin is infinite)"
            if hi_bound is None and float(factors[1]) >= top * (1 - 1e-6) else "")
    return Row(method, order, kind, c, time.perf_counter() - t0, cert.solves, note)
