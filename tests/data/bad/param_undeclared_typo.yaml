# expect: delay.tau: 'hh' in 'hh/2' is not a declared parameter; did you mean 'h'? parameters are declared in a top-level 'parameters:' list
parameters: [a, h]
dof: 1
agents: [R1, R2]
coupling:
  edges:
    - {between: [R1, R2], weight: a}
delay: {tau: hh/2}
