# A pinned line of three 1-DOF agents with uncertain weights and pinning gain, independent
# link delays.
name: Pinned line with uncertain weights
dof: 1
agents: [a, b, c]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [a, b], weight: {nominal: 1.0, range: [0.8, 1.2]}, tau: [0, 0.3]}
    - {between: [b, c], weight: 1.0, tau: [0.1, 0.2]}
  pinning:
    a: {nominal: 2.0, range: [1.5, 2.5]}
uncertainty:
  measurement: {b: [-0.1, 0.1]}
