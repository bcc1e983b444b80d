# A heterogeneous team: three UR5 arms (example-robot-data's URDF, dynamics by Pinocchio: pip
# install 'delaystab[robots]'), the same six joints, carrying 0, 1 and 2 kg; U1 pinned to the
# reference, a triangle of links with delays 0.25, 0.25 and 0.4 s.
# delaystab certify: certified, exit 0: the explicit LaSalle certificate proves every constant
# delay (about 4 s); the payloads change the arms, not the error DDE.
# delaystab validate: agree, exit 0: at tau = 0.4, 2 and 4 s the full loop of the three UR5s
# decays at -0.14736, -0.04947, -0.02699 1/s, the exact abscissae to five digits (about 64 s).
# validate --engine mujoco (MuJoCo moving the arms, pip install 'delaystab[mujoco]'): agree,
# exit 0, full loop -0.14737, -0.04947, -0.02699 1/s (about 122 s).
# Saturation check (delaystab simulate, 10 s, about 3 s of integration): no torque reaches its
# URDF effort limit (peak |u| U1 85.2, U2 85.1, U3 124.1 N m; shoulder_lift_joint's limit is
# 150) and every joint stays within its position and velocity limits. With 3 kg at
# (0.02, 0, 0.08) m on U3 its shoulder_lift_joint and wrist_1_joint saturate in the first
# 2-4 ms, and simulate lists those events.
name: Three UR5 arms carrying different payloads (0, 1 and 2 kg), one pinned
dof: 6
agents: [U1, U2, U3]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [U1, U2], weight: 2.0, tau: 0.25}    # [s]
    - {between: [U2, U3], weight: 2.0, tau: 0.25}
    - {between: [U1, U3], weight: 1.0, tau: 0.4}
  pinning: {U1: 1.0}

# Read by the simulator: the UR5 of example-robot-data, the same six joints on every agent,
# torques clipped at the URDF's effort limits; each agent's own payload on its last link.
robot:
  model: ur5
  overrides:
    U2: {payload: {mass: 1.0, com: [0.0, 0.0, 0.05]}}   # [kg], [m] in wrist_3_joint's frame
    U3: {payload: {mass: 2.0, com: [0.01, 0.0, 0.05]}}
controller: {lambda: 5.0, K: 20.0, boundary_layer: 0.05}
reference:
  q_d: ["0.3*sin(0.4*t)", "-1.7 + 0.2*sin(0.4*t)", "1.4", "-1.3", "-1.57", "0"]
initial:
  offset: {U1: 0.04, U2: -0.03, U3: 0.02}
simulation: {t_end: 10.0, dt: 0.001}
