"""``delaystab proofs``: run the machine-checked derivations (`delaystab.proofs`) and print a
checklist (or, with ``--json``, a list of their results)."""

from __future__ import annotations

import argparse

from .common import EXIT_FAILURE, EXIT_NEGATIVE, EXIT_OK, print_json


def add_parser(sub, common) -> argparse.ArgumentParser:
    p = sub.add_parser(
        parents=[common], name="proofs", help="run the machine-checked derivations of the seed's analysis",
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
    p.add_argument("--json", action="store_true",
                   help='print a JSON list of {"id", "statement", "seed_equations", "verdict", '
                        '"details"}')
    return p


def run(args) -> int:
    import textwrap
    import time

    from .. import proofs

    modules = proofs.select(args.ids)               # SpecError for an unknown id
    results, failed, broken = [], 0, 0
    for module in modules:
        start = time.perf_counter()
        try:
            entry = module.prove().to_json()
        except proofs.ProofFailure as err:
            failed += 1
            entry = {"id": module.ID, "statement": module.STATEMENT,
                     "seed_equations": list(module.SEED_EQUATIONS), "verdict": "failed",
                     "details": str(err)}
        except Exception as err:                      # a bug in a proof, not a failed step
            broken += 1
            entry = {"id": module.ID, "statement": module.STATEMENT,
                     "seed_equations": list(module.SEED_EQUATIONS), "verdict": "error",
                     "details": f"{type(err).__name__}: {err}"}
        seconds = time.perf_counter() - start
        results.append(entry)
        if not args.json:
            eqs = proofs.equations(entry["seed_equations"])
            print(f"[{entry['verdict']}] {entry['id']} ({eqs}, {seconds:.1f} s)")
            for text in (entry["statement"], entry["details"]):
                print(textwrap.fill(text, width=100, initial_indent="    ",
                                    subsequent_indent="    "))
            print()
    if args.json:
        print_json(results)
    else:
        counts = {v: sum(r["verdict"] == v for r in results) for v in proofs.VERDICTS}
        print(f"{len(results)} statements: " + ", ".join(f"{n} {v}" for v, n in counts.items())
              + (f", {failed} failed" if failed else "") + (f", {broken} errors" if broken else ""))
    if broken:
        return EXIT_FAILURE
    return EXIT_NEGATIVE if failed else EXIT_OK
