# Two decoupled states with different robust margins: x1' = b x1(t - tau), b in
# [-1.2, -0.8] (exact robust margin pi/2.4 = 1.309 s, at b = -1.2), and x2' = -2 x2(t - tau)
# (exact margin pi/4 = 0.785 s): the box's margin is the second block's.
name: Two decoupled states, different margins
system:
  A: [[0, 0], [0, 0]]
  delays:
    - {B: [[{nominal: -1.0, range: [-1.2, -0.8]}, 0], [0, -2]], tau: [0, 0.5]}
