# expect: coupling.edges[0].weight
dof: 2
agents: [R1, R2]
coupling:
  edges:
    - {from: R1, to: R2, weight: [[2.0, 1.0], [0.0, 2.0]]}
delay: {tau: 0.4}
