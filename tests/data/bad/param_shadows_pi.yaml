# expect: parameters[0]: 'pi' is the constant pi and cannot name a parameter
parameters: [pi]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: 2*pi}
delay: {tau: 0.4}
