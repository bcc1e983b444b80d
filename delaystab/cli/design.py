"""``delaystab design``: the gains that meet a delay margin, a decay rate or a tracking gain,
certified (`delaystab.gain_design`; delays in s, rates in 1/s)."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import EXIT_NEGATIVE, EXIT_OK, closing, emit, is_text, number, progress, values
from .parents import TABLE_FORMATS, inputs


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(formats=TABLE_FORMATS)], name="design", help="choose gains for a delay margin, a decay rate or a tracking gain",
        description="Tune the file's coupling weights and/or pinning gains (their structure "
                    "kept: scalar, diagonal, or a full matrix scaled; positive, at most "
                    "--max-gain) by nonsmooth optimisation of the exact delay margin, decay "
                    "rate or tracking gain, then certify the target on the designed network (certify's table; "
                    "the target raised internally when the certificate falls short). Writes the "
                    "designed file (--out) and its certificates (--certificate). Exit code 0 "
                    "when the target is met and certified, 1 when not.",
        epilog="examples:\n"
               "  delaystab design examples/self_delayed_ring.yaml --target margin=0.6 "
               "--out ring_designed.yaml --certificate ring_cert.json\n"
               "  delaystab verify ring_cert.json ring_designed.yaml\n"
               "  delaystab design examples/mixed_weights_pinned.yaml --target decay=0.2 "
               "--tune pinning",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--target", metavar="margin=H|decay=ALPHA|tracking=E",
                   help="a delay margin H [s] (every constant delay in [0, H]), a decay rate "
                        "ALPHA [1/s] at the delay --tau, a tracking gain E (the L2 gain from "
                        "q_d to zeta at --tau at most E), or several, comma-separated, each "
                        "with an optional weight W* (decay=0.5,2*tracking=1.1); required "
                        "unless --reaching")
    p.add_argument("--tau", type=number(above=0, delay=True), help="the delay [s] of a decay or tracking target "
                                             "(default: the file's largest delay)")
    p.add_argument("--tune", default="weights", choices=("weights", "pinning", "lambda", "all"),
                   help="what to tune (default: weights)")
    p.add_argument("--method", default="nonsmooth", choices=("nonsmooth", "lmi"),
                   help="nonsmooth optimisation of the exact quantities (default), or the LMI "
                        "synthesis (descriptor Wirtinger criterion, slacks and gains "
                        "alternated; one margin or decay target)")
    p.add_argument("--max-gain", type=number(above=0), default=10.0,
                   help="the bound on every gain's largest eigenvalue (default 10)")
    p.add_argument("--reaching", action="store_true",
                   help="instead of a target: raise the sliding gain K of URDF/MJCF arms to "
                        "the reaching condition's estimate (seed eq. 15, over the joint box "
                        "for robot.reaching's model error; an ESTIMATE, not a proof) times "
                        "--safety; exit 1 when no K meets it")
    p.add_argument("--safety", type=number(above=1), default=1.5,
                   help="with --reaching: the factor on the estimated K (default 1.5)")
    p.add_argument("--samples", type=number(low=2, high=2 ** 20, integer=True), metavar="N",
                   help="with --reaching: the Sobol sample's size, a power of two (default: "
                        "robot.reaching.samples, 4096)")
    p.add_argument("--out", metavar="DESIGNED.yaml",
                   help="write the designed network file: the input with the changed values "
                        "written in (comments and layout kept), and print the unified diff")
    p.add_argument("--diff", metavar="CHANGES.diff",
                   help="write the unified diff from the input to the designed file here "
                        "instead of printing it")
    p.add_argument("--certificate", metavar="CERT.json",
                   help="write the certificates of the designed network (delaystab verify)")
    return p


def run(args) -> int:
    from ..errors import SpecError
    from ..gain_design import design

    if args.reaching == bool(args.target):
        raise SpecError("give --target (a margin, decay or tracking target) or --reaching, "
                        "one of them", key="--target" if not args.reaching else "--reaching")
    if args.reaching:
        from ..gain_design.reaching_gain import design_reaching
        result = design_reaching(args.file, safety=args.safety, samples=args.samples)
        return _written(result, args)
    bar = progress(args, "design")
    try:
        result = design(args.file, args.target, tau=args.tau, tune=args.tune,
                        max_gain=args.max_gain, values=values(args.set), progress=bar,
                        method=args.method)
    finally:
        closing(bar)
    return _written(result, args)


def _written(result, args) -> int:
    """Write the designed file, its diff and certificates as asked; print; the exit code."""
    if args.out:
        Path(args.out).write_text(result.text, encoding="utf-8")
    changes = result.diff(tofile=args.out)
    if args.diff:
        Path(args.diff).write_text(changes, encoding="utf-8")
    if args.certificate and getattr(result, "certify_results", None):
        from ..certificates.bundle import write_bundle
        write_bundle(result.certify_results, args.certificate)
    emit(result, args)
    if args.out and is_text(args) and not args.diff:
        print(f"wrote {args.out}; its changes:" if changes else
              f"wrote {args.out}: the file's values unchanged")
        print(changes, end="")
    return EXIT_OK if result.ok else EXIT_NEGATIVE
