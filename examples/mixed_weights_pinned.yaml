# Every weight form (scalar, diagonal, full SPD), a per-edge delay and pinning of R1 to the
# reference: two distinct delays give two delayed terms B_1, B_2; pinning removes the zero root.
# delaystab certify: certified, exit 0: with the zero root gone the delay-independent LMI
# certifies every constant delay (both delays together); delaystab exact agrees.
name: Three 3-DOF arms, mixed weights, R1 pinned
dof: 3
agents: [R1, R2, R3]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [R1, R2], weight: 2.0}
    - {between: [R2, R3], weight: [2.0, 2.0, 1.0]}
    - {between: [R1, R3], weight: [[2, 0.5, 0], [0.5, 2, 0], [0, 0, 2]], tau: 0.6}
  pinning: {R1: 1.0}
delay:
  tau: 0.4

# Read by the simulator: the seed's arm (Table 1), point masses at the link tips, and noise
# on R3's velocity readings.
robot:
  model: planar-point-masses
  gravity: 9.81
  links: [{mass: 8.0, length: 0.4}, {mass: 6.0, length: 0.3}, {mass: 0.5, length: 0.3}]
controller: {lambda: [5.0, 5.0, 4.0], K: 20.0, boundary_layer: 0.05}
reference:
  q_d: ["0.5*sin(t)", "0.4*sin(t)", "0.3*sin(t)"]
initial:
  offset: {R1: 0.1, R2: -0.1, R3: 0.05}
disturbances:
  - {agent: R3, kind: measurement, on: velocity, noise: {std: 0.002, seed: 7}}
simulation: {t_end: 10.0, dt: 0.001}
