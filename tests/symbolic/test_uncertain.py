"""The uncertain error DDE (`delaystab.symbolic.uncertain`): measured positions
(1 + delta_i) q_i in the coupling, one delayed term per uncertain link, and how each
parameter enters (decided symbolically)."""

import dataclasses

import numpy as np
import pytest
import sympy as sp

from delaystab.errors import SpecError
from delaystab.spec.network_file import load, loads
from delaystab.symbolic.error_dde import derive
from delaystab.symbolic.uncertain import UncertainDDE, derive_uncertain, with_uncertainty

from conftest import DATA

TWO = """
dof: 1
agents: [a, b]
coupling:
  scheme: {scheme}
  edges:
    - {{between: [a, b], weight: {{nominal: 2, range: [1, 3]}}, tau: [0, 0.5]}}
uncertainty:
  measurement: {{all: [-0.2, 0.2]}}
"""


def test_the_measured_positions_enter_the_cross_coupled_coupling():
    """zeta1_i' = -w [(1 + d_i) q_i(t) - (1 + d_j) q_j(t - tau)], by hand."""
    u = derive_uncertain(loads(TWO.format(scheme="cross-coupled"), file="two.yaml"))
    w, da, db = (u.uncertainty.by_name(n).symbol for n in ("w[a-b]", "delta[a]", "delta[b]"))
    A, (B,) = u.matrices[0], u.matrices[1:]
    assert sp.simplify(A - sp.Matrix([[-w * (1 + da), 0], [0, -w * (1 + db)]])) == sp.zeros(2)
    assert sp.simplify(B - sp.Matrix([[0, w * (1 + db)], [w * (1 + da), 0]])) == sp.zeros(2)
    assert u.delay_names == ("tau[a-b]",)
    dep = u.dependence
    assert dep.multi_affine and not dep.jointly_affine
    assert set(map(frozenset, dep.products)) == {frozenset({"w[a-b]", "delta[a]"}),
                                                  frozenset({"w[a-b]", "delta[b]"})}


def test_self_delayed_scheme_delays_the_own_measured_position():
    u = derive_uncertain(loads(TWO.format(scheme="self-delayed"), file="two.yaml"))
    w, da, db = (u.uncertainty.by_name(n).symbol for n in ("w[a-b]", "delta[a]", "delta[b]"))
    A, (B,) = u.matrices[0], u.matrices[1:]
    assert A == sp.zeros(2)
    assert sp.simplify(B - sp.Matrix([[-w * (1 + da), w * (1 + db)],
                                      [w * (1 + da), -w * (1 + db)]])) == sp.zeros(2)


def test_at_the_nominal_point_it_is_the_nominal_derivation():
    spec = load(DATA / "robust" / "pinned_weights.yaml")
    u = derive_uncertain(spec)
    nominal = derive(spec).numeric()
    at = u.at({})
    # the uncertain DDE keeps one term per uncertain link; summed per delay they agree
    assert np.allclose(at.A, nominal.A)
    by_tau = {}
    for t in at.terms:
        by_tau[t.tau] = by_tau.get(t.tau, 0) + t.B
    assert sorted(by_tau) == sorted(t.tau for t in nominal.terms)
    for t in nominal.terms:
        assert np.allclose(by_tau[t.tau], t.B)


def test_independent_links_get_their_own_terms():
    u = derive_uncertain(load(DATA / "robust" / "seed_measurement.yaml"))
    assert len(u.symbolic.terms) == 3 and all(u.delay_names)
    assert u.dependence.jointly_affine          # only measurement errors: affine jointly


def test_a_squared_parameter_is_found_not_affine():
    u = derive_uncertain(load(DATA / "robust" / "scalar_interval.yaml"))
    b = u.uncertainty.parameters[0].symbol
    squared = dataclasses.replace(u.symbolic, terms=(dataclasses.replace(
        u.symbolic.terms[0], B=sp.ImmutableMatrix([[b ** 2]])),))
    dep = UncertainDDE(squared, u.uncertainty).dependence
    assert dep.affine == {b.name: False} and not dep.multi_affine
    assert "not affine" in dep.describe()


def test_derive_shows_the_section_in_text_and_json():
    spec = load(DATA / "robust" / "pinned_weights.yaml")
    dde = with_uncertainty(derive(spec))
    assert "Uncertain error DDE" in dde.to_text() and "multi-affine" in dde.to_text()
    section = dde.to_json()["uncertainty"]
    assert {p["name"] for p in section["parameters"]} == {
        "tau[a-b]", "w[a-b]", "tau[b-c]", "k[a]", "delta[b]"}
    assert section["dependence"]["multi_affine"] is True
    plain = derive(load(DATA.parent.parent / "examples" / "paper_three_arms.yaml"))
    assert with_uncertainty(plain) is plain


def test_no_uncertainty_is_a_located_error():
    with pytest.raises(SpecError) as err:
        derive_uncertain(load(DATA.parent.parent / "examples" / "paper_three_arms.yaml"))
    assert err.value.key == "uncertainty"


MATRIX_WEIGHT = """
dof: 2
agents: [a, b]
coupling:
  scheme: cross-coupled
  edges:
    - between: [a, b]
      weight: {nominal: [[2, 0.5], [0.5, 1]], range: [[[1.8, 2.2], [0.4, 0.6]], [[0.4, 0.6], [1, 1]]]}
  pinning: {a: {nominal: [1, 1], range: [[0.5, 1.5], [1, 1]]}}
delay: {tau: 0.2}
"""


def test_a_matrix_weights_entries_enter_affinely_at_both_symmetric_places():
    """The cross-coupled pair: zeta' = -(W + K) zeta(t) + W zeta(t - tau) on agent a's block;
    the entry w[1,2] sits at (1,2) and (2,1) of W, the pinning entry at K's (1,1)."""
    spec = loads(MATRIX_WEIGHT, file="m.yaml")
    u = derive_uncertain(spec)
    w11, w12, k11 = (sp.Symbol(n, real=True) for n in ("w[a-b][1,1]", "w[a-b][1,2]", "k[a][1,1]"))
    W = sp.Matrix([[w11, w12], [w12, 1]])
    K = sp.diag(k11, 1)
    A, B = u.matrices
    assert sp.Matrix(A[:2, :2]) == -(W + K) and sp.Matrix(B[:2, 2:]) == W
    assert sp.Matrix(A[2:, 2:]) == -W and sp.Matrix(B[2:, :2]) == W
    assert u.dependence.jointly_affine
    text = u.to_text()
    assert "weight a-b [1,2] in [0.4, 0.6]: enters affinely in A, B_1" in text
    assert "pinning a [1,1] in [0.5, 1.5]: enters affinely in A" in text
    # at the nominal point it is the nominal derivation
    nominal = derive(spec)
    assert np.allclose(u.at({}).A, np.array(nominal.A.tolist(), dtype=float))
