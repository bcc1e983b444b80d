"""The crossing-set row of ``delaystab certify``'s table: the exact stability window holding
the nominal delay, proven in the frequency domain (`delaystab.lmi.crossing_set`, checked
by `delaystab.kernel.crossing_set`), beside the Lyapunov-Krasovskii rows.

The row claims a range of ray factors [r1, r2] inside one proven stability window (r1 the
upper end of the enclosure of its lower end, 0 for a window starting at 0 when the system
is stable there, r2 the lower end of the enclosure of its upper end), so it reads like a
range certificate: the table's "certified h", "exact" and "ratio", the verdict's covering of
the nominal delay, and ``--out`` (the whole crossing-set certificate, every window of it).
A window without an end (no crossing at all) is "all delays" for one delay, and a range
capped at the limit for several (the set is along the ray, the delays scaled together).
Where the row does not apply (time-varying delays, a consensus mode without an invariant
complement, delays without a small common base, blocks beyond the kernel's budget) it says
why in one line; the LMI rows still apply.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction

from ..kernel import CROSSING_SET as METHOD
from .result import ClaimKind, Row
from .rounding import fmt_down, fmt_up


@dataclass(frozen=True, eq=False)
class CrossingCertificate:
    """One proven window of a crossing-set certificate, in the shape of a
    `delaystab.lmi.certificate.Certificate` as the table, validate and design read it (the
    window as ``factors``, no pieces, no solver)."""

    system: object
    factors: tuple
    data: dict
    kind: str = "range"
    verified: bool = True
    method: str = METHOD
    order: None = None
    extra: dict = field(default_factory=dict)
    pieces: tuple = ()
    solver: str = ""
    seconds: float = 0.0
    solves: int = 0

    @property
    def interval(self) -> tuple[float, float]:
        """The window's certified delays [s] of the largest delay (floats)."""
        c = float(self.system.tau_max)
        return float(self.factors[0]) * c, float(self.factors[1]) * c

    @property
    def tau_certified(self) -> float:
        return self.interval[1]

    def claim(self) -> str:
        return self.data["theorem"]["statement"]

    def to_json(self) -> dict:
        return self.data


def crossing_row(source, system, exact, proven=None) -> Row:
    """The row for ``system`` (the table's `CertSystem`) of ``source``, its proof compared
    with the table's floating-point stability set ``exact`` (a `DelayStability`);
    ``proven``: a `ProvenSet` already found (`delaystab.exact(..., prove=True)`), used when
    it is the certificate of this system's model up to the same limit."""
    from .crossing_set import prove
    limit = Fraction(exact.scale_max)
    p = proven
    if p is None or p.certificate is None or \
            p.certificate["model"]["sha256"] != system.model.sha256() or \
            Fraction(p.certificate["crossing_set"]["limit"]) != limit:
        t0 = time.perf_counter()
        beyond = _beyond_the_kernel(system)
        if beyond:
            return Row(METHOD, None, ClaimKind.RANGE, None, time.perf_counter() - t0, 0, beyond)
        p = prove(source, limit=limit, analysis=exact, system=system)
    seconds = sum(p.seconds.values())
    if not p.proven:
        return Row(METHOD, None, ClaimKind.RANGE, None, seconds, 0, p.reason)
    pieces = [(lo, hi) for lo, hi, k in p.pieces() if k == 0]
    if not pieces:
        return Row(METHOD, None, ClaimKind.RANGE, None, seconds, 0,
                   "proven: no stability window up to the limit (" + _set(p) + ")")
    home = next(((lo, hi) for lo, hi in pieces if (lo is None or lo[1] < 1) and
                 (hi is None or 1 < hi[0])), pieces[0])
    lo, hi = home
    at_zero = p.theorem["stability_set"]["stable_at_zero"]
    c = system.tau_max
    note = _set(p) + (f" ({len(p.blocks)} rational blocks)" if p.blocks else "")
    if hi is None and lo is None and len(system.delays) == 1 and at_zero:
        cert = CrossingCertificate(system, (Fraction(0), Fraction(0)), p.certificate,
                                   kind="delay-independent")
        return Row(METHOD, None, ClaimKind.DELAY_INDEPENDENT, cert, seconds, 0, note)
    r1 = Fraction(0) if lo is None and at_zero else lo[1] if lo is not None else \
        hi[0] / 10 ** 9 if hi is not None else limit / 10 ** 9
    r2 = limit if hi is None else hi[0]
    window = (0.0 if lo is None else float((lo[0] + lo[1]) / 2 * c),
              None if hi is None else float((hi[0] + hi[1]) / 2 * c))
    return Row(METHOD, None, ClaimKind.RANGE,
               CrossingCertificate(system, (r1, r2), p.certificate), seconds, 0, note,
               window=window, capped=hi is None)


def _beyond_the_kernel(system) -> str | None:
    """Why no crossing-set proof can apply to ``system`` (a `CertSystem`) because every split
    into rational blocks has a block of more states than the kernel proves
    (`delaystab.lmi.rational_blocks.largest_block_at_least`, seconds), or None when that is
    not known (the exact search of `delaystab.lmi.crossing_set.prove`, minutes at 1,000
    states, then decides)."""
    from ..kernel import MAX_STATES
    from .rational_blocks import largest_block_at_least
    if system.n <= MAX_STATES or not system.Bs or \
            any(v is not None for v in system.time_varying):
        return None
    d = largest_block_at_least(system.A, system.Bs, beyond=MAX_STATES)
    if d <= MAX_STATES:
        return None
    return (f"not applicable: every split of the {system.n} states into rational blocks has a "
            f"block of at least {d} states (an irreducible factor of degree {d} of the "
            "characteristic polynomial of A + sum (k+1) B_k modulo a prime), beyond the "
            f"kernel's budget of {MAX_STATES} states per block")


def _set(p) -> str:
    """The proven stability set in words: its windows [s], each end enclosed."""
    c = Fraction(p.theorem["stability_set"]["largest_delay"])
    at_zero = p.theorem["stability_set"]["stable_at_zero"]

    def end(b):
        return f"[{fmt_down(b[0] * c, 12)}, {fmt_up(b[1] * c, 12)}]"
    parts = []
    for i, (lo, hi, k) in enumerate(p.pieces()):
        if k == 0:
            left = ("[0" if at_zero else "(0") if lo is None else f"(a in {end(lo)}"
            right = "inf)" if hi is None else f"b in {end(hi)})"
            parts.append(f"{left}, {right}")
    return "proven stable exactly for the delays " + (" U ".join(parts) or "of no window") + " s"
