# The smallest tracking problem (tests/kernel/certs.py, tests/lmi/test_frequency_bound.py): a
# cross-coupled pair of 1-DOF agents, A pinned, so the reference forces the error DDE and
# there is no consensus mode.
name: pinned cross-coupled pair
dof: 1
agents: [A, B]
coupling:
  scheme: cross-coupled
  edges:
    - {between: [A, B], weight: 1.5}
  pinning: {A: 1.0}
delay: {tau: 0.3}
