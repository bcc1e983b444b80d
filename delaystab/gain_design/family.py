"""Affine families of linear delay systems: the design space of the gain optimisation.

    x'(t) = A(p) x(t) + sum_k B_k(p) x(t - tau_k),
    A(p) = A0 + sum_i p_i A_i,   B_k(p) = B0_k + sum_i p_i B_ik,

with fixed delays tau_k [s] and a box lower <= p <= upper on the parameters p (coupling
weights, pinning gains, feedback gains: their units are those of the entries they scale,
[1/s] for a gain multiplying a state in x'). An affine family has constant derivatives
dA/dp_i = A_i and dB_k/dp_i = B_ik, which is what the gradients of `delaystab.gain_design.
objectives` use (the parametrisation of HIFOO and TDS-CONTROL: J. V. Burke, D. Henrion,
A. S. Lewis, M. L. Overton, "HIFOO - a MATLAB package for fixed-order controller design and
H-infinity optimization", IFAC ROCOND 2006; W. Michiels, "Spectrum-based stability analysis
and stabilisation of systems described by delay differential algebraic equations", IET
Control Theory Appl. 5, 2011).

The reference forcing d(t) = sum_m F_m(p) q_d(t - s_m) of the cross-coupled scheme (seed
eqs. 25-27) is affine in the gains too, F_m(p) = F0_m + sum_i p_i F_im: the tracking gain's
gradient uses the F_im.

A consensus family (every A(p) + sum_k B_k(p) singular with the same kernel dimension, e.g.
Laplacian coupling) declares ``consensus_dimension``: the zero root of that multiplicity is
present for every p and is excluded from the spectral abscissa, as `delaystab.exact_analysis.spectrum`
does for `LinearDDE.consensus_basis`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.dde import DelayTerm, ForcingTerm, LinearDDE
from ..model.delay import Delay
from ..model.reduction import ConsensusReduction

#: Largest accepted relative residual of the affinity check in `AffineFamily.from_function`.
AFFINE_RTOL = 1e-9


def _frozen(M, shape=None) -> np.ndarray:
    M = np.array(M, dtype=float)
    if M.ndim == 0:
        M = M.reshape(1, 1)
    if shape is not None and M.shape != shape:
        raise ValueError(f"expected a matrix of shape {shape}, got {M.shape}")
    if not np.all(np.isfinite(M)):
        raise ValueError("a family matrix contains NaN or infinite entries")
    M.setflags(write=False)
    return M


@dataclass(frozen=True, eq=False)
class AffineFamily:
    """A(p) = A0 + sum_i p_i A[i], B_k(p) = B0[k] + sum_i p_i B[i][k], delays ``taus``.

    Attributes
    ----------
    A0: n x n.
    A: one n x n matrix per parameter (dA/dp_i).
    B0: one n x n matrix per delay term.
    B: per parameter, a tuple with one n x n matrix per delay term (dB_k/dp_i).
    taus: the delays tau_k [s], one per term.
    lower, upper: the box bounds on p (arrays of length n_params; +-inf allowed).
    names: one name per parameter.
    consensus_dimension: multiplicity of the zero root present for every p (0: none); it
        is excluded from the spectral abscissa and the delay margin.
    name: for display.
    F0: one n x q matrix per term of the reference forcing (empty: no forcing).
    F: per parameter, a tuple with one n x q matrix per forcing term (dF_m/dp_i).
    input_delays: the forcing terms' delays s_m [s] (0 for q_d(t) itself).
    reduction: the `ConsensusReduction` of the system the family was built around (a
        network's, decided exactly by its derivation; `from_function` takes build(p0)'s),
        which the LMI synthesis reduces the family by once it `accepts` every matrix of the
        family; None: decided at p0 when needed.
    """

    A0: np.ndarray
    A: tuple
    B0: tuple
    B: tuple
    taus: tuple
    lower: np.ndarray
    upper: np.ndarray
    names: tuple
    consensus_dimension: int = 0
    name: str = ""
    F0: tuple = ()
    F: tuple = ()
    input_delays: tuple = ()
    reduction: ConsensusReduction | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        A0 = _frozen(self.A0)
        n = A0.shape[0]
        if A0.shape != (n, n):
            raise ValueError(f"A0 must be square, got shape {A0.shape}")
        set_(self, "A0", A0)
        taus = tuple(float(t) for t in self.taus)
        if any(not np.isfinite(t) or t < 0 for t in taus):
            raise ValueError(f"the delays must be finite and nonnegative, got {taus}")
        set_(self, "taus", taus)
        K = len(taus)
        B0 = tuple(_frozen(M, (n, n)) for M in self.B0)
        if len(B0) != K:
            raise ValueError(f"expected {K} matrices B0 (one per delay), got {len(B0)}")
        set_(self, "B0", B0)
        A = tuple(_frozen(M, (n, n)) for M in self.A)
        m = len(A)
        set_(self, "A", A)
        if len(self.B) != m:
            raise ValueError(f"expected {m} tuples B (one per parameter), got {len(self.B)}")
        B = []
        for i, row in enumerate(self.B):
            row = tuple(_frozen(M, (n, n)) for M in row)
            if len(row) != K:
                raise ValueError(f"B[{i}] must have {K} matrices (one per delay), got {len(row)}")
            B.append(row)
        set_(self, "B", tuple(B))
        for field in ("lower", "upper"):
            v = np.array(getattr(self, field), dtype=float).reshape(-1)
            if v.shape != (m,):
                raise ValueError(f"{field} must have {m} entries (one per parameter), got {v.size}")
            v.setflags(write=False)
            set_(self, field, v)
        if np.any(self.lower > self.upper) or np.any(np.isnan(self.lower + self.upper)):
            raise ValueError("each lower bound must not exceed its upper bound")
        names = tuple(str(s) for s in self.names)
        if len(names) != m:
            raise ValueError(f"expected {m} parameter names, got {len(names)}")
        set_(self, "names", names)
        c = int(self.consensus_dimension)
        if not 0 <= c <= n:
            raise ValueError(f"consensus_dimension must be in [0, {n}], got {c}")
        set_(self, "consensus_dimension", c)
        F0 = tuple(_frozen(M) for M in self.F0)
        if any(M.shape[0] != n or M.shape[1] != F0[0].shape[1] for M in F0):
            raise ValueError(f"every forcing matrix must be {n} x q with one q")
        if len(self.input_delays) != len(F0):
            raise ValueError("one input delay per forcing matrix")
        set_(self, "F0", F0)
        set_(self, "input_delays", tuple(float(t) for t in self.input_delays))
        F = tuple(tuple(_frozen(M, F0[0].shape) for M in row) for row in self.F) if F0 else ()
        if F0 and (len(F) != m or any(len(row) != len(F0) for row in F)):
            raise ValueError("F: one tuple per parameter, one matrix per forcing term")
        set_(self, "F", F)

    def __repr__(self) -> str:
        name = f"{self.name!r}, " if self.name else ""
        return (f"AffineFamily({name}{self.n_states} states, parameters {list(self.names)}, "
                f"delays [s] {list(self.taus)})")

    @property
    def n_params(self) -> int:
        return len(self.A)

    @property
    def n_states(self) -> int:
        return self.A0.shape[0]

    def _params(self, p) -> np.ndarray:
        p = np.asarray(p, dtype=float).reshape(-1)
        if p.shape != (self.n_params,):
            raise ValueError(f"expected {self.n_params} parameters, got {p.size}")
        return p

    def matrices(self, p) -> tuple[np.ndarray, tuple[np.ndarray, ...]]:
        """(A(p), (B_1(p), ..., B_K(p)))."""
        p = self._params(p)
        A = self.A0 + sum((pi * Ai for pi, Ai in zip(p, self.A)), np.zeros_like(self.A0))
        Bs = tuple(B0k + sum((pi * self.B[i][k] for i, pi in enumerate(p)), np.zeros_like(B0k))
                   for k, B0k in enumerate(self.B0))
        return A, Bs

    def system(self, p) -> LinearDDE:
        """The `LinearDDE` at p, delays ``Delay(tau_k)``. Its consensus basis is the
        family's: the ``consensus_dimension`` right singular vectors of A(p) + sum B_k(p)
        with the smallest singular values (none when the dimension is 0), so that the zero
        root excluded from the spectrum is exactly the family's, whatever p."""
        A, Bs = self.matrices(p)
        c = self.consensus_dimension
        S = A + sum(Bs, np.zeros_like(A))
        C = np.linalg.svd(S)[2][self.n_states - c:].T if c else np.zeros((self.n_states, 0))
        return LinearDDE(A=A, terms=tuple(DelayTerm(B, Delay(t)) for B, t in zip(Bs, self.taus)),
                         forcing=tuple(ForcingTerm(F, None if s == 0 else Delay(s))
                                       for F, s in zip(self.forcing(p), self.input_delays)),
                         reduction=ConsensusReduction.numerically(A, Bs, consensus_basis=C),
                         name=self.name)

    def forcing(self, p) -> tuple[np.ndarray, ...]:
        """(F_1(p), ..., F_M(p)): the reference forcing's matrices at p."""
        p = self._params(p)
        return tuple(F0m + sum((pi * self.F[i][k] for i, pi in enumerate(p)), np.zeros_like(F0m))
                     for k, F0m in enumerate(self.F0))

    def forcing_derivatives(self, i: int) -> tuple[np.ndarray, ...]:
        """(dF_m/dp_i)_m: constant."""
        return self.F[i] if self.F else ()

    def derivatives(self, i: int) -> tuple[np.ndarray, tuple[np.ndarray, ...]]:
        """(dA/dp_i, (dB_k/dp_i)_k): constant, the family being affine."""
        return self.A[i], self.B[i]

    def clip(self, p) -> np.ndarray:
        """p projected onto the box [lower, upper]."""
        return np.clip(self._params(p), self.lower, self.upper)

    @classmethod
    def from_function(cls, build, p0, names, lower, upper, *, consensus_dimension=None,
                      name: str = "", seed: int = 0) -> "AffineFamily":
        """The family of ``build(p) -> LinearDDE``, which must be affine in p: A0, A_i, B
        from build(p0) and build(p0 + e_i) (differences, step 1 in each parameter), checked
        at one random point of the box (a standard normal step from p0 where a bound is
        infinite); `ValueError` when the relative residual there exceeds `AFFINE_RTOL`, or
        when the delays change with p. ``consensus_dimension`` None: that of build(p0)."""
        p0 = np.asarray(p0, dtype=float).reshape(-1)
        m = p0.size
        base = build(p0)
        taus = base.taus
        A0, B0 = np.array(base.A), [np.array(B) for B in base.Bs]
        s_in = tuple(f.tau for f in base.forcing)
        F0 = [np.array(f.F) for f in base.forcing]
        A, B, F = [], [], []
        for i in range(m):
            e = np.zeros(m)
            e[i] = 1.0
            d = build(p0 + e)
            if tuple(d.taus) != tuple(taus) or tuple(f.tau for f in d.forcing) != s_in:
                raise ValueError(f"the delays change with parameter {i}: {taus} -> {d.taus}")
            A.append(d.A - A0)
            B.append(tuple(Bk - B0k for Bk, B0k in zip(d.Bs, B0)))
            F.append(tuple(f.F - F0m for f, F0m in zip(d.forcing, F0)))
        A0 = A0 - sum((pi * Ai for pi, Ai in zip(p0, A)), np.zeros_like(A0))
        B0 = [B0k - sum((p0[i] * B[i][k] for i in range(m)), np.zeros_like(B0k))
              for k, B0k in enumerate(B0)]
        F0 = [F0m - sum((p0[i] * F[i][k] for i in range(m)), np.zeros_like(F0m))
              for k, F0m in enumerate(F0)]
        c = base.consensus_dimension if consensus_dimension is None else consensus_dimension
        family = cls(A0=A0, A=tuple(A), B0=tuple(B0), B=tuple(B), taus=taus, lower=lower,
                     upper=upper, names=tuple(names), consensus_dimension=c, name=name,
                     F0=tuple(F0), F=tuple(F) if F0 else (), input_delays=s_in,
                     reduction=base.reduction if base.consensus_dimension == c else None)
        rng = np.random.default_rng(seed)
        lo, hi = family.lower, family.upper
        finite = np.isfinite(lo) & np.isfinite(hi)
        pr = np.where(finite, lo + rng.random(m) * (hi - lo), p0 + rng.standard_normal(m))
        want = build(pr)
        if tuple(want.taus) != tuple(taus):
            raise ValueError(f"the delays change with p: {taus} -> {want.taus}")
        got_A, got_B = family.matrices(pr)
        scale = max(1.0, np.linalg.norm(want.A), *(np.linalg.norm(Bk) for Bk in want.Bs),
                    *(np.linalg.norm(f.F) for f in want.forcing))
        res = max(np.linalg.norm(want.A - got_A),
                  *(np.linalg.norm(w - g) for w, g in zip(want.Bs, got_B)),
                  *(np.linalg.norm(w.F - g) for w, g in zip(want.forcing, family.forcing(pr))),
                  0.0) / scale
        if res > AFFINE_RTOL:
            raise ValueError(f"build(p) is not affine in p: relative residual {res:.3g} at "
                             f"p = {pr.tolist()} (tolerance {AFFINE_RTOL:g})")
        return family
