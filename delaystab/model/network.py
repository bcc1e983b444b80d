"""Graph algebra of a network of p agents with n joints each.

The seed (section 3) couples agents i and j through symmetric positive-definite n x n
matrices Lambda_ij = Lambda_ji (eq. 8); a pinned agent also compares itself with the
reference through a gain K_i. A *directed* edge gives one direction only:
agent i uses agent j's delayed position with Lambda_ij = W and Lambda_ji = 0, so the
coupling need not be symmetric. This module holds that data (`Network`, `Edge`) and the
matrices built from it: the matrix-weighted Laplacian L, block (i, i) = sum_j Lambda_ij,
block (i, j) = -Lambda_ij (non-symmetric for a directed graph), the weakly connected
components, the directed spanning tree test (`spanning_tree_roots`), and the consensus
subspace, i.e. the kernel of L + blockdiag(K_i); its companion, the disagreement subspace,
is the range of L + K (the kernel of the left null vectors' transpose: the complement that
the dynamics leave invariant, orthogonal only for a symmetric L + K).

States are ordered agent-major, then joint (agent ``agents[0]`` joints 1..n first).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .delay import Delay
from .setup import Setup
from ..presentation.wording import count

#: Coupling schemes (seed eq. 8 is the first):
#: cross-coupled  zeta2_i = sum_j Lambda_ij (q_i(t) - q_j(t - tau_ij))
#: self-delayed   zeta2_i = sum_j Lambda_ij (q_i(t - tau_ij) - q_j(t - tau_ij))
SCHEMES = ("cross-coupled", "self-delayed")


@dataclass(frozen=True)
class Edge:
    """A link between two agents: undirected (``between:``, both use each other) or
    directed (``from: Rj, to: Ri``: only Ri uses Rj's delayed position).

    Attributes
    ----------
    between: the two agents' names; for a directed edge (from, to), the sender first.
    weight: an n x n symmetric positive-definite sympy matrix: Lambda_ij = Lambda_ji for an
        undirected edge, Lambda_ij (i = to, j = from) alone for a directed one.
    delay: the link's delay (its own ``tau`` or the file's default).
    key, line: where the edge is in its file (for messages).
    directed: True for a ``from``/``to`` edge.
    """

    between: tuple[str, str]
    weight: sp.ImmutableMatrix
    delay: Delay
    key: str = ""
    line: int | None = None
    directed: bool = False

    @property
    def label(self) -> str:
        return f"{self.between[0]}{'->' if self.directed else '-'}{self.between[1]}"

    @property
    def uses(self) -> tuple[tuple[str, str], ...]:
        """The ordered pairs (i, j) 'agent i uses agent j's position' this edge gives:
        both directions for an undirected edge, (to, from) for a directed one."""
        a, b = self.between
        return ((b, a),) if self.directed else ((a, b), (b, a))


@dataclass(frozen=True)
class Network:
    """p agents with ``dof`` joints each, coupled by undirected or directed edges (seed
    section 3; directed edges: `directed`).

    Built by `delaystab.spec.network_file.load`; the fields are validated there. ``setup`` is what the
    simulator runs (its sections of the file: robot, controller, reference, initial state,
    disturbances, settings; `delaystab.model.setup`).

    A network whose graph switches among modes is a `delaystab.model.switching.SwitchingNetwork`
    (holding one `Network` per mode), not a `Network`.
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
    uncertainty: object = None   # the box of the file's uncertain values (model.uncertainty)

    def __repr__(self) -> str:
        pinned = f", {len(self.pinning)} pinned" if self.pinning else ""
        delay = "" if self.delay is None else f", delay {self.delay.label()} s"
        graph = count(len(self.edges), 'edge')
        return (f"Network({self.name!r}, {count(len(self.agents), 'agent')} x "
                f"{count(self.dof, 'joint')}, {graph}, {self.scheme}{pinned}{delay})")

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

    @property
    def directed(self) -> bool:
        """Whether some edge is directed (the coupling may then be non-symmetric)."""
        return any(e.directed for e in self.edges)

    def neighbours(self, agent: str) -> list[tuple[str, Edge]]:
        """The agents whose positions ``agent`` uses (Lambda_{agent, j} != 0), with the edge
        that gives each, in edge order: both ends of an undirected edge, the sender of a
        directed edge to ``agent``."""
        return [(j, edge) for edge in self.edges for i, j in edge.uses if i == agent]

    def components(self) -> tuple[tuple[str, ...], ...]:
        """Weakly connected components (edge directions ignored), each in the order of
        ``agents``, ordered by first agent."""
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
    block (i, j) = -Lambda_ij for every pair 'i uses j' (`Edge.uses`), regardless of the
    edges' delays. Symmetric when every edge is undirected."""
    n = network.dof
    L = sp.zeros(network.n_states, network.n_states)
    for edge in network.edges:
        for a, b in edge.uses:
            i, j = network.index(a) * n, network.index(b) * n
            L[i:i + n, i:i + n] += edge.weight
            L[i:i + n, j:j + n] -= edge.weight
    return sp.ImmutableMatrix(L)


def spanning_tree_roots(network: Network) -> tuple[str, ...] | None:
    """The possible roots of a directed spanning tree of the graph 'j -> i when i uses j'
    (every agent reachable from the root), or None when it has none.

    With pinning (the reference as a virtual agent 0 -> i for every pinned i), the
    question is whether every agent is reachable from the reference; then the result is
    the pinned agents when so (a pinned network has no consensus mode: it tracks q_d),
    None otherwise. For an undirected graph this is connectedness."""
    listeners: dict[str, set[str]] = {a: set() for a in network.agents}
    for edge in network.edges:
        for i, j in edge.uses:
            listeners[j].add(i)

    def reach(start) -> set[str]:
        seen, todo = set(start), list(start)
        while todo:
            for b in listeners[todo.pop()] - seen:
                seen.add(b)
                todo.append(b)
        return seen
    everyone = set(network.agents)
    if network.pinning:
        pinned = tuple(a for a, _ in network.pinning)
        return pinned if reach(pinned) == everyone else None
    roots = tuple(a for a in network.agents if reach([a]) == everyone)
    return roots or None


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

    Directed graphs: ker(L + K) depends on the weights where an agent hears several
    roots, so it is computed exactly (sympy nullspace, Gram-Schmidt); with a directed
    spanning tree and no pinning it is 1_p (x) I_n / sqrt(p) for scalar or diagonal weights
    (per joint a scalar directed Laplacian, zero a simple eigenvalue), without one it is
    larger (n per strongly connected class that hears no one outside it). For full matrix
    weights no such theorem is used: the kernel is what is computed (the random tests found
    no case where a spanning tree gave more than n).
    Undirected graphs:
    With every Lambda_ij and K_i positive definite, x^T (L + K) x = sum over edges of
    (x_i - x_j)^T Lambda_ij (x_i - x_j) + sum_i x_i^T K_i x_i vanishes exactly when x is
    constant on each component and zero on components with a pinned agent. So the basis
    is 1_component (x) e_k / sqrt(|component|), one column per unpinned component and joint
    (ordered by component, then joint). This is structural: it holds for any valid weights.
    """
    n = network.dof
    if network.directed:
        return _exact_kernel(laplacian(network) + pinning_matrix(network))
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


def _exact_kernel(M: sp.MatrixBase) -> sp.ImmutableMatrix:
    """An orthonormal basis (columns) of ker M, exactly (sympy)."""
    vectors = sp.Matrix(M).nullspace()
    if not vectors:
        return sp.ImmutableMatrix(sp.zeros(M.shape[0], 0))
    vectors = sp.GramSchmidt(vectors, orthonormal=True)
    return sp.ImmutableMatrix(sp.Matrix.hstack(*[v.applyfunc(sp.radsimp) for v in vectors]))


def left_kernel(network: Network) -> sp.ImmutableMatrix:
    """A basis (columns) of the left null space of L + K, exactly: V with V^T (L + K) = 0.
    Its orthogonal complement, the range of L + K, is the disagreement subspace invariant
    under the dynamics (for a symmetric L + K: the complement of the consensus subspace)."""
    M = (laplacian(network) + pinning_matrix(network)).T
    vectors = sp.Matrix(M).nullspace()
    if not vectors:
        return sp.ImmutableMatrix(sp.zeros(M.shape[0], 0))
    return sp.ImmutableMatrix(sp.Matrix.hstack(*vectors))


def disagreement_basis(network: Network) -> np.ndarray:
    """An orthonormal basis (pn x (pn - c)) of the disagreement subspace, range(L + K).

    Undirected graphs: the orthogonal complement of the consensus subspace, as Helmert
    contrasts within each unpinned component, (x) I_n, and every state of the pinned
    components; columns ordered by component, contrast, joint. Directed graphs: the first
    pn - c left singular vectors of L + K (numeric; c = dim ker(L + K), exact), an oblique
    complement of the consensus subspace in general."""
    n = network.dof
    if network.directed:
        M = np.array((laplacian(network) + pinning_matrix(network)).tolist(), dtype=float)
        c = consensus_basis(network).shape[1]
        U = np.linalg.svd(M)[0] if M.size else np.zeros((0, 0))
        return np.ascontiguousarray(U[:, :M.shape[0] - c])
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
