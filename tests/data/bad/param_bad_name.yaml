# expect: parameters[0]: 'tau 1' cannot name a parameter (a letter, then letters, digits and _)
parameters: [tau 1]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: 1}
delay: {tau: 0.4}
