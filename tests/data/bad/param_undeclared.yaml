# expect: coupling.edges[0].weight: 'one' is not a declared parameter; did you mean a number? parameters are declared in a top-level 'parameters:' list
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: one}
delay: {tau: 0.4}
