"""``delaystab validate``: simulations against the certificates and the exact spectrum
(`delaystab.validation.agreement`; delays in s, rates in 1/s)."""

from __future__ import annotations

import argparse

from .common import EXIT_NEGATIVE, EXIT_OK, closing, emit, load, progress, refuse_table, values
from .parents import TABLE_FORMATS, inputs


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(file="a network or system file (YAML)",
                                formats=TABLE_FORMATS)], name="validate", help="check simulations against the certificate and the exact spectrum",
        description="Simulate the file's system at delays inside the certified range and beyond "
                    "the exact margin (or at long delays when it is stable for every delay): the "
                    "linear error DDE and, with robots, the full nonlinear arms, with the "
                    "reference frozen at q_d(0), no disturbances and generic initial offsets "
                    "(switching files too; the output says so); compare the measured exponential rate of the distance to "
                    "consensus (or of the state) with the spectral abscissa. tau: the largest delay, "
                    "all link delays scaled together. A file stating uncertainty: runs of the "
                    "linear error DDE at the corners and random points of the certified "
                    "robust box, each of which must decay. Exit code 0 when "
                    "everything agrees, 1 when not.",
        epilog="example:\n  delaystab validate examples/self_delayed_ring.yaml",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--engine", choices=("pinocchio", "mujoco"), default="pinocchio",
                   help="what moves URDF arms in the full-loop runs: Pinocchio's dynamics "
                        "or MuJoCo (the mujoco extra)")
    return p


def run(args) -> int:
    from ..validation.agreement import validate

    spec = load(args)
    if getattr(spec, "uncertainty", None):           # the robust box: its own runs
        from ..validation.robust import validate_robust_file
        refuse_table(args, "the robust validation has none")
        result = validate_robust_file(spec, values=values(args.set))
        emit(result, args)
        return EXIT_OK if result.ok else EXIT_NEGATIVE
    bar = progress(args, "validate: simulating")
    try:
        result = validate(args.file, values=values(args.set), progress=bar,
                          engine=args.engine)
    finally:
        closing(bar)
    emit(result, args)
    return EXIT_OK if result.ok else EXIT_NEGATIVE
