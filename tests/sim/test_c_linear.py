"""The C loop of the linear DDE (`delaystab.sim.c_backend.linear_loop`) against the numba
one (`delaystab.sim.linear_dde.numba_loop`).

Both run the same floating-point operations in the same order, so they agree to 1e-10
relative (in practice bit for bit): raw systems with several delays, a network's error DDE
with its forcing by the delayed reference, a time-varying delay, a batch and a blow-up; the
C path through `linear_dde.integrate` imports no numba.
"""


import numpy as np
import pytest

import delaystab
from delaystab.sim import c_backend, linear_dde, simulate
from delaystab.symbolic.error_dde import derive

from c_backend_checks import assert_agree, imports_numba
from conftest import EXAMPLES, ROOT

pytestmark = pytest.mark.skipif(c_backend.compiler() is None, reason="no C compiler")


def both(monkeypatch, run):
    """``run()`` with the C loop, then with numba (checking which backend ran)."""
    out = []
    for choice, backend in (("c", "c"), ("numba", None)):
        monkeypatch.setenv("DELAYSTAB_BACKEND", choice)
        assert getattr(linear_dde.compiled_loop(), "backend", None) == backend
        out.append(run())
    return out


@pytest.mark.parametrize("path", [EXAMPLES / "literature" / "peet_example_d.yaml",
                                  ROOT / "benchmarks" / "data" / "ring_three_delays.yaml"])
def test_raw_systems_with_several_delays_agree(monkeypatch, path):
    c, nb = both(monkeypatch, lambda: simulate(path, t_end=5.0))
    assert c.blowup_step.tolist() == [-1]
    assert_agree(c, nb)


@pytest.mark.parametrize("example", ["paper_three_arms", "time_varying_line"])
def test_error_dde_with_forcing_agrees(monkeypatch, example):
    """The network's error DDE: the forcing reads the reference table (Hermite) at
    t - tau; in time_varying_line tau(t) comes from the table of the delay."""
    path = EXAMPLES / f"{example}.yaml"
    assert delaystab.derive(path).numeric().forcing
    c, nb = both(monkeypatch, lambda: simulate(path, linear=True, t_end=2.0))
    assert c.kind == "linear-error-dde" and c.blowup_step.tolist() == [-1]
    assert_agree(c, nb)


def test_batch_agrees(monkeypatch):
    """Several delays in one call (one thread each with OpenMP)."""
    path = EXAMPLES / "paper_three_arms.yaml"
    c, nb = both(monkeypatch, lambda: simulate(path, linear=True, t_end=1.0,
                                               sweep=[0.05, 0.2, 0.37, 0.8, 1.3]))
    assert c.q.shape[0] == 5
    assert_agree(c, nb)


def test_blow_up_agrees(monkeypatch):
    """Peet's example D is unstable beyond tau = 1.372294: with a bound, both stop the
    same scenarios at the same step, NaN after."""
    dde = derive(delaystab.load(EXAMPLES / "literature" / "peet_example_d.yaml")).numeric()
    taus = np.array([[0.5, 1.0], [1.5, 3.0], [2.5, 5.0]])

    def run():
        return linear_dde.integrate(
            dde, x0=np.ones(2), history=lambda t: (np.ones((len(t), 2)), np.zeros((len(t), 2))),
            grid_h=0.01, t_end=40.0, taus=taus, blowup=20.0)
    c, nb = both(monkeypatch, run)
    assert c.status[0] == -1 and (c.status[1:] >= 0).all()
    assert np.isnan(c.x[1, -1]).all()
    assert_agree(c, nb, names=("x", "dx"))


def test_c_path_imports_no_numba():
    """A whole linear run on the C path (network error DDE and raw system) leaves numba
    unimported."""
    code = ("import sys; from delaystab.sim import simulate; "
            f"r = simulate({str(EXAMPLES / 'paper_three_arms.yaml')!r}, linear=True, "
            "t_end=0.2); "
            f"s = simulate({str(EXAMPLES / 'literature' / 'gu_p192.yaml')!r}, tau=1.0, "
            "t_end=0.2); "
            "assert r.blowup_step[0] == -1 and s.blowup_step[0] == -1")
    assert not imports_numba(code)


def test_falls_back_to_numba(monkeypatch, tmp_path):
    """No compiler, or one that fails: numba runs (and DELAYSTAB_BACKEND=c raises)."""
    monkeypatch.delenv("DELAYSTAB_BACKEND", raising=False)
    monkeypatch.setenv("DELAYSTAB_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(c_backend, "_LOADED", {})
    monkeypatch.setattr(c_backend, "compiler", lambda: "/bin/false")
    assert getattr(linear_dde.compiled_loop(), "backend", None) != "c"
    assert "could not be built" in c_backend.unavailable
    assert c_backend.last_kind == "linear DDE" and c_backend.last_choice.startswith("numba")
    assert not list(tmp_path.glob("*.so*")) and not list(tmp_path.glob("*.tmp*"))
    monkeypatch.setattr(c_backend, "compiler", lambda: None)
    monkeypatch.setenv("DELAYSTAB_BACKEND", "c")
    with pytest.raises(RuntimeError, match="no C compiler"):
        linear_dde.compiled_loop()


def test_library_is_named_by_the_hash_of_its_text(monkeypatch, tmp_path):
    monkeypatch.setenv("DELAYSTAB_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(c_backend, "_LOADED", {})
    k = c_backend.linear_loop()
    assert k is not None and k.path.parent == tmp_path
    import hashlib
    text = c_backend.linear_source()
    assert k.path.name == f"linear_dde_{hashlib.sha256(text.encode()).hexdigest()[:20]}.so"
    assert k.path.with_suffix(".c").read_text() == text
    assert "static void rhs(" in text and "int integrate_chunk(" in text


def test_two_terms_of_one_delay_are_both_integrated():
    """x' = -x + b1 x(t - 1) + b2 x(t - 1) is x' = -x + (b1 + b2) x(t - 1): a term of a
    delay another term has is summed with it, not dropped."""
    from delaystab.model.dde import DelayTerm, LinearDDE
    A = np.array([[-1.0]])
    two = LinearDDE(A=A, terms=(DelayTerm(np.array([[0.3]]), 1.0),
                                DelayTerm(np.array([[0.5]]), 1.0)))
    one = LinearDDE(A=A, terms=(DelayTerm(np.array([[0.8]]), 1.0),))
    hist = lambda t: (np.ones((len(t), 1)), np.zeros((len(t), 1)))   # noqa: E731
    runs = [linear_dde.integrate(d, x0=np.ones(1), history=hist, grid_h=0.01, t_end=3.0)
            for d in (two, one)]
    assert np.allclose(runs[0].x, runs[1].x, rtol=0, atol=1e-12)
