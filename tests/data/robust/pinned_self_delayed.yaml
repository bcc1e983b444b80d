# A pinned line of three 1-DOF agents, self-delayed scheme (each agent delays its own data
# as much as its neighbour's): a finite delay margin. Each link's delay constant but unknown
# in [0, 0.3] s, the weights and the pinning gain within +-20 %, +-10 % measurement error on b.
name: Pinned self-delayed line with uncertain weights
dof: 1
agents: [a, b, c]
coupling:
  scheme: self-delayed
  edges:
    - {between: [a, b], weight: {nominal: 1.0, range: [0.8, 1.2]}, tau: [0, 0.3]}
    - {between: [b, c], weight: {nominal: 1.0, range: [0.8, 1.2]}, tau: [0, 0.3]}
  pinning:
    a: {nominal: 1.0, range: [0.8, 1.2]}
uncertainty:
  measurement: {b: [-0.1, 0.1]}
