"""Candidate crossing points (phi, omega) of `delaystab.exact_analysis.crossings`, found two independent
ways (see that module's docstring): the adaptive sweep of the eigenvalues of M(phi) over a
period, and the Kronecker-sum pencil for small commensurate systems (J. Chen, G. Gu,
C. N. Nett, Systems & Control Letters 26, 1995). Each candidate is polished afterwards.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..model.dde import LinearDDE
from .root_tendency import Ray, phase_matrix

#: Evaluation budget of the sweep (eigendecompositions of M(phi)).
SWEEP_BUDGET = 20000

class _Point:
    """Eigen-data of M(phi), by clusters of (numerically) equal eigenvalues: networks of
    identical joints or symmetric graphs have semisimple multiple eigenvalues for every phi,
    and such a cluster moves as one branch. For each cluster: the eigenvalue, its
    multiplicity, the norm of its spectral projector (the first-order bound on how fast it
    can move is that norm times ||M'(phi)||), its derivative in phi (the mean of the
    eigenvalues of (U^H V)^{-1} U^H M' V) and one right eigenvector."""

    __slots__ = ("phi", "lam", "mult", "vr", "kappa", "dlam")

    def __init__(self, dde, ray, phi, cluster_tol):
        M, dM = phase_matrix(dde, ray, phi)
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



def sweep_candidates(dde: LinearDDE, ray: Ray, phi_end: float, zero_roots: int):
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
        on_zero_a, on_zero_b = zero_branch(Pa), zero_branch(Pb)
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
            # off the axis means by more than rounding: a branch within `tiny` of it (at an
            # end, or at its extremum inside) may touch it there, and is refined down to a
            # candidate (a tangency at phi = 0 in a larger system has Re lambda = -3e-16);
            # not the zero root's branch, whose real part is O(phi^2) near phi = 0
            clear = 0.0 if (za or zb or on_zero_a[i] or on_zero_b[j]) else tiny
            if (np.all(vals > clear) or np.all(vals < -clear)) \
                    and np.sign(actual) == np.sign(vals[0]) and err <= 0.1 * abs(actual):
                continue                             # this branch stays off the axis
            changes = np.flatnonzero(np.diff(np.sign(vals)) != 0)
            if fa * fb < 0 and len(changes) == 1 and min(abs(fa), abs(fb)) > tiny \
                    and not (za or zb) and err <= 1e-2 * min(abs(fa), abs(fb)) + tiny:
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


def kronecker_candidates(dde: LinearDDE, ray: Ray):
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
        M, _ = phase_matrix(dde, ray, phi)
        lam, V = np.linalg.eig(M)
        for i in np.flatnonzero(np.abs(lam.real) < 1e-4 * max(1.0, scale)):
            out.append((phi, lam[i], V[:, i]))
    return out


def kronecker_singular(dde: LinearDDE, ray: Ray) -> bool:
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


#: a polished axis point with omega below this, relative to the system's scale, is examined
#: as a point of the root s = 0 (`zero_root_point`)
ZERO_BRANCH = 1e-3
#: M(phi0) is singular when its smallest singular value is below this, relative to the scale
SINGULAR_TOL = 1e-10


def _branch(dde: LinearDDE, ray: Ray, phi: float, near: complex, tol: float) -> complex:
    """The eigenvalue of M(phi) nearest ``near``, averaged over its cluster (within ``tol``):
    a semisimple multiple eigenvalue moves as one branch, and the mean of a cluster is smooth
    in phi (the trace of its spectral projection)."""
    lam = np.linalg.eigvals(phase_matrix(dde, ray, phi)[0])
    k = int(np.argmin(np.abs(lam - near)))
    return complex(lam[np.abs(lam - lam[k]) <= tol].mean())


def zero_root_point(dde: LinearDDE, ray: Ray, phi: float, omega: float, scale: float) -> bool:
    """Whether the axis point j omega of M(phi), |omega| small (below `ZERO_BRANCH` times
    ``scale``), is the root s = 0 seen through rounding: the eigenvalue branch through j omega
    reaches 0 at a phase phi0 near phi where M(phi0) is singular (smallest singular value below
    `SINGULAR_TOL` times ``scale``), staying on the axis to rounding in between. Such a point
    is no crossing: s = 0 is reached at no finite factor r when phi0 != 0 (r = phi0 / omega
    with omega = 0; det(-A - sum B_k e^{-j phi0 c_k}) = 0 does not make s = 0 a root at any
    delay, e^{-0 tau} = 1), and at phi0 = 0 it is the consensus zero root, present for every
    delay and counted apart (`crossings._zero_root_events`). The branch there is tangent to
    the axis (its real part is second order in phi - phi0), so Newton's polishing stops about
    sqrt(eps) from it, at a small spurious omega and a factor phi / omega far beyond any
    range. phi0 is found by Newton's method on the branch, lambda(phi) = 0 (derivative by a
    central difference)."""
    if abs(omega) > ZERO_BRANCH * scale:
        return False
    tol, x, lam, slope = 1e-6 * scale, phi, 1j * omega, 0.0
    for _ in range(12):
        lam = _branch(dde, ray, x, lam, tol)
        h = 1e-7 * (1.0 + abs(x))
        slope = (_branch(dde, ray, x + h, lam, tol) - _branch(dde, ray, x - h, lam, tol)) / (2 * h)
        if slope == 0:
            return False
        step = (lam / slope).real
        x -= step
        if abs(step) <= 1e-15 * (1.0 + abs(x)):
            break
    if abs(x - phi) > 10 * abs(omega) / abs(slope) + 1e-12 * (1.0 + abs(phi)):
        return False                         # a singular phase, but not this branch's
    if np.linalg.svd(phase_matrix(dde, ray, x)[0], compute_uv=False)[-1] > SINGULAR_TOL * scale:
        return False
    middle = _branch(dde, ray, 0.5 * (x + phi), 0.5j * omega, tol)
    return abs(middle.real) <= 1e-9 * scale
