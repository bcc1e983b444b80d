"""The reaching estimate (`delaystab.robots.reaching`) against its sample count: the sampled
maximum, the Lipschitz constant L, the covering radius r, the estimate max c + L r and the
wall time, per distinct arm, for 256 .. 4096 (or --max) Sobol samples.

The sampled maximum can only grow with the count (the Sobol samples are nested), the margin
L r shrinks as r does: the two meet from below and above where the estimate has settled.

Run:  python benchmarks/reaching.py [FILE] [--max 4096]
      (default FILE: examples/mjcf_arm_line.yaml; needs the robots and mujoco extras)
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import delaystab  # noqa: E402
from delaystab.robots import reaching  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file", nargs="?", default=str(ROOT / "examples/mjcf_arm_line.yaml"))
    parser.add_argument("--max", type=int, default=4096)
    args = parser.parse_args(argv)
    net = delaystab.load(args.file)
    print(f"{net.name}: reaching estimate against the sample count")
    print(f"{'samples':>8} {'agent':>6} {'sampled max c':>14} {'L':>9} {'r':>7} "
          f"{'estimate':>9} {'seconds':>8}")
    n = 256
    while n <= args.max:
        start = time.perf_counter()
        est = reaching.estimate(net, samples=n)
        seconds = time.perf_counter() - start
        seen = set()
        for a in est.agents:
            key = (a.sampled, a.factor)
            if key in seen:
                continue
            seen.add(key)
            print(f"{n:>8} {a.agent:>6} {a.sampled:>14.4g} {a.lipschitz:>9.4g} "
                  f"{a.radius:>7.3f} {a.factor:>9.4g} {seconds:>8.1f}")
        n *= 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
