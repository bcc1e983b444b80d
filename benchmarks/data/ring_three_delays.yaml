# net6 of benchmarks/several_delays.py as a file, for timing the command users type:
# three copies of x'' - 0.1 x' + 2 x = x(t - h) (unstable without delay) in a ring, each also
# fed its neighbours' positions at 2h and 3h. 6 states, delays h, 2h, 3h, nominal h = 1.
# Exactly stable for 3h in (0.96997, 4.91666) s. delaystab certify: see the docstring of
# benchmarks/several_delays.py for what certify finds and what it costs.
name: Three delayed oscillators in a ring, delays h, 2h, 3h
system:
  A: [[0, 1, 0, 0, 0, 0], [-2, 0.1, -0, 0, -0, 0], [0, 0, 0, 1, 0, 0], [-0, 0, -2, 0.1, -0, 0], [0, 0, 0, 0, 0, 1], [-0, 0, -0, 0, -2, 0.1]]
  delays:
    - {B: [[0, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 1, 0]], tau: 1}
    - {B: [[0, 0, 0, 0, 0, 0], [0, 0, 0.2, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0.2, 0], [0, 0, 0, 0, 0, 0], [0.2, 0, 0, 0, 0, 0]], tau: 2}
    - {B: [[-0, -0, -0, -0, -0, -0], [-0, -0, -0, -0, -0.1, -0], [-0, -0, -0, -0, -0, -0], [-0.1, -0, -0, -0, -0, -0], [-0, -0, -0, -0, -0, -0], [-0, -0, -0.1, -0, -0, -0]], tau: 3}
