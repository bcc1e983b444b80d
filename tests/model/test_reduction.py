"""The consensus reduction: one object, decided once (exactly for a derived network) and
carried by the numeric system, the certificate's system and the design family."""

from fractions import Fraction

import numpy as np
import pytest

from conftest import EXAMPLES
from delaystab.model.dde import LinearDDE
from delaystab.model.reduction import ConsensusReduction
from delaystab.symbolic.error_dde import derive

NETWORKS = ["paper_three_arms.yaml", "directed_cycle.yaml", "one_way_star.yaml",
            "self_delayed_ring.yaml", "mixed_weights_pinned.yaml", "cross_coupled_star.yaml"]


@pytest.mark.parametrize("name", NETWORKS)
def test_the_derivation_decides_once_and_every_stage_carries_it(name):
    from delaystab.lmi.system import cert_system
    dde = derive(EXAMPLES / name)
    red = dde.reduction
    assert red.exact and red is dde.reduction                 # decided once (cached)
    num = dde.numeric()
    assert num.reduction is red                              # carried, not re-decided
    if red.dimension and red.decouples:
        assert cert_system(dde).consensus_reduction is red
    # the exact decision agrees with an independent numeric one on the same matrices
    again = ConsensusReduction.numerically(num.A, num.Bs)
    assert again.dimension == red.dimension
    assert (again.consensus_invariant, again.disagreement_invariant) == \
        (red.consensus_invariant, red.disagreement_invariant)


def _ring(n=4):
    """A cross-coupled-like ring: A = -2I, B = the adjacency (A + B = -L, kernel 1)."""
    Adj = np.zeros((n, n))
    for i in range(n):
        Adj[i, (i + 1) % n] = Adj[(i + 1) % n, i] = 1.0
    return -2.0 * np.eye(n), Adj


def test_apply_and_invert_are_the_disagreement_map():
    A, B = _ring()
    red = ConsensusReduction.exactly(A, [B])
    assert red.exact and red.dimension == 1 and red.decouples and not red.oblique
    Ar, (Br,), _ = red.apply(A, [B])
    # the reduced roots are the full system's minus the zero root, at s = 0 and as s -> inf
    full = np.sort(np.linalg.eigvals(A + B))
    reduced = np.sort(np.linalg.eigvals(Ar + Br))
    assert np.allclose(np.delete(full, np.argmin(abs(full))), reduced)
    y, a = np.array([0.3, -0.2, 0.5]), np.array([1.5])
    x = red.invert(y, a)
    assert np.allclose(red.coordinates @ x, y)               # Y (U y + C a) = y
    assert np.allclose(red.consensus_basis.T @ x, a)
    # the exact complement is rational and exactly invariant
    W = red.complement
    assert W.shape == (4, 3) and all(isinstance(v, Fraction) for v in W.ravel())


def test_accepts_refuses_a_matrix_that_breaks_invariance():
    A, B = _ring()
    red = ConsensusReduction.exactly(A, [B])
    assert red.accepts([A, B, 3 * B])
    assert red.accepts([A.astype(object) * Fraction(1), B.astype(object) * Fraction(1)])
    breaking = np.diag([1.0, 0.0, 0.0, 0.0])                 # weights agent 1 only
    assert not red.accepts([breaking])
    exact_breaking = np.array([[Fraction(int(v)) for v in row] for row in breaking], dtype=object)
    assert not red.accepts([exact_breaking])


def test_an_oblique_complement_is_found_exactly_for_a_directed_coupling():
    """x' = -L x(t - tau) with a directed L (one root agent): C = 1, the left null vector is
    not 1, so the disagreement subspace range(L) is an oblique complement."""
    L = np.array([[0.0, 0.0, 0.0], [-1.0, 1.0, 0.0], [-1.0, -1.0, 2.0]])
    red = ConsensusReduction.exactly(np.zeros((3, 3)), [-L])
    assert red.dimension == 1 and red.decouples and red.oblique
    W = red.complement.astype(float)
    assert np.allclose(np.linalg.matrix_rank(np.hstack([W, red.consensus_basis])), 3)
    num = LinearDDE.from_matrices(np.zeros((3, 3)), [(-L, 0.5)])
    assert num.reduction.dimension == 1 and num.decouples and num.disagreement_oblique


def test_no_decoupling_is_decided_and_refused_by_apply():
    """A + B = -L (consensus 1) with A and B leaving 1 invariant but not its complement."""
    A = np.array([[-2.0, 1.0], [0.0, -1.0]])
    B = np.array([[1.0, 0.0], [1.0, 0.0]])
    red = ConsensusReduction.exactly(A, [B])
    num = ConsensusReduction.numerically(A, [B])
    assert red.dimension == num.dimension == 1
    assert (red.consensus_invariant, red.disagreement_invariant) == (True, False)
    assert (num.consensus_invariant, num.disagreement_invariant) == (True, False)
    with pytest.raises(ValueError, match="not invariant"):
        red.apply(A, [B])
    assert red.complement is None
    from delaystab.errors import NotCertifiable
    from delaystab.lmi.system import cert_system
    with pytest.raises(NotCertifiable, match="does not decouple"):
        cert_system(LinearDDE.from_matrices(A, [(B, 0.5)]))


def test_the_consensus_block_sums_to_zero():
    A, B = _ring(5)
    red = ConsensusReduction.exactly(A, [B])
    C, A_C, (B_C,) = red.consensus_block(A, [B])
    assert all(v == 0 for v in (A_C + B_C).ravel())


def test_free_parameters_are_decided_for_all_values():
    dde = derive(EXAMPLES / "symbolic_ring.yaml")
    assert dde.free_parameters
    red = dde.reduction
    assert red.exact and red.consensus is None and red.decouples
    assert np.isnan(red.disagreement_basis).all()           # no float view without values


# ---------------------------------------------------------------- one float -> rational rule

def test_one_float_to_rational_convention_round_trips():
    import sympy as sp
    from delaystab.model.exact_model import float_fraction, to_fraction
    from delaystab.model.exact_numbers import exact_value
    for x in (0.3, 0.1 + 0.2, 1.4142135623730951, 1e-20, 2.5, 12345.678901234567):
        q = exact_value(x)
        assert q.is_Rational and float(q) == x                 # nsimplify: sqrt(2), 3/10
        assert Fraction(int(q.p), int(q.q)) == float_fraction(x) == to_fraction(x)
    assert exact_value(0.3) == sp.Rational(3, 10)
    h = sp.Symbol("h")
    assert exact_value(h / 3) == h / 3                         # exact already: as it is
    with pytest.raises(ValueError):
        float_fraction(float("nan"))


def test_a_file_and_its_float_form_have_one_exact_model():
    """certify(dde) and certify(dde.numeric()) certify the same exact model (decimal
    entries typed in the file survive the float form)."""
    from delaystab.model.exact_model import model_of
    for name in ("paper_three_arms.yaml", "mixed_weights_pinned.yaml",
                 "literature/gu_p192.yaml"):
        dde = derive(EXAMPLES / name)
        assert model_of(dde).sha256() == model_of(dde.numeric()).sha256(), name


def test_a_ray_point_is_the_float_factor_exactly():
    from delaystab.spec.network_file import at_factor, load
    spec = load(EXAMPLES / "paper_three_arms.yaml")
    r = 0.1 + 0.2
    scaled = at_factor(spec, r)
    assert all(float(e.delay.max / d.delay.max) == r
               for e, d in zip(scaled.edges, spec.edges))


def test_a_ray_point_given_by_its_largest_delay_is_that_delay_exactly():
    """at_tau: the factor tau / max c_k in rationals (0.3 / 0.4 in floats is 0.7499999999999999,
    which times 0.4 is not 0.3)."""
    import sympy as sp
    from delaystab.spec.network_file import at_tau, load
    spec = load(EXAMPLES / "paper_three_arms.yaml")
    point = at_tau(spec, 0.3)
    assert max(e.delay.max for e in point.edges) == sp.Rational(3, 10)


def test_an_irrational_raw_system_is_decided_numerically_in_no_time(tmp_path):
    """A raw system with an irrational entry (pi) is not sent through sympy's exact kernel
    (seconds to minutes at 12 states, found by the fuzzer): its LinearDDE decides it."""
    import time
    rows = [[f"-{2 + i}" if i == j else ("pi" if (i, j) == (6, 3) else "0.01")
             for j in range(12)] for i in range(12)]
    text = "name: irrational\nsystem:\n  A: " + str(rows).replace("'", "") + \
        "\n  delays:\n    - {tau: 0.5, B: " + str([["0.1" if i == j else "0" for j in range(12)]
                                               for i in range(12)]).replace("'", "") + "}\n"
    f = tmp_path / "pi.yaml"
    f.write_text(text)
    t0 = time.perf_counter()
    dde = derive(f)
    assert dde.reduction is None
    assert dde.numeric().reduction.dimension == 0
    assert time.perf_counter() - t0 < 5
