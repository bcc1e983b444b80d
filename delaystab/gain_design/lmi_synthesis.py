"""LMI-based gain synthesis over an `AffineFamily`: the second method of the design.

The first method (`delaystab.gain_design.design`) optimises the exact delay margin or spectral
abscissa by nonsmooth quasi-Newton steps. This one works on a Lyapunov-Krasovskii (LK)
criterion in the descriptor form, where the system matrices enter only multiplied by the
slack matrices P2, P3: with the slacks fixed, the matrix inequality is affine in the gains
p and the LK matrices, so p are LMI variables. It alternates

(a) p fixed: the analysis LMI (all of P, S_k, R_k, P2, P3 free), the largest delay h [s]
    (or decay rate alpha [1/s]) for which it is feasible, by bisection; its slacks kept;
(b) slacks fixed: the same bisection with p (inside the box lower <= p <= upper) and the
    LK matrices free,

until no progress (relative gain below ``rtol``), the goal is reached or ``max_iter``.
Each step starts feasible at the previous value, so the LMI value never decreases.

The criterion, for x' = A x + sum_k B_k x(t - h_k), h_k = c_k h (the family's delays on a
ray, c_k = tau_k / max tau), is Seuret & Gouaisbaut's Wirtinger-based one in Fridman's
descriptor form (``criterion="wirtinger"``):

    V = xi^T P xi + sum_k int_{t-h_k}^t x^T S_k x + h_k int_{-h_k}^0 int_{t+th}^t x'^T R_k x',
    xi = col(x, int_{t-h_1}^t x, ..., int_{t-h_K}^t x),
    0 = 2 (x^T P2^T + x'^T P3^T)(A x + sum_k B_k x(t - h_k) - x')     (descriptor term),

and Wirtinger's inequality h int_{t-h}^t x'^T R x' >= e^T R e + 3 O^T R O, e = x - x(t-h),
O = x + x(t-h) - (2/h) int_{t-h}^t x, bound V' <= eta^T M(h) eta with eta = col(x, x',
x(t-h_k), (1/h_k) int_{t-h_k}^t x). P > 0, S_k, R_k >= 0 and M(h) < 0 prove asymptotic
stability at the delays h_k. ``criterion="jensen"``: xi = x, Jensen's inequality (no
integral terms; Fridman 2014, sec. 3.6). M(h) = M0 + h M1 + h^2 M2 with M2 >= 0 is convex
in h (Loewner order), so M(0) < 0 and M(h) < 0 with the same matrices give M(h') < 0 for
every h' in [0, h]: for a margin both are imposed, and the LMI value is a margin along the
ray (every delay in (0, h]), not a point. A decay rate alpha at the delay ``at`` is the
stability of z = e^{alpha t} x: z' = (A + alpha I) z + sum_k e^{alpha h_k} B_k z(t - h_k).

A consensus family (``consensus_dimension`` c > 0) is reduced to its disagreement
dynamics by its `ConsensusReduction` (`delaystab.model.reduction`; the network's, decided
exactly by the derivation, or that of its system at p0: C the kernel of A + sum B_k, U the
disagreement subspace, y = Y x,
y' = Y A(p) U y + ..., affine in p). The reduction is exact for every p only when it
`accepts` every matrix of the family (both subspaces invariant under A0, A_i, B0_k, B_ik:
invariance at every p) and the consensus block vanishes (Y_C M C = 0: its only root is then
the zero root the family excludes, and C stays in the kernel for every p), else
`ValueError`.

Nothing here is a certificate: ``lmi_value`` is the float value for which the solver
(cvxpy, Clarabel by default) returned a solution whose matrices pass a float eigenvalue
check. Unproven; the caller re-certifies (`delaystab.lmi.table.certify`).

References: E. Fridman, *Introduction to Time-Delay Systems*, Birkhäuser 2014 (ch. 3:
descriptor method, Jensen and Wirtinger LK functionals, exponential stability by
z = e^{alpha t} x); E. Fridman, U. Shaked, "An improved stabilization method for linear
time-delay systems", IEEE TAC 47(11), 2002 (descriptor form, synthesis with slack
matrices); A. Seuret, F. Gouaisbaut, "Wirtinger-based integral inequality: application to
time-delay systems", Automatica 49(9), 2013; P. Apkarian, H. D. Tuan, "Parameterized LMIs
in control theory", SIAM J. Control Optim. 38(4), 2000 (alternating on bilinear terms).
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass

import numpy as np

from .family import AffineFamily

#: strictness of every LMI: M <= -EPS I, P >= EPS I (after the float check, also < 0)
EPS = 1e-7
#: relative residual accepted for the consensus checks (kernel, invariance)
INVARIANCE_RTOL = 1e-9


@dataclass(frozen=True, eq=False)
class LmiSynthesis:
    """The synthesis's result.

    p: the gains (inside the family's box).
    lmi_value: the solver's float value at p, unproven: the margin h [s] (largest delay
        of the ray, every delay in (0, h]) or the decay rate alpha [1/s] at ``at``; None if
        the LMI is infeasible at every value tried.
    history: lmi_value at p0, then after each outer iteration (never decreasing).
    iterations: outer iterations (a)+(b) done; seconds: wall time [s].
    status: why it stopped (text).
    """

    p: np.ndarray
    lmi_value: float | None
    history: tuple
    iterations: int
    seconds: float
    status: str
    kind: str = "margin"
    goal: float = math.nan
    at: float | None = None
    criterion: str = "wirtinger"


def _reduce(family: AffineFamily, p0):
    """(A0, [A_i], [B0_k], [[B_ik]_k]_i) of the disagreement dynamics (module docstring)."""
    mats = [family.A0, *family.A, *family.B0, *(b for row in family.B for b in row)]
    if family.consensus_dimension == 0:
        return family.A0, list(family.A), list(family.B0), [list(r) for r in family.B]
    red = family.reduction or family.system(p0).reduction
    C = red.consensus_basis
    sums = [family.A0 + sum(family.B0, np.zeros_like(family.A0))] + \
        [Ai + sum(Bi, np.zeros_like(Ai)) for Ai, Bi in zip(family.A, family.B)]
    if any(np.linalg.norm(S @ C, 2) > INVARIANCE_RTOL * max(1.0, np.linalg.norm(S, 2))
           for S in sums):
        raise ValueError("the kernel of A(p) + sum B_k(p) changes with p: no fixed "
                         "disagreement subspace to reduce to")
    if not red.accepts(mats, rtol=INVARIANCE_RTOL):
        raise ValueError("the disagreement subspace of A(p) + sum B_k(p) is not invariant "
                         "under A(p) and every B_k(p) for every p (checked on the family's "
                         "coefficient matrices): y = Y x does not obey a closed DDE, so an "
                         "LMI on Y A U, Y B_k U would not be a criterion of the family")
    U, Y = red.disagreement_basis, red.coordinates
    Yc = np.linalg.pinv(np.hstack([C, U]))[:C.shape[1]] if red.oblique else C.T
    for M in mats:
        if np.linalg.norm(Yc @ M @ C, 2) > INVARIANCE_RTOL * max(1.0, np.linalg.norm(M, 2)):
            raise ValueError("the consensus block of A(p), B_k(p) does not vanish: it has "
                             "roots other than the excluded zero root, which an LMI on the "
                             "disagreement dynamics would not cover")
    reduce = lambda M: Y @ M @ U   # noqa: E731
    return (reduce(family.A0), [reduce(M) for M in family.A], [reduce(M) for M in family.B0],
            [[reduce(M) for M in row] for row in family.B])


class _Data:
    """The (reduced) affine data on the ray: zero delays folded into A, c_k = tau_k / max."""

    def __init__(self, family: AffineFamily, p0):
        if not family.taus or max(family.taus) <= 0:
            raise ValueError("the family has no positive delay")
        A0, A, B0, B = _reduce(family, p0)
        cmax = max(family.taus)
        keep = [k for k, t in enumerate(family.taus) if t > 0]
        zero = [k for k, t in enumerate(family.taus) if t == 0]
        self.A0 = A0 + sum((B0[k] for k in zero), np.zeros_like(A0))
        self.A = [Ai + sum((B[i][k] for k in zero), np.zeros_like(A0)) for i, Ai in enumerate(A)]
        self.B0 = [B0[k] for k in keep]
        self.B = [[B[i][k] for k in keep] for i in range(len(A))]
        self.c = [family.taus[k] / cmax for k in keep]
        self.n, self.m, self.K = A0.shape[0], len(A), len(keep)

    def at(self, p):
        A = self.A0 + sum((pi * Ai for pi, Ai in zip(p, self.A)), np.zeros_like(self.A0))
        Bs = [B0k + sum((pi * self.B[i][k] for i, pi in enumerate(p)), np.zeros_like(B0k))
              for k, B0k in enumerate(self.B0)]
        return A, Bs


class _Lmi:
    """One LMI program (cvxpy, parametrised so re-solves do not recompile): step (a) with
    p fixed (slacks free) or step (b) with the slacks fixed (p free). ``solve(h, alpha)``
    -> the solution's p, slacks or None when infeasible."""

    def __init__(self, data: _Data, step: str, kind: str, criterion: str, lower, upper,
                 p0=None):
        import cvxpy as cp
        self.cp, self.data, self.step, self.kind = cp, data, step, kind
        n, K, c = data.n, data.K, data.c
        wirt = criterion == "wirtinger"
        nb = 2 + (2 * K if wirt else K)
        N = nb * n
        I = np.eye(n)

        def E(j):
            out = np.zeros((n, N))
            out[:, j * n:(j + 1) * n] = I
            return out
        Ex, Ed = E(0), E(1)
        Ek = [E(2 + k) for k in range(K)]
        Fk = [E(2 + K + k) for k in range(K)] if wirt else []
        sym = lambda M: (M + M.T) / 2   # noqa: E731
        self.h, self.h2 = cp.Parameter(nonneg=True), cp.Parameter(nonneg=True)
        nx = (K + 1) * n if wirt else n
        P = cp.Variable((nx, nx), symmetric=True)
        S = [cp.Variable((n, n), symmetric=True) for _ in range(K)]
        R = [cp.Variable((n, n), symmetric=True) for _ in range(K)]
        cons = [P >> EPS * np.eye(nx)] + [X >> 0 for X in S + R]
        # xi' = Pi2 eta: col(x', x - x(t-h_k)); xi = col(x, h c_k v_k)
        Pi2 = [Ed] + ([Ex - Ek[k] for k in range(K)] if wirt else [])
        Pb = lambda a, b: P[a * n:(a + 1) * n, b * n:(b + 1) * n]   # noqa: E731
        T0 = sum(Ex.T @ Pb(0, b) @ Pi2[b] for b in range(len(Pi2)))
        T1 = sum(c[k] * Fk[k].T @ Pb(k + 1, b) @ Pi2[b] for k in range(K)
                 for b in range(len(Pi2))) if wirt else 0
        Mc = T0 + T0.T
        for k in range(K):
            e = Ex - Ek[k]
            Mc = Mc + Ex.T @ S[k] @ Ex - Ek[k].T @ S[k] @ Ek[k] - e.T @ R[k] @ e
            if wirt:
                O = Ex + Ek[k] - 2 * Fk[k]
                Mc = Mc - 3 * O.T @ R[k] @ O
        M2 = sum(c[k] ** 2 * Ed.T @ R[k] @ Ed for k in range(K))
        # the descriptor term He((P2 Ex + P3 Ed)^T (A Ex + sum B_k E_k - Ed))
        if step == "a":
            self.A = cp.Parameter((n, n))
            self.Bk = [cp.Parameter((n, n)) for _ in range(K)]
            P2, P3 = cp.Variable((n, n)), cp.Variable((n, n))
            self.P2, self.P3 = P2, P3
            G2A, G3A = P2.T @ self.A, P3.T @ self.A
            G2B = [P2.T @ B for B in self.Bk]
            G3B = [P3.T @ B for B in self.Bk]
        else:
            m = data.m
            self.pv = cp.Variable(m) if m else None
            self.P2, self.P3 = cp.Parameter((n, n)), cp.Parameter((n, n))
            self.P2a, self.P3a = cp.Parameter((n, n)), cp.Parameter((n, n))   # alpha P
            self.P2e = [cp.Parameter((n, n)) for _ in range(K)]   # e^{alpha h_k} P
            self.P3e = [cp.Parameter((n, n)) for _ in range(K)]
            P2, P3 = self.P2, self.P3

            def times(G, A0, Ai):
                out = G.T @ A0
                for i in range(m):
                    out = out + self.pv[i] * (G.T @ Ai[i])
                return out
            G2A = times(P2, data.A0, data.A) + self.P2a.T
            G3A = times(P3, data.A0, data.A) + self.P3a.T
            G2B = [times(self.P2e[k], data.B0[k], [row[k] for row in data.B]) for k in range(K)]
            G3B = [times(self.P3e[k], data.B0[k], [row[k] for row in data.B]) for k in range(K)]
            for i in range(m):
                if np.isfinite(lower[i]):
                    cons.append(self.pv[i] >= lower[i])
                if np.isfinite(upper[i]):
                    cons.append(self.pv[i] <= upper[i])
        D = (Ex.T @ G2A @ Ex + sum(Ex.T @ G2B[k] @ Ek[k] for k in range(K)) - Ex.T @ P2.T @ Ed
             + Ed.T @ G3A @ Ex + sum(Ed.T @ G3B[k] @ Ek[k] for k in range(K)) - Ed.T @ P3.T @ Ed)
        Mc = Mc + D + D.T
        M = Mc + self.h * (T1 + T1.T if wirt else 0) + self.h2 * M2
        self.M, self.M0 = sym(M), sym(Mc)
        cons.append(self.M << -EPS * np.eye(N))
        if kind == "margin":
            cons.append(self.M0 << -EPS * np.eye(N))
        self.P = P
        self.prob = cp.Problem(cp.Minimize(0), cons)
        self.pull = None
        if step == "b" and data.m:      # the gains closest to p0 (each relative to its range)
            width = np.where(np.isfinite(upper - lower) & (upper > lower), upper - lower, 1.0)
            self.pull = cp.Problem(cp.Minimize(cp.norm((self.pv - p0) / width)), cons)
        self.check = [P] + S + R

    def solve(self, h, alpha, p=None, slacks=None, solver="CLARABEL", pull=False):
        cp, data = self.cp, self.data
        prob = self.pull if pull and self.pull is not None else self.prob
        hk = [ck * h for ck in data.c]
        self.h.value, self.h2.value = h, h * h
        if self.step == "a":
            A, Bs = data.at(p)
            self.A.value = A + alpha * np.eye(data.n)
            for Bp, Bk, t in zip(self.Bk, Bs, hk):
                Bp.value = math.exp(alpha * t) * Bk
        else:
            P2, P3 = slacks
            self.P2.value, self.P3.value = P2, P3
            self.P2a.value, self.P3a.value = alpha * P2, alpha * P3
            for k, t in enumerate(hk):
                self.P2e[k].value, self.P3e[k].value = math.exp(alpha * t) * P2, \
                    math.exp(alpha * t) * P3
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")      # "inaccurate": rejected below anyway
                prob.solve(solver=solver)
        except (KeyboardInterrupt, SystemExit):
            raise
        except BaseException:     # cvxpy's SolverError, or a panic of Clarabel's Rust core
            return None
        if pull and prob.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            return np.asarray(self.pv.value, dtype=float), slacks   # on the LMI's boundary:
        if prob.status != cp.OPTIMAL:                               # the caller confirms
            return None
        # the float check: what the solver returned must satisfy the strict inequalities
        mats = [self.M] + ([self.M0] if self.kind == "margin" else [])
        if any(np.linalg.eigvalsh(X.value).max() >= 0 for X in mats) or \
                np.linalg.eigvalsh(self.P.value).min() <= 0 or \
                any(np.linalg.eigvalsh(X.value).min() < -1e-9 * max(1.0, np.abs(X.value).max())
                    for X in self.check[1:]):
            return None
        if self.step == "a":
            return np.asarray(p, dtype=float), (self.P2.value.copy(), self.P3.value.copy())
        q = np.zeros(0) if self.pv is None else np.asarray(self.pv.value, dtype=float)
        return q, slacks


def _bisect(test, lo, hi, rtol, lo_ok):
    """The largest value in [lo, hi] at which ``test`` succeeds (``lo_ok``: the solution
    known at lo, or None): tries hi first, then bisects to relative width ``rtol``.
    Returns (value, solution) or (None, None)."""
    sol = test(hi)
    if sol is not None:
        return hi, sol
    best, best_sol = (lo, lo_ok) if lo_ok is not None else (None, None)
    a, b = lo, hi
    while b - a > rtol * max(abs(b), abs(a), 1e-12):
        mid = 0.5 * (a + b)
        sol = test(mid)
        if sol is not None:
            a, best, best_sol = mid, mid, sol
        else:
            b = mid
    return best, best_sol


def synthesize(family: AffineFamily, kind: str, goal: float, at: float | None = None, *,
               p0, max_iter: int = 10, solver: str = "CLARABEL", criterion: str = "wirtinger",
               rtol: float = 1e-3, pull: bool = True) -> LmiSynthesis:
    """LMI-based synthesis of the gains p of ``family`` (module docstring).

    kind: ``"margin"``: maximise h [s], the largest delay of the family's ray (every delay
        in (0, h] by the LMI), stopping once h >= ``goal`` [s]; ``"decay"``: maximise the
        decay rate alpha [1/s] at the delays scaled so that the largest is ``at`` [s]
        (default the family's largest), stopping once alpha >= ``goal`` [1/s].
    p0: the starting gains (clipped to the box); step (a) at p0 gives the first slacks, so
        p0 must already satisfy the LMI at some value (status says when not).
    criterion: ``"wirtinger"`` (default) or ``"jensen"``.
    pull: once step (b) reaches the goal, take among the gains that reach it (with those
        slacks) the ones closest to p0 (Euclidean, each gain relative to its range; as
        `delaystab.gain_design`'s pull), not whatever the bisection's feasibility solve gave.
    rtol: relative resolution of the bisections and of "no progress".
    The returned ``lmi_value`` is the solver's float value, unproven (re-certify).
    """
    t0 = time.perf_counter()
    if kind not in ("margin", "decay"):
        raise ValueError(f"kind must be 'margin' or 'decay', got {kind!r}")
    if criterion not in ("wirtinger", "jensen"):
        raise ValueError(f"criterion must be 'wirtinger' or 'jensen', got {criterion!r}")
    if not (math.isfinite(goal) and goal > 0):
        raise ValueError(f"goal must be positive and finite, got {goal!r}")
    if kind == "margin" and at is not None:
        raise ValueError("'at' is for a decay target (a margin is over every delay up to h)")
    p = family.clip(np.asarray(p0, dtype=float))
    data = _Data(family, p)
    at = float(max(family.taus) if at is None else at) if kind == "decay" else None
    if kind == "decay" and not at > 0:
        raise ValueError(f"'at' must be a positive delay, got {at!r}")
    step_a = _Lmi(data, "a", kind, criterion, family.lower, family.upper)
    step_b = _Lmi(data, "b", kind, criterion, family.lower, family.upper, p)

    def run(lmi, lo, lo_ok, **kw):        # bisection on h (margin) or alpha (decay)
        return _bisect(lambda v: lmi.solve(*((v, 0.0) if kind == "margin" else (at, v)),
                                           solver=solver, **kw), lo, goal, rtol, lo_ok)

    # the first value at p0: a small delay (margin) or a low enough rate (decay)
    starts = (1e-3 * goal, 1e-6 * goal) if kind == "margin" else \
        (0.0, -0.1 * goal, -goal, -10 * goal, -100 * goal)
    first = next(((v, sol) for v in starts for sol in [step_a.solve(
        *((v, 0.0) if kind == "margin" else (at, v)), p=p, solver=solver)] if sol), (0, None))
    if first[1] is None:
        return LmiSynthesis(p, None, (), 0, time.perf_counter() - t0, "the LMI is infeasible "
                            "at p0 (the slacks need a start): try another p0", kind, goal, at,
                            criterion)
    value, sol = run(step_a, first[0], first[1], p=p)
    slacks = sol[1]
    history, status, it = [value], f"max_iter {max_iter} reached", 0
    for it in range(1, max_iter + 1):
        if value >= goal:
            status = "goal reached"
            it -= 1
            break
        vb, sb = run(step_b, value, (p, slacks), slacks=slacks)
        value_b = value
        if vb is not None and vb > value:
            tries = [sb[0]]
            if vb >= goal and pull:        # at the goal: the gains closest to p0, or nearer
                sp = step_b.solve(*((goal, 0.0) if kind == "margin" else (at, goal)),
                                  slacks=slacks, solver=solver, pull=True)
                if sp is not None:         # (convex: the mixtures are feasible in (b) too)
                    tries = [sp[0] + w * (sb[0] - sp[0]) for w in (0.0, 0.1, 0.5)] + tries
            for q in tries:                # the value is step (a)'s, at the gains kept
                q = family.clip(q)
                ok = step_a.solve(*((vb, 0.0) if kind == "margin" else (at, vb)), p=q,
                                  solver=solver)
                if ok is not None:
                    p, slacks, value_b = q, ok[1], vb
                    break
        va, sa = (value_b, None) if value_b >= goal else run(step_a, value_b, (p, slacks), p=p)
        slacks = slacks if sa is None else sa[1]
        new = max(value, va)
        history.append(new)
        if new - value <= rtol * max(abs(value), 1e-12):
            value = new
            status = "no progress"
            break
        value = new
    else:
        status = "goal reached" if value >= goal else status
    return LmiSynthesis(np.asarray(p, dtype=float), float(value), tuple(history), it,
                        time.perf_counter() - t0, status, kind, goal, at, criterion)
