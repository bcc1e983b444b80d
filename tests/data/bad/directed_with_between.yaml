# expect: coupling.edges[0]: an edge is either undirected (between) or directed (from, to), not both
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], from: R1, to: R2, weight: 1.0}
delay: {tau: 0.4}
