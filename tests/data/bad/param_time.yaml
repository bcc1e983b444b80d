# expect: parameters[0]: 't' is the time (references, disturbances) and cannot name a parameter
parameters: [t]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: 1}
delay: {tau: t}
