"""certify's anytime table against its time budget: the certified ratio (best verified range
certificate / exact delay margin) the default table reaches with ``--budget`` 10, 60 and
300 s, beside each fixed criterion's ratio and time.

Networks (network files as a user writes them, into a temporary directory):
- ring-P:   self-delayed ring of P two-DOF planar arms (`scale.ring`), 2P states;
- ring1-P:  self-delayed ring of P one-DOF agents (`scale.ring1`), P states;
- path-P:   pinned path of P three-DOF arms, a different full 3x3 SPD weight per edge,
            self-delayed coupling, nominal delay 0.05 s (`agent_sparse.network`), 3P states;
- random-P: cross-coupled random graph of P three-DOF arms, one agent pinned (`scale.random_graph`),
            3P states.

Each command is a fresh process (``python -m delaystab certify FILE --json ...``, process
start included, about 2-3 s) with a wall limit of twice its budget plus 60 s (fixed
criteria: ``--fixed-limit``). The default table's columns: the wall seconds, the ratio and
the command's peak resident memory [GB] for each budget ("crossing-set" rows count: they are proven certificates too; the LMI-only ratio
is printed after a slash). The fixed criteria's: ``--method M --kind range`` (Jensen,
Wirtinger, Bessel-Legendre N=2), their ratio and wall seconds; ``--sparsity agent`` is added
for networks past 48 states (the full matrices are out of reach there). "> L s": stopped at
the limit.

Run:  python benchmarks/anytime.py [--quick] [--networks ring ring1 path random]
          [--sizes ...] [--budgets 10 60 300] [--fixed-limit 300] [--no-fixed]

``--quick``: the 48-state pinned path and the 128-state ring only, budgets 10 and 60 s, no fixed
criteria (4 minutes on the 2-core machine at a load average of 6-7, 2026-12-25). The full
run (four shapes, 30 to 1,000 states, three budgets, three fixed criteria each) has not been
run yet; its commands' limits add up to about 6 hours at most (12 networks x (3 budgets at
2 b + 60 s, 3 fixed criteria at --fixed-limit)), and the 1,000-state ring alone takes about
13 minutes per budget under load (its cheap rows exceed every budget).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import agent_sparse  # noqa: E402
import scale  # noqa: E402

NETWORKS = {
    "ring": (scale.ring, 2),
    "ring1": (scale.ring1, 1),
    "path": (lambda p: agent_sparse.network(p, 3, False), 3),
    "random": (scale.random_graph, 3),
}
#: agents per shape for the full run (30 to 1,000 states)
SIZES = {"ring": (15, 64, 500), "ring1": (30, 300, 1000), "path": (10, 16, 32),
         "random": (10, 32, 100)}
QUICK = (("path", 16), ("ring", 64))
FIXED = (("jensen", None), ("wirtinger", None), ("bessel-legendre", 2))


#: runs a command and prints its peak resident memory [KiB] (getrusage of its own children:
#: the one command) on stderr's last line
PEAK = ("import resource, subprocess, sys; r = subprocess.run(sys.argv[1:]); "
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr); "
        "sys.exit(r.returncode)")
#: the peak resident memory [GB] of the last `run`
peak_gb = [float("nan")]


def run(args, limit):
    """(wall seconds, parsed JSON or None, status) of ``delaystab certify ARGS --json``; its
    peak resident memory in `peak_gb`."""
    t0 = time.perf_counter()
    peak_gb[0] = float("nan")
    try:
        out = subprocess.run([sys.executable, "-c", PEAK, sys.executable, "-m", "delaystab",
                              "certify", *args, "--json"],
                             cwd=ROOT, capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return time.perf_counter() - t0, None, f"> {limit:g} s"
    wall = time.perf_counter() - t0
    try:
        peak_gb[0] = int(out.stderr.strip().splitlines()[-1]) / 2 ** 20
    except (IndexError, ValueError):
        pass
    try:
        return wall, json.loads(out.stdout), "ok"
    except json.JSONDecodeError:
        return wall, None, f"exit {out.returncode}"


def ratios(data):
    """(best verified range certificate / exact margin over every row, over the LMI rows
    only); None without a finite exact margin."""
    margin = data["exact"]["delay_margin"]
    if not margin:
        return None
    every, lmi = 0.0, 0.0
    for r in data["certificates"]:
        if r.get("verified") and r.get("claim") == "range" and r.get("tau_certified") and \
                not (r.get("interval") or [0])[0]:
            every = max(every, r["tau_certified"] / margin)
            if r.get("method") != "crossing-set":
                lmi = max(lmi, r["tau_certified"] / margin)
    return every, lmi


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--networks", nargs="+", choices=list(NETWORKS), default=list(NETWORKS))
    ap.add_argument("--sizes", nargs="+", type=int, help="agents (default: per shape, SIZES)")
    ap.add_argument("--budgets", nargs="+", type=float, default=[10.0, 60.0, 300.0])
    ap.add_argument("--fixed-limit", type=float, default=300.0)
    ap.add_argument("--no-fixed", action="store_true")
    args = ap.parse_args(argv)
    if args.quick:
        cases, budgets, fixed = QUICK, [10.0, 60.0], ()
    else:
        cases = [(n, p) for n in args.networks for p in (args.sizes or SIZES[n])]
        budgets, fixed = args.budgets, () if args.no_fixed else FIXED
    head = f"{'network':12} {'states':>6} {'exact h':>9}"
    head += "".join(f" {f'budget {b:g}: s':>15} {'ratio all/LMI':>14} {'GB':>5}" for b in budgets)
    head += "".join(f" {_label(m, o) + ' s':>12} {'ratio':>7}" for m, o in fixed)
    print(head, flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for net, p in cases:
            make, dof = NETWORKS[net]
            f = Path(tmp) / f"{net}-{p}.yaml"
            f.write_text(make(p))
            margin = None
            cells = []
            for b in budgets:
                wall, data, status = run([str(f), "--budget", f"{b:g}"], 2 * b + 60)
                if data is None:
                    cells.append(f" {status:>15} {'-':>14} {'-':>5}")
                    continue
                margin = data["exact"]["delay_margin"]
                r = ratios(data)
                cells.append(f" {wall:>15.1f} {('-' if r is None else f'{r[0]:.4f}/{r[1]:.4f}'):>14}"
                             f" {peak_gb[0]:>5.2f}")
            for m, o in fixed:
                extra = ["--method", m, "--kind", "range"] + ([] if o is None else ["--order", str(o)])
                if p * dof > 48:
                    extra += ["--sparsity", "agent"]
                wall, data, status = run([str(f), *extra], args.fixed_limit)
                r = ratios(data) if data else None
                cells.append(f" {(f'{wall:.1f}' if data else status):>12} "
                             f"{('-' if r is None else f'{r[0]:.4f}'):>7}")
            exact = "-" if margin is None else f"{margin:.6f}"
            print(f"{net + '-' + str(p):12} {p * dof:>6} {exact:>9}" + "".join(cells), flush=True)


def _label(method, order):
    return {"jensen": "Jensen", "wirtinger": "Wirt."}.get(method, f"BL{order}")


if __name__ == "__main__":
    main()
