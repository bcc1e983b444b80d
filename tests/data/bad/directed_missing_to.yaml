# expect: coupling.edges[0].to: missing
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {from: R1, weight: 1.0}
delay: {tau: 0.4}
