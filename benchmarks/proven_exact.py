"""Proven exact stability sets: the crossing-set certificate (`delaystab.lmi.crossing_set`,
checked by `delaystab.kernel.crossing_set`) on every examples/ file and literature benchmark
it applies to (constant commensurate delays), beside the best Lyapunov-Krasovskii row.

For each file: the states (of the disagreement when there is a consensus mode) and the rational
blocks the proof used; the proven stability windows [s] (each end an enclosure); the largest
relative width of a window end (hi - lo) / hi; the time to find the certificate (the
floating-point analysis, the blocks, the claims) and to verify it (the kernel's check of the
written certificate alone, as `delaystab verify` runs it); and, with --lmi, the best ratio of
an LMI row of the default table (`delaystab certify`: its certified h over the exact end of
the nominal window). ``--ring P`` adds the self-delayed ring of P two-DOF arms of
benchmarks/scale.py (2P states).

Run:  python benchmarks/proven_exact.py [--lmi] [--ring 64] [--files F ...]

Measured 2026-12-25 on the shared 2-core machine (load 3-5 from other jobs), find and verify
in seconds, `python benchmarks/proven_exact.py` and `--ring 64` (--lmi not re-run this
time: the LMI rows are untouched by the crossing-set proof):

  file                                    states  blocks  find  verify  rel width
  benchmarks/data/pinned_ring_mixed.yaml      12   whole  0.43    0.44    5.3e-12
  benchmarks/data/ring_three_delays.yaml       6   whole  0.11    0.03    1.0e-11
  examples/literature/gu_p192.yaml             2   whole  0.03    0.00    4.7e-12
  examples/literature/gu_p193.yaml             2   whole  0.03    0.01    2.4e-11
  examples/literature/peet_example_d.yaml      2   whole  0.05    0.01    2.4e-11
  examples/self_delayed_ring.yaml             10      10  0.10    0.02    5.3e-12
  tests/data/dense_three_delays.yaml          12   whole  0.24    3.22    7.5e-12
  tests/data/stability_switches.yaml           2   whole  0.04    0.01    6.4e-12
  tests/data/tangency.yaml                     2   whole  0.36    0.01    4.6e-12
  ring-64 (128 states, 126 disagreement)     126      22  1.78    1.13    5.3e-12

(the other rows: every constant delay proven for the delay-independent benchmarks and the
consensus networks; not applicable, in one line, for the switching files, the time-varying
delays, the star (no invariant complement), the symbolic file, panda_pinned (a 21-state
block with delay multiples up to 5: degree 105 in z, beyond 100) and the 30-state pinned
ring: "30 states in one block, beyond the kernel's budget of 24 states per block: no exact
split exists (only the multiples of I commute with A and every B_k, computed exactly)".)
"find" is `prove` without its own kernel check, which takes about what "verify" does: so
the dense 12-state block with delays h, 2h, 3h (resultant of degree 864, height 2200 bits)
is found and checked in about 3.5 s. The same run of the previous kernel (all complex roots
of the resultant's unit-circle part enclosed, then the real ones kept; a full factorisation)
took 23.39 s to verify it (find 0.35), and 1.26 s for the ring (find 2.55). With the
kernel's budget raised to 32 states (not shipped), the 30-state pinned ring is proven whole
(margin [0, 0.24268583572...) s) in 91 s of checking (under cProfile, 53 s of CPU): its
resultant has degree 1620.
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

FILES = sorted([*(ROOT / "examples").glob("*.yaml"), *(ROOT / "examples" / "literature").glob("*.yaml"),
                ROOT / "benchmarks" / "data" / "ring_three_delays.yaml",
                ROOT / "benchmarks" / "data" / "pinned_ring_mixed.yaml",
                ROOT / "benchmarks" / "data" / "pinned_ring_30.yaml",
                ROOT / "tests" / "data" / "tangency.yaml",
                ROOT / "tests" / "data" / "dense_three_delays.yaml",
                ROOT / "tests" / "data" / "stability_switches.yaml",
                ROOT / "tests" / "data" / "ring_touch.yaml"])


def width(p) -> float | None:
    ends = [e for lo, hi in p.stable_intervals() for e in (lo, hi) if e is not None]
    return max(((b - a) / b for a, b in ends), default=None)


def best_lmi(dde) -> str:
    from delaystab.lmi.table import certify
    r = certify(dde)
    ratios = []
    for row in r.table():
        if row["row"].method != "crossing-set" and row["ratio"] not in ("-", None):
            ratios.append(float(row["ratio"]))
        elif row["row"].method != "crossing-set" and row["h"] == "inf":
            ratios.append(1.0)
    return f"{max(ratios):.5f}" if ratios else "none"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lmi", action="store_true", help="also run the default table (slow)")
    ap.add_argument("--ring", type=int, nargs="*", default=[], help="rings of P agents")
    ap.add_argument("--files", nargs="*", type=Path)
    args = ap.parse_args(argv)
    import delaystab
    from delaystab.lmi.crossing_set import prove
    from delaystab.kernel import check
    print(f"{'file':42} {'states':>6} {'blocks':>8} {'find s':>7} {'verify s':>8} "
          f"{'rel width':>9} {'LMI ratio':>9}  proven windows [s]", flush=True)
    cases = [(str(f.relative_to(ROOT)) if f.is_absolute() else str(f), lambda f=f: delaystab.derive(f))
             for f in (args.files or FILES)]
    for p_ in args.ring:
        import scale
        cases.append((f"ring-{p_} (benchmarks/scale.py)",
                       lambda p_=p_: delaystab.derive(delaystab.loads(scale.ring(p_)))))
    for name, load in cases:
        try:
            dde = load()
        except Exception as err:                    # a file needing --set, say
            print(f"{name:42} {'-':>6} {'-':>8} {'-':>7} {'-':>8} {'-':>9} {'-':>9}  "
                  f"not loaded: {str(err).splitlines()[0][:80]}")
            continue
        t0 = time.perf_counter()
        p = prove(dde)
        find = time.perf_counter() - t0 - p.seconds.get("check", 0.0)
        if not p.proven:
            print(f"{name:42} {'-':>6} {'-':>8} {find:7.2f} {'-':>8} {'-':>9} {'-':>9}  "
                  f"{p.reason}", flush=True)
            continue
        t0 = time.perf_counter()
        assert check(copy.deepcopy(p.certificate)).proven
        verify = time.perf_counter() - t0
        states = p.certificate["model"]["states"] - (p.theorem["consensus_dimension"] or 0)
        blocks = f"{len(p.blocks)}" if p.blocks else "whole"
        w = width(p)
        lmi = best_lmi(dde) if args.lmi else "-"
        print(f"{name:42} {states:>6} {blocks:>8} {find:7.2f} {verify:8.2f} "
              f"{'-' if w is None else f'{w:.1e}':>9} {lmi:>9}  {p.digits()}", flush=True)


if __name__ == "__main__":
    main()
