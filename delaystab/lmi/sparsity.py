"""Decision matrices restricted to a network's sparsity: the solving side of the
``agent-sparse`` row (issue 14 item 3b).

For a network of p agents with n states each, stacked agent-major (x = [x_1; ...; x_p]), a
decision matrix acting on m stacked copies of x (P on [x; Omega_0; ...], S_k, R_k on x) is
restricted to the pattern

    (full m x m) (x) blockdiag(p full n x n blocks):  X[(a,i,s),(b,j,t)] = 0 when i != j,

copy a, b, agent i, j, joint s, t. Every block of a criterion, L^T X R with L, R built
from the network's (graph-sparse) A and B_k, then has the sparsity of the graph's square
instead of being dense, and Clarabel's chordal decomposition (Vandenberghe & Andersen,
"Chordal graphs and semidefinite optimization", 2015; ``chordal_decomposition_enable``,
on by default in Clarabel 0.11) splits each positive semidefinite cone into cones over the
cliques of that pattern. The restriction is a special case of the full decision matrices,
so a restricted solution is an ordinary certificate (full matrices with zeros outside the
pattern) that the kernel proves unchanged; it can only certify less than the full
criterion (measured in benchmarks/agent_sparse.py).

Only the solving side reads a pattern: `conic.compile_conic` drops the coordinates outside
it from the decision vector (the blocks' maps built from the nonzeros of L and R only,
`term_triplets`: for large sparse programmes the dense map would not fit in memory), and
`criterion.compile_problem` builds the cvxpy variable from its free entries.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

__all__ = ["AgentBlocks", "masks", "free_coordinates", "term_triplets", "free_variable"]

SQRT2 = math.sqrt(2.0)


@dataclass(frozen=True)
class AgentBlocks:
    """The agent pattern of a state of ``agents`` agents with ``states`` states each,
    agent-major. ``neighbours`` (pairs of agent indices, the graph's edges): the
    *neighbour* pattern, which also keeps the blocks X[(a,i,.),(b,j,.)] of neighbouring
    agents i ~ j (tighter; the blocks then have the sparsity of the graph's cube)."""

    agents: int
    states: int
    neighbours: tuple | None = None

    def __post_init__(self):
        if self.agents < 1 or self.states < 1:
            raise ValueError("agents and states per agent must be positive")
        if self.neighbours is not None and not all(
                0 <= i < self.agents and 0 <= j < self.agents for i, j in self.neighbours):
            raise ValueError("a neighbour pair outside the agents")

    def agent_graph(self) -> np.ndarray:
        """The agents' boolean pattern: the identity (agent), with the edges (neighbour)."""
        G = np.eye(self.agents, dtype=bool)
        for i, j in self.neighbours or ():
            G[i, j] = G[j, i] = True
        return G

    @property
    def n(self) -> int:
        return self.agents * self.states

    def mask(self, size: int) -> np.ndarray | None:
        """The boolean pattern of a ``size`` x ``size`` decision matrix acting on size / n
        stacked copies of the state; None (no restriction) when size is not a multiple of
        the state's dimension (a scalar gain, say)."""
        if size % self.n:
            return None
        m = size // self.n
        agent = np.kron(self.agent_graph(), np.ones((self.states,) * 2, bool))
        return np.kron(np.ones((m, m), bool), agent)

    @property
    def label(self) -> str:
        return "agent" if self.neighbours is None else "neighbour"


def masks(programs, pattern) -> list[dict]:
    """Per programme {variable name: boolean mask or None} (None: every entry free)."""
    programs = programs if isinstance(programs, (list, tuple)) else [programs]
    return [{v.name: None if pattern is None else pattern.mask(v.size) for v in p.variables}
            for p in programs]


def free_coordinates(var, mask) -> np.ndarray:
    """A boolean vector over the variable's coordinates (`conic`'s svec, upper triangle by
    columns, for a symmetric one; column-major vec for a full one): True where free."""
    n = var.size
    if mask is None:
        return np.ones(n * (n + 1) // 2 if var.symmetric else n * n, bool)
    mask = np.asarray(mask, bool)
    if var.symmetric:
        if not np.array_equal(mask, mask.T):
            raise ValueError(f"the pattern of the symmetric variable {var.name} is not symmetric")
        cols = np.concatenate([np.full(j + 1, j) for j in range(n)])
        rows = np.concatenate([np.arange(j + 1) for j in range(n)])
        return mask[rows, cols]
    return mask.ravel(order="F")


def _svec_index(i, j):
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    return hi * (hi + 1) // 2 + lo


def term_triplets(term, m, var, mask, offset):
    """(svec rows, columns of the full decision vector, values) of svec(0.5 (T + T^T)) for
    the term T = L^T X R (+ its transpose when ``sym``) of an m x m block, X restricted to
    ``mask`` (entries outside it are zero) and in the coordinates of `conic` starting at
    ``offset``; built from the nonzeros of L and R only: T[a, b] = sum over the free (i, j)
    of L[i, a] X[i, j] R[j, b]. Repeated (row, column) pairs are summed by the caller."""
    L = sp.csr_matrix(np.asarray(term.left, dtype=float))
    R = sp.csr_matrix(np.asarray(term.right, dtype=float))
    L.eliminate_zeros()
    R.eliminate_zeros()
    nl, nr = np.diff(L.indptr), np.diff(R.indptr)
    free = np.ones((var.size, var.size), bool) if mask is None else np.asarray(mask, bool)
    I, J = np.nonzero(free & (nl[:, None] > 0) & (nr[None, :] > 0))
    if not len(I):
        return None
    cl, cr = nl[I], nr[J]
    count = cl * cr
    pair = np.repeat(np.arange(len(I)), count)
    k = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    pl = L.indptr[I][pair] + k // cr[pair]                  # positions in L's data
    pr = R.indptr[J][pair] + k % cr[pair]
    a, b = L.indices[pl], R.indices[pr]
    i, j = I[pair], J[pair]
    val = L.data[pl] * R.data[pr]
    # T[a, b] += val X[i, j] lands at svec(min, max): on the diagonal as it is, off it half
    # (the symmetrisation) times sqrt(2) (svec's off-diagonal scale)
    val = val * np.where(a == b, 1.0, 0.5 * SQRT2)
    if term.sym:
        val = 2.0 * val                                    # sym(T + T^T) = 2 sym(T)
    if var.symmetric:
        col = _svec_index(i, j)
        val = val * np.where(i == j, 1.0, 1.0 / SQRT2)     # X[i, j] = x / sqrt(2) off it
    else:
        col = j * var.size + i
    keep = val != 0
    return _svec_index(a, b)[keep], (col + offset)[keep], val[keep]


def free_variable(cp, var, mask, name):
    """A cvxpy expression for the decision matrix ``var`` restricted to ``mask``: S v for a
    vector v of its free coordinates (both (i, j) and (j, i) from one coordinate for a
    symmetric variable), reshaped; its entries outside the pattern are exactly 0."""
    n = var.size
    mask = np.asarray(mask, bool)
    if var.symmetric:
        mask = mask | mask.T
        i, j = np.nonzero(np.triu(mask))
        k = np.arange(len(i))
        rows = np.concatenate([j * n + i, (i * n + j)[i != j]])
        cols = np.concatenate([k, k[i != j]])
    else:
        i, j = np.nonzero(mask)
        rows, cols = j * n + i, np.arange(len(i))
    S = sp.csc_matrix((np.ones(len(rows)), (rows, cols)), shape=(n * n, len(i)))
    v = cp.Variable(len(i), name=name)
    return cp.reshape(S @ v, (n, n), order="F")


def table_pattern(sparsity, source, system, methods, kinds, l2, decay):
    """The `AgentBlocks` the table (`delaystab.lmi.table.certify`) restricts its range and
    point rows to: ``sparsity`` given as one (checked against ``system``) or as ``"agent"``
    or ``"neighbour"`` (the agents, degrees of freedom and edges of ``source``'s network
    file); None for None.

    Refused (`SpecError`): without one criterion asked for (``methods``), with the
    time-varying, L2-gain or decay claims (their searches are not restricted), and for a
    system reduced to its disagreement (a consensus mode: its coordinates y, x = W y, mix
    the agents, so the pattern would be an arbitrary restriction there)."""
    from ..errors import SpecError
    if sparsity is None:
        return None
    if sparsity in ("agent", "neighbour"):
        spec = getattr(source, "spec", None)
        if not all(hasattr(spec, k) for k in ("agents", "dof", "edges")):
            raise SpecError(f"the {sparsity} pattern needs a network file (agents and dof)",
                            key="--sparsity")
        index = {a: i for i, a in enumerate(spec.agents)}
        pairs = None if sparsity == "agent" else \
            tuple((index[e.between[0]], index[e.between[1]]) for e in spec.edges)
        sparsity = AgentBlocks(len(spec.agents), int(spec.dof), pairs)
    if not isinstance(sparsity, AgentBlocks):
        raise SpecError(f"unknown sparsity {sparsity!r} (known: agent, neighbour)",
                        key="--sparsity")
    if system.reduction != "none":
        raise SpecError("the agent pattern applies to the full state; this system is "
                        "certified in the coordinates of its disagreement (a consensus mode), "
                        "which mix the agents", key="--sparsity")
    if sparsity.n != system.n:
        raise SpecError(f"{sparsity.agents} agents of {sparsity.states} states do not make "
                        f"the system's {system.n} states", key="--sparsity")
    if methods is None:
        raise SpecError("applies to one criterion: give --method (and --order)",
                        key="--sparsity")
    if l2 or decay is not None or (kinds is not None and "time-varying" in kinds):
        raise SpecError("applies to the range and point claims only (not --l2, --decay or "
                        "time-varying)", key="--sparsity")
    return sparsity
