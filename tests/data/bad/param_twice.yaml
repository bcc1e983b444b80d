# expect: parameters[2]: parameter 'a' is declared twice
parameters: [a, h, a]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: a}
delay: {tau: h}
