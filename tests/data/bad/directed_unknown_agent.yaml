# expect: coupling.edges[1].to: unknown agent 'R9' (agents: R1, R2, R3)
dof: 1
agents: [R1, R2, R3]
coupling:
  edges:
    - {from: R1, to: R2, weight: 1.0}
    - {from: R2, to: R9, weight: 1.0}
delay: {tau: 0.4}
