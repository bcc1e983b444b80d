# Two pinned 2-DOF arms, one link of scalar weight within +-20 % and an unknown constant
# delay in [0, 0.3] s: the joints decouple (the error DDE is the direct sum of one system
# per joint coordinate), so the robust claim splits into two identical blocks.
name: Pinned pair of 2-DOF arms with an uncertain weight
dof: 2
agents: [a, b]
coupling:
  scheme: self-delayed
  edges:
    - {between: [a, b], weight: {nominal: 1.0, range: [0.8, 1.2]}, tau: [0, 0.3]}
  pinning:
    a: 1.0
