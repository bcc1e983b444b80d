"""The reaching condition's estimate on URDF/MJCF arms (delaystab.robots.reaching) and
design --reaching (delaystab.gain_design.reaching_gain): the formula against its closed
form and a brute-force model error, the vertex argument, the Lipschitz margin, the keys."""

import json
import textwrap

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

import delaystab  # noqa: E402
from delaystab.cli import main  # noqa: E402
from delaystab.errors import SpecError  # noqa: E402
from delaystab.robots import pinocchio_model, reaching  # noqa: E402
from delaystab.robots.urdf import planar_urdf  # noqa: E402
from delaystab.model.rigid_body import RigidBody  # noqa: E402

LINKS = [(2.0, 0.4), (1.0, 0.3)]


def network(folder, reaching_section, *, dof=2, links=LINKS, extra="", K="10.0"):
    (folder / "arm.urdf").write_text(planar_urdf(links[:dof], effort=500.0, lower=-2.0,
                                                 upper=2.0, velocity=3.0))
    path = folder / "net.yaml"
    path.write_text(textwrap.dedent(f"""\
        name: reaching arms
        dof: {dof}
        agents: [R1, R2]
        coupling:
          scheme: cross-coupled
          edges:
            - {{between: [R1, R2], weight: 1.0}}
        delay: {{tau: 0.1}}
        robot: {{urdf: arm.urdf, reaching: {reaching_section}}}
        controller: {{lambda: 4.0, K: {K}, boundary_layer: 0.05}}
        simulation: {{t_end: 0.05, dt: 0.001}}
        """) + extra)
    return path


def test_the_bodies_parts_sum_to_m_and_h(tmp_path):
    (tmp_path / "arm.urdf").write_text(planar_urdf(LINKS))
    rigid = pinocchio_model.build(RigidBody(str(tmp_path / "arm.urdf")), 9.81)
    parts = reaching._parts(rigid)
    q, v = np.array([0.3, -0.7]), np.array([1.1, -0.4])
    M = sum(np.triu(pin.crba(m, d, q)) + np.triu(pin.crba(m, d, q), 1).T for m, d in parts)
    h = sum(pin.nonLinearEffects(m, d, q, v) for m, d in parts)
    np.testing.assert_allclose(M, rigid.mass_matrix(q), atol=1e-13)
    np.testing.assert_allclose(h, rigid.bias(q, v), atol=1e-12)


def test_without_model_error_the_factor_is_the_margin_over_k(tmp_path):
    path = network(tmp_path, "{eta: 2.0, samples: 16}")
    est = reaching.estimate(delaystab.load(path))
    # E = I, w = 0: c = eta / K exactly, everywhere (no Lipschitz margin)
    assert [a.sampled for a in est.agents] == pytest.approx([0.2, 0.2], abs=1e-12)
    assert est.factor == pytest.approx(0.2, abs=1e-9) and est.ok


def test_one_joint_matches_the_closed_form(tmp_path):
    # one link: E = 1 + e, w = e h / M, so c = max_e (|e| (|h| / M + a) + eta) / ((1 + e) K)
    path = network(tmp_path, "{mass_error: 0.2, acceleration: 3.0, eta: 0.5, samples: 16}",
                   dof=1)
    net = delaystab.load(path)
    rigid = pinocchio_model.build(net.setup.robot.common.body, 9.81)
    q, dq = np.array([0.4]), np.array([-1.3])
    c, j, masses, g = reaching.factors(rigid, [10.0], q, dq, mass_error=0.2,
                                       measurement=(0.0, 0.0), acceleration=[3.0],
                                       disturbance=[0.0], eta=0.5)
    M, h = rigid.mass_matrix(q)[0, 0], rigid.bias(q, dq)[0]
    expected = (0.2 * (abs(h) / M + 3.0) + 0.5) / (0.8 * 10.0)
    assert c == pytest.approx(expected, rel=1e-12) and masses == pytest.approx((0.8,))


def _scaled(rigid, factors):
    model = pin.Model(rigid.model)
    for k, f in enumerate(factors, start=1):
        I = model.inertias[k]
        model.inertias[k] = pin.Inertia(I.mass * f, I.lever, I.inertia * f)
    return model, model.createData()


def test_the_worst_mass_error_is_a_vertex_and_the_formula_holds_brute_force(tmp_path):
    """The controller's model built directly with scaled inertias: no draw inside the box
    exceeds the vertex value, and the worst vertex's model gives it."""
    (tmp_path / "arm.urdf").write_text(planar_urdf(LINKS))
    rigid = pinocchio_model.build(RigidBody(str(tmp_path / "arm.urdf")), 9.81)
    K, a, d, eta, delta = np.array([10.0, 14.0]), np.array([2.0, 1.0]), np.array([0.5, 0]), \
        0.1, 0.15
    q, dq = np.array([0.9, -1.2]), np.array([0.7, 2.1])
    meas = (0.05, 0.03)
    c, j, masses, g = reaching.factors(rigid, K, q, dq, mass_error=delta, measurement=meas,
                                       acceleration=a, disturbance=d, eta=eta)

    def direct(factors, gp, gv):
        model, data = _scaled(rigid, factors)
        qh, vh = (1 + gp) * q, (1 + gv) * dq
        Mh = np.triu(pin.crba(model, data, qh)) + np.triu(pin.crba(model, data, qh), 1).T
        hh = pin.nonLinearEffects(model, data, qh, vh)
        Minv = np.linalg.inv(rigid.mass_matrix(q))
        E, w = Minv @ Mh, Minv @ (hh - rigid.bias(q, dq))
        left = np.diag(E) * K - (np.abs(E) @ K - np.abs(np.diag(E)) * K)
        right = np.abs(w) + np.abs(E - np.eye(2)) @ a + np.abs(Minv) @ d + eta
        return (right / left).max()
    assert direct(masses, *g) == pytest.approx(c, rel=1e-10)
    rng = np.random.default_rng(0)
    draws = [direct(1 + rng.uniform(-delta, delta, 2), rng.choice([-1, 1]) * meas[0],
                    rng.choice([-1, 1]) * meas[1]) for _ in range(200)]
    assert max(draws) <= c * (1 + 1e-12)


def test_the_estimate_adds_the_lipschitz_margin_and_names_its_configuration(tmp_path):
    path = network(tmp_path, "{mass_error: 0.1, measurement: 0.02, samples: 64}")
    est = reaching.estimate(delaystab.load(path))
    a = est.agents[0]
    assert a.lipschitz > 0 and 0 < a.radius < 1
    assert a.factor == pytest.approx(a.sampled + a.lipschitz * a.radius)
    assert all(-2.0 <= x <= 2.0 for x in a.q) and all(-3.0 <= x <= 3.0 for x in a.dq)
    assert a.required == pytest.approx(tuple(a.factor * k for k in a.K))
    text = est.to_text()
    assert "ESTIMATE, not a proof" in text and "64 Sobol samples" in text
    out = est.to_json()
    assert out["estimate"] is True and out["proof"] is False
    assert out["agents"][0]["worst"]["joint"] in ("joint1", "joint2")
    # more samples: the sampled maximum can only grow on a nested Sobol sample
    more = reaching.estimate(delaystab.load(path), samples=256).agents[0]
    assert more.sampled >= a.sampled - 1e-12


@pytest.mark.parametrize("section, key, words", [
    ("{mass_error: 1.5}", "robot.reaching.mass_error", "below 1"),
    ("{measurement: -0.1}", "robot.reaching.measurement", "cannot be negative"),
    ("{samples: 100}", "robot.reaching.samples", "power of two"),
    ("{velocity: 0}", "robot.reaching.velocity", "must be positive"),
    ("{mass: 0.2}", "robot.reaching", "unknown key"),
])
def test_bad_reaching_sections_are_one_line(tmp_path, section, key, words):
    with pytest.raises(SpecError) as info:
        delaystab.load(network(tmp_path, section))
    assert info.value.key.startswith(key) and words in info.value.problem, str(info.value)


def test_design_reaching_raises_k_by_the_safety_factor(tmp_path, capsys):
    path = network(tmp_path, "{mass_error: 0.1, measurement: 0.02, samples: 32}")
    before = reaching.estimate(delaystab.load(path))
    assert not before.ok
    out = tmp_path / "designed.yaml"
    assert main(["design", str(path), "--reaching", "--safety", "2", "--out", str(out),
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out.split("\nwrote")[0])
    assert data["status"] == "met (estimate)" and data["proof"] is False
    designed = delaystab.load(out)
    K = designed.setup.controller.K[0]
    assert K >= 2 * before.factor * 10.0 and K == pytest.approx(2 * before.factor * 10.0,
                                                                rel=1e-3)
    after = reaching.estimate(designed)
    assert after.ok and after.factor == pytest.approx(0.5, rel=2e-3)


def test_design_reaching_says_when_no_k_meets_it(tmp_path, capsys):
    path = network(tmp_path, "{mass_error: 0.9, measurement: 0.9, samples: 32}")
    assert main(["design", str(path), "--reaching"]) == 1
    assert "no K meets the estimate" in capsys.readouterr().out


def test_design_needs_a_target_or_reaching(tmp_path, capsys):
    path = network(tmp_path, "{samples: 16}")
    assert main(["design", str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "--target" in lines[0]


def test_simulate_shows_the_estimate_only_when_the_file_asks(tmp_path, capsys):
    path = network(tmp_path, "{mass_error: 0.1, samples: 16}")
    assert main(["simulate", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["reaching"]["estimate"] is True
    plain = tmp_path / "plain.yaml"
    plain.write_text(path.read_text().replace(", reaching: {mass_error: 0.1, samples: 16}", ""))
    assert main(["simulate", str(plain), "--json"]) == 0
    assert "reaching" not in json.loads(capsys.readouterr().out)
