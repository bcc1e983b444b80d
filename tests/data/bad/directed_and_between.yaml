# expect: coupling.edges[1].from: duplicate edge R2->R1: R1 already uses R2 through coupling.edges[0]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: 1.0}
    - {from: R2, to: R1, weight: 2.0}
delay: {tau: 0.4}
