"""Imaginary-axis crossings of the characteristic roots along a ray of delays, and from them
the exact stability intervals and delay margin.

The delays are scaled together: tau_k = r * c_k with c_k the system's (nominal) delays and
r >= 0 the *ray factor* (for a single delay, tau = r * c). A root s = j omega (omega > 0) is
on the imaginary axis at factor r iff j omega is an eigenvalue of

    M(phi) = A + sum_k B_k e^{-j phi c_k},   phi = omega r  (the phase per unit delay).

Two independent ways to find every such (phi, omega):

* ``sweep``: the eigenvalues of M(phi) are followed over phi in [0, Phi] (one period
  2 pi / h when the delays are commensurate, c_k = n_k h; by conjugate symmetry half of it
  suffices), with an adaptive grid that is refined wherever an eigenvalue could reach the
  imaginary axis: first-order eigenvalue perturbation bounds |d lambda| <= kappa ||M'|| dphi,
  and where those are too coarse (near the zero root of a consensus mode, whose branch is
  tangent to the axis) a cubic Hermite model of each eigenvalue branch checked at the
  interval's midpoint;
* ``kronecker`` (commensurate delays, small systems): with z = e^{-j phi h}, j omega is an
  eigenvalue of A + sum B_k z^{n_k} and -j omega one of A + sum B_k z^{-n_k}, so the
  polynomial matrix z^n [(A + sum B_k z^{n_k}) (+) (A + sum B_k z^{-n_k})] (Kronecker sum)
  is singular: all candidate z come out of one generalized eigenvalue problem of size
  2 n N^2 (J. Chen, G. Gu, C. N. Nett, "A new method for computing delay margins for
  stability of linear delay systems", Systems & Control Letters 26, 1995).

Every candidate is polished by Newton's method on (j omega I - M(phi)) v = 0, c^H v = 1 in
the real unknowns (v, omega, phi) to machine precision. Each (phi, omega) gives the crossing
factors r = (phi + m P) / omega (m = 0, 1, ... for period P) and, at each, the direction of
the crossing, sign Re(ds/dr) = -Re(u^H d_r Delta v / u^H d_s Delta v) with u, v the left and
right null vectors of Delta(j omega) (the root tendency). Counting the roots in the right
half-plane from r = 0 (the eigenvalues of A + sum B_k) and adding 2 * direction at every
crossing gives the number of unstable roots on every piece of the ray: the stability set,
which may be a union of intervals.

The candidates come from `delaystab.exact_analysis.crossing_candidates`, the polishing and the directions
(tangencies included) from `delaystab.exact_analysis.root_tendency`.

A zero root present for every delay (A + sum B_k singular, the consensus mode) does not
cross; its branch near phi = 0 is ignored, and a change of its multiplicity (a real root
passing through 0), which happens where Y^T (I + r sum_k c_k B_k) X is singular, is an
event of its own. Nor does s = 0 at a phase phi0 != 0 where M(phi0) is singular (reached by
no finite delay): an axis point at a small omega on an eigenvalue branch that reaches 0 at
such a phase is dropped (`crossing_candidates.zero_root_point`).

Size: about 520 lines, the results and the analysis of one idea (the stability set along
the ray); the candidates and the root tendency are their own modules.
"""

from __future__ import annotations

import time

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_limits

from .crossing_candidates import (kronecker_candidates, kronecker_singular, sweep_candidates,
                                  zero_root_point)
from ..model.dde import LinearDDE
from ..errors import SpecError
from ..jsonio import jsonable
from .root_tendency import (Ray, directions, polish_crossing, ray_of, resolved_directions,
                            same_point, tangent_point, wrap_phase)
from .spectrum import ABSCISSA_TOL, ROOT_RESIDUAL_TOL, rightmost_roots

#: The Kronecker-sum method is used (method "auto") when the pencil has at most this size.
KRONECKER_MAX_SIZE = 400
#: Two polished crossing points closer than this (relative, in phi and omega) are one: at a
#: tangency the solution is double and Newton stops about sqrt(eps) from it.
DUPLICATE_TOL = 1e-7
#: A ray factor within this (relative) of a crossing's or a touch's factor is that point
#: (`DelayStability.stable_at`): roots on the imaginary axis, not asymptotically stable. The
#: crossings are polished to machine precision, a touch to about 1e-12
#: (`root_tendency.tangent_point`).
AT_CROSSING = 1e-9


# --------------------------------------------------------------------------- results

@dataclass(frozen=True)
class Crossing:
    """Roots +-j omega on the imaginary axis at ray factor ``scale``.

    Attributes
    ----------
    scale: the ray factor r (delays r * c_k).
    tau: the largest delay at the crossing [s].
    omega: the crossing frequency [rad/s] (0 for a real root through the origin).
    direction: +1 roots enter the right half-plane as the delays grow, -1 they leave,
        0 they touch the axis without crossing.
    roots: how many roots cross (2 for a pair +-j omega, 1 for a real root).
    residual: relative residual of the polished root.
    """

    scale: float
    tau: float
    omega: float
    direction: int
    roots: int = 2
    residual: float = 0.0

    def to_json(self) -> dict:
        return jsonable({"tau": self.tau, "omega": self.omega, "direction": self.direction,
                         "scale": self.scale, "roots": self.roots})


@dataclass(frozen=True)
class Check:
    """The spectral abscissa at one ray factor, against the root count of the crossings."""

    scale: float
    unstable_roots: int
    spectral_abscissa: float
    agrees: bool | None      # None: the collocation was too coarse to decide

    def to_json(self) -> dict:
        return jsonable({"scale": self.scale, "unstable_roots": self.unstable_roots,
                         "spectral_abscissa": self.spectral_abscissa, "agrees": self.agrees})


@dataclass(frozen=True, eq=False)
class DelayStability:
    """Where along the ray of delays the system is stable.

    Attributes
    ----------
    ray: the nominal delays c_k [s]; the delays at factor r are r * c_k.
    scale_max: the ray was examined for r in [0, scale_max].
    frequencies: the distinct crossing frequencies omega > 0 [rad/s].
    crossings: every crossing with r <= scale_max, and the first one beyond it.
    unstable_at_zero: roots in the open right half-plane at r = 0 (eigenvalues of A + sum B_k).
    zero_roots: multiplicity of the zero root present for every delay (0 if none).
    intervals: maximal intervals of r (within [0, scale_max], or unbounded: hi None) on which
        every root other than the zero root is in the open left half-plane.
    complete: True when every crossing frequency is known (a single delay or commensurate
        delays: the whole period was examined), False for incommensurate delays, examined
        only for r <= scale_max.
    checks: the spectral abscissa (collocation, independent of the crossings) inside every
        piece of the ray, against the root count.
    method: ``sweep`` or ``kronecker``.
    check_seconds: wall time [s] of the checks (part of the analysis' time).
    """

    ray: tuple[float, ...]
    scale_max: float
    frequencies: tuple[float, ...]
    crossings: tuple[Crossing, ...]
    unstable_at_zero: int
    zero_roots: int
    intervals: tuple[tuple[float, float | None], ...]
    complete: bool
    method: str
    checks: tuple[Check, ...] = field(default=())
    check_seconds: float = 0.0

    def __repr__(self) -> str:
        m = self.delay_margin
        return (f"DelayStability(delay margin {'inf' if m is None else f'{m:.10g}'} s, "
                f"{len(self.intervals)} stability intervals, {len(self.crossings)} crossings "
                f"up to {self.scale_max * self.tau_scale:.6g} s, "
                f"{'consistent' if self.consistent else 'INCONSISTENT'})")

    @property
    def tau_scale(self) -> float:
        """The largest nominal delay: a factor r is the largest delay r * tau_scale [s]."""
        return max(self.ray)

    @property
    def on_axis_at_zero(self) -> bool:
        """Roots (other than the zero root) on the imaginary axis without delay (r = 0,
        within the 1e-12 that `stability_intervals` counts as 0): not asymptotically
        stable there; if they all move left, the first interval is (0, r), open at 0."""
        return any(c.scale <= 1e-12 and c.omega > 0 for c in self.crossings)

    @property
    def stable_at_zero(self) -> bool:
        """Asymptotically stable without delay (not when a root is on the axis at r = 0)."""
        return bool(self.intervals) and self.intervals[0][0] == 0.0 and not self.on_axis_at_zero

    @property
    def delay_independent(self) -> bool | None:
        """Stable for every r >= 0: stable at 0 and no crossing at all (None when the
        delays are incommensurate and only [0, scale_max] was examined)."""
        if not self.stable_at_zero:
            return False
        if self.crossings:                  # a root reaches the axis (crossing or touching)
            return False
        return True if self.complete else None

    @property
    def touches_tau(self) -> list[float]:
        """The delays [s] of the largest delay, up to scale_max, at which a root touches the
        imaginary axis and returns (direction 0): the system is not asymptotically stable
        there, though it may be on both sides."""
        return [c.tau for c in self.crossings if c.direction == 0 and c.scale <= self.scale_max]

    @property
    def margin_scale(self) -> float | None:
        """sup { r : stable for every factor in (0, r) } (0 if unstable for the small
        factors, None if unbounded). The factor 0 itself is excluded only when roots are on
        the axis there and move into the left half-plane (`on_axis_at_zero`): then the
        system is not asymptotically stable without delay, and the margin is the end of
        the stability interval (0, r) that follows."""
        if not (self.intervals and self.intervals[0][0] == 0.0):
            return 0.0
        return self.intervals[0][1]

    @property
    def delay_margin(self) -> float | None:
        """The margin in seconds of the largest delay (None if unbounded)."""
        m = self.margin_scale
        return None if m is None else m * self.tau_scale

    def stable_at(self, scale: float) -> bool | None:
        """Whether the system is asymptotically stable at the ray factor ``scale``, decided
        from the stability set: inside a stability interval (the factor 0 itself only when
        `stable_at_zero`) and not within `AT_CROSSING` (relative) of a crossing, a touch or a
        change of the zero root (roots on the imaginary axis there: marginal). None beyond
        the examined factors (``scale_max``) outside every known interval: not decided here.
        """
        r = float(scale)
        if any(abs(r - c.scale) <= AT_CROSSING * max(abs(r), abs(c.scale)) for c in self.crossings):
            return False
        for lo, hi in self.intervals:
            if (lo < r or (r == lo == 0.0 and self.stable_at_zero)) and (hi is None or r < hi):
                return True
        return False if r <= self.scale_max else None

    @property
    def consistent(self) -> bool:
        """No check contradicts the crossings (an undecided check does not count)."""
        return all(c.agrees is not False for c in self.checks)

    def intervals_tau(self) -> list[list[float | None]]:
        """The stability intervals in seconds of the largest delay."""
        return [[lo * self.tau_scale, None if hi is None else hi * self.tau_scale]
                for lo, hi in self.intervals]

    def to_json(self) -> dict:
        return jsonable({
            "ray": list(self.ray),
            "scale_max": self.scale_max,
            "method": self.method,
            "complete": self.complete,
            "stable_at_zero": self.stable_at_zero,
            "delay_independent": self.delay_independent,
            "delay_margin": self.delay_margin,
            "ray_scale_margin": self.margin_scale,
            "stable_intervals": self.intervals_tau(),
            "ray_scale_intervals": [[lo, hi] for lo, hi in self.intervals],
            "crossing_frequencies": list(self.frequencies),
            "crossings": [c.to_json() for c in self.crossings],
            "touching_delays": self.touches_tau,
            "unstable_roots_at_zero": self.unstable_at_zero,
            "checks": [c.to_json() for c in self.checks],
            "consistent": self.consistent,
        })


# --------------------------------------------------------------------------- the analysis

def _zero_root_events(dde: LinearDDE, ray: Ray, scale_max: float) -> list[float]:
    """Factors r at which the zero root changes multiplicity: Y^T (I + r sum c_k B_k) X
    singular (generalized eigenvalues of (Y^T X, -Y^T sum c_k B_k X))."""
    c = dde.consensus_dimension
    if not c:
        return []
    X = dde.consensus_basis
    Y = dde.reduction.left_basis
    if Y.shape[1] != c:
        return []
    S1 = sum(ck * B for B, ck in zip(dde.Bs, ray.c))
    r = scipy.linalg.eigvals(Y.T @ X, -(Y.T @ S1 @ X))
    return sorted(float(x.real) for x in r
                  if np.isfinite(x) and abs(x.imag) <= 1e-9 * (1 + abs(x)) and 0 < x.real <= scale_max)


def deflated(dde: LinearDDE) -> LinearDDE:
    """The system without its common kernel K = ker A n ker B_1 n ...: on K every solution is
    constant, and in the basis [K, U] (U orthonormal, U^T K = 0) the system is block
    triangular with the block U^T A U, U^T B_k U; so det Delta(s) = s^dim K times the
    characteristic function of that block, and the crossings are the block's. (A
    self-delayed network without pinning has A = 0, so its consensus directions are such a
    kernel; they would make the Kronecker-sum polynomial singular for every z.)"""
    stacked = np.vstack([dde.A] + list(dde.Bs))
    K = scipy.linalg.null_space(stacked, rcond=1e-12)
    if K.shape[1] == 0:
        return dde
    U = scipy.linalg.null_space(K.T) if K.shape[1] < dde.n_states else np.zeros((dde.n_states, 0))
    return LinearDDE(A=U.T @ dde.A @ U, terms=tuple((U.T @ t.B @ U, t.delay) for t in dde.terms),
                     name=dde.name)


def crossings(dde: LinearDDE, scale_max: float, method: str = "auto"):
    """Every imaginary-axis crossing for ray factors r in [0, scale_max], with the crossing
    frequencies. Returns ``(crossings, frequencies, complete, method)``.

    The many small N x N eigenproblems run with one BLAS thread: for such sizes threads cost
    more than they give (measured: 10x slower on 2 busy cores)."""
    with threadpool_limits(limits=1, user_api="blas"):
        return _crossings(dde, scale_max, method)


def _crossings(dde: LinearDDE, scale_max: float, method: str):
    if not dde.terms:
        return [], [], True, "none"
    dde = deflated(dde)
    if dde.n_states == 0:
        return [], [], True, "none"
    ray = ray_of(dde)
    scale = np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs)
    rho = scale                                  # |omega| of any crossing is at most this
    complete = ray.base is not None
    if method == "auto":
        size = 2 * max(ray.multiples) * dde.n_states ** 2 if complete else math.inf
        method = "kronecker" if size <= KRONECKER_MAX_SIZE and not kronecker_singular(dde, ray) \
            else "sweep"
    if method == "kronecker":
        if not complete:
            raise SpecError("the Kronecker-sum method needs commensurate delays", key="method")
        if kronecker_singular(dde, ray):
            raise SpecError("the Kronecker-sum polynomial of this system is singular for every "
                            "z (eigenvalues symmetric about the imaginary axis for every "
                            "delay): use the sweep", key="method")
        raw = kronecker_candidates(dde, ray)
    elif method == "sweep":
        phi_end = 0.5 * ray.period if complete else rho * scale_max
        raw, _ = sweep_candidates(dde, ray, phi_end, dde.consensus_dimension)
    else:
        raise SpecError(f"unknown method {method!r} (auto, sweep, kronecker)", key="method")

    # polish and keep genuine crossings (omega away from 0), normalised to omega > 0
    found: list[tuple[float, float, float]] = []
    omega_tol = 1e-8 * max(1.0, rho)
    if dde.consensus_dimension:
        # the zero root's branch: near phi = 0 an eigenvalue of M(phi) moves like j kappa phi
        # with a real part O(phi^2), so rounding makes spurious "crossings" at omega of order
        # sqrt(eps) times the system's scale; the zero root is accounted for separately
        omega_tol = 1e-6 * max(1.0, rho)
    starts: list[tuple[float, complex]] = []
    for phi0, lam0, v0 in raw:
        if any(abs(phi0 - p) <= 1e-7 * (1 + abs(p)) and abs(lam0 - l) <= 1e-6 * (1 + abs(l))
               for p, l in starts):
            continue                           # the same point again (a multiple eigenvalue)
        starts.append((phi0, lam0))
        phi, omega, v, res = polish_crossing(dde, ray, phi0, lam0.imag, v0)
        if res > ROOT_RESIDUAL_TOL or abs(omega) <= omega_tol or not np.isfinite(phi):
            continue
        if zero_root_point(dde, ray, phi, omega, rho):
            continue                           # the root s = 0, tangent to the axis: no crossing
        if omega < 0:
            if not complete:
                continue
            phi, omega = -phi, -omega
        if not complete and phi < -1e-12:
            continue
        phi = wrap_phase(max(phi, 0.0) if not complete else phi, ray.period)
        if any(same_point((phi, omega), (p, w), ray.period, DUPLICATE_TOL) for p, w, _ in found):
            continue                           # a tangency is a double solution: Newton stops
        found.append((phi, omega, res))        # about sqrt(eps) from it, on either side
    # a tangency located to machine precision (Newton stalls on it); points that meet there
    # (candidates from either side of it, or from near 0 and near the period) are one
    points: list[tuple[float, float, float]] = []
    for phi, omega, res in found:
        if phi / omega <= scale_max and any(d == 0 for d, _ in directions(dde, ray, phi / omega, omega)):
            phi, omega = tangent_point(dde, ray, phi, omega)
            if not complete and wrap_phase(phi, None) < 0:
                continue                       # the touch is at a negative factor
            phi = wrap_phase(phi, ray.period)
        if not any(same_point((phi, omega), (p, w), ray.period, DUPLICATE_TOL) for p, w, _ in points):
            points.append((phi, omega, res))

    events: list[Crossing] = []
    tau_scale = float(ray.c.max())
    for phi, omega, res in points:
        m = 0
        while True:
            r = (phi + (m * ray.period if complete else 0.0)) / omega
            # beyond scale_max only the position matters (the end of the last interval)
            moves = (resolved_directions if r <= scale_max else directions)(dde, ray, r, omega)
            for direction, count in moves:
                events.append(Crossing(scale=r, tau=r * tau_scale, omega=omega,
                                       direction=direction, roots=2 * count, residual=res))
            if r > scale_max or not complete:
                break
            m += 1
    for r in _zero_root_events(dde, ray, scale_max):
        events.append(_zero_event(dde, r, tau_scale))
    events.sort(key=lambda e: e.scale)
    # keep everything up to scale_max and the first crossing beyond it
    kept, beyond = [], None
    for e in events:
        if e.scale <= scale_max:
            kept.append(e)
        elif beyond is None or e.scale < beyond.scale:
            beyond = e
    if beyond is not None:
        kept.append(beyond)
    freqs = sorted({round(w, 12) for _, w, _ in points})
    return kept, [float(w) for w in freqs], complete, method


def _zero_event(dde: LinearDDE, r: float, tau_scale: float) -> Crossing:
    """A real root through s = 0 at factor r: its direction from the real roots near 0 just
    after r (collocation, the known zero root excluded)."""
    after = rightmost_roots(dde, k=6, taus=[r * (1 + 1e-3) * c for c in dde.taus])
    near = [s for s in after.roots if abs(s.imag) < 1e-9 and abs(s.real) < 1e-2 * (1 + r)]
    direction = 0 if not near else (1 if max(s.real for s in near) > 0 else -1)
    return Crossing(scale=r, tau=r * tau_scale, omega=0.0, direction=direction, roots=1)


def _unstable_at_zero(dde: LinearDDE) -> int:
    ev = np.linalg.eigvals(dde.coupling_sum)
    c = dde.consensus_dimension
    if c:
        ev = ev[np.argsort(np.abs(ev))[c:]]
    scale = max(1.0, np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs))
    return int((ev.real > ABSCISSA_TOL * scale).sum()), int((np.abs(ev.real) <= ABSCISSA_TOL * scale).sum())


def default_scale_max(tau_scale: float) -> float:
    """The ray factors examined by default: up to the larger of 10 s and ten times the
    largest delay ``tau_scale`` [s]."""
    return max(10.0, 10.0 * tau_scale) / tau_scale


def stability_intervals(dde: LinearDDE, scale_max: float | None = None, *, method: str = "auto",
                        check: bool = True) -> DelayStability:
    """The exact stability set along the ray of the system's delays (module docstring).

    Parameters
    ----------
    dde: the system; its delays give the ray direction (time-varying delays: their bounds).
    scale_max: examine factors r in [0, scale_max] (default: the larger of 10 s and ten times
        the largest delay, divided by the largest delay).
    method: ``auto`` (Kronecker for small commensurate systems, else the sweep), ``sweep``,
        ``kronecker``.
    check: compare with the spectral abscissa (collocation) inside every piece of the ray.
    """
    if not dde.terms:
        raise SpecError("the system has no delayed term: there is no delay margin to compute")
    tau_scale = max(dde.taus)
    if tau_scale <= 0:
        raise SpecError("the delays are all zero: no ray to scale", key="delays")
    if scale_max is None:
        scale_max = default_scale_max(tau_scale)
    events, freqs, complete, used = crossings(dde, scale_max, method)
    n0, on_axis = _unstable_at_zero(dde)
    # pieces of the ray between events, with the number of unstable roots on each
    count = n0
    bounds = [0.0]
    counts = []
    # roots on the axis at r = 0 (other than the zero root) leave it at r = 0+
    at_zero = [e for e in events if e.scale <= 1e-12]
    count += sum(e.roots * max(e.direction, 0) for e in at_zero)
    for e in events:
        if e.scale <= 1e-12:
            continue
        if e.scale > scale_max:
            break
        counts.append(count)
        bounds.append(e.scale)
        count += e.roots * e.direction
    counts.append(count)
    last = next((e.scale for e in events if e.scale > scale_max), None)
    bounds.append(last if last is not None else (None if complete else scale_max))
    # a root on the axis at r (a touch, direction 0) makes the system not asymptotically
    # stable at that one factor: the pieces on either side are not joined there
    touches = {e.scale for e in events if e.direction == 0 and e.scale <= scale_max}
    intervals = []
    for (lo, hi), n in zip(zip(bounds[:-1], bounds[1:]), counts):
        if n == 0:
            if intervals and intervals[-1][1] == lo and lo not in touches:
                intervals[-1] = (intervals[-1][0], hi)
            else:
                intervals.append((lo, hi))
    checks = []
    t0 = time.perf_counter()
    if check:
        checks = _checks(dde, bounds, counts, scale_max)
    return DelayStability(ray=tuple(float(c) for c in dde.taus), scale_max=float(scale_max),
                          frequencies=tuple(freqs), crossings=tuple(events),
                          unstable_at_zero=n0, zero_roots=dde.consensus_dimension,
                          intervals=tuple(intervals), complete=complete, method=used,
                          checks=tuple(checks), check_seconds=time.perf_counter() - t0)


def _checks(dde: LinearDDE, bounds, counts, scale_max, limit: int = 6) -> list[Check]:
    """The spectral abscissa in the pieces of the ray that decide the answer: every stable
    piece and the pieces next to one (both sides of every crossing that bounds a stability
    interval), at most ``limit`` of them, in order along the ray."""
    chosen = [k for k, n in enumerate(counts)
              if n == 0 or (k > 0 and counts[k - 1] == 0) or (k + 1 < len(counts) and counts[k + 1] == 0)]
    if not chosen:
        chosen = [0]
    out = []
    for k in chosen[:limit]:
        n = counts[k]
        lo, hi = bounds[k], bounds[k + 1]
        r = 0.5 * (lo + hi) if hi is not None else 1.5 * lo + 0.5
        spectrum = rightmost_roots(dde, k=1, taus=[r * c for c in dde.taus], complete_to=0.0)
        tol = ABSCISSA_TOL * spectrum.scale
        agrees = (spectrum.spectral_abscissa < -tol) if n == 0 else (spectrum.spectral_abscissa > tol)
        if n == 0 and spectrum.zero_root_semisimple is False:
            agrees = False
        if n == 0 and agrees and spectrum.complete_above > 0:
            agrees = None                  # the collocation could not rule out a hidden root
        out.append(Check(scale=r, unstable_roots=n, spectral_abscissa=spectrum.spectral_abscissa,
                         agrees=None if agrees is None else bool(agrees)))
    return out


def delay_margin(dde: LinearDDE, **kwargs) -> float | None:
    """The delay margin [s] of the largest delay along the ray: sup{h : stable for all
    delays in [0, h)}; None when stable for every delay; 0 when unstable without delay."""
    return stability_intervals(dde, **kwargs).delay_margin
