"""Rational blocks for the crossing-set proof (`delaystab.lmi.rational_blocks`) and, where
there are none, the proof that no split exists: a system beyond the kernel's block budget is
refused with that reason in one line."""

from fractions import Fraction

import numpy as np

import delaystab
from delaystab.lmi.crossing_set import prove
from delaystab.lmi.rational_blocks import indecomposable, rational_blocks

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
