# expect: parameters: expected a list of names, e.g. parameters: [a, h] (their values are given with --set a=2,h=0.4), got a mapping
parameters: {a: 2}
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: a}
delay: {tau: 0.4}
