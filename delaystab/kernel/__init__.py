"""The trusted kernel: checks a certificate and derives the theorem it proves.

It depends on nothing of the solving side (no cvxpy, no solver, no search): only the
certificate format (`check`), the exact model and its hash (`model`), exact rationals and
python-flint balls (`system`, `ops`), and the definitions of the criteria's inequalities
(`program`, `bessel_legendre`, `time_varying`, `delay_independent`, `multiple_delay`,
`consensus`, `robust` with its time-varying functional `robust_varying`, registered in
`criteria`), which `delaystab certify` builds its SDPs from too;
and the frequency-domain proof of the exact stability set along the ray of commensurate
delays (`crossing_set`, its claims and theorem `crossing_claim`: about 500 of the kernel's
code lines, exact polynomial algebra and root isolation, the finder's search left
outside). See docs/certificate-format.md.

Its face is this module's ``__all__``, in two declared halves: the rest of the package
imports these names from `delaystab.kernel` and nothing from its modules
(tests/test_imports.py, ``test_nothing_outside_the_kernel_uses_its_insides``).

- `CHECKING`, what ``delaystab verify`` trusts: `check` (read, derive, prove), `read`,
  `theorem`, `certificates` (the certificates of a loaded file), `Result`, `Model` (the
  exact model and its hash, `first_difference`), `FormatError`, `FORMAT`; the robust claim's
  `robust_check` and its `robust_format`;
- `DEFINITIONS`, which the solving side (`delaystab.lmi`) builds from, so that what it
  solves is what the checker proves: the criteria registry (`CRITERIA` of `Criterion`,
  `criteria_for`, `constant_delay_methods`, `EXPLICIT`, `CROSSING_SET`) and the criteria's own programmes
  (`bessel_legendre_program`, `delay_independent_program`, `time_varying_program`, as the
  proofs of their derivations test them); the programme form (`Program`, `Var`, `Term`,
  `Block`, `role_points`) and its proof (`evaluate_blocks`, `check_blocks`, `proof_ops`;
  ball arithmetic `BallOps`, `ball`, `PRECISION`); the certified system and its exact
  reduction (`CertSystem`, `full`, `reduce`, `consensus_basis`, `in_span`,
  `rational_nullspace`, `fmpq_of`, `fractions_from_fmpq`); a switched model's modes
  (`mode_systems`, `switched_program`); the coupled criterion's pieces
  (`commensurate_pieces`); the explicit consensus certificate (`check_consensus`); the
  frequency cover of an L2 gain (`Transfer`, `tail_bound`, `interval_bounded`); the robust
  claim's model and programme (`RobustSystem`, `robust_program`, its size `robust_rows`,
  `robust_vertex_count`, `ROBUST_MAX_ORDER`, a group's restriction `restrict_robust`); the
  crossing set (`ray`, `derive_crossings`, `MAX_MULTIPLE`, `MAX_STATES`, `ball_bounds`,
  `decimal_outward`).

It reads JSON *data*: read a file with the strict reader `delaystab.jsonio.load` (no
duplicate key, no NaN, bounded size and depth), not ``json.load``, so that the data is what
every reader of the file sees; `delaystab.certificates.bundle.read_bundle` does so.

>>> from delaystab.jsonio import load           # doctest: +SKIP
>>> check(load("cert.json")).theorem["statement"]
"""

from .bessel_legendre import program as bessel_legendre_program
from .checker import FORMAT, Result, certificates, check, read, theorem
from .consensus import check as check_consensus
from .criteria import (CRITERIA, CROSSING_SET, EXPLICIT, Criterion, constant_delay_methods,
                       criteria_for)
from .crossing_claim import bounds as ball_bounds, decimal_outward
from .crossing_set import MAX_MULTIPLE, MAX_STATES, derive as derive_crossings, ray
from .delay_independent import program as delay_independent_program
from .frequency_cover import Transfer, interval_bounded, tail_bound
from .model import FormatError, Model, first_difference
from .multiple_delay import pieces as commensurate_pieces
from .ops import PRECISION, BallOps, ball
from .program import (Block, Program, Term, Var, check_blocks, evaluate_blocks, proof_ops,
                      role_points)
from .robust import FORMAT as robust_format, RobustSystem, check as robust_check
from .robust import read as robust_read
from .robust import program as robust_program
from .robust import MAX_ORDER as ROBUST_MAX_ORDER, rows as robust_rows
from .robust import vertex_count as robust_vertex_count
from .robust_decoupled import restrict as restrict_robust
from .switching import program as switched_program, systems as mode_systems
from .system import (CertSystem, consensus_basis, fmpq_of, fractions_from_fmpq, full, in_span,
                     rational_nullspace, reduce)
from .time_varying import program as time_varying_program

#: the checking side: a certificate read, its theorem derived and proven
CHECKING = ("FORMAT", "FormatError", "Model", "Result", "certificates", "check",
            "first_difference", "read", "theorem", "robust_check", "robust_format",
            "robust_read")
#: the definitions side: what the solving side builds its programmes and searches from
DEFINITIONS = (
    "CRITERIA", "CROSSING_SET", "Criterion", "EXPLICIT", "criteria_for", "constant_delay_methods", "bessel_legendre_program",
    "delay_independent_program", "time_varying_program", "Block", "Program", "Term", "Var",
    "check_blocks", "evaluate_blocks", "proof_ops", "role_points", "BallOps", "PRECISION", "ball",
    "CertSystem", "consensus_basis", "fmpq_of", "fractions_from_fmpq", "full", "in_span",
    "rational_nullspace", "reduce", "mode_systems", "switched_program", "commensurate_pieces",
    "check_consensus", "Transfer", "interval_bounded", "tail_bound", "MAX_MULTIPLE",
    "MAX_STATES", "ball_bounds", "decimal_outward", "derive_crossings", "ray", "RobustSystem",
    "robust_program", "ROBUST_MAX_ORDER", "robust_rows", "robust_vertex_count",
    "restrict_robust")
__all__ = list(CHECKING + DEFINITIONS)
