import numpy as np
import pytest

from delaystab import Delay, LinearDDE, SpecError, derive

from conftest import EXAMPLES


def test_from_matrices_and_delays():
    dde = LinearDDE.from_matrices([[-2, 0], [0, -0.9]], [([[-1, 0], [-1, -1]], 1.0)])
    assert dde.n_states == 2 and dde.taus == (1.0,)
    assert not dde.has_consensus_mode and dde.decouples
    assert dde.scaled(2.0).taus == (2.0,)
    assert dde.with_delays([3.0]).taus == (3.0,)
    with pytest.raises(SpecError):
        dde.with_delays([1.0, 2.0])


def test_arrays_are_read_only():
    dde = LinearDDE.from_matrices([[-1.0]], [([[0.5]], 1.0)])
    with pytest.raises(ValueError):
        dde.A[0, 0] = 3.0


@pytest.mark.parametrize("A, delays, message", [
    ([[1, 2]], [], "A must be square"),
    ([[np.nan]], [], "NaN"),
    ([[1.0]], [([[1.0, 0.0]], 1.0)], "expected shape"),
    ([[1.0]], [([[1.0]], -1.0)], "cannot be negative"),
    ([[1.0]], [([[1.0]], float("inf"))], "finite"),
    ([["a"]], [], "matrix of real numbers"),
])
def test_bad_matrices(A, delays, message):
    with pytest.raises(SpecError, match=message):
        LinearDDE.from_matrices(A, delays)


def test_numeric_kernel_of_a_raw_consensus_system():
    L = np.array([[1, -1, 0], [-1, 2, -1], [0, -1, 1]], dtype=float)
    dde = LinearDDE.from_matrices(np.zeros((3, 3)), [(-L, 0.3)])
    assert dde.consensus_dimension == 1
    assert np.allclose(np.abs(dde.consensus_basis[:, 0]), 1 / np.sqrt(3))
    assert dde.decouples and dde.reduced().n_states == 2


def _consensus_block(dde, s):
    C = dde.consensus_basis
    D = s * np.eye(C.shape[1]) - C.T @ dde.A @ C
    for t in dde.terms:
        D = D - C.T @ t.B @ C * np.exp(-s * t.tau)
    return D


@pytest.mark.parametrize("name", ["paper_three_arms.yaml", "self_delayed_ring.yaml"])
def test_reduced_system_carries_the_other_roots(name):
    """For a decoupled system det Delta(s) = det Delta_reduced(s) det Delta_consensus(s)."""
    dde = derive(EXAMPLES / name).numeric()
    red = dde.reduced()
    rng = np.random.default_rng(0)
    for s in rng.normal(size=4) + 1j * rng.normal(size=4):
        full = np.linalg.det(dde.characteristic_matrix(s))
        split = np.linalg.det(red.characteristic_matrix(s)) * np.linalg.det(_consensus_block(dde, s))
        assert np.isclose(full, split, rtol=1e-9)


def test_no_reduction_when_not_invariant():
    dde = derive(EXAMPLES / "cross_coupled_star.yaml").numeric()
    assert dde.has_consensus_mode and not dde.decouples
    with pytest.raises(SpecError, match="not invariant"):
        dde.reduced()


def test_characteristic_matrix():
    dde = LinearDDE.from_matrices([[0.0]], [([[-1.0]], np.pi / 2)])
    # x' = -x(t - pi/2) has the roots +-i
    assert abs(dde.characteristic_matrix(1j)[0, 0]) < 1e-15


def test_json_is_plain_data():
    import json
    data = derive(EXAMPLES / "time_varying_line.yaml").numeric().to_json()
    text = json.dumps(data)
    assert '"time_varying": {"min": 0.0, "max": 0.5, "rate": 0.2}' in text
    assert data["consensus_dimension"] == 2


def test_delay_object():
    d = Delay(0.5, 0.1, None, varying=True).numeric()
    assert d.label() == "tau(t) in [0.1, 0.5], unknown rate"
    assert Delay(0.0).is_zero and not Delay(0.3).is_zero
