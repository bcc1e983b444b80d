# x' = -2 x + b x(t - tau), b in [-1, 1.5], tau in [0, 0.5]: stable for every |b| < 2 and
# every delay (a closed form: delay-independent since |b| < a).
name: Scalar system with an uncertain delayed gain
system:
  A: [[-2]]
  delays:
    - {B: [[{nominal: 0.5, range: [-1, 1.5]}]], tau: [0, 0.5]}
