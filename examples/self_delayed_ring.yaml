# Six agents on a ring, every agent delaying its own data as much as its neighbours'
# (self-delayed scheme): zeta' = -L zeta(t - tau). Olfati-Saber & Murray (2004): consensus
# iff tau < pi / (2 lambda_max(L)); here lambda_max(L) = 4, so the margin is pi/8 = 0.3927 s.
# delaystab certify: certified, exit 0 (nominal 0.3 s), on the exact 10-state disagreement
# dynamics: Bessel-Legendre N=2 certifies [0, 0.3926894] against the exact pi/8 = 0.3926991
# (the slowest example: the table takes minutes).
name: Self-delayed ring of six 2-DOF agents
dof: 2
agents: [A1, A2, A3, A4, A5, A6]
coupling:
  scheme: self-delayed
  edges:
    - {between: [A1, A2], weight: 1.0}
    - {between: [A2, A3], weight: 1.0}
    - {between: [A3, A4], weight: 1.0}
    - {between: [A4, A5], weight: 1.0}
    - {between: [A5, A6], weight: 1.0}
    - {between: [A6, A1], weight: 1.0}
delay:
  tau: 0.3

# Read by the simulator: six light 2-link arms tracking a slow reference.
robot:
  model: planar-rods
  links: [{mass: 1.0, length: 0.3}, {mass: 0.5, length: 0.25}]
controller: {lambda: 3.0, K: 8.0, boundary_layer: 0.02}
reference:
  q_d: ["0.4*sin(0.5*t)", "0.2*sin(0.5*t)"]
initial:
  offset: {A1: 0.2, A2: -0.1, A3: 0.0, A4: 0.1, A5: -0.2, A6: 0.05}
simulation: {t_end: 15.0, dt: 0.001}
