"""Real robot arms: URDF (or MJCF) models whose dynamics Pinocchio computes (the ``robots`` extra).

- `urdf`: URDF text of the planar link-table arms (`planar_urdf`), for cross-checks;
- `pinocchio_model`: a `RigidBody` (`delaystab.model.setup`) built into a Pinocchio model
  (actuated joints, locked ones, payload, gravity) and its M, C, G, RNEA and ABA;
- `limits`: what a run records of its actuator saturation and joint-limit violations;
- `mujoco_model`: the same arm as a MuJoCo model, the second physics engine (the mujoco
  extra, ``simulate --engine mujoco``);
- `mjcf_check`: an MJCF arm's Pinocchio M(q) checked against MuJoCo's;
- `reaching`: the reaching condition's gain estimate over the joint box (never a proof).

Pinocchio (PyPI ``pin``) and example-robot-data are imported on first use only
(`pinocchio_model.pinocchio`): loading a network file never imports them, and a missing
extra is one line, ``... needs the robots extra: pip install 'delaystab[robots]'``.
"""
