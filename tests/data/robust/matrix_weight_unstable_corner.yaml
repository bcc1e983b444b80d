# Two pinned 2-DOF arms, self-delayed scheme, the link's full weight known per entry: at the
# nominal weight the delay margin is above the delay 0.3 s, at the corner with the heaviest
# [1,1] and [1,2] entries it is below (an unstable point of the box: never certified).
name: Pinned pair, matrix weight entries, one unstable corner
dof: 2
agents: [R1, R2]
coupling:
  scheme: self-delayed
  edges:
    - between: [R1, R2]
      weight:
        nominal: [[1, 0.2], [0.2, 1]]
        range: [[[0.8, 3], [0, 0.8]], [[0, 0.8], [1, 1]]]
  pinning: {R1: 1.0}
delay:
  tau: 0.3
