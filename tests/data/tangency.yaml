# x1' = x2, x2' = -x1 - x2 - x2(t - tau): characteristic s^2 + s + 1 + s e^{-s tau}, with
# |p(jw)|^2 - |q(jw)|^2 = (w^2 - 1)^2 >= 0: the roots +-j are reached at tau = pi, 3 pi, ...
# and leave again (a tangency). Stability set [0, pi) U (pi, 3 pi) U ...; margin pi.
name: a root touches the imaginary axis at tau = pi and returns
system:
  A: [[0, 1], [-1, -1]]
  delays:
    - {B: [[0, 0], [0, -1]], tau: 1.0}
