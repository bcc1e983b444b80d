"""The nonsmooth spectral design against the LMI-based synthesis, on design.py's problems.

    python benchmarks/design_lmi.py [--problems 0 2] [--max-iter 10] [--criterion wirtinger]

For each problem of `benchmarks/design.py` (``PROBLEMS``, index 0-4): `delaystab.design.
design` (BFGS with gradient sampling on the exact margin / decay, certification included)
and `delaystab.design.lmi_synthesis.synthesize` (descriptor Wirtinger LMI, alternating
slacks and gains) on the same `AffineFamily`, from the same file gains, for the same aim
(the target raised 2 %, design's first round). Printed per problem: the exact quantity
reached (delay margin [s] or decay rate [1/s] at the file's delay, `delaystab.design.
_measure` on the designed file) by each and their ratio (LMI / design; >= 1: the LMI
synthesis reaches as much), the design's own objective (shortfall + pull, as design.py) for
each, the times (the LMI's synthesis alone, and with its certification; ratio (LMI +
certification) / design), the solver's unproven LMI value, and whether certify's table
(`delaystab.lmi.table.certify` on the designed file, exactly as design() does) certifies
each result. A family the LMI synthesis refuses (a consensus mode that does not decouple)
is printed as refused, with the reason. Not a test: nothing fails on a slow machine.

Measured 2026-12-22 (2-core machine shared with other jobs; all five problems, 3 min 13 s):
the exact quantity LMI / design 1.140, 1.014, 1.030, 1.008 on problems 0-3 (both certified
on all four; the LMI's gains a little further from the file's: objective 0.000205 vs
0.000174, 0.00172 vs 0.000992, 8.55e-05 vs 7.72e-05, 0.000725 vs 0.000707); time (LMI +
certification) / design 0.17, 0.20, 0.52, 8.27 (problem 3: 9 states, two delays, a 54-row
Wirtinger LMI, about 5 s per Clarabel solve); problem 4 (the cross-coupled star) refused:
its disagreement does not decouple. ``--criterion jensen`` is faster (the ring: 6.7 s) but
more conservative (problem 1: decay 0.436 after 10 iterations, not certified for 0.5).
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def problems():
    """design.py's PROBLEMS (imported by path: ``benchmarks`` is not a package)."""
    spec = importlib.util.spec_from_file_location("_design_bench", ROOT / "benchmarks" / "design.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.PROBLEMS


def lmi_design(path, target, tune, max_iter, criterion):
    """The LMI synthesis on design()'s family, the gains written and certified as design()
    writes and certifies them. -> dict."""
    from delaystab import spec as specs
    from delaystab.design import (RAISE, _certified, _designed_yaml, _lambda, _measure,
                                  _objective, _rounded, parse_target)
    from delaystab.design.family import AffineFamily
    from delaystab.design.gains import apply, bounds, tunable
    from delaystab.design.lmi_synthesis import synthesize
    from delaystab.lmi.table import certify
    from delaystab.symbolic.error_dde import derive
    t0 = time.perf_counter()
    kind, goal = parse_target(target)
    text = Path(path).read_text(encoding="utf-8")
    net = specs.loads(text, file=str(path))
    gains = tunable(net, tune, 10.0)
    base = derive(net).numeric()
    at = scale = max(base.taus)
    p0 = np.array([g.value for g in gains])
    lower, upper = bounds(gains)
    p0 = np.clip(p0, lower, upper)
    family = AffineFamily.from_function(lambda p: derive(apply(net, gains, p)).numeric(), p0,
                                        tuple(g.name for g in gains), lower, upper,
                                        consensus_dimension=base.consensus_dimension,
                                        name=net.name)
    aim = goal * RAISE[0]
    f = _objective(family, kind, aim, at, p0)
    out = {"f_design": lambda p: f(np.asarray(p, dtype=float))[0]}
    try:
        r = synthesize(family, kind, aim, None if kind == "margin" else at, p0=p0,
                       max_iter=max_iter, criterion=criterion)
    except ValueError as e:
        out.update(refused=str(e), seconds=time.perf_counter() - t0)
        return out
    t_syn = time.perf_counter() - t0
    p = np.clip(_rounded(r.p), lower, upper)
    lam = _lambda(net, tune, kind, aim, 10.0, [])
    data = _designed_yaml(text, str(path), gains, p, lam)
    designed = specs.loads(data, file=str(path))
    checked = designed if kind == "margin" or abs(at - scale) <= 1e-12 * scale \
        else specs.at_factor(designed, at / scale)
    cert = certify(derive(checked), decay=goal if kind == "decay" else None,
                   tau_max=None if kind == "decay" else max(10.0, 2 * goal))
    certified, by, value = _certified(cert, kind, goal, at)
    after = _measure(kind, at, goal, derive(designed).numeric())
    out.update(p=p, lmi=r, seconds_synth=t_syn, seconds=time.perf_counter() - t0,
               certified=certified, certified_by=by, certified_value=value,
               q=after["delay_margin" if kind == "margin" else "decay"], f=f(p)[0])
    return out


def main() -> None:
    import os
    os.environ["RUST_BACKTRACE"] = "0"   # a Clarabel panic (caught: infeasible) in one line
    from delaystab.design import design
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problems", type=int, nargs="*", help="indices into design.py's PROBLEMS")
    ap.add_argument("--max-iter", type=int, default=10)
    ap.add_argument("--criterion", default="wirtinger", choices=("wirtinger", "jensen"))
    args = ap.parse_args()
    probs = problems()
    chosen = range(len(probs)) if args.problems is None else args.problems
    print(f"{'problem':<44} {'q design':>9} {'q lmi':>9} {'q ratio':>7} {'f design':>9} "
          f"{'f lmi':>9} {'design s':>8} {'lmi s':>7} {'+cert s':>7} {'t ratio':>7} "
          f"{'lmi value':>9} {'iters':>5} {'cert design':>11} {'cert lmi':>8}", flush=True)
    for i in chosen:
        rel, target, tune = probs[i]
        path = ROOT / rel
        kind = target.partition("=")[0]
        t0 = time.perf_counter()
        d = design(path, target, tune=tune)
        t_design = time.perf_counter() - t0
        q_d = d.after["delay_margin" if kind == "margin" else "decay"]
        L = lmi_design(path, target, tune, args.max_iter, args.criterion)
        f_d = L["f_design"]([a for _, _, a in d.gains])
        name = f"{i} {Path(rel).stem} {target} --tune {tune}"
        if "refused" in L:
            print(f"{name:<44} {q_d:>9.4g} {'-':>9} {'-':>7} {f_d:>9.3g} {'-':>9} "
                  f"{t_design:>8.1f} {L['seconds']:>7.2f} {'-':>7} {'-':>7} {'-':>9} {'-':>5} "
                  f"{str(d.certified):>11} {'refused':>8}", flush=True)
            print(f"  > refused: {L['refused']}", flush=True)
            continue
        r = L["lmi"]
        ratio = L["q"] / q_d if q_d not in (0, math.inf) else math.nan
        print(f"{name:<44} {q_d:>9.4g} {L['q']:>9.4g} {ratio:>7.3f} {f_d:>9.3g} "
              f"{L['f']:>9.3g} {t_design:>8.1f} {L['seconds_synth']:>7.2f} "
              f"{L['seconds']:>7.1f} {L['seconds'] / t_design:>7.2f} "
              f"{(r.lmi_value if r.lmi_value is not None else math.nan):>9.4g} "
              f"{r.iterations:>5} {str(d.certified):>11} {str(L['certified']):>8}", flush=True)
        print(f"  > lmi: {r.status}; history {[round(v, 4) for v in r.history]}; gains "
              f"{np.round(L['p'], 4).tolist()}; certified by {L['certified_by']} "
              f"({L['certified_value']}); design: gains "
              f"{[round(a, 4) for _, _, a in d.gains]}, certified by {d.certified_by} "
              f"({d.certified_value})", flush=True)
    sys.exit(0)


if __name__ == "__main__":
    main()
