"""`delaystab.lmi.conic`: the margin problem handed to Clarabel directly gives what
`criterion.compile_problem` + cvxpy + Clarabel give (the margin, its sign, and matrices the
kernel's ball-arithmetic proof accepts whenever cvxpy's are accepted), on real programmes
(Bessel–Legendre orders 0-3, delay-independent, coupled commensurate delays, a time-varying
one with a full variable) at one and two factors inside and beyond the criteria's limits,
and on a list of two programmes sharing one margin. Clarabel's svec convention is checked
on its own."""

import warnings
from fractions import Fraction as F

import cvxpy as cp
import numpy as np
import pytest
import scipy.sparse as sp
import clarabel

from delaystab.kernel import bessel_legendre, delay_independent, multiple_delay, time_varying
from delaystab.kernel.program import check_blocks, evaluate_blocks, role_points
from delaystab.lmi.conic import compile_conic, smat, svec
from delaystab.lmi.criterion import compile_problem
from delaystab.lmi.ops import BallOps, FloatOps
from delaystab.lmi.search import SOLVER_OPTIONS
from delaystab.lmi.system import CertSystem

OPTS = SOLVER_OPTIONS["clarabel"]
RTOL, ATOL = 1e-7, 1e-9
SOLVED = ("optimal", "optimal_inaccurate")


def fr(M):
    return np.array([[F(str(v)) for v in row] for row in M], dtype=object)   # decimals exactly


def system(name, A, Bs, delays):
    return CertSystem(name, fr(A), tuple(fr(B) for B in Bs), tuple(F(d) for d in delays))


#: x' = -x(t - tau): stable for tau < pi/2 (BL orders 0-3 reach 1.41421, 1.56745, 1.57076,
#: 1.57079)
PURE = system("pure delay", [[0]], [[[-1]]], [1])
#: Gu, Kharitonov & Chen p. 192: stable for tau < 6.17258 (Jensen 4.47, BL-2 6.1689)
GU192 = system("gu p192", [[-2, 0], [0, -0.9]], [[[-1, 0], [-1, -1]]], [1])
#: delay-independently stable
DI2 = system("delay independent 2", [[-2, 0], [1, -3]], [[[-1, 0], [-0.8, -1]]], [1])
#: two commensurate delays 1, 2 (tests/lmi/test_multiple_delay.py's scalar(-2, 1, -2)):
#: stable for factors below 4.71239
TWO = system("two delays", [[-2]], [[[1]], [[-2]]], [1, 2])


def bl(order):
    return lambda s, ops: bessel_legendre.program(s, ops, order)


def di(s, ops):
    return delay_independent.program(s, ops)


def md(order):
    return lambda s, ops: multiple_delay.program(s, ops, order)


def tv(s, ops):
    return time_varying.program(s, ops, "wirtinger", "whole", rate=F(1, 10))


def cvxpy_solve(program, points):
    c = compile_problem(program, len(points))
    c.set_points(points)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        c.problem.solve(solver="CLARABEL", **OPTS)
    t = c.margin.value
    values = None if t is None else {k: v.value for k, v in c.variables.items()}
    return c.problem.status, (None if t is None else float(t)), values


def conic_solve(program, points):
    c = compile_conic(program, len(points))
    c.set_points(points)
    status = c.solve(**OPTS)
    return status, c.margin, c.values


def proven(ball_program, values, points):
    return all(ok for _, ok in check_blocks(evaluate_blocks(ball_program, values, points)))


def close(a, b):
    return abs(a - b) <= max(ATOL, RTOL * max(abs(a), abs(b)))


CASES = [
    # (system, builder, factor sets): inside and beyond the criterion's limit
    (PURE, bl(0), [[1], [F(7, 5)], [F(3, 2)], [2], [F(1, 2), 1], [1, F(3, 2)]]),
    (PURE, bl(1), [[1], [F(3, 2)], [F(8, 5)], [F(1, 2), F(3, 2)], [1, 2]]),
    (PURE, bl(2), [[F(3, 2)], [F(157, 100)], [F(8, 5)], [1, F(157, 100)], [1, F(8, 5)]]),
    (PURE, bl(3), [[F(3, 2)], [F(157, 100)], [2], [F(1, 2), F(157, 100)]]),
    (GU192, bl(0), [[3], [F(9, 2)], [7], [1, 4]]),
    (GU192, bl(1), [[5], [F(13, 2)], [2, 5]]),
    (GU192, bl(2), [[6], [F(13, 2)], [3, 6], [3, 7]]),
    (GU192, bl(3), [[6], [7]]),
    (DI2, di, [[1], [1, 5]]),
    (GU192, di, [[1]]),
    (TWO, md(1), [[F(1, 2)], [2], [6], [F(1, 4), F(1, 2)], [2, 6]]),
    (TWO, md(2), [[F(1, 2)], [3], [4], [6], [F(1, 4), 1], [1, 6]]),
    (GU192, tv, [[2], [5], [1, 2]]),
]


@pytest.mark.parametrize("sys_, make, point_sets", CASES,
                         ids=[f"{c[0].name}-{i}" for i, c in enumerate(CASES)])
def test_same_margin_sign_and_proof_as_cvxpy(sys_, make, point_sets):
    fprog, bprog = make(sys_, FloatOps()), make(sys_, BallOps())
    for points in point_sets:
        points = [F(p) for p in points]
        s1, t1, v1 = cvxpy_solve(fprog, points)
        s2, t2, v2 = conic_solve(fprog, points)
        assert s1 in SOLVED and s2 in SOLVED, (points, s1, s2)
        assert close(t1, t2), (points, t1, t2)
        if abs(t1) > ATOL:
            assert np.sign(t1) == np.sign(t2), (points, t1, t2)
        assert set(v2) == set(v1)
        for name, X in v2.items():
            var = next(v for v in fprog.variables if v.name == name)
            if var.symmetric:
                assert np.array_equal(X, X.T)
        if t1 < 0 and proven(bprog, v1, points):
            assert proven(bprog, v2, points), (points, t1, t2)


def test_limits_of_the_pure_delay():
    """At a factor just inside a criterion's limit (margins 1e-4..1e-6) both paths prove,
    just beyond neither does."""
    for order, inside, beyond in [(0, F(1414, 1000), F(1415, 1000)),
                                  (1, F(15674, 10000), F(15675, 10000)),
                                  (2, F(15707, 10000), F(15708, 10000))]:
        fprog, bprog = bl(order)(PURE, FloatOps()), bl(order)(PURE, BallOps())
        for r, ok in ((inside, True), (beyond, False)):
            _, t1, v1 = cvxpy_solve(fprog, [r])
            _, t2, v2 = conic_solve(fprog, [r])
            assert close(t1, t2), (order, r, t1, t2)
            assert (t1 < 0 and proven(bprog, v1, [r])) == ok
            assert (t2 < 0 and proven(bprog, v2, [r])) == ok


def cvxpy_list(programs, points):
    """The cvxpy reference of a list of programmes: compile_problem's margin problem with
    one t and one trace normalisation over all programmes (variables keyed (k, name))."""
    X = {(k, v.name): cp.Variable((v.size, v.size), symmetric=v.symmetric)
         for k, p in enumerate(programs) for v in p.variables}
    t = cp.Variable()
    cons, traces = [], 0
    coeff = [{0: 1.0, 1: float(r), 2: float(r) ** 2, -1: 1 / float(r)} for r in points]
    for k, p in enumerate(programs):
        for b in p.blocks:
            for i in role_points(b.role, len(points)):
                M = 0
                for term in b.terms:
                    c = coeff[i][term.power]
                    if term.var is None:
                        M = M + c * term.left
                    else:
                        T = term.left.T @ X[k, term.var] @ term.right
                        M = M + c * (T + T.T if term.sym else T)
                M = 0.5 * (M + M.T)
                if b.sense == "neg":
                    cons.append(M << t * np.eye(b.size))
                else:
                    cons.append(M >> -t * np.eye(b.size))
                    traces = traces + cp.trace(M)
    cons.append(traces == 1)
    prob = cp.Problem(cp.Minimize(t), cons)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        prob.solve(solver="CLARABEL", **OPTS)
    return prob.status, float(t.value), {k: v.value for k, v in X.items()}


@pytest.mark.parametrize("points", [[F(1)], [F(3, 2)], [F(1, 2), F(5, 4)]])
def test_list_of_two_programmes(points):
    """One margin for two programmes (the pure delay at BL 1, gu p192 at BL 0): the larger
    of the two margins' worth, values keyed (index, name), each programme's part proven."""
    makes = [(PURE, bl(1)), (GU192, bl(0))]
    fprogs = [m(s, FloatOps()) for s, m in makes]
    bprogs = [m(s, BallOps()) for s, m in makes]
    s1, t1, v1 = cvxpy_list(fprogs, points)
    c = compile_conic(fprogs, len(points))
    c.set_points(points)
    s2 = c.solve(**OPTS)
    t2, v2 = c.margin, c.values
    assert s1 in SOLVED and s2 in SOLVED
    assert close(t1, t2), (t1, t2)
    assert set(v2) == set(v1)
    # the shared margin is the worse of the two (homogeneous problems): at least each one's
    singles = [conic_solve(p, points)[1] for p in fprogs]
    assert t2 >= max(singles) - ATOL
    for k, bprog in enumerate(bprogs):
        mine = {name: X for (j, name), X in v2.items() if j == k}
        theirs = {name: X for (j, name), X in v1.items() if j == k}
        if t1 < 0 and proven(bprog, theirs, points):
            assert proven(bprog, mine, points)


def test_gain_objective_is_left_to_cvxpy():
    """The direct form states the margin problem only: it takes no objective."""
    with pytest.raises(TypeError):
        compile_conic(bl(0)(PURE, FloatOps()), 1, objective="gain")


def test_set_points_reuses_the_compiled_problem():
    """One compile, many factors: each solve equals a fresh compile's."""
    fprog = bl(2)(GU192, FloatOps())
    c = compile_conic(fprog, 1)
    for r in (F(2), F(6), F(1, 2), F(7)):
        c.set_points([r])
        c.solve(**OPTS)
        fresh = conic_solve(fprog, [r])[1]
        assert c.margin == pytest.approx(fresh, abs=1e-12)
        assert close(c.margin, cvxpy_solve(fprog, [r])[1])


@pytest.mark.parametrize("n", [1, 2, 4])
def test_clarabel_svec_convention(n):
    """Clarabel's PSD triangle cone reads the upper triangle by columns with off-diagonals
    times sqrt(2): max x s.t. M - x I in the cone is lambda_min(M) with that svec, and not
    with the lower triangle by columns or without the sqrt(2)."""
    rng = np.random.default_rng(n)
    X = rng.normal(size=(n, n))
    M = X + X.T
    assert np.allclose(smat(svec(M), n), M)

    def lam(vec):
        s = clarabel.DefaultSettings()
        s.verbose = False
        sol = clarabel.DefaultSolver(sp.csc_matrix((1, 1)), np.array([-1.0]),
                                     sp.csc_matrix(vec(np.eye(n)).reshape(-1, 1)), vec(M),
                                     [clarabel.PSDTriangleConeT(n)], s).solve()
        return sol.x[0] if str(sol.status) == "Solved" else None

    assert lam(svec) == pytest.approx(np.linalg.eigvalsh(M)[0], abs=1e-7)
    if n > 2:
        def lower_by_columns(A):
            i, j = np.tril_indices(n)
            order = np.lexsort((i, j))
            i, j = i[order], j[order]
            return A[i, j] * np.where(i == j, 1.0, np.sqrt(2))
        assert lam(lower_by_columns) != pytest.approx(np.linalg.eigvalsh(M)[0], abs=1e-4)
    if n > 1:
        def unscaled(A):
            i, j = np.triu_indices(n)
            order = np.lexsort((i, j))
            return A[i[order], j[order]]
        assert lam(unscaled) != pytest.approx(np.linalg.eigvalsh(M)[0], abs=1e-4)
