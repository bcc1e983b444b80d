# Weights and delay as parameters: 'delaystab derive' keeps them symbolic; numeric analyses
# ask for values, e.g. --set a=2,h=0.4.
# delaystab certify --set a=2,h=0.4: certified, exit 0: the explicit LaSalle certificate,
# consensus for every constant delay. Without --set every numeric command stops with exit 2,
# 'parameters a, h need values'.
name: Cross-coupled ring of four 1-DOF agents, weight a, delay h
parameters: [a, h]            # every name used below must be declared here
dof: 1
agents: [N1, N2, N3, N4]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [N1, N2], weight: a}
    - {between: [N2, N3], weight: a}
    - {between: [N3, N4], weight: a}
    - {between: [N4, N1], weight: a}
delay:
  tau: h

# Read by the simulator (needs the parameters: delaystab simulate FILE --set a=2,h=0.4):
# four one-link pendulums.
robot:
  model: planar-rods
  links: [{mass: 1.0, length: 0.5}]
controller: {lambda: 4.0, K: 10.0, boundary_layer: 0.05}
reference:
  q_d: ["0.5*sin(t)"]
initial:
  offset: {N1: 0.2, N2: -0.2}
simulation: {t_end: 10.0, dt: 0.001}
