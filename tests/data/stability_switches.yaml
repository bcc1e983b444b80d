# x'' + 0.2 x' + x = -0.3 x(t - tau): stability switches. Exact stability set [0, 0.748),
# (2.903, 6.473), (10.132, 12.198), (17.361, 17.923); the nominal delay 11 s lies in the
# third window. `delaystab certify tests/data/stability_switches.yaml --tau-max 20`
# certifies it with Bessel-Legendre order 6 (the default orders 0-3 do not).
name: stability switches, nominal delay in the third window
system:
  A: [[0, 1], [-1, -0.2]]
  delays:
    - {B: [[0, 0], [-0.3, 0]], tau: 11.0}
