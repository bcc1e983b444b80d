"""A URDF or MJCF arm (`delaystab.model.setup.RigidBody`) as a Pinocchio model, and its
dynamics.

Pinocchio (J. Carpentier et al., "The Pinocchio C++ library", IEEE/SICE SII 2019) builds the
kinematic tree from the URDF (or the MJCF: ``buildModelFromMJCF``, its armature set to 0 and
its limits those `delaystab.spec.mjcf_file` read, its M(q) checked against MuJoCo's by
`delaystab.robots.mjcf_check`); the joints that are not actuated are locked at their given
positions or the URDF's neutral one (``buildReducedModel``: their bodies merge into their
parents), a payload is a point mass added to the last actuated joint's body, gravity is
g along -z. The terms of the manipulator equation M(q) q'' + C(q, q') q' + G(q) = u
(seed eq. 6) are then Pinocchio's: M by the composite rigid body algorithm (CRBA), C q' + G
and the inverse dynamics M a + C q' + G by the recursive Newton-Euler algorithm (RNEA), the
forward dynamics q'' = M^-1 (u - C q' - G) by the articulated body algorithm (ABA)
(R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, ch. 5-7). Units: rad,
rad/s, rad/s^2, N m (prismatic joints: m, m/s, N).

Pinocchio is imported here on first use (`pinocchio`); without it the one-line `SpecError`
says to install the robots extra.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from ..model.rigid_body import RigidBody
from . import mjcf_check

#: what to install for URDF arms
EXTRA = "pip install 'delaystab[robots]'"


def pinocchio(what: str = "a URDF arm", *, file: str | None = None):
    """The ``pinocchio`` module; a `SpecError` "WHAT needs the robots extra: ..." (exit 2)
    when it is not installed."""
    try:
        import pinocchio as pin
    except ImportError:
        raise SpecError(f"{what} needs the robots extra: {EXTRA}", file=file,
                        key="robot") from None
    return pin


@dataclass(frozen=True, eq=False)
class RigidModel:
    """The Pinocchio model of one URDF arm (actuated joints only) and its data.

    ``joints``: the actuated joints' names in order; ``lower``, ``upper`` [rad], ``velocity``
    [rad/s], ``effort`` [N m]: their limits as Pinocchio read them from the URDF (+-inf where
    the URDF gives none)."""

    model: object
    data: object
    joints: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray

    @property
    def dof(self) -> int:
        return len(self.joints)

    def mass_matrix(self, q) -> np.ndarray:
        """M(q) [kg m^2], symmetric (CRBA fills the upper triangle)."""
        import pinocchio as pin
        M = np.array(pin.crba(self.model, self.data, np.asarray(q, float)))
        return np.triu(M) + np.triu(M, 1).T

    def coriolis(self, q, dq) -> np.ndarray:
        """C(q, q') [kg m^2/s], Pinocchio's factorisation (M' - 2 C skew-symmetric)."""
        import pinocchio as pin
        return np.array(pin.computeCoriolisMatrix(self.model, self.data, np.asarray(q, float),
                                                  np.asarray(dq, float)))

    def gravity(self, q) -> np.ndarray:
        """G(q) [N m]."""
        import pinocchio as pin
        return np.array(pin.computeGeneralizedGravity(self.model, self.data,
                                                      np.asarray(q, float)))

    def bias(self, q, dq) -> np.ndarray:
        """C(q, q') q' + G(q) [N m] (RNEA at zero acceleration)."""
        import pinocchio as pin
        return np.array(pin.nonLinearEffects(self.model, self.data, np.asarray(q, float),
                                             np.asarray(dq, float)))

    def inverse(self, q, dq, ddq) -> np.ndarray:
        """M(q) q'' + C(q, q') q' + G(q) [N m] (RNEA)."""
        import pinocchio as pin
        return np.array(pin.rnea(self.model, self.data, np.asarray(q, float),
                                 np.asarray(dq, float), np.asarray(ddq, float)))

    def forward(self, q, dq, u) -> np.ndarray:
        """q'' = M^-1 (u - C q' - G) [rad/s^2] (ABA)."""
        import pinocchio as pin
        return np.array(pin.aba(self.model, self.data, np.asarray(q, float),
                                np.asarray(dq, float), np.asarray(u, float)))


def build(body: RigidBody, gravity: float = 9.81, *, file: str | None = None) -> RigidModel:
    """The `RigidModel` of ``body`` with gravity ``gravity`` [m/s^2] along -z; bad input
    (no extra, a URDF Pinocchio refuses, joints that do not match) is a `SpecError` naming
    ``file`` (the network file)."""
    pin = pinocchio(f"robot {body.label}", file=file)
    if not body.urdf:
        raise SpecError(f"robot model {body.model} needs the robots extra (example-robot-data "
                        f"ships it): {EXTRA}", file=file, key="robot.model")
    kind = body.format.upper()
    try:
        if body.format == "mjcf":
            full = pin.buildModelFromMJCF(body.urdf)
            full.armature[:] = 0.0        # MuJoCo's armature is the engine's (see mjcf_check)
        else:
            full = pin.buildModelFromUrdf(body.urdf)
    except (RuntimeError, ValueError, OSError) as err:
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise SpecError(f"{kind} {body.urdf}: Pinocchio cannot build it ({first})", file=file,
                        key="robot") from None
    names = [full.names[k] for k in range(1, full.njoints)]
    missing = [j for j in body.joints if j not in names]
    if missing:
        raise SpecError(f"URDF {body.urdf} has no joint {missing[0]!r}", file=file,
                        key="robot.joints")
    joints = body.joints or tuple(names)
    q_ref = pin.neutral(full)
    locked = dict(body.locked)
    lock = []
    for k, name in enumerate(names, start=1):
        if name in joints:
            continue
        lock.append(k)
        if name in locked:
            jm = full.joints[k]
            if jm.nq == 1:
                q_ref[jm.idx_q] = locked[name]
            elif jm.nq == 2:                  # a continuous joint: (cos, sin)
                q_ref[jm.idx_q:jm.idx_q + 2] = np.cos(locked[name]), np.sin(locked[name])
    try:
        model = pin.buildReducedModel(full, lock, q_ref) if lock else full
    except (RuntimeError, ValueError) as err:
        raise SpecError(f"URDF {body.urdf}: Pinocchio cannot lock the joints not actuated "
                        f"({str(err).strip().splitlines()[0]})", file=file,
                        key="robot.joints") from None
    order = tuple(model.names[k] for k in range(1, model.njoints))
    if order != tuple(joints) or model.nq != len(joints) or model.nv != len(joints):
        raise SpecError(f"URDF {body.urdf}: the actuated joints {', '.join(joints)} do not "
                        f"give one coordinate each in that order (Pinocchio: "
                        f"{', '.join(order)}, nq {model.nq})", file=file, key="robot.joints")
    if body.payload is not None:
        last = model.getJointId(joints[-1])
        model.inertias[last] = model.inertias[last] + pin.Inertia(
            float(body.payload.mass), np.array(body.payload.com, dtype=float), np.zeros((3, 3)))
    model.gravity = pin.Motion(np.array([0.0, 0.0, -float(gravity)]), np.zeros(3))

    def bound(values, default):
        a = np.array(values, dtype=float)
        return np.where(np.isfinite(a) & (np.abs(a) < 1e300), a, default)
    if body.format == "mjcf":        # the limits as delaystab.spec.mjcf_file read them
        return mjcf_check.checked(body, RigidModel(
            model, model.createData(), tuple(joints),
            *(np.array([getattr(lim, f) for lim in body.limits], dtype=float)
              for f in ("lower", "upper", "velocity", "effort"))), gravity, file=file)
    return RigidModel(model, model.createData(), tuple(joints),
                      bound(model.lowerPositionLimit, -np.inf),
                      bound(model.upperPositionLimit, np.inf),
                      bound(model.velocityLimit, np.inf), bound(model.effortLimit, np.inf))
