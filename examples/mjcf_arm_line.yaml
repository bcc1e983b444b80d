# Three 3-joint arms described in MJCF (MuJoCo's format, examples/three_link_arm.xml; dynamics
# by Pinocchio, which reads the same file: pip install 'delaystab[robots,mujoco]') on a line
# with delays 0.2 and 0.3 s, R1 pinned to the reference; R3 carries a 0.5 kg payload.
# delaystab certify: certified, exit 0: the explicit LaSalle certificate proves convergence for
# every constant delay; delaystab exact agrees (abscissa -0.2326 1/s at the nominal delays).
# delaystab validate: agree, exit 0: at tau = 0.3, 1.5 and 3 s the full loop decays at -0.2326,
# -0.08564, -0.04769 1/s, as predicted (about 60 s); --engine mujoco: agree, exit 0, -0.2326,
# -0.08564, -0.04769 1/s (about 200 s on a loaded 2-core machine).
# Saturation check (delaystab simulate, 5 s): no torque reaches its limit (peak |u| per joint
# 11.2, 27.2, 7.3 N m, R3's, against the motors' 60, 60, 30) and every joint stays in range.
# Reaching estimate (simulate prints it, robot.reaching: 10 % mass and inertia error, 2 %
# measurement error; an estimate, never a proof): K = 20 is not enough, K >= 90.3 (4.51 x)
# at 4096 samples; delaystab design mjcf_arm_line.yaml --reaching --out designed.yaml writes
# K = 1.5 x that.
name: Three MJCF arms on a line, R1 pinned, R3 carrying 0.5 kg
dof: 3
agents: [R1, R2, R3]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [R1, R2], weight: 2.0, tau: 0.2}     # [s]
    - {between: [R2, R3], weight: 2.0, tau: 0.3}
  pinning: {R1: 2.0}

# Read by the simulator: every joint of the MJCF has a <motor>; its ctrlrange (60, 60, 30 N m)
# is the effort limit, its joint ranges the position limits.
robot:
  mjcf: three_link_arm.xml
  reaching: {mass_error: 0.1, measurement: 0.02}   # the reaching estimate's model error
  overrides:
    R3: {payload: {mass: 0.5, com: [0.3, 0.0, 0.0]}}   # [kg], [m] in the elbow's body frame
controller: {lambda: 5.0, K: 20.0, boundary_layer: 0.05}
reference:
  q_d: ["0.4*sin(0.5*t)", "-0.3 + 0.2*sin(0.5*t)", "0.8 - 0.2*sin(0.5*t)"]
initial:
  offset: {R1: 0.05, R2: -0.05, R3: 0.03}
simulation: {t_end: 5.0, dt: 0.001}
