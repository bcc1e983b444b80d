"""Stability crossing curves of a system with two delays: the points of the (tau1, tau2)
plane where a characteristic root sits on the imaginary axis.

    x'(t) = A x(t) + B1 x(t - tau1) + B2 x(t - tau2),   A, B1, B2 real n x n.

Crossing set (K. Gu, S.-I. Niculescu, J. Chen, "On stability crossing curves for general
systems with two delays", J. Math. Anal. Appl. 311, 2005, 231-253; for matrices R. Sipahi,
N. Olgac, "Complete stability robustness of third-order LTI multiple time-delay systems",
Automatica 41, 2005, whose cluster treatment this replaces by continuation). s = j omega
(omega > 0) is a root at (tau1, tau2) iff

    det(j omega I - A - B1 z1 - B2 z2) = 0,   z1 = e^{-j theta1}, z2 = e^{-j theta2},
    theta_k = omega tau_k (mod 2 pi),

i.e. for fixed (omega, theta1) z2 is a unit-modulus eigenvalue of the pencil (j omega I -
A - B1 z1, B2), equivalently j omega an eigenvalue of M(theta1, theta2) = A + B1 z1 + B2 z2
(so omega <= ||A|| + ||B1|| + ||B2||). The solutions form curves in (omega, theta1, theta2)
(Delta v = 0, c^H v = 1: 2n + 2 real equations, 2n + 3 unknowns), each mapped to every copy
tau1 = (theta1 + 2 pi k) / omega, tau2 = (theta2 + 2 pi m) / omega in the box.

Method. Seeds: the eigenvalues of M with Re > 0 are counted on a grid of the torus (theta1,
theta2); on each grid edge where the count changes, bisection and Newton (one angle fixed)
give a curve point. From each seed not on a traced curve, pseudo-arclength continuation
(predictor along the Jacobian's null vector, Newton corrector orthogonal to it; steps moving
the box's copies by at most 1 % of the box) follows the curve both ways until it closes on
the torus or reaches omega -> 0. Loops smaller than a grid cell can be missed (``grid``);
roots on the axis must be simple (`AnalysisError` for a repeated one, e.g. identical blocks).

Crossing direction. With u, v the left and right null vectors of Delta(j omega) (a simple
root), from u^H Delta(s; tau) v = 0, Delta(s) = s I - A - sum B_k e^{-s tau_k} (Gu et al.):

    ds/dtau_k = -s u^H B_k z_k v / (u^H Delta'(s) v),   Delta'(s) = I + sum tau_k B_k z_k,

and g = (Re ds/dtau1, Re ds/dtau2) [1/s^2], normal to the curve, points to the side where
the pair +-j omega is in the right half-plane: crossing along g adds two unstable roots.

omega = 0. s = 0 is a root only if A + B1 + B2 is singular, and then for every delay (the
consensus mode): reported (`CrossingCurves.consensus_dimension`), not drawn. For a 1-D kernel
(bases X, Y of the right and left kernels) it is double on the line Y^T (I + tau1 B1 +
tau2 B2) X = 0 (`zero_root_line`), where a real root passes through 0: not a curve, and not
accounted for by `predicted_counts`.

Units: delays in s, frequencies in rad/s, angles in rad.

Size: about 450 lines, one algorithm (the curves' continuation, their crossing counts and
the zero-root line) whose steps share the tracker's state.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..model.dde import LinearDDE
from ..errors import AnalysisError, SpecError
from ..jsonio import jsonable
from .spectrum import ABSCISSA_TOL, rightmost_roots

#: Torus grid points per angle for the seeds.
GRID = 48
#: Largest continuation step in (omega / omega_scale, theta1, theta2) [rad].
MAX_STEP = 0.08
#: Curves are followed down to omega = OMEGA_MIN_REL * omega_scale.
OMEGA_MIN_REL = 1e-6
#: A seed within this distance of a traced curve (same units as MAX_STEP) is on it.
SAME_CURVE_TOL = 5e-3
TWO_PI = 2.0 * math.pi


def _wrap(x):
    """Angles reduced to (-pi, pi]."""
    return x - TWO_PI * np.round(x / TWO_PI)


def _chord_distance(pt, a, e, angles=False) -> float:
    """Distance from ``pt`` to the nearest chord a_i + [0, 1] e_i (components 1, 2 of the
    difference wrapped to (-pi, pi] when ``angles``)."""
    q = pt - a
    if angles:
        q[:, 1:] = _wrap(q[:, 1:])
    s = np.clip((q * e).sum(axis=1) / np.maximum((e * e).sum(axis=1), 1e-300), 0.0, 1.0)
    return float(np.min(np.linalg.norm(q - s[:, None] * e, axis=1)))


def _real_system(Jv: np.ndarray, cols: list[np.ndarray]) -> np.ndarray:
    """The real Jacobian of complex equations that are C-linear in v (matrix Jv) and depend
    on real parameters (complex columns ``cols``): unknowns (Re v, Im v, params)."""
    return np.vstack([np.hstack([Jv.real, -Jv.imag] + [c.real[:, None] for c in cols]),
                      np.hstack([Jv.imag, Jv.real] + [c.imag[:, None] for c in cols])])


@dataclass(frozen=True, eq=False)
class CurveSegment:
    """One connected piece of a crossing curve inside the box: per point tau1, tau2 [s], omega
    [rad/s] (roots +-j omega there) and the gradient (n x 2: Re ds/dtau1, Re ds/dtau2
    [1/s^2]), which points to the side with two more roots in the right half-plane."""

    tau1: np.ndarray
    tau2: np.ndarray
    omega: np.ndarray
    gradient: np.ndarray

    @property
    def points(self) -> np.ndarray:
        return np.column_stack([self.tau1, self.tau2])

    @property
    def direction(self) -> np.ndarray:
        """Unit normals towards the side with two more unstable roots."""
        return self.gradient / np.linalg.norm(self.gradient, axis=1, keepdims=True)

    def to_json(self) -> dict:
        return jsonable(asdict(self))


@dataclass(frozen=True, eq=False)
class CrossingCurves:
    """The stability crossing curves of a two-delay system in [0, tau1_max] x [0, tau2_max].

    segments: the `CurveSegment` pieces (a curve copy leaving and re-entering the box gives
    several); omega_max: the largest frequency searched [rad/s] (by default the bound
    ||A|| + ||B1|| + ||B2||, so no crossing is left out); loops: the curves traced in
    (omega, theta1, theta2), each (omega, theta1, theta2) arrays, theta unwrapped;
    consensus_dimension: dim ker(A + B1 + B2) (a zero root for every delay);
    zero_root_line: (a0, a1, a2) with the zero root double on a0 + a1 tau1 + a2 tau2 = 0
    (None without a one-dimensional consensus kernel); unstable_at_origin: roots with
    Re s > 0 at tau = (0, 0) (eigenvalues of A + B1 + B2); unfinished: curve ends where the
    continuation stopped short (a double root, too many steps); 0: each closed or hit omega 0.
    """

    dde: LinearDDE
    tau_max: tuple[float, float]
    omega_max: float
    segments: tuple[CurveSegment, ...]
    loops: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]
    consensus_dimension: int
    zero_root_line: tuple[float, float, float] | None
    unstable_at_origin: int
    unfinished: int = 0

    # ------------------------------------------------------------------ counting
    def unstable_counts(self, points) -> np.ndarray:
        """Number of characteristic roots with Re s > 0 at each (tau1, tau2) of ``points``
        (shape (m, 2), seconds), counted by `delaystab.exact_analysis.spectrum.rightmost_roots` with a list
        complete to the right of 0 (multiplicities included; the zero root of a consensus
        mode is not counted). Points on a curve have roots on the axis, not counted."""
        out = []
        for pt in np.atleast_2d(np.asarray(points, dtype=float)):
            k = 8 * self.dde.n_states
            while True:                      # until the list reaches Re s <= 0
                with np.errstate(over="ignore", invalid="ignore"):   # its Newton may run off
                    spectrum = rightmost_roots(self.dde, k=k, taus=list(pt), complete_to=0.0)
                tol = ABSCISSA_TOL * spectrum.scale
                if spectrum.complete_above > tol:
                    raise AnalysisError(f"the spectrum at tau = {pt} [s] is not known to be "
                                        "complete in the right half-plane")
                if len(spectrum.roots) < k or spectrum.roots[-1].real <= tol:
                    break
                k *= 2
            out.append(sum(m for r, m in zip(spectrum.roots, spectrum.multiplicities) if r.real > tol))
        return np.array(out, dtype=int)

    def segment_crossings(self, p, q) -> list[dict]:
        """Where the straight segment tau = p + r (q - p), r in [0, 1], meets the curves,
        each point polished by Newton's method on Delta(j omega; tau(r)) v = 0: dicts with
        r, tau (s), omega (rad/s) and ``change`` (+2 or -2: unstable roots gained there
        going from p to q, the sign of g . (q - p))."""
        p = np.asarray(p, dtype=float)
        d, found = np.asarray(q, dtype=float) - p, []
        for seg in self.segments:
            a, e = seg.points[:-1], np.diff(seg.points, axis=0)
            den, w = e[:, 1] * d[0] - e[:, 0] * d[1], a - p      # p + r d = a + t e
            with np.errstate(divide="ignore", invalid="ignore"):
                r = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / den
                t = (w[:, 0] * d[1] - w[:, 1] * d[0]) / den
            for i in np.flatnonzero((np.abs(den) > 0) & (r >= -1e-9) & (r <= 1 + 1e-9)
                                    & (t >= 0) & (t <= 1)):
                om = seg.omega[i] + t[i] * (seg.omega[i + 1] - seg.omega[i])
                hit = self._polish_on_segment(p, d, float(r[i]), float(om))
                if hit is None or not -1e-12 <= hit[0] <= 1 + 1e-12 or any(
                        abs(hit[0] - h["r"]) < 1e-8 and abs(hit[1] - h["omega"]) < 1e-6 *
                        (1 + hit[1]) for h in found):
                    continue                 # off the segment, or a point already found
                tau = p + hit[0] * d
                found.append({"r": hit[0], "tau": tau, "omega": hit[1],
                              "change": 2 if _gradient(self.dde, hit[1], tau) @ d > 0 else -2})
        return sorted(found, key=lambda h: h["r"])

    def predicted_counts(self, points) -> np.ndarray:
        """Unstable roots at each point as the curves say: `unstable_at_origin` plus the
        changes along the segment from (0, 0) to the point (`segment_crossings`). Not valid
        across a `zero_root_line`; a point on a curve gets the count on one side."""
        return np.array([self.unstable_at_origin +
                         sum(h["change"] for h in self.segment_crossings((0.0, 0.0), pt))
                         for pt in np.atleast_2d(np.asarray(points, dtype=float))], dtype=int)

    def distance_to_curves(self, points) -> np.ndarray:
        """Euclidean distance [s] from each point to the nearest curve polyline."""
        return np.array([min((_chord_distance(pt, s.points[:-1], np.diff(s.points, axis=0))
                              for s in self.segments), default=math.inf)
                         for pt in np.atleast_2d(np.asarray(points, dtype=float))])

    def _polish_on_segment(self, p, d, r, omega):
        """Newton on Delta(j omega; p + r d) v = 0, c^H v = 1 in (v, omega, r)."""
        N, (B1, B2) = self.dde.n_states, self.dde.Bs
        v = c = np.linalg.svd(_delta(self.dde, omega, p + r * d))[2][-1].conj()
        for _ in range(30):
            tau = p + r * d
            z, D = np.exp(-1j * omega * tau), _delta(self.dde, omega, tau)
            dD = np.eye(N) + tau[0] * B1 * z[0] + tau[1] * B2 * z[1]      # Delta'(j omega)
            cols = [np.append(1j * dD @ v, 0),
                    np.append(1j * omega * (d[0] * B1 * z[0] + d[1] * B2 * z[1]) @ v, 0)]
            F = np.append(D @ v, c.conj() @ v - 1)
            J = _real_system(np.vstack([D, c.conj()]), cols)
            step = np.linalg.lstsq(J, -np.concatenate([F.real, F.imag]), rcond=None)[0]
            v = v + step[:N] + 1j * step[N:2 * N]
            omega, r = omega + step[2 * N], r + step[2 * N + 1]
            if abs(step[2 * N]) + abs(step[2 * N + 1]) < 1e-14 * (1 + abs(omega)):
                break
        tau = p + r * d
        res = np.linalg.svd(_delta(self.dde, omega, tau), compute_uv=False)[-1]
        return (r, omega) if omega > 0 and res < 1e-9 * (1 + omega) else None

    def to_json(self) -> dict:
        """Through `delaystab.jsonio`: the box [s], omega_max [rad/s], the consensus data and
        every segment (tau1, tau2 [s], omega [rad/s], gradient [1/s^2])."""
        return jsonable({"tau_max": list(self.tau_max), "omega_max": self.omega_max,
                         "consensus_dimension": self.consensus_dimension,
                         "zero_root_line": self.zero_root_line,
                         "unstable_at_origin": self.unstable_at_origin,
                         "unfinished": self.unfinished,
                         "segments": [s.to_json() for s in self.segments]})


# --------------------------------------------------------------------------- numerics

def _delta(dde: LinearDDE, omega: float, tau) -> np.ndarray:
    z = np.exp(-1j * omega * np.asarray(tau))
    return 1j * omega * np.eye(dde.n_states) - dde.A - dde.Bs[0] * z[0] - dde.Bs[1] * z[1]


def _gradient(dde: LinearDDE, omega: float, tau) -> np.ndarray:
    """(Re ds/dtau1, Re ds/dtau2) [1/s^2] of the root s = j omega at ``tau`` (module
    docstring): ds/dtau_k = -s u^H B_k z_k v / (u^H Delta'(s) v)."""
    z = np.exp(-1j * omega * np.asarray(tau))
    U, _, Vh = np.linalg.svd(_delta(dde, omega, tau))
    u, v = U[:, -1].conj(), Vh[-1].conj()
    b = [u @ B @ v * zk for B, zk in zip(dde.Bs, z)]
    den = u @ v + tau[0] * b[0] + tau[1] * b[1]
    return np.array([(-1j * omega * bk / den).real for bk in b])


class _Tracer:
    """Newton and pseudo-arclength continuation of Delta(j omega; theta) v = 0, c^H v = 1 in
    x = (Re v, Im v, omega / omega_scale, theta1, theta2)."""

    def __init__(self, dde: LinearDDE, omega_scale: float, tau_max):
        self.dde, self.N, self.ws = dde, dde.n_states, omega_scale
        self.T = np.array(tau_max, dtype=float)
        self.B1, self.B2 = dde.Bs

    def split(self, x):
        return x[:self.N] + 1j * x[self.N:2 * self.N], x[2 * self.N] * self.ws, *x[-2:]

    def system(self, x, c):
        v, w, t1, t2 = self.split(x)
        z1, z2 = np.exp(-1j * t1), np.exp(-1j * t2)
        D = 1j * w * np.eye(self.N) - self.dde.A - self.B1 * z1 - self.B2 * z2
        F = np.append(D @ v, c.conj() @ v - 1)
        cols = [np.append(1j * self.ws * v, 0), np.append(1j * z1 * self.B1 @ v, 0),
                np.append(1j * z2 * self.B2 @ v, 0)]
        return np.concatenate([F.real, F.imag]), _real_system(np.vstack([D, c.conj()]), cols)

    def newton(self, x, c, row, target, iterations=12):
        """Solve F(x) = 0 with the extra equation row . x = target; None if no convergence."""
        for _ in range(iterations):
            F, J = self.system(x, c)
            try:                             # singular: a double root, or a tangent constraint
                step = np.linalg.solve(np.vstack([J, row]), -np.append(F, row @ x - target))
            except (np.linalg.LinAlgError, ValueError):
                return None
            if not np.all(np.isfinite(step)):
                return None
            x = x + step
            if np.linalg.norm(step[2 * self.N:]) < 1e-13 and np.linalg.norm(step) < 1e-11:
                return x
        F, _ = self.system(x, c)
        return x if np.linalg.norm(F) < 1e-10 else None

    def tangent(self, x, c, previous=None):
        _, J = self.system(x, c)
        t = np.linalg.svd(J)[2][-1]
        t = t / np.linalg.norm(t[2 * self.N:])
        return -t if previous is not None and t @ previous < 0 else t

    def step_limit(self, x, t):
        """The step moving the box's copies by 1 % of the box (MAX_STEP if none is in it)."""
        _, w, t1, t2 = self.split(x)
        if w <= 0 or (t1 % TWO_PI) > 1.2 * w * self.T[0] or (t2 % TWO_PI) > 1.2 * w * self.T[1]:
            return MAX_STEP
        p = t[2 * self.N:]
        rate = (abs(p[1]) + abs(p[2]) + self.T.max() * abs(p[0]) * self.ws) / w
        return float(min(MAX_STEP, 0.01 * self.T.max() / max(rate, 1e-300)))

    def trace(self, x0, c0, direction, max_steps=4000):
        """Points (rows of x) from x0 along +-tangent, and how it ended: "closed" (back at x0
        on the torus), "zero" (omega -> 0), "stuck" (no step converged) or "steps" (too many)."""
        n0 = 2 * self.N
        xs, x, c, h, length = [x0], x0, c0, 0.2 * MAX_STEP, 0.0
        t = direction * self.tangent(x0, c0)
        for _ in range(max_steps):
            h = min(h, self.step_limit(x, t))
            while True:
                pred = x + h * t
                row = np.concatenate([np.zeros(n0), t[n0:]])
                new = self.newton(pred, c, row, row @ pred)
                if new is not None:
                    t_new = self.tangent(new, c, t)
                    if t_new @ t > 0.9 * np.linalg.norm(t_new) * np.linalg.norm(t):
                        break
                h *= 0.5
                if h < 1e-9:                # stuck (a double root): end the curve here
                    return np.array(xs), "stuck"
            length += np.linalg.norm((new - x)[n0:])
            x, t, v = new, t_new, self.split(new)[0]
            c = v / np.vdot(v, v).real
            xs.append(x)
            if self.split(x)[1] < OMEGA_MIN_REL * self.ws:
                return np.array(xs), "zero"
            back = np.concatenate([(x - x0)[n0:n0 + 1], _wrap((x - x0)[n0 + 1:])])
            if length > 4 * MAX_STEP and np.linalg.norm(back) < 1.5 * h:
                xs.append(x0.copy())
                xs[-1][n0 + 1:] += (x - x0)[n0 + 1:] - back[1:]
                return np.array(xs), "closed"
            h = min(MAX_STEP, 1.5 * h)
        return np.array(xs), "steps"


def _seeds(dde: LinearDDE, grid: int, tol: float):
    """(theta1, theta2, fixed index) of points where the count of eigenvalues of M with
    Re > 0 and modulus > tol (a zero eigenvalue, e.g. a network's consensus mode for every
    theta, cannot cross at omega > 0) changes along an edge of the torus grid (bisection)."""
    A, (B1, B2) = dde.A, dde.Bs
    th = TWO_PI * np.arange(grid) / grid

    def counts(t1, t2):
        M = (A + B1 * np.exp(-1j * t1)[..., None, None] + B2 * np.exp(-1j * t2)[..., None, None])
        ev = np.linalg.eigvals(M)
        return ((ev.real > 0) & (np.abs(ev) > tol)).sum(axis=-1)

    T1, T2 = np.meshgrid(th, th, indexing="ij")
    n = counts(T1, T2)
    out = []
    for axis in (1, 0):                      # edges along theta2 (theta1 fixed), then theta1
        change = n != np.roll(n, -1, axis=axis)
        i, j = np.nonzero(change)
        fixed = (T1 if axis == 1 else T2)[i, j]
        lo = (T2 if axis == 1 else T1)[i, j]
        hi, n_lo = lo + TWO_PI / grid, n[i, j]
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            same = (counts(fixed, mid) if axis == 1 else counts(mid, fixed)) == n_lo
            lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
        out += [(f, m, 1) if axis == 1 else (m, f, 0) for f, m in zip(fixed, 0.5 * (lo + hi))]
    return out


def crossing_curves(dde: LinearDDE, tau1_max: float, tau2_max: float, *,
                    omega_max: float | None = None, grid: int = GRID) -> CrossingCurves:
    """The stability crossing curves of ``dde`` (exactly two delay terms; their delays are
    ignored) in [0, tau1_max] x [0, tau2_max] [s], for crossing frequencies in
    (0, omega_max] [rad/s] (default ||A|| + ||B1|| + ||B2||: all of them). ``grid``: torus
    grid points per angle for the seeds (module docstring)."""
    if len(dde.terms) != 2:
        raise SpecError(f"crossing curves need exactly two delay terms, got {len(dde.terms)}",
                        key="delays")
    for name, v in (("tau1_max", tau1_max), ("tau2_max", tau2_max)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise SpecError(f"expected a positive finite delay [s], got {v!r}", key=name)
    if not any(np.any(B) for B in dde.Bs):
        raise SpecError("both delayed matrices are zero: no delay dependence", key="delays")
    A, (B1, B2), N = dde.A, dde.Bs, dde.n_states
    bound = float(sum(np.linalg.norm(M, 2) for M in (A, B1, B2)))
    omega_max, ws = bound if omega_max is None else float(omega_max), max(bound, 1e-12)
    tracer = _Tracer(dde, ws, (tau1_max, tau2_max))
    loops, chords, unfinished = [], [], 0    # chords: starts, vectors in (w/ws, th1, th2)
    for t1, t2, free in _seeds(dde, grid, 10 * OMEGA_MIN_REL * ws):
        M = A + B1 * np.exp(-1j * t1) + B2 * np.exp(-1j * t2)
        lam, V = np.linalg.eig(M)
        near = np.abs(lam.real) + np.where(np.abs(lam) > 10 * OMEGA_MIN_REL * ws, 0, np.inf)
        v = V[:, j := int(np.argmin(near))] / np.linalg.norm(V[:, j])
        if N > 1 and np.linalg.svd(M - lam[j] * np.eye(N), compute_uv=False)[-2] < 1e-7 * ws:
            raise AnalysisError("a root on the imaginary axis with two independent eigenvectors "
                                "(identical subsystems?): decompose the system first")
        row, x = np.zeros(2 * N + 3), np.concatenate([v.real, v.imag, [lam[j].imag / ws, t1, t2]])
        row[2 * N + 1 + (1 - free)] = 1.0    # the angle that was not bisected stays fixed
        if (x := tracer.newton(x, v.copy(), row, row @ x, iterations=30)) is None:
            continue
        if x[2 * N] < 0:                     # the conjugate point (-omega, -theta): real matrices
            x = np.concatenate([x[:N], -x[N:2 * N], -x[2 * N:]])
        x[2 * N + 1:] %= TWO_PI
        if x[2 * N] < 10 * OMEGA_MIN_REL:
            continue                         # the zero root of a consensus mode
        if chords and _chord_distance(x[2 * N:], np.vstack(chords[0::2]),
                                      np.vstack(chords[1::2]), angles=True) < SAME_CURVE_TOL:
            continue
        c = tracer.split(x)[0] / np.vdot(x[:2 * N], x[:2 * N])
        fwd, end = tracer.trace(x, c, +1)
        bwd, end2 = (fwd[:1], "closed") if end == "closed" else tracer.trace(x, c, -1)
        unfinished += sum(e in ("stuck", "steps") for e in (end, end2))
        chords += [(P := np.vstack([bwd[::-1], fwd[1:]])[:, 2 * N:])[:-1], np.diff(P, axis=0)]
        loops.append((P[:, 0] * ws, P[:, 1], P[:, 2]))
    segments = [seg for w, th1, th2 in loops for seg in
                _box_copies(dde, w, th1, th2, (w > 0) & (w <= omega_max), (tau1_max, tau2_max))]
    c, line, X = dde.consensus_dimension, None, dde.consensus_basis
    Y = dde.reduction.left_basis
    if c == 1 and Y.shape[1] == 1:
        co = np.array([(Y.T @ M @ X).item() for M in (np.eye(N), B1, B2)])
        line = tuple(float(a) for a in co / np.abs(co).max())
    at0 = int((np.linalg.eigvals(dde.coupling_sum).real > ABSCISSA_TOL * max(1.0, bound)).sum())
    return CrossingCurves(dde, (float(tau1_max), float(tau2_max)), omega_max, tuple(segments),
                          tuple(loops), c, line, at0, unfinished)


def _box_copies(dde, w, th1, th2, keep, box):
    """Every copy (k, m) of a traced curve that enters the box, split into runs inside it
    (each run extended by one point on both sides, so that it reaches the box's edges)."""
    (T1, T2), out = box, []
    if not keep.any():
        return out
    ww = np.where(keep, w, np.nan)
    ks = range(int(math.floor(np.nanmin(-th1) / TWO_PI)) - 1,
               int(math.ceil(np.nanmax(ww * T1 - th1) / TWO_PI)) + 2)
    ms = range(int(math.floor(np.nanmin(-th2) / TWO_PI)) - 1,
               int(math.ceil(np.nanmax(ww * T2 - th2) / TWO_PI)) + 2)
    for k in ks:
        tau1 = (th1 + TWO_PI * k) / ww
        for m in ms:
            tau2 = (th2 + TWO_PI * m) / ww
            inside = keep & (tau1 >= 0) & (tau1 <= T1) & (tau2 >= 0) & (tau2 <= T2)
            grown = inside | np.r_[False, inside[:-1]] | np.r_[inside[1:], False]
            idx = np.flatnonzero(grown & keep)
            for run in [r for r in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
                        if len(r) > 1]:
                taus = np.column_stack([tau1[run], tau2[run]])
                grad = np.array([_gradient(dde, w[i], t) for i, t in zip(run, taus)])
                out.append(CurveSegment(taus[:, 0], taus[:, 1], w[run].copy(), grad))
    return out
