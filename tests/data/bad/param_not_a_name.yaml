# expect: parameters[1]: a parameter's name must be a string, got 2
parameters: [a, 2]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: a}
delay: {tau: 0.4}
