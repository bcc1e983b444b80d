# x' = -x + b x(t - tau), b in [-3, -1.2], tau in [0, 1]: the margin at b = -c is
# arccos(-1/c) / sqrt(c^2 - 1); at the vertex b = -3 it is 0.6755 s < 1, so the box holds an
# unstable point (b = -3, tau = 1), which no robust certificate may cover.
name: Scalar system with one unstable vertex
system:
  A: [[-1]]
  delays:
    - {B: [[{nominal: -2, range: [-3, -1.2]}]], tau: [0, 1]}
