"""Certificates found block by block and proven for the whole system.

When the system decomposes (`delaystab.model.decomposition.decompose`: a real orthogonal Q with
Q^T A Q and every Q^T B_k Q block-diagonal, equal blocks rotated to equal matrices), every
criterion's programme decouples too: its constant matrices are built from selectors
(e_i (x) I_n), A and the B_k only, so in the basis I_m (x) Q each matrix inequality is the
direct sum of the blocks' inequalities. A block's decision matrices X_i (each acting on m
stacked copies of the block's state) give the whole system's

    X = sum_j (I_m (x) Q_j) X_i(j) (I_m (x) Q_j)^T        (Q_j: the columns of block j),

and then every block of the whole programme is the direct sum of the blocks' ones, up to
the rounding of Q (for the disagreement dynamics of a consensus mode, Q is orthogonal in the
coordinates of an orthonormal basis of the disagreement subspace, and the rebuilt matrices
are a congruence of the direct sum: `_plan`). So each distinct block is solved at its own
size, the whole system's matrices are rebuilt, and the *whole* programme is proven by the
kernel, exactly as for a certificate found in one solve: the certificate format and
its checker do not change, and nothing about the decomposition has to be trusted (a wrong Q
only makes the proof fail).

`BlockCertifier` is a `search.Certifier` (``attempt``, ``prove``, ``solves``,
``float_program``), so every search of `delaystab.lmi.claims` runs on it unchanged; the
distinct blocks' programmes are one problem of many small cones (one margin for all,
`criterion.compile_problem` or `conic.compile_conic` of a list), solved once per attempt.
`certifier` chooses between the two; `structured` switches the block path off
(``delaystab certify --no-structure``).
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Mapping
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np

from ..kernel import check_blocks, evaluate_blocks, proof_ops
from .certificate import builder
from .ops import FloatOps
from .search import Attempt, Certifier
from .system import CertSystem

#: Systems with fewer states are certified in one piece (a decomposition gains nothing).
MIN_STATES = 4

_STRUCTURE = contextvars.ContextVar("delaystab_structure", default=True)
#: id(A) -> (A, plan) of the systems planned last (A kept: its id is not reused meanwhile)
_PLANS: dict = {}
#: how many plans are kept
PLANS_KEPT = 8
#: ids of (A, B_k..., original) -> (those, (A_u, [B_u,k], S)) of `orthogonal_coordinates`
_COORDINATES: dict = {}


@contextlib.contextmanager
def structured(on: bool):
    """Within this context, certifiers use the block path only if ``on``."""
    token = _STRUCTURE.set(bool(on))
    try:
        yield
    finally:
        _STRUCTURE.reset(token)


@dataclass(frozen=True)
class Plan:
    """The decomposition of a `CertSystem` as the certifier uses it: per distinct block its
    exact `CertSystem` (the float block matrices, exactly) and the columns Q_j of each copy."""

    blocks: tuple            # ((CertSystem, (Q_j, ...)), ...)
    residual: float


def plan_of(system: CertSystem) -> Plan | None:
    """The block plan of ``system`` (cached per matrix A; `_plan`), or None when it does not
    split, is small (< `MIN_STATES` states) or has no delay."""
    if system.n < MIN_STATES or not system.Bs:
        return None
    key = id(system.A)
    if key in _PLANS and _PLANS[key][0] is system.A:
        plan = _PLANS[key][1]
    else:
        plan = _plan(system)
        if len(_PLANS) >= PLANS_KEPT:
            _PLANS.pop(next(iter(_PLANS)))
        _PLANS[key] = (system.A, plan)
    if plan is None:
        return None
    if system.decay is not None:
        plan = Plan(tuple((replace(s, decay=system.decay), cols) for s, cols in plan.blocks),
                    plan.residual)
    return plan


def _plan(system: CertSystem) -> Plan | None:
    """Decompose the system in coordinates where the decomposition is orthogonal: for the
    disagreement dynamics y (x = W y, W rational, not orthonormal), u = S y with
    S = (W^T W)^(1/2) are the coordinates of an orthonormal basis W S^-1 of the same
    subspace, A_u = S A_W S^-1 (and the B_k alike). A block's columns Q_j of that basis give
    the block's coordinates z_j = Q_j^T S y, so the rebuilt matrices use T_j = S Q_j."""
    from ..exact_analysis.blocks import ZERO
    from ..model.decomposition import decompose
    A, Bs, S = orthogonal_coordinates(system)
    d = decompose(A, Bs)
    if len(d.blocks) == 1:
        return None
    scale = np.linalg.norm(A, 2) + sum(np.linalg.norm(B, 2) for B in Bs)

    def exact(M):
        M = np.array(M, dtype=float)
        M[np.abs(M) < ZERO * scale] = 0.0
        return np.array([[Fraction(v) for v in row] for row in M], dtype=object).reshape(M.shape)
    out = []
    for i, b in enumerate(d.distinct()):
        s = CertSystem(f"{system.name} block {i + 1}", exact(b.A), tuple(exact(B) for B in b.Bs),
                       system.delays, "none", b.size, 0, system.time_varying)
        cols = tuple(d.blocks[j].columns for j in b.copies)
        out.append((s, cols if S is None else tuple(S @ Q for Q in cols)))
    return Plan(tuple(out), float(d.residual))


def orthogonal_coordinates(system: CertSystem):
    """(A, [B_k], S): the system's float matrices in coordinates u = S y of an orthonormal
    basis (S = (W^T W)^(1/2) for the disagreement dynamics y of x = W y, else None and the
    matrices themselves): similar to the system, so the same roots and stability set, and
    a decomposition there is orthogonal (`_plan`). Computed once per system (cached by its
    matrix A, as the plans are: at 1,000 states the eigendecomposition of W^T W and the
    conversion of W take seconds, and the table's exact analysis and block plan both ask),
    the arrays read-only."""
    inputs = (system.A, *system.Bs, system.original)     # kept: their ids are not reused
    key = tuple(id(x) for x in inputs)
    if key in _COORDINATES and all(a is b for a, b in zip(_COORDINATES[key][0], inputs)):
        return _COORDINATES[key][1]
    out = _orthogonal_coordinates(system)
    for M in (out[0], *out[1], out[2]):
        if M is not None:
            M.setflags(write=False)
    if len(_COORDINATES) >= PLANS_KEPT:
        _COORDINATES.pop(next(iter(_COORDINATES)))
    _COORDINATES[key] = (inputs, out)
    return out


def _orthogonal_coordinates(system: CertSystem):
    A, Bs = system.A_float, list(system.Bs_float)
    if system.reduction != "disagreement" or system.original is None:
        return np.array(A, dtype=float), [np.array(B, dtype=float) for B in Bs], None
    W = np.asarray(system.original["W"], dtype=object).astype(float)
    lam, U = np.linalg.eigh(W.T @ W)
    S = (U * np.sqrt(lam)) @ U.T
    S_inv = (U / np.sqrt(lam)) @ U.T
    return S @ A @ S_inv, [S @ B @ S_inv for B in Bs], S


def analysed(system: CertSystem):
    """The `LinearDDE` whose exact stability set the table compares certificates with: the
    system in `orthogonal_coordinates` (similar: the same set; it decomposes as finely as
    the certificates' blocks)."""
    from ..model.dde import LinearDDE
    A, Bs, _ = orthogonal_coordinates(system)
    return LinearDDE.from_matrices(A, list(zip(Bs, [float(c) for c in system.delays])))


def largest_block(system: CertSystem) -> CertSystem:
    """The system a programme's size is judged on: its largest distinct block when the
    block path applies, else the system itself."""
    plan = plan_of(system) if _STRUCTURE.get() else None
    return system if plan is None else max((s for s, _ in plan.blocks), key=lambda s: s.n)


def program_rows(system, method: str, order=None, l2: bool = False) -> int:
    """The rows of the largest matrix inequality of a criterion on ``system`` (what a
    solve's cost grows with): of its largest block when it is certified block by block
    (`delaystab.lmi.blocks`), of the whole system for an L2-gain programme (``l2``: the
    block path does not take it)."""
    params = {} if order is None else {"order": order}
    if l2:
        params["l2"] = True
    target = system if l2 else largest_block(system)
    return max(b.size for b in builder(method)(target, FloatOps(), **params).blocks)


def certifier(system, build, npoints: int, solver: str = "auto", params=None,
              objective: str = "margin", sparsity=None):
    """A `BlockCertifier` when ``system`` decomposes and the criterion's decision matrices
    all act on stacked copies of the state (and the objective is the margin), else a
    `search.Certifier`. ``sparsity`` (a pattern of the decision matrices in the system's own
    coordinates, `delaystab.lmi.sparsity`): always a `search.Certifier` with it."""
    params = params or {}
    if sparsity is not None:
        return Certifier(system, build, npoints, solver, params, objective=objective,
                         sparsity=sparsity)
    plan = plan_of(system) if _STRUCTURE.get() and objective == "margin" \
        and not params.get("l2") else None
    if plan is not None:
        # every decision matrix acts on the same number of stacked copies of the state in
        # the whole programme and in a block's (what `rebuild` assumes)
        whole = build(system, FloatOps(), **params)
        block, m = build(plan.blocks[0][0], FloatOps(), **params), plan.blocks[0][0].n
        sizes = {v.name: v.size for v in block.variables}
        if all(v.name in sizes and v.size * m == sizes[v.name] * system.n
               for v in whole.variables) and len(sizes) == len(whole.variables):
            return BlockCertifier(system, build, npoints, solver, params, plan=plan,
                                  whole=whole)
    return Certifier(system, build, npoints, solver, params, objective=objective)


def rebuild(values: list, plan: Plan, n: int) -> dict:
    """The whole system's decision matrices from the distinct blocks' (``values[i]`` for
    ``plan.blocks[i]``): X = sum_j (I_m (x) Q_j) X_i (I_m (x) Q_j)^T, computed as
    (I_m (x) T) X_b (I_m (x) T)^T with T = [Q_1 .. Q_J] and X_b the blocks' matrices placed
    on the diagonal of each of the m x m sub-blocks."""
    T = np.hstack([Q for _, copies in plan.blocks for Q in copies])
    out = {}
    for name in values[0]:
        m = np.asarray(values[0][name]).shape[0] // plan.blocks[0][0].n
        Xb = np.zeros((m, n, m, n))
        offset = 0
        for (s, copies), vals in zip(plan.blocks, values):
            X4 = np.asarray(vals[name], dtype=float).reshape(m, s.n, m, s.n)
            for _ in copies:
                sl = slice(offset, offset + s.n)
                Xb[:, sl, :, sl] = X4
                offset += s.n
        # (I_m (x) T) applied on both sides, one sub-block index at a time
        Y = np.einsum("pi,aibj->apbj", T, Xb, optimize=True)
        out[name] = np.einsum("apbj,qj->apbq", Y, T, optimize=True).reshape(m * n, m * n)
    return out


class Rebuilt(Mapping):
    """The whole system's decision matrices of the blocks' ``per_block`` (`rebuild`),
    computed on first access: a search proves many attempts block by block and uses the
    whole matrices of the few it keeps (at 1,000 states a rebuild costs about a second)."""

    def __init__(self, per_block: list, plan: Plan, n: int):
        self._args, self._values = (per_block, plan, n), None

    def _whole(self) -> dict:
        if self._values is None:
            self._values = rebuild(*self._args)
        return self._values

    def __getitem__(self, name):
        return self._whole()[name]

    def __iter__(self):
        return iter(self._args[0][0])

    def __len__(self):
        return len(self._args[0][0])

    @property
    def plan(self) -> Plan:
        return self._args[1]

    def transformed(self, change) -> tuple[dict, "Rebuilt"]:
        """(parts keyed (block, name), their `Rebuilt`) of ``change(values, block n)`` applied
        to each distinct block's matrices (an embedding into a higher order, say)."""
        per_block, plan, n = self._args
        new = [change(v, s.n) for v, (s, _) in zip(per_block, plan.blocks)]
        parts = {(i, name): v for i, values in enumerate(new) for name, v in values.items()}
        return parts, Rebuilt(new, plan, n)


@dataclass(eq=False)
class BlockCertifier(Certifier):
    """`search.Certifier` for a decomposed system: the distinct blocks' programmes compiled
    into one problem (one margin, `criterion.compile_problem` of a list: many small cones,
    one solve per attempt). An attempt is proven block by block (each distinct block's
    programme by the kernel, at the block's size: cheap) and is *provisional*: the whole
    system's matrices are rebuilt from the blocks' (`rebuild`), and `confirm` proves them
    on the whole system's programme, once for the certificate a search settles on instead
    of once per attempt (at 1,000 states that proof costs seconds, the blocks' milliseconds).
    """

    plan: Plan | None = None
    #: the whole system's float programme when the caller built it already
    whole: object = None

    def __post_init__(self):
        self.plan = self.plan or plan_of(self.system)
        self.block_programs = [self.builder(s, FloatOps(), **self.params)
                               for s, _ in self.plan.blocks]
        self._float, self._proof, self._block_proofs = self.whole, None, None
        self._parts = None
        self._setup(self.block_programs)

    @property
    def float_program(self):
        """The whole system's float programme (`covering.validity` reads it)."""
        if self._float is None:
            self._float = self.builder(self.system, FloatOps(), **self.params)
        return self._float

    def _solve(self, points, solver, t0) -> Attempt:
        self._parts = None
        a = super()._solve(points, solver, t0)
        if a.verified and self._parts is not None:
            a = replace(a, provisional=True, parts=self._parts)
        return a

    def prove(self, attempt: Attempt, points) -> Attempt:
        """``attempt`` proven at other factors: block by block when it has the blocks'
        matrices (provisional, like an attempt), else on the whole programme."""
        if attempt.parts is None:
            return super().prove(attempt, points)
        points = tuple(Fraction(p) for p in points)
        failed = self._prove_blocks(attempt.parts, points)
        return replace(attempt, points=points, verified=not failed, failed=failed,
                       values=attempt.values if not failed else None, seconds=0.0,
                       provisional=not failed, parts=attempt.parts if not failed else None)

    def confirm(self, attempt: Attempt | None) -> Attempt | None:
        """A provisional ``attempt`` proven on the whole system's programme (the attempt,
        no longer provisional, or a failed one naming the blocks that failed)."""
        if attempt is None or not attempt.provisional:
            return attempt
        failed = self._prove_whole(attempt.values, attempt.points)
        if failed:
            return replace(attempt, verified=False, failed=failed, values=None,
                           provisional=False, parts=None)
        return replace(attempt, provisional=False, parts=None)

    def _prove(self, values, points):
        """The blocks' solution (keys (block, name)) proven block by block and rebuilt
        (kept for `_solve` as the attempt's parts), or whole-system matrices proven on the
        whole programme: (values, failed blocks)."""
        if values and isinstance(next(iter(values)), tuple):
            per_block = [{} for _ in self.plan.blocks]
            for (i, name), v in values.items():
                per_block[i][name] = v
            failed = self._prove_blocks(values, points)
            if failed:
                return values, failed
            self._parts = values
            return Rebuilt(per_block, self.plan, self.system.n), ()
        return values, self._prove_whole(values, points)

    def _prove_blocks(self, parts, points) -> tuple:
        """The failed blocks when each distinct block's programme is proven with its own
        matrices ``parts`` (keys (block, name))."""
        if self._block_proofs is None:
            self._block_proofs = [proof_ops(self.builder, s, **self.params)
                                  for s, _ in self.plan.blocks]
        failed = []
        for i, (program, ops) in enumerate(self._block_proofs):
            values = {name: v for (j, name), v in parts.items() if j == i}
            failed += [f"block {i + 1}: {name}" for name, ok in _checked(program, values, points, ops)
                       if not ok]
        return tuple(failed)

    def _prove_whole(self, values, points) -> tuple:
        """The failed blocks of the whole system's programme at ``values``."""
        if self._proof is None:
            self._proof = proof_ops(self.builder, self.system, **self.params)
        program, ops = self._proof
        return tuple(name for name, ok in _checked(program, values, points, ops) if not ok)


def _checked(program, values, points, ops):
    """[(block name, proven)] of ``program`` at ``values``; an overflow in float intervals is
    a failed proof."""
    try:
        return check_blocks(evaluate_blocks(program, values, points, ops), ops)
    except (ArithmeticError, ValueError) as err:
        return [(f"the proof could not be evaluated ({err})", False)]
