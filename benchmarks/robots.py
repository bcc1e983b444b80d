"""Speed of the URDF arms' loops (compiled on the Pinocchio model, `delaystab.sim.rigid_body`;
MuJoCo's step with the compiled controllers, `delaystab.sim.mujoco_loop`) against the link-table arms' C loop on a network of the same size.

    python benchmarks/robots.py [--t-end 10] [--repeat 3]

The URDF run is examples/ur5_ring.yaml (four UR5s on a ring, 6 joints each, per-link delays,
dt = 1 ms); the C run is the same file with each arm replaced by a 6-link planar-rods chain
(the same agents, dof, graph, delays, controller, reference and step). Printed: the wall time
per simulated second of each (the integration alone, median of ``--repeat``; every loop is
compiled or loaded from the cache by a short run before timing), and the ratios to the C loop. The MuJoCo row is left out
when MuJoCo is not installed. Not a test: nothing here fails on a slow
machine.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
UR5_RING = ROOT / "examples" / "ur5_ring.yaml"
#: a 6-link chain of UR5-like proportions [kg, m]
CHAIN = ((3.7, 0.09), (8.4, 0.43), (2.3, 0.39), (1.2, 0.09), (1.2, 0.09), (0.2, 0.08))


def cases_warm(net, chain):
    """The (setup, engine) pairs to run once before timing."""
    out = [(chain, "pinocchio"), (net.setup, "pinocchio")]
    try:
        import mujoco  # noqa: F401
        out.append((net.setup, "mujoco"))
    except ImportError:
        pass
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=10.0, help="simulated seconds")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    import delaystab
    from delaystab.model.setup import Link, Robot
    from delaystab.sim import simulate

    net = delaystab.load(UR5_RING)
    chain = dataclasses.replace(net.setup, robot=Robot(tuple(Link(m, l) for m, l in CHAIN)))
    for setup, engine in cases_warm(net, chain):      # compile (or load) the loops first
        simulate(net, setup, t_end=0.01, engine=engine)
    rows = []
    cases = [("URDF arms (Pinocchio model, compiled loop)", net.setup, "pinocchio")]
    try:
        import mujoco  # noqa: F401
        cases.append(("URDF arms (MuJoCo step, compiled control)", net.setup, "mujoco"))
    except ImportError:
        print("MuJoCo is not installed: its row is left out (pip install 'delaystab[mujoco]')")
    cases.append(("planar-rods chain (C loop)", chain, "pinocchio"))
    for label, setup, engine in cases:
        walls = []
        for _ in range(args.repeat):
            start = time.perf_counter()
            run = simulate(net, setup, t_end=args.t_end, engine=engine)
            wall = time.perf_counter() - start
            walls.append(run.seconds.get("integrate", wall))
        per_second = statistics.median(walls) / args.t_end
        rows.append((label, per_second))
        print(f"{label:<44} {per_second * 1e3:9.2f} ms per simulated second "
              f"({len(net.agents)} agents x {net.dof} joints, dt = {run.dt:g} s, "
              f"{args.t_end:g} s simulated, median of {args.repeat})", flush=True)
    for label, per_second in rows[:-1]:
        print(f"ratio {label} / C loop: {per_second / rows[-1][1]:.1f}")


if __name__ == "__main__":
    main()
