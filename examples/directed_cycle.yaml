# Three 3-DOF arms (the seed's Table 1 robots) on a directed cycle, cross-coupled SMC:
# R2 uses R1's delayed position, R3 uses R2's, R1 uses R3's (edges {from: Rj, to: Ri},
# Lambda_ij = W; issue 18). No agent is pinned, on purpose: the directed cycle has a
# directed spanning tree (any agent is a root), so the consensus zero root has multiplicity
# exactly n = 3 and the file shows a directed graph's consensus mode; one pinned agent
# would remove that mode (the network would then track q_d). The coupling is not
# symmetric: A = -D (the in-degree blocks), B = the one-way adjacency; the disagreement
# subspace (the range of L) is oblique to the consensus subspace. With one weight per arc
# the characteristic equation is (s + w)^3 = w^3 e^{-3 s tau} per joint; |s + w| > w on the
# imaginary axis away from 0, so the cycle reaches consensus for every constant delay.
# delaystab certify: certified, exit 0: equal weights make the cycle balanced (in- and
# out-degrees equal, L normal), so the explicit LaSalle certificate (P = I, Q = D) proves
# convergence to consensus for every constant delay; delaystab exact agrees (no crossing).
name: Directed cycle of three 3-DOF arms
dof: 3
agents: [R1, R2, R3]
coupling:
  scheme: cross-coupled        # zeta2_i = sum_j Lambda_ij (q_i(t) - q_j(t - tau))   (seed eq. 8)
  edges:
    - {from: R1, to: R2, weight: 2.0}
    - {from: R2, to: R3, weight: 2.0}
    - {from: R3, to: R1, weight: 2.0}
delay:
  tau: 0.4                     # [s]

# Read by the simulator (delaystab simulate / validate); the seed's Table 1 arms.
robot:
  model: planar-rods
  gravity: 9.81
  links: [{mass: 8.0, length: 0.4}, {mass: 6.0, length: 0.3}, {mass: 0.5, length: 0.3}]
controller:
  lambda: 5.0
  K: 20.0
  boundary_layer: 0.05
  law: corrected
reference:
  q_d: ["0.5*sin(t)", "0.4*sin(t)", "0.3*sin(t)"]
initial:
  offset: {R1: [0.1, 0.1, 0.1], R2: [-0.1, -0.1, -0.1], R3: [0.05, 0.05, 0.05]}
  velocity: zero
  history: constant
simulation: {t_end: 10.0, dt: 0.001}
