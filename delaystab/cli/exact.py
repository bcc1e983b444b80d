"""``delaystab exact``: the exact analysis (`delaystab.exact_analysis.analysis.exact`) and its chart."""

from __future__ import annotations

import argparse
import sys

from .. import limits
from . import figure_files
from .common import (EXIT_NEGATIVE, EXIT_OK, closing, emit, load, load_numeric, number, progress,
                     refuse_table, values)
from .parents import TABLE_FORMATS, inputs
from ..model.switching import SwitchingNetwork


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(formats=TABLE_FORMATS)], name="exact", help="exact roots, delay margin and stability intervals",
        description="Exact stability analysis of the file's linear DDE: the rightmost "
                    "characteristic roots (spectral collocation, Newton-polished), every "
                    "imaginary-axis crossing of the delay ray, the stability intervals and "
                    "the delay margin, cross-checked; Padé predictions beside them. Exit code "
                    "0 when stable at the nominal delay, 1 when not.",
        epilog="examples:\n  delaystab exact examples/literature/gu_p192.yaml\n"
               "  delaystab exact examples/paper_three_arms.yaml --plot chart.png --gain-range 0.2:4\n"
               "  delaystab exact examples/symbolic_ring.yaml --set a=2,h=0.4 --json",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tau", type=number(low=0, delay=True), help="compute the roots at this tau [s]: the largest "
                                             "delay, all link delays scaled together")
    p.add_argument("--roots", type=number(low=1, high=limits.MAX_COUNT, integer=True), default=10, metavar="K", help="rightmost roots (10)")
    p.add_argument("--tau-max", type=number(above=0, high=limits.MAX_TAU_MAX), help="examine delays up to this [s] "
                   "(default: max(10, 10 x nominal))")
    p.add_argument("--plot", metavar="PATH", help="write a stability chart (PNG, SVG, PDF or PGF "
                                                  "by the suffix)")
    p.add_argument("--gain-range", metavar="[NAME=]LO:HI[:N]",
                   help="add to the chart the abscissa against a parameter of the file, or "
                        "against a factor on all coupling weights (no NAME)")
    p.add_argument("--method", choices=["auto", "sweep", "kronecker"], default="auto",
                   help="how to find the crossings (default auto)")
    p.add_argument("--pade", dest="pade", action="store_true", default=False,
                   help="compare with Padé approximations of order 1-8 (default off, as in "
                        "the library)")
    p.add_argument("--no-pade", dest="pade", action="store_false", help=argparse.SUPPRESS)
    p.add_argument("--gains", action="store_true", help="exact peak (L2) gains")
    p.add_argument("--no-check", action="store_true", help="skip the cross-check")
    p.add_argument("--no-structure", action="store_true",
                   help="analyse the system whole (no block decomposition first)")
    p.add_argument("--sparse", action="store_true",
                   help="the sparse path for large unstructured systems: rightmost roots by "
                        "shift-invert Arnoldi and the first crossing by a scan (uses --tau, "
                        "--roots, --tau-max, --json only)")
    p.add_argument("--prove", action="store_true",
                   help="also prove the stability set (a crossing-set certificate checked by "
                        "the kernel: every window's ends enclosed, the digits proven)")
    p.add_argument("--worst", action="store_true",
                   help="search the file's uncertainty box (delay ranges, weight intervals, "
                        "measurement errors) for its least stable point: the largest "
                        "spectral abscissa and the smallest delay margin found, each point "
                        "computed exactly (exit 1 when a point is unstable)")
    p.add_argument("--table", choices=("crossings", "windows", "roots"),
                   help="the table of --format csv, latex or markdown: the imaginary-axis "
                        "crossings (default), the stability windows of the delay, or the "
                        "rightmost roots")
    return p


def run(args) -> int:
    from ..errors import SpecError
    from ..exact_analysis.analysis import exact

    if args.plot:
        figure_files.checked(args.plot)
    if args.table and args.format in ("text", "json"):
        raise SpecError("applies to --format csv, latex or markdown only",
                        key="--table")
    if args.sparse:
        refuse_table(args, "exact --sparse has none")
    spec = load(args)
    if args.worst:                  # the uncertainty box's least stable point
        from ..exact_analysis.worst_case import worst_case
        from ..spec.network_file import with_values
        refuse_table(args, "exact --worst has none")
        result = worst_case(with_values(spec, values(args.set)), tau_max=args.tau_max)
        emit(result, args)
        return EXIT_OK if result.ok else EXIT_NEGATIVE
    if isinstance(spec, SwitchingNetwork):
        refuse_table(args, "a switching file's analysis (each mode alone) has none")
        return _switching(args, spec)
    spec, symbolic, dde = load_numeric(args, spec)
    if not dde.terms:
        raise SpecError("the system has no delayed term: nothing to analyse along the delay",
                        file=args.file)
    if args.gain_range and not args.plot:
        raise SpecError("draws a chart: give --plot PATH too", key="--gain-range")
    gain_range = _gain_range(args.gain_range) if args.gain_range else None
    if gain_range is not None:
        from ..exact_analysis.gain_curve import check_name
        check_name(symbolic, gain_range[0])
    if args.sparse:
        from ..exact_analysis.sparse_margin import exact_sparse
        result = exact_sparse(dde, tau=args.tau, roots=args.roots, tau_max=args.tau_max)
        emit(result, args)
        return EXIT_OK if result.ok else EXIT_NEGATIVE
    bar = progress(args, "exact")
    try:
        from ..exact_analysis.analysis import of_graph
        from ..symbolic.sliding_loop import sliding_loop
        result = exact(dde, tau=args.tau, roots=args.roots, tau_max=args.tau_max, pade=args.pade,
                       gains=args.gains, method=args.method, check=not args.no_check,
                       progress=bar, structure=not args.no_structure,
                       loop=sliding_loop(symbolic))
        if args.prove:          # the exact ErrorDDE (the file's rationals) is proven
            from ..lmi.crossing_set import with_proof
            result = with_proof(symbolic, result)
        result = of_graph(result, symbolic)
    finally:
        closing(bar)
    if args.plot:
        from threadpoolctl import threadpool_limits
        with threadpool_limits(limits=1, user_api="blas"):     # as the analysis itself
            _plot(args, symbolic, dde, result, gain_range)
    emit(result, args, table=args.table)
    if args.verbose:
        print(result.timing_text(), file=sys.stderr)
    return EXIT_OK if result.ok else EXIT_NEGATIVE


def _switching(args, spec) -> int:
    """Every mode of a switching file alone (`delaystab.exact_analysis.switching.exact_modes`)."""
    from ..errors import SpecError
    from ..exact_analysis.switching import exact_modes

    for option in ("plot", "gain_range", "sparse"):
        if getattr(args, option):
            raise SpecError("not available for a switching file (coupling.modes) yet",
                            key="--" + option.replace("_", "-"))
    result = exact_modes(spec, values(args.set), tau=args.tau, roots=args.roots,
                         tau_max=args.tau_max, pade=args.pade, gains=args.gains,
                         method=args.method, check=not args.no_check,
                         structure=not args.no_structure)
    emit(result, args)
    return EXIT_OK if result.ok else EXIT_NEGATIVE


def _plot(args, symbolic, dde, result, gain_range):
    import numpy as np

    from ..exact_analysis.gain_curve import gain_curve
    from ..presentation.plotting import detached_figures

    curve = None
    if gain_range is not None:
        name, lo, hi, n = gain_range
        curve = gain_curve(symbolic, name, np.linspace(lo, hi, n), taus=result.nominal_taus,
                           values=values(args.set))
    with detached_figures():
        figure_files.write(result.plot(system=dde, gain_curve=curve), args.plot)


def _gain_range(text: str):
    """``[NAME=]LO:HI[:N]`` -> (name, lo, hi, n); the name ``gain`` without NAME."""
    from ..errors import SpecError

    from .common import number_range

    name, sep, rng = text.partition("=")
    if not sep:
        name, rng = "gain", text
    lo, hi, n = number_range(rng, "--gain-range", count=41, form="[NAME=]LO:HI[:N]")
    if not (hi > lo) or n < 2:
        raise SpecError(f"expected LO < HI and N >= 2, got {text!r}", key="--gain-range")
    return name.strip(), lo, hi, n
