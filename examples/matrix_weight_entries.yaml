# A pinned line of three 2-DOF arms, self-delayed scheme (a finite delay margin), whose
# matrix weights are known only per entry: R1-R2's full weight has its diagonal entry [1,1]
# and its coupling entry [1,2] (= [2,1], one parameter: the weight stays symmetric) in
# intervals, its [2,2] entry exact (a one-point interval); R2-R3's diagonal weight is
# within +-10 % per entry. Every weight of the box is positive definite (checked exactly).
# delaystab derive: the 4 entry parameters enter B_1 affinely (the self-delayed scheme delays
# every coupling term).
# delaystab exact --worst: the smallest delay margin over the box, at the heaviest corner.
# delaystab certify: certified, exit 0: tau in [0, 0.284] s over the whole box (Wirtinger, the
# 16 corners x both ends of the delay: 32 vertex blocks) against a worst case found of 0.2906 s.
name: Pinned self-delayed line, matrix weights per entry
dof: 2
agents: [R1, R2, R3]
coupling:
  scheme: self-delayed
  edges:
    - between: [R1, R2]
      weight:
        nominal: [[2, 0.5], [0.5, 1]]
        range: [[[1.8, 2.2], [0.4, 0.6]],
                [[0.4, 0.6], [1, 1]]]
    - {between: [R2, R3], weight: {nominal: [1, 1], range: 10%}}
  pinning: {R1: 1.0}
delay:
  tau: 0.2
