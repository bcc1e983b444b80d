# Two 1-DOF agents, self-delayed, tau = 1 s, switching between a weak link (mode 0) and a
# strong one (mode 1): the disagreement y = q_1 - q_2 obeys y'(t) = -2 w_s(t) y(t - 1), with
# 2 w = 0.1 (mode 0) and 2 w = 1.55 (mode 1). Each mode alone is stable (2 w tau < pi/2):
# `delaystab exact` gives the margins 15.70796 s and 1.013417 s against the delay 1 s, and
# the spectral abscissae -0.11183 and -0.009481 1/s. But Myshkis' bound a_max tau < 3/2 for
# y' = -a(t) y(t - tau) is sharp, and 1.55 > 3/2: a signal that holds the strong link while
# y(t - 1) has the sign opposite to y(t) pushes y away from zero. The periodic signal below
# (period 2.4 s: strong 1.6 s, weak 0.8 s) does: over t = 0..300 s the envelope of |y| (max
# over 12 s windows) grows at 0.0133 1/s in the linear error DDE (0.024 -> 1.1 rad) and at
# 0.022 1/s in the nonlinear arms (0.035 -> 14 rad; every switch makes zeta2 and s jump, and
# the reaching phase after it adds to the growth), while each mode alone decays (-0.112 and
# -0.0095 1/s, linear and arms alike: the abscissae); `python examples/switching_growth.py`.
# So no common Lyapunov-Krasovskii functional exists for arbitrary switching at 1 s:
# `delaystab certify` finds one only up to 0.7734108 s (Bessel-Legendre N=2; every delay in
# [0, 0.773] s for every switching signal) and says the nominal 1 s is NOT certified (exit 1).
name: A weak and a strong delayed link, switching destabilises
dof: 1
agents: [R1, R2]
coupling:
  scheme: self-delayed
  modes:
    - edges: [{between: [R1, R2], weight: 0.05}]      # mode 0: 2 w tau = 0.1
    - edges: [{between: [R1, R2], weight: 0.775}]     # mode 1: 2 w tau = 1.55 < pi/2
  switching: arbitrary
delay:
  tau: 1.0

# Read by the simulator: two one-link arms holding still (q_d = 0).
robot:
  model: planar-rods
  links: [{mass: 1.0, length: 0.3}]
controller: {lambda: 3.0, K: 10.0, boundary_layer: 0.02}
initial:
  offset: {R1: 0.01, R2: -0.01}
simulation:
  t_end: 300.0
  dt: 0.002
  record_dt: 0.1
  switching: {signal: periodic, period: 2.4, sequence: [1, 1, 0]}
