"""``delaystab proofs``: run the machine-checked derivations (`delaystab.proofs`) and print a
checklist (or, with ``--json``, a list of their results)."""

from __future__ import annotations

import argparse

from .common import is_json
from ..jsonio import dumps
from .parents import inputs


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common, inputs(file=None, set_help=None,
                                json_help='print a JSON list of {"id", "statement", '
                                          '"seed_equations", "verdict", "details"} (--format '
                                          'json)')], name="proofs", help="run the machine-checked derivations of the seed's analysis",
        description="Derive, with sympy, the seed's equations and the theorems delaystab relies "
                    "on, and print a checklist: each statement with its verdict (confirmed, "
                    "corrected or refuted, as derived) and the details or counter-example.",
        epilog="exit codes: 0 every proof holds, 1 a step of a proof failed, 3 a proof could not "
               "run.\nexamples:\n  delaystab proofs\n  delaystab proofs --json\n"
               "  delaystab proofs 3 7b",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("ids", nargs="*", metavar="ID",
                   help="run only these proofs (an id such as 7b or 3-lyapunov-reaching, or a "
                        "script name)")
    return p


def run(args) -> int:
    from .. import proofs

    # proofs.run: one runner for the command and the report (a failed step is an entry with
    # verdict "failed", a crashing proof one with "error"); SpecError for an unknown id
    text = not is_json(args)
    result = proofs.run(args.ids, on_result=(lambda e: print(proofs.entry_text(e)))
                        if text else None)
    print(result.summary() if text else dumps(result.to_json()))
    return result.status.code
