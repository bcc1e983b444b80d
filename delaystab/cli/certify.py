"""``delaystab certify``: verified Lyapunov-Krasovskii certificates of delay margins [s]
(`delaystab.lmi.certify`), written with ``--out`` as a bundle (`delaystab.certificates.bundle`).
"""

from __future__ import annotations

import argparse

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
    """The ``--method`` choices: the criteria of the kernel's registry
    (`delaystab.kernel.CRITERIA`) with a programme for constant delays (the time-varying
    ones run with ``--kind time-varying``)."""
    from ..kernel import CRITERIA
    return [c.name for c in CRITERIA.values() if c.build is not None
            and {"point", "range", "delay-independent"} & set(c.kinds)]


def _either(names) -> str:
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]


def _method(args) -> tuple:
    """(method, order) of ``--method`` and ``--order`` (the criterion's default order)."""
    from ..kernel import CRITERIA
    crit = CRITERIA[args.method]
    if not crit.orders:
        return args.method, None
    return args.method, crit.default_order if args.order is None else args.order


def run(args) -> int:
    from ..errors import NotCertifiable, SpecError
    from ..kernel import CRITERIA
    from ..lmi import certify
    from ..lmi.default_table import check_methods
    from ..lmi.result import NotCertified

    if args.order is not None and (args.method is None or not CRITERIA[args.method].orders):
        ordered = [m for m in method_choices() if CRITERIA[m].orders]
        raise SpecError(f"applies to --method {_either(ordered)} only (the default table runs "
                        "its own orders)", key="--order")
    if args.order is not None:
        check_methods([(args.method, args.order)], (args.method,))    # before any work
    spec = load(args)
    if isinstance(spec, SwitchingNetwork):
        from ..spec.network_file import largest_delay, with_values
        return _certify_switching(spec, args,
                                  largest_delay(with_values(spec, values(args.set))))
    if args.robust or getattr(spec, "uncertainty", None):
        from ..errors import SpecError
        from ..lmi.robust import certify_file, write_certificate
        for flag in ("method", "order", "kind", "rate", "decay", "l2", "sparsity"):
            if getattr(args, flag) is not None:
                raise SpecError("a robust certificate is one functional over the box "
                                "(Jensen, one block per delay): no other claim or criterion",
                                key="--" + flag)
        from ..spec.network_file import with_values
        result = certify_file(with_values(spec, values(args.set)), solver=args.solver)
        emit(result, args)
        if args.out and is_text(args):
            print(f"Certificate written to {args.out} (re-check: delaystab verify {args.out})."
                  if write_certificate(result, args.out) else
                  f"Nothing is certified: no certificate written to {args.out}.")
        elif args.out:
            write_certificate(result, args.out)
        return EXIT_OK if result.ok else EXIT_NEGATIVE
    spec, symbolic, dde = load_numeric(args, spec)
    methods = None if args.method is None else [_method(args)]
    kinds = None if args.kind is None else (args.kind,)
    rate = "file" if args.rate is None else args.rate
    bar = progress(args, "certify")
    try:
        result = certify(symbolic, methods=methods, kinds=kinds, solver=args.solver,
                         tau_max=args.tau_max, rate=rate, decay=args.decay, l2=args.l2,
                         progress=bar, structure=not args.no_structure,
                         thorough=args.thorough, sparsity=args.sparsity)
    except NotCertifiable as err:            # an answer: exit 1 with the reason
        result = NotCertified(symbolic.name, max(dde.taus, default=0.0), str(err))
    finally:
        closing(bar)
    return _finish(result, args)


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


def _certify_switching(spec, args, nominal_tau) -> int:
    """certify on a switching network: the common functional over its modes for arbitrary
    switching (`delaystab.lmi.switching`), range claims of the Bessel-Legendre family."""
    from ..errors import NotCertifiable, SpecError
    from ..kernel import CRITERIA
    from ..lmi.result import NotCertified
    from ..lmi.switching import METHODS, certify_switching
    from ..spec.network_file import with_values
    from ..symbolic.switching import mode_systems
    for flag, given in (("--kind", args.kind), ("--rate", args.rate), ("--decay", args.decay),
                        ("--l2", args.l2), ("--sparsity", args.sparsity)):
        if given is not None:
            raise SpecError("a switching network is certified by a common functional over its "
                            "modes (range claims for arbitrary switching): no other kind of "
                            "claim", key=flag)
    if args.method is not None and not CRITERIA[args.method].switched:
        switched = [m for m in method_choices() if CRITERIA[m].switched]
        raise SpecError(f"a switching network: {_either(switched)}", key="--method")
    methods = METHODS if args.method is None else [_method(args)]
    net = with_values(spec, values(args.set)) if args.set else spec
    try:
        result = certify_switching(mode_systems(net), methods=methods, solver=args.solver,
                                   tau_max=args.tau_max, name=spec.name)
    except NotCertifiable as err:            # an answer: exit 1 with the reason
        result = NotCertified(spec.name, nominal_tau, str(err))
    return _finish(result, args)
