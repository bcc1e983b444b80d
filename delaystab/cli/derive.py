"""``delaystab derive``: the error DDE of a file, as text, LaTeX or JSON (`ErrorDDE`)."""

from __future__ import annotations

import argparse

from .common import EXIT_OK, emit, load, values
from .parents import inputs
from ..model.switching import SwitchingNetwork


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(formats=("text", "json", "latex"),
                                json_help="print one JSON object (floats; --format json)",
                                aliases={"--latex": ("latex", "print the equations in LaTeX "
                                                              "(--format latex)")},
                                words={"json": "one JSON object (floats)",
                                       "latex": "the equations in LaTeX"})],
        name="derive", help="derive the error DDE zeta' = A zeta + sum B_k zeta(t - tau_k) + d(t)",
        description="Derive the sliding-phase error dynamics of a network file (seed eqs. "
                    "24-28) or read a raw linear DDE, and print them.",
        epilog="examples:\n  delaystab derive examples/paper_three_arms.yaml\n"
               "  delaystab derive examples/symbolic_ring.yaml --set a=2,h=0.4 --json\n"
               "  delaystab derive examples/paper_three_arms.yaml --latex",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    return p


def run(args) -> int:
    from ..symbolic.error_dde import derive

    spec = load(args)
    if isinstance(spec, SwitchingNetwork):       # every mode's equation
        from ..symbolic.switching import derive_modes
        dde = derive_modes(spec, values(args.set))
    else:
        from ..symbolic.uncertain import with_uncertainty
        dde = with_uncertainty(derive(spec, values(args.set)))   # a box: its section too
    if args.format == "latex":
        print(dde.to_latex())
    else:
        emit(dde, args)
    return EXIT_OK
