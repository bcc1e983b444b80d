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

import numpy as np

from ..crossings import stability_intervals
from ..errors import CertificationError
from .certificate import Certificate, Piece, builder
from .search import (RTOL, Certifier, approach, check_sound, float_down, float_up, fmt_down,
                     fmt_exact, fmt_up, largest, rational)
from .system import CertSystem, cert_system, consensus_block, to_fraction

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
    #: the exact stability window [s] of the largest delay (lo, hi; hi None when unbounded)
    #: that the search ran in (None for claims not about one window: all delays, ...)
    window: tuple | None = None
    #: False for a certificate under an assumption the file does not make (a --rate below
    #: the file's bound, or for a delay whose rate the file leaves unknown): shown, labelled,
    #: and never a certificate of the file's delay.
    applies: bool = True

    @property
    def label(self) -> str:
        return _row_label(self.method, self.order)

    @property
    def tau_certified(self) -> float | None:
        """The certified upper delay [s] as the largest float not above the exact one."""
        if self.certificate is None:
            return None
        if self.kind == "delay-independent":
            return float("inf")
        return float_down(self.exact_interval[1])

    @property
    def exact_interval(self) -> tuple[Fraction, Fraction] | None:
        """The certified delays [s] of the largest delay, exactly (None without one)."""
        c = self.certificate
        if c is None or self.kind == "delay-independent":
            return None
        tau = c.system.tau_max
        return c.factors[0] * tau, c.factors[1] * tau

    def to_json(self) -> dict:
        """JSON floats rounded safely: the upper end (tau_certified) and the rate bound down,
        a positive lower end up, so that no printed number claims more than is proven."""
        c = self.certificate
        iv = self.exact_interval
        return {"method": self.method, "order": self.order, "kind": self.kind,
                "tau_certified": None if iv is None else float_down(iv[1]),
                "interval": None if c is None else (
                    [0.0, None] if iv is None else
                    [0.0 if iv[0] == 0 else float_up(iv[0]), float_down(iv[1])]),
                "rate": None if self.rate is None else float_down(Fraction(self.rate)),
                "applies_to_file": self.applies,
                "window": None if self.window is None else list(self.window),
                "decay": self.decay, "verified": c is not None and c.verified,
                "seconds": self.seconds, "solves": self.solves, "note": self.note}


@dataclass(frozen=True, eq=False)
class ConsensusMode:
    """What happens inside the consensus subspace C = ker(A + sum B_k), which the reduction
    to the disagreement leaves out: zero is a root there for every delay, so at best the
    consensus coordinates converge to a constant (an equilibrium), never to 0.

    Attributes
    ----------
    dimension: dim C (the multiplicity of the zero root).
    network: a network's error DDE (the consensus mode is the common, reference-tracking
        mode) or a raw system.
    how: ``block`` (the system decouples: the exact spectral analysis of the consensus
        block c' = A_C c + sum B_C,k c(t - tau_k) on its own), ``constant`` (A_C and every
        B_C,k vanish: c is constant for every delay, time-varying ones too), ``bounded`` (a
        time-varying delay, every B_C,k diagonal and nonnegative: each c_i is a convex
        combination of its past, bounded but its convergence not proven), ``explicit``
        (the explicit LaSalle certificate covers the whole state), ``time-varying`` (a
        non-trivial block with a time-varying delay: nothing proven), ``unknown`` (a reduced
        system given without its original matrices: nothing proven).
    converges: at the nominal delays, the consensus coordinates converge to a constant:
        zero root semisimple (decided exactly: I + sum c_k B_C,k nonsingular) and every other
        root of the block in the open left half-plane.
    semisimple: the exact semisimplicity of the zero root at the nominal delays.
    abscissa: the block's spectral abscissa without the zero root at the nominal delays.
    stable_intervals: the block's exact set of convergent delays [s] along the ray.
    """

    dimension: int
    network: bool
    how: str
    converges: bool
    semisimple: bool | None = None
    abscissa: float | None = None
    stable_intervals: tuple = ()

    def text(self) -> str:
        """What is and is not proven inside the consensus subspace."""
        c = self.dimension
        mode = ("the common (consensus) mode, the reference-tracking mode," if self.network else
                f"inside the kernel ker(A + sum B_k) (dimension {c}) the system")
        if self.how == "unknown":
            return (f"{mode} is not known (a reduced system given without the original "
                    "matrices): nothing is proven there")
        if self.how == "time-varying":
            return (f"{mode} is not analysed for a time-varying delay: nothing is proven there")
        if not self.converges:
            if self.semisimple is False:
                why = (f"a zero root of multiplicity {c} that is not semisimple (the consensus "
                       "coordinates drift)")
            elif self.abscissa is not None and self.abscissa > 0:
                why = (f"a root at Re s = {self.abscissa:.8g} > 0 of the consensus block (its "
                       "dynamics grow)")
            else:
                why = "a root of the consensus block on the imaginary axis besides zero"
            return f"{mode} does not converge at the nominal delay: {why} (exact)"
        what = ("the errors converge to a constant point of the consensus subspace (a common "
                "offset of the agents, per connected component)" if self.network else
                "every solution converges to an equilibrium in the kernel, not to 0")
        if self.how == "bounded":
            return (f"{mode} is not asymptotically stable (a zero root of multiplicity {c}) but "
                    "stays bounded for every time-varying delay: each consensus coordinate is "
                    "a convex combination of its own past values (every delayed block on it is "
                    "diagonal and nonnegative), so it never exceeds its initial bound; its "
                    "convergence to a constant is not proven for a time-varying delay")
        how = {"constant": "A and every B_k vanish on it, so its coordinates are constant",
               "explicit": "the explicit certificate covers the whole state",
               "block": "exact analysis of its block: the zero root semisimple, every other root "
                        "in the open left half-plane"}[self.how]
        out = (f"{mode} is not asymptotically stable: a zero root of multiplicity {c}; {what} "
               f"({how})")
        if self.how == "block" and self.stable_intervals:
            out += "; the block converges for delays in " + _intervals_text(self.stable_intervals)
        return out

    def to_json(self) -> dict:
        return {"dimension": self.dimension, "network": self.network, "how": self.how,
                "converges_at_nominal": self.converges, "zero_root_semisimple": self.semisimple,
                "spectral_abscissa_without_zero": self.abscissa,
                "stable_intervals": [list(iv) for iv in self.stable_intervals],
                "text": self.text()}


def _intervals_text(intervals) -> str:
    """Exact stability intervals [s] (of the exact analysis, not certified numbers)."""
    return ", ".join(("[0, " if lo == 0 else f"({lo:.8g}, ")
                     + ("inf)" if hi is None else f"{hi:.8g})") for lo, hi in intervals)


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
    #: what happens inside the consensus subspace (None without a consensus mode)
    consensus: ConsensusMode | None = None
    #: for a consensus mode: the certificate of the disagreement at the nominal delay (the
    #: verdict needs the consensus mode's convergence too)
    disagreement_by: str | None = None

    @property
    def nominal_text(self) -> str:
        """The file's nominal (largest) delay [s] as given, exactly when it is a short decimal
        (1.0000000000004 is not printed as 1)."""
        exact = fmt_exact(self.system.tau_max)
        return exact if len(exact) <= 24 else f"{self.nominal_tau:.12g}"

    @property
    def nominal_window(self) -> tuple | None:
        """The exact stability window [s] holding the nominal delay (None if unstable there)."""
        home = _home(self.exact)
        if home is None or not (home[0] <= 1 and (home[1] is None or 1 < home[1])):
            return None
        c = float(self.system.tau_max)
        return home[0] * c, None if home[1] is None else home[1] * c

    def verdict_text(self) -> str:
        """The verdict on the file's nominal delay, saying what is and is not proven, and the
        exact stability window it lies in when that window does not start at 0."""
        text = self._verdict_text()
        w = self.nominal_window
        if w is not None and w[0] > 0:
            text += (f" The nominal delay lies in the exact stability window ({w[0]:.8g}, "
                     + ("inf)" if w[1] is None else f"{w[1]:.8g})") + " s.")
        return text

    def _verdict_text(self) -> str:
        tau = f"{self.nominal_text} s"
        cm = self.consensus
        if cm is None:
            if self.nominal_certified:
                return f"the nominal delay {tau} is certified ({self.nominal_by})."
            return f"the nominal delay {tau} is NOT certified by any criterion run."
        if cm.how == "explicit" and self.nominal_certified:
            return (f"the nominal delay {tau} is certified ({self.nominal_by}): every solution "
                    f"converges to the consensus subspace; {cm.text()}.")
        if self.disagreement_by is None:
            return (f"the nominal delay {tau} is NOT certified: no criterion run certifies the "
                    f"disagreement there; {cm.text()}.")
        dis = f"the disagreement converges to 0 ({self.disagreement_by})"
        if self.nominal_certified:
            return f"the nominal delay {tau} is certified: {dis}; {cm.text()}."
        return f"the nominal delay {tau} is NOT certified: {dis}, but {cm.text()}."

    def to_json(self) -> dict:
        ex = self.exact
        return {
            "name": self.name,
            "nominal_tau": self.nominal_tau,
            "nominal_certified": self.nominal_certified,
            "nominal_certified_by": self.nominal_by,
            "verdict": self.verdict_text(),
            "disagreement_certified_by": self.disagreement_by,
            "consensus_mode": None if self.consensus is None else self.consensus.to_json(),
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
            out = "stable for every constant delay (exact)"
        elif ex.stable_at_zero:
            out = f"exact delay margin {ex.delay_margin:.8g} s"
        else:
            out = "exact stability set " + ", ".join(
                f"({lo:.8g}, {'inf' if hi is None else f'{hi:.8g}'})" for lo, hi in ex.intervals_tau())
        if self.system.reduction == "disagreement":
            out = f"the disagreement: {out}"
            cm = self.consensus
            if cm is not None and cm.how == "constant":
                out += "; inside the consensus subspace: constant (A and every B_k vanish there)"
            if cm is not None and cm.how in ("block", "explicit"):
                out += ("; inside the consensus subspace: converges (to a constant) for delays in "
                        + _intervals_text(cm.stable_intervals) if cm.stable_intervals else
                        "; inside the consensus subspace: converges for no delay examined")
        if self.system.reduction == "lasalle":
            out = f"the whole state, to the consensus subspace: {out}"
        return out

    def table(self) -> list[dict]:
        """The rows as printed: criterion, kind, certified h, exact, ratio, verified (text
        cells), solves, seconds, note, and the piecewise lower end ``from`` of an [h1, h]
        range (or None). "exact" is the exact margin, or without stability at zero delay the
        upper end of the exact stability interval around the nominal delay; "ratio" is the
        certified h over it; ">= h" marks a search stopped by the cap tau_max. Certified
        delays are printed rounded down, the lower end rounded up (``from_text``, 8 digits;
        ``from`` a float >= it);
        "verified" is ``yes*`` for a certificate under an assumption the file does not make
        (a --rate override)."""
        ex = self.exact
        home = _home(ex)
        tau_scale = float(self.system.tau_max)
        exact_h = None if home is None or home[1] is None else home[1] * tau_scale
        ex_text = "-" if home is None else ("inf" if exact_h is None else f"{exact_h:.8g}")
        out = []
        for row in self.rows:
            # "exact" and "ratio" against the exact window the row's search ran in
            row_h, row_text = exact_h, ex_text
            if row.window is not None:
                row_h = row.window[1]
                row_text = "inf" if row_h is None else f"{row_h:.8g}"
            c = row.certificate
            away = (row.window[0] > 0) if row.window is not None else (
                c is not None and c.factors[0] > 0)
            kind = {"range": "range [h1, h]" if away else "range [0, h]",
                    "point": "point h", "delay-independent": "all delays",
                    "time-varying": "tau(t) in [0, h]"}[row.kind]
            if row.note.startswith(LOWEST) and "its own point certificate" in row.note:
                kind = "point h (lowest)"
            if row.decay is not None:
                kind = f"decay {fmt_down(Fraction(row.decay), 4)}/s at h"   # never above
            if c is not None and c.extra.get("l2"):
                kind = "L2 gain at h"
            if c is None:
                h, ratio, ver = "not certified", "-", "-"
            elif row.kind == "delay-independent":
                h, ratio, ver = "inf", "1" if ex.delay_independent else "-", "yes"
            else:
                h = fmt_down(row.exact_interval[1])           # never above what is proven
                if "search cap" in row.note:
                    h = ">= " + h
                ratio = "-" if not row_h else f"{row.tau_certified / row_h:.5f}"
                ver = "yes"
            # the lower end of [h1, h], rounded up (still inside the proven interval): the
            # text, and a float >= it whose %.8g is that text
            lower = (fmt_up(row.exact_interval[0]) if c is not None and c.kind == "range"
                     and c.factors[0] > 0 else None)
            if not row.applies:
                ver = "yes*"
            out.append({"criterion": row.label, "kind": kind, "h": h, "exact": row_text,
                        "ratio": ratio, "verified": ver, "solves": row.solves,
                        "seconds": row.seconds, "note": row.note,
                        "from": None if lower is None else float_up(Fraction(lower)),
                        "from_text": lower, "row": row})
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
    kinds_asked = tuple(kinds)
    rate, rate_applies, rate_note = _rate(rate, file_tv)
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
        tv_rows = _time_varying(system, rate, exact, cap, solver, rtol, file_tv)
        if not rate_applies:
            tv_rows = [replace(r, applies=False, note=f"assumed by --rate, not the file's bound "
                                                      f"(see the note): {r.note}")
                       for r in tv_rows]
        add(tv_rows)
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
            if default and _tight_already(rows, kind, exact, c_max):
                finished.append(1)
                tight.append(f"{_row_label(method, order)} ({kind})")
                continue
            row = _search(system, method, order, kind, exact, cap, solver, rtol)
            if isinstance(row, tuple):
                row, done["lowest"] = row
                add([row, done["lowest"]])
            else:
                add([row])
            done[kind] = row
        _merge_lowest(done, rows)
    if default and file_tv is None and kinds and _covering(rows, file_tv, full=False) is None:
        escalated = _escalate(system, exact, cap, solver, rtol, kinds)
        for row in escalated:
            add([row])
        if escalated:
            notes.append("the nominal delay lies in a stability window the default orders do "
                         "not certify: Bessel-Legendre orders raised to "
                         f"N={escalated[-1].order} (at most N={max(ESCALATION)}, while n (N + 1) <= "
                         f"{ESCALATION_SIZE} for n states)")
    add(_other_windows(system, rows, exact, cap, solver, rtol, kinds))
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
    consensus = _consensus_mode(source, system, file_tv, explicit, cap)
    nominal_by = _covering(rows, file_tv, full=False)
    full_by = _covering(rows, file_tv, full=True)
    disagreement_by = None
    if consensus is not None:
        # the reduced rows prove the disagreement only; the verdict on the file needs the
        # consensus mode too (or the explicit certificate, which covers the whole state)
        disagreement_by = nominal_by
        if full_by is not None:
            nominal_by = full_by
        elif not consensus.converges:
            nominal_by = None
    elif full_by is not None:
        nominal_by = full_by
    if rate_note and not rate_applies and "time-varying" in kinds_asked:
        notes.append(rate_note)
    if decay_note:
        notes.append(decay_note)
    if tight:
        notes.append(f"{', '.join(tight)}: not searched, since a lower order already "
                     f"certifies within {TIGHT:g} (relative) of the exact margin; ask for it "
                     "with --method")
    if skipped:
        what = " for the disagreement" if system.reduction == "disagreement" else ""
        notes.append(f"{', '.join(skipped)}: not searched, since every constant delay is "
                     f"already certified{what} (delay-independent); ask for one with --method")
    return Report(system.name, system, c_max, exact, tuple(rows), nominal_by is not None,
                  nominal_by, time.perf_counter() - t_start, tuple(notes), consensus,
                  disagreement_by)


#: Bessel-Legendre orders tried, in turn, when the default table leaves a nominal delay
#: that the exact analysis calls stable uncertified (windows far from 0 need high orders),
#: while n (N + 1) <= ESCALATION_SIZE.
ESCALATION, ESCALATION_SIZE = (4, 6, 8), 40


def _escalate(system, exact, cap, solver, rtol, kinds) -> list[Row]:
    """Rows of higher Bessel-Legendre orders for the nominal delay's window, up to the first
    that certifies the nominal delay (a range covering it, else a point there)."""
    home = _home(exact)
    if home is None or not (home[0] <= 1 and (home[1] is None or 1 < home[1])):
        return []                  # the nominal delay is not stable: nothing to certify
    out = []
    for order in ESCALATION:
        if system.n * (order + 1) > ESCALATION_SIZE:
            break
        for kind in ("range", "point"):
            if kind not in kinds:
                continue
            row = _search(system, "bessel-legendre", order, kind, exact, cap, solver, rtol)
            row = row[0] if isinstance(row, tuple) else row
            out.append(row)
            if _covering([row], None, full=False) is not None:
                return out
    return out


def _other_windows(system, rows, exact, cap, solver, rtol, kinds) -> list[Row]:
    """A range certificate inside each exact stability window other than the nominal
    delay's (at most `MAX_OTHER_WINDOWS`, nearest first), by the strongest delay-dependent
    criterion the table ran: the stability set is a union of windows, and each is certified
    on its own."""
    home = _home(exact)
    windows = [w for w in _sound_intervals(exact) if w != home]
    ran = [(r.method, r.order) for r in rows if r.window is not None and r.kind in ("range", "point")
           and r.decay is None and r.method in ("jensen", "wirtinger", "bessel-legendre")]
    if not windows or not ran or "range" not in kinds and "point" not in kinds:
        return []
    method, order = max(ran, key=lambda mo: (mo[0] == "bessel-legendre", mo[0] == "wirtinger",
                                             mo[1] or 0))
    windows.sort(key=lambda w: abs(w[0] - home[0]))
    return [_search(system, method, order, "range", exact, cap, solver, rtol, window=w)
            for w in windows[:MAX_OTHER_WINDOWS]]


def _covering(rows, file_tv, full: bool) -> str | None:
    """The widest certificate covering the nominal delay (factor 1), described; ``full``:
    among the certificates of the whole state (the explicit one), else among the others."""
    by, widest = None, None
    for row in rows:
        c = row.certificate
        if c is None or not row.applies or (row.method == "consensus-explicit") != full:
            continue
        if c.extra.get("l2"):
            continue           # a gain bound: its claim is the gain (a decay row's implies stability)
        lo, hi = c.factors
        if row.kind == "delay-independent":
            if file_tv is not None:
                continue       # every *constant* delay: not a time-varying one
            return f"{row.label}: every constant delay"
        if file_tv is not None and row.kind != "time-varying":
            continue           # a time-varying delay needs a time-varying certificate
        covers = (row.kind in ("range", "time-varying") and lo <= 1 <= hi) or \
            (row.kind == "point" and lo == hi == 1)
        if covers and (widest is None or hi - lo > widest):
            a, b = row.exact_interval
            ends = f"[{'0' if a == 0 else fmt_up(a)}, {fmt_down(b)}] s"
            by, widest = f"{row.label}, {row.kind} {ends}", hi - lo
    return by


def _rate(rate, file_tv):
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


def _is_network(source) -> bool:
    from ..raw_system import RawSystem
    spec = getattr(source, "spec", None)
    return spec is not None and not isinstance(spec, RawSystem)


def _consensus_mode(source, system, file_tv, explicit, cap) -> ConsensusMode | None:
    """The consensus mode's own analysis (see `ConsensusMode`), None without one."""
    if system.reduction != "disagreement":
        return None
    from ..dde import LinearDDE
    from ..spectrum import ABSCISSA_TOL, rightmost_roots
    from .system import fmpq_of
    if system.original is None:         # a reduced CertSystem given without its original
        return ConsensusMode(system.consensus_dimension, False, "unknown", False)
    C, A_C, Bs_C = consensus_block(system)
    dim, network = C.shape[1], _is_network(source)
    explicit_ok = (explicit is not None and explicit.certificate is not None and file_tv is None)
    if all(v == 0 for M in [A_C, *Bs_C] for v in M.ravel()):
        return ConsensusMode(dim, network, "constant", True, True, None, ((0.0, None),))
    if file_tv is not None:
        # c_i' = sum_k b_ki (c_i(t - tau_k(t)) - c_i(t)) with b_ki >= 0 (every B_C,k diagonal
        # and nonnegative; A_C = -sum B_C,k): c_i(t) is a convex combination of its past
        # values, so |c_i| never exceeds its initial bound, for every time-varying delay
        diagonal = all(B[i, j] == 0 if i != j else B[i, i] >= 0
                       for B in Bs_C for i in range(dim) for j in range(dim))
        return ConsensusMode(dim, network, "bounded" if diagonal else "time-varying", diagonal)
    # zero root semisimple iff Delta'(0) = I + sum_k c_k B_C,k is nonsingular: exactly
    D = fmpq_of(_eye(dim))
    for c, B in zip(system.delays, Bs_C):
        D = D + fmpq_of(B * c)
    semisimple = D.det() != 0
    block = LinearDDE.from_matrices(A_C.astype(float), [(B.astype(float), float(c))
                                                        for B, c in zip(Bs_C, system.delays)])
    spectrum = rightmost_roots(block, k=4)
    abscissa = float(spectrum.spectral_abscissa)
    converges = bool(semisimple and abscissa < -ABSCISSA_TOL * spectrum.scale)
    stable = stability_intervals(block, cap, check=False)
    intervals = tuple(stable.intervals_tau())
    if explicit_ok:
        # the explicit certificate is an exact proof for the whole state and every constant
        # delay; the block's numerical spectrum is shown beside it, never overrides it
        return ConsensusMode(dim, network, "explicit", True, semisimple, abscissa, intervals)
    return ConsensusMode(dim, network, "block", converges, semisimple, abscissa, intervals)


def _eye(n):
    out = np.zeros((n, n), dtype=object)
    for i in range(n):
        for j in range(n):
            out[i, j] = Fraction(int(i == j))
    return out


def _tight_already(rows, kind: str, exact, tau_scale: float) -> bool:
    """Whether a row of this kind already certifies within TIGHT of the upper end of the
    nominal delay's exact stability window (the margin when that window starts at 0), so
    that a higher order cannot improve on it by more than the search's tolerance."""
    home = _home(exact)
    if home is None or home[1] is None:
        return False
    lo, hi = home[0] * tau_scale, home[1] * tau_scale
    return any(r.kind == kind and r.certificate is not None and r.decay is None
               and r.window is not None and r.window[0] == lo
               and r.tau_certified is not None and r.tau_certified >= (1 - TIGHT) * hi
               for r in rows)


LOWEST = "lowest delay with a point certificate: "


def _merge_lowest(done: dict, rows: list) -> None:
    """A range certificate [a, b] proves every point in it, so for a system unstable without
    delay the smallest point-certified delay is at most its lower end: then the note says
    so, backed by the range certificate (its lower end printed rounded up, still inside
    [a, b]), in place of the separate lowest-point row."""
    rng, pt, low = done.get("range"), done.get("point"), done.get("lowest")
    if not (rng and pt and rng.certificate and pt.certificate) or rng.certificate.factors[0] == 0:
        return
    a, b = rng.exact_interval
    if low is not None and low.exact_interval[0] <= a:
        return
    shown = fmt_up(a)
    if Fraction(shown) > b:
        shown = fmt_exact(a)
    if low is not None:
        rows.remove(low)
    object.__setattr__(pt, "note", f"{LOWEST}{shown} s (inside the range certificate "
                                   f"[{shown}, {fmt_down(b)}] s)")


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
    dim = source.consensus_dimension
    consensus = (ConsensusMode(dim, _is_network(source), "time-varying", False) if varying else
                 ConsensusMode(dim, _is_network(source), "explicit", True))
    return Report(source.name, system, float(max(num.taus)), exact, tuple(rows), by is not None,
                  by, time.perf_counter() - t_start, (), consensus)


def _time_varying(system, rate, exact, cap, solver, rtol, file_tv) -> list[Row]:
    """The time-varying criteria: the largest h with 0 <= tau(t) <= h certified (for the
    given rate bound, or an unknown rate)."""
    if len(system.delays) != 1:
        return [Row("tv-wirtinger", None, "time-varying", None, 0.0, 0,
                    "time-varying criteria are implemented for one delay only")]
    if file_tv is not None and file_tv[0] > 0:
        return [Row("tv-wirtinger", None, "time-varying", None, 0.0, 0,
                    f"the file's delay has a lower bound {float(file_tv[0]):g} s > 0; the time-varying "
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
            (fmt_exact(Fraction(rate)) if rate is not None else "none (any rate)")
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
               f"L2 gain from d to the {out} <= {fmt_up(Fraction(gamma))} (rounded up; exact "
               f"peak gain {exact:.8g})")


def _of(system: CertSystem) -> str:
    return " of the disagreement" if system.reduction == "disagreement" else ""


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
    alpha = float_down(view.decay[0])         # never above the certified rate
    if alpha > exact_rate:
        raise CertificationError(f"soundness violation: decay rate {alpha} certified above the "
                                 f"exact rate {exact_rate}; a bug in {method}")
    c = Certificate(view, method, order, "point", (Fraction(1), Fraction(1)),
                    (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                    time.perf_counter() - t0, solves[0])
    return Row(method, order, "point", c, time.perf_counter() - t0, solves[0],
               f"best certified decay rate{_of(system)} at the nominal delay: "
               f"{fmt_down(view.decay[0], 6)} 1/s "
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
               f"largest delay with a certified decay rate{_of(system)} "
               f"{fmt_down(Fraction(alpha))} 1/s (exact rate there "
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


def _home(exact):
    """The exact stability window of ray factors holding the nominal delay (factor 1), else
    the first one; None when the system is stable for no delay examined."""
    sound = _sound_intervals(exact)
    home = next(((lo, hi) for lo, hi in sound if lo <= 1 and (hi is None or 1 < hi)), None)
    return home if home is not None else (sound[0] if sound else None)


#: At most this many stability windows besides the nominal delay's get a row of their own.
MAX_OTHER_WINDOWS = 3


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


def _search(system, method, order, kind, exact, cap, solver, rtol, window=None) -> Row:
    """The best certificate of one criterion and kind inside one exact stability window of
    ray factors (default: the nominal delay's, `_home`)."""
    t0 = time.perf_counter()
    params = {} if order is None else {"order": order}
    build = builder(method)
    sound = _sound_intervals(exact)
    home = window if window is not None else _home(exact)
    if home is None:
        return Row(method, order, kind, None, time.perf_counter() - t0, 0,
                   "unstable for every delay examined: nothing to certify")
    lo_bound, hi_bound = home
    c_max = float(system.tau_max)
    shown = (lo_bound * c_max, None if hi_bound is None else hi_bound * c_max)

    def row(*args, **kw):
        return Row(method, order, kind, *args, window=shown, **kw)
    top = cap if hi_bound is None else hi_bound
    label = f"{method}{'' if order is None else f' N={order}'}"
    if kind == "point":
        cert = Certifier(system, build, 1, solver, params)

        def at(r):
            return cert.attempt([rational(r)])
        top_r = top * (1 - 1e-9) if hi_bound is not None else top
        if lo_bound == 0:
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
        note = ""
        lowest = None
        if lo_bound > 0:
            # unstable without delay: the smallest delay with a point certificate too, kept
            # as a certificate of its own (the note is backed by it, and --out writes it)
            low = approach(lambda x: cert.attempt([rational(x, down=False)]), float(r),
                           lo_bound, rtol)
            if low is not None and low.points[0] < r:
                p = low.points[0]
                check_sound(label, float(p), float(p), sound)
                lc = Certificate(system, method, order, "point", (p, p),
                                 (Piece(low.points, low.values, low.margin, low.solver),), True,
                                 solver, 0.0, 0)
                lowest = row(lc, 0.0, 0, f"{LOWEST}{fmt_exact(p * system.tau_max)} s (its "
                                         "own point certificate)")
        c = Certificate(system, method, order, "point", (r, r),
                        (Piece(best.points, best.values, best.margin, best.solver),), True, solver,
                        time.perf_counter() - t0, cert.solves)
        if hi_bound is None and float(r) >= top * (1 - 1e-6):
            note = (note + "; " if note else "") + "reached the search cap tau_max (the exact margin is infinite)"
        found = row(c, time.perf_counter() - t0, cert.solves, note)
        return found if lowest is None else (found, lowest)
    # range: pieces [r_0, r_1], [r_1, r_2], ... from the lower end of the exact interval
    cert = Certifier(system, build, 2, solver, params)
    if lo_bound == 0:
        start = Fraction(0)
    else:
        # a window away from 0: start at a point certificate inside it (the nominal delay
        # first), and extend the range both ways from there
        point = Certifier(system, build, 1, solver, params)
        upper = top if hi_bound is not None else min(top, 2 * lo_bound + 1)
        seed = _seed(lambda r: point.attempt([rational(r)]), lo_bound, upper)
        cert.solves += point.solves
        if seed is None:
            return row(None, time.perf_counter() - t0, cert.solves, "not certified")
        start = rational(seed[0])
    pieces: list[Piece] = []
    lo_r = start
    for _ in range(MAX_PIECES):
        base = lo_r

        def at(r, base=base):
            return cert.attempt([base, rational(r)])
        # from a base > 0 the search runs over (base, top]: its lower end is the base itself
        # (the piece [base, base] is the point already proven), never below it
        best = largest(at, top * (1 - 1e-9) if hi_bound is not None else top,
                       lo=float(base) if base > 0 else None, rtol=rtol,
                       open_top=hi_bound is not None and base == 0)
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
        return row(None, time.perf_counter() - t0, cert.solves, "not certified")
    factors = (pieces[0].points[0], pieces[-1].points[-1])
    check_sound(label, float(factors[0]), float(factors[1]), sound)
    c = Certificate(system, method, order, "range", factors, tuple(pieces), True, solver,
                    time.perf_counter() - t0, cert.solves)
    note = ("reached the search cap tau_max (the exact margin is infinite)"
            if hi_bound is None and float(factors[1]) >= top * (1 - 1e-6) else "")
    return row(c, time.perf_counter() - t0, cert.solves, note)
