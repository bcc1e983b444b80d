# expect: delays: unknown key (expected one of: name, description, parameters, dof, agents, coupling, delay, robot
dof: 3
agents: [R1, R2, R3]
coupling:
  edges:
    - {between: [R1, R2], weight: 2.0}
delays: {tau: 0.4}
