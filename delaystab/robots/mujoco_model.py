"""A URDF or MJCF arm (`delaystab.model.rigid_body.RigidBody`) as a MuJoCo model: the
second, independent physics engine of `delaystab simulate --engine mujoco`.

An MJCF arm (``robot: {mjcf: FILE}``) is MuJoCo's own format: MuJoCo reads the file itself
(``MjSpec.from_file``, so its assets resolve), with its geoms' collisions turned off and its
keyframes dropped; its joints' damping, armature, friction loss and range stay (``ideal``
removes them). A URDF arm is prepared as follows.

MuJoCo (E. Todorov, T. Erez and Y. Tassa, "MuJoCo: A physics engine for model-based
control", IROS 2012; PyPI ``mujoco``) compiles the URDF itself. Before that, the URDF is
prepared here:

- its ``<visual>`` and ``<collision>`` elements are removed (the arms do not touch anything,
  and MuJoCo cannot read every mesh format a URDF names);
- each joint that is not actuated becomes a fixed joint, its locked position folded into
  the joint's origin (a rotation about the axis, or a shift along it);
- a payload is a point mass added to the body of the last actuated joint, after
  compilation (mass, centre of mass and inertia tensor combined by the parallel-axis
  theorem);
- gravity is g along -z. The integrator is MuJoCo's RK4 at the run's step.

MuJoCo keeps what the URDF says of the joints' dynamics (``<dynamics damping friction>``:
damping and dry friction) and their position limits (joint stops), as a physics engine
would. ``ideal=True`` removes them (damping, armature, friction loss, stiffness, stops), so
the engine solves the same equations as Pinocchio (`delaystab.robots.pinocchio_model`).
MuJoCo is imported on first use (`mujoco`); without it the one-line `SpecError` names the
extra to install.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from ..model.rigid_body import RigidBody

#: what to install for ``--engine mujoco``
EXTRA = "pip install 'delaystab[mujoco]'"


def mujoco(*, file: str | None = None):
    """The ``mujoco`` module; a `SpecError` "... needs the mujoco extra: ..." (exit 2) when it
    is not installed."""
    try:
        import mujoco as mj
    except ImportError:
        raise SpecError(f"the MuJoCo engine needs the mujoco extra: {EXTRA}", file=file,
                        key="--engine") from None
    return mj


@dataclass(frozen=True, eq=False)
class MujocoArm:
    """One compiled MuJoCo model of a URDF arm: ``model``, and ``qpos``/``dof`` the MuJoCo
    addresses of the actuated joints in the network's order."""

    model: object
    joints: tuple[str, ...]
    qpos: np.ndarray
    dof: np.ndarray

    def data(self):
        """A fresh ``MjData`` of the model."""
        import mujoco as mj
        return mj.MjData(self.model)


def _rotation(axis, angle) -> np.ndarray:
    """The rotation matrix of ``angle`` [rad] about the unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def _rpy_matrix(r, p, y) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(y) Ry(p) Rx(r)."""
    return (_rotation((0, 0, 1), y) @ _rotation((0, 1, 0), p) @ _rotation((1, 0, 0), r))


def _matrix_rpy(R) -> tuple[float, float, float]:
    """The roll, pitch, yaw of a rotation matrix (the inverse of `_rpy_matrix`)."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if abs(math.cos(pitch)) < 1e-12:             # gimbal lock: put everything in roll
        return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def _numbers(text, default):
    return [float(v) for v in text.split()] if text else list(default)


def prepared_urdf(body: RigidBody, text: str) -> str:
    """The URDF text for MuJoCo (module docstring): no geometry, the joints that are not
    actuated fixed at their locked positions (the URDF's neutral, 0, when not given)."""
    root = ET.fromstring(text)
    for link in root.findall("link"):
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                link.remove(el)
    locked = dict(body.locked)
    movable = [j.get("name") for j in root.findall("joint")
               if j.get("type") in ("revolute", "continuous", "prismatic")]
    actuated = set(body.joints or movable)          # none given: every movable joint
    for joint in root.findall("joint"):
        name, kind = joint.get("name"), joint.get("type")
        if kind not in ("revolute", "continuous", "prismatic") or name in actuated:
            continue
        value = locked.get(name, 0.0)
        origin = joint.find("origin")
        if origin is None:
            origin = ET.SubElement(joint, "origin")
        xyz = np.array(_numbers(origin.get("xyz"), (0, 0, 0)))
        R = _rpy_matrix(*_numbers(origin.get("rpy"), (0, 0, 0)))
        axis_el = joint.find("axis")
        axis = _numbers(None if axis_el is None else axis_el.get("xyz"), (1, 0, 0))
        if kind == "prismatic":
            xyz = xyz + R @ (np.asarray(axis) / np.linalg.norm(axis) * value)
        else:
            R = R @ _rotation(axis, value)
        origin.set("xyz", " ".join(repr(float(v)) for v in xyz))
        origin.set("rpy", " ".join(repr(float(v)) for v in _matrix_rpy(R)))
        joint.set("type", "fixed")
    for el in root.findall("mujoco"):
        root.remove(el)
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", {"discardvisual": "true", "fusestatic": "true",
                                          "boundinertia": "1e-12"})
    return ET.tostring(root, encoding="unicode")


def _add_point_mass(mj, model, body_id: int, mass: float, com) -> None:
    """Add a point mass [kg] at ``com`` [m] (body frame) to a compiled body (parallel axes)."""
    m0 = float(model.body_mass[body_id])
    c0 = np.array(model.body_ipos[body_id], dtype=float)
    R0 = np.zeros(9)
    mj.mju_quat2Mat(R0, np.array(model.body_iquat[body_id], dtype=float))
    R0 = R0.reshape(3, 3)
    I0 = R0 @ np.diag(model.body_inertia[body_id]) @ R0.T     # about c0, in the body frame
    cp = np.asarray(com, dtype=float)
    total = m0 + mass
    c = (m0 * c0 + mass * cp) / total

    def shift(m, d):
        return m * (d @ d * np.eye(3) - np.outer(d, d))
    inertia = I0 + shift(m0, c0 - c) + shift(mass, cp - c)
    values, vectors = np.linalg.eigh(inertia)
    if np.linalg.det(vectors) < 0:
        vectors[:, 0] = -vectors[:, 0]
    quat = np.zeros(4)
    mj.mju_mat2Quat(quat, vectors.reshape(-1))
    model.body_mass[body_id] = total
    model.body_ipos[body_id] = c
    model.body_inertia[body_id] = np.maximum(values, 0.0)
    model.body_iquat[body_id] = quat


def _spec(mj, body: RigidBody, file):
    """An ``MjSpec`` of ``body``: its prepared URDF (`prepared_urdf`), or its MJCF read by
    MuJoCo from its file (so its assets resolve) with every geom's collisions off and its
    keyframes removed (they size the state of one arm, not of the team)."""
    kind = body.format.upper()
    try:
        if body.format != "mjcf":
            return mj.MjSpec.from_string(_text(body, file))
        spec = mj.MjSpec.from_file(body.urdf)
        for geom in spec.geoms:
            geom.contype = geom.conaffinity = 0
        for key in list(spec.keys):
            spec.delete(key)
        return spec
    except ValueError as err:
        raise SpecError(f"{kind} {body.urdf}: MuJoCo cannot build it ({_first(err)})",
                        file=file, key="robot") from None


def _text(body: RigidBody, file) -> str:
    """The prepared URDF of ``body`` (`prepared_urdf`), or the one-line `SpecError`."""
    if not body.urdf:
        raise SpecError(f"robot model {body.model} needs the robots extra (example-robot-data "
                        "ships it): pip install 'delaystab[robots]'", file=file,
                        key="robot.model")
    try:
        with open(body.urdf, encoding="utf-8") as fh:
            return prepared_urdf(body, fh.read())
    except (OSError, ValueError, ET.ParseError) as err:
        raise SpecError(f"URDF {body.urdf}: MuJoCo cannot build it ({_first(err)})", file=file,
                        key="robot") from None


def _first(err) -> str:
    return str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__


def _settle(mj, model, gravity: float, dt: float, ideal: bool) -> None:
    """Gravity [m/s^2] along -z, RK4 at the step ``dt`` [s]; ``ideal``: no damping, armature,
    friction loss, stiffness or stops."""
    model.opt.gravity[:] = (0.0, 0.0, -float(gravity))
    model.opt.timestep = float(dt)
    model.opt.integrator = mj.mjtIntegrator.mjINT_RK4
    if ideal:
        for field in ("dof_damping", "dof_armature", "dof_frictionloss", "jnt_stiffness"):
            getattr(model, field)[:] = 0.0
        model.jnt_limited[:] = 0


def _joint_ids(model, body: RigidBody, names, prefix: str, file) -> list[int]:
    """The MuJoCo joint ids of ``body``'s actuated joints (``names``: its movable joints)."""
    joints = body.joints or tuple(names)
    if sorted(names) != sorted(joints):
        raise SpecError(f"URDF {body.urdf}: MuJoCo's movable joints ({', '.join(names)}) are "
                        f"not the actuated ones ({', '.join(joints)})", file=file,
                        key="robot.joints")
    return [int(model.joint(prefix + j).id) for j in joints]


def build(body: RigidBody, gravity: float, dt: float, *, ideal: bool = False,
          file: str | None = None) -> MujocoArm:
    """The `MujocoArm` of ``body`` (gravity [m/s^2] along -z, RK4 at the step ``dt`` [s]);
    ``ideal``: without the joints' damping, friction, armature, stiffness and stops."""
    mj = mujoco(file=file)
    spec = _spec(mj, body, file)
    try:
        model = spec.compile()
    except ValueError as err:
        raise SpecError(f"{body.format.upper()} {body.urdf}: MuJoCo cannot build it "
                        f"({_first(err)})", file=file, key="robot") from None
    names = [model.joint(k).name for k in range(model.njnt)]
    ids = _joint_ids(model, body, names, "", file)
    _settle(mj, model, gravity, dt, ideal)
    if body.payload is not None:
        _add_point_mass(mj, model, int(model.jnt_bodyid[ids[-1]]), body.payload.mass,
                        body.payload.com)
        mj.mj_setConst(model, mj.MjData(model))
    return MujocoArm(model, tuple(body.joints or names),
                     np.array([model.jnt_qposadr[k] for k in ids]),
                     np.array([model.jnt_dofadr[k] for k in ids]))


@dataclass(frozen=True, eq=False)
class MujocoTeam:
    """One compiled MuJoCo model holding every agent's arm (agent i's bodies and joints
    named ``agent{i}/...``): ``qpos``, ``dof``: per agent, the addresses of its actuated
    joints in the network's order."""

    model: object
    qpos: tuple
    dof: tuple

    def data(self):
        """A fresh ``MjData`` of the model."""
        import mujoco as mj
        return mj.MjData(self.model)


def team(bodies, gravity: float, dt: float, *, ideal: bool = False,
         file: str | None = None) -> MujocoTeam:
    """The `MujocoTeam` of the agents' arms ``bodies`` (one `RigidBody` each, in the
    network's agent order): each prepared URDF (`prepared_urdf`) read into an ``MjSpec`` and
    attached to one world at the origin (the arms have no geometry, so nothing collides),
    then compiled once; gravity, step and ``ideal`` as for `build`."""
    mj = mujoco(file=file)
    world = mj.MjSpec()
    world.compiler.boundinertia = 1e-12
    movable = []
    for i, body in enumerate(bodies):
        child = _spec(mj, body, file)
        movable.append([j.name for j in child.joints])
        world.attach(child, prefix=f"agent{i}/", frame=world.worldbody.add_frame())
    try:
        model = world.compile()
    except ValueError as err:
        urdfs = ", ".join(dict.fromkeys(b.urdf for b in bodies))
        raise SpecError(f"{urdfs}: MuJoCo cannot build the arms' model ({_first(err)})",
                        file=file, key="robot") from None
    ids = [_joint_ids(model, body, names, f"agent{i}/", file)
           for i, (body, names) in enumerate(zip(bodies, movable))]
    _settle(mj, model, gravity, dt, ideal)
    payloads = [(i, body.payload) for i, body in enumerate(bodies) if body.payload is not None]
    for i, payload in payloads:
        _add_point_mass(mj, model, int(model.jnt_bodyid[ids[i][-1]]), payload.mass, payload.com)
    if payloads:
        mj.mj_setConst(model, mj.MjData(model))
    return MujocoTeam(model, tuple(np.array([model.jnt_qposadr[k] for k in row]) for row in ids),
                      tuple(np.array([model.jnt_dofadr[k] for k in row]) for row in ids))
