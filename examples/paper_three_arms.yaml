# The seed's application (section 6): three cooperative 3-DOF arms, cross-coupled SMC,
# Lambda_ij = 2 I on the complete graph, constant communication delay 0.4 s.
# delaystab certify: certified, exit 0: the explicit LaSalle certificate proves convergence
# to consensus (not to q_d: the zero root of multiplicity 3 stays) for every constant delay;
# the best certified decay rate of the disagreement at 0.4 s is 2.319 1/s (exact 2.320).
name: Three cooperative 3-DOF arms (seed, section 6)
dof: 3
agents: [R1, R2, R3]
coupling:
  scheme: cross-coupled        # zeta2_i = sum_j Lambda_ij (q_i(t) - q_j(t - tau))   (seed eq. 8)
  edges:
    - {between: [R1, R2], weight: 2.0}
    - {between: [R2, R3], weight: 2.0}
    - {between: [R1, R3], weight: 2.0}
delay:
  tau: 0.4                     # [s]

# Read by the simulator (delaystab simulate); Table 1 of the seed.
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
disturbances:
  - {agent: R1, kind: measurement, on: position, gain: 0.2}
simulation: {t_end: 10.0, dt: 0.001}
