# A leader broadcasting one way to three followers (issue 18: edges {from: hub, to: f}),
# self-delayed scheme: each follower compares its own delayed position with the hub's,
# zeta_f' = -W (zeta_f(t - tau) - zeta_hub(t - tau)); the hub listens to no one, so
# zeta_hub' = 0 and the hub is the root of the directed spanning tree (consensus on the
# hub's error; zero root of multiplicity n = 2). The disagreements y_f = zeta_f - zeta_hub
# obey y_f' = -W y_f(t - tau) joint by joint: with W = diag(2, 1) the fastest joint loses
# stability at tau = pi / (2 * 2) = 0.7854 s (Hayes), the delay margin of the file.
# delaystab certify: the invariant disagreement subspace, range(L) = the kernel of L's left
# null vectors, is oblique to the consensus subspace; certify reduces on it (the kernel proves
# the reduction exactly) and certifies [0, 0.78537816] s (Bessel-Legendre N=2) against the
# exact pi/4; validate checks both in the time domain.
name: One-way star of four 2-DOF agents (self-delayed)
dof: 2
agents: [hub, f1, f2, f3]
coupling:
  scheme: self-delayed         # zeta2_i = sum_j Lambda_ij (q_i(t - tau) - q_j(t - tau))
  edges:
    - {from: hub, to: f1, weight: [2.0, 1.0]}
    - {from: hub, to: f2, weight: [2.0, 1.0]}
    - {from: hub, to: f3, weight: [2.0, 1.0]}
delay:
  tau: 0.4                     # [s]

# Read by the simulator: light 2-link arms tracking a slow reference.
robot:
  model: planar-rods
  links: [{mass: 1.0, length: 0.3}, {mass: 0.5, length: 0.25}]
controller: {lambda: 3.0, K: 8.0, boundary_layer: 0.02}
reference:
  q_d: ["0.4*sin(0.5*t)", "0.2*sin(0.5*t)"]
initial:
  offset: {hub: 0.1, f1: 0.2, f2: -0.1, f3: 0.0}
simulation: {t_end: 8.0, dt: 0.001}
