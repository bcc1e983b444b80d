"""``delaystab certify``: verified Lyapunov-Krasovskii certificates of delay margins [s]
(`delaystab.lmi.certify`), written with ``--out`` as a bundle (`delaystab.certificates.bundle`).
"""

from __future__ import annotations

import argparse
import sys

from .. import limits
from .common import (EXIT_NEGATIVE, EXIT_OK, closing, emit, is_text, load, load_numeric, number,
                     progress, values)
from .parents import TABLE_FORMATS, inputs
from ..model.switching import SwitchingNetwork


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(formats=TABLE_FORMATS)], name="certify", help="certify delay margins with verified Lyapunov-Krasovskii LMIs",
        description="Search, for each Lyapunov-Krasovskii criterion, the largest delay it "
                    "certifies (every returned matrix proven definite in ball arithmetic, "
                    "no trust in the solver), beside the exact margin, and decide the "
                    "file's nominal delay (with several delays, tau and h are the largest "
                    "delay, all link delays scaled together). Exit code 0 when the nominal "
                    "delay is certified, "
                    "1 when not, 2 on bad input, 3 on a solver or internal failure.",
        epilog="examples:\n  delaystab certify examples/paper_three_arms.yaml\n"
               "  delaystab certify examples/literature/gu_p192.yaml --method bessel-legendre "
               "--order 3 --kind point\n"
               "  delaystab certify examples/literature/gu_p193.yaml --out cert.json && "
               "delaystab verify cert.json",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--method", choices=method_choices(),
                   help="one criterion (default: the hierarchy up to Bessel-Legendre N=3, cut to "
                        "the affordable criteria unless --thorough; "
                        "coupled-bessel-legendre: several commensurate delays, one functional "
                        "over the stacked history)")
    p.add_argument("--order", type=int, metavar="N", help="Bessel-Legendre order (default 2)")
    p.add_argument("--kind", choices=["point", "range", "time-varying"],
                   help="the claim searched (default: range and point, and time-varying when "
                        "the file's delay is)")
    p.add_argument("--rate", type=number(low=0, exact=True), metavar="MU",
                   help="rate bound |tau'(t)| <= MU for time-varying claims, read exactly "
                        "(default: the file's; none given: any rate). Below the file's bound, "
                        "or for a delay whose rate the file does not bound, the certificates "
                        "are shown as assumptions and do not certify the file's delay")
    p.add_argument("--decay", type=number(above=0, high=limits.MAX_DECAY), metavar="ALPHA",
                   help="also certify a decay rate e^(-ALPHA t): the largest delay with it, "
                        "and the best rate at the nominal delay [1/s]")
    p.add_argument("--l2", nargs="?", const="d", choices=["d", "reference"], default=None,
                   help="also certify a bound on the L2 gain to zeta at the nominal delay, "
                        "beside the exact peak gain: from d(t) (the default), or from the "
                        "reference q_d (--l2 reference: the tracking gain)")
    p.add_argument("--solver", choices=["auto", "clarabel", "scs"], default="auto",
                   help="SDP solver (auto: Clarabel for small problems; SCS, warm-started, with "
                        "Clarabel as the fallback for large ones)")
    p.add_argument("--tau-max", type=number(above=0, high=limits.MAX_TAU_MAX), metavar="T",
                   help="largest delay searched when the margin is infinite [s]")
    p.add_argument("--out", metavar="CERT.json", help="write the certificates")
    p.add_argument("--robust", action="store_true",
                   help="one functional for the file's whole uncertainty box (delay ranges, "
                        "weight intervals, measurement errors; the default for a file that "
                        "states them), proven at its vertices, beside the worst case found")
    p.add_argument("--no-structure", action="store_true",
                   help="solve the system whole (no block-by-block solve of a system that "
                        "decomposes; the certificates are of the whole system either way)")
    p.add_argument("--budget", type=number(low=0, high=limits.MAX_BUDGET), metavar="SECONDS",
                   help="the default table's time budget [s] (default 90): after the cheap "
                        "rows, heavier criteria and sparsity patterns are tried while their "
                        "predicted cost (from this run's own solve times) fits in what is "
                        "left, until 0.99 of the exact margin is certified; the table names "
                        "what was not run and its predicted cost. Ctrl-C returns the rows "
                        "finished so far (and --out writes their certificates)")
    p.add_argument("--quick", action="store_true",
                   help="the cheap rows only (--budget 0)")
    p.add_argument("--thorough", action="store_true",
                   help="the whole hierarchy up to Bessel-Legendre N=3 (and higher orders for "
                        "a far stability window), whatever it costs (default: the criteria "
                        "whose matrix inequalities are small enough to take seconds; a note "
                        "names the ones left out)")
    p.add_argument("--sparsity", choices=["agent", "neighbour"],
                   help="restrict the decision matrices to one block per agent (agent), or to "
                        "the blocks of an agent and its neighbours (neighbour), with --method, "
                        "for a network's full state: sound, more conservative, and the solver "
                        "decomposes the matrix inequalities along the graph (large networks)")
    return p


def method_choices() -> list[str]:
    """The ``--method`` choices: the kernel's registry (`delaystab.kernel.CRITERIA`), the
    criteria with a programme for constant delays (importing no solver)."""
    from ..kernel import constant_delay_methods
    return constant_delay_methods()


def run(args) -> int:
    from ..errors import NotCertifiable
    from ..lmi import certify
    from ..lmi.request import not_certified, resolve_methods

    resolve_methods(args.method, args.order)          # a bad criterion: before any work
    spec = load(args)
    if args.robust or getattr(spec, "uncertainty", None):
        return _robust(spec, args)
    switching = isinstance(spec, SwitchingNetwork)
    source = spec if switching else load_numeric(args, spec)[1]
    bar = None if switching else progress(args, "certify")
    try:
        result = certify(source, values=values(args.set) if switching else None,
                         method=args.method, order=args.order,
                         kinds=None if args.kind is None else (args.kind,), solver=args.solver,
                         tau_max=args.tau_max, rate="file" if args.rate is None else args.rate,
                         decay=args.decay, l2=args.l2, progress=bar,
                         structure=not args.no_structure, thorough=args.thorough,
                         sparsity=args.sparsity, budget=0.0 if args.quick else args.budget)
    except NotCertifiable as err:            # an answer: exit 1 with the reason
        result = not_certified(source, err, values(args.set) if switching else None)
    finally:
        closing(bar)
    return _finish(result, args)


def _robust(spec, args) -> int:
    """certify on a file stating uncertainty (`delaystab.lmi.robust.certify_file`)."""
    from ..lmi.robust import certify_file, write_certificate
    note = (lambda line: print("certify --robust: " + line, file=sys.stderr)) \
        if sys.stderr.isatty() and not args.quiet else None     # the growth, before solving
    result = certify_file(spec, solver=args.solver, values=values(args.set), method=args.method,
                          order=args.order, kinds=args.kind, rate=args.rate, decay=args.decay,
                          l2=args.l2, sparsity=args.sparsity, note=note)
    emit(result, args)
    if args.out:
        written = write_certificate(result, args.out)
        if is_text(args):
            print(f"Certificate written to {args.out} (re-check: delaystab verify {args.out})."
                  if written else f"Nothing is certified: no certificate written to {args.out}.")
    return EXIT_OK if result.ok else EXIT_NEGATIVE


def _finish(result, args) -> int:
    """Write the certificates (--out), print the result, and its exit code."""
    from ..certificates.bundle import bundle, write_bundle
    if args.out:
        write_bundle(result, args.out)        # whole or not at all
    emit(result, args)
    if args.out and is_text(args):
        print(f"Certificates written to {args.out} (re-check: delaystab verify {args.out})."
              if bundle(result)["certificates"] else
              f"An empty list of certificates written to {args.out}: nothing is certified.")
    return EXIT_OK if result.ok else EXIT_NEGATIVE
