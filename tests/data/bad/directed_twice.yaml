# expect: coupling.edges[1].from: duplicate edge R1->R2: R2 already uses R1 through coupling.edges[0]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {from: R1, to: R2, weight: 1.0}
    - {from: R1, to: R2, weight: 2.0}
delay: {tau: 0.4}
