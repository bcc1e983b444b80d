# The seed's three arms (paper_three_arms.yaml) with every link's delay its own, constant
# but unknown in [0, 0.4] s, and a +-20 % error on every agent's position readings.
name: Seed arms, independent link delays and measurement errors
dof: 3
agents: [R1, R2, R3]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [R1, R2], weight: 2.0, tau: [0, 0.4]}
    - {between: [R2, R3], weight: 2.0, tau: [0, 0.4]}
    - {between: [R1, R3], weight: 2.0, tau: [0, 0.4]}
uncertainty:
  measurement: {all: [-0.2, 0.2]}
