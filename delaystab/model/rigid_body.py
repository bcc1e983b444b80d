"""A URDF arm of a network file's ``robot`` section, typed and frozen (`RigidBody`), and the
robots example-robot-data ships that ``robot: {model: NAME}`` names (`ROBOT_MODELS`).

Read and checked by `delaystab.spec.robot_section` (the URDF's joints by the standard
library, `delaystab.spec.urdf_file`); built into a Pinocchio model by
`delaystab.robots.pinocchio_model`; part of `delaystab.model.setup.Arm` (``body``).
Units: rad, m, kg, rad/s, N m (prismatic joints: m, m/s, N).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: the arms of example-robot-data that ``robot: {model: NAME}`` names: the URDF under the
#: package's ``robots/`` folder and the joints actuated by default (empty: every movable one;
#: grippers and fingers are locked at the URDF's neutral position)
ROBOT_MODELS = {
    "ur3": ("ur_description/urdf/ur3_robot.urdf", ()),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", ()),
    "ur10": ("ur_description/urdf/ur10_robot.urdf", ()),
    "panda": ("panda_description/urdf/panda.urdf",
              tuple(f"panda_joint{k}" for k in range(1, 8))),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", ()),
    "z1": ("z1_description/urdf/z1.urdf", tuple(f"joint{k}" for k in range(1, 7))),
    "double_pendulum": ("double_pendulum_description/urdf/double_pendulum_simple.urdf", ()),
}


@dataclass(frozen=True)
class Payload:
    """A point mass ``mass`` [kg] at ``com`` [m] (x, y, z in the frame of the last actuated
    joint, i.e. its URDF child link) added to the last link of a URDF arm."""

    mass: float
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class JointLimit:
    """A URDF joint's ``<limit>``: position [rad or m] (``lower``, ``upper``), velocity
    [rad/s or m/s] and effort [N m or N]; a missing bound is +-inf."""

    name: str
    kind: str                      # revolute | prismatic | continuous
    lower: float = -math.inf
    upper: float = math.inf
    velocity: float = math.inf
    effort: float = math.inf


@dataclass(frozen=True)
class ReachingBox:
    """What the reaching-condition estimate (`delaystab.robots.reaching`) assumes of an arm,
    the ``robot.reaching`` section: ``mass_error``, the fraction (0 <= e < 1) by which each
    body's mass and inertia in the controller's model may differ from the arm's;
    ``measurement``, the relative error of the measured positions and velocities (None: the
    largest |gain| of the file's measurement disturbances); ``velocity`` [rad/s or m/s], the
    speed box (None: the URDF's velocity limits, pi where it gives none); ``acceleration``
    [rad/s^2], the box of the commanded acceleration (None: max |q_d''| + lambda x the speed
    bound, per joint); ``eta`` [rad/s^2] >= 0, the reaching margin of s_j s_j' <= -eta |s_j|;
    ``samples``, the Sobol sample's size (a power of two)."""

    mass_error: float = 0.0
    measurement: float | None = None
    velocity: float | None = None
    acceleration: float | None = None
    eta: float = 0.0
    samples: int = 4096


@dataclass(frozen=True)
class RigidBody:
    """An arm described by a URDF (or MJCF) file, its dynamics computed by Pinocchio
    (`delaystab.robots.pinocchio_model`).

    ``urdf``: the description file's absolute path ('' when it is an example-robot-data
    ``model`` whose data is not installed: resolved when the run needs it); ``format``:
    what that file is, ``urdf`` or ``mjcf`` (MuJoCo's XML, ``robot: {mjcf: FILE}``);
    ``model``: that name, or None;
    ``joints``: the actuated joints in the URDF's order (one per network joint); ``locked``:
    (joint, position [rad or m]) of the other movable joints held fixed (those not named are
    held at the URDF's neutral position); ``payload``: a point mass on the last link;
    ``saturate``: the simulator clips each joint's torque at its URDF effort limit;
    ``limits``: the actuated joints' URDF limits (empty when the file was not read yet);
    ``reaching``: the model error and state box of the reaching estimate."""

    urdf: str
    model: str | None = None
    joints: tuple[str, ...] = ()
    locked: tuple[tuple[str, float], ...] = ()
    payload: Payload | None = None
    saturate: bool = True
    limits: tuple[JointLimit, ...] = ()
    format: str = "urdf"
    reaching: ReachingBox = ReachingBox()

    @property
    def label(self) -> str:
        """The robot in words: its model name, else the URDF's file name."""
        return self.model or self.urdf.rsplit("/", 1)[-1]
