"""The agent-sparse row against the full criterion (issue 14 item 3b): decision matrices
restricted to one block per agent (`delaystab/lmi/sparsity.py`), solved by Clarabel with
its chordal decomposition, on networks with no symmetry to exploit.

Networks (network files as a user writes them, read with `delaystab.loads`): pinned paths
and pinned rings of P agents with D degrees of freedom, a different random full SPD weight
on every edge (M M^T + I, M uniform in [-0.6, 0.6], 2 decimals), the first agent pinned,
self-delayed coupling (so the margin is finite), nominal delay 0.05 s. For each: the exact
delay margin (`delaystab.crossings.delay_margin`), and the largest point certified by
Bessel-Legendre order N (default 2) with the full decision matrices ("full": `Certifier`,
solver auto: Clarabel directly below 48 rows, SCS through cvxpy above), with the agent
pattern ("agent": one block per agent) and with the neighbour pattern ("nbr": the blocks of
an agent and its neighbours), both solved by Clarabel directly at every size; each a search
to relative tolerance --rtol with every returned matrix proven by the kernel, stopped at
--budget seconds. Printed: states, rows of the largest matrix inequality, the exact margin,
per pattern the seconds, the certified delay and its ratio to exact. ``--chordal`` also
times one agent-sparse solve (at half the exact margin) with Clarabel's chordal
decomposition on and off.

Run:  python benchmarks/agent_sparse.py [--sizes 4 6 8 12] [--dof 2 3] [--shapes path ring]
          [--patterns full agent neighbour] [--order 2] [--rtol 1e-4] [--budget 300]
          [--chordal]

Measured 2026-12-18 on the 2-core machine (seconds of the search, proofs included; "-":
not run or over the budget):

  (tables below)
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import delaystab  # noqa: E402
from delaystab.crossings import delay_margin  # noqa: E402
from delaystab.kernel import bessel_legendre  # noqa: E402
from delaystab.lmi.certificate import builder  # noqa: E402
from delaystab.lmi.conic import compile_conic  # noqa: E402
from delaystab.lmi.ops import FloatOps  # noqa: E402
from delaystab.lmi.search import SOLVER_OPTIONS, Certifier, largest, rational  # noqa: E402
from delaystab.lmi.sparsity import AgentBlocks  # noqa: E402
from delaystab.lmi.system import cert_system  # noqa: E402


def network(p: int, dof: int, ring: bool, seed: int = 1) -> str:
    """A pinned path (ring) of p agents with dof states each, a random full SPD weight per
    edge, self-delayed: the YAML text."""
    rng = random.Random(seed * 1000 + p * 10 + dof)
    a = [f"A{i + 1}" for i in range(p)]
    pairs = [(i, i + 1) for i in range(p - 1)] + ([(p - 1, 0)] if ring else [])
    lines = [f"name: pinned {'ring' if ring else 'path'} of {p} {dof}-DOF agents", f"dof: {dof}",
             f"agents: [{', '.join(a)}]", "coupling:", "  scheme: self-delayed", "  edges:"]
    for i, j in pairs:
        m = [[rng.uniform(-0.6, 0.6) for _ in range(dof)] for _ in range(dof)]
        s = [[round(sum(m[r][k] * m[c][k] for k in range(dof)) + (1.0 if r == c else 0.0), 2)
              for c in range(dof)] for r in range(dof)]
        s = [[s[min(r, c)][max(r, c)] for c in range(dof)] for r in range(dof)]
        w = "[" + ", ".join("[" + ", ".join(f"{x:g}" for x in row) + "]" for row in s) + "]"
        lines.append(f"    - {{between: [{a[i]}, {a[j]}], weight: {w}}}")
    lines += ["  pinning: {A1: 1.0}", "delay:", "  tau: 0.05"]
    return "\n".join(lines) + "\n"


class OverBudget(Exception):
    pass


def search(system, order, pattern, top, rtol, budget):
    """(seconds, certified factor or None, solves; None seconds when over the budget)."""
    t0 = time.perf_counter()
    cert = Certifier(system, builder("bessel-legendre"), 1, "auto", {"order": order},
                     sparsity=pattern)

    def at(r):
        if time.perf_counter() - t0 > budget:
            raise OverBudget
        return cert.attempt([rational(r)])
    try:
        best = largest(at, top * (1 - 1e-9), rtol=rtol, open_top=True)
    except OverBudget:
        return None, None, cert.solves
    return time.perf_counter() - t0, None if best is None else float(best.points[0]), cert.solves


def chordal_times(system, order, pattern, factor, budget):
    """Seconds of one restricted solve with the chordal decomposition on and off."""
    prog = bessel_legendre.program(system, FloatOps(), order)
    out = []
    for on in (True, False):
        c = compile_conic(prog, 1, pattern)
        c.set_points([rational(factor)])
        t0 = time.perf_counter()
        c.solve(**SOLVER_OPTIONS["clarabel"], chordal_decomposition_enable=on,
                time_limit=budget)
        out.append((time.perf_counter() - t0, c.status))
    return out


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def pattern_of(kind, p, dof, ring):
    if kind == "full":
        return None
    if kind == "agent":
        return AgentBlocks(p, dof)
    pairs = [(i, i + 1) for i in range(p - 1)] + ([(p - 1, 0)] if ring else [])
    return AgentBlocks(p, dof, tuple(pairs))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[4, 6, 8, 12])
    ap.add_argument("--dof", type=int, nargs="+", default=[2, 3])
    ap.add_argument("--shapes", nargs="+", default=["path", "ring"], choices=["path", "ring"])
    ap.add_argument("--patterns", nargs="+", default=["full", "agent", "neighbour"],
                    choices=["full", "agent", "neighbour"])
    ap.add_argument("--order", type=int, default=2)
    ap.add_argument("--rtol", type=float, default=1e-4)
    ap.add_argument("--budget", type=float, default=300.0, help="seconds per search")
    ap.add_argument("--chordal", action="store_true",
                    help="also time one agent-sparse solve with the chordal decomposition off")
    args = ap.parse_args(argv)
    kinds = args.patterns
    print(f"Bessel-Legendre N={args.order}, point searches to rtol {args.rtol:g}, budget "
          f"{args.budget:g} s per search; h [s], ratio h / exact")
    head = f"{'network':<14}{'states':>7}{'rows':>6}{'exact h':>11}"
    for k in kinds:
        short = {"neighbour": "nbr"}.get(k, k)
        head += f"{short + ' s':>10}{short + ' h':>11}{'ratio':>8}"
    if args.chordal:
        head += f"{'chordal on s':>14}{'off s':>9}"
    print(head)
    for shape in args.shapes:
        for dof in args.dof:
            for p in args.sizes:
                ring = shape == "ring"
                dde = delaystab.derive(delaystab.loads(network(p, dof, ring)))
                s = cert_system(dde)
                c = float(s.tau_max)
                exact = delay_margin(dde.numeric())
                rows = max(b.size for b in bessel_legendre.program(s, FloatOps(), args.order).blocks)
                line = f"{shape + f'-{p}x{dof}':<14}{s.n:>7}{rows:>6}{exact:11.6f}"
                for k in kinds:
                    sec, r, _ = search(s, args.order, pattern_of(k, p, dof, ring), exact / c,
                                       args.rtol, args.budget)
                    h = None if r is None else r * c
                    line += (f"{fmt(sec, '10.1f') if sec is not None else '> budget':>10}"
                             f"{fmt(h, '11.6f'):>11}"
                             f"{fmt(None if h is None else h / exact, '8.4f'):>8}")
                if args.chordal:
                    (on, _), (off, st) = chordal_times(s, args.order, AgentBlocks(p, dof),
                                                       0.5 * exact / c, args.budget)
                    line += f"{on:14.2f}{off:9.2f}" + ("" if st != "user_limit" else "+")
                print(line, flush=True)


if __name__ == "__main__":
    main()
