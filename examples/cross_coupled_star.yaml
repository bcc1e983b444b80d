# A star (not a regular graph) in the seed's cross-coupled scheme: the consensus subspace is
# not invariant under A alone (A maps 'all equal' onto the degree vector), so the dynamics
# do not decouple into consensus and disagreement parts; analyses use the full system.
# delaystab certify: certified, exit 0: the explicit LaSalle certificate (P = I, Q = D, no
# solver) proves convergence to consensus for every constant delay, with no reduction needed;
# delaystab exact agrees (no crossing).
name: Cross-coupled star of four 2-DOF agents
dof: 2
agents: [hub, a, b, c]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [hub, a], weight: 1.5}
    - {between: [hub, b], weight: 1.5}
    - {between: [hub, c], weight: [1.0, 2.0]}
delay:
  tau: 0.5

# Read by the simulator (delaystab simulate): four 2-link arms; the hub's arm is heavier.
robot:
  model: planar-rods
  gravity: 9.81
  links: [{mass: 2.0, length: 0.5}, {mass: 1.0, length: 0.4}]
  overrides: {hub: {links: [{mass: 4.0, length: 0.5}, {mass: 2.0, length: 0.4}]}}
controller: {lambda: 4.0, K: 10.0, boundary_layer: 0.05, law: corrected}
reference:
  q_d: ["0.3*sin(0.5*t)", "0.2*cos(0.5*t)"]
initial:
  offset: {hub: 0.1, a: -0.1, b: 0.05, c: [0.0, 0.1]}
  velocity: reference
  history: reference
disturbances:
  - {agent: c, kind: torque, expr: ["0.5*sin(3*t)", "0"]}
  - {agent: [hub, a, b, c], kind: saturation, limit: 60.0}
simulation: {t_end: 10.0, dt: 0.001}
