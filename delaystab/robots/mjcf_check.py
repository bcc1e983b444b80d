"""An MJCF arm's Pinocchio model checked against MuJoCo's reading of the same file.

Pinocchio's MJCF parser (``buildModelFromMJCF``) and MuJoCo's compiler read one file twice;
where they could read it differently (default classes, orientations, inertia from geoms,
compiler options, a joint's reference position), the two mass matrices or gravity torques
differ. Before an MJCF arm runs, M(q) [kg m^2 or kg] of both (MuJoCo's without its armature,
which Pinocchio's model leaves to the engine) and G(q) [N m or N] (gravity as the robot
section gives it) are compared at `CONFIGURATIONS` configurations: q = 0 and points spread over the joint box
(a scrambled Sobol sequence of fixed seed; an unbounded joint spans [-pi, pi] rad or [-1,
1] m). They must agree to `TOLERANCE` x (1 + max |M|) and x (1 + max |G|); else the arm is
refused in one line that names the largest difference, its entry and its configuration.
Without MuJoCo (the mujoco extra) an MJCF arm is refused: the check cannot be made.
"""

from __future__ import annotations

import numpy as np

from ..errors import SpecError
from . import mujoco_model

#: the relative tolerance of the comparison (both are exact to round-off, about 1e-15)
TOLERANCE = 1e-9
#: configurations compared (q = 0 and a Sobol sample of the joint box)
CONFIGURATIONS = 8


def configurations(lower, upper, count: int = CONFIGURATIONS) -> np.ndarray:
    """``count`` configurations [rad or m]: q = 0 (clipped into the box), then a scrambled
    Sobol sample (seed 0) of the box [lower, upper] (infinite bounds: +-pi)."""
    from scipy.stats import qmc
    lo = np.where(np.isfinite(lower), lower, -np.pi)
    hi = np.where(np.isfinite(upper), upper, np.pi)
    zero = np.clip(np.zeros(len(lo)), lo, hi)
    m = max(int(np.ceil(np.log2(max(count - 1, 1)))), 0)
    sample = qmc.Sobol(len(lo), scramble=True, seed=0).random_base2(m)
    return np.vstack([zero, lo + sample * (hi - lo)])[:count]


def mass_matrix(mj, model, data, qpos, dof, q) -> np.ndarray:
    """MuJoCo's dense M(q) of the joints at ``qpos``/``dof`` (``data`` keeps the forward
    pass at q and zero speed: ``data.qfrc_bias`` is then G(q))."""
    data.qpos[qpos] = q
    data.qvel[:] = 0.0
    mj.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    try:
        mj.mj_fullM(model, data, M)                 # MuJoCo 4: (m, d, M)
    except TypeError:
        mj.mj_fullM(model, M, data.qM)
    return M[np.ix_(dof, dof)]


def checked(body, rigid, gravity: float, *, file: str | None = None):
    """``rigid`` (the `delaystab.robots.pinocchio_model.RigidModel` of the MJCF arm
    ``body``) when MuJoCo's M(q) agrees with it (module docstring); else a `SpecError`."""
    try:
        import mujoco as mj
    except ImportError:
        raise SpecError("an MJCF arm needs the mujoco extra too (Pinocchio's reading of the "
                        f"file is checked against MuJoCo's): {mujoco_model.EXTRA}", file=file,
                        key="robot.mjcf") from None
    arm = mujoco_model.build(body, gravity, 1e-3, ideal=True, file=file)
    data = arm.data()
    worst = (0.0, None, None, None)
    for q in configurations(rigid.lower, rigid.upper):
        M = rigid.mass_matrix(q)
        diff = np.abs(mass_matrix(mj, arm.model, data, arm.qpos, arm.dof, q) - M)
        k = np.unravel_index(int(np.argmax(diff)), diff.shape)
        G = rigid.gravity(q)
        dG = np.abs(np.array(data.qfrc_bias)[arm.dof] - G)
        found = [(diff[k] / (1.0 + np.abs(M).max()), f"M[{rigid.joints[k[0]]}, "
                  f"{rigid.joints[k[1]]}]", "1 + max |M|"),
                 (dG.max() / (1.0 + np.abs(G).max()), f"G[{rigid.joints[int(np.argmax(dG))]}]",
                  "1 + max |G|")]
        for value, entry, scale in found:
            if value > worst[0]:
                worst = (value, entry, scale, q)
    if worst[0] > TOLERANCE:
        value, entry, scale, q = worst
        what = "mass matrices" if entry.startswith("M") else "gravity torques"
        raise SpecError(
            f"MJCF {body.urdf}: Pinocchio and MuJoCo read different {what}: {entry} differs "
            f"by {value:.3g} (relative to {scale}; tolerance {TOLERANCE:g}) at q = "
            f"[{', '.join(f'{x:.4g}' for x in q)}]", file=file, key="robot.mjcf")
    return rigid
