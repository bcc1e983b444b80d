"""Symbolic derivation of the sliding-phase error dynamics (seed eqs. 7, 8, 24-28).

For a network, the derivation starts from the definitions rather than from the seed's
result. With zeta1_i = q_i - q_d (eq. 7), the synchronisation error of agent i is

    cross-coupled (eq. 8):  zeta2_i = sum_j Lambda_ij [q_i(t) - q_j(t - tau_ij)] + K_i zeta1_i
    self-delayed:           zeta2_i = sum_j Lambda_ij [q_i(t - tau_ij) - q_j(t - tau_ij)] + K_i zeta1_i

(K_i is the optional pinning gain; the sums run over the agents j that agent i uses,
`Network.neighbours`: for a directed edge j -> i only agent i gets a term, so
Lambda, L and the derived A, B_k need not be symmetric). On the sliding surface after the reaching phase the
seed takes eps_i' = 0 (eq. 20 and the line before eq. 24), and since
eps_i = zeta1_i + int_0^t zeta2_i (eq. 9), eps_i' = zeta1_i' + zeta2_i, so

    zeta1_i'(t) = -zeta2_i(t).

Substituting q_j(t - s) = zeta1_j(t - s) + q_d(t - s) gives an expression linear in the
samples zeta1_j(t - s) and q_d(t - s); its coefficients are read off exactly
(`sympy.linear_eq_to_matrix`, which also proves linearity) as

    zeta'(t) = A zeta(t) + sum_k B_k zeta(t - tau_k) + d(t),
    d(t)     = F_0 q_d(t) + sum_k F_k q_d(t - tau_k),

one B_k per distinct delay. For the cross-coupled scheme this gives
d_i(t) = sum_j Lambda_ij [q_d(t - tau_ij) - q_d(t)], i.e. *minus* the seed's d_i of eq. 25:
eq. 26 has the sign right and eq. 27's ``+ d(t)`` is wrong (see `ErrorDDE.notes`).

The exact remainder eps_i'(t) = -lambda_i eps_i(t0) e^{-lambda_i (t - t0)} of the sliding
phase (eq. 17) is the extra forcing this reduction neglects; it decays exponentially.

A raw system's matrices are taken as given; delay terms with equal delays are summed and
zero delays folded into A, so every form has one B_k per distinct positive delay.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import sympy as sp

from ..model import network as graph
from ..spec import network_file as specs
from ..model.dde import DelayTerm, ForcingTerm, LinearDDE
from ..model.delay import Delay
from ..model.reduction import ConsensusReduction
from ..model.switching import SwitchingNetwork
from ..errors import InternalError, SpecError
from ..model.network import Network
from ..model.raw_system import RawSystem
from ..presentation.wording import count


@dataclass(frozen=True)
class Term:
    """One delayed term B_k zeta(t - tau_k) of the error DDE (sympy)."""

    delay: Delay
    B: sp.ImmutableMatrix


@dataclass(frozen=True)
class Forcing:
    """One term F_k q_d(t - tau_k) of the reference forcing d(t) (sympy). ``delay`` is None
    for the undelayed term F_0 q_d(t)."""

    delay: Delay | None
    F: sp.ImmutableMatrix


@dataclass(frozen=True)
class ErrorDDE:
    """zeta' = A zeta + sum_k B_k zeta(t - tau_k) + d(t), derived exactly (sympy).

    Attributes
    ----------
    name: the file's title.
    spec: the `Network` or `RawSystem` it was derived from (after ``--set`` values).
    state_labels: ``R1.q1``, ... (networks) or ``x1``, ... (raw systems).
    A, terms: the matrices, one `Term` per distinct delay, in increasing delay.
    forcing: d(t) as `Forcing` terms in q_d (networks; empty for raw systems and for the
        self-delayed scheme, where the reference cancels).
    consensus: orthonormal basis of ker(A + sum B_k) for networks (structural for an
        undirected graph, the exact kernel for a directed one, see
        `delaystab.model.network.consensus_basis`); None for raw systems (found numerically).
    values: the parameter values substituted (``--set``).
    parameters: the free parameters of the file before substitution.
    """

    name: str
    spec: Network | RawSystem
    state_labels: tuple[str, ...]
    A: sp.ImmutableMatrix
    terms: tuple[Term, ...]
    forcing: tuple[Forcing, ...] = ()
    consensus: sp.ImmutableMatrix | None = None
    values: dict = field(default_factory=dict)
    parameters: tuple[str, ...] = ()

    def __repr__(self) -> str:
        delays = "; ".join(t.delay.label() for t in self.terms) or "none"
        free = self.free_parameters
        return (f"ErrorDDE({self.name!r}, {self.kind}, {count(self.n_states, 'state')}, delays [s]: "
                f"{delays}" + (f", free parameters {', '.join(free)}" if free else "") + ")")

    @property
    def kind(self) -> str:
        return "network" if isinstance(self.spec, Network) else "system"

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def free_parameters(self) -> list[str]:
        """Parameters still without a value."""
        out = set(self.A.free_symbols)
        for t in self.terms:
            out |= t.B.free_symbols | t.delay.free_symbols
        for f in self.forcing:
            out |= f.F.free_symbols | (f.delay.free_symbols if f.delay else set())
        return sorted(s.name for s in out)

    @cached_property
    def coupling_sum(self) -> sp.ImmutableMatrix:
        """A + sum_k B_k: the system matrix at zero frequency; singular means a zero
        characteristic root for every delay."""
        S = sp.Matrix(self.A)
        for t in self.terms:
            S += t.B
        return sp.ImmutableMatrix(S)

    @property
    def consensus_dimension(self) -> int | None:
        return None if self.consensus is None else self.consensus.shape[1]

    @cached_property
    def reduction(self) -> ConsensusReduction | None:
        """The consensus reduction (`delaystab.model.reduction`), decided once and exactly
        from these matrices: for a network from its structural consensus basis (the
        components' 0/1 indicators of an undirected graph; the exact kernel of a directed
        one), carrying the graph's orthonormal float bases (Helmert contrasts); for a raw
        system from the exact kernel of A + sum B_k, carrying the SVD's float bases when
        they span a subspace of the same dimension. Decided in python-flint rationals, in
        sympy when entries are irrational or free parameters remain (then 'invariant' means
        for all their values). None for a raw system with free parameters or an irrational
        entry (its `LinearDDE` decides numerically)."""
        mats = [self.A] + [t.B for t in self.terms]
        if self.consensus is None:
            if self.free_parameters:
                return None
            if any(not v.is_Rational for M in mats for v in M.values()):
                return None      # an irrational entry: decided numerically (no sympy rref)
            exact = ConsensusReduction.exactly(mats[0], mats[1:])
            num = ConsensusReduction.numerically(_floats(self.A), [_floats(t.B) for t in self.terms])
            if exact.dimension != num.dimension:
                return exact
            return dataclasses.replace(exact, consensus_basis=num.consensus_basis,
                                       disagreement_basis=num.disagreement_basis)
        if self.free_parameters:                     # decided in sympy, for all values
            return ConsensusReduction.exactly(mats[0], mats[1:], consensus=self.consensus)
        W = None if self.spec.directed else \
            self.consensus.applyfunc(lambda v: sp.Integer(1) if v != 0 else sp.Integer(0))
        return ConsensusReduction.exactly(
            mats[0], mats[1:], consensus=W, consensus_basis=_floats(self.consensus),
            disagreement_basis=graph.disagreement_basis(self.spec))

    @property
    def invariance(self) -> tuple[bool, bool] | None:
        """(consensus subspace invariant, disagreement subspace invariant) under A and every
        B_k separately, decided exactly (`reduction`; networks; None for raw systems).
        False means 'not for all parameter values'."""
        if self.consensus is None:
            return None
        r = self.reduction
        return r.consensus_invariant, r.disagreement_invariant

    def subs(self, values: dict) -> "ErrorDDE":
        """The derivation redone with parameter values (``{"a": 2}``), validated again."""
        new = derive(self.spec, values)
        return dataclasses.replace(new, values={**self.values, **values},
                                   parameters=self.parameters)

    def numeric(self) -> LinearDDE:
        """The numeric `LinearDDE` (floats) of this derivation; every parameter needs a
        value (`SpecError` otherwise)."""
        missing = self.free_parameters
        if missing:
            names = ", ".join(missing)
            raise SpecError(f"parameters {names} need values for a numeric analysis "
                            f"(use --set {missing[0]}=VALUE)", file=self.spec.file)
        return LinearDDE(
            A=_floats(self.A),
            terms=tuple(DelayTerm(_floats(t.B), t.delay.numeric()) for t in self.terms),
            forcing=tuple(ForcingTerm(_floats(f.F), f.delay.numeric() if f.delay else None)
                          for f in self.forcing),
            state_labels=self.state_labels, name=self.name, reduction=self.reduction)

    def structure(self, num: LinearDDE | None = None):
        """The independent blocks of the numeric system (`delaystab.model.decomposition.summary`), or
        None with free parameters, without delays, or when it does not split. ``num``: its
        `numeric()` when the caller has it."""
        from ..model.decomposition import summary
        if self.free_parameters:
            return None
        return summary(num if num is not None else self.numeric())

    def notes(self) -> list[str]:
        """What the derivation shows against the seed's text, in words."""
        from .display import notes
        return notes(self)

    def to_json(self) -> dict:
        """What ``delaystab derive --json`` prints: the numeric system (`LinearDDE.to_json`,
        floats; every parameter needs a value), the symbols and their values, for a network
        its scheme and connected components (a directed graph: ``spanning_tree_roots`` too,
        null without a directed spanning tree), the exact disagreement dynamics when the
        system decouples (``reduced``, else null), the block structure (``decomposition``:
        `delaystab.model.decomposition`, null when it does not split) and the derivation's notes."""
        from ..jsonio import jsonable
        num = self.numeric()
        out = {"kind": self.kind, **num.to_json(), "symbols": list(self.parameters),
               "values": {k: float(v) for k, v in self.values.items()}}
        if self.kind == "network":
            out["scheme"] = self.spec.scheme
            out["components"] = [list(c) for c in self.spec.components()]
            if self.spec.directed:       # who uses whom: the spanning tree's roots
                roots = graph.spanning_tree_roots(self.spec)
                out["spanning_tree_roots"] = None if roots is None else list(roots)
        out["reduced"] = None
        if num.has_consensus_mode and num.decouples:
            red = num.reduced()
            out["reduced"] = {"states": red.n_states, "A": red.A,
                              "delays": [{**t.delay.to_json(), "B": t.B} for t in red.terms]}
        structure = self.structure(num)
        out["decomposition"] = None if structure is None else structure.to_json()
        out["notes"] = self.notes()
        return jsonable(out)

    def to_text(self) -> str:
        from .display import text
        return text(self)

    def to_latex(self) -> str:
        from .display import latex
        return latex(self)

    def _repr_latex_(self) -> str:
        return "$$" + self.to_latex() + "$$"


def derive(source, values: dict | None = None) -> ErrorDDE:
    """Derive the error DDE of a network file, a `Network` or a `RawSystem`.

    Parameters
    ----------
    source: a path, a `Network` or a `RawSystem`.
    values: parameter values to substitute first (``{"a": 2, "h": 0.4}``).
    """
    if isinstance(source, (str, Path)):
        source = specs.load(source)
    parameters = tuple(specs.parameters(source))
    spec = specs.with_values(source, values or {})
    if isinstance(spec, Network):
        dde = _derive_network(spec)
    elif isinstance(spec, RawSystem):
        dde = _derive_raw(spec)
    elif isinstance(spec, SwitchingNetwork):
        raise SpecError(f"switching graphs ({len(spec.modes)} modes): no one error DDE; each "
                        "mode's is `delaystab.symbolic.switching.derive_modes`'s",
                        file=spec.file, key="coupling.modes")
    else:
        raise TypeError(f"derive() needs a path, a Network or a RawSystem, not {type(source)}")
    return dataclasses.replace(dde, values=dict(values or {}), parameters=parameters)


def _derive_network(net: Network, gains: dict | None = None) -> ErrorDDE:
    """``gains``: agent -> its measured gain 1 + delta_i (sympy), the factor on every
    position of agent i that the synchronisation error reads (the coupling and pinning
    terms; absent agents read their positions exactly)."""
    n, p, N = net.dof, len(net.agents), net.n_states
    gains = gains or {}
    delays = sorted({e.delay for e in net.edges if not e.delay.is_zero}, key=Delay.sort_key)
    C = len(delays) + 1                                   # sample class 0: undelayed
    klass = {d: c + 1 for c, d in enumerate(delays)}

    def class_of(delay: Delay) -> int:
        return 0 if delay.is_zero else klass[delay]

    # zeta[c][j][k] = zeta1_{j,k}(t - tau_c), qd[c][k] = q_{d,k}(t - tau_c)   (tau_0 = 0)
    zeta = [[[sp.Dummy(f"z{c}_{j}_{k}") for k in range(n)] for j in range(p)] for c in range(C)]
    qd = [[sp.Dummy(f"qd{c}_{k}") for k in range(n)] for c in range(C)]

    def q(j, k, c):                                       # eq. 7: q = zeta1 + q_d, measured
        return gains.get(net.agents[j], 1) * (zeta[c][j][k] + qd[c][k])

    rhs = []
    for i, agent in enumerate(net.agents):
        zeta2 = [[] for _ in range(n)]
        for other, edge in net.neighbours(agent):
            j, c = net.index(other), class_of(edge.delay)
            own = c if net.scheme == "self-delayed" else 0
            W = edge.weight
            for k in range(n):
                for m in range(n):
                    if W[k, m] != 0:
                        zeta2[k].append(W[k, m] * (q(i, m, own) - q(j, m, c)))
        K = net.pinning_gain(agent)
        if K is not None:
            for k in range(n):
                for m in range(n):
                    if K[k, m] != 0:
                        zeta2[k].append(K[k, m] * (q(i, m, 0) - qd[0][m]))
        rhs.extend(-sp.Add(*terms) for terms in zeta2)    # zeta1' = -zeta2 (eps' = 0)

    variables = [s for c in range(C) for row in zeta[c] for s in row]
    variables += [s for c in range(C) for s in qd[c]]
    M, b = sp.linear_eq_to_matrix(rhs, variables)
    if any(v != 0 for v in b):
        raise InternalError("the sliding-phase error dynamics have a constant term (a bug in "
                            "the derivation: please report it)")
    M = sp.ImmutableMatrix(M)
    A = M[:, :N]
    terms = tuple(Term(d, M[:, (c + 1) * N:(c + 2) * N]) for c, d in enumerate(delays))
    off = C * N
    forcing = [Forcing(None, M[:, off:off + n])]
    forcing += [Forcing(d, M[:, off + (c + 1) * n:off + (c + 2) * n]) for c, d in enumerate(delays)]
    forcing = tuple(f for f in forcing if any(v != 0 for v in f.F))
    return ErrorDDE(name=net.name, spec=net, state_labels=net.state_labels(), A=A, terms=terms,
                    forcing=forcing, consensus=graph.consensus_basis(net))


def _derive_raw(raw: RawSystem) -> ErrorDDE:
    A = sp.Matrix(raw.A)
    grouped: dict[Delay, sp.Matrix] = {}
    for B, delay in raw.delays:
        if delay.is_zero:
            A += B
        else:
            grouped[delay] = grouped.get(delay, sp.zeros(*B.shape)) + B
    terms = tuple(Term(d, sp.ImmutableMatrix(grouped[d]))
                  for d in sorted(grouped, key=Delay.sort_key))
    return ErrorDDE(name=raw.name, spec=raw, state_labels=raw.state_labels(),
                    A=sp.ImmutableMatrix(A), terms=terms)


def _floats(M: sp.MatrixBase) -> np.ndarray:
    return np.array(M.tolist(), dtype=float).reshape(M.shape)
