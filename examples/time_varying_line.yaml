# A time-varying delay known by its bounds: 0 <= tau(t) <= 0.5 s, |tau'(t)| <= 0.2.
# delaystab certify: NOT certified, exit 1: no criterion of the tool applies here.
# A line (degrees 1, 2, 1) is not a regular graph, so with the cross-coupled scheme the
# consensus subspace is not invariant under A and B: the disagreement dynamics do not
# decouple, and the time-varying criteria (which need them) cannot run. The explicit
# LaSalle certificate proves consensus for every CONSTANT delay (so does delaystab exact:
# stable for every constant delay, abscissa -1 1/s at 0.5 s), but not for a time-varying one.
# What would work: a regular graph (a ring: the reduction exists), the self-delayed scheme,
# or pinning an agent to the reference (no consensus mode at all), which
# time_varying_pinned_line.yaml does: certified there for tau(t) in [0, 10] s, tau' <= 0.2.
name: Cross-coupled line of three 2-DOF agents, time-varying delay
dof: 2
agents: [P1, P2, P3]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [P1, P2], weight: 1.0}
    - {between: [P2, P3], weight: 1.0}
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
