"""The proofs (delaystab.proofs, the top-level proofs/ directory): each derives its verdict,
fails when fed a deliberately wrong formula, and changes its verdict when fed the corrected
formula in place of the seed's; the scripts run standalone; `delaystab proofs` prints them."""

import json
import subprocess
import sys

import pytest
import sympy as sp

import delaystab
from delaystab import proofs
from delaystab.cli import main
from delaystab.proofs import ProofFailure

from conftest import ROOT

EXPECTED = {
    "equivalent_control": "corrected",
    "switching_term": "corrected",
    "lyapunov_reaching": "refuted",
    "sliding_reduction": "corrected",
    "sliding_loop": "corrected",
    "directed_reduction": "confirmed",
    "consensus_offset": "refuted",
    "cross_coupled_delay_independence": "confirmed",
    "self_delayed_margin": "confirmed",
    "directed_consensus": "confirmed",
    "reference_bounds": "confirmed",
    "synchronised_tracking": "refuted",
    "bounded_forcing": "refuted",
    "integral_inequalities": "confirmed",
    "jensen_functional_derivative": "confirmed",
    "reciprocally_convex": "confirmed",
    "lmi_criteria": "confirmed",
}


def test_every_script_is_registered():
    scripts = {p.stem for p in (ROOT / "proofs").glob("*.py") if not p.name.startswith("_")}
    assert scripts == set(proofs.MODULES) == set(EXPECTED)


@pytest.mark.parametrize("name", proofs.MODULES)
def test_proof_derives_its_verdict(name):
    module = proofs.load(name)
    result = module.prove()
    assert result.verdict == EXPECTED[name]
    assert result.id == module.ID and result.statement == module.STATEMENT
    assert tuple(result.seed_equations) == tuple(module.SEED_EQUATIONS)
    assert result.details
    data = result.to_json()
    assert set(data) == {"id", "statement", "seed_equations", "verdict", "details"}
    assert json.loads(json.dumps(data)) == data
    assert (module.__doc__ or "").strip()


# -- deliberately wrong formulas: each must make its proof fail --------------------------------
def _wrong_cases():
    from delaystab.proofs import (bounded_forcing as bf, consensus_offset as co,
                                  cross_coupled_delay_independence as cc, equivalent_control as ec,
                                  directed_reduction as dr, directed_consensus as dcon,
                                  integral_inequalities as ii, jensen_functional_derivative as jf,
                                  lyapunov_reaching as lr, reciprocally_convex as rc,
                                  reference_bounds as rb,
                                  self_delayed_margin as sd, sliding_reduction as sr,
                                  sliding_loop as sl,
                                  switching_term as st, synchronised_tracking as sy,
                                  lmi_criteria as lc)
    from delaystab.kernel import bessel_legendre as bl_mod, time_varying as tv_mod
    from delaystab.lmi.criterion import Block, Program

    def drop_terms(build, power=None, var=None, block="Phi"):
        """A criterion builder with a coding error: terms of a block removed."""
        def broken(*args, **kwargs):
            prog = build(*args, **kwargs)
            blocks = []
            for b in prog.blocks:
                if b.name.startswith(block):
                    terms = tuple(t for t in b.terms
                                  if not ((power is None or t.power == power) and (var is None or t.var == var)))
                    b = Block(b.name, b.size, terms, b.sense, b.role)
                blocks.append(b)
            return Program(prog.criterion, prog.variables, tuple(blocks), prog.parameters)
        return broken

    def bounds_with(**changes):
        def formula(r, w, tau):
            out = rb.bounds(r, w, tau)
            out.update({k: f(r, w, tau) for k, f in changes.items()})
            return out
        return formula

    def matrices_flipped_forcing(net):
        A, B, F0, F = sr.corrected_matrices(net)
        return A, B, -F0, {d: -M for d, M in F.items()}

    def matrices_without_pinning(net):
        A, B, F0, F = sr.corrected_matrices(net)
        n = net.dof
        for agent, K in net.pinning:
            a = net.index(agent) * n
            A[a:a + n, a:a + n] += K
        return A, B, F0, F

    def bound_coefficient(k_bad, factor):
        def lower(N, h, R, omegas):
            return sum(((2 * k + 1) * (factor if k == k_bad else 1) * (omegas[k].T * R * omegas[k])[0, 0]
                        for k in range(N + 1)), sp.Integer(0)) / h
        return lower

    def legendre_wrong(k, u, h):
        s = (u + h) / h
        return 1 - 6 * s + 5 * s ** 2 if k == 2 else ii.legendre(k, u, h)

    def omega_wrong(k, x_t, x_th, int1, int2, h):
        return x_t + x_th - 3 * int1 / h if k == 1 else ii.omega_in_x(k, x_t, x_th, int1, int2, h)

    def psi_without_h2(A, B, P, Q, R, h):
        return jf.psi(A, B, P, Q, R, 0 * h)

    def psi_sign(A, B, P, Q, R, h):
        M = jf.psi(A, B, P, Q, R, h)
        n = A.shape[0]
        M[:n, n:] = M[:n, n:] - 2 * R
        M[n:, :n] = M[n:, :n] - 2 * R
        return M

    def loop_without_layer_scale(dde, controller):
        """The loop model with s' = -K s (phi forgotten)."""
        import dataclasses
        loop = sl.sliding_loop(dde, controller)
        if loop.phi > 0:
            loop = dataclasses.replace(loop, phi=1.0 / loop.phi)   # -K/phi becomes -K phi
        return loop

    def loop_uncoupled(dde, controller):
        """The loop model with the error DDE's delayed coupling left out."""
        import dataclasses
        loop = sl.sliding_loop(dde, controller)
        return dataclasses.replace(loop, Bs=tuple(0 * B for B in loop.Bs))

    def undirected_construction(arcs, p, n, scheme, pinning=()):
        """Each arc's block at (i, j) and (j, i), as for an undirected edge."""
        both = list(arcs) + [(j, i, W) for i, j, W in arcs if (j, i, W) not in arcs]
        return dr.claimed_matrices(both, p, n, scheme, pinning)

    def transposed_blocks(arcs, p, n, scheme, pinning=()):
        """The arc's block at (j, i): 'j uses i', the direction reversed."""
        return dr.claimed_matrices([(j, i, W) for i, j, W in arcs], p, n, scheme, pinning)

    return {
        "directed arcs built as undirected edges": (dr, dict(claimed=undirected_construction)),
        "directed arcs reversed": (dr, dict(claimed=transposed_blocks)),
        "directed margin with |arg lambda| added": (
            dcon, dict(margin=lambda r, phi: (sp.pi / 2 + phi) / r)),
        "directed margin pi / (2 |lambda|) whatever the argument": (
            dcon, dict(margin=lambda r, phi: sp.pi / (2 * r))),
        "loop row without -lambda eps": (sl, dict(row=lambda z2, lam, eps, s: -z2 + s)),
        "loop row at eps = 0 only": (sl, dict(row=lambda z2, lam, eps, s: -z2)),
        "loop layer mode -K phi": (sl, dict(build=loop_without_layer_scale)),
        "loop without the delayed coupling": (sl, dict(build=loop_uncoupled)),
        "eq11 printed sign as the claim": (ec, dict(claimed=ec.seed_u_eq)),
        "eq11 without C q' + G": (ec, dict(claimed=lambda M, h, qdd_d, z1d, z2, z2d, lam:
                                         M * (qdd_d - z2d - lam * (z2 + z1d)))),
        "eq12 printed law as the claim": (st, dict(claimed=st.seed_law)),
        "eq12 without M": (st, dict(claimed=lambda M, K, sigma: -K * sigma)),
        "eq15 with the printed law": (lr, dict(claimed=st.seed_law)),
        "eq15 stated as -s^T s": (lr, dict(stated=lambda s, sigma: -(s.T * s)[0, 0])),
        "eq27 with + d": (sr, dict(claimed_row=sr.seed_eq27_row)),
        "general d with the wrong sign": (sr, dict(claimed_matrices=matrices_flipped_forcing)),
        "general A without pinning": (sr, dict(claimed_matrices=matrices_without_pinning)),
        "Phi without D": (co, dict(conserved=lambda D, v, w: sum(v, sp.zeros(D[0].shape[0], 1)))),
        "Phi with tau/2": (co, dict(conserved=lambda D, v, w: co.conserved_quantity(D, v, [x / 2 for x in w]))),
        "offset Phi0 / p": (co, dict(offset=lambda D, tau, phi0: sp.Matrix(phi0) / len(D))),
        "certificate Q = D/2": (cc, dict(cert=lambda net: (cc.certificate(net)[0],
                                                         {d: Q / 2 for d, Q in cc.certificate(net)[1].items()}))),
        "certificate P = 2 I": (cc, dict(cert=lambda net: (2 * cc.certificate(net)[0], cc.certificate(net)[1]))),
        "equality set always the consensus subspace": (cc, dict(dimension=lambda net: net.dof)),
        "margin sqrt(2)/mu (Jensen)": (sd, dict(formula=lambda mu: sp.sqrt(2) / mu)),
        "margin 1/mu": (sd, dict(formula=lambda mu: 1 / mu)),
        "margin 5 pi/(2 mu) (a later crossing)": (sd, dict(formula=lambda mu: 5 * sp.pi / (2 * mu))),
        "m1 without the factor 2": (rb, dict(formula=bounds_with(m1=lambda r, w, tau: sp.Abs(sp.sin(w * tau / 2)) * r))),
        "m3 without the square": (rb, dict(formula=bounds_with(m3=lambda r, w, tau: 4 * sp.Abs(sp.sin(w * tau / 2)) * r / w))),
        "m2 without w": (rb, dict(formula=bounds_with(m2=lambda r, w, tau: 2 * sp.Abs(sp.sin(w * tau / 2)) * r))),
        "transfer with 1 + e^(-s tau)": (sy, dict(formula=lambda s, D, tau, k=0: (s + k) / (s + k + D * (1 + sp.exp(-s * tau))))),
        "transfer ignoring pinning": (sy, dict(formula=lambda s, D, tau, k=0: s / (s + D * (1 - sp.exp(-s * tau))))),
        "dc gain 1/(1 + D tau/2)": (sy, dict(gain=lambda D, tau: 1 / (1 + D * tau / 2))),
        "ramp slope without the denominator": (bf, dict(slope=lambda D, tau, v: -D * tau * v)),
        "L_2 with a wrong coefficient": (ii, dict(poly=legendre_wrong)),
        "Wirtinger coefficient 4 instead of 3": (ii, dict(lower=bound_coefficient(1, sp.Rational(4, 3)))),
        "Wirtinger coefficient 2 instead of 3 (sound but not tight)": (ii, dict(lower=bound_coefficient(1, sp.Rational(2, 3)))),
        "Jensen coefficient 1/(2h)": (ii, dict(lower=bound_coefficient(0, sp.Rational(1, 2)))),
        "Omega_1 with 3/h": (ii, dict(forms=omega_wrong)),
        "Psi without h^2 R": (jf, dict(matrix=psi_without_h2)),
        "Psi with -R off the diagonal": (jf, dict(matrix=psi_sign)),
        "reciprocally convex bound with S once": (rc, dict(bound=lambda R, S, x, y: (x.T * R * x + x.T * S * y + y.T * R * y)[0, 0])),
        "reciprocally convex bound with 2 R": (rc, dict(bound=lambda R, S, x, y: rc.lower_bound(2 * R, S, x, y))),
        "lmi: Jensen Psi without h^2 R": (lc, dict(jensen=psi_without_h2)),
        "lmi: Bessel-Legendre without the h^2 R term": (lc, dict(bl=drop_terms(bl_mod.program, power=2))),
        "lmi: Bessel-Legendre without the r He(G1 P H) term": (lc, dict(bl=drop_terms(bl_mod.program, power=1))),
        "lmi: positivity without the S/h terms": (lc, dict(bl=drop_terms(bl_mod.program, power=-1, block="positivity"))),
        "lmi: time-varying without the X cross term": (lc, dict(tv=drop_terms(tv_mod.program, var="X"))),
    }


WRONG = _wrong_cases()


@pytest.mark.parametrize("case", sorted(WRONG))
def test_wrong_formula_fails(case):
    module, kwargs = WRONG[case]
    with pytest.raises(ProofFailure):
        module.prove(**kwargs)


def test_every_proof_has_a_wrong_formula_test():
    assert {m.__name__.rsplit(".", 1)[1] for m, _ in WRONG.values()} == set(proofs.MODULES)


# -- the verdict comes from the derivation: the corrected formula in place of the seed's --------
def test_verdicts_follow_the_formula():
    from delaystab.proofs import (equivalent_control as ec, lyapunov_reaching as lr,
                                  sliding_reduction as sr, switching_term as st)
    assert ec.prove(printed=ec.corrected_u_eq).verdict == "confirmed"
    assert st.prove(printed=st.corrected_law).verdict == "confirmed"
    assert lr.prove(printed=st.corrected_law).verdict == "confirmed"
    assert sr.prove(printed={"27": sr.corrected_eq27_row}, random_networks=2).verdict == "confirmed"


def test_main_returns_1_on_failure(capsys):
    from delaystab.proofs import equivalent_control as ec
    assert proofs.main(lambda: ec.prove(claimed=ec.seed_u_eq), []) == 1
    assert "FAILED" in capsys.readouterr().err
    assert proofs.main(lambda: ec.prove(), ["--json"]) == 0
    assert json.loads(capsys.readouterr().out)["verdict"] == "corrected"


@pytest.mark.parametrize("name", ["equivalent_control", "lyapunov_reaching", "bounded_forcing"])
def test_script_runs_standalone(name):
    run = subprocess.run([sys.executable, str(ROOT / "proofs" / f"{name}.py")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith(f"[{EXPECTED[name]}]")


def test_script_exits_nonzero_when_a_step_fails(tmp_path):
    script = tmp_path / "broken.py"
    script.write_text("from delaystab.proofs import main\n"
                      "from delaystab.proofs.switching_term import prove\n"
                      "raise SystemExit(main(lambda: prove(claimed=lambda M, K, s: -K * s)))\n")
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 1 and "FAILED" in run.stderr


# -- the command ------------------------------------------------------------------------------
def test_cli_proofs_selection_and_json(capsys):
    assert main(["proofs", "3", "jensen_functional_derivative", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["id"] for d in data] == ["3-lyapunov-reaching", "8b-jensen-functional-derivative"]
    for d in data:
        assert set(d) == {"id", "statement", "seed_equations", "verdict", "details"}
    assert data[0]["verdict"] == "refuted" and "counter-example" in data[0]["details"]
    assert data[0]["seed_equations"] == ["12", "14", "15"]


def test_cli_proofs_checklist(capsys):
    assert main(["proofs", "1", "2"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("[corrected] 1-equivalent-control (seed eqs. 7, 8, 9, 10, 11,")
    assert out.rstrip().endswith("2 statements: 0 confirmed, 2 corrected, 0 refuted")


def test_cli_proofs_unknown_id(capsys):
    assert main(["proofs", "99"]) == 2
    assert "unknown proof '99'" in capsys.readouterr().err


def test_cli_proofs_exit_codes(monkeypatch, capsys):
    module = proofs.load("equivalent_control")

    def failing():
        raise ProofFailure("a step failed")

    monkeypatch.setattr(module, "prove", failing)
    assert main(["proofs", "1", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)[0]["verdict"] == "failed"

    def broken():
        raise ZeroDivisionError("bug")

    monkeypatch.setattr(module, "prove", broken)
    assert main(["proofs", "1"]) == 3
    assert "[error] 1-equivalent-control" in capsys.readouterr().out


def test_run_reports_failed_and_crashing_proofs(monkeypatch):
    """`proofs.run` (what the CLI and the report use): a failed step and a crash in a proof
    are entries saying so, never an exception to the caller."""
    first, second = (proofs.load(n) for n in proofs.MODULES[:2])

    def fails():
        raise ProofFailure("step 3 does not hold")

    def crashes():
        raise ZeroDivisionError("a bug")
    monkeypatch.setattr(first, "prove", fails)
    monkeypatch.setattr(second, "prove", crashes)
    entries = proofs.run([first.ID, second.ID, proofs.load(proofs.MODULES[2]).ID])
    assert [e["verdict"] for e in entries[:2]] == ["failed", "error"]
    assert entries[0]["details"] == "step 3 does not hold"
    assert entries[1]["details"] == "ZeroDivisionError: a bug"
    assert entries[2]["verdict"] in proofs.VERDICTS
    assert all(e["seconds"] >= 0 and e["seed_label"] for e in entries)


def test_select_by_id_number_or_module_name():
    m = proofs.load(proofs.MODULES[3])
    number = m.ID.split("-", 1)[0]
    assert proofs.select([number]) == proofs.select([m.ID]) == proofs.select([proofs.MODULES[3]]) == [m]
    assert len(proofs.select()) == len(proofs.MODULES)
    with pytest.raises(delaystab.SpecError) as err:
        proofs.select(["no-such-proof"])
    assert err.value.key == "proofs"
