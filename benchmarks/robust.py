"""Robust margins: per system, the certified robust bound of the largest delay (one
functional over the box's vertices, the best of Jensen, Wirtinger and Bessel-Legendre N=2,
`delaystab.lmi.robust`), the functional kept, the worst case found (the
smallest exact delay margin over the box, `delaystab.exact_analysis.worst_case`), their
ratio, the vertex count and the times.

    python benchmarks/robust.py [--quick] [--varying-only]

Systems: the scalar closed forms x' = -a x + b x(t - tau), b in an interval (exact robust
margin arccos(-a/c)/sqrt(c^2 - a^2) at the largest |b| = c), the files of tests/data/robust/,
the seed's three arms with independent link delays in [0, 0.4] s and +-20 % measurement
gain on every agent (tests/data/robust/seed_measurement.yaml), and a two-delay box (a pinned
self-delayed line, link delays in [0, 0.4] s and [0, 0.6] s) whose exact margin along the
box's scaling comes from the exact two-delay region (`delaystab.exact_analysis.delay_region`):
its ratio is certified / exact, the true gap.

Time-varying delays (the second table): the same boxes with every uncertain delay
time-varying, tau_k(t) in its range with |tau_k'| <= mu, mu in `RATES` (and unbounded): the
certified bound of the Jensen + reciprocally convex functional (`delaystab.kernel.
robust_varying`) per rate, beside the constant-delay references: the exact constant margin
(an upper bound of every time-varying margin) and, for x' = -x(t - tau(t)) at any rate, the
sharp 3/2 of the Myshkis-Yorke theorem.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from delaystab.exact_analysis.worst_case import comparison_margin, worst_margin  # noqa: E402
from delaystab.lmi.robust import FUNCTIONAL_NAMES, certify_robust  # noqa: E402
from delaystab.spec.network_file import load, loads  # noqa: E402
from delaystab.symbolic.uncertain import derive_uncertain  # noqa: E402

SCALAR = "system:\n  A: [[{a}]]\n  delays:\n    - {{B: [[{{range: [{lo}, {hi}]}}]], tau: [0, 1]}}\n"
CASES = [("scalar a=1, b in [-3, -1.2]", SCALAR.format(a=-1, lo=-3, hi=-1.2), 1, 3),
         ("scalar a=0, b in [-1.5, -0.5]", SCALAR.format(a=0, lo=-1.5, hi=-0.5), 0, 1.5),
         ("scalar a=2, b in [-1, 1.5]", SCALAR.format(a=-2, lo=-1, hi=1.5), None, None)]
FILES = ["pinned_self_delayed", "pinned_weights", "seed_measurement"]
TWO_DELAYS = ("two-delay pinned self-delayed line", """dof: 1
agents: [a, b, c]
coupling:
  scheme: self-delayed
  edges:
    - {between: [a, b], weight: 1.0, tau: [0, 0.4]}
    - {between: [b, c], weight: 2.0, tau: [0, 0.6]}
  pinning: {a: 1.0}
""")
#: the rate bounds of the time-varying table
RATES = ("0", "0.1", "0.5", "0.9", "unbounded")
#: x' = -x(t - tau): exact constant margin pi/2, and 3/2 at any rate (Myshkis-Yorke)
SCALAR_POINT = "system:\n  A: [[0]]\n  delays:\n    - {B: [[-1]], tau: [0, 1]}\n"
VARYING = [("x' = -x(t - tau), tau in [0, 1]", SCALAR_POINT, "pi/2 = 1.5708; any rate: 3/2"),
           ("scalar a=1, b in [-3, -1.2]", SCALAR.format(a=-1, lo=-3, hi=-1.2), "0.675511"),
           ("pinned_self_delayed", None, "worst found 0.420294"),
           ("pinned_weights", None, "-")]


def row(name, u, exact=None, starts=16, region=False):
    t0 = time.perf_counter()
    worst = worst_margin(u, starts=starts)
    t_worst = time.perf_counter() - t0
    compared = worst
    if region:                      # the exact margin along the box's scaling
        t1 = time.perf_counter()
        compared = comparison_margin(u)
        exact = compared.value
        t_worst = time.perf_counter() - t1
    report = certify_robust(u, worst=compared)
    cert = report.certified_margin
    fmt = (lambda x: "-" if x is None else "inf" if math.isinf(x) else f"{x:.6g}")
    ratio = "-" if report.gap is None else f"{report.gap:.3f}"
    note = report.refused or ("box certified" if report.box_certified else "box not certified")
    kept = "-" if report.order is None else FUNCTIONAL_NAMES[report.order]
    if report.order is None and report.certified_margin is not None:
        kept = "consensus"
    print(f"| {name} | {fmt(cert)} | {kept} | {fmt(worst.value)} | {fmt(exact)} | {ratio} | "
          f"{report.vertices} | {t_worst:.1f} | {report.seconds:.1f} | {note[:60]} |")


def varying_table() -> None:
    """The certified bound of the largest delay per rate bound mu (every uncertain delay
    time-varying with |tau'| <= mu), and the time of each certification."""
    print("| system | " + " | ".join(f"mu = {mu}" for mu in RATES) +
          " | constant reference [s] | certify time [s] |")
    print("|---|" + "---:|" * len(RATES) + "---|---:|")
    for name, text, reference in VARYING:
        if text is None:
            text = (ROOT / "tests" / "data" / "robust" / f"{name}.yaml").read_text()
        cells, seconds = [], 0.0
        for mu in RATES:
            varied = re.sub(r"tau: \[([^\]]*)\]", rf"tau: {{range: [\1], rate: {mu}}}", text)
            report = certify_robust(derive_uncertain(loads(varied, file=name)))
            seconds += report.seconds
            c = report.certified_margin
            cells.append("-" if c is None else "inf" if math.isinf(c) else f"{c:.6g}")
        print(f"| {name} | " + " | ".join(cells) + f" | {reference} | {seconds:.1f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="4 random starts instead of 16")
    ap.add_argument("--varying-only", action="store_true",
                    help="only the time-varying table")
    args = ap.parse_args()
    starts = 4 if args.quick else 16
    if args.varying_only:
        varying_table()
        return
    print("| system | certified tau_max [s] | functional | worst found [s] | exact [s] | ratio "
          "| vertices | worst-case time [s] | certify time [s] | |")
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---|")
    for name, text, a, c in CASES:
        exact = None if a is None else math.acos(-a / c) / math.sqrt(c * c - a * a)
        row(name, derive_uncertain(loads(text, file=name)), exact, starts)
    for name in FILES:
        row(name, derive_uncertain(load(ROOT / "tests" / "data" / "robust" / f"{name}.yaml")),
            None, starts)
    name, text = TWO_DELAYS
    row(name, derive_uncertain(loads(text, file="two_delays.yaml")), None, starts, region=True)
    print()
    varying_table()


if __name__ == "__main__":
    main()
