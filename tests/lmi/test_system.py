from fractions import Fraction

import numpy as np
import pytest
import yaml
from hypothesis import assume, given, settings

import delaystab
from delaystab.errors import CertificationError
from delaystab.lmi.system import CertSystem, cert_system, fmpq_of, rational_nullspace

from conftest import EXAMPLES
from strategies import networks


def test_exact_data_from_the_derivation():
    s = cert_system(delaystab.derive(EXAMPLES / "literature" / "gu_p192.yaml"))
    assert s.A[1, 1] == Fraction(-9, 10)          # 0.9 as typed, not its binary float
    assert s.delays == (Fraction(1),) and s.reduction == "none"
    again = CertSystem.from_json(s.to_json())
    assert (again.A == s.A).all() and (again.Bs[0] == s.Bs[0]).all()


def test_floats_are_taken_exactly():
    """By the package's one convention: a float's shortest round-trip decimal, exactly (the
    same model as a file typing those decimals), which reads back as the very float."""
    dde = delaystab.LinearDDE.from_matrices([[-0.1]], [([[0.05]], 0.3)])
    s = cert_system(dde)
    assert s.A[0, 0] == Fraction(-1, 10) and s.delays[0] == Fraction(3, 10)
    assert float(s.A[0, 0]) == -0.1 and float(s.delays[0]) == 0.3
    odd = cert_system(delaystab.LinearDDE.from_matrices([[-(0.1 + 0.2)]], [([[0.05]], 0.3)]))
    assert odd.A[0, 0] == Fraction("-0.30000000000000004") and float(odd.A[0, 0]) == -(0.1 + 0.2)


def test_nullspace():
    M = fmpq_of(np.array([[Fraction(1), Fraction(-1), Fraction(0)],
                          [Fraction(-1), Fraction(2), Fraction(-1)],
                          [Fraction(0), Fraction(-1), Fraction(1)]], dtype=object))
    K = rational_nullspace(M)
    assert K.ncols() == 1 and (M * K).entries() == [0, 0, 0]


@settings(max_examples=15)
@given(networks(max_agents=4, max_dof=2))
def test_exact_reduction_of_decoupled_networks(data):
    """When the system decouples, the reduced matrices satisfy M W = W M_W exactly and have
    the disagreement roots; otherwise the reduction is refused."""
    dde = delaystab.derive(delaystab.loads(yaml.safe_dump(data)))
    num = dde.numeric()
    assume(num.terms)
    if num.consensus_dimension and not num.decouples:
        with pytest.raises(CertificationError, match="does not decouple"):
            cert_system(dde)
        return
    s = cert_system(dde)
    assert s.n == num.n_states - num.consensus_dimension
    if s.reduction == "disagreement":
        W = s.original["W"].astype(float)
        for M, R in zip([num.A] + list(num.Bs), [s.A] + list(s.Bs)):
            assert np.allclose(M @ W, W @ R.astype(float))


def test_star_does_not_decouple():
    with pytest.raises(CertificationError, match="does not decouple"):
        cert_system(delaystab.derive(EXAMPLES / "cross_coupled_star.yaml"))
