"""How the robust certificate's vertex count grows with the uncertain parameters: per m,
the blocks and rows of each functional (`delaystab.lmi.robust.growth`), the estimated
seconds of one solve, and (up to ``--solve M`` parameters) the measured seconds of one
Jensen solve at the file's box, to compare with the estimate (`SECONDS_PER_WORK`).

    python benchmarks/robust_growth.py [--solve 6]

The system: a pinned self-delayed line of three 2-DOF arms (6 states, one delay), whose
uncertain entries are added one at a time: the R1-R2 weight's 3 entries, the R2-R3
weight's 3, R1's pinning gain's 3, then a measurement error on each agent (12 at most,
`MAX_UNCERTAIN_PARAMETERS`).
"""

from __future__ import annotations

import argparse
import sys
import time
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from delaystab.certificates.robust import robust_system  # noqa: E402
from delaystab.kernel import robust_program  # noqa: E402
from delaystab.lmi.robust import MAX_WORK, growth  # noqa: E402
from delaystab.lmi.search import Certifier  # noqa: E402
from delaystab.spec.network_file import loads  # noqa: E402
from delaystab.symbolic.uncertain import derive_uncertain  # noqa: E402

ENTRY = "[[[{a}], [{b}]], [[{b}], [{c}]]]"
WIDE = ("1.8, 2.2", "0.4, 0.6", "0.9, 1.1")
FIXED = ("2, 2", "0.5, 0.5", "1, 1")


def text(m: int) -> str:
    """The file with the first ``m`` uncertain parameters."""
    def weight(k):
        ranges = [WIDE[i] if 3 * k + i < m else FIXED[i] for i in range(3)]
        return ("{nominal: [[2, 0.5], [0.5, 1]], range: "
                + ENTRY.format(a=ranges[0], b=ranges[1], c=ranges[2]) + "}")
    agents = [a for i, a in enumerate(("R1", "R2", "R3")) if 9 + i < m]
    measured = ("uncertainty: {measurement: {" + ", ".join(f"{a}: [-0.1, 0.1]"
                                                          for a in agents) + "}}\n"
                if agents else "")
    return (f"dof: 2\nagents: [R1, R2, R3]\ncoupling:\n  scheme: self-delayed\n  edges:\n"
            f"    - {{between: [R1, R2], weight: {weight(0)}}}\n"
            f"    - {{between: [R2, R3], weight: {weight(1)}}}\n"
            f"  pinning: {{R1: {weight(2)}}}\ndelay: {{tau: 0.2}}\n" + measured)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--solve", type=int, default=6,
                    help="time one Jensen solve up to this many parameters")
    args = ap.parse_args()
    print(f"MAX_WORK = {MAX_WORK:.0e} (Jensen's blocks x rows^3 beyond it: refused)")
    print("| m | Jensen blocks x rows | Wirtinger | N=2 | Jensen work | estimated s/solve "
          "| measured s/solve |")
    print("|---:|---|---|---|---:|---:|---:|")
    for m in range(1, 13):
        system = robust_system(derive_uncertain(loads(text(m), file=f"m{m}.yaml")))
        assert len(system.names) == m
        g = growth(system)
        measured = "-"
        if m <= args.solve:
            certifier = Certifier(system, robust_program, npoints=1, params={"order": 0})
            t0 = time.perf_counter()
            certifier.attempt([Fraction(1)])
            measured = f"{time.perf_counter() - t0:.2f}"
        print(f"| {m} | {g[0].blocks} x {g[0].rows} | {g[1].blocks} x {g[1].rows} | "
              f"{g[2].blocks} x {g[2].rows} | {g[0].work:.3g} | {g[0].seconds:.2f} | "
              f"{measured} |")


if __name__ == "__main__":
    main()
