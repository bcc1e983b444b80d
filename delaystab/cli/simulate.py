"""``delaystab simulate``: time-domain runs of the arms or of the error DDE
(`delaystab.sim.simulate`; times and delays in s)."""

from __future__ import annotations

import argparse
import sys

from .. import limits
from . import figure_files
from .common import EXIT_NEGATIVE, EXIT_OK, closing, emit, load, number, progress, values
from .parents import inputs


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(json_help="print the summary as JSON (--format json)")],
        name="simulate", help="simulate the networked SMC arms (or the linear error DDE) in time",
        description="Integrate the full nonlinear closed loop of the file's robots (seed eqs. "
                    "6-13), or its linear sliding-phase error DDE (--linear, or a file without "
                    "a robot section; a raw DDE starts from x = 1), and print a summary.",
        epilog="examples:\n  delaystab simulate examples/paper_three_arms.yaml --plot run.png\n"
               "  delaystab simulate examples/paper_three_arms.yaml --sweep-tau 0:1:200 "
               "--record-dt 0.01 --out sweep.npz\n"
               "  delaystab simulate examples/paper_three_arms.yaml --linear --out zeta.csv\n"
               "tau: the largest delay, all link delays scaled together (per-link delays "
               "0.05-0.3 s at --tau 0.6: 0.1-0.6 s); --uniform-tau: every link at one value\n"
               "exit codes: 0 every run reached t_end, 1 a run blew up (see the message), "
               "2 bad input",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tau", type=number(low=0, delay=True), metavar="X",
                   help="tau [s]: the largest delay, all link delays scaled together (each "
                        "delay c_k of the file becomes X c_k / max c_k, as exact, certify, "
                        "validate and sweep read tau; one delay value: every link at X)")
    p.add_argument("--sweep-tau", metavar="A:B:N",
                   help="a batch of N values of tau from A to B [s] (as --tau: the largest "
                        "delay, all link delays scaled together)")
    p.add_argument("--uniform-tau", type=number(low=0, delay=True), metavar="X",
                   help="every link's delay set to one value X [s] instead (the file's "
                        "delays replaced)")
    p.add_argument("--t-end", type=number(above=0, high=limits.MAX_T_END), metavar="T", help="end time [s] (file: simulation.t_end)")
    p.add_argument("--dt", type=number(above=0, high=limits.MAX_T_END), metavar="DT", help="step [s] (file: simulation.dt)")
    p.add_argument("--record-dt", type=number(above=0, high=limits.MAX_T_END), metavar="R",
                   help="interval between recorded samples [s] (default: every step)")
    p.add_argument("--linear", action="store_true", help="integrate the linear error DDE")
    p.add_argument("--engine", choices=("pinocchio", "mujoco"), default="pinocchio",
                   help="what moves URDF arms (robot: {urdf: FILE} or {model: ur3, ur5, ur10, "
                        "panda, xarm7, z1, double_pendulum}): Pinocchio's dynamics (the "
                        "robots extra) or MuJoCo (the mujoco extra)")
    p.add_argument("--ideal", action="store_true",
                   help="with --engine mujoco: without the URDF's joint damping, friction "
                        "and stops")
    p.add_argument("--out", metavar="FILE", help="save the arrays (.npz) or a table (.csv)")
    p.add_argument("--plot", metavar="PATH", help="save a figure of the run(s) (PNG, SVG, PDF "
                                                  "or PGF by the suffix)")
    return p


def run(args) -> int:
    from ..sim import simulate
    from ..sim.result import SimulationResult

    if args.plot:
        figure_files.checked(args.plot)
    spec = load(args)
    if args.out:
        SimulationResult.check_path(args.out)
    sweep = _sweep(args.sweep_tau) if args.sweep_tau else None
    bar = progress(args, "simulating")
    try:
        result = simulate(spec, tau=args.tau, sweep=sweep, uniform_tau=args.uniform_tau,
                          linear=args.linear, t_end=args.t_end,
                          dt=args.dt, record_dt=args.record_dt, values=values(args.set),
                          progress=bar, engine=args.engine, ideal=args.ideal)
    finally:
        closing(bar)
    if getattr(args, "verbose", False):
        from ..sim import c_backend
        if c_backend.last_choice:
            print(f"delaystab simulate: {c_backend.last_kind} loop {c_backend.last_choice}",
                  file=sys.stderr)
    if args.out:
        result.save(args.out)
    if args.plot:
        from ..presentation.plotting import detached_figures
        with detached_figures():
            figure_files.write(result.plot(), args.plot)
    emit(result, args)
    for line in result.blowup_notes():
        print(f"delaystab: simulate: {line}", file=sys.stderr)
    return EXIT_OK if result.ok else EXIT_NEGATIVE   # a diverging run is an answer


def _sweep(text: str):
    """``a:b:n`` -> n delays from a to b [s] (inclusive)."""
    from .common import number_range
    a, b, n = number_range(text, "--sweep-tau", delay=True, form="START:STOP:COUNT, e.g. 0:1:200")
    import numpy as np
    return np.linspace(a, b, n)
