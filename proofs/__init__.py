"""Machine-checked derivations of the seed's analysis, its errata and the theorems delaystab
relies on (installed as ``delaystab.proofs``; run them all with ``delaystab proofs``).

Each module of this package is one statement. It derives the statement with sympy, checks
every step with `require` (a failed step raises `ProofFailure`, never a silent pass), and
returns a `Proof`: the statement, the seed's equation numbers and the verdict *as derived*:

- ``confirmed``: the seed's formula or claim holds as printed;
- ``corrected``: the printed form is wrong, but the intent survives with the fix derived here;
- ``refuted``: the claim is false; ``details`` gives the counter-example.

Every ``prove`` function takes the formulas under test as arguments (the seed's printed
formula, and the corrected formula or theorem delaystab uses), so a test can feed it a
deliberately wrong formula and see it fail, and feed it the corrected formula in place of the
seed's and see the verdict change. Run one proof as a script, ``python proofs/NAME.py``: it
prints its result and exits 0, or 1 when a step fails.
"""

from __future__ import annotations

import importlib
import json
import sys
from dataclasses import dataclass

VERDICTS = ("confirmed", "corrected", "refuted")

#: The proofs in the seed's order (the item numbers of the seed's analysis in brackets).
MODULES = (
    "equivalent_control",                  # [1] eq. 11
    "switching_term",                      # [2] eqs. 12-13
    "lyapunov_reaching",                   # [3] eqs. 14-15
    "sliding_reduction",                   # [4] eqs. 24-28
    "sliding_loop",                        # [4b] eqs. 9, 16-20: the loop's modes eq. 24 drops
    "directed_reduction",                  # [4c] eqs. 7-9, 20, 26 on a directed graph
    "consensus_offset",                    # [5] the consensus mode, eq. 31
    "cross_coupled_delay_independence",    # [6] P = I, Q = D and Krasovskii-LaSalle
    "self_delayed_margin",                 # [6] the contrast: pi / (2 lambda_max(L))
    "directed_consensus",                  # [6c] directed graphs: what reduces, the margin
    "reference_bounds",                    # [7] eqs. 21-23, 25 for a sinusoidal q_d
    "synchronised_tracking",               # [7] eqs. 29-31: the transfer of the synchronised mode
    "bounded_forcing",                     # [7] 'd bounded => zeta_1 bounded' (after eq. 28)
    "integral_inequalities",               # [8] Jensen, Wirtinger, Bessel-Legendre N = 0, 1, 2
    "jensen_functional_derivative",        # [8] the derivative of the Jensen-based functional
    "reciprocally_convex",                 # [8] the reciprocally convex combination lemma
    "lmi_criteria",                        # [8] delaystab.lmi's matrices are the derived ones
)


class ProofFailure(AssertionError):
    """A step of a derivation does not hold: the statement, or the formula fed in, is wrong."""


def require(condition, message: str) -> None:
    """Check one step (unlike ``assert``, never skipped under ``python -O``)."""
    if not bool(condition):
        raise ProofFailure(message)


@dataclass(frozen=True)
class Proof:
    """The result of one derivation."""

    id: str
    statement: str
    seed_equations: tuple[str, ...]
    verdict: str
    details: str

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {VERDICTS}, got {self.verdict!r}")
        object.__setattr__(self, "seed_equations", tuple(self.seed_equations))

    def to_json(self) -> dict:
        return {"id": self.id, "statement": self.statement,
                "seed_equations": list(self.seed_equations), "verdict": self.verdict,
                "details": self.details}


def equations(numbers) -> str:
    """'seed eqs. 12, 13' / 'seed eq. 11' / 'not from the seed'."""
    if not numbers:
        return "not from the seed"
    return ("seed eq. " if len(numbers) == 1 else "seed eqs. ") + ", ".join(numbers)


def load(name: str):
    """The proof module ``name`` (one of `MODULES`)."""
    return importlib.import_module(f"{__name__}.{name}")


def select(ids=None) -> list:
    """The proof modules named by ``ids`` (an id such as ``7b`` or ``3-lyapunov-reaching``,
    or a module name), in the seed's order; all of them for None or an empty list. An
    unknown id is a `delaystab.errors.SpecError` (key ``proofs``)."""
    modules = [load(name) for name in MODULES]
    if not ids:
        return modules

    def names(m):
        return {m.ID, m.ID.split("-", 1)[0], m.__name__.rsplit(".", 1)[1]}
    unknown = [k for k in ids if not any(k in names(m) for m in modules)]
    if unknown:
        from delaystab.errors import SpecError
        raise SpecError(f"unknown proof {unknown[0]!r} (known: "
                        f"{', '.join(m.ID for m in modules)})", key="proofs")
    return [m for m in modules if names(m) & set(ids)]


@dataclass(frozen=True)
class Checklist:
    """The result of `run`: one entry per proof (a sequence of them: ``len``, iteration,
    indexing), its `status` (`delaystab.status.ProofsStatus`: an ``error`` entry is
    ERROR, exit 3; a ``failed`` one FAILED, exit 1; else HOLD), ``to_json`` (what ``delaystab
    proofs --json`` prints) and ``to_text`` (its checklist)."""

    entries: tuple

    def __len__(self) -> int:
        return len(self.entries)

    def __iter__(self):
        return iter(self.entries)

    def __getitem__(self, k):
        return self.entries[k]

    @property
    def status(self):
        from ..status import ProofsStatus
        verdicts = {e["verdict"] for e in self.entries}
        return ProofsStatus.ERROR if "error" in verdicts else \
            ProofsStatus.FAILED if "failed" in verdicts else ProofsStatus.HOLD

    @property
    def ok(self) -> bool:
        return self.status.ok

    def to_json(self) -> list:
        return [{k: e[k] for k in ("id", "statement", "seed_equations", "verdict", "details")}
                for e in self.entries]

    def summary(self) -> str:
        """``N statements: a confirmed, b corrected, c refuted[, f failed][, e errors]``."""
        failed = sum(e["verdict"] == "failed" for e in self.entries)
        broken = sum(e["verdict"] == "error" for e in self.entries)
        counts = {v: sum(e["verdict"] == v for e in self.entries) for v in VERDICTS}
        return (f"{len(self.entries)} statements: "
                + ", ".join(f"{n} {v}" for v, n in counts.items())
                + (f", {failed} failed" if failed else "") + (f", {broken} errors" if broken else ""))

    def to_text(self) -> str:
        return "\n".join([entry_text(e) for e in self.entries] + [self.summary()])


def entry_text(entry: dict) -> str:
    """One checklist item: ``[verdict] id (seed eqs., seconds)``, the statement and the
    details, wrapped at 100 columns, and a blank line."""
    import textwrap
    lines = [f"[{entry['verdict']}] {entry['id']} ({entry['seed_label']}, "
             f"{entry['seconds']:.1f} s)"]
    for text in (entry["statement"], entry["details"]):
        lines.append(textwrap.fill(text, width=100, initial_indent="    ",
                                   subsequent_indent="    "))
    return "\n".join(lines) + "\n"


def run(ids=None, on_result=None) -> Checklist:
    """Run the proofs ``ids`` (`select`) and return one entry per proof: its `Proof`'s JSON
    with the verdict as derived, or verdict ``failed`` (a step does not hold: details say
    which) or ``error`` (the proof itself crashed: a bug, reported, never fatal to the
    caller), plus ``seed_label`` (`equations`) and ``seconds`` (wall time). What ``delaystab
    proofs`` prints and the report shows. ``on_result(entry)`` is called as each proof
    finishes (the command prints its checklist that way)."""
    import time
    out = []
    for module in select(ids):
        start = time.perf_counter()
        try:
            entry = module.prove().to_json()
        except ProofFailure as err:
            entry = {"id": module.ID, "statement": module.STATEMENT,
                     "seed_equations": list(module.SEED_EQUATIONS), "verdict": "failed",
                     "details": str(err)}
        except Exception as err:                      # a bug in a proof, not a failed step
            entry = {"id": module.ID, "statement": module.STATEMENT,
                     "seed_equations": list(module.SEED_EQUATIONS), "verdict": "error",
                     "details": f"{type(err).__name__}: {err}"}
        entry["seed_label"] = equations(entry["seed_equations"])
        entry["seconds"] = time.perf_counter() - start
        out.append(entry)
        if on_result is not None:
            on_result(entry)
    return Checklist(tuple(out))


def main(prove, argv=None) -> int:
    """Run one proof as a script: print the result (``--json``: as JSON); exit code 0 when
    every step holds, 1 when one fails."""
    argv = sys.argv[1:] if argv is None else argv
    try:
        proof = prove()
    except ProofFailure as err:
        print(f"FAILED: {err}", file=sys.stderr)
        return 1
    if "--json" in argv:
        print(json.dumps(proof.to_json(), indent=2))
    else:
        print(f"[{proof.verdict}] {proof.id} ({equations(proof.seed_equations)})")
        print(f"  {proof.statement}")
        print("  " + proof.details.replace("\n", "\n  "))
    return 0
