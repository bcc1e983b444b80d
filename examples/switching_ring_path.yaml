# Four 2-DOF agents, self-delayed (zeta' = -L_s(t) zeta(t - tau)), switching arbitrarily
# between a ring (mode 0, lambda_max(L) = 4) and a path (mode 1, lambda_max(L) = 2 + sqrt 2).
# Each mode alone (Olfati-Saber & Murray 2004: consensus iff tau < pi / (2 lambda_max)):
# `delaystab exact` gives the margins pi/8 = 0.3926991 s (ring) and pi/(4 + 2 sqrt 2) =
# 0.4600756 s (path), about four times the delay 0.1 s, and the spectral abscissae -2.5917
# and -0.62347 1/s, so a common Lyapunov-Krasovskii functional over the two modes plausibly
# exists (at tau = 0, V = |disagreement|^2 is one: both L are positive definite on the same
# disagreement subspace). `delaystab certify` finds it: for every switching signal the
# disagreement converges to 0 for every constant delay in [0, 0.38598543] s (Bessel-Legendre
# N=2; Jensen 0.3425614, Wirtinger 0.38526976). The simulation switches at random (seed 7), each
# graph held 0.3-0.6 s (33 switches in 15 s), and the arms synchronise: max_i |q_i - mean q|
# falls from 0.15 rad to 4e-7 (linear error DDE) / 1.4e-5 (nonlinear arms) at t = 5 s and to
# 7e-15 / 5e-13 at t = 15 s.
name: Ring and path of four 2-DOF agents, switching arbitrarily
dof: 2
agents: [R1, R2, R3, R4]
coupling:
  scheme: self-delayed
  modes:
    - edges:                                  # mode 0: the ring
        - {between: [R1, R2], weight: 1.0}
        - {between: [R2, R3], weight: 1.0}
        - {between: [R3, R4], weight: 1.0}
        - {between: [R4, R1], weight: 1.0}
    - edges:                                  # mode 1: the path
        - {between: [R1, R2], weight: 1.0}
        - {between: [R2, R3], weight: 1.0}
        - {between: [R3, R4], weight: 1.0}
  switching: arbitrary
delay:
  tau: 0.1

# Read by the simulator: four light 2-link arms tracking a slow reference.
robot:
  model: planar-rods
  links: [{mass: 1.0, length: 0.3}, {mass: 0.5, length: 0.25}]
controller: {lambda: 3.0, K: 8.0, boundary_layer: 0.02}
reference:
  q_d: ["0.4*sin(0.5*t)", "0.2*sin(0.5*t)"]
initial:
  offset: {R1: 0.2, R2: -0.1, R3: 0.0, R4: 0.1}
simulation:
  t_end: 15.0
  dt: 0.001
  switching: {signal: random, dwell: 0.3, seed: 7}
