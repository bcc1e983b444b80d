"""``delaystab certify``'s table: the criteria's certified delays beside the exact margin.

`certify` runs, for one system, a criterion (or by default the table `DEFAULT`:
delay-independent, Jensen, Wirtinger, Bessel–Legendre of orders 2 and 3) for the requested
kinds of claim (`delaystab.lmi.result.ClaimKind`; the searches are in `delaystab.lmi.claims`):

- ``range``: the delay margin certificate, every constant delay in [0, h] (for a system
  unstable without delay, an interval [h1, h2] around the nominal delay), covered by pieces
  each proven at both of its ends;
- ``point``: the largest single delay h proven (what the literature's tables report);
- ``delay-independent``: every constant delay;

and the plan around them: orders skipped once a claim is tight or every constant delay is
certified, Bessel–Legendre orders raised for a nominal delay far from 0 (`ESCALATION`), one
range per other exact stability window, the decay-rate, L2-gain and time-varying rows, the
consensus mode's own analysis, and the verdict on the nominal delay.

Every certified number is checked against the exact analysis: a certificate beyond the
exact stability set is a bug and raises `CertificationError` instead of being reported.

Size: about 610 lines: the plan of the table (`certify`) is a third of it, the rest the
small steps it uses (a criterion's window rows, escalation, other windows, the verdict's
covering, the consensus mode).
"""

from __future__ import annotations

import time
from dataclasses import replace
from fractions import Fraction

import numpy as np

from ..exact_analysis.crossings import stability_intervals
from ..exact_analysis.analysis import stability_set
from ..errors import CertificationError, NotCertifiable, SpecError
from ..kernel import CRITERIA, EXPLICIT
from .blocks import analysed, structured
from .hierarchy import lower_point, monotone, order_of
from .crossing_rows import crossing_row
from .claims import (LOWEST, best_decay, decay_delay, delay_independent_row, exact_rate,
                     explicit_consensus, l2_gain, rate_bound, search_window,
                     time_varying_rows)
from .result import (ClaimKind, ConsensusMode, CertifyResult, Row, home_window, row_label,
                     sound_intervals)
from .default_table import (DEFAULT, DEFAULT_SEVERAL, QUICK_ROWS, STAND_IN, affordable,
                            agent_stand_in, default_methods, left_out_note)
from .sparsity import table_pattern
from .blocks import program_rows
from .rounding import fmt_down, fmt_exact, fmt_up, rational
from .search import RTOL
from .system import CertSystem, cert_system, consensus_block

__all__ = ["certify", "DEFAULT", "DEFAULT_SEVERAL", "QUICK_ROWS", "default_methods", "TIGHT",
           "ESCALATION", "MAX_OTHER_WINDOWS"]

#: The default table stops raising the order for a kind of claim once a certificate of that
#: kind is within this (relative) of the exact margin.
TIGHT = 1e-4
#: At most this many stability windows besides the nominal delay's get a row of their own.
MAX_OTHER_WINDOWS = 3


def certify(source, *, methods=None, kinds=None, solver: str = "auto",
            tau_max: float | None = None, rtol: float = RTOL, decay: float | None = None,
            rate="file", l2: bool = False, progress=None, exact=None,
            structure: bool = True, thorough: bool = False, sparsity=None,
            budget: float | None = None) -> CertifyResult:
    """Certify a system (`ErrorDDE`, `LinearDDE` or a prepared `CertSystem`).

    Parameters
    ----------
    methods: [(method, order)] (default: `default_table.default_methods`, the hierarchy
        `DEFAULT` cut to the criteria whose matrix inequalities have at most `QUICK_ROWS`
        rows, or all of it when ``thorough``).
    kinds: the claims to search for: ``range``, ``point``, ``time-varying`` (default range and
        point, and time-varying too when the file's delay is time-varying).
    rate: the bound mu on the delay's rate for time-varying claims: a number, None (unknown
        rate), or "file" (the file's, unknown if it gives none).
    l2: also certify a bound on the L2 gain from the forcing d(t) to the state (to the
        disagreement for a consensus mode) at the nominal delay, beside the exact peak gain;
        ``"reference"``: from the reference q_d instead (the tracking gain: d(t) =
        sum_m F_m q_d(t - s_m), seed eqs. 25-27; the certificate's model keeps the F_m).
    tau_max: the largest delay [s] searched when the exact margin is infinite (default the
        larger of 10 s and ten times the nominal delay).
    decay: a decay rate alpha [1/s]: also find the largest delay at which every solution is
        certified to decay like e^{-alpha t}, and the best rate certified at the nominal
        delay. Without it, these two rows are added when the system is stable for every
        delay (then the margin says nothing), with alpha half the exact rate at the nominal
        delay.
    progress: called with (the row just finished, fraction of the planned rows done).
    exact: the exact stability set already computed for this system (a `DelayStability`,
        or an `ExactAnalysis` holding one, e.g. from `delaystab.exact`): used instead of
        computing it again when it is the set of the very system certified (same delays,
        no reduction to the disagreement, examined at least up to the search cap).
    structure: solve a system that decomposes block by block (`delaystab.lmi.blocks`; the
        certificates still prove the whole system); False: one programme for the whole.
    thorough: the default table runs the whole hierarchy, and raises Bessel-Legendre orders
        for a far window, whatever the programmes' size (default: cheap criteria only,
        `default_table`).
    sparsity: ``"agent"``, ``"neighbour"`` (or a `delaystab.lmi.sparsity.AgentBlocks`):
        the range and point rows' decision matrices restricted to one block per agent (and
        neighbouring agents' blocks), `delaystab.lmi.sparsity.table_pattern`.
    budget: the default table's time budget [s] from the start (default
        `delaystab.lmi.anytime.DEFAULT_BUDGET`; 0: the cheap rows only): after the default
        rows, heavier criteria and sparsity patterns are tried while their predicted cost fits
        in what is left, until a range certificate reaches `delaystab.lmi.anytime.TARGET` of
        the exact margin (`delaystab.lmi.anytime.escalate`). Not with ``methods``,
        ``thorough`` (the whole hierarchy, whatever it costs), ``sparsity`` or ``decay``.

    Ctrl-C (KeyboardInterrupt) while the rows are searched returns the table of the rows
    finished so far, each certificate proven, with a note saying so.
    """
    from .anytime import DEFAULT_BUDGET
    with structured(structure):
        return _certify(source, methods, kinds, solver, tau_max, rtol, decay, rate, l2,
                        progress, exact, thorough, sparsity,
                        DEFAULT_BUDGET if budget is None else budget)


def _certify(source, methods, kinds, solver, tau_max, rtol, decay, rate, l2, progress, exact,
             thorough=False, sparsity=None, budget=0.0):
    t_start = time.perf_counter()
    from ..model.switching import refuse_certificate
    refuse_certificate(getattr(source, "spec", source), "certify's table of one system")
    explicit = explicit_consensus(source)
    try:
        system = source if isinstance(source, CertSystem) else cert_system(source)
    except CertificationError as err:
        if explicit is None:
            raise
        if explicit.certificate is None:      # e.g. a directed graph whose in- and
            raise NotCertifiable(             # out-degrees differ (M <= 0 fails)
                f"{err}; the explicit LaSalle certificate does not apply either "
                f"({explicit.note})") from None
        return _lasalle_only(source, explicit, t_start)
    sparsity = table_pattern(sparsity, source, system, methods, kinds, l2, decay)
    sparsity_asked = sparsity is not None
    c_max = float(system.tau_max)
    if tau_max is None:
        tau_max = max(10.0, 10.0 * c_max)
    cap = tau_max / c_max
    proven = getattr(exact, "proven", None)            # an `exact(..., prove=True)`'s set
    exact = _reusable(exact, system, cap) or stability_set(analysed(system), check=False)
    file_tv = next((tv for tv in system.time_varying if tv is not None), None)
    if kinds is None:
        kinds = ("range", "point") + (("time-varying",) if file_tv else ())
    kinds_asked = tuple(kinds)
    rate, rate_applies, rate_note = rate_bound(rate, file_tv)
    default = methods is None
    # the crossing-set row first (the exact set, proven; `crossing_rows`), shown beside the
    # LMI rows and added to them after their plan (it does not make them skip anything)
    crossing = [crossing_row(source, system, exact, proven)] if default else []
    too_large = []
    stand_in = None
    if methods is None:
        methods, too_large = default_methods(system, thorough)
        stand_in = agent_stand_in(source, system, methods, too_large, kinds, sparsity,
                                  thorough, decay)
        if stand_in is not None:
            methods, sparsity = methods + (STAND_IN,), stand_in
            too_large = [mo for mo in too_large if mo != STAND_IN]
    skipped, tight = [], []
    rows = [] if explicit is None else [explicit]
    delay_dependent = [(m, o) for m, o in methods if m != "delay-independent"]
    with_decay = bool(delay_dependent) and (decay is not None or exact.delay_independent) \
        and sparsity is None
    decay_note = None
    if with_decay and decay is None and len(system.delays) > 1:
        # the automatic decay rows: with several delays each search takes minutes
        with_decay = False
        decay_note = ("decay-rate rows not computed by default for several delays (each "
                      "search takes minutes); ask with --decay ALPHA")
    elif with_decay and decay is None and \
            program_rows(system, *_decay_criterion(delay_dependent)) > AUTO_DECAY_ROWS:
        with_decay = False
        decay_note = (f"decay-rate rows not computed by default for {system.n} states (matrix "
                      f"inequalities over {AUTO_DECAY_ROWS} rows: minutes per search); ask with "
                      "--decay ALPHA")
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

    notes = []
    try:
        if "time-varying" in kinds:
            tv_rows = time_varying_rows(system, rate, exact, cap, solver, rtol, file_tv)
            if not rate_applies:
                tv_rows = [replace(r, applies=False, note=f"assumed by --rate, not the file's bound "
                                                          f"(see the note): {r.note}")
                           for r in tv_rows]
            add(tv_rows)
            kinds = tuple(k for k in kinds if k != "time-varying")
        explicit_all = explicit is not None and explicit.certificate is not None
        for method, order in methods:
            if method == "delay-independent":
                if default and explicit_all:
                    # the explicit certificate already covers every constant delay (exactly, in
                    # no time); the LMI would repeat it at a cost growing like n^6
                    finished.append(1)
                    skipped.append(row_label(method, order))
                else:
                    add([delay_independent_row(system, solver)])
                continue
            if default and kinds and any(r.claim is ClaimKind.DELAY_INDEPENDENT
                                         and r.certificate is not None for r in rows):
                # every constant delay is certified: a delay-dependent criterion could only add
                # "certified up to the search cap", at a cost that grows fast with the delays
                finished.extend([1] * len(kinds))
                skipped.append(row_label(method, order))
                continue
            asked = [k for k in kinds if not (default and _tight_already(rows, k, exact, c_max))]
            for kind in kinds:
                if kind not in asked:
                    finished.append(1)
                    tight.append(f"{row_label(method, order)} ({kind})")
            done = window_rows(system, method, order, asked, exact, cap, solver, rtol,
                               start=lower_point(rows, method, order), sparsity=sparsity)
            monotone(done, rows, method, order)
            for kind in asked:
                add([done[kind]] + ([done["lowest"]] if kind == "point" and "lowest" in done else []))
            _merge_lowest(done, rows)
        if default and file_tv is None and kinds and _covering(rows, file_tv, full=False) is None:
            escalated = _escalate(system, exact, cap, solver, rtol, kinds, thorough, too_large)
            for row in escalated:
                add([row])
            if escalated:
                notes.append("the nominal delay lies in a stability window the default orders do "
                             "not certify: Bessel-Legendre orders raised to "
                             f"N={escalated[-1].order} (at most N={max(ESCALATION)}, while "
                             f"n (1 + K N) <= {ESCALATION_SIZE} for n states and K delays)")
        if default and not thorough and budget > 0 and file_tv is None and decay is None \
                and not sparsity_asked and "range" in kinds:
            from .anytime import LADDER, escalate

            def step(label, _):
                if progress is not None:
                    progress(label, min(1.0, (time.perf_counter() - t_start) / budget))
            more, more_notes = escalate(source, system, rows, exact, cap, solver,
                                        t_start + budget, step, proven=crossing)
            for row in more:
                add([row])
            if more or more_notes:          # the anytime note names what is left, and its cost
                notes.extend(more_notes)
                too_large = [mo for mo in too_large if mo not in LADDER]
        add(_other_windows(system, rows, exact, cap, solver, rtol, kinds, sparsity))
        # the L2 and decay rows are those of the criteria the kernel checks such claims of (the
        # Bessel-Legendre family; the coupled criterion has no L2 variant): `_decay_criterion`
        with_l2 = [(m, o) for m, o in delay_dependent if m in CRITERIA and CRITERIA[m].l2]
        if l2:
            method, order = with_l2[-1] if with_l2 else ("bessel-legendre", 2)
            if default and not thorough and not affordable(system, method, order, l2=True):
                finished.append(1)
                notes.append(f"L2-gain row not computed by default ({row_label(method, order)}: "
                             f"matrix inequalities over {QUICK_ROWS} rows); ask with --thorough")
            elif l2 == "reference":
                add(_tracking_rows(source, method, order, solver))
            else:
                add([l2_gain(system, method, order, solver, stability=exact)])
        if with_decay:
            method, order = _decay_criterion(delay_dependent)
            best = best_decay(system, method, order, solver, rtol)
            add([best])
            alpha = decay
            if alpha is None and best.decay:
                alpha = float(rational(0.5 * exact_rate(system, Fraction(1)), digits=3))
            if alpha:
                add([decay_delay(system, method, order, alpha, cap, solver, rtol)])
    except KeyboardInterrupt:
        # Ctrl-C: the rows finished so far (each proven) make the table
        notes.append(f"interrupted (Ctrl-C) after {time.perf_counter() - t_start:.0f} s: the "
                     "table holds the rows finished before it, each certificate proven")
    rows[:0] = crossing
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
    if stand_in is not None:
        notes.append(f"no criterion on the full matrices is affordable at {system.n} states: "
                     f"{row_label(*STAND_IN)} run with one block per agent instead "
                     "(agent-sparse: sound, more conservative; --method M --sparsity "
                     "neighbour is tighter and slower)")
    if too_large and skipped and any(r.claim is ClaimKind.DELAY_INDEPENDENT and
                                     r.certificate is not None for r in rows):
        skipped += [row_label(m, o) for m, o in too_large]   # every delay certified anyway
    elif too_large:
        notes.append(left_out_note([row_label(m, o) for m, o in too_large]))
    if tight:
        notes.append(f"{', '.join(tight)}: not searched, since a lower order already "
                     f"certifies within {TIGHT:g} (relative) of the exact margin; ask for it "
                     "with --method")
    if skipped:
        what = " for the disagreement" if system.reduction == "disagreement" else ""
        by = "the explicit certificate" if explicit_all else "delay-independent"
        notes.append(f"{', '.join(skipped)}: not searched, since every constant delay is "
                     f"already certified{what} ({by}); ask for one with --method")
    contradiction = _contradicted(exact, rows)
    if contradiction:
        notes.append(contradiction)
    return CertifyResult(system.name, system, c_max, exact, tuple(rows), nominal_by is not None,
                         nominal_by, time.perf_counter() - t_start, tuple(notes), consensus,
                         disagreement_by)


def _contradicted(exact, rows) -> str | None:
    """A note when a proven certificate of every constant delay (an exact proof, or an LMI
    proven by the kernel) contradicts a finite spectral margin of the same system: the proof
    stands, so the spectral computation (a crossing it found) is wrong there; None when
    they agree. Certified <= exact must hold; when it cannot, the table says which side is
    proven."""
    if exact is None or exact.delay_independent or not exact.crossings:
        return None
    proven = [r for r in rows if r.certificate is not None and r.applies
              and r.claim is ClaimKind.DELAY_INDEPENDENT]
    if not proven:
        return None
    c = exact.crossings[0]
    return (f"the exact column's finite stability set contradicts the proven certificate of "
            f"every constant delay ({proven[0].label}): the proof stands; the spectral "
            f"computation is wrong here (its first crossing, at {c.scale * exact.tau_scale:.6g} s "
            f"and omega {c.omega:.3g} rad/s, is not real); report it as a bug")


#: The decay-rate rows the table adds by itself (no --decay: a system stable for every delay)
#: run only while their programme has at most this many rows (the seed's network: 24); each
#: is a search of about 20 solves, at 12 states and 48 rows about 80 s.
AUTO_DECAY_ROWS = 24


def _decay_criterion(delay_dependent):
    """The (method, order) of the decay rows: the table's strongest Bessel-Legendre-family
    criterion (the kernel checks decay claims for that family only), order at most 2 (order
    2 is nearly as tight as 3, and twice as fast)."""
    with_decay = [(m, o) for m, o in delay_dependent if m in CRITERIA and CRITERIA[m].decay]
    method, order = with_decay[-1] if with_decay else ("bessel-legendre", 2)
    if CRITERIA[method].orders and order > 2:
        order = 2
    return method, order


#: Bessel-Legendre orders tried, in turn, when the default table leaves a nominal delay
#: that the exact analysis calls stable uncertified (windows far from 0 need high orders),
#: while the functional's state [x; its Legendre moments] has n (1 + K N) <= ESCALATION_SIZE
#: entries (n states, K delays).
ESCALATION, ESCALATION_SIZE = (4, 6, 8), 40


def _escalate(system, exact, cap, solver, rtol, kinds, thorough, too_large) -> list[Row]:
    """Rows of higher Bessel-Legendre orders for the nominal delay's window, up to the first
    that certifies the nominal delay (a range covering it, else a point there); unless
    ``thorough``, up to the first order the default table cannot afford (added to
    ``too_large``)."""
    home = home_window(exact)
    if home is None or not (home[0] <= 1 and (home[1] is None or 1 < home[1])):
        return []                  # the nominal delay is not stable: nothing to certify
    out = []
    for order in ESCALATION:
        if system.n * (1 + len(system.delays) * order) > ESCALATION_SIZE:
            break
        if not thorough and not affordable(system, "bessel-legendre", order):
            too_large.append(("bessel-legendre", order))
            break
        asked = [k for k in ("range", "point") if k in kinds]
        done = window_rows(system, "bessel-legendre", order, asked, exact, cap, solver, rtol)
        out += [done[k] for k in asked]
        if _covering([done[k] for k in asked], None, full=False) is not None:
            return out
    return out


def window_rows(system, method, order, kinds, exact, cap, solver, rtol, start=None,
                sparsity=None) -> dict:
    """{kind: row} of one criterion in the nominal delay's window for the kinds ``range``
    and ``point`` asked (and ``lowest``: the lowest point certificate's row, when there is
    one). The point search runs first, and the range is covered between the point limits
    it found (`search_window`'s ``ends``), so that those limits are searched once."""
    done = {}
    if "point" in kinds:
        row = search_window(system, method, order, "point", exact, cap, solver, rtol,
                            start=start, sparsity=sparsity)
        if isinstance(row, tuple):
            row, done["lowest"] = row
        done["point"] = row
    if "range" in kinds:
        ends = None
        if "point" in done:
            low, top = done.get("lowest"), done["point"].certificate
            ends = (None if low is None else low.certificate.factors[0],
                    None if top is None else top.factors[1])
        done["range"] = search_window(system, method, order, "range", exact, cap, solver, rtol,
                                      ends=ends, sparsity=sparsity)
    return done


def _other_windows(system, rows, exact, cap, solver, rtol, kinds, sparsity=None) -> list[Row]:
    """A range certificate inside each exact stability window other than the nominal
    delay's (at most `MAX_OTHER_WINDOWS`, nearest first), by the strongest delay-dependent
    criterion the table ran: the stability set is a union of windows, and each is certified
    on its own."""
    home = home_window(exact)
    windows = [w for w in sound_intervals(exact) if w != home]
    ran = [(r.method, r.order) for r in rows if r.window is not None
           and r.claim in (ClaimKind.RANGE, ClaimKind.POINT)
           and r.method in CRITERIA and CRITERIA[r.method].hierarchy]
    if not windows or not ran or "range" not in kinds and "point" not in kinds:
        return []
    # the highest of the Bessel-Legendre hierarchy (the criterion with orders above all)
    method, order = max(ran, key=lambda mo: (bool(CRITERIA[mo[0]].orders), order_of(*mo)))
    windows.sort(key=lambda w: abs(w[0] - home[0]))
    return [search_window(system, method, order, "range", exact, cap, solver, rtol, window=w,
                          sparsity=sparsity) for w in windows[:MAX_OTHER_WINDOWS]]


def _reusable(exact, system: CertSystem, cap: float):
    """``exact`` (a `DelayStability`, or a result with one in ``.stability``) when it is the
    stability set of ``system`` itself along the same ray up to ``cap`` at least; else None."""
    exact = getattr(exact, "stability", exact)
    if exact is None or system.reduction != "none":
        return None
    same_ray = tuple(float(c) for c in exact.ray) == tuple(float(c) for c in system.delays)
    return exact if same_ray and exact.scale_max >= cap * (1 - 1e-12) else None


def _covering(rows, file_tv, full: bool) -> str | None:
    """The widest certificate covering the nominal delay (factor 1), described; ``full``:
    among the certificates of the whole state (the explicit one), else among the others."""
    by, widest = None, None
    for row in rows:
        c = row.certificate
        if c is None or not row.applies or (row.method == EXPLICIT) != full:
            continue
        if row.claim is ClaimKind.L2_GAIN:
            continue           # a gain bound: its claim is the gain (a decay row's implies stability)
        lo, hi = c.factors
        if row.claim is ClaimKind.DELAY_INDEPENDENT:
            if file_tv is not None:
                continue       # every *constant* delay: not a time-varying one
            return f"{row.label}: every constant delay"
        if file_tv is not None and row.claim is not ClaimKind.TIME_VARYING:
            continue           # a time-varying delay needs a time-varying certificate
        covers = (row.kind in ("range", "time-varying") and lo <= 1 <= hi) or \
            (row.kind == "point" and lo == hi == 1)
        if covers and (widest is None or hi - lo > widest):
            a, b = row.exact_interval
            ends = f"[{'0' if a == 0 else fmt_up(a)}, {fmt_down(b)}] s"
            if row.claim is ClaimKind.TIME_VARYING and file_tv is not None and file_tv[0] > 0:
                ends += (f", which contains the file's [{fmt_exact(Fraction(file_tv[0]))}, "
                         f"{fmt_exact(Fraction(file_tv[1]))}] s")
            by, widest = f"{row.label}, {row.kind} {ends}", hi - lo
    return by


def _is_network(source) -> bool:
    from ..model.raw_system import RawSystem
    spec = getattr(source, "spec", None)
    return spec is not None and not isinstance(spec, RawSystem)


def _consensus_mode(source, system, file_tv, explicit, cap) -> ConsensusMode | None:
    """The consensus mode's own analysis (see `ConsensusMode`), None without one."""
    if system.reduction != "disagreement":
        return None
    from ..model.dde import LinearDDE
    from ..exact_analysis.spectrum import ABSCISSA_TOL, rightmost_roots
    from .system import fmpq_of
    if system.original is None:         # a reduced CertSystem given without its original
        return ConsensusMode(system.consensus_dimension, False, "unknown", False)
    C, A_C, Bs_C = consensus_block(system)
    dim, network, limit = C.shape[1], _is_network(source), _limit(source)
    explicit_ok = (explicit is not None and explicit.certificate is not None and file_tv is None)
    if all(v == 0 for M in [A_C, *Bs_C] for v in M.ravel()):
        return ConsensusMode(dim, network, "constant", True, True, None, ((0.0, None),), limit)
    if file_tv is not None:
        # c_i' = sum_k b_ki (c_i(t - tau_k(t)) - c_i(t)) with b_ki >= 0 (every B_C,k diagonal
        # and nonnegative; A_C = -sum B_C,k): c_i(t) is a convex combination of its past
        # values, so |c_i| never exceeds its initial bound, for every time-varying delay
        diagonal = all(B[i, j] == 0 if i != j else B[i, i] >= 0
                       for B in Bs_C for i in range(dim) for j in range(dim))
        return ConsensusMode(dim, network, "bounded" if diagonal else "time-varying", diagonal,
                             limit=limit)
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
        return ConsensusMode(dim, network, "explicit", True, semisimple, abscissa, intervals,
                             limit)
    return ConsensusMode(dim, network, "block", converges, semisimple, abscissa, intervals, limit)


def _limit(source):
    """What the kernel's constants mean for the agents (`delaystab.model.limit_set`); None for a
    prepared `CertSystem` (no agents known)."""
    from ..model.limit_set import of
    return None if isinstance(source, CertSystem) else of(source)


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
    home = home_window(exact)
    if home is None or home[1] is None:
        return False
    lo, hi = home[0] * tau_scale, home[1] * tau_scale
    return any(r.claim is ClaimKind(kind) and r.certificate is not None
               and r.window is not None and r.window[0] == lo
               and r.tau_certified is not None and r.tau_certified >= (1 - TIGHT) * hi
               for r in rows)


def _merge_lowest(done: dict, rows: list) -> None:
    """A range certificate [a, b] proves every point in it, so for a system unstable without
    delay the smallest point-certified delay is at most its lower end: then the point row
    says so (`Row.lowest` and its note, a new row in place of the old one), backed by the
    range certificate (its lower end printed rounded up, still inside [a, b]), in place of
    the separate lowest-point row."""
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
    rows[rows.index(pt)] = replace(pt, lowest=shown,
                                   note=f"{LOWEST}{shown} s (inside the range certificate "
                                        f"[{shown}, {fmt_down(b)}] s)")


def _lasalle_only(source, explicit: Row, t_start) -> CertifyResult:
    """The report for a network whose disagreement does not decouple: only the explicit
    certificate applies (a strict LMI on a reduced system would be wrong)."""
    num = source.numeric()
    exact = stability_set(num, check=False)      # block by block, as `exact` computes it
    system = explicit.certificate.system
    note = ("the disagreement does not decouple (consensus subspace not invariant under A and "
            "every B_k): delay-dependent criteria would need a reduction that does not exist")
    rows = [explicit, Row("bessel-legendre", 2, ClaimKind.RANGE, None, 0.0, 0, note)]
    varying = any(t.delay.varying for t in num.terms)
    if varying:
        rows.append(Row("tv-wirtinger", None, ClaimKind.TIME_VARYING, None, 0.0, 0,
                        "the delay is time-varying: the explicit certificate covers constant "
                        "delays only, and the time-varying criteria need the reduction too"))
    by = None if varying else f"{explicit.label}: every constant delay"
    dim = source.consensus_dimension
    consensus = (ConsensusMode(dim, _is_network(source), "time-varying", False,
                               limit=_limit(source)) if varying else
                 ConsensusMode(dim, _is_network(source), "explicit", True, limit=_limit(source)))
    contradiction = _contradicted(exact, rows)
    return CertifyResult(source.name, system, float(max(num.taus)), exact, tuple(rows),
                         by is not None, by, time.perf_counter() - t_start,
                         (contradiction,) if contradiction else (), consensus)


def _tracking_rows(source, method, order, solver):
    """The L2-gain rows from the reference q_d on ``cert_system(source, reference=True)``:
    the Lyapunov-Krasovskii bound (`l2_gain`) and the frequency cover within a slack of the
    exact gain (`delaystab.lmi.frequency_bound`), beside the exact gain."""
    from .claims import io_gain
    from .frequency_bound import frequency_gain
    if isinstance(source, CertSystem):
        raise SpecError("a tracking-gain row needs the derived system (its reference forcing)")
    system = cert_system(source, reference=True)
    exact = io_gain(system)
    return [l2_gain(system, method, order, solver, exact=exact),
            frequency_gain(system, exact, method, order, solver)]
