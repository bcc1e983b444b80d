"""A robust certificate's model and its check against a file: what ``delaystab verify``
needs of `delaystab.lmi.robust`'s certificates without the solving side (no cvxpy).

`robust_system` turns an `delaystab.symbolic.uncertain.UncertainDDE` into the kernel's exact
model (`delaystab.kernel.robust`): A(theta) and B_k(theta) as monomials of the matrix
parameters, refused (`NotCertifiable`) when a parameter enters non-affinely (a monomial with
a parameter squared) or a coefficient is irrational; each delayed term's bound c_k the upper
end of its interval, and, when a delay is time-varying (a range with a rate, or the network
grammar's ``{max, rate}``), every term's rate (`delaystab.kernel.robust_varying`).
`verify_robust` re-checks a certificate with the kernel alone and, with the file, requires
it to be that file's: the same box, every monomial matrix exactly, delay bounds covering the
file's intervals and rate bounds covering its rates.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import sympy as sp

from ..errors import NotCertifiable
from ..kernel import RobustSystem, robust_check, robust_format
from ..model.uncertainty import UNBOUNDED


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
                        mats[0], tuple(mats[1:]), c, labels, delay_rates(u))


def delay_rates(u) -> tuple:
    """Per delayed term its rate bound (None constant, a Fraction, or ``"unbounded"``), or
    () when every delay is constant: an uncertain delay's `Parameter.rate`, a known
    time-varying delay's ``rate`` (its ``min`` dropped: [0, max] covers it; no rate: any)."""
    out = []
    for t, name in zip(u.symbolic.terms, u.delay_names):
        if name is not None:
            rate = u.uncertainty.by_name(name).rate
        elif t.delay.varying:
            rate = UNBOUNDED if t.delay.rate is None else sp.Rational(t.delay.rate)
        else:
            rate = None
        if rate is not None and rate != UNBOUNDED:
            if not getattr(rate, "is_Rational", False):
                raise NotCertifiable(f"the rate bound {rate} is not a rational number")
            rate = Fraction(int(rate.p), int(rate.q))
        out.append(rate)
    return tuple(out) if any(rate is not None for rate in out) else ()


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
    for k, label in enumerate(file.labels):
        want = file.rates[k] if file.rates else None
        have = cert.rates[k] if cert.rates else None
        if not _covers(have, want):
            return (f"{label}: the file's delay is {_rate_words(want)}, the certificate "
                    f"covers {_rate_words(have)}")
    return None


def _covers(have, want) -> bool:
    """Whether a certificate's rate bound ``have`` covers a file's ``want`` (None constant,
    a Fraction mu, ``"unbounded"``): a constant delay is covered by every rate, a rate mu by
    a rate >= mu or an unbounded one."""
    if want is None or have == UNBOUNDED:
        return True
    return have is not None and want != UNBOUNDED and have >= want


def _rate_words(rate) -> str:
    return ("constant" if rate is None else "time-varying at any rate" if rate == UNBOUNDED
            else f"time-varying with |rate| <= {float(rate):g}")
