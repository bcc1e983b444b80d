"""Certificates of a switching communication graph: a common Lyapunov-Krasovskii functional
over the modes, for arbitrary switching (`delaystab.kernel.switching`; issue 18).

For each criterion of the hierarchy (Jensen, Wirtinger, Bessel-Legendre N=2) the largest
range [0, h] of the largest delay (all delays scaled together) on which one set of decision
matrices makes every mode's Phi block negative is searched (regula falsi on the factor,
`delaystab.lmi.search.largest`), proven by the kernel, and compared with the exact margins of
the modes alone: switching cannot be stable beyond the smallest of them (every constant
signal is a switching signal), so a certified h above it is a soundness violation. A
switched system may be unstable for arbitrary switching although every mode is stable:
then no common functional exists, and the rows say "not certified". A minimum dwell time
is not used (arbitrary switching covers every dwell time; mode-dependent functionals with a
dwell-time condition are not implemented).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction

from ..status import CertifyStatus
from ..errors import CertificationError, NotCertifiable
from ..model.exact_model import switched_model
from ..kernel import CRITERIA, Model, mode_systems, switched_program
from ..presentation.wording import delay
from .certificate import Certificate, Piece
from .result import row_label
from .rounding import fmt_down
from .search import RTOL, Certifier, largest
from ..model.reduction import ConsensusReduction
from .system import CertSystem

#: the criteria searched, (method, order): those the kernel proves of a switched model
#: (``switched`` in its registry), at their default orders, cheap first
METHODS = tuple((c.name, c.default_order) for c in CRITERIA.values() if c.switched)


@dataclass(frozen=True, eq=False)
class SwitchingRow:
    """One criterion's result: the certified largest delay h [s] (None: not certified) and
    its certificate."""

    method: str
    order: int | None
    tau_certified: float | None
    certificate: Certificate | None
    seconds: float
    solves: int
    note: str = ""
    #: the search stopped at the cap tau_max (every mode stable for every delay examined):
    #: certified up to the cap, printed ">= h" (`delaystab.presentation.wording.delay`)
    capped: bool = False

    def __repr__(self) -> str:
        h = "not certified" if self.tau_certified is None else \
            f"[0, {fmt_down(self.tau_certified)}] s"
        return f"SwitchingRow({self.label}, {h})"

    @property
    def label(self) -> str:
        return row_label(self.method, self.order)


@dataclass(frozen=True, eq=False)
class SwitchingResult:
    """certify on a switching network: per criterion a row, the modes' exact margins [s]
    (each mode alone), the nominal largest delay [s] and whether it is certified."""

    name: str
    modes: int
    nominal_tau: float
    mode_margins: tuple
    rows: tuple
    consensus_dimension: int
    seconds: float
    #: what the shared kernel's constants mean for the agents (`delaystab.model.limit_set`)
    limit: object | None = None

    @property
    def subject(self) -> str:
        """What a certificate proves, in words (a common offset only for consensus)."""
        lim = self.limit
        if not self.consensus_dimension:
            return "asymptotically stable"
        if lim is None or not lim.network or lim.consensus:
            return "the disagreement converges to 0"
        return f"the state converges to the kernel of A + sum B_k: {lim.limit()}"

    def __repr__(self) -> str:
        b = self.best
        return (f"SwitchingResult({self.name[:60]!r}, {self.modes} modes, {len(self.rows)} rows, "
                f"nominal delay {self.nominal_tau:.8g} s "
                f"{'certified' if self.ok else 'NOT certified'}"
                + ("" if b is None else f", best {b.label}: {fmt_down(b.tau_certified)} s")
                + ")")

    @property
    def best(self) -> SwitchingRow | None:
        done = [r for r in self.rows if r.tau_certified is not None]
        return max(done, key=lambda r: r.tau_certified) if done else None

    @property
    def status(self) -> CertifyStatus:
        """CERTIFIED when the best common functional covers the nominal delay."""
        b = self.best
        return CertifyStatus.of(b is not None and b.tau_certified >= self.nominal_tau * (1 - 1e-12))

    @property
    def ok(self) -> bool:
        """``status.ok`` (exit 0)."""
        return self.status.ok

    def to_json(self) -> dict:
        from ..jsonio import jsonable
        return jsonable({"ok": self.ok, "status": str(self.status), "name": self.name,
                         "switching": "arbitrary",
                         "modes": self.modes, "nominal_tau": self.nominal_tau,
                         "mode_margins": list(self.mode_margins),
                         "consensus_dimension": self.consensus_dimension,
                         "limit_set": None if self.limit is None else self.limit.to_json(),
                         "rows": [{"method": r.method, "order": r.order,
                                   "tau_certified": r.tau_certified, "capped": r.capped,
                                   "seconds": r.seconds,
                                   "solves": r.solves, "note": r.note} for r in self.rows],
                         "seconds": self.seconds})

    def to_table(self):
        """certify's table for arbitrary switching as a `delaystab.presentation.tables.Table`:
        criterion, h [s] (every constant delay in [0, h] by a common functional, rounded
        down; None: not certified), capped, solves, seconds."""
        from ..presentation.tables import Column, Table
        return Table(f"{self.name}: certified delays for arbitrary switching (delaystab "
                     "certify)",
                     (Column("criterion", kind="text"),
                      Column("h", "s", rounding="down", latex="$h$"),
                      Column("capped", kind="bool"), Column("solves", kind="integer"),
                      Column("seconds", "s", fixed=2)),
                     tuple((r.label, r.tau_certified, r.capped, r.solves, r.seconds)
                           for r in self.rows))

    def to_text(self) -> str:
        subject = self.subject
        lines = [self.name,
                 f"  {self.modes} modes, switching arbitrarily; nominal delay "
                 f"{self.nominal_tau:.8g} s",
                 "  each mode alone: exact delay margin " + ", ".join(
                     delay(m) for m in self.mode_margins)
                 + " s (a bound for switching: a constant signal is a switching signal)",
                 "", f"  {'criterion':<22} {'common functional: [0, h] [s]':>30}  seconds"]
        for r in self.rows:
            h = "not certified" if r.tau_certified is None else \
                delay(fmt_down(r.tau_certified), capped=r.capped)
            lines.append(f"  {r.label:<22} {h:>30}  {r.seconds:7.2f}")
            if r.note:
                lines.append(f"  {'':<22} {r.note}")
        b = self.best
        if self.ok:
            lines.append(f"Verdict: for every switching signal among the {self.modes} modes the "
                         f"nominal delay is certified: {subject} ({b.label}, every constant "
                         f"delay in [0, {fmt_down(b.tau_certified)}] s).")
        else:
            lines.append("Verdict: the nominal delay is NOT certified for arbitrary switching"
                         + ("" if b is None else f" (certified up to "
                            f"{delay(fmt_down(b.tau_certified), capped=b.capped)} s)")
                         + ": no common Lyapunov-Krasovskii functional found (switching may "
                           "destabilise even when every mode is stable).")
        return "\n".join(lines)


def _reduction(model: Model):
    """(the first mode's reduction, the shared reduction basis W: None without a consensus
    mode): the first mode's
    `ConsensusReduction`, which every mode's matrices must leave invariant (`accepts`)."""
    first = [B for _, B, _ in model.delays]
    red = ConsensusReduction.exactly(model.A, first)
    if red.dimension == 0:
        return red, None
    others = [model.mode(j).A for j in range(model.n_modes)] + \
        [B for j in range(model.n_modes) for _, B, _ in model.mode(j).delays]
    if red.complement is None or not red.accepts(others):
        raise NotCertifiable("the modes have a consensus mode but no common invariant "
                             "complement of it: no reduced certificate of the switching")
    return red, red.complement


def certify_switching(ddes, *, methods=METHODS, solver: str = "auto", tau_max=None,
                      rtol: float = RTOL, name: str = "") -> SwitchingResult:
    """Certify arbitrary switching among the modes ``ddes`` (derived systems with the same
    delays; module docstring)."""
    from ..exact_analysis.analysis import stability_set
    from ..kernel import check
    from .default_table import check_methods
    check_methods(methods, [c.name for c in CRITERIA.values() if c.switched])
    t0 = time.perf_counter()
    model = switched_model(ddes)
    red, W = _reduction(model)
    try:
        systems = mode_systems(model, W, name, cls=CertSystem)
    except ValueError as err:
        raise NotCertifiable(f"no reduced certificate of the switching: {err}") from None
    c_max = float(max(t for t, _, _ in model.delays))
    cap = (tau_max or max(10.0, 10.0 * c_max)) / c_max
    margins = []
    for d in ddes:
        num = d.numeric() if hasattr(d, "numeric") else d
        st = stability_set(num, cap, check=False)
        m = st.delay_margin
        margins.append(math.inf if m is None else float(m))
    top = min(margins) / c_max if math.isfinite(min(margins)) else cap
    rows = []
    for method, order in methods:
        t1 = time.perf_counter()
        crit = CRITERIA[method]
        cert = Certifier(systems, lambda s, ops, crit=crit, order=order: switched_program(
            s, ops, lambda m, o: crit.program(m, o, order)), 2, solver)
        a = largest(lambda r: cert.attempt([Fraction(0), Fraction(r)]), top, rtol=rtol,
                    open_top=math.isfinite(min(margins)))
        if a is None or not a.verified:
            rows.append(SwitchingRow(method, order, None, None, time.perf_counter() - t1,
                                     cert.solves, "no common functional found"))
            continue
        h = float(a.points[-1]) * c_max
        if h > min(margins) * (1 + 1e-9):
            raise CertificationError(f"soundness violation: switching certified up to {h} s, "
                                     f"beyond a mode's exact margin {min(margins)} s")
        c = Certificate(systems[0], method, order, "range", (a.points[0], a.points[-1]),
                        (Piece(a.points, a.values, a.margin, a.solver),), True, a.solver,
                        time.perf_counter() - t1, cert.solves)
        if not check(c.to_json()).proven:          # the kernel's own proof, whole
            rows.append(SwitchingRow(method, order, None, None, time.perf_counter() - t1,
                                     cert.solves, "the certificate failed the kernel's proof"))
            continue
        capped = not math.isfinite(min(margins)) and float(a.points[-1]) >= top * (1 - 1e-6)
        rows.append(SwitchingRow(method, order, h, c, time.perf_counter() - t1, cert.solves,
                                 "certified up to the search cap tau_max" if capped else "",
                                 capped))
    dim = red.dimension
    from ..model.limit_set import of as limit_of            # the modes share the kernel
    return SwitchingResult(name or getattr(ddes[0], "name", ""), model.n_modes, c_max,
                           tuple(margins), tuple(rows), dim, time.perf_counter() - t0,
                           limit_of(ddes[0]) if dim else None)
