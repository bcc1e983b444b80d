# expect: coupling.edges[0].from: a self-loop (R1 to itself)
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {from: R1, to: R1, weight: 1.0}
delay: {tau: 0.4}
