# The line of time_varying_line.yaml with P1 pinned to the reference (K = 1): a leader-
# follower line under a time-varying delay, 0 <= tau(t) <= 0.5 s, |tau'(t)| <= 0.2.
# Pinning removes the consensus mode (A + B is nonsingular), so the time-varying criteria
# apply to the full 6-state system, without the reduction the unpinned line lacks.
# delaystab certify: certified, exit 0. The nominal 0.5 s is certified for every
# time-varying delay tau(t) in [0, h] with tau' <= 0.2 up to the search cap h = 10 s
# (Jensen + reciprocally convex combination; Wirtinger + RCC and the split two-sided
# |tau'| <= 0.2 criterion reach the cap too), and every constant delay (delay-independent
# LMI). delaystab exact (constant delays only): stable for every delay; at 0.5 s the
# spectral abscissa is -0.1198 1/s, and BL N=2 certifies the decay rate 0.1198 1/s there.
name: Pinned line of three 2-DOF agents, time-varying delay
dof: 2
agents: [P1, P2, P3]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [P1, P2], weight: 1.0}
    - {between: [P2, P3], weight: 1.0}
  pinning: {P1: 1.0}
delay: {max: 0.5, rate: 0.2}

# Read by the simulator: tau(t) within the bounds above (0.05 .. 0.45 s, |tau'| <= 0.2).
robot:
  model: planar-rods
  links: [{mass: 2.0, length: 0.5}, {mass: 1.0, length: 0.4}]
controller: {lambda: 4.0, K: 10.0, boundary_layer: 0.05}
reference:
  q_d: ["0.3*sin(t)", "0.2*sin(t)"]
initial:
  offset: {P1: 0.1, P3: -0.1}
simulation: {t_end: 10.0, dt: 0.001, tau: "0.25 + 0.2*sin(t)"}
