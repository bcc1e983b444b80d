# Six 2-DOF arms on a pinned ring with three kinds of weight (scalar, diagonal, full SPD),
# self-delayed: 12 states and no structure to split (issue 14's "own network" of a new user).
# delaystab certify: certified (Bessel-Legendre N=2 range 0.99991 of exact) in about 4 minutes
# (2026-12-18): one N=2 solve of the whole 48-row programme costs 6-11 s.
name: six 2-DOF arms on a pinned ring, three kinds of weight
dof: 2
agents: [A, B, C, D, E, F]
coupling:
  scheme: self-delayed
  edges:
    - {between: [A, B], weight: 1.0}
    - {between: [B, C], weight: [1.5, 0.8]}
    - {between: [C, D], weight: [[1.2, 0.3], [0.3, 0.9]]}
    - {between: [D, E], weight: 2.0}
    - {between: [E, F], weight: [0.7, 1.3]}
    - {between: [F, A], weight: [[1.0, -0.2], [-0.2, 1.4]]}
  pinning: {A: 1.0}
delay:
  tau: 0.05
