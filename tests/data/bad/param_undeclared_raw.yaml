# expect: system.delays[0].B[0][0]: 'b' is not a declared parameter; the declared parameters are a; parameters are declared in a top-level 'parameters:' list
parameters: [a]
system:
  A: [[a]]
  delays:
    - {B: [[b]], tau: 1}
