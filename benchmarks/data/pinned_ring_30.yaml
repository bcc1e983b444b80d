# Ten 3-DOF arms on a pinned ring, a different random full SPD weight on every edge, self-delayed:
# 30 states and no structure to split (written by benchmarks/agent_sparse.py network(10, 3, True)).
# delaystab certify: no criterion on the full matrices is affordable by default; Jensen agent-sparse
# certifies 0.694 of the exact margin, and the nominal delay, in about 7 s (2026-12-18).
name: pinned ring of 10 3-DOF agents
dof: 3
agents: [A1, A2, A3, A4, A5, A6, A7, A8, A9, A10]
coupling:
  scheme: self-delayed
  edges:
    - {between: [A1, A2], weight: [[1.02, -0.06, -0.02], [-0.06, 1.47, 0.18], [-0.02, 0.18, 1.33]]}
    - {between: [A2, A3], weight: [[1.18, -0.2, 0.22], [-0.2, 1.23, -0.25], [0.22, -0.25, 1.28]]}
    - {between: [A3, A4], weight: [[1.66, 0.11, -0.19], [0.11, 1.13, -0.13], [-0.19, -0.13, 1.26]]}
    - {between: [A4, A5], weight: [[1.4, 0.19, -0.36], [0.19, 1.49, -0.2], [-0.36, -0.2, 1.34]]}
    - {between: [A5, A6], weight: [[1.56, 0.2, -0.17], [0.2, 1.42, -0.12], [-0.17, -0.12, 1.31]]}
    - {between: [A6, A7], weight: [[1.22, -0.07, 0.23], [-0.07, 1.33, -0.1], [0.23, -0.1, 1.25]]}
    - {between: [A7, A8], weight: [[1.17, -0.12, -0.28], [-0.12, 1.47, 0.17], [-0.28, 0.17, 1.47]]}
    - {between: [A8, A9], weight: [[1.43, -0.15, -0.02], [-0.15, 1.31, -0.17], [-0.02, -0.17, 1.33]]}
    - {between: [A9, A10], weight: [[1.3, -0.21, 0.14], [-0.21, 1.32, -0.02], [0.14, -0.02, 1.09]]}
    - {between: [A10, A1], weight: [[1.36, 0.24, -0.09], [0.24, 1.37, 0], [-0.09, 0, 1.16]]}
  pinning: {A1: 1.0}
delay:
  tau: 0.05
