"""The compiled loop of URDF arms (delaystab.robots.tree_dynamics, delaystab.sim.rigid_body_compiled)
against the Pinocchio reference: M and C q' + G to 1e-12 on every joint kind it knows, the
same trajectories, torques and limit events as the numpy loop on Pinocchio's RNEA/ABA, and the
one MuJoCo model of all arms (delaystab.robots.mujoco_model.team) with Pinocchio's dynamics."""

import dataclasses
import re

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

import delaystab  # noqa: E402
from delaystab.model.rigid_body import Payload, RigidBody  # noqa: E402
from delaystab.robots import pinocchio_model, tree_dynamics  # noqa: E402
from delaystab.robots.urdf import planar_urdf  # noqa: E402
from delaystab.sim import rigid_body  # noqa: E402
from delaystab.spec.robot_section import robots_folder  # noqa: E402

from conftest import EXAMPLES  # noqa: E402
from test_rigid_body_loop import CROSS_CHECKED, as_urdf  # noqa: E402

LINKS = [(3.0, 0.5), (2.5, 0.4), (2.0, 0.35), (1.0, 0.2)]


def odd_joints_urdf() -> str:
    """A 4-joint arm with every joint kind of `tree_dynamics`: a revolute joint about an
    unaligned axis, a prismatic one along y (PY), one along an unaligned axis, rotated
    placements, inertia tensors with products of inertia."""
    text = planar_urdf(LINKS)
    text = text.replace('<joint name="joint2" type="revolute">',
                        '<joint name="joint2" type="prismatic">', 1)
    text = text.replace('<joint name="joint3" type="revolute">',
                        '<joint name="joint3" type="prismatic">', 1)
    axes = iter(['0 -1 0', '0 1 0', '0.6 0 0.8', '0.48 0.6 0.64'])
    parts = text.split('<axis xyz="0 -1 0"/>')
    text = parts[0] + "".join(f'<axis xyz="{next(axes)}"/>' + rest for rest in parts[1:])
    text = text.replace('rpy="0 0 0"/>\n    <axis', 'rpy="0.3 -0.2 0.5"/>\n    <axis')
    def tensor(match):                   # a rod's (0, I, I) made full and positive definite
        i = float(match.group(1))
        return (f'ixx="{0.2 * i!r}" ixy="{0.05 * i!r}" ixz="0" iyy="{i!r}" '
                f'iyz="{-0.03 * i!r}" izz="{i!r}"')
    return re.sub(r'ixx="0" ixy="0" ixz="0" iyy="([^"]+)" iyz="0" izz="[^"]+"', tensor, text)


def bodies(tmp_path):
    (tmp_path / "rods.urdf").write_text(planar_urdf(LINKS))
    (tmp_path / "odd.urdf").write_text(odd_joints_urdf())
    rods, odd = str(tmp_path / "rods.urdf"), str(tmp_path / "odd.urdf")
    out = [RigidBody(rods), RigidBody(rods, payload=Payload(1.5, (0.3, 0.01, 0.02))),
           RigidBody(rods, joints=("joint1", "joint3", "joint4"), locked=(("joint2", 0.7),)),
           RigidBody(odd)]
    folder = robots_folder()
    if folder is not None:
        out += [RigidBody(str(folder / "ur_description/urdf/ur5_robot.urdf"), "ur5",
                          payload=Payload(2.0, (0.01, 0.02, 0.05))),
                RigidBody(str(folder / "panda_description/urdf/panda.urdf"), "panda",
                          tuple(f"panda_joint{k}" for k in range(1, 8)))]
    return out


def test_tree_dynamics_are_pinocchios_to_1e_12(tmp_path):
    rng = np.random.default_rng(11)
    kinds = set()
    for body in bodies(tmp_path):
        arm = pinocchio_model.build(body, 9.81)
        kinds |= {arm.model.joints[k].shortname() for k in range(1, arm.model.njoints)}
        par = tree_dynamics.parameters(arm.model)
        n = arm.dof
        for _ in range(10):
            q, dq = rng.uniform(-2.5, 2.5, (2, n))
            M, h, G = np.zeros((n, n)), np.zeros(n), np.ones(n)
            tree_dynamics.rigid_arm_terms(0, q, dq, par, M, h, G)
            ref_M, ref_h = arm.mass_matrix(q), arm.bias(q, dq)
            assert np.abs(M - ref_M).max() <= 1e-12 * max(1.0, np.abs(ref_M).max())
            assert np.abs(h - ref_h).max() <= 1e-12 * max(1.0, np.abs(ref_h).max())
            assert not G.any()
    assert {"JointModelRevoluteUnaligned", "JointModelPY",
            "JointModelPrismaticUnaligned"} <= kinds


def test_a_joint_it_does_not_know_is_named():
    model = pin.Model()
    model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    assert "ball is a JointModelSpherical" in tree_dynamics.unsupported(model)
    with pytest.raises(ValueError):
        tree_dynamics.parameters(model)


def short(net, t_end, **initial):
    s = net.setup
    return dataclasses.replace(
        s, simulation=dataclasses.replace(s.simulation, t_end=t_end),
        initial=dataclasses.replace(s.initial, **initial) if initial else s.initial)


def same_runs(net, setup, arms):
    fast, fast_limits = rigid_body.integrate(net, setup, arms)
    ref, ref_limits = rigid_body.integrate(net, setup, arms, reference=True)
    assert np.all(np.isfinite(ref.x))
    assert np.abs(fast.x - ref.x).max() <= 1e-12
    assert np.abs(fast.aux - ref.aux).max() <= 1e-12 * max(1.0, np.abs(ref.aux).max())
    assert (fast.status == ref.status).all()
    for a, b in zip(fast_limits, ref_limits):
        assert a.steps == b.steps
        assert [(e.kind, e.agent, e.joint, e.first, e.last, e.steps) for e in a.events] == \
            [(e.kind, e.agent, e.joint, e.first, e.last, e.steps) for e in b.events]
        assert np.allclose([e.worst for e in a.events], [e.worst for e in b.events],
                           rtol=1e-9, atol=1e-9)
    return ref_limits


@pytest.mark.skipif(robots_folder() is None, reason="example-robot-data is not installed")
def test_compiled_ur5_ring_is_the_reference_run_with_its_saturation_events():
    net = delaystab.load(EXAMPLES / "ur5_ring.yaml")
    offsets = {"R1": [0.3] * 6, "R2": [-0.3] * 6, "R3": [0.2] * 6, "R4": [-0.2] * 6}
    setup = short(net, 0.1, offset=offsets)
    limits = same_runs(net, setup, rigid_body.models(net, setup))
    assert limits[0].saturated                      # the case compares saturation events


@pytest.mark.parametrize("name", CROSS_CHECKED)
def test_compiled_loop_is_the_reference_on_every_feature(name, tmp_path):
    """Measurement errors, torque and saturation disturbances, dropouts, sampled links,
    noise, pinning, both schemes, directed edges, time-varying delays, switching graphs."""
    net = delaystab.load(EXAMPLES / name)
    setup = short(net, 0.3)
    setup = as_urdf(setup, tmp_path, saturate=True)
    same_runs(net, setup, rigid_body.models(net, setup))


def test_mujoco_team_has_each_agents_pinocchio_dynamics(tmp_path):
    mujoco = pytest.importorskip("mujoco")
    from delaystab.robots import mujoco_model
    from test_mujoco_engine import full_mass
    team_bodies = bodies(tmp_path)
    team = mujoco_model.team(team_bodies, 9.81, 1e-3, ideal=True)
    assert team.model.nv == sum(pinocchio_model.build(b, 9.81).dof for b in team_bodies)
    rng = np.random.default_rng(5)
    d = team.data()
    states = []
    for i, body in enumerate(team_bodies):
        q, dq = rng.uniform(-1.2, 1.2, (2, len(team.qpos[i])))
        d.qpos[team.qpos[i]], d.qvel[team.dof[i]] = q, dq
        states.append((q, dq))
    mujoco.mj_forward(team.model, d)
    M = full_mass(team.model, d)
    for i, body in enumerate(team_bodies):
        ref = pinocchio_model.build(body, 9.81)
        q, dq = states[i]
        dof = team.dof[i]
        assert np.abs(M[np.ix_(dof, dof)] - ref.mass_matrix(q)).max() <= 1e-11
        assert np.abs(d.qfrc_bias[dof] - ref.bias(q, dq)).max() <= 1e-10
        others = np.setdiff1d(np.arange(team.model.nv), dof)
        assert not M[np.ix_(dof, others)].any()          # the arms do not touch
