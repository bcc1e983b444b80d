"""Graph algebra of a network of p agents with n joints each.

The seed (section 3) couples agents i and j through symmetric positive-definite n x n
matrices Lambda_ij = Lambda_ji (eq. 8); a pinned agent also compares itself with the
reference through a gain K_i. This module holds that data (`Network`, `Edge`) and the
matrices built from it: the matrix-weighted Laplacian L = sum over edges of
(e_i - e_j)(e_i - e_j)^T (x) Lambda_ij, the connected components, and the consensus
subspace, i.e. the kernel of L + blockdiag(K_i).

States are ordered agent-major, then joint (agent ``agents[0]`` joints 1..n first).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .delay import Delay
from .sim.setup import Setup
from .wording import count

#: Coupling schemes (seed eq. 8 is the first):
#: cross-coupled  zeta2_i = sum_j Lambda_ij (q_i(t) - q_j(t - tau_ij))
#: self-delayed   zeta2_i = sum_j Lambda_ij (q_i(t - tau_ij) - q_j(t - tau_ij))
SCHEMES = ("cross-coupled", "self-delayed")


@dataclass(frozen=True)
class Edge:
    """An undirected link between two agents.

    Attributes
    ----------
    between: the two agents' names.
    weight: Lambda_ij = Lambda_ji, an n x n symmetric positive-definite sympy matrix.
    delay: the link's delay (its own ``tau`` or the file's default).
    key, line: where the edge is in its file (for messages).
    """

    between: tuple[str, str]
    weight: sp.ImmutableMatrix
    delay: Delay
    key: str = ""
    line: int | None = None

    @property
    def label(self) -> str:
        return f"{self.between[0]}-{self.between[1]}"


@dataclass(frozen=True)
class Network:
    """p agents with ``dof`` joints each, coupled by undirected edges (seed section 3).

    Built by `delaystab.spec.load`; the fields are validated there. ``setup`` is what the
    simulator runs (its sections of the file: robot, controller, reference, initial state,
    disturbances, settings; `delaystab.sim.setup`).
    """

    name: str
    dof: int
    agents: tuple[str, ...]
    scheme: str
    edges: tuple[Edge, ...]
    pinning: tuple[tuple[str, sp.ImmutableMatrix], ...] = ()
    delay: Delay | None = None
    setup: Setup = field(default_factory=Setup)
    file: str | None = None
    warnings: tuple[str, ...] = ()

    def __repr__(self) -> str:
        pinned = f", {len(self.pinning)} pinned" if self.pinning else ""
        delay = "" if self.delay is None else f", delay {self.delay.label()} s"
        return (f"Network({self.name!r}, {count(len(self.agents), 'agent')} x "
                f"{count(self.dof, 'joint')}, {count(len(self.edges), 'edge')}, "
                f"{self.scheme}{pinned}{delay})")

    @property
    def n_states(self) -> int:
        """p * n, the dimension of zeta = q - q_d."""
        return len(self.agents) * self.dof

    def index(self, agent: str) -> int:
        return self.agents.index(agent)

    def state_labels(self) -> tuple[str, ...]:
        """``R1.q1``, ``R1.q2``, ... in state order."""
        return tuple(f"{a}.q{k + 1}" for a in self.agents for k in range(self.dof))

    def pinning_gain(self, agent: str) -> sp.ImmutableMatrix | None:
        for name, gain in self.pinning:
            if name == agent:
                return gain
        return None

    def neighbours(self, agent: str) -> list[tuple[str, Edge]]:
        """The agents linked to ``agent``, with the edge that links them, in edge order."""
        out = []
        for edge in self.edges:
            i, j = edge.between
            if i == agent:
                out.append((j, edge))
            elif j == agent:
                out.append((i, edge))
        return out

    def components(self) -> tuple[tuple[str, ...], ...]:
        """Connected components, each in the order of ``agents``, ordered by first agent."""
        parent = {a: a for a in self.agents}

        def root(a):
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            return a

        for edge in self.edges:
            ri, rj = root(edge.between[0]), root(edge.between[1])
            if ri != rj:
                parent[max(ri, rj, key=self.index)] = min(ri, rj, key=self.index)
        groups: dict[str, list[str]] = {}
        for a in self.agents:
            groups.setdefault(root(a), []).append(a)
        return tuple(tuple(g) for g in groups.values())

    @property
    def free_symbols(self) -> set:
        out = set()
        for edge in self.edges:
            out |= edge.weight.free_symbols | edge.delay.free_symbols
        for _, gain in self.pinning:
            out |= gain.free_symbols
        if self.delay is not None:
            out |= self.delay.free_symbols
        return out


def laplacian(network: Network) -> sp.ImmutableMatrix:
    """The matrix-weighted Laplacian L (pn x pn): block (i, i) = sum_j Lambda_ij,
    block (i, j) = -Lambda_ij for every edge, regardless of the edges' delays."""
    n = network.dof
    L = sp.zeros(network.n_states, network.n_states)
    for edge in network.edges:
        i, j = (network.index(a) * n for a in edge.between)
        W = edge.weight
        L[i:i + n, i:i + n] += W
        L[j:j + n, j:j + n] += W
        L[i:i + n, j:j + n] -= W
        L[j:j + n, i:i + n] -= W
    return sp.ImmutableMatrix(L)


def pinning_matrix(network: Network) -> sp.ImmutableMatrix:
    """blockdiag(K_1, ..., K_p), with K_i = 0 for agents that are not pinned."""
    n = network.dof
    K = sp.zeros(network.n_states, network.n_states)
    for agent, gain in network.pinning:
        i = network.index(agent) * n
        K[i:i + n, i:i + n] = gain
    return sp.ImmutableMatrix(K)


def consensus_components(network: Network) -> tuple[tuple[str, ...], ...]:
    """The connected components with no pinned agent: each contributes the n directions
    'all its agents equal' to the consensus subspace."""
    pinned = {a for a, _ in network.pinning}
    return tuple(c for c in network.components() if not pinned.intersection(c))


def consensus_basis(network: Network) -> sp.ImmutableMatrix:
    """An orthonormal basis (pn x c) of ker(L + K), the consensus subspace.

    With every Lambda_ij and K_i positive definite, x^T (L + K) x = sum over edges of
    (x_i - x_j)^T Lambda_ij (x_i - x_j) + sum_i x_i^T K_i x_i vanishes exactly when x is
    constant on each component and zero on components with a pinned agent. So the basis
    is 1_component (x) e_k / sqrt(|component|), one column per unpinned component and joint
    (ordered by component, then joint). This is structural: it holds for any valid weights.
    """
    n = network.dof
    cols = []
    for comp in consensus_components(network):
        scale = 1 / sp.sqrt(len(comp))
        for k in range(n):
            v = sp.zeros(network.n_states, 1)
            for a in comp:
                v[network.index(a) * n + k] = scale
            cols.append(v)
    if not cols:
        return sp.ImmutableMatrix(sp.zeros(network.n_states, 0))
    return sp.ImmutableMatrix(sp.Matrix.hstack(*cols))


def disagreement_basis(network: Network) -> np.ndarray:
    """An orthonormal basis (pn x (pn - c)) of the orthogonal complement of the consensus
    subspace: Helmert contrasts within each unpinned component, (x) I_n, and every state of
    the pinned components. Columns ordered by component, contrast, joint."""
    n = network.dof
    N = network.n_states
    free = set(consensus_components(network))
    cols = []
    for comp in network.components():
        idx = [network.index(a) for a in comp]
        if comp in free:
            for r in range(1, len(idx)):
                w = np.zeros(len(idx))
                w[:r] = 1.0
                w[r] = -r
                w /= np.sqrt(r * (r + 1))
                for k in range(n):
                    v = np.zeros(N)
                    v[[i * n + k for i in idx]] = w
                    cols.append(v)
        else:
            for i in idx:
                for k in range(n):
                    v = np.zeros(N)
                    v[i * n + k] = 1.0
                    cols.append(v)
    return np.array(cols).T.reshape(N, len(cols))
