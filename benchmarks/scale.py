"""Networks beyond a dozen states: the commands users type, timed on network files of growing
size, the decomposed exact analysis against the dense one in the same run.

Networks (written as network files, as a user would, into a temporary directory):
- ring-P:    self-delayed ring of P two-DOF planar arms (the shape of
             examples/self_delayed_ring.yaml), 2P states;
- random-P:  cross-coupled random graph of P three-DOF arms (each pair an edge with
             probability 3/P, made connected along a path), diagonal weights, one agent
             pinned, 3P states;
- path-P:    pinned path of P three-DOF arms with a different full SPD weight matrix on
             every edge (no symmetry, no Kronecker structure), 3P states;
- ring1-P:   ring of P one-DOF agents (self-delayed), P states.

For each file: ``delaystab derive FILE --json`` (the symbolic derivation), ``delaystab exact
FILE --json --no-check`` with the block decomposition (the default) and with
``--no-structure`` (the dense path), each a fresh process with a wall budget; the blocks
found; the ratio dense / decomposed; the relative difference of the two margins. With
``--certify``, also ``delaystab certify FILE --json`` (the default table) within the budget.
Growth exponents (log-log slope of wall time against states) over the rings.

Run:  python benchmarks/scale.py [--sizes 8 16 32 64] [--budget 120] [--certify]
          [--networks ring random path ring1] [--dense-budget SECONDS]

Measured 2026-12-18 on the 2-core machine (wall seconds of each command, process start
included, about 1.5 s). Second session, after certificates were solved block by block
(`delaystab.lmi.blocks`) and large programmes proven in rigorous float intervals
(`delaystab.kernel.float_proof`):

  python benchmarks/scale.py --networks ring --sizes 4 8 16 32 64 --certify --budget 120
  network      states  derive s       blocks   exact s   dense s dense/dec margin diff  certify s certified/exact
  ring-4            8       1.5        8 (4)       1.7       1.6      0.94     0.0e+00        2.1          1.0000
  ring-8           16       1.7       16 (6)       1.7       1.7      1.01     4.2e-16        2.5          1.0000
  ring-16          32       1.5      32 (10)       1.7       2.2      1.30     1.4e-16        4.3          1.0000
  ring-32          64       1.5      64 (18)       1.8       3.7      2.08     5.7e-16        3.7          1.0000
  ring-64         128       1.8     128 (34)       2.2      11.7      5.41     2.8e-16        7.4          1.0000

  python benchmarks/scale.py --networks path random --sizes 8 32 --certify --budget 150
  path-8           24       1.3        whole       1.6       1.5      0.99    both inf        1.7     every delay
  path-32          96       1.9        whole       4.2       4.3      1.04    both inf        4.6     every delay
  random-8         24       2.0        3 (3)       1.7       1.6      0.95    both inf        1.9     every delay
  random-32        96       1.7        3 (3)       2.1       3.3      1.60    both inf        3.3     every delay

  python benchmarks/scale.py --networks ring1 --sizes 100 --certify --budget 300
  ring1-100       100       1.9     100 (51)       2.6       9.5      3.73     9.9e-16        6.9          1.0000
  python benchmarks/scale.py --networks ring1 --sizes 300 --certify --budget 240
  ring1-300       300       3.5    300 (151)       4.3     112.6     25.91     1.1e-15       34.2          1.0000
  python benchmarks/scale.py --networks ring1 --sizes 1000 --certify --budget 300
  ring1-1000     1000      22.9   1000 (501)      23.8   > 300 s         -           -    > 300 s               -

Third session (the same day): attempts proven block by block and the whole system once per
certificate (`BlockCertifier.confirm`), each command run alone but with other jobs on the
machine:

  delaystab certify FILE --json   (ring1-300: 113 s with the second session's code, 68 s now,
                                   the same certificates, run one after the other)
  delaystab certify FILE --json   (ring1-1000, under cProfile: 819 s wall; 425 s of it the 8
                                   whole-system proofs of the rebuilt 1,000-state matrices,
                                   about 200 s the block proofs of 501 distinct blocks)

Fourth session (the same day): the float proof's Cholesky by LAPACK (blocked) instead of a
column loop, and each system's exact matrices converted to float/interval once:

  python benchmarks/scale.py --networks ring1 --sizes 1000 --certify --budget 420 --dense-budget 60
  ring1-1000     1000      22.7   1000 (501)      23.1    > 60 s         -           -      225.1          1.0000

(`/usr/bin/time -v delaystab certify FILE --json` on the same file: 240 s wall with another
job running, 5.5 GB peak resident memory, the same certificates as the third session's.)

2026-12-25 (certify's anytime table merged; the machine shared with three other sessions,
load average 2 for the first figure, 6 to 7.6 for the second):

  /usr/bin/time -v delaystab certify ring-64.yaml       (scale.ring(64), 128 states)
      10.6 s wall, 264 MB peak; the crossing-set row proves the exact margin (1.0000) in 2.0 s,
      the LMI rows up to Bessel-Legendre N=2 0.99997; about 3 s of the 10.6 is importing
      cvxpy (4.1-4.7 s alone under load 6), 7.3 s (under cProfile) the whole-system proofs.
  /usr/bin/time -v py-spy record -- delaystab certify ring1-1000.yaml    (1,000 states)
      before: the crossing-set row's exact search for rational blocks (a 999 x 999 rational
      characteristic polynomial, 85 s alone under load, then Horner steps with its degree-200
      factor) was still running when the run (under cProfile) was stopped after 5 minutes,
      for blocks the kernel refuses anyway (more than 24 states). Now refused in 2.9 s (`rational_blocks.largest_block_at_least`:
      a factor of degree 100 modulo a prime), and the whole table took 12 min 55 s wall under
      load 6-7.6, 5.58 GB peak, Bessel-Legendre N=2 range 0.99997 of exact. Where the time
      went (py-spy samples): 48 % the kernel's whole-system proofs of the settled
      certificates (37 % evaluating the 1,000-state programme's blocks in interval
      arithmetic, dense products with the rebuilt decision matrices; 7.5 % Cholesky), 10 %
      rebuilding the whole system's matrices from the blocks', 9 % cert_system (the exact
      reduction), 7.5 % the block plan (decomposition, eigh, exact conversion), 6 % the
      solver, 5 % the exact analysis, 3 % the block proofs.

First session (the same day, before the block-by-block certificates), for the sizes not run
again:

  python benchmarks/scale.py --networks path random --sizes 8 32 100 --certify --budget 150
  path-100      300       3.4  whole       85.2     99.5       1.17  both inf          76.8  every delay
  random-100    300       3.0  3 (3)        9.3     39.4       4.24  both inf          12.5  every delay
  python benchmarks/scale.py --networks ring1 --sizes 100 1000 --budget 180
  ring1-1000   1000      25.8  1000 (501)  23.1   > 180 s         -  -
  (ring-8 and ring-64 certify: > 60 s then.)

The self-delayed ring of 64 two-DOF arms (128 states) takes
2.2 + 7.4 = 9.6 s (exact + certify; target < 10 s), certified 1.0000 of exact (target >=
0.999); the random graph of 100 three-DOF arms (300 states) 9.3 + 12.5 s (target < 60 s); the
pinned path of 32 arms with a full SPD weight per edge (96 states, no structure) 4.2 s exact
(target < 30 s) and a verified certificate of every constant delay in 4.6 s (the explicit
certificate; target >= 0.9 x exact in < 10 min); the ring of 1,000 one-DOF agents 23.1 s exact
(target < 60 s), and 225 s certify (target < 5 min; 819 s in the third session, when the
float proof factorised column by column in Python and re-converted the 1,000 x 1,000 exact
matrices for every programme built).
"""

from __future__ import annotations

import argparse
import json
import math
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

ARM2 = """robot:
  model: planar-rods
  links: [{mass: 1.0, length: 0.3}, {mass: 0.5, length: 0.25}]
controller: {lambda: 3.0, K: 8.0, boundary_layer: 0.02}
reference:
  q_d: ["0.4*sin(0.5*t)", "0.2*sin(0.5*t)"]
"""
ARM3 = """robot:
  model: planar-point-masses
  gravity: 9.81
  links: [{mass: 8.0, length: 0.4}, {mass: 6.0, length: 0.3}, {mass: 0.5, length: 0.3}]
controller: {lambda: [5.0, 5.0, 4.0], K: 20.0, boundary_layer: 0.05}
reference:
  q_d: ["0.5*sin(t)", "0.4*sin(t)", "0.3*sin(t)"]
"""
ARM1 = """robot:
  model: planar-rods
  links: [{mass: 1.0, length: 0.3}]
controller: {lambda: 3.0, K: 8.0, boundary_layer: 0.02}
reference:
  q_d: ["0.4*sin(0.5*t)"]
"""


def _agents(p):
    return [f"A{i + 1}" for i in range(p)]


def _file(name, dof, agents, scheme, edges, tau, robot, pinning=None):
    lines = [f"name: {name}", f"dof: {dof}", f"agents: [{', '.join(agents)}]", "coupling:",
             f"  scheme: {scheme}", "  edges:"]
    lines += [f"    - {{between: [{a}, {b}], weight: {w}}}" for a, b, w in edges]
    if pinning:
        lines.append("  pinning: {" + ", ".join(f"{a}: {g}" for a, g in pinning.items()) + "}")
    lines += ["delay:", f"  tau: {tau}", "", robot]
    return "\n".join(lines)


def ring(p):
    a = _agents(p)
    return _file(f"Self-delayed ring of {p} two-DOF arms", 2, a, "self-delayed",
                 [(a[i], a[(i + 1) % p], 1.0) for i in range(p)], 0.05, ARM2)


def ring1(p):
    a = _agents(p)
    return _file(f"Self-delayed ring of {p} one-DOF agents", 1, a, "self-delayed",
                 [(a[i], a[(i + 1) % p], 1.0) for i in range(p)], 0.05, ARM1)


def random_graph(p, seed=1):
    rng = random.Random(seed)
    a = _agents(p)
    pairs = {(i, i + 1) for i in range(p - 1)}
    pairs |= {(i, j) for i in range(p) for j in range(i + 2, p) if rng.random() < 3.0 / p}
    w = "[2.0, 1.5, 1.0]"
    return _file(f"Cross-coupled random graph of {p} three-DOF arms", 3, a, "cross-coupled",
                 [(a[i], a[j], w) for i, j in sorted(pairs)], 0.1, ARM3, pinning={a[0]: 1.0})


def path(p, seed=2):
    rng = random.Random(seed)
    a = _agents(p)
    edges = []
    for i in range(p - 1):
        # a full SPD weight: M M^T + I with a random M, rounded to 2 decimals, symmetric
        m = [[rng.uniform(-0.6, 0.6) for _ in range(3)] for _ in range(3)]
        s = [[round(sum(m[r][k] * m[c][k] for k in range(3)) + (1.5 if r == c else 0.0), 2)
              for c in range(3)] for r in range(3)]
        s = [[s[min(r, c)][max(r, c)] for c in range(3)] for r in range(3)]
        edges.append((a[i], a[i + 1], "[" + ", ".join("[" + ", ".join(f"{x:g}" for x in row) + "]"
                                                     for row in s) + "]"))
    return _file(f"Pinned path of {p} three-DOF arms, a full SPD weight per edge", 3, a,
                 "cross-coupled", edges, 0.1, ARM3, pinning={a[0]: 1.0})


NETWORKS = {"ring": ring, "random": random_graph, "path": path, "ring1": ring1}


def run(args, budget):
    """(wall seconds, parsed JSON or None, status) of ``delaystab ARGS --json``."""
    t0 = time.perf_counter()
    try:
        out = subprocess.run([sys.executable, "-m", "delaystab", *args, "--json"], cwd=ROOT,
                             capture_output=True, text=True, timeout=budget)
    except subprocess.TimeoutExpired:
        return time.perf_counter() - t0, None, f"> {budget:g} s"
    wall = time.perf_counter() - t0
    try:
        data = json.loads(out.stdout)
    except json.JSONDecodeError:
        return wall, None, f"exit {out.returncode}: {out.stderr.strip().splitlines()[-1:]}"
    return wall, data, "ok"


def slope(points):
    """Least-squares slope of log(time) against log(states)."""
    pts = [(math.log(n), math.log(t)) for n, t in points if t and t > 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx if sxx else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--networks", nargs="+", default=["ring", "random", "path"],
                    choices=list(NETWORKS))
    ap.add_argument("--sizes", nargs="+", type=int, default=[4, 8, 16, 32])
    ap.add_argument("--budget", type=float, default=120.0, help="wall seconds per command")
    ap.add_argument("--dense-budget", type=float, default=None,
                    help="wall seconds for the dense exact (default: --budget)")
    ap.add_argument("--certify", action="store_true")
    args = ap.parse_args(argv)
    print(f"{'network':12} {'states':>6} {'derive s':>9} {'blocks':>12} {'exact s':>9} "
          f"{'dense s':>9} {'dense/dec':>9} {'margin diff':>11}"
          + (f" {'certify s':>10} {'certified/exact':>15}" if args.certify else ""), flush=True)
    growth = {}
    with tempfile.TemporaryDirectory() as tmp:
        for net in args.networks:
            for p in args.sizes:
                f = Path(tmp) / f"{net}-{p}.yaml"
                f.write_text(NETWORKS[net](p))
                t_der, der, s_der = run(["derive", str(f)], args.budget)
                states = der.get("states") if der else None
                t_dec, dec, s_dec = run(["exact", str(f), "--no-check"], args.budget)
                t_den, den, s_den = run(["exact", str(f), "--no-check", "--no-structure"],
                                        args.dense_budget or args.budget)
                blocks = "-"
                if dec and dec.get("decomposition"):
                    d = dec["decomposition"]
                    blocks = f"{d['block_count']} ({len(d['blocks'])})"
                elif dec:
                    blocks = "whole"
                states = states or (dec or den or {}).get("states")
                diff = "-"
                if dec and den:
                    m1, m2 = dec.get("delay_margin"), den.get("delay_margin")
                    if m1 is None and m2 is None:
                        diff = "both inf"
                    elif m1 is not None and m2 is not None:
                        diff = f"{abs(m1 - m2) / max(abs(m2), 1e-300):.1e}"
                    else:
                        diff = "DIFFER"
                ratio = f"{t_den / t_dec:.2f}" if dec and den else "-"
                line = (f"{net + '-' + str(p):12} {states or '-':>6} "
                        f"{(f'{t_der:.1f}' if der else s_der):>9} {blocks:>12} "
                        f"{(f'{t_dec:.1f}' if dec else s_dec):>9} "
                        f"{(f'{t_den:.1f}' if den else s_den):>9} {ratio:>9} {diff:>11}")
                if args.certify:
                    t_c, cert, s_c = run(["certify", str(f)], args.budget)
                    best = "-"
                    if cert:
                        verified = [r for r in cert.get("certificates", []) if r.get("verified")]
                        rows = [r for r in verified if r.get("claim") == "range"]
                        top = max((r.get("tau_certified") or 0 for r in rows), default=0)
                        m = cert["exact"]["delay_margin"]
                        if any(r.get("claim") == "delay-independent" for r in verified):
                            best = "every delay"
                        else:
                            best = f"{top / m:.4f}" if top and m else "none"
                    line += f" {(f'{t_c:.1f}' if cert else s_c):>10} {best:>15}"
                print(line, flush=True)
                if states and dec:
                    growth.setdefault(net, []).append((states, t_dec))
    for net, pts in growth.items():
        k = slope(pts)
        if k is not None:
            print(f"growth of exact (decomposed) on {net}: time ~ states^{k:.2f}")


if __name__ == "__main__":
    main()
