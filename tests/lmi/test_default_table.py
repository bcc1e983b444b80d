"""The default certify table: cheap criteria first (`delaystab.lmi.default_table`), the
whole hierarchy on request (``thorough``)."""

import numpy as np

from delaystab.crossings import delay_margin
from delaystab.dde import LinearDDE
from delaystab.lmi.default_table import (DEFAULT, QUICK_ROWS, affordable, default_methods,
                                         left_out_note)
from delaystab.lmi.search import program_rows
from delaystab.lmi.system import cert_system
from delaystab.lmi.table import certify


def _dense(n, seed=3):
    """An n-state system with one delay, stable for small delays only, and no block structure
    (a random dense perturbation of x' = -0.5 x - 2 x(t - tau): nothing to split)."""
    rng = np.random.default_rng(seed)
    A = 0.3 * rng.normal(size=(n, n)) - 0.5 * np.eye(n)
    B = 0.3 * rng.normal(size=(n, n)) - 2.0 * np.eye(n)
    return LinearDDE.from_matrices(A, [(B, 0.05)])


def test_cut_by_rows_and_thorough_keeps_all():
    """At 10 dense states Bessel-Legendre N=2 (4n = 40 rows) and N=3 (50) are over the bound,
    Jensen (2n) and Wirtinger (3n) under it; thorough keeps the whole hierarchy."""
    system = cert_system(_dense(10))
    methods, left = default_methods(system)
    rows = {mo: program_rows(system, *mo) for mo in DEFAULT}
    assert rows[("bessel-legendre", 2)] == 40 and rows[("jensen", None)] == 20
    assert list(methods) == [mo for mo in DEFAULT if rows[mo] <= QUICK_ROWS]
    assert left == [mo for mo in DEFAULT if rows[mo] > QUICK_ROWS]
    assert ("bessel-legendre", 2) in left and ("wirtinger", None) in methods
    assert all(affordable(system, *mo) for mo in methods)
    assert not any(affordable(system, *mo) for mo in left)
    assert default_methods(system, thorough=True) == (DEFAULT, [])
    # a small system keeps everything
    assert default_methods(cert_system(_dense(3))) == (DEFAULT, [])


def test_default_certify_names_what_it_left_out():
    """The default table on the 10-state system runs only the affordable criteria, and its
    note names the ones left out and how to run them."""
    result = certify(_dense(10), kinds=("point",))
    ran = {(r.method, r.order) for r in result.rows}
    assert ("bessel-legendre", 2) not in ran and ("bessel-legendre", 3) not in ran
    assert ("wirtinger", None) in ran
    note = left_out_note(["Bessel-Legendre N=2", "Bessel-Legendre N=3"])
    assert note in result.notes and "--thorough" in note
    w = next(r for r in result.rows if r.method == "wirtinger")
    assert 0.9 * delay_margin(_dense(10)) < w.tau_certified < delay_margin(_dense(10))
