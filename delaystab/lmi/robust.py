"""Robust certificates: one Lyapunov–Krasovskii functional for the whole uncertainty box of
a file, found by an SDP over the box's vertices and proven by the kernel
(`delaystab.kernel.robust`, whose docstring is the theorem and its proof).

`robust_system` turns an `delaystab.symbolic.uncertain.UncertainDDE` into the kernel's exact
model: A(theta) and B_k(theta) as monomials of the matrix parameters (refused when a
parameter enters non-affinely, i.e. a monomial has a parameter squared, or a coefficient is
irrational), one delayed term per distinct delay, each delay tau_k in [0, r c_k] with c_k the
upper end of its interval. `certify_robust` finds the largest factor r at which the
vertex LMIs are feasible and proven (bisection, `delaystab.lmi.search.largest`): r >= 1
certifies the file's box, and r c_k is the certified robust bound of each delay. Beside it
the worst case found by the exact analysis (`delaystab.exact_analysis.worst_case`).

The vertex count is 2^m for the m uncertain matrix parameters (the uncertain delays add no
vertex: the functional's delay bounds cover each whole interval [0, h_k]); each vertex is
one block of (K + 2) n rows, K the delayed terms and n the states. A system with a zero
root for every delay (a network's consensus mode, no agent pinned) is not certified: the
functional proves asymptotic stability of every point.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import sympy as sp

from ..errors import NotCertifiable
from ..kernel import robust_check, robust_format, robust_program, RobustSystem
from .search import Certifier, largest

#: relative tolerance of the certified factor's bisection
RTOL = 1e-3
#: the factor searched up to when the worst case found has no finite margin
R_MAX = 100.0


@dataclass(frozen=True)
class RobustReport:
    """A robust certification.

    factor: the largest r certified (None: none), delays tau_k in [0, r c_k].
    box_certified: r >= 1, the file's whole box.
    bounds: per delayed term (label, certified upper bound [s]).
    certificate: the JSON certificate at the largest r (None without one).
    theorem: the kernel's theorem of it.
    worst: the worst case found (`WorstCase`, a margin), or None.
    vertices: 2^m; seconds: the certification's wall time (the worst case's its own).
    refused: the reason nothing could be certified (one line), or None.
    """

    name: str
    factor: Fraction | None
    box_certified: bool
    bounds: tuple
    certificate: dict | None
    theorem: dict | None
    worst: object
    vertices: int
    seconds: float
    refused: str | None = None
    solves: int = 0

    @property
    def ok(self) -> bool:
        return self.box_certified

    @property
    def certified_margin(self) -> float | None:
        """The certified robust bound of the largest delay [s]."""
        return max((h for _, h in self.bounds), default=None)

    @property
    def gap(self) -> float | None:
        """certified / worst found (1 is the best: no gap), None when either is missing."""
        w = None if self.worst is None else self.worst.value
        c = self.certified_margin
        if c is None or w is None:
            return None
        if math.isinf(c):
            return 1.0                  # every delay certified: nothing above it to find
        if not math.isfinite(w):
            return None                 # no finite worst case: certified up to the factor searched
        return c / w

    def to_text(self) -> str:
        lines = [f"Robust certificate: {self.name}"]
        if self.refused:
            lines.append(f"  not certified: {self.refused}")
        elif self.theorem:
            lines.append("  theorem: " + self.theorem["statement"])
        worst = "-" if self.worst is None else (
            "inf" if math.isinf(self.worst.value) else f"{self.worst.value:.6g} s")
        cert = "-" if self.certified_margin is None else "every delay" if math.isinf(
            self.certified_margin) else f"{self.certified_margin:.6g} s"
        ratio = "-" if self.gap is None else f"{self.gap:.3f}"
        lines.append(f"  {'certified tau_max':>18} {'worst found':>12} {'ratio':>6} "
                     f"{'vertices':>8} {'time':>7}")
        lines.append(f"  {cert:>18} {worst:>12} {ratio:>6} {self.vertices:>8} "
                     f"{self.seconds:>6.1f}s")
        lines.append("  the file's box: " + ("certified" if self.box_certified
                                             else "NOT certified"))
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {"name": self.name, "box_certified": self.box_certified,
                "status": "certified" if self.box_certified else "not certified",
                "factor": None if self.factor is None else str(self.factor),
                "bounds": [{"label": lab, "max": None if math.isinf(h) else h}
                           for lab, h in self.bounds],
                "certified_margin": None if self.certified_margin is None or math.isinf(
                    self.certified_margin) else self.certified_margin, "gap": self.gap,
                "worst": None if self.worst is None else self.worst.to_json(),
                "vertices": self.vertices, "seconds": self.seconds, "solves": self.solves,
                "refused": self.refused,
                "theorem": None if self.theorem is None else self.theorem["statement"]}


def robust_system(u) -> RobustSystem:
    """The kernel's exact model of ``u`` (`NotCertifiable` when a parameter enters
    non-affinely or a coefficient is irrational)."""
    params = u.uncertainty.matrix_parameters
    dep = u.dependence
    if not dep.multi_affine:
        raise NotCertifiable("A or B_k is not affine in " + ", ".join(
            n for n, ok in dep.affine.items() if not ok) + " (a parameter enters squared or "
            "worse): the vertices would not prove the box")
    symbols = [p.symbol for p in params]
    n = u.n_states
    mats = [_monomials(M, symbols, n) for M in u.matrices]
    c = tuple(Fraction(int(hi.p), int(hi.q)) for _, hi in u.delay_bounds)
    labels = tuple(_label(u, k) for k in range(len(c)))
    return RobustSystem(n, tuple(p.name for p in params),
                        tuple(Fraction(int(p.lo.p), int(p.lo.q)) for p in params),
                        tuple(Fraction(int(p.hi.p), int(p.hi.q)) for p in params),
                        mats[0], tuple(mats[1:]), c, labels)


def _label(u, k: int) -> str:
    name = u.delay_names[k]
    if name is not None:
        return u.uncertainty.by_name(name).label
    return f"tau_{k + 1} (known, {u.symbolic.terms[k].delay.label()} s)"


def _monomials(M, symbols, n) -> tuple:
    """[(names, Fraction matrix)] of a sympy matrix multi-affine in ``symbols``."""
    out: dict[tuple, np.ndarray] = {}
    for i in range(n):
        for j in range(n):
            v = sp.expand(M[i, j])
            if v == 0:
                continue
            poly = sp.Poly(v, *symbols) if symbols else None
            terms = poly.terms() if poly is not None else [((), v)]
            for powers, coeff in terms:
                if any(p > 1 for p in powers):
                    raise NotCertifiable(f"entry [{i}][{j}] is not affine in each parameter")
                if not coeff.is_Rational:
                    raise NotCertifiable(f"entry [{i}][{j}] has an irrational coefficient "
                                         f"({coeff}): the kernel proves rational models")
                key = tuple(s.name for s, p in zip(symbols, powers) if p)
                if key not in out:
                    out[key] = np.full((n, n), Fraction(0), dtype=object)
                out[key][i, j] += Fraction(int(coeff.p), int(coeff.q))
    return tuple(out.items())


def _certificate(system: RobustSystem, r: Fraction, values: dict, name: str) -> dict:
    def rows(M):
        return [[str(v) for v in row] for row in M]
    return {
        "format": robust_format, "name": name,
        "box": [{"name": nm, "lo": str(a), "hi": str(b)}
                for nm, a, b in zip(system.names, system.lo, system.hi)],
        "delays": [{"label": lab, "bound": str(c)} for lab, c in zip(system.labels, system.c)],
        "model": {"n": system.n,
                  "A": [{"monomial": list(m), "matrix": rows(C)} for m, C in system.A],
                  "B": [[{"monomial": list(m), "matrix": rows(C)} for m, C in b]
                        for b in system.B]},
        "factor": None if r is None else str(r),
        "decision": {k: np.asarray(v, dtype=float).tolist() for k, v in values.items()}}


def certify_robust(u, *, worst=None, solver: str = "auto", rtol: float = RTOL
                   ) -> RobustReport:
    """The largest certified factor r of the file's delay bounds over its whole box, the
    certificate there (proven by the kernel before it is returned) and the comparison with
    ``worst`` (a `WorstCase` margin, or None)."""
    t0 = time.perf_counter()
    vertices = 2 ** len(u.uncertainty.matrix_parameters)
    if not u.symbolic.terms:
        return _refused(u, "the system has no delayed term", worst, vertices, t0)
    try:
        system = robust_system(u)
    except NotCertifiable as err:
        return _refused(u, str(err), worst, vertices, t0)
    nominal = u.at({})
    S = nominal.A + sum(t.B for t in nominal.terms)
    sv = np.linalg.svd(S, compute_uv=False)
    if sv.min() <= 1e-9 * max(1.0, sv.max()):
        cert, reason = _lasalle(u, system)
        if cert is None:
            return _refused(u, "a zero characteristic root for every delay (a consensus mode: "
                            "no agent pinned, or A + sum B_k singular) and " + reason,
                            worst, vertices, t0)
        checked = robust_check(cert)                 # the kernel's own reading and proof
        if not checked.verified:
            return _refused(u, "a consensus mode, and the kernel did not prove the explicit "
                            "certificate (" + ", ".join(checked.failed[:3]) + ")", worst,
                            vertices, t0)
        bounds = tuple((lab, math.inf) for lab in system.labels)
        return RobustReport(u.name, None, True, bounds, cert, checked.theorem, worst,
                            vertices, time.perf_counter() - t0, None, 0)
    certifier = Certifier(system, robust_program, npoints=1, solver=solver)
    c_max = max(system.c)
    if c_max == 0:
        return _refused(u, "every delay bound is 0", worst, vertices, t0)
    hi = R_MAX
    if worst is not None and math.isfinite(worst.value):
        hi = min(R_MAX, worst.value / float(c_max))     # nothing is certified beyond it
    best = largest(lambda r: certifier.attempt([Fraction(r)]), max(hi, 1e-6), rtol=rtol,
                   open_top=worst is not None and math.isfinite(worst.value))
    if best is None or not best.verified:
        return RobustReport(u.name, None, False, (), None, None, worst, vertices,
                            time.perf_counter() - t0, "the vertex LMIs are infeasible or "
                            "not proven at every factor tried", certifier.solves)
    r = best.points[0]
    cert = _certificate(system, r, best.values, u.name)
    checked = robust_check(cert)                     # the kernel's own reading and proof
    if not checked.verified:
        return RobustReport(u.name, None, False, (), None, None, worst, vertices,
                            time.perf_counter() - t0, "the kernel did not prove the "
                            "certificate (" + ", ".join(checked.failed[:3]) + ")",
                            certifier.solves)
    bounds = tuple((lab, float(r * c)) for lab, c in zip(system.labels, system.c))
    return RobustReport(u.name, r, r >= 1, bounds, cert, checked.theorem, worst, vertices,
                        time.perf_counter() - t0, None, certifier.solves)


def _lasalle(u, system: RobustSystem):
    """(the ``measurement-lasalle`` certificate, None) for a cross-coupled network whose
    only matrix parameters are measurement gain errors, or (None, why not): the explicit
    certificate of the nominal system, D_k the block row sums of B_k0 (each agent's degree
    in the links of delay k), in the coordinates y = Delta x (`delaystab.kernel.robust`)."""
    spec = u.symbolic.spec
    params = u.uncertainty.matrix_parameters
    if getattr(spec, "scheme", None) != "cross-coupled" or \
            any(p.kind != "measurement" for p in params):
        return None, ("the robust consensus certificate covers measurement gain errors on a "
                      "cross-coupled network only (pin an agent for the vertex functional)")
    n = spec.dof
    masks = [[spec.index(p.name[len("delta["):-1]) * n + k for k in range(n)] for p in params]
    Ds = []
    for b in system.B:
        B0 = dict(b).get((), np.full((system.n, system.n), Fraction(0), dtype=object))
        D = np.full(B0.shape, Fraction(0), dtype=object)
        for i in range(system.n // n):
            rows = slice(i * n, (i + 1) * n)
            D[rows, rows] = sum((B0[rows, j * n:(j + 1) * n] for j in range(system.n // n)),
                                np.full((n, n), Fraction(0), dtype=object))
        Ds.append(D)
    cert = _certificate(system, None, {}, u.name)
    del cert["factor"]
    cert["functional"] = "measurement-lasalle"
    cert["decision"] = {"masks": masks, "D": [[[str(v) for v in row] for row in D]
                                              for D in Ds]}
    return cert, None


def _refused(u, reason, worst, vertices, t0) -> RobustReport:
    return RobustReport(u.name, None, False, (), None, None, worst, vertices,
                        time.perf_counter() - t0, reason)


def certify_file(spec, *, solver: str = "auto") -> RobustReport:
    """``delaystab certify --robust``: the uncertain error DDE of ``spec`` (a file stating
    uncertainty; `SpecError` otherwise), the worst case found (its delay margin) and the
    robust certificate beside it."""
    from ..exact_analysis.worst_case import worst_margin
    from ..symbolic.uncertain import derive_uncertain
    u = derive_uncertain(spec)
    return certify_robust(u, worst=worst_margin(u), solver=solver)


def write_certificate(report: RobustReport, path) -> bool:
    """Write the report's certificate (JSON) to ``path``; False, writing nothing, when there
    is none (no file claims what was not proven)."""
    from ..jsonio import dumps
    if report.certificate is None:
        return False
    with open(path, "w", encoding="utf-8") as out:
        out.write(dumps(report.certificate) + "\n")
    return True


def is_robust_file(path) -> bool:
    """Whether ``path`` holds a robust certificate (its ``format``), read strictly; False for
    anything else (the bundle reader then says what is wrong with it)."""
    from ..jsonio import load
    from ..errors import SpecError
    try:
        data = load(path, what="a JSON certificate file")
    except SpecError:
        return False
    return isinstance(data, dict) and data.get("format") == robust_format


@dataclass(frozen=True)
class RobustVerification:
    """``delaystab verify`` of a robust certificate: the kernel's `RobustResult` and, with a
    model file, whether the certificate is about it (its box, every matrix, delay bounds
    covering the file's intervals)."""

    file: str
    result: object
    about: bool | None
    mismatch: str | None = None

    @property
    def ok(self) -> bool:
        return self.result.verified and self.about is not False

    def to_text(self, verbose: bool = False) -> str:
        lines = [f"{self.file}: robust certificate " + (
            "PROVEN" if self.result.verified else "NOT proven (" + ", ".join(
                self.result.failed[:3]) + ")")]
        if self.result.verified:
            lines.append("  theorem: " + self.result.theorem["statement"])
        if self.about is False:
            lines.append(f"  NOT about the model file: {self.mismatch}")
        elif self.about:
            lines.append("  about the model file: its box, every matrix exactly, its delays")
        lines.append(f"{int(self.ok)}/1 certificates proven")
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {"file": self.file, "ok": self.ok, "verified": self.result.verified,
                "failed": list(self.result.failed), "about_model": self.about,
                "mismatch": self.mismatch, "theorem": self.result.theorem}


def verify_robust(path, model=None, *, values: dict | None = None) -> RobustVerification:
    """Re-check a robust certificate with the kernel alone; with ``model`` (a file) require
    it to be that file's: the same box, the same monomial model exactly, and each delay bound
    r c_k at least the upper end of the file's interval."""
    from ..errors import SpecError
    from ..jsonio import load
    from ..kernel import FormatError
    data = load(path, what="a JSON certificate file")
    try:
        result = robust_check(data)
    except FormatError as err:
        raise SpecError(str(err), file=str(path)) from None
    if model is None:
        return RobustVerification(str(path), result, None)
    from ..spec.network_file import load as load_spec, with_values
    from ..symbolic.uncertain import derive_uncertain
    try:
        system = robust_system(derive_uncertain(with_values(load_spec(model), values or {})))
    except NotCertifiable as err:
        return RobustVerification(str(path), result, False, str(err))
    from ..kernel import robust_read
    stated, r, _ = robust_read(data)
    mismatch = _difference(system, stated, r)
    return RobustVerification(str(path), result, mismatch is None, mismatch)


def _difference(file: RobustSystem, cert: RobustSystem, r: Fraction) -> str | None:
    """Where the certificate's model differs from the file's (None: it is the file's)."""
    if (file.names, file.lo, file.hi) != (cert.names, cert.lo, cert.hi):
        return "the box differs"
    if file.n != cert.n or len(file.B) != len(cert.B):
        return "the system's size or delayed terms differ"

    def same(a, b):
        da = {frozenset(m): C for m, C in a}
        db = {frozenset(m): C for m, C in b}
        keys = set(da) | set(db)
        zero = np.full((file.n, file.n), Fraction(0), dtype=object)
        return all(np.array_equal(da.get(k, zero), db.get(k, zero)) for k in keys)
    if not same(file.A, cert.A) or not all(same(a, b) for a, b in zip(file.B, cert.B)):
        return "a matrix of the model differs from the file's"
    for label, c_file, c_cert in zip(file.labels, file.c, cert.c):
        if r is not None and r * c_cert < c_file:     # r None: every constant delay
            return f"{label}: the certificate covers [0, {r * c_cert}] s, the file up to {c_file} s"
    return None
