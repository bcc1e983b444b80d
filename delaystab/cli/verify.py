"""``delaystab verify``: re-check a certificate file with the trusted kernel alone
(`delaystab.certificates.bundle.verify`)."""

from __future__ import annotations

import argparse

from .common import EXIT_NEGATIVE, EXIT_OK, emit, number, values
from .parents import inputs


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(file="a certificate file written by delaystab certify --out",
                                set_help="a parameter value for MODEL", set_default=[])],
        name="verify", help="re-check certificates without any solver",
        description="Derive the theorem each certificate states from its exact model and what "
                    "it proves (the trusted kernel, delaystab.kernel), rebuild every matrix "
                    "inequality from the decision matrices and prove each definite in ball "
                    "arithmetic; with MODEL, require each certificate to be about that file's "
                    "system (every matrix exactly) and its theorem to cover every delay the "
                    "file declares (constant or time-varying, with its bounds and rate, and "
                    "the switching). The last line says how many are proven (\"8/8 "
                    "certificates proven\"). Exit code 0 when every certificate is proven "
                    "(and about MODEL), 1 when one is not, 2 when a file is unreadable or "
                    "malformed (one line naming the file and the JSON path).",
        epilog="example:\n  delaystab verify cert.json examples/literature/gu_p192.yaml --verbose",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("model", nargs="?", help="the network or raw-system file the certificates "
                   "must be about (re-derived exactly and compared)")
    p.add_argument("--tau", type=number(above=0, delay=True, exact=True), metavar="T",
                   help="compare with MODEL at its delays scaled together, constant, so that "
                        "the largest is T [s], exactly the rational typed (0.1 is 1/10; p/q "
                        "too): the certificates of a design at a delay other than the file's")
    return p


def run(args) -> int:
    """Exit 0: every certificate proven (and about MODEL, covering its declared delays, when
    given); 1: one is not; 2: the certificate file (or MODEL, or --tau) is unreadable or
    malformed. The verdict printed is the theorem the trusted kernel derives, never a stored
    text."""
    from ..certificates.bundle import verify
    from ..certificates.robust import is_robust_file, verify_robust

    if is_robust_file(args.file):               # one functional over a box (certify --robust)
        result = verify_robust(args.file, args.model, values=values(args.set))
        emit(result, args, verbose=args.verbose)
        return EXIT_OK if result.ok else EXIT_NEGATIVE
    result = verify(args.file, args.model, values=values(args.set) if args.model else None,
                    tau=args.tau)
    emit(result, args, verbose=args.verbose)
    return EXIT_OK if result.ok else EXIT_NEGATIVE
