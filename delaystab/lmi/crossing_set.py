"""The crossing-set certificate found: the exact stability set along the ray of commensurate
delays, written as a certificate the trusted kernel proves (`delaystab.kernel.crossing_set`).

This side is untrusted. It takes the exact system `certify` certifies (`delaystab.lmi.system.
cert_system`: the model, reduced to the disagreement when there is a consensus mode), looks
for rational blocks (`delaystab.lmi.rational_blocks`) so that the proof runs block by block, and
writes the claims: the roots in the right half-plane at r = 0 and just after, and every
crossing frequency (omega, theta) with its direction and root count, as exact enclosures.
The claims come first from the floating-point exact analysis (`delaystab.exact`: the
crossings of `delaystab.exact_analysis.crossings`, omega and theta = omega r h mod 2 pi widened by
`WIDTH`); when the kernel refuses them (a crossing the floating-point analysis merged or
located too coarsely), from the proof's own balls rounded outward (`crossing_set.derive`).
Either way the kernel re-derives everything from the model and must agree, and the stable
intervals the certificate proves must agree with the floating-point analysis's (relative
`AGREE`): a disagreement is a bug of one of them, reported, and nothing is certified.

`prove(dde)` returns a `ProvenSet`: the certificate, the kernel's result, the proven stable
intervals [s] with their ends as enclosures, the time to find and to check.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction

from ..errors import CertificationError, SpecError
from ..jsonio import jsonable

#: relative half-width of the enclosures written from the floating-point analysis
WIDTH = Fraction(1, 10 ** 12)
#: relative agreement required between the proven and the floating-point stable intervals
AGREE = 1e-8
#: significant digits of the enclosures written from the proof's balls
DIGITS = 24


@dataclass(frozen=True, eq=False)
class ProvenSet:
    """What `prove` found.

    Attributes
    ----------
    reason: None when a certificate was written and the kernel proved it, else why not (the
        row does not apply: time-varying delays, a consensus mode without an invariant
        complement, delays without a small common base, a block beyond the kernel's size
        budget; or the proof failed).
    certificate: the certificate (JSON data, format ``delaystab-certificate/2``) or None.
    result: the kernel's `Result` or None.
    blocks: the sizes of the rational blocks the proof used (empty: the system whole).
    seconds: {"find": ..., "check": ...} wall times [s].
    source: where the claims came from: ``floating-point`` or ``proof``.
    tau_scale: the largest nominal delay [s] (a factor r is the largest delay r tau_scale).
    disagreement: the proven set differs from the floating-point one (nothing certified).
    """

    reason: str | None
    certificate: dict | None = None
    result: object = None
    blocks: tuple = ()
    seconds: dict = field(default_factory=dict)
    source: str | None = None
    tau_scale: Fraction = Fraction(1)
    #: the proof and the floating-point analysis disagree (a bug of one of them)
    disagreement: bool = False

    @property
    def proven(self) -> bool:
        return self.reason is None and self.result is not None and self.result.proven

    @property
    def theorem(self) -> dict | None:
        return None if self.result is None else self.result.theorem

    def pieces(self) -> list:
        """[(lo, hi, unstable roots)] in factors r of the proven theorem, each end an exact
        enclosure (lo_lo, lo_hi), lo None for r = 0 and hi None for unbounded."""
        if not self.proven:
            return []

        def end(e):
            return None if e is None else (Fraction(e[0]), Fraction(e[1]))
        return [(None if i == 0 else end(p["from"]), end(p["to"]), p["unstable_roots"])
                for i, p in enumerate(self.theorem["stability_set"]["pieces"])]

    def stable_intervals(self) -> list:
        """The proven stable intervals [s] of the largest delay: [((lo_lo, lo_hi) or None,
        (hi_lo, hi_hi) or None)], floats rounded outward."""
        import math
        s = Fraction(self.tau_scale)

        def end(b):
            return None if b is None else (math.nextafter(float(b[0] * s), -math.inf),
                                           math.nextafter(float(b[1] * s), math.inf))
        return [(end(lo), end(hi)) for lo, hi, k in self.pieces() if k == 0]

    def digits(self) -> str:
        """The proven windows [s] with each end written as its proven digits (the common
        decimal prefix of its enclosure, then "..."), e.g. ``[0, 6.1725813712...)``."""
        def end(b):
            lo, hi = f"{b[0]:.17f}", f"{b[1]:.17f}"
            n = next((i for i, (x, y) in enumerate(zip(lo, hi)) if x != y), len(lo))
            return lo[:n].rstrip(".") + "..."
        at_zero = self.proven and self.theorem["stability_set"]["stable_at_zero"]
        return " U ".join((("[0" if at_zero else "(0") if lo is None else f"({end(lo)}") + ", "
                          + ("inf)" if hi is None else f"{end(hi)})")
                          for lo, hi in self.stable_intervals()) or "none"

    def to_json(self) -> dict:
        return jsonable({"proven": self.proven, "reason": self.reason, "source": self.source,
                         "blocks": list(self.blocks), "seconds": self.seconds,
                         "stable_intervals": [[lo, hi] for lo, hi in self.stable_intervals()],
                         "theorem": self.theorem if self.proven else None})

    def to_text(self) -> str:
        """The proven stability set [s], each end enclosed, and how it was proven."""
        if not self.proven:
            return f"Proven stability set: none ({self.reason})"
        at_zero = self.theorem["stability_set"]["stable_at_zero"]

        def end(b):
            return f"[{b[0]:.16g}, {b[1]:.16g}]"
        parts = [(("[0" if at_zero else "(0") if lo is None else f"(a in {end(lo)}") + ", "
                 + ("inf)" if hi is None else f"b in {end(hi)})")
                 for lo, hi in self.stable_intervals()]
        blocks = f", {len(self.blocks)} rational blocks" if self.blocks else ""
        return (f"Proven stability set (crossing-set certificate, checked by the kernel in "
                f"{self.seconds.get('check', 0):.2f} s{blocks}): "
                + (" U ".join(parts) or "no window") + " s")


def prove(dde, *, limit: Fraction | None = None, structure: bool = True,
          analysis=None, system=None) -> ProvenSet:
    """The crossing-set certificate of ``dde`` (an `ErrorDDE` or `LinearDDE`) along the ray
    of its delays up to the factor ``limit`` (default: the largest delay up to the larger of
    10 s and ten times its nominal value, as `delaystab.exact`), found, checked by the
    kernel and compared with the floating-point analysis ``analysis`` (a `DelayStability`
    of the certified system examined up to ``limit``, computed when not given). ``system``:
    the `delaystab.lmi.system.cert_system` of ``dde`` when already computed."""
    from ..kernel import MAX_MULTIPLE, MAX_STATES, ray
    from .system import cert_system
    t0 = time.perf_counter()
    if getattr(getattr(dde, "spec", None), "is_switching", False):
        return ProvenSet("not applicable: a switching network (the crossing set is one "
                         "system's; the common functional's LMI rows cover switching)")
    try:
        system = system or cert_system(dde)
    except (CertificationError, SpecError) as err:
        return ProvenSet(f"not applicable: {err}")
    if any(v is not None for v in system.time_varying):
        return ProvenSet("not applicable: a time-varying delay (the crossing set is for "
                         "constant delays; the LMI rows cover time-varying ones)")
    tau_scale = system.delays[-1]
    h, multiples = ray(system.delays)
    if max(multiples) > MAX_MULTIPLE:
        return ProvenSet(f"not applicable: the delays' common base h = {h} s makes them "
                         f"multiples up to {max(multiples)} of it (at most {MAX_MULTIPLE}): "
                         "not commensurate on a small base", tau_scale=tau_scale)
    if limit is None:
        limit = Fraction(max(10, 10 * tau_scale)) / tau_scale
    bases = None
    if structure and system.n > 4:
        from .rational_blocks import rational_blocks
        bases = rational_blocks(system.A, system.Bs)
    sizes = tuple(int(T.shape[1]) for T in bases) if bases else ()
    if not bases and system.n > MAX_STATES:
        return ProvenSet(_unsplit(system, structure), tau_scale=tau_scale,
                         seconds={"find": time.perf_counter() - t0})
    if analysis is None:
        analysis = _analysis(system, float(limit))
    claims = _from_analysis(analysis, h)
    found = time.perf_counter() - t0
    out = _certified(system, bases, limit, claims, "floating-point", found, sizes, tau_scale)
    if out.proven or any(w in (out.reason or "") for w in ("not applicable", "the crossing set:")):
        return _agreeing(out, analysis)          # proven, or the proof itself refused
    t0 = time.perf_counter()
    try:
        claims = _from_proof(system, bases, limit)
    except ValueError as err:                   # crossing_set.Refused
        return ProvenSet(f"not proven: {err}", blocks=sizes, tau_scale=tau_scale,
                         seconds=out.seconds)
    out = _certified(system, bases, limit, claims, "proof",
                     found + time.perf_counter() - t0, sizes, tau_scale)
    return _agreeing(out, analysis)


def _unsplit(system, structure: bool) -> str:
    """Why a system of more states than one block may have is not proven: no exact split
    exists (proven), none was found, or none was sought (``structure`` False)."""
    from ..kernel import MAX_STATES
    from .rational_blocks import indecomposable
    why = "blocks not sought (structure off)" if not structure else {
        True: "no exact split exists (only the multiples of I commute with A and every B_k, "
              "computed exactly)",
        False: "no rational split into blocks was found",
        None: "no rational split into blocks was found"}[indecomposable(system.A, system.Bs)]
    return (f"not applicable: {system.n} states in one block, beyond the kernel's budget of "
            f"{MAX_STATES} states per block: {why}")


def _analysis(system, scale_max: float):
    """The floating-point stability set (`delaystab.exact`, decomposed) of the system, None
    when that analysis cannot answer (then the claims come from the proof alone)."""
    from ..errors import DelaystabError
    from ..exact_analysis.analysis import exact
    from .blocks import analysed
    try:
        return exact(analysed(system), roots=1, tau_max=scale_max * float(system.delays[-1]),
                     check=False).stability
    except DelaystabError:
        return None


def _from_analysis(st, h: Fraction):
    """The claims of a `DelayStability`: (n0, c0, [(omega, theta, direction, roots)]) with
    exact enclosures, or None when it is not of that form (incomplete, zero-root events)."""
    import math
    if st is None or not st.complete or any(c.omega <= 0 for c in st.crossings):
        return None
    two_pi = 2 * math.pi
    groups = []
    for c in st.crossings:
        theta = (c.omega * c.scale * float(h)) % two_pi
        if min(theta, two_pi - theta) <= 1e-9 * (1 + c.omega * c.scale * float(h)):
            theta = 0.0
        g = next((g for g in groups if abs(g["omega"] - c.omega) <= 1e-9 * c.omega and
                  abs(g["theta"] - theta) <= 1e-9 * (1 + theta)), None)
        if g is None:
            g = {"omega": c.omega, "theta": theta, "moves": set(), "roots": set()}
            groups.append(g)
        if c.scale > 1e-12:
            g["moves"].add(c.direction)
            g["roots"].add(c.roots)
    if any(len(g["moves"]) != 1 or len(g["roots"]) != 1 for g in groups):
        return None
    at_zero = [c for c in st.crossings if c.scale <= 1e-12]
    c0 = st.unstable_at_zero + sum(c.roots * max(c.direction, 0) for c in at_zero)
    out = []
    for g in groups:
        w, th = Fraction(g["omega"]), Fraction(g["theta"])
        out.append(((w * (1 - WIDTH), w * (1 + WIDTH)),
                    (Fraction(0), Fraction(0)) if th == 0 else
                    (th - WIDTH * (1 + th), th + WIDTH * (1 + th)),
                    g["moves"].pop(), g["roots"].pop()))
    return st.unstable_at_zero, c0, out


def _from_proof(system, bases, limit):
    """The claims from the kernel's own derivation, its balls rounded outward."""
    from ..kernel import ball_bounds as bounds
    from ..kernel import derive_crossings
    proof = derive_crossings(system.A, system.Bs, system.delays, bases, limit)
    out = []
    for c in proof.crossings:
        w, th = bounds(c.omega), bounds(c.theta)
        out.append((_outward(w), (Fraction(0), Fraction(0)) if c.theta.is_zero() else
                    _outward(th), c.direction, c.roots))
    return proof.unstable_at_zero, proof.unstable_after_zero, out


def _outward(b):
    from ..kernel import decimal_outward
    return (Fraction(decimal_outward(b[0], False, DIGITS)),
            Fraction(decimal_outward(b[1], True, DIGITS)))


def certificate(system, bases, limit: Fraction, claims) -> dict:
    """The certificate (JSON data) of the claims (n0, c0, crossings) about ``system``, without
    its theorem (the kernel's check derives it; `_certified` stores it)."""
    from ..kernel import CROSSING_SET, FORMAT
    n0, c0, crossings = claims

    def pair(p):
        return [str(p[0]), str(p[1])]
    data = {"format": FORMAT, "model": system.model.to_json(),
            "criterion": {"method": CROSSING_SET, "order": None, "rate": None},
            "kind": "crossing-set", "pieces": [],
            "crossing_set": {"limit": str(limit), "unstable_at_zero": n0,
                             "unstable_after_zero": c0,
                             "crossings": [{"omega": pair(w), "phase": pair(th),
                                            "direction": d, "roots": k}
                                           for w, th, d, k in crossings]}}
    if system.reduction == "disagreement":
        data["reduction"] = {"W": [[str(v) for v in row] for row in system.original["W"]]}
    if bases:
        data["crossing_set"]["blocks"] = [[[str(v) for v in row] for row in T] for T in bases]
    return data


def _certified(system, bases, limit, claims, source, found, sizes, tau_scale) -> ProvenSet:
    from ..kernel import FormatError, check
    if claims is None:
        return ProvenSet("the floating-point analysis gives no complete crossing list",
                         blocks=sizes, seconds={"find": found}, tau_scale=tau_scale)
    cert = certificate(system, bases, limit, claims)
    t0 = time.perf_counter()
    try:
        result = check(cert)
    except FormatError as err:
        return ProvenSet(f"not proven: the claims are malformed ({err})", blocks=sizes,
                         seconds={"find": found}, tau_scale=tau_scale)
    cert["theorem"] = result.theorem
    seconds = {"find": found, "check": time.perf_counter() - t0}
    failed = next((what for what, ok in result.checks if not ok), None)
    applies = failed is None or "beyond the size budget" not in failed
    return ProvenSet(None if result.proven else
                     f"{'not proven' if applies else 'not applicable'}: {failed}", cert,
                     result, sizes, seconds, source, tau_scale)


def _agreeing(out: ProvenSet, st) -> ProvenSet:
    """``out``, unless its proven stable intervals differ from the floating-point ones."""
    if not out.proven or st is None:
        return out
    proven = out.stable_intervals()
    exact = st.intervals_tau()
    same = len(proven) == len(exact) and all(
        _near(lo, a) and _near(hi, b) for (lo, hi), (a, b) in zip(proven, exact))
    if same:
        return out
    return ProvenSet("not certified: the proven stability set and the floating-point exact "
                     f"analysis disagree (proven {proven}, floating-point {exact}): a bug, "
                     "reported", out.certificate, out.result, out.blocks, out.seconds,
                     out.source, out.tau_scale, disagreement=True)


def _near(end, value) -> bool:
    if end is None or value is None:
        return (end is None) == (value is None) or (end is None and value == 0.0)
    x = 0.5 * (end[0] + end[1])
    return abs(x - value) <= AGREE * max(abs(value), 1e-300) or (value == 0 and abs(x) <= 1e-300)


def with_proof(dde, analysis):
    """The exact analysis ``analysis`` of ``dde`` with its stability set proven (`prove`, on
    the exact system: an `ErrorDDE`'s rationals, a `LinearDDE`'s floats at their binary
    values) in its ``proven``; as it is when it has no stability set along the ray. Raises
    `delaystab.errors.AnalysisError` when the proven set and the analysis disagree."""
    import dataclasses

    from ..errors import AnalysisError
    if analysis.stability is None:
        return analysis
    proven = prove(dde, limit=Fraction(analysis.stability.scale_max), analysis=analysis.stability)
    if proven.disagreement:
        raise AnalysisError(proven.reason)
    return dataclasses.replace(analysis, proven=proven)
