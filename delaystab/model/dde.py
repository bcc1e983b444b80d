"""The numeric linear delay system every analysis works on.

    x'(t) = A x(t) + sum_k B_k x(t - tau_k) + d(t),   d(t) = sum_m F_m q_d(t - s_m)

`LinearDDE` holds float matrices and the structure the analyses need: its
`ConsensusReduction` (`delaystab.model.reduction`: the consensus subspace
ker(A + sum_k B_k), a zero characteristic root for every delay when it is not trivial, the
disagreement subspace, and whether both are invariant under A and each B_k separately, in
which case the system decouples and `LinearDDE.reduced` gives the exact dynamics of the
disagreement). A derived network carries the reduction its derivation decided exactly; a
system built from floats decides it numerically.

Build one from a file with ``delaystab.derive(path).numeric()``, or directly:
``LinearDDE.from_matrices(A, [(B, 1.0)])``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .delay import Delay
from .reduction import ConsensusReduction
from ..errors import SpecError
from ..jsonio import jsonable
from ..presentation.wording import count

def _matrix(value, name: str, shape=None) -> np.ndarray:
    try:
        M = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise SpecError("expected a matrix of real numbers", key=name) from None
    if M.ndim == 0:
        M = M.reshape(1, 1)
    if M.ndim != 2:
        raise SpecError(f"expected a 2-D matrix, got {M.ndim} dimensions", key=name)
    if shape is not None and M.shape != shape:
        raise SpecError(f"expected shape {shape}, got {M.shape}", key=name)
    if not np.all(np.isfinite(M)):
        raise SpecError("contains NaN or infinite entries", key=name)
    M = M.copy()
    M.setflags(write=False)
    return M


def _delay(value, name: str) -> Delay:
    delay = value if isinstance(value, Delay) else Delay(value)
    try:
        delay = delay.numeric()
    except (TypeError, ValueError):
        raise SpecError(f"expected a delay in seconds, got {value!r}", key=name) from None
    for v in (delay.max, delay.min, delay.rate):
        if v is not None and not np.isfinite(v):
            raise SpecError(f"the delay must be finite, got {v}", key=name)
        if v is not None and v < 0:
            raise SpecError(f"a delay cannot be negative, got {v}", key=name)
    return delay


@dataclass(frozen=True, eq=False)
class DelayTerm:
    """B zeta(t - tau): a matrix and its (numeric) delay."""

    B: np.ndarray
    delay: Delay

    @property
    def tau(self) -> float:
        """The constant delay [s] (the upper bound for a time-varying delay)."""
        return self.delay.max


@dataclass(frozen=True, eq=False)
class ForcingTerm:
    """F q_d(t - tau) in the reference forcing d(t); ``delay`` None for F q_d(t)."""

    F: np.ndarray
    delay: Delay | None = None

    @property
    def tau(self) -> float:
        return 0.0 if self.delay is None else self.delay.max


@dataclass(frozen=True, eq=False)
class LinearDDE:
    """x' = A x + sum_k B_k x(t - tau_k) + d(t) with float matrices.

    Attributes
    ----------
    A: N x N.
    terms: the delayed terms (`DelayTerm`), one per delay.
    forcing: d(t) = sum F q_d(t - tau) (`ForcingTerm`; empty when there is no reference).
    reduction: the `ConsensusReduction` (consensus subspace ker(A + sum B_k), disagreement
        subspace, whether both are invariant under A and every B_k); decided numerically
        (`ConsensusReduction.numerically`) when not given (a derived network passes the one its
        derivation decided exactly). Its bases are `consensus_basis` and
        `disagreement_basis`.
    state_labels, name: for display.
    """

    A: np.ndarray
    terms: tuple[DelayTerm, ...] = ()
    forcing: tuple[ForcingTerm, ...] = ()
    reduction: ConsensusReduction | None = None
    state_labels: tuple[str, ...] = ()
    name: str = ""

    def __repr__(self) -> str:
        delays = "; ".join(t.delay.label() for t in self.terms) or "none"
        c = self.consensus_dimension
        cons = f", consensus dimension {c}" if c else ""
        name = f"{self.name!r}, " if self.name else ""
        return f"LinearDDE({name}{count(self.n_states, 'state')}, delays [s]: {delays}{cons})"

    def __post_init__(self):
        set_ = object.__setattr__
        A = _matrix(self.A, "A")
        if A.shape[0] != A.shape[1]:
            raise SpecError(f"A must be square, got shape {A.shape}", key="A")
        N = A.shape[0]
        set_(self, "A", A)
        terms = []
        for k, term in enumerate(self.terms):
            if not isinstance(term, DelayTerm):
                term = DelayTerm(*term)
            terms.append(DelayTerm(_matrix(term.B, f"terms[{k}].B", (N, N)),
                                   _delay(term.delay, f"terms[{k}].tau")))
        set_(self, "terms", tuple(terms))
        forcing = []
        for k, f in enumerate(self.forcing):
            F = _matrix(f.F, f"forcing[{k}].F")
            if F.shape[0] != N:
                raise SpecError(f"expected {N} rows, got {F.shape[0]}", key=f"forcing[{k}].F")
            forcing.append(ForcingTerm(F, None if f.delay is None else
                                       _delay(f.delay, f"forcing[{k}].tau")))
        set_(self, "forcing", tuple(forcing))
        if not self.state_labels:
            set_(self, "state_labels", tuple(f"x{k + 1}" for k in range(N)))
        elif len(self.state_labels) != N:
            raise SpecError(f"expected {N} state labels", key="state_labels")
        set_(self, "state_labels", tuple(self.state_labels))

        if self.reduction is None:
            set_(self, "reduction", ConsensusReduction.numerically(A, [t.B for t in terms]))
        elif self.reduction.n_states != N:
            raise SpecError(f"the reduction is of {self.reduction.n_states} states, not {N}",
                            key="reduction")

    @classmethod
    def from_matrices(cls, A, delays=(), **kwargs) -> "LinearDDE":
        """``LinearDDE.from_matrices(A, [(B1, tau1), (B2, tau2)])``; a delay may be a float
        [s] or a `Delay`."""
        return cls(A=A, terms=tuple(DelayTerm(B, d) for B, d in delays), **kwargs)

    # ------------------------------------------------------------------ structure
    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def taus(self) -> tuple[float, ...]:
        """The delays [s] of the terms (upper bounds for time-varying ones)."""
        return tuple(t.tau for t in self.terms)

    @property
    def Bs(self) -> tuple[np.ndarray, ...]:
        return tuple(t.B for t in self.terms)

    @cached_property
    def coupling_sum(self) -> np.ndarray:
        """A + sum_k B_k."""
        S = self.A.copy()
        for B in self.Bs:
            S = S + B
        S.setflags(write=False)
        return S

    @property
    def consensus_basis(self) -> np.ndarray:
        """N x c orthonormal basis of ker(A + sum B_k) (`reduction`'s)."""
        return self.reduction.consensus_basis

    @property
    def disagreement_basis(self) -> np.ndarray:
        """N x (N - c) orthonormal basis of the disagreement subspace: the orthogonal
        complement of the consensus subspace when A + sum B_k is symmetric, else
        range(A + sum B_k) (an oblique complement, as for a directed network). Coordinates:
        `disagreement_coordinates`."""
        return self.reduction.disagreement_basis

    @property
    def consensus_invariant(self) -> bool:
        return self.reduction.consensus_invariant

    @property
    def disagreement_invariant(self) -> bool:
        return self.reduction.disagreement_invariant

    @property
    def consensus_dimension(self) -> int:
        """dim ker(A + sum B_k): the multiplicity of the zero root present for every delay
        (0 when A + sum B_k is nonsingular)."""
        return self.reduction.dimension

    @property
    def has_consensus_mode(self) -> bool:
        return self.consensus_dimension > 0

    @property
    def decouples(self) -> bool:
        """Both subspaces invariant under A and every B_k: the characteristic roots split
        into those of `reduced` and those of the consensus block."""
        return self.reduction.decouples

    @property
    def disagreement_oblique(self) -> bool:
        """Whether the disagreement subspace is not orthogonal to the consensus subspace (a
        non-symmetric coupling, as for a directed graph): then U^T x is no measure of the
        disagreement and `disagreement_coordinates` differ from U^T."""
        return self.reduction.oblique

    @property
    def disagreement_coordinates(self) -> np.ndarray:
        """Y ((N - c) x N) with x = C a + U y  =>  y = Y x (`ConsensusReduction.coordinates`)."""
        return self.reduction.coordinates

    # ------------------------------------------------------------------ transforms
    def reduced(self) -> "LinearDDE":
        """The disagreement dynamics y = Y x (Y = `disagreement_coordinates`, U^T in the
        symmetric case): y' = Y A U y + sum Y B_k U y(t - tau_k) + Y d(t), exact when the
        system `decouples` (`SpecError` otherwise)."""
        if not self.decouples:
            raise SpecError("the disagreement subspace is not invariant under A and every "
                            "B_k: the reduced system would be wrong; analyse the full system")
        A, Bs, Fs = self.reduction.apply(self.A, self.Bs, [f.F for f in self.forcing])
        m = A.shape[0]
        return LinearDDE(
            A=A, terms=tuple(DelayTerm(B, t.delay) for B, t in zip(Bs, self.terms)),
            forcing=tuple(ForcingTerm(F, f.delay) for F, f in zip(Fs, self.forcing)),
            reduction=ConsensusReduction.none(m),
            name=f"{self.name} (disagreement)" if self.name else "disagreement")

    def with_delays(self, taus) -> "LinearDDE":
        """The same system with constant delays ``taus`` [s] (one per term)."""
        taus = tuple(taus)
        if len(taus) != len(self.terms):
            raise SpecError(f"expected {len(self.terms)} delays, got {len(taus)}", key="taus")
        return dataclasses.replace(
            self, terms=tuple(DelayTerm(t.B, Delay(float(tau))) for t, tau in zip(self.terms, taus)))

    def scaled(self, factor: float) -> "LinearDDE":
        """All delays multiplied by ``factor`` (the ray of the several-delay margin), the
        reference forcing's delays (the links' delays, seed eqs. 25-27) with them."""
        out = self.with_delays([factor * tau for tau in self.taus])
        if not self.forcing:
            return out
        return dataclasses.replace(out, forcing=tuple(
            ForcingTerm(f.F, None if f.delay is None or f.tau == 0 else Delay(factor * f.tau))
            for f in self.forcing))

    def with_gain(self, gain: float, *, undelayed: bool = False) -> "LinearDDE":
        """Every B_k (and A too when ``undelayed``) multiplied by ``gain``: for a network,
        whose A and B_k all come from the coupling weights and pinning gains, ``undelayed=True``
        scales the whole coupling. The consensus subspace is unchanged (gain != 0)."""
        return dataclasses.replace(
            self, A=self.A * gain if undelayed else self.A,
            terms=tuple(DelayTerm(t.B * gain, t.delay) for t in self.terms),
            reduction=self.reduction if gain != 0 else None)

    def characteristic_matrix(self, s: complex) -> np.ndarray:
        """Delta(s) = s I - A - sum_k B_k e^{-s tau_k}: the roots of det Delta(s) = 0 are the
        characteristic roots."""
        D = s * np.eye(self.n_states) - self.A
        for t in self.terms:
            D = D - t.B * np.exp(-s * t.tau)
        return D

    # ------------------------------------------------------------------ output
    def to_json(self) -> dict:
        """Plain JSON data: the matrices, delays and structure (numbers as floats), through
        `delaystab.jsonio`."""
        return jsonable({
            "name": self.name,
            "states": self.n_states,
            "state_labels": list(self.state_labels),
            "A": self.A.tolist(),
            "delays": [{**t.delay.to_json(), "B": t.B.tolist()} for t in self.terms],
            "forcing": [{"tau": f.tau, "F": f.F.tolist()} for f in self.forcing],
            "consensus_dimension": self.consensus_dimension,
            "consensus_basis": self.consensus_basis.tolist(),
            "disagreement_basis": self.disagreement_basis.tolist(),
            "consensus_invariant": self.consensus_invariant,
            "disagreement_invariant": self.disagreement_invariant,
        })
