"""Positive definiteness of a symmetric interval matrix (`delaystab.model.interval_matrix`)
against the brute force: W is affine in the entries, the positive definite matrices are a
convex cone, so the box is positive definite iff every corner of its entries is (2^m
corners, m the uncertain entries i <= j); the module decides it with 2^(n - c) sign
vertices (Rohn 1994) after a norm bound."""

import itertools
import random
from fractions import Fraction as F

from delaystab.model.interval_matrix import (count_matrices, is_positive_definite,
                                             positive_definite_box)


def corners(centre, radius):
    n = len(centre)
    free = [(i, j) for i in range(n) for j in range(i, n) if radius[i][j]]
    for signs in itertools.product((-1, 1), repeat=len(free)):
        W = [list(row) for row in centre]
        for (i, j), s in zip(free, signs):
            W[i][j] = W[j][i] = centre[i][j] + s * radius[i][j]
        yield W


def random_box(rng, n):
    B = [[F(rng.randint(-4, 4), 4) for _ in range(n)] for _ in range(n)]
    centre = [[sum(B[k][i] * B[k][j] for k in range(n)) + (F(1, 4) if i == j else 0)
               for j in range(n)] for i in range(n)]
    radius = [[F(0)] * n for _ in range(n)]
    for i in range(n):
        for j in range(i, n):
            if rng.random() < 0.5:
                radius[i][j] = radius[j][i] = F(rng.randint(0, 6), 4)
    return centre, radius


def test_the_decision_is_the_brute_force_on_random_boxes():
    rng = random.Random(3)
    seen = set()
    for _ in range(300):
        centre, radius = random_box(rng, rng.randint(1, 4))
        truth = all(is_positive_definite(W) for W in corners(centre, radius))
        ok, witness = positive_definite_box(centre, radius)
        assert ok is truth
        if not ok:          # the witness is a matrix of the box that is not PD
            assert not is_positive_definite(witness)
            assert all(abs(witness[i][j] - centre[i][j]) <= radius[i][j]
                       for i in range(len(centre)) for j in range(len(centre)))
        seen.add(truth)
    assert seen == {True, False}


def test_the_sign_vertices_are_counted_by_the_components_of_the_radius():
    z = F(0)
    diagonal = [[F(1), z, z], [z, F(1), z], [z, z, F(1)]]
    assert count_matrices(diagonal) == 1
    path = [[z, F(1), z], [F(1), z, F(1)], [z, F(1), z]]
    assert count_matrices(path) == 4
    pair = [[z, F(1), z], [F(1), z, z], [z, z, F(1)]]
    assert count_matrices(pair) == 2


def test_the_norm_bound_alone_would_refuse_a_positive_definite_box():
    """(2, c; c, 1), c in [-1.4, 1.4]: lambda_min(centre) = 1 < ||Delta|| = 1.4, yet every
    point is PD (det >= 2 - 1.96): the exact test decides it."""
    centre = [[F(2), F(0)], [F(0), F(1)]]
    assert positive_definite_box(centre, [[F(0), F(7, 5)], [F(7, 5), F(0)]]) == (True, None)
    ok, W = positive_definite_box(centre, [[F(0), F(3, 2)], [F(3, 2), F(0)]])
    assert ok is False and not is_positive_definite(W)
