"""The consensus reduction: the one decision of whether a delay system's disagreement
decouples from its consensus mode, and the map between the two.

For x' = A x + sum_k B_k x(t - tau_k), the consensus subspace is C = ker S, S = A + sum B_k
(a zero characteristic root for every delay when it is not trivial; seed eqs. 24-28: the
synchronised motions). The disagreement subspace is range S = ker N^T, N the left null
vectors of S (N = C when S is symmetric: the orthogonal complement). The system *decouples*
when both subspaces are invariant under A and every B_k separately:

- span C is invariant under M  iff  M C lies in span C;
- ker N^T is invariant under M  iff  M^T N lies in span N (N^T M w = 0 for every w with
  N^T w = 0);
- ker N^T is a complement of span C  iff  N^T C is nonsingular (a semisimple zero
  eigenvalue of S).

Then with x = W y + C a (W a basis of ker N^T) the disagreement y obeys the autonomous DDE
y' = P A W y + sum_k P B_k W y(t - tau_k) + P d(t), P the first rows of [W C]^-1
(`ConsensusReduction.apply`), and x is recovered by `ConsensusReduction.invert`. When
span N = span C the complement is the orthogonal one (undirected graphs: the file's
networks in the seed's schemes); otherwise it is oblique (a directed graph's
self-delayed coupling, whose left null vector weights the agents).

`ConsensusReduction` is built once per system, as cvxpy's ``Reduction`` is applied once
per problem (``accepts`` / ``apply`` / ``invert``):

- `ConsensusReduction.exactly` decides it exactly (python-flint rationals; sympy when the
  matrices still hold free parameters): a file's derivation builds it from its exact
  matrices (`delaystab.symbolic.error_dde.ErrorDDE.reduction`), and the `LinearDDE` it
  hands on carries it, as do the certificate's system (`delaystab.lmi.system.cert_system`,
  whose reduction the kernel re-proves, `delaystab.kernel.system.reduce`) and the design
  family (`delaystab.gain_design`);
- `ConsensusReduction.numerically` decides it for matrices known only in floating point (a
  `LinearDDE` built from floats, a block of a numeric decomposition): the kernel of S by
  SVD to `KERNEL_RTOL` relative, invariance to `INVARIANCE_RTOL` relative.

Its float views (`consensus_basis`, `disagreement_basis`, `coordinates`) are what the
numeric analyses use: an orthonormal basis of each subspace.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

#: Relative tolerance on singular values for the numeric kernel of A + sum B_k.
KERNEL_RTOL = 1e-11
#: Relative tolerance of the numeric invariance test ||Y_U M C|| <= tol * max(1, ||M||).
INVARIANCE_RTOL = 1e-10


def _frozen(M) -> np.ndarray:
    M = np.ascontiguousarray(M, dtype=float)
    M.setflags(write=False)
    return M


def _oblique(C: np.ndarray, U: np.ndarray) -> bool:
    """Whether span(U) is not orthogonal to span(C) (orthonormal float bases)."""
    return bool(C.shape[1] and U.shape[1] and np.linalg.norm(U.T @ C, 2) > INVARIANCE_RTOL)


def _numeric_invariance(C: np.ndarray, U: np.ndarray, mats) -> tuple[bool, bool]:
    """(span C invariant, span U invariant) under every matrix of ``mats`` in floating
    point: with [C U]^-1 = [Y_C; Y_U] (C^T, U^T when orthogonal), Y_U M C = 0 and
    Y_C M U = 0 to `INVARIANCE_RTOL` relative."""
    if C.shape[1] == 0 or U.shape[1] == 0:
        return True, True
    if _oblique(C, U):
        CU = np.hstack([C, U])
        if np.linalg.cond(CU) > 1e10:        # no complement (a non-semisimple zero root)
            return False, False
        T = np.linalg.inv(CU)
        Yc, Yu = T[:C.shape[1]], T[C.shape[1]:]
    else:
        Yc, Yu = C.T, U.T
    cons = disc = True
    for M in mats:
        tol = INVARIANCE_RTOL * max(1.0, np.linalg.norm(M, 2))
        cons = cons and np.linalg.norm(Yu @ M @ C, 2) <= tol
        disc = disc and np.linalg.norm(Yc @ M @ U, 2) <= tol
    return bool(cons), bool(disc)


def _rational_matrix(M):
    """M (sympy, numpy floats or Fractions) as a python-flint fmpq_mat, exactly, visiting
    only its nonzero entries (a network's matrices are sparse: at 1,000 states the dense
    conversion entry by entry costs seconds). `SpecError` for an irrational entry."""
    from flint import fmpq, fmpq_mat
    from .exact_model import to_fraction
    if hasattr(M, "todok"):                                   # sympy
        shape, items = M.shape, M.todok().items()
    else:
        arr = np.asarray(M, dtype=object if np.asarray(M).dtype == object else float)
        shape = arr.shape
        items = ((idx, arr[idx]) for idx in zip(*np.nonzero(arr)))
    out = fmpq_mat(*shape)
    for (i, j), v in items:
        q = to_fraction(v)
        out[int(i), int(j)] = fmpq(q.numerator, q.denominator)
    return out


def _orthonormal(M: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the column span of M (floats)."""
    if M.shape[1] == 0:
        return np.zeros((M.shape[0], 0))
    Q, _ = np.linalg.qr(M)
    return Q


@dataclass(frozen=True, eq=False)
class ConsensusReduction:
    """The consensus/disagreement split of one delay system (module docstring).

    Attributes
    ----------
    consensus_basis: N x c orthonormal basis of C = ker(A + sum B_k) (floats).
    disagreement_basis: N x (N - c) orthonormal basis of the disagreement subspace
        range(A + sum B_k) (the orthogonal complement of C when it is one).
    consensus_invariant, disagreement_invariant: whether each subspace is invariant under A
        and every B_k separately (with free parameters: for all their values).
    left_basis: N x c orthonormal basis of the left null vectors of A + sum B_k (floats;
        the zero root is semisimple iff left_basis^T Delta'(0) consensus_basis is
        nonsingular).
    exact: whether the decision was made in exact arithmetic.
    consensus, left: exact bases (numpy object arrays of Fractions) of C and of the left
        null vectors N (exact reductions without free parameters; None otherwise).
    """

    consensus_basis: np.ndarray
    disagreement_basis: np.ndarray
    consensus_invariant: bool
    disagreement_invariant: bool
    left_basis: np.ndarray | None = None
    exact: bool = False
    consensus: np.ndarray | None = field(default=None, repr=False)
    left: np.ndarray | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        how = "exact" if self.exact else "numeric"
        state = ("decouples" if self.decouples else "does not decouple") if self.dimension \
            else "no consensus mode"
        return f"ConsensusReduction({how}, consensus dimension {self.dimension}, {state})"

    # ------------------------------------------------------------------ constructors
    @classmethod
    def none(cls, n: int) -> "ConsensusReduction":
        """No consensus mode (a system already reduced, or declared to have none)."""
        return cls(_frozen(np.zeros((n, 0))), _frozen(np.eye(n)), True, True,
                   _frozen(np.zeros((n, 0))))

    @classmethod
    def numerically(cls, A, Bs, *, consensus_basis=None, disagreement_basis=None,
                consensus_invariant=None, disagreement_invariant=None) -> "ConsensusReduction":
        """The reduction of float matrices A, B_k: ker(A + sum B_k) by SVD (`KERNEL_RTOL`;
        or ``consensus_basis`` when given), the orthogonal complement as the disagreement
        subspace, or range(A + sum B_k) for a non-symmetric sum when only that one is
        invariant (and is a complement); invariance to `INVARIANCE_RTOL` relative unless
        given."""
        import scipy.linalg          # here, not at import: `delaystab simulate` starts faster
        A = np.asarray(A, dtype=float)
        N = A.shape[0]
        mats = (A,) + tuple(np.asarray(B, dtype=float) for B in Bs)
        S = sum(mats[1:], A.copy())
        if consensus_basis is None:
            C = scipy.linalg.null_space(S, rcond=KERNEL_RTOL)
        else:
            C = np.array(consensus_basis, dtype=float).reshape(N, -1)
        if disagreement_basis is None:
            U = scipy.linalg.null_space(C.T) if C.shape[1] else np.eye(N)
            if C.shape[1] and not np.array_equal(S, S.T) and \
                    not _numeric_invariance(C, U, mats)[1]:
                # the complement the dynamics can leave invariant is range(S) = ker N^T,
                # taken when it is a complement (a semisimple zero eigenvalue) and
                # invariant where the orthogonal one is not
                R = np.linalg.svd(S)[0][:, :N - C.shape[1]]
                if np.linalg.cond(np.hstack([C, R])) < 1e8 and \
                        _numeric_invariance(C, R, mats)[1]:
                    U = R.copy()
        else:
            U = np.array(disagreement_basis, dtype=float).reshape(N, -1)
        if consensus_invariant is None or disagreement_invariant is None:
            cons, disc = _numeric_invariance(C, U, mats)
            consensus_invariant = cons if consensus_invariant is None else consensus_invariant
            disagreement_invariant = disc if disagreement_invariant is None else \
                disagreement_invariant
        Y = scipy.linalg.null_space(S.T, rcond=KERNEL_RTOL) if C.shape[1] else np.zeros((N, 0))
        return cls(_frozen(C), _frozen(U), bool(consensus_invariant),
                   bool(disagreement_invariant), _frozen(Y))

    @classmethod
    def exactly(cls, A, Bs, *, consensus=None, consensus_basis=None,
              disagreement_basis=None) -> "ConsensusReduction":
        """The reduction of exact matrices, decided exactly (module docstring's three
        tests). ``A``, ``Bs``: rationals (Fractions, ints, sympy Rationals, or floats taken
        at their exact binary value) in python-flint, or sympy matrices with free
        parameters (decided in sympy: 'invariant' means for all their values).
        ``consensus``: an exact basis of ker(A + sum B_k) known from the structure (a
        graph's component indicators), checked to lie in the kernel; its dimension is the
        caller's claim (the kernel re-proves it for certificates). ``consensus_basis``,
        ``disagreement_basis``: the float views to carry (orthonormal bases of the same
        subspaces, e.g. a graph's Helmert contrasts); computed from the exact bases when
        not given."""
        from ..errors import SpecError
        from ..kernel import fractions_from_fmpq, in_span, rational_nullspace
        try:
            if any(getattr(M, "free_symbols", None) for M in (A, *Bs)):
                raise SpecError("free parameters")
            mats = [_rational_matrix(A)] + [_rational_matrix(B) for B in Bs]
        except SpecError:            # free parameters or irrational entries: sympy, exactly
            import sympy as sp
            return cls._symbolic(sp.Matrix(A), [sp.Matrix(B) for B in Bs], consensus,
                                 consensus_basis, disagreement_basis)
        S = mats[0]
        for M in mats[1:]:
            S = S + M
        n = S.nrows()
        if consensus is None:
            Cq = rational_nullspace(S)
        else:
            Cq = _rational_matrix(consensus)
            if any(v != 0 for v in (S * Cq).entries()):
                raise ValueError("the given consensus basis is not in ker(A + sum B_k)")
        c = Cq.ncols()
        symmetric = S == S.transpose()
        Nq = Cq if symmetric else rational_nullspace(S.transpose())
        cons = c == 0 or all(in_span(M * Cq, Cq) for M in mats)
        disc = c == 0 or (Nq.ncols() == c and (Nq.transpose() * Cq).rank() == c and
                          all(in_span(M.transpose() * Nq, Nq) for M in mats))
        Cf, Nf = fractions_from_fmpq(Cq), fractions_from_fmpq(Nq)
        if consensus_basis is None:
            consensus_basis = _orthonormal(Cf.astype(float))
        if disagreement_basis is None:
            disagreement_basis = cls._float_complement(Cf, Nf, n) if c else np.eye(n)
        return cls(_frozen(np.asarray(consensus_basis, dtype=float).reshape(n, c)),
                   _frozen(np.asarray(disagreement_basis, dtype=float).reshape(n, -1)),
                   bool(cons), bool(disc), _frozen(_orthonormal(Nf.astype(float))), True,
                   Cf, Nf)

    @staticmethod
    def _float_complement(Cf, Nf, n) -> np.ndarray:
        import scipy.linalg
        return scipy.linalg.null_space(Nf.astype(float).T) if Nf.shape[1] else np.eye(n)

    @classmethod
    def _symbolic(cls, A, Bs, consensus, consensus_basis, disagreement_basis):
        """The exact decision in sympy (free parameters or irrational entries; the float
        views are NaN where free parameters remain): span W invariant under M iff
        (I - P) M W = 0, P the projector onto span W; ker V^T invariant iff
        V^T M (I - P_V) = 0, V the left null vectors."""
        import sympy as sp
        S = A
        for B in Bs:
            S = S + B
        n = S.shape[0]
        W = sp.Matrix(consensus) if consensus is not None else \
            sp.Matrix.hstack(*S.nullspace()) if S.nullspace() else sp.zeros(n, 0)
        c = W.shape[1]
        V = W if c == 0 or S == S.T else sp.Matrix.hstack(*S.T.nullspace())
        if c == 0:
            cons = disc = True
        else:
            Q = sp.eye(n) - W * (W.T * W).inv() * W.T
            QV = sp.eye(n) - V * (V.T * V).inv() * V.T
            def zero(v):             # expand decides polynomial entries; simplify the rest
                return v == 0 or sp.expand(v) == 0 or sp.simplify(v) == 0
            cons = all(zero(v) for M in [A, *Bs] for v in Q * (M * W))
            disc = V.shape[1] == c and all(zero(v) for M in [A, *Bs] for v in (V.T * M) * QV)

        def floats(M):              # the float view; NaN where free parameters remain
            if M.free_symbols:
                return np.full(M.shape, np.nan)
            return _orthonormal(np.array(M.evalf().tolist(), dtype=float).reshape(M.shape))
        left = floats(V) if c else np.zeros((n, 0))
        if consensus_basis is None:
            consensus_basis = floats(W) if c else np.zeros((n, 0))
        if disagreement_basis is None:
            disagreement_basis = np.full((n, n - c), np.nan) if c else np.eye(n)
        return cls(_frozen(np.asarray(consensus_basis, dtype=float).reshape(n, c)),
                   _frozen(np.asarray(disagreement_basis, dtype=float).reshape(n, n - c)),
                   bool(cons), bool(disc), _frozen(left), True)

    # ------------------------------------------------------------------ the decision
    @property
    def n_states(self) -> int:
        return self.consensus_basis.shape[0]

    @property
    def dimension(self) -> int:
        """dim ker(A + sum B_k): the multiplicity of the zero root present for every delay."""
        return self.consensus_basis.shape[1]

    @property
    def decouples(self) -> bool:
        """Both subspaces invariant under A and every B_k: the characteristic roots split
        into those of the disagreement dynamics (`apply`) and those of the consensus block
        (`consensus_block`)."""
        return bool(self.consensus_invariant and self.disagreement_invariant)

    @cached_property
    def oblique(self) -> bool:
        """Whether the disagreement subspace is not orthogonal to the consensus subspace (a
        non-symmetric coupling, as for a directed graph): then U^T x is no measure of the
        disagreement and `coordinates` differ from U^T."""
        return _oblique(self.consensus_basis, self.disagreement_basis)

    @cached_property
    def coordinates(self) -> np.ndarray:
        """Y ((N - c) x N) with x = C a + U y  =>  y = Y x: the last N - c rows of
        [C U]^-1; U^T itself when U is orthogonal to C. Y x = 0 exactly on the consensus
        subspace: y = Y x measures the disagreement."""
        C, U = self.consensus_basis, self.disagreement_basis
        if not self.oblique:
            return _frozen(U.T)
        return _frozen(np.linalg.pinv(np.hstack([C, U]))[C.shape[1]:])

    def accepts(self, mats, *, rtol: float = INVARIANCE_RTOL) -> bool:
        """Whether both subspaces are invariant under every matrix of ``mats`` too: exactly
        for an exact reduction and rational matrices (python-flint), else in floating point
        to ``rtol`` relative (for a family of systems, or another mode of a switching
        network, that must share this reduction)."""
        if self.dimension == 0:
            return True
        if self.exact and self.consensus is not None and all(
                isinstance(M, np.ndarray) and M.dtype == object for M in mats):
            from ..kernel import fmpq_of, in_span
            Cq, Nq = fmpq_of(self.consensus), fmpq_of(self.left)
            for M in mats:
                Mq = _rational_matrix(M)
                if not (in_span(Mq * Cq, Cq) and in_span(Mq.transpose() * Nq, Nq)):
                    return False
            return True
        C, U, Y = self.consensus_basis, self.disagreement_basis, self.coordinates
        Yc = np.linalg.pinv(np.hstack([C, U]))[:C.shape[1]] if self.oblique else C.T
        for M in mats:
            M = np.asarray(M, dtype=float)
            tol = rtol * max(1.0, np.linalg.norm(M, 2))
            if np.linalg.norm(Y @ M @ C, 2) > tol or np.linalg.norm(Yc @ M @ U, 2) > tol:
                return False
        return True

    # ------------------------------------------------------------------ the maps
    def apply(self, A, Bs, Fs=()):
        """The disagreement dynamics' float matrices (Y A U, [Y B_k U], [Y F_m]), exact
        when the system `decouples` (``ValueError`` otherwise)."""
        if not self.decouples:
            raise ValueError("the disagreement subspace is not invariant under A and every "
                             "B_k: the reduced system would be wrong; analyse the full system")
        U, Y = self.disagreement_basis, self.coordinates
        return Y @ A @ U, [Y @ B @ U for B in Bs], [Y @ F for F in Fs]

    def invert(self, y, a=None) -> np.ndarray:
        """The state x = U y + C a from disagreement coordinates y (shape (N - c,) or
        (N - c, T)) and consensus coordinates a (zero when None)."""
        y = np.asarray(y, dtype=float)
        x = self.disagreement_basis @ y
        if a is not None:
            x = x + self.consensus_basis @ np.asarray(a, dtype=float)
        return x

    @cached_property
    def complement(self) -> np.ndarray | None:
        """An exact rational basis W (N x (N - c), Fractions) of the invariant complement of
        the consensus subspace: the orthogonal one ker C^T when span N = span C, else
        ker N^T; None when the system does not decouple or the reduction is not exact."""
        if not (self.exact and self.consensus is not None and self.decouples) or \
                self.dimension == 0:
            return None
        from ..kernel import fmpq_of, fractions_from_fmpq, in_span, rational_nullspace
        Cq, Nq = fmpq_of(self.consensus), fmpq_of(self.left)
        same = Nq.ncols() == Cq.ncols() and in_span(Nq, Cq)
        return fractions_from_fmpq(rational_nullspace((Cq if same else Nq).transpose()))

    def consensus_block(self, A, Bs):
        """The dynamics inside the consensus subspace, exactly: (C, A_C, [B_C,k]) with
        M C = C M_C for A and every B_k (exact Fractions), so that the consensus coordinates
        c of x = W y + C c obey c' = A_C c + sum_k B_C,k c(t - tau_k) on their own;
        A_C + sum B_C,k = 0 (zero is a root of the block for every delay)."""
        if not (self.exact and self.consensus is not None and self.consensus_invariant):
            raise ValueError("no exact consensus block: the reduction is not exact or the "
                             "consensus subspace is not invariant")
        from ..kernel import fmpq_of, fractions_from_fmpq
        C = fmpq_of(self.consensus)
        G = C.transpose() * C
        out = []
        for M in [A, *Bs]:
            Mq = _rational_matrix(M)
            R = G.solve(C.transpose() * Mq * C)
            if Mq * C != C * R:
                raise ValueError("the consensus subspace is not invariant")
            out.append(fractions_from_fmpq(R))
        return self.consensus, out[0], out[1:]

