# expect: parameters[1]: 'sin' is a function (sqrt, sin, ...) and cannot name a parameter
parameters: [a, sin]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: a}
delay: {tau: 0.4}
