"""``delaystab report``: one self-contained HTML (and PDF) report (`delaystab.reporting`)."""

from __future__ import annotations

import argparse
import sys

from .common import EXIT_NEGATIVE, EXIT_OK, closing, emit, progress, values
from .parents import inputs


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(json_help='print {"ok", "status", "file", "out", "pdf", "verdict", '
                                          '"verdict_ok", "seconds", "bytes"} (--format json)')],
        name="report", help="write one self-contained HTML report: derivation, exact analysis, "
                       "certificates, simulations, proofs",
        description="Run every analysis on the file (derive, exact, certify, simulate and "
                    "validate, proofs) and write one self-contained HTML document: figures "
                    "embedded, styles inline, equations in MathML (no network access needed "
                    "to view it). Exit code 0 when the nominal delay is certified, 1 when not.",
        epilog="examples:\n  delaystab report examples/paper_three_arms.yaml -o report.html\n"
               "  delaystab report examples/literature/gu_p192.yaml -o gu.html --quick\n"
               "  delaystab report examples/paper_three_arms.yaml -o r.html --pdf r.pdf  "
               "(A4; needs Chromium, or pip install 'delaystab[pdf]')\n"
               "  delaystab report examples/paper_three_arms.yaml -o r.html --pdf r.pdf "
               "--paper letter",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-o", "--out", required=True, metavar="REPORT.html", help="the HTML file to write")
    p.add_argument("--pdf", metavar="REPORT.pdf",
                   help="also write a PDF (headless Chromium when installed, else WeasyPrint)")
    p.add_argument("--paper", choices=("a4", "letter"), default="a4",
                   help="the PDF's paper size (default: a4)")
    p.add_argument("--quick", action="store_true",
                   help="skip the long simulations (nonlinear arms and validation) and the "
                        "seed's proofs (the same for every file: delaystab proofs)")
    p.add_argument("--thorough", action="store_true",
                   help="certify with the whole LMI hierarchy whatever it costs (see "
                        "delaystab certify --thorough)")
    p.add_argument("--sweep", action="append", default=[], metavar="SWEEP.nc",
                   help="include a stored sweep of this file (delaystab sweep --out): its "
                        "chart and summary (repeatable)")
    p.add_argument("--design", action="append", default=[], metavar="DESIGN.json",
                   help="include a design of this file (the --json of delaystab design whose "
                        "--out is this file): before/after and the trajectory (repeatable)")
    return p


def run(args) -> int:
    from ..reporting import report

    shown = " ".join(["delaystab report", args.file, "-o", args.out]
                     + (["--quick"] if args.quick else [])
                     + (["--thorough"] if args.thorough else [])
                     + [f"--set {s}" for s in (args.set or [])]
                     + [f"--sweep {s}" for s in args.sweep]
                     + [f"--design {s}" for s in args.design]
                     + (["--pdf", args.pdf] if args.pdf else [])
                     + (["--paper", args.paper] if args.pdf and args.paper != "a4" else []))
    bar = progress(args, "report")

    def report_progress(stage, fraction):
        if bar is not None:
            bar(stage, fraction)
        elif not args.quiet and stage != "done":
            print(f"report: {stage} ...", file=sys.stderr, flush=True)

    try:
        data = report(args.file, args.out, pdf=args.pdf, paper=args.paper, quick=args.quick,
                      thorough=args.thorough, values=values(args.set), sweeps=args.sweep,
                      designs=args.design, progress=report_progress, command=shown)
    finally:
        closing(bar)
    emit(data, args)
    return EXIT_OK if data.ok else EXIT_NEGATIVE
