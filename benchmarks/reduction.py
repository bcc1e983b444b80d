"""The consensus reduction's exact decision: python-flint rationals against sympy.

For a self-delayed ring of p agents with 2 joints each (2p states), time
`ConsensusReduction.exactly` on the derivation's exact matrices (what `ErrorDDE.reduction`
runs: python-flint, visiting the sparse matrices' nonzero entries) against the same
decision made in sympy (`ConsensusReduction._symbolic`, the path taken with free parameters,
and the way the derivation decided it before the reduction object existed), in the same run.

Run:  python benchmarks/reduction.py [--agents 50 200 500]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path


def ring(p: int) -> str:
    agents = [f"A{i}" for i in range(p)]
    edges = "\n".join(f"    - {{between: [A{i}, A{(i + 1) % p}], weight: 1.0}}" for i in range(p))
    return (f"name: ring of {p}\ndof: 2\nagents: [{', '.join(agents)}]\ncoupling:\n"
            f"  scheme: self-delayed\n  edges:\n{edges}\ndelay:\n  tau: 0.1\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agents", type=int, nargs="+", default=[50, 200, 500])
    args = ap.parse_args()
    import sympy as sp

    from delaystab.model.reduction import ConsensusReduction
    from delaystab.symbolic.error_dde import derive
    print(f"{'states':>7} {'flint [s]':>10} {'sympy [s]':>10} {'ratio':>7}  decision")
    for p in args.agents:
        with tempfile.TemporaryDirectory() as d:
            f = Path(d) / "ring.yaml"
            f.write_text(ring(p))
            dde = derive(f)
        mats = [dde.A] + [t.B for t in dde.terms]
        W = dde.consensus.applyfunc(lambda v: sp.Integer(1) if v != 0 else sp.Integer(0))
        t0 = time.perf_counter()
        fast = ConsensusReduction.exactly(mats[0], mats[1:], consensus=W)
        t1 = time.perf_counter()
        slow = ConsensusReduction._symbolic(sp.Matrix(mats[0]), [sp.Matrix(B) for B in mats[1:]],
                                            W, None, None)
        t2 = time.perf_counter()
        same = (fast.consensus_invariant, fast.disagreement_invariant) == \
            (slow.consensus_invariant, slow.disagreement_invariant)
        print(f"{dde.n_states:>7} {t1 - t0:>10.3f} {t2 - t1:>10.3f} {(t2 - t1) / (t1 - t0):>7.1f}  "
              f"{'decouples' if fast.decouples else 'does not decouple'}"
              f"{'' if same else ' (DISAGREE)'}")


if __name__ == "__main__":
    main()
