"""The ring whose consensus block touches the imaginary axis (shared by test_crossings,
test_block_exact and test_exact): the system, and the answer every analysis must give."""

import numpy as np
import pytest

from delaystab import LinearDDE


def touching_ring(p, seed=None):
    """A ring of p agents x'' = -x - x' + x'(t - tau) coupled without delay through the ring
    Laplacian L: A = I (x) [[0, 1], [-1, -1]] - L (x) [[0, 0], [0.5, 0.3]],
    B = I (x) [[0, 0], [0, 1]], delay 0.5 s. Its block of the Laplacian eigenvalue 0 is
    s^2 + s + 1 - s e^{-s tau}, zero at s = j iff e^{-j tau} = 1: the roots +-j are on the
    axis at tau = 0, 2 pi, 4 pi, ... with zero first-order tendency and return (a
    tangency); the other blocks stay off the axis. With ``seed``, conjugated by a random
    orthogonal matrix, so that every entry carries rounding."""
    L = 2 * np.eye(p) - np.roll(np.eye(p), 1, 0) - np.roll(np.eye(p), -1, 0)
    A = np.kron(np.eye(p), [[0.0, 1.0], [-1.0, -1.0]]) - np.kron(L, [[0.0, 0.0], [0.5, 0.3]])
    B = np.kron(np.eye(p), [[0.0, 0.0], [0.0, 1.0]])
    if seed is not None:
        Q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((2 * p, 2 * p)))
        A, B = Q @ A @ Q.T, Q @ B @ Q.T
    return LinearDDE.from_matrices(A, [(B, 0.5)])


def assert_touching_ring(st_):
    """The ring's answer: not asymptotically stable at tau = 0, 2 pi, 4 pi (touches, the one
    at 0 exactly 0), stable on (0, 2 pi) and (2 pi, 4 pi), margin 2 pi."""
    two_pi = 2 * np.pi
    assert st_.touches_tau[0] == 0.0 and st_.crossings[0].scale == 0.0
    assert st_.touches_tau == pytest.approx([0.0, two_pi, 2 * two_pi], abs=1e-12)
    assert all(c.direction == 0 and c.omega == pytest.approx(1.0, abs=1e-12)
               for c in st_.crossings)
    lo_hi = st_.intervals_tau()
    assert lo_hi[0] == pytest.approx([0.0, two_pi], abs=1e-12)
    assert lo_hi[1] == pytest.approx([two_pi, 2 * two_pi], abs=1e-12)
    assert st_.delay_margin == pytest.approx(two_pi, abs=1e-12)
    assert st_.delay_independent is False and not st_.stable_at_zero and st_.on_axis_at_zero
    assert st_.consistent
