"""Characteristic roots of x' = A x + sum_k B_k x(t - tau_k): the rightmost ones, polished to
machine precision, and the spectral abscissa (the exponential decay rate).

Method. The infinitesimal generator of the DDE's solution semigroup is discretised by
Chebyshev collocation of the history segment on [-tau_max, 0] (D. Breda, S. Maset,
R. Vermiglio, "Pseudospectral differencing methods for characteristic roots of delay
differential equations", SIAM J. Sci. Comput. 27(2), 2005): with M + 1 Chebyshev extremal
nodes theta_0 = 0 > ... > theta_M = -tau_max, the state is the vector of values u_j at the
nodes, the rows j = 1..M differentiate the interpolating polynomial, and row 0 imposes the
DDE u_0' = A u_0 + sum_k B_k p(-tau_k). The matrix's eigenvalues approximate the roots.
Every candidate is then polished by Newton's method on the nonlinear eigenvalue problem
Delta(s) v = 0, Delta(s) = s I - A - sum_k B_k e^{-s tau_k}, with the normalisation
c^H v = 1, and kept only when the relative residual ||Delta(s) v|| / (||v|| (|s| + ||A|| +
sum_k ||B_k|| |e^{-s tau_k}|)) is below `ROOT_RESIDUAL_TOL`.

The zero root. When A + sum_k B_k is singular (the consensus mode of the seed's scheme)
s = 0 is a root for every delay, with the consensus subspace ker(A + sum B_k) as its
eigenspace. It is reported separately, exactly, and is semisimple iff
Y^T (I + sum_k tau_k B_k) X is nonsingular (X, Y bases of the right and left kernels):
Delta'(0) restricted to the kernel. Stability then means convergence to the consensus
subspace: the zero root semisimple and every other root in the open left half-plane.

Size: about 470 lines: collocation, Newton polishing, the completeness bound and the zero
root belong together (the bound is a promise about the polished list). The stability
chart's data along the delay are `delaystab.exact_analysis.chart`'s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_limits

from ..model.dde import LinearDDE
from ..errors import SpecError
from ..jsonio import jsonable

#: Largest accepted relative residual of a polished root.
ROOT_RESIDUAL_TOL = 1e-11
#: A spectral abscissa within this (relative to the system's scale) of 0 is "marginal".
ABSCISSA_TOL = 1e-9
#: Smallest/largest number of Chebyshev collocation intervals, and the largest collocation
#: matrix (N (M + 1) rows) built without an explicit ``nodes`` (a dense eigenvalue problem).
MIN_NODES, MAX_NODES, MAX_SIZE = 10, 80, 4000


# --------------------------------------------------------------------------- collocation

def chebyshev_differentiation(M: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev extremal points x_j = cos(j pi / M) on [-1, 1] and the differentiation
    matrix of the interpolating polynomial (L. N. Trefethen, Spectral Methods in MATLAB,
    2000, ch. 6), diagonal by the negative-sum trick."""
    x = np.cos(np.pi * np.arange(M + 1) / M)
    c = np.ones(M + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** np.arange(M + 1)
    dX = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dX + np.eye(M + 1))
    D -= np.diag(D.sum(axis=1))
    return x, D


def lagrange_row(x: np.ndarray, point: float) -> np.ndarray:
    """Values at ``point`` of the Lagrange basis on the Chebyshev extremal points ``x``
    (barycentric formula, weights (-1)^j with the end ones halved)."""
    hit = np.isclose(x, point, rtol=0, atol=1e-14)
    if hit.any():
        return hit.astype(float) / hit.sum()
    w = (-1.0) ** np.arange(len(x))
    w[0] *= 0.5
    w[-1] *= 0.5
    t = w / (point - x)
    return t / t.sum()


def root_modulus_bound(dde: LinearDDE, sigma: float, taus=None) -> float:
    """rho(sigma) = ||A|| + sum_k ||B_k|| e^{-sigma tau_k}: every root with Re s >= sigma has
    |s| <= rho(sigma), since s is an eigenvalue of A + sum_k B_k e^{-s tau_k}."""
    taus = dde.taus if taus is None else taus
    return float(np.linalg.norm(dde.A, 2)
                 + sum(np.linalg.norm(B, 2) * math.exp(min(700.0, -sigma * tau))
                       for B, tau in zip(dde.Bs, taus)))


def trusted_radius(M: int, tau_max: float) -> float:
    """|s| up to which the collocation with M intervals resolves roots: |s| tau_max <= M
    (its spurious eigenvalues appear from about 1.8 M / tau_max on)."""
    return M / tau_max


def completeness_bound(dde: LinearDDE, M: int, taus) -> float:
    """sigma* such that every root with Re s > sigma* lies in the trusted disc of the
    collocation with M intervals, so the computed list is complete to the right of sigma*:
    the smallest sigma with rho(sigma) <= trusted radius (+inf if none)."""
    R = trusted_radius(M, max(taus))
    if root_modulus_bound(dde, 1e6, taus) >= R:
        return math.inf
    lo, hi = -1.0, 1.0
    while root_modulus_bound(dde, lo, taus) <= R and lo > -1e6:
        lo *= 2.0
    while root_modulus_bound(dde, hi, taus) > R:
        hi *= 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if root_modulus_bound(dde, mid, taus) <= R:
            hi = mid
        else:
            lo = mid
    return hi


def nodes_for(dde: LinearDDE, sigma: float, taus) -> int:
    """Collocation intervals whose trusted disc holds every root with Re s >= sigma."""
    return int(math.ceil(1.05 * root_modulus_bound(dde, sigma, taus) * max(taus))) + 2


def max_nodes(dde: LinearDDE) -> int:
    """The most collocation intervals used without an explicit request: `MAX_NODES`, and
    fewer for large systems so that the matrix has at most `MAX_SIZE` rows."""
    return int(max(MIN_NODES, min(MAX_NODES, MAX_SIZE // dde.n_states - 1)))


def default_nodes(dde: LinearDDE, taus=None) -> int:
    """Collocation intervals M for a complete list of the roots with Re s >= -1/tau_max
    (at least `MIN_NODES`, at most `max_nodes`)."""
    taus = dde.taus if taus is None else taus
    return int(min(max_nodes(dde), max(MIN_NODES, nodes_for(dde, -1.0 / max(taus), taus))))


def generator_matrix(dde: LinearDDE, M: int, taus=None) -> np.ndarray:
    """The N (M + 1) square collocation matrix of the infinitesimal generator (Breda,
    Maset & Vermiglio 2005); its eigenvalues approximate the characteristic roots."""
    taus = dde.taus if taus is None else tuple(taus)
    N = dde.n_states
    tau_max = max(taus)
    x, Dx = chebyshev_differentiation(M)
    D = Dx * (2.0 / tau_max)            # theta = tau_max (x - 1) / 2
    G = np.zeros((N * (M + 1), N * (M + 1)))
    G[N:, :] = np.kron(D[1:, :], np.eye(N))
    G[:N, :N] = dde.A
    for B, tau in zip(dde.Bs, taus):
        row = lagrange_row(x, 1.0 - 2.0 * tau / tau_max)
        for j in np.flatnonzero(row):
            G[:N, j * N:(j + 1) * N] += row[j] * B
    return G


# --------------------------------------------------------------------------- polishing

def characteristic(dde: LinearDDE, s: complex, taus) -> tuple[np.ndarray, np.ndarray]:
    """Delta(s) = s I - A - sum B_k e^{-s tau_k} and Delta'(s) = I + sum tau_k B_k e^{-s tau_k}."""
    N = dde.n_states
    D = s * np.eye(N) - dde.A
    dD = np.eye(N, dtype=complex)
    for B, tau in zip(dde.Bs, taus):
        e = np.exp(-s * tau)
        D = D - e * B
        dD = dD + (tau * e) * B
    return D, dD


def _scale(dde: LinearDDE, s: complex, taus, norms) -> float:
    nA, nB = norms
    return abs(s) + nA + sum(n * abs(np.exp(-s * tau)) for n, tau in zip(nB, taus))


def _norms(dde: LinearDDE):
    return np.linalg.norm(dde.A, 2), [np.linalg.norm(B, 2) for B in dde.Bs]


def residual(dde: LinearDDE, s: complex, v: np.ndarray, taus=None, norms=None) -> float:
    """Relative residual ||Delta(s) v|| / (||v|| (|s| + ||A|| + sum ||B_k|| |e^{-s tau_k}|))."""
    taus = dde.taus if taus is None else taus
    norms = _norms(dde) if norms is None else norms
    D, _ = characteristic(dde, s, taus)
    num = float(np.linalg.norm(D @ v))
    den = float(np.linalg.norm(v) * _scale(dde, s, taus, norms))
    return 0.0 if num == 0.0 and den == 0.0 else num / den    # s = 0 of x' = 0: exact


def polish(dde: LinearDDE, s0: complex, v0=None, taus=None, iterations: int = 40, norms=None):
    """Newton's method on [Delta(s) v = 0, c^H v = 1] from (s0, v0).

    Returns ``(s, v, residual)``; the residual is relative (see `residual`).
    """
    taus = dde.taus if taus is None else taus
    norms = _norms(dde) if norms is None else norms
    N = dde.n_states
    s = complex(s0)
    if v0 is None:
        D, _ = characteristic(dde, s, taus)
        v0 = np.linalg.svd(D)[2][-1].conj()
    v = np.asarray(v0, dtype=complex)
    v = v / np.linalg.norm(v)
    c = v.copy()
    J = np.zeros((N + 1, N + 1), dtype=complex)
    J[N, :N] = c.conj()
    tau_max = max(taus, default=0.0)
    for _ in range(iterations):
        if tau_max * -s.real > 600:      # e^{-s tau} would overflow: Newton has run off left
            return s, v, math.inf
        D, dD = characteristic(dde, s, taus)
        J[:N, :N] = D
        J[:N, N] = dD @ v
        rhs = -np.concatenate([D @ v, [c.conj() @ v - 1.0]])
        try:
            step = np.linalg.solve(J, rhs)
        except np.linalg.LinAlgError:
            break
        v = v + step[:N]
        s = s + step[N]
        if not np.isfinite(s) or abs(s) > 1e12:
            break
        if abs(step[N]) <= 4 * np.finfo(float).eps * (1.0 + abs(s)):
            break
    if not np.isfinite(s):
        return s, v, math.inf
    return s, v, residual(dde, s, v, taus, norms)


# --------------------------------------------------------------------------- the zero root

def zero_root_semisimple(dde: LinearDDE, taus=None) -> bool | None:
    """Whether the zero root (present iff A + sum B_k is singular) is semisimple, i.e. its
    multiplicity equals dim ker(A + sum B_k): Y^T Delta'(0) X nonsingular. None if there
    is no zero root."""
    c = dde.consensus_dimension
    if c == 0:
        return None
    taus = dde.taus if taus is None else taus
    X = dde.consensus_basis
    Y = dde.reduction.left_basis
    if Y.shape[1] != c:
        return False
    dD = np.eye(dde.n_states)
    for B, tau in zip(dde.Bs, taus):
        dD = dD + tau * B
    T = Y.T @ dD @ X
    sv = np.linalg.svd(T, compute_uv=False)
    return bool(sv.min() > 1e-10 * max(1.0, np.linalg.norm(dD, 2)))


# --------------------------------------------------------------------------- results

@dataclass(frozen=True, eq=False)
class Spectrum:
    """The rightmost characteristic roots at given constant delays.

    Attributes
    ----------
    taus: the delays [s] of the terms.
    roots: the rightmost polished roots (complex, conjugates listed separately), sorted by
        decreasing real part; the zero root of a consensus mode is not among them.
    residuals: their relative residuals.
    multiplicities: their geometric multiplicities dim ker Delta(s) (a network of identical
        joints repeats every root once per joint).
    zero_roots: multiplicity of the root s = 0 present for every delay (0 if none).
    zero_root_semisimple: whether that root is semisimple (None without it).
    spectral_abscissa: max real part of the roots other than the zero root [1/s]; solutions
        (their distance to the consensus subspace) decay like e^{spectral_abscissa t}.
    nodes: collocation intervals used.
    scale: ||A|| + sum ||B_k|| (at least 1), the size against which tolerances are relative.
    complete_above: every root with real part above this value is in `roots` (the bound
        rho(sigma) of `root_modulus_bound` against the collocation's trusted disc).
    """

    taus: tuple[float, ...]
    roots: np.ndarray
    residuals: np.ndarray
    multiplicities: np.ndarray
    zero_roots: int
    zero_root_semisimple: bool | None
    spectral_abscissa: float
    nodes: int
    scale: float
    complete_above: float = -math.inf

    def __repr__(self) -> str:
        return (f"Spectrum({len(self.roots)} rightmost roots at delays [s] "
                f"{', '.join(f'{t:.6g}' for t in self.taus[:4])}"
                f"{', ...' if len(self.taus) > 4 else ''}: spectral abscissa "
                f"{self.spectral_abscissa:.8g} 1/s, {self.verdict[:40]})")

    @property
    def stable(self) -> bool:
        """Every root other than the zero root strictly in the left half-plane (by more than
        the tolerance), and the zero root, if any, semisimple."""
        return (self.spectral_abscissa < -ABSCISSA_TOL * self.scale
                and self.zero_root_semisimple is not False)

    @property
    def verdict(self) -> str:
        if self.spectral_abscissa > ABSCISSA_TOL * self.scale:
            return "unstable"
        if not self.stable:
            return "marginal (a root on the imaginary axis, or a non-semisimple zero root)"
        if self.zero_roots:
            return "converges to the consensus subspace (zero root semisimple, all others in the open left half-plane)"
        return "asymptotically stable"

    def to_json(self) -> dict:
        """Through `delaystab.jsonio` (``roots_complete_above`` null: -inf, no bound)."""
        return jsonable({
            "taus": list(self.taus),
            "spectral_abscissa": self.spectral_abscissa,
            "stable": self.stable,
            "verdict": self.verdict,
            "zero_roots": self.zero_roots,
            "zero_root_semisimple": self.zero_root_semisimple,
            "rightmost_roots": [[float(r.real), float(r.imag)] for r in self.roots],
            "root_multiplicities": [int(m) for m in self.multiplicities],
            "residuals": [float(r) for r in self.residuals],
            "collocation_nodes": self.nodes,
            "roots_complete_above": self.complete_above,
        })


def rightmost_roots(dde: LinearDDE, k: int = 10, taus=None, nodes: int | None = None,
                    complete_to: float = -math.inf) -> Spectrum:
    """The ``k`` rightmost characteristic roots at the delays ``taus`` (default: the
    system's), computed by spectral collocation and polished by Newton (module docstring).
    The zero root of a consensus mode is reported separately in `Spectrum.zero_roots`.

    The collocation is refined until the list is complete down to the k-th root, or down to
    ``complete_to`` if that is larger (``complete_to=0``: enough to decide stability).

    Runs with one BLAS thread: on this project's 2-core machines OpenBLAS threads made a
    2200 x 2200 eigenvalue problem 15 times slower (3.2 s against 49 s, measured), and
    small problems slower too."""
    with threadpool_limits(limits=1, user_api="blas"):
        return _rightmost_roots(dde, k, taus, nodes, complete_to)


def _rightmost_roots(dde, k, taus, nodes, complete_to) -> Spectrum:
    taus = tuple(float(t) for t in (dde.taus if taus is None else taus))
    if len(taus) != len(dde.terms):
        raise SpecError(f"expected {len(dde.terms)} delays, got {len(taus)}", key="taus")
    norms = _norms(dde)
    scale = max(1.0, norms[0] + sum(norms[1]))
    c = dde.consensus_dimension
    semisimple = zero_root_semisimple(dde, taus)
    if not taus or max(taus) == 0.0:
        M, complete = 0, -math.inf
        found, unresolved = _polished_candidates(dde, k, taus, 0, norms, scale, c, semisimple)
    else:
        if nodes:
            M = nodes
        elif math.isfinite(complete_to):
            # only the roots right of complete_to are needed: start from what that takes
            M = int(min(max_nodes(dde), max(4, nodes_for(dde, complete_to - 0.1 / max(taus), taus))))
        else:
            M = default_nodes(dde, taus)
        while True:
            found, unresolved = _polished_candidates(dde, k, taus, M, norms, scale, c, semisimple)
            complete = completeness_bound(dde, M, taus)
            needed = sorted((s.real for s, _ in found), reverse=True)
            target = needed[k - 1] if len(needed) >= k else -math.inf
            target = max(target, complete_to)
            if nodes or M >= max_nodes(dde) or target >= complete:
                break
            want = nodes_for(dde, target - 0.05 * abs(target) - 0.1, taus) if math.isfinite(target) \
                else 2 * M
            M = int(min(max_nodes(dde), max(want, math.ceil(1.5 * M))))
    found.sort(key=lambda sr: (-sr[0].real, abs(sr[0].imag)))
    if len(found) > k and found[k - 1][0].imag != 0 and found[k][0] == found[k - 1][0].conjugate():
        k += 1                             # keep conjugate pairs together
    # the promise of complete_above holds for the list as returned: a root cut off here, or
    # an approximation that was never resolved into a root, raises the bound to its real part
    cut = [r.real for r, _ in found[k:]]
    complete = max([complete, unresolved, *cut])
    found = found[:k]
    roots = np.array([s for s, _ in found], dtype=complex)
    abscissa = float(roots.real.max()) if len(roots) else -math.inf
    mult = np.array([geometric_multiplicity(dde, r, taus) if M else 1 for r in roots], dtype=int)
    return Spectrum(taus=taus, roots=roots, residuals=np.array([r for _, r in found]),
                    multiplicities=mult, zero_roots=c, zero_root_semisimple=semisimple,
                    spectral_abscissa=abscissa, nodes=M, scale=scale,
                    complete_above=complete)


def _polished_candidates(dde, k, taus, M, norms, scale, c, semisimple):
    """Distinct roots from the approximations (collocation with M intervals, or exact
    eigenvalues of A + sum B_k when M == 0): polished, kept when the residual is small, the
    zero root excluded. Real matrices: roots come in conjugate pairs, so only the upper
    half-plane is polished and conjugates are added. Returns ([(root, residual)], unresolved):
    unresolved bounds the real parts of the candidates that were not turned into a listed root
    (not polished because k roots lie to their right, or whose Newton iteration failed), so
    a genuine root near one of them has real part at most that (-inf if none)."""
    N = dde.n_states
    if M == 0:
        ev, V = np.linalg.eig(dde.coupling_sum)
    else:
        # eigenvalues only: Newton starts from the null vector of Delta(s0) (an N x N SVD),
        # cheaper than the eigenvectors of the N (M + 1) collocation matrix
        ev = scipy.linalg.eigvals(generator_matrix(dde, M, taus), overwrite_a=True,
                                  check_finite=False)
        V = np.full((N, len(ev)), np.nan)
    candidates = list(zip(ev, V.T))
    if c:                                  # the c candidates closest to 0 approximate the zero root
        candidates.sort(key=lambda sv: abs(sv[0]))
        candidates = candidates[c:]
    candidates = [sv for sv in candidates if sv[0].imag >= -1e-9 * scale]
    if M:
        R = trusted_radius(M, max(taus))
        candidates = [sv for sv in candidates if abs(sv[0]) <= R]
    candidates.sort(key=lambda sv: -sv[0].real)
    found: list[tuple[complex, float]] = []
    zero_tol = 1e-9 * scale
    unresolved = -math.inf

    def skip(s0):
        nonlocal unresolved
        unresolved = max(unresolved, s0.real + 1e-6 * (1.0 + abs(s0)))

    for i, (s0, v0) in enumerate(candidates):
        if len(found) >= k and s0.real < min(r.real for r, _ in found) - 1e-6 * (1 + abs(s0)):
            # no remaining candidate can be among the k rightmost; the next few are polished
            # only to bound what is left out (their approximation's real part may be off)
            unresolved = max(unresolved, _left_out(dde, candidates[i:i + 4], found, taus, norms))
            break
        if any(abs(s0 - r) <= 1e-6 * (1.0 + abs(r)) for r, _ in found):
            continue                       # another copy of a (multiple) root already found
        if M == 0:
            s, res = complex(s0), 0.0
        else:
            s, _, res = polish(dde, s0, None, taus, norms=norms)
            if abs(s - s0) > 0.05 * (1.0 + abs(s0)):
                skip(s0)                   # Newton left for another root: s0 was not this one
                continue
        if not np.isfinite(s) or res > ROOT_RESIDUAL_TOL:
            skip(s0)
            continue
        if c and abs(s) < zero_tol and semisimple:
            continue                       # converged onto the known zero root
        if abs(s.imag) <= 1e-12 * (1.0 + abs(s)):
            s = complex(s.real, 0.0)
        if any(abs(s - r) <= 1e-8 * (1.0 + abs(s)) for r, _ in found):
            continue
        found.append((s, res))
        if s.imag != 0.0:
            found.append((s.conjugate(), res))
    return found, unresolved


def _left_out(dde, candidates, found, taus, norms) -> float:
    """An upper bound on the real part of the roots that the candidates (approximations not
    polished because k roots lie to their right, sorted by decreasing real part) stand for:
    the polished real part where Newton converges to a root not yet listed, else the
    approximation's real part with a margin; below the last candidate, its margin."""
    bound = -math.inf
    for s0, _ in candidates:
        s, _, res = polish(dde, s0, None, taus, norms=norms) if len(taus) else (s0, None, 0.0)
        near = np.isfinite(s) and res <= ROOT_RESIDUAL_TOL and abs(s - s0) <= 0.05 * (1.0 + abs(s0))
        listed = near and any(abs(s - r) <= 1e-8 * (1.0 + abs(s)) for r, _ in found)
        if near and not listed:
            bound = max(bound, s.real)
        elif not listed:
            bound = max(bound, s0.real + 1e-3 * (1.0 + abs(s0)))
    return bound


def geometric_multiplicity(dde: LinearDDE, s: complex, taus=None, rtol: float = 1e-8) -> int:
    """dim ker Delta(s): the number of singular values of Delta(s) below rtol times its norm."""
    taus = dde.taus if taus is None else taus
    sv = np.linalg.svd(characteristic(dde, s, taus)[0], compute_uv=False)
    return int((sv <= rtol * max(1.0, sv[0])).sum())


def spectral_abscissa(dde: LinearDDE, taus=None, nodes: int | None = None) -> float:
    """max Re s over the characteristic roots other than the zero root [1/s]."""
    return rightmost_roots(dde, k=4, taus=taus, nodes=nodes).spectral_abscissa
