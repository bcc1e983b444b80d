"""Rational blocks for the crossing-set proof (`delaystab.lmi.rational_blocks`) and, where
there are none, the proof that no split exists: a system beyond the kernel's block budget is
refused with that reason in one line."""

from fractions import Fraction

import numpy as np

import delaystab
from delaystab.lmi.crossing_set import prove
from delaystab.lmi.rational_blocks import indecomposable, largest_block_at_least, rational_blocks

from conftest import ROOT


def _fractions(M):
    return np.array([[Fraction(v) for v in row] for row in M], dtype=object)


def test_a_pinned_ring_without_symmetry_is_proven_indecomposable():
    """A = -(pin on agent 1) (x) I, B = -(a Laplacian with a different full weight on every
    edge): only the multiples of I commute with both."""
    rng = np.random.default_rng(4)
    n, d = 4, 2
    L = np.zeros((n * d, n * d))
    for i in range(n):
        j = (i + 1) % n
        W = np.round(rng.normal(size=(d, d)), 1)
        W = W @ W.T + np.eye(d)
        for a, b in ((i, i), (j, j)):
            L[a * d:(a + 1) * d, b * d:(b + 1) * d] += W
        for a, b in ((i, j), (j, i)):
            L[a * d:(a + 1) * d, b * d:(b + 1) * d] -= W
    A = np.zeros((n * d, n * d))
    A[:d, :d] = -np.eye(d)
    A, B = _fractions(A), _fractions(np.round(-L, 6))
    assert indecomposable(A, [B]) is True
    assert rational_blocks(A, [B]) is None


def test_a_block_diagonal_system_is_not_indecomposable():
    A = np.diag([Fraction(-1), Fraction(-1), Fraction(-2)]).astype(object)
    B = np.array([[0, 1, 0], [1, 0, 0], [0, 0, Fraction(1, 2)]], dtype=object) * Fraction(1)
    assert indecomposable(A, [B]) is False
    # the same system with a scalar A splits by B's eigenspaces
    A = np.diag([Fraction(-1)] * 3).astype(object)
    assert indecomposable(A, [B]) is False


def test_the_thirty_state_pinned_ring_is_refused_for_one_reason():
    p = prove(delaystab.derive(ROOT / "benchmarks" / "data" / "pinned_ring_30.yaml"))
    assert not p.proven
    assert p.reason == ("not applicable: 30 states in one block, beyond the kernel's budget of "
                        "24 states per block: no exact split exists (only the multiples of I "
                        "commute with A and every B_k, computed exactly)"), p.reason


def _cycle_laplacian(n):
    L = 2 * np.eye(n)
    for i in range(n):
        L[i, (i + 1) % n] = L[(i + 1) % n, i] = -1
    return _fractions(L)


def test_the_lower_bound_never_exceeds_a_split_that_exists():
    """Random rational blocks of sizes 2, 3 and 5 mixed by a rational change of basis: every
    split has the 5-block's 5 states at most, so the bound is at most 5 (and at least the
    degree a prime shows); mixing does not hide the split (the bound is not n)."""
    rng = np.random.default_rng(7)
    sizes = (2, 3, 5)
    n = sum(sizes)
    for _ in range(3):
        A, B = np.zeros((n, n)), np.zeros((n, n))
        k = 0
        for s in sizes:
            A[k:k + s, k:k + s] = rng.integers(-3, 4, (s, s))
            B[k:k + s, k:k + s] = rng.integers(-3, 4, (s, s))
            k += s
        T = _fractions(np.eye(n) + np.triu(rng.integers(-2, 3, (n, n)), 1))
        Ti = _fractions(np.linalg.inv(T.astype(float)).round())   # unit triangular: exact
        assert all(v == (1 if i == j else 0) for (i, j), v in np.ndenumerate(T.dot(Ti)))
        Am, Bm = T.dot(_fractions(A)).dot(Ti), T.dot(_fractions(B)).dot(Ti)
        assert 1 <= largest_block_at_least(Am, [Bm]) <= 5


def test_a_prime_cycle_has_no_split_within_the_kernels_budget():
    """The Laplacian of the cycle of 59 agents: its eigenvalues 2 - 2 cos(2 pi k / 59) other
    than 0 are conjugate algebraic numbers of degree 29, so every rational split has a block
    of 29 states; the bound sees more than the kernel's 24 and at most the 29."""
    from delaystab.kernel import MAX_STATES
    L = _cycle_laplacian(59)
    d = largest_block_at_least(np.zeros((59, 59), dtype=object) * Fraction(0), [-L])
    assert MAX_STATES < d <= 29


def test_the_crossing_row_refuses_a_large_cycle_at_once():
    """A self-delayed ring of 59 one-DOF agents (58 disagreement states): the crossing-set
    row says, from the bound, that no split fits the kernel, without the exact search."""
    import time
    from delaystab.lmi.crossing_rows import crossing_row
    from delaystab.lmi.system import cert_system
    from delaystab.exact_analysis.analysis import stability_set
    from delaystab.lmi.blocks import analysed
    agents = [f"A{i}" for i in range(59)]
    edges = "\n".join(f"    - {{between: [{agents[i]}, {agents[(i + 1) % 59]}], weight: 1.0}}"
                      for i in range(59))
    text = (f"name: ring\ndof: 1\nagents: [{', '.join(agents)}]\ncoupling:\n"
            f"  scheme: self-delayed\n  edges:\n{edges}\ndelay:\n  tau: 0.05\n\n"
            "robot:\n  model: planar-rods\n  links: [{mass: 1.0, length: 0.3}]\n"
            "controller: {lambda: 3.0, K: 8.0, boundary_layer: 0.02}\n"
            "reference:\n  q_d: [\"0.4*sin(0.5*t)\"]\n")
    dde = delaystab.derive(delaystab.loads(text))
    system = cert_system(dde)
    exact = stability_set(analysed(system), check=False)
    t0 = time.perf_counter()
    row = crossing_row(dde, system, exact)
    assert row.certificate is None
    assert row.note.startswith("not applicable: every split of the 58 states into rational "
                               "blocks has a block of at least")
    assert time.perf_counter() - t0 < 5
