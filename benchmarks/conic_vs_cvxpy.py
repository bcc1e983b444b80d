"""Direct Clarabel (`delaystab.lmi.conic`) against cvxpy (`delaystab.lmi.criterion.
compile_problem`) on the margin problem of Bessel–Legendre programmes, one factor.

For 1-, 2-, 6- and 12-state systems at orders 0-2: the time to compile (cvxpy:
compile_problem plus the first get_problem_data, which canonicalises the DPP problem once and
caches it for the later solves; conic: compile_conic), the time per solve
(set_points + solve, the median of several solves at different factors, as the Certifier
does), of which Clarabel's own solve time, and the ratios. Also the largest difference in the
margin t between the two paths over those solves.

The 1-state system is x' = -x(t - tau), the 2-state one Gu, Kharitonov & Chen p. 192, the
6- and 12-state ones random (seeded) stable systems.

Run:  python benchmarks/conic_vs_cvxpy.py [--solves 7] [--sizes 1 2 6 12] [--orders 0 1 2]

Measured 2026-12-18 (2 shared cores, other jobs running: timings of +-30 % between runs;
clarabel 0.11.1, cvxpy 1.9.4; "compile x", "solve x": cvxpy's time over conic's):

      n  N rows | cvxpy compile     solve (clarabel) | conic compile     solve (clarabel) set_points | compile x solve x | max |dt|
    -------------------------------------------------------------------------------------------------------------------------------
      1  0    2 |       51.69ms     2.74ms     0.19ms |        2.64ms     0.43ms     0.15ms     0.13ms |      19.6     6.3 |  2.5e-15
      1  1    3 |       53.52ms     3.37ms     0.34ms |        7.89ms     0.62ms     0.33ms     0.14ms |       6.8     5.4 |  9.0e-13
      1  2    4 |       51.11ms     4.06ms     0.69ms |        8.24ms     0.92ms     0.60ms     0.16ms |       6.2     4.4 |  6.1e-12
      2  0    4 |       43.69ms     7.39ms     0.73ms |        2.95ms     1.02ms     0.66ms     0.15ms |      14.8     7.3 |  1.2e-12
      2  1    6 |       46.78ms     8.10ms     1.28ms |        3.65ms     1.67ms     1.21ms     0.19ms |      12.8     4.8 |  2.4e-12
      2  2    8 |       55.87ms    11.19ms     7.57ms |       11.05ms     9.35ms     8.24ms     0.42ms |       5.1     1.2 |  6.6e-11
      6  0   12 |       55.51ms    22.23ms    15.30ms |        3.78ms    16.58ms    15.63ms     0.34ms |      14.7     1.3 |  3.3e-12
      6  1   18 |       52.93ms    73.76ms    73.04ms |        9.47ms    74.64ms    73.39ms     0.35ms |       5.6     1.0 |  2.9e-12
      6  2   24 |       70.13ms   219.87ms   229.76ms |       11.88ms   177.81ms   175.87ms     0.41ms |       5.9     1.2 |  3.9e-12
     12  0   24 |      120.81ms   263.48ms   273.72ms |       24.45ms   365.88ms   361.12ms     0.70ms |       4.9     0.7 |  1.2e-12
     12  1   36 |      270.22ms  3262.05ms  3284.91ms |       88.10ms  2769.24ms  2760.85ms     8.91ms |       3.1     1.2 |  3.1e-12
     12  2   48 |      139.71ms  6765.25ms  6888.02ms |       82.84ms  6586.56ms  6576.47ms     0.90ms |       1.7     1.0 |  2.6e-12

For up to 2 states a solve is 3-8x faster (cvxpy's overhead per solve is about 2.5-7 ms
here, Clarabel's own time 0.2-8 ms); from 6 states on Clarabel's own time dominates both
paths and the ratio is about 1 (within the noise). Compiling is 2-20x faster. The margins
agree to 7e-11 (absolute).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from delaystab.kernel import bessel_legendre  # noqa: E402
from delaystab.lmi.conic import compile_conic  # noqa: E402
from delaystab.lmi.criterion import compile_problem  # noqa: E402
from delaystab.lmi.ops import FloatOps  # noqa: E402
from delaystab.lmi.search import SOLVER_OPTIONS  # noqa: E402
from delaystab.lmi.system import CertSystem  # noqa: E402

OPTS = SOLVER_OPTIONS["clarabel"]


def exact(M):
    return np.array([[Fraction(str(v)) for v in row] for row in M], dtype=object)


def make_system(n: int) -> CertSystem:
    if n == 1:
        A, B = [[0]], [[-1]]
    elif n == 2:
        A, B = [[-2, 0], [0, -0.9]], [[-1, 0], [-1, -1]]
    else:
        rng = np.random.default_rng(n)
        A = rng.normal(size=(n, n))
        A -= (np.linalg.eigvals(A).real.max() + 1.0) * np.eye(n)
        B = 0.3 * rng.normal(size=(n, n))
        A, B = np.round(A, 3).tolist(), np.round(B, 3).tolist()
    return CertSystem(f"{n} states", exact(A), (exact(B),), (Fraction(1),))


def factors(k: int):
    return [Fraction(1, 10) * (1 + Fraction(i, 7)) for i in range(k)]


def time_cvxpy(program, points):
    t0 = time.perf_counter()
    c = compile_problem(program, 1)
    c.set_points([points[0]])
    c.problem.get_problem_data(solver="CLARABEL")          # the one-off canonicalisation
    t_build = time.perf_counter() - t0
    solves, margins, inner = [], [], []
    for r in points:
        t0 = time.perf_counter()
        c.set_points([r])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            c.problem.solve(solver="CLARABEL", **OPTS)
        solves.append(time.perf_counter() - t0)
        margins.append(c.margin.value)
        inner.append(c.problem.solver_stats.solve_time or 0.0)
    return dict(compile=t_build, solve=statistics.median(solves[1:]),
                inner=statistics.median(inner[1:]), margins=margins)


def time_conic(program, points):
    t0 = time.perf_counter()
    c = compile_conic(program, 1)
    t_build = time.perf_counter() - t0
    solves, margins, inner, sets = [], [], [], []
    for r in points:
        t0 = time.perf_counter()
        c.set_points([r])
        t1 = time.perf_counter()
        c.solve(**OPTS)
        solves.append(time.perf_counter() - t0)
        sets.append(t1 - t0)
        margins.append(c.margin)
        inner.append(c.solution.solve_time)
    return dict(compile=t_build, solve=statistics.median(solves[1:]),
                inner=statistics.median(inner[1:]), set_points=statistics.median(sets[1:]),
                margins=margins)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--solves", type=int, default=7)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 2, 6, 12])
    ap.add_argument("--orders", type=int, nargs="+", default=[0, 1, 2])
    args = ap.parse_args(argv)
    points = factors(args.solves + 1)
    head = (f"{'n':>3} {'N':>2} {'rows':>4} | {'cvxpy compile':>13} {'solve':>9} {'(clarabel)':>10} | "
            f"{'conic compile':>13} {'solve':>9} {'(clarabel)':>10} {'set_points':>10} | "
            f"{'compile x':>9} {'solve x':>7} | {'max |dt|':>8}")
    print(head)
    print("-" * len(head))
    for n in args.sizes:
        system = make_system(n)
        for N in args.orders:
            program = bessel_legendre.program(system, FloatOps(), N)
            rows = max(b.size for b in program.blocks)
            a = time_cvxpy(program, points)
            b = time_conic(program, points)
            dt = max(abs(x - y) for x, y in zip(a["margins"], b["margins"])
                     if x is not None and y is not None)
            ms = lambda s: f"{1e3 * s:8.2f}ms"  # noqa: E731
            print(f"{n:>3} {N:>2} {rows:>4} | {ms(a['compile']):>13} {ms(a['solve'])} "
                  f"{ms(a['inner']):>10} | {ms(b['compile']):>13} {ms(b['solve'])} "
                  f"{ms(b['inner']):>10} {ms(b['set_points']):>10} | "
                  f"{a['compile'] / b['compile']:9.1f} {a['solve'] / b['solve']:7.1f} | {dt:8.1e}",
                  flush=True)


if __name__ == "__main__":
    main()
