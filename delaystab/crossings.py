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

A zero root present for every delay (A + sum B_k singular, the consensus mode) does not
cross; its branch near phi = 0 is ignored, and a change of its multiplicity (a real root
passing through 0), which happens where Y^T (I + r sum_k c_k B_k) X is singular, is an
event of its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from functools import reduce

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_limits

from .dde import LinearDDE
from .errors import AnalysisError
from .spectrum import ABSCISSA_TOL, ROOT_RESIDUAL_TOL, rightmost_roots, trusted_radius

#: The Kronecker-sum method is used (method "auto") when the pencil has at most this size.
KRONECKER_MAX_SIZE = 400
#: Evaluation budget of the sweep (eigendecompositions of M(phi)).
SWEEP_BUDGET = 20000
#: Two polished crossing points closer than this (relative, in phi and omega) are one: at a
#: tangency the solution is double and Newton stops about sqrt(eps) from it.
DUPLICATE_TOL = 1e-7
#: A root tendency whose real part is below this (relative) is resolved by counting roots.
AMBIGUOUS_RATE = 1e-6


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
        return {"tau": self.tau, "omega": self.omega, "direction": self.direction,
                "scale": self.scale, "roots": self.roots}


@dataclass(frozen=True)
class Check:
    """The spectral abscissa at one ray factor, against the root count of the crossings."""

    scale: float
    unstable_roots: int
    spectral_abscissa: float
    agrees: bool | None      # None: the collocation was too coarse to decide

    def to_json(self) -> dict:
        return {"scale": self.scale, "unstable_roots": self.unstable_roots,
                "spectral_abscissa": self.spectral_abscissa, "agrees": self.agrees}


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

    @property
    def tau_scale(self) -> float:
        """The largest nominal delay: a factor r is the largest delay r * tau_scale [s]."""
        return max(self.ray)

    @property
    def stable_at_zero(self) -> bool:
        return bool(self.intervals) and self.intervals[0][0] == 0.0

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
        """sup { r : stable for every factor in [0, r) } (0 if unstable at r = 0, None if
        unbounded)."""
        if not self.stable_at_zero:
            return 0.0
        return self.intervals[0][1]

    @property
    def delay_margin(self) -> float | None:
        """The margin in seconds of the largest delay (None if unbounded)."""
        m = self.margin_scale
        return None if m is None else m * self.tau_scale

    @property
    def consistent(self) -> bool:
        """No check contradicts the crossings (an undecided check does not count)."""
        return all(c.agrees is not False for c in self.checks)

    def intervals_tau(self) -> list[list[float | None]]:
        """The stability intervals in seconds of the largest delay."""
        return [[lo * self.tau_scale, None if hi is None else hi * self.tau_scale]
                for lo, hi in self.intervals]

    def to_json(self) -> dict:
        return {
            "ray": list(self.ray),
            "scale_max": self.scale_max,
            "method": self.method,
            "complete": self.complete,
            "stable_at_tau0": self.stable_at_zero,
            "delay_independent": self.delay_independent,
            "delay_margin": self.delay_margin,
            "ray_scale_margin": self.margin_scale,
            "stable_intervals": self.intervals_tau(),
            "ray_scale_intervals": [[lo, hi] for lo, hi in self.intervals],
            "crossing_frequencies": list(self.frequencies),
            "crossings": [c.to_json() for c in self.crossings],
            "touching_delays": self.touches_tau,
            "unstable_roots_at_tau0": self.unstable_at_zero,
            "checks": [c.to_json() for c in self.checks],
            "consistent": self.consistent,
        }


# --------------------------------------------------------------------------- the ray

@dataclass(frozen=True)
class _Ray:
    c: np.ndarray                      # nominal delays c_k
    base: float | None                 # h with c_k = n_k h (commensurate), else None
    multiples: tuple[int, ...] | None  # n_k

    @property
    def period(self) -> float | None:
        """Period of M(phi) in phi."""
        return None if self.base is None else 2.0 * math.pi / self.base


def _ray(dde: LinearDDE, max_denominator: int = 1000) -> _Ray:
    c = np.array(dde.taus, dtype=float)
    cmax = c.max()
    fracs = [Fraction(x / cmax).limit_denominator(max_denominator) for x in c]
    if all(abs(float(f) - x / cmax) <= 1e-12 for f, x in zip(fracs, c)):
        L = reduce(math.lcm, (f.denominator for f in fracs))
        n = [int(f * L) for f in fracs]
        g = reduce(math.gcd, n)
        n = [k // g for k in n]
        return _Ray(c, cmax * g / L, tuple(n))
    return _Ray(c, None, None)


def _M(dde: LinearDDE, ray: _Ray, phi: float):
    """M(phi) = A + sum B_k e^{-j phi c_k} and its derivative in phi."""
    M = dde.A.astype(complex)
    dM = np.zeros_like(M)
    for B, ck in zip(dde.Bs, ray.c):
        e = np.exp(-1j * phi * ck)
        M = M + e * B
        dM = dM - (1j * ck * e) * B
    return M, dM


class _Point:
    """Eigen-data of M(phi), by clusters of (numerically) equal eigenvalues: networks of
    identical joints or symmetric graphs have semisimple multiple eigenvalues for every phi,
    and such a cluster moves as one branch. For each cluster: the eigenvalue, its
    multiplicity, the norm of its spectral projector (the first-order bound on how fast it
    can move is that norm times ||M'(phi)||), its derivative in phi (the mean of the
    eigenvalues of (U^H V)^{-1} U^H M' V) and one right eigenvector."""

    __slots__ = ("phi", "lam", "mult", "vr", "kappa", "dlam")

    def __init__(self, dde, ray, phi, cluster_tol):
        M, dM = _M(dde, ray, phi)
        lam, vl, vr = scipy.linalg.eig(M, left=True, right=True, overwrite_a=True,
                                       check_finite=False)
        dots = np.einsum("ij,ij->j", vl.conj(), vr)
        dots = np.where(np.abs(dots) < 1e-300, 1e-300, dots)
        kappa = np.linalg.norm(vl, axis=0) * np.linalg.norm(vr, axis=0) / np.abs(dots)
        dlam = np.einsum("ij,ij->j", vl.conj(), dM @ vr) / dots
        groups = _clusters(lam, cluster_tol)
        self.phi = phi
        if all(len(g) == 1 for g in groups):
            self.lam, self.kappa, self.dlam, self.vr = lam, kappa, dlam, vr
            self.mult = np.ones(len(lam), dtype=int)
            return
        keep = [g[0] for g in groups]
        self.lam, self.kappa, self.dlam = lam[keep], kappa[keep], dlam[keep]
        self.vr = vr[:, keep]
        self.mult = np.array([len(g) for g in groups], dtype=int)
        for c, g in enumerate(groups):
            if len(g) == 1:
                continue
            U, V = vl[:, g], vr[:, g]
            UV = U.conj().T @ V
            inv = np.linalg.pinv(UV)
            Ru = np.linalg.qr(U, mode="r")
            Rv = np.linalg.qr(V, mode="r")
            self.kappa[c] = np.linalg.norm(Rv @ inv @ Ru.conj().T, 2)
            self.dlam[c] = np.mean(np.linalg.eigvals(inv @ (U.conj().T @ dM @ V)))
            self.lam[c] = np.mean(lam[g])


def _clusters(lam: np.ndarray, tol: float) -> list[list[int]]:
    """Groups of indices of eigenvalues within ``tol`` of each other (transitively)."""
    order = np.argsort(lam.real)
    parent = list(range(len(lam)))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a in range(len(order)):
        i = order[a]
        for b in range(a + 1, len(order)):
            j = order[b]
            if lam[j].real - lam[i].real > tol:
                break
            if abs(lam[j] - lam[i]) <= tol:
                parent[root(j)] = root(i)
    groups: dict[int, list[int]] = {}
    for i in range(len(lam)):
        groups.setdefault(root(i), []).append(i)
    return sorted(groups.values(), key=lambda g: g[0])


# --------------------------------------------------------------------------- polishing

def polish_crossing(dde: LinearDDE, ray: _Ray, phi: float, omega: float, v=None,
                    iterations: int = 30):
    """Newton on (j omega I - M(phi)) v = 0, c^H v = 1 in the real unknowns (v, omega, phi).

    Returns ``(phi, omega, v, residual)`` with the relative residual
    ||(j omega I - M(phi)) v|| / (||v|| (|omega| + ||A|| + sum ||B_k||)).
    """
    N = dde.n_states
    scale = np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs)
    if v is None:
        M, _ = _M(dde, ray, phi)
        v = np.linalg.svd(1j * omega * np.eye(N) - M)[2][-1].conj()
    v = np.asarray(v, dtype=complex)
    v = v / np.linalg.norm(v)
    cvec = v.copy()
    for _ in range(iterations):
        M, dM = _M(dde, ray, phi)
        K = 1j * omega * np.eye(N) - M
        R = np.concatenate([K @ v, [cvec.conj() @ v - 1.0]])
        # columns: d(Re v), d(Im v), d omega, d phi, for the stacked real and imaginary parts
        Kc = np.vstack([K, cvec.conj()[None, :]])
        col_w = np.concatenate([1j * v, [0.0]])
        col_p = np.concatenate([-dM @ v, [0.0]])
        J = np.block([[Kc.real, -Kc.imag, col_w.real[:, None], col_p.real[:, None]],
                      [Kc.imag, Kc.real, col_w.imag[:, None], col_p.imag[:, None]]])
        rhs = -np.concatenate([R.real, R.imag])
        try:
            step = np.linalg.lstsq(J, rhs, rcond=None)[0]
        except np.linalg.LinAlgError:
            break
        v = v + step[:N] + 1j * step[N:2 * N]
        omega += step[2 * N]
        phi += step[2 * N + 1]
        if abs(step[2 * N]) <= 1e-15 * (1 + abs(omega)) and \
                abs(step[2 * N + 1]) <= 1e-15 * (1 + abs(phi)):
            break
    M, _ = _M(dde, ray, phi)
    res = np.linalg.norm((1j * omega * np.eye(N) - M) @ v) / (
        np.linalg.norm(v) * (abs(omega) + scale + 1e-300))
    return phi, omega, v, float(res)


def _tangent_point(dde: LinearDDE, ray: _Ray, phi: float, omega: float) -> tuple[float, float]:
    """A tangency (phi, omega) to machine precision. There the branch lambda(phi) of
    eigenvalues of M(phi) touches the imaginary axis, so the Newton iteration of
    `polish_crossing` (singular Jacobian) stops about sqrt(eps) away; instead the extremum of
    Re lambda(phi) is located, a simple zero of g(phi) = Re lambda'(phi) = Re(u^H M' v /
    u^H v) (first-order perturbation), by the secant method. Returns the input unchanged if
    the branch has no such extremum nearby or the axis is not reached there."""

    def branch(p):
        M, dM = _M(dde, ray, p)
        lam, W, V = scipy.linalg.eig(M, left=True)
        i = int(np.argmin(np.abs(lam - 1j * omega)))
        u, v = W[:, i], V[:, i]
        return lam[i], float((u.conj() @ dM @ v / (u.conj() @ v)).real)

    h = 1e-5 * (1.0 + abs(phi))
    a, b = phi - h, phi + h
    ga, gb = branch(a)[1], branch(b)[1]
    for _ in range(60):
        if gb == ga:
            break
        a, b, ga = b, b - gb * (b - a) / (gb - ga), gb
        gb = branch(b)[1]
        if abs(b - a) <= 4e-16 * (1.0 + abs(b)):
            break
    lam, _ = branch(b)
    scale = np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs)
    if abs(b - phi) > 1e-4 * (1.0 + abs(phi)) or abs(lam.real) > 1e-12 * (1.0 + scale):
        return phi, omega
    return float(b), float(abs(lam.imag))


def _roots_near(dde: LinearDDE, taus, center: complex, radius: float):
    """Every characteristic root in the disc |s - center| <= radius at the delays taus, or
    None if the collocation cannot vouch for that: the disc must lie in its trusted disc
    (`spectrum.trusted_radius`) and no root right of the disc's left edge may have been
    cut off the list of rightmost roots."""
    k = 2 * dde.n_states + 4
    for _ in range(6):
        sp = rightmost_roots(dde, k=k, taus=taus, complete_to=center.real - radius)
        inside = abs(center) + radius <= trusted_radius(sp.nodes, max(taus)) if sp.nodes else True
        if not inside:
            return None
        if len(sp.roots) < k or sp.roots[-1].real < center.real - radius:
            return [z for z in sp.roots if abs(z - center) <= radius]
        k *= 2
    return None


def _rates(dde: LinearDDE, ray: _Ray, r: float, omega: float) -> np.ndarray:
    """The rates ds/dr of the roots at s = j omega (factor r).

    With U, V bases of the left and right null spaces of Delta(j omega) (a semisimple root
    of geometric multiplicity m), the m rates ds/dr are the eigenvalues of
    -(U^H d_s Delta V)^{-1} (U^H d_r Delta V), with d_s Delta = I + sum r c_k B_k e^{-s r c_k}
    and d_r Delta = sum s c_k B_k e^{-s r c_k} (first-order perturbation of the nonlinear
    eigenvalue problem).
    """
    s = 1j * omega
    N = dde.n_states
    D = s * np.eye(N) - dde.A
    dr = np.zeros((N, N), dtype=complex)
    ds = np.eye(N, dtype=complex)
    for B, ck in zip(dde.Bs, ray.c):
        e = np.exp(-s * r * ck)
        D = D - e * B
        dr = dr + (s * ck * e) * B
        ds = ds + (r * ck * e) * B
    Uf, sv, Vh = np.linalg.svd(D)
    m = max(1, int((sv <= 1e-8 * max(1.0, sv[0])).sum()))
    U, V = Uf[:, -m:], Vh[-m:].conj().T
    return np.linalg.eigvals(-np.linalg.solve(U.conj().T @ ds @ V, U.conj().T @ dr @ V))


def _directions(dde: LinearDDE, ray: _Ray, r: float, omega: float) -> list[tuple[int, int]]:
    """How the roots at s = j omega (factor r) move as r grows: [(direction, count)],
    direction = sign Re(ds/dr) of the rates of `_rates` (+1: into the right half-plane; 0:
    too small to tell, see `_resolved_directions`)."""
    out: dict[int, int] = {}
    for rate in _rates(dde, ray, r, omega):
        d = 0 if abs(rate.real) <= AMBIGUOUS_RATE * abs(rate) + 1e-14 else int(np.sign(rate.real))
        out[d] = out.get(d, 0) + 1
    return sorted(out.items(), reverse=True)


def _resolved_directions(dde: LinearDDE, ray: _Ray, r: float, omega: float) -> list[tuple[int, int]]:
    """`_directions`, with the roots whose first-order rate is zero or too small to trust
    (a tangency: the root touches the axis and goes back) resolved by counting the roots
    near j omega on each side of r: those that are right of the axis after r and not before
    cross in (+1), the converse cross out (-1), the rest touch (0: on the axis at r only)."""
    first = _directions(dde, ray, r, omega)
    ambiguous = sum(count for d, count in first if d == 0)
    if not ambiguous:
        return first
    net = _net_crossing(dde, ray, r, omega)
    out = {d: count for d, count in first if d != 0}
    if net:
        d = 1 if net > 0 else -1
        out[d] = out.get(d, 0) + min(abs(net), ambiguous)
    if ambiguous - abs(net) > 0:
        out[0] = ambiguous - abs(net)
    return sorted(out.items(), reverse=True)


def _net_crossing(dde: LinearDDE, ray: _Ray, r: float, omega: float) -> int:
    """(roots right of the axis near +j omega just after r) - (just before): a verified count
    on both sides of a crossing whose direction the root tendency leaves undecided. The
    offset grows until every root near j omega is clearly off the axis on both sides; if
    none does, the crossing cannot be resolved in double precision and an error is raised
    (an undecided crossing is never turned into a verdict)."""
    speed = float(np.max(np.abs(_rates(dde, ray, r, omega))))
    for rel in (1e-4, 1e-3, 1e-2):
        delta = rel * max(r, 1e-12)
        # the roots at j omega move by about speed * delta (plus a second-order term)
        radius = 20.0 * delta * (1.0 + speed) + 10.0 * delta ** 2
        counts, clear = [], True
        for side in (-1.0, 1.0):
            rr = r + side * delta
            if rr <= 0:
                counts.append(0)
                continue
            tol = 10 * ABSCISSA_TOL * max(1.0, np.linalg.norm(dde.A, 2)
                                          + sum(np.linalg.norm(B, 2) for B in dde.Bs))
            near = _roots_near(dde, [rr * c for c in ray.c], 1j * omega, radius)
            if near is None or any(abs(z.real) <= tol for z in near):
                clear = False
                break
            counts.append(sum(1 for z in near if z.real > 0))
        if clear:
            return counts[1] - counts[0]
    raise AnalysisError(f"the roots at j*{omega:.10g} for the delay factor {r:.10g} touch the "
                         "imaginary axis to high order: their direction could not be resolved")


# --------------------------------------------------------------------------- candidates

def _sweep_candidates(dde: LinearDDE, ray: _Ray, phi_end: float, zero_roots: int):
    """Points (phi, lambda, v) near which an eigenvalue of M(phi) may be on the imaginary
    axis, by adaptive refinement of [0, phi_end]."""
    scale = np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs)
    beta = sum(ck * np.linalg.norm(B, 2) for B, ck in zip(dde.Bs, ray.c))
    tiny = 1e-13 * max(1.0, scale)
    cluster_tol = 1e-8 * max(1.0, scale)
    zero_tol = 1e-10 * max(1.0, scale)
    delta_min = phi_end * 1e-9
    cache: dict[float, _Point] = {}
    budget = [SWEEP_BUDGET]

    def at(phi):
        if phi not in cache:
            budget[0] -= 1
            cache[phi] = _Point(dde, ray, phi, cluster_tol)
        return cache[phi]

    def zero_branch(P: _Point) -> np.ndarray:
        """Eigenvalues on the branch of the zero root near phi = 0."""
        mask = np.zeros(len(P.lam), dtype=bool)
        if zero_roots:
            reach = P.kappa * beta * P.phi * 2.0 + tiny
            total = 0
            for i in np.argsort(np.abs(P.lam)):
                if total >= zero_roots:
                    break
                if abs(P.lam[i]) <= reach[i]:
                    mask[i] = True
                total += P.mult[i]
        return mask

    def unsafe(P: _Point, delta: float) -> np.ndarray:
        """Eigenvalues that the first-order bound does not keep off the axis over delta."""
        return np.abs(P.lam.real) <= P.kappa * beta * delta + tiny

    def follow(P: _Point, i: int, Q: _Point) -> int | None:
        """The index at Q of the branch of eigenvalue i of P (prediction by the derivative),
        or None when that is ambiguous (another eigenvalue nearly as close, or a change of
        multiplicity)."""
        pred = P.lam[i] + P.dlam[i] * (Q.phi - P.phi)
        dist = np.abs(Q.lam - pred)
        order = np.argsort(dist)
        j = int(order[0])
        if Q.mult[j] != P.mult[i]:
            return None
        if len(order) > 1 and dist[j] > 0.3 * dist[order[1]] + tiny:
            return None
        return j

    def hermite(fa, ga, fb, gb, a, b, t):
        h = b - a
        x = (t - a) / h
        h00, h10 = 2 * x ** 3 - 3 * x ** 2 + 1, x ** 3 - 2 * x ** 2 + x
        h01, h11 = -2 * x ** 3 + 3 * x ** 2, x ** 3 - x ** 2
        return h00 * fa + h10 * h * ga + h01 * fb + h11 * h * gb

    candidates = []

    def examine(a: float, b: float, depth: int = 0):
        Pa, Pb = at(a), at(b)
        delta = b - a
        ua, ub = unsafe(Pa, delta), unsafe(Pb, delta)
        if not ua.any() and not ub.any():
            return
        if budget[0] <= 0:
            raise RuntimeError("the crossing sweep exceeded its evaluation budget")
        m = 0.5 * (a + b)
        Pm = at(m)
        # the branch model: every branch flagged unsafe at a (or at b) is followed by a
        # cubic Hermite interpolant of its real part, checked at the midpoint
        pairs = []
        for i in np.flatnonzero(ua):
            j, k = follow(Pa, i, Pb), follow(Pa, i, Pm)
            pairs.append((i, j, k))
        for j in np.flatnonzero(ub):
            i = follow(Pb, j, Pa)
            if i is not None and ua[i]:
                continue
            pairs.append((i, j, follow(Pb, j, Pm) if i is not None else None))
        ok = True
        for i, j, k in pairs:
            if i is None or j is None or k is None or follow(Pb, j, Pa) != i:
                ok = False
                break
            # an eigenvalue exactly 0 at an end is a root at omega = 0 (the zero root,
            # or the limit of infinite delay), not a crossing: that end does not count
            za, zb = abs(Pa.lam[i]) <= zero_tol, abs(Pb.lam[j]) <= zero_tol
            if za and zb and abs(Pm.lam[k]) <= zero_tol:
                continue                             # a branch identically 0 (the zero root)
            fa, ga = Pa.lam[i].real, Pa.dlam[i].real
            fb, gb = Pb.lam[j].real, Pb.dlam[j].real
            actual = Pm.lam[k].real
            err = abs(hermite(fa, ga, fb, gb, a, b, m) - actual)
            ts = np.linspace(a, b, 33)
            vals = hermite(fa, ga, fb, gb, a, b, ts)
            vals = vals[int(za):len(vals) - int(zb)]
            if (np.all(vals > 0) or np.all(vals < 0)) and np.sign(actual) == np.sign(vals[0]) \
                    and err <= 0.1 * abs(actual):
                continue                             # this branch stays off the axis
            changes = np.flatnonzero(np.diff(np.sign(vals)) != 0)
            if fa * fb < 0 and len(changes) == 1 and not (za or zb) \
                    and err <= 1e-2 * min(abs(fa), abs(fb)) + tiny:
                # one clean crossing: start Newton at the model's root
                lo, hi = ts[changes[0]], ts[changes[0] + 1]
                for _ in range(50):
                    mid = 0.5 * (lo + hi)
                    if np.sign(hermite(fa, ga, fb, gb, a, b, mid)) == np.sign(fa):
                        lo = mid
                    else:
                        hi = mid
                w = hermite(Pa.lam[i].imag, Pa.dlam[i].imag, Pb.lam[j].imag,
                            Pb.dlam[j].imag, a, b, lo)
                candidates.append((lo, complex(0.0, w), Pa.vr[:, i]))
                continue
            ok = False
            break
        if ok:
            return
        if delta <= delta_min:
            P = min((Pa, Pm, Pb), key=lambda P: np.min(np.abs(P.lam.real)))
            for i in np.flatnonzero(unsafe(P, delta) & ~zero_branch(P)):
                if abs(P.lam[i]) > zero_tol and not any(
                        abs(P.phi - q) <= 1e3 * delta_min and abs(P.lam[i] - l) <= 1e-6 * (1 + abs(l))
                        for q, l, _ in candidates):
                    candidates.append((P.phi, P.lam[i], P.vr[:, i]))
            return
        examine(a, m, depth + 1)
        examine(m, b, depth + 1)

    grid = np.linspace(0.0, phi_end, 65)
    for a, b in zip(grid[:-1], grid[1:]):
        examine(float(a), float(b))
    return candidates, SWEEP_BUDGET - budget[0]


def _kronecker_candidates(dde: LinearDDE, ray: _Ray):
    """Candidates (phi, lambda, v) from the unit-circle eigenvalues of the Kronecker-sum
    polynomial eigenvalue problem (Chen, Gu & Nett 1995), commensurate delays only."""
    N = dde.n_states
    n = max(ray.multiples)
    I = np.eye(N)
    deg = 2 * n
    C = [np.zeros((N * N, N * N)) for _ in range(deg + 1)]
    C[n] += np.kron(dde.A, I) + np.kron(I, dde.A)
    for B, nk in zip(dde.Bs, ray.multiples):
        C[n + nk] += np.kron(B, I)
        C[n - nk] += np.kron(I, B)
    # companion linearisation of sum_i z^i C_i: L0 x = z L1 x
    m = N * N
    L0 = np.zeros((deg * m, deg * m))
    L1 = np.eye(deg * m)
    L0[:-m, m:] = np.eye((deg - 1) * m)
    for i in range(deg):
        L0[-m:, i * m:(i + 1) * m] = -C[i]
    L1[-m:, -m:] = C[deg]
    z = scipy.linalg.eigvals(L0, L1, check_finite=False)
    z = z[np.isfinite(z)]
    z = z[np.abs(np.abs(z) - 1.0) < 1e-5]
    out = []
    scale = np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs)
    for zk in z:
        theta = (-np.angle(zk)) % (2 * np.pi)
        phi = theta / ray.base
        M, _ = _M(dde, ray, phi)
        lam, V = np.linalg.eig(M)
        for i in np.flatnonzero(np.abs(lam.real) < 1e-4 * max(1.0, scale)):
            out.append((phi, lam[i], V[:, i]))
    return out


# --------------------------------------------------------------------------- the analysis

def _zero_root_events(dde: LinearDDE, ray: _Ray, scale_max: float) -> list[float]:
    """Factors r at which the zero root changes multiplicity: Y^T (I + r sum c_k B_k) X
    singular (generalized eigenvalues of (Y^T X, -Y^T sum c_k B_k X))."""
    c = dde.consensus_dimension
    if not c:
        return []
    X = dde.consensus_basis
    Y = scipy.linalg.null_space(dde.coupling_sum.T, rcond=1e-11)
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


def _kronecker_singular(dde: LinearDDE, ray: _Ray) -> bool:
    """Whether the Kronecker-sum matrix polynomial is singular for every z (then its
    generalized eigenvalues are meaningless): tested at two random points of the circle."""
    N = dde.n_states
    I = np.eye(N)
    rng = np.random.default_rng(12345)
    for z in np.exp(1j * rng.uniform(0, 2 * np.pi, 2)):
        M1 = dde.A + sum(B * z ** n for B, n in zip(dde.Bs, ray.multiples))
        M2 = dde.A + sum(B * z ** (-n) for B, n in zip(dde.Bs, ray.multiples))
        P = np.kron(M1, I) + np.kron(I, M2)
        sv = np.linalg.svd(P, compute_uv=False)
        if sv[-1] > 1e-10 * max(1.0, sv[0]):
            return False
    return True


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
    ray = _ray(dde)
    scale = np.linalg.norm(dde.A, 2) + sum(np.linalg.norm(B, 2) for B in dde.Bs)
    rho = scale                                  # |omega| of any crossing is at most this
    complete = ray.base is not None
    if method == "auto":
        size = 2 * max(ray.multiples) * dde.n_states ** 2 if complete else math.inf
        method = "kronecker" if size <= KRONECKER_MAX_SIZE and not _kronecker_singular(dde, ray) \
            else "sweep"
    if method == "kronecker":
        if not complete:
            raise ValueError("the Kronecker-sum method needs commensurate delays")
        if _kronecker_singular(dde, ray):
            raise ValueError("the Kronecker-sum polynomial of this system is singular for every "
                             "z (eigenvalues symmetric about the imaginary axis for every "
                             "delay): use the sweep")
        raw = _kronecker_candidates(dde, ray)
    elif method == "sweep":
        phi_end = 0.5 * ray.period if complete else rho * scale_max
        raw, _ = _sweep_candidates(dde, ray, phi_end, dde.consensus_dimension)
    else:
        raise ValueError(f"unknown method {method!r} (auto, sweep, kronecker)")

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
        if omega < 0:
            if not complete:
                continue
            phi, omega = -phi, -omega
        if complete:
            phi = phi % ray.period
        elif phi < -1e-12:
            continue
        if any(abs(phi - p) <= DUPLICATE_TOL * (1 + abs(phi)) and abs(omega - w) <= DUPLICATE_TOL * (1 + w)
               for p, w, _ in found):
            continue                           # a tangency is a double solution: Newton stops
        found.append((phi, omega, res))        # about sqrt(eps) from it, on either side

    events: list[Crossing] = []
    tau_scale = float(ray.c.max())
    for phi, omega, res in found:
        if phi / omega <= scale_max and any(d == 0 for d, _ in _directions(dde, ray, phi / omega, omega)):
            phi, omega = _tangent_point(dde, ray, phi, omega)
        m = 0
        while True:
            r = (phi + (m * ray.period if complete else 0.0)) / omega
            # beyond scale_max only the position matters (the end of the last interval)
            directions = (_resolved_directions if r <= scale_max else _directions)(dde, ray, r, omega)
            for direction, count in directions:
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
    freqs = sorted({round(w, 12) for _, w, _ in found})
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
        raise ValueError("the system has no delayed term: there is no delay margin to compute")
    tau_scale = max(dde.taus)
    if tau_scale <= 0:
        raise ValueError("the delays are all zero: no ray to scale")
    if scale_max is None:
        scale_max = max(10.0, 10.0 * tau_scale) / tau_scale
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
    if check:
        checks = _checks(dde, bounds, counts, scale_max)
    return DelayStability(ray=tuple(float(c) for c in dde.taus), scale_max=float(scale_max),
                          frequencies=tuple(freqs), crossings=tuple(events),
                          unstable_at_zero=n0, zero_roots=dde.consensus_dimension,
                          intervals=tuple(intervals), complete=complete, method=used,
                          checks=tuple(checks))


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
        sp = rightmost_roots(dde, k=1, taus=[r * c for c in dde.taus], complete_to=0.0)
        tol = ABSCISSA_TOL * sp.scale
        agrees = (sp.spectral_abscissa < -tol) if n == 0 else (sp.spectral_abscissa > tol)
        if n == 0 and sp.zero_root_semisimple is False:
            agrees = False
        if n == 0 and agrees and sp.complete_above > 0:
            agrees = None                  # the collocation could not rule out a hidden root
        out.append(Check(scale=r, unstable_roots=n, spectral_abscissa=sp.spectral_abscissa,
                         agrees=None if agrees is None else bool(agrees)))
    return out


def delay_margin(dde: LinearDDE, **kwargs) -> float | None:
    """The delay margin [s] of the largest delay along the ray: sup{h : stable for all
    delays in [0, h)}; None when stable for every delay; 0 when unstable without delay."""
    return stability_intervals(dde, **kwargs).delay_margin
