"""Lyapunov–Krasovskii certificates of delay margins, proven without trusting the solver.

- `system`: the exact rational system (and its exact reduction to the disagreement);
- `ops`, `criterion`: the shared program form, in floats for cvxpy and in balls for proofs;
- the criteria are defined in the trusted kernel (`delaystab.kernel`: `delay_independent`,
  `bessel_legendre` (Jensen is its order 0, Wirtinger its order 1), `multiple_delay`,
  `time_varying`), which checks certificates without any of this package; `consensus` is
  the explicit certificate of a cross-coupled network;
- `search`: solving and proving at chosen delays (the proofs are the kernel's), the largest
  certified delay; `covering`: a range's pieces from widened point solutions;
- `certificate`: the JSON certificate (docs/certificate-format.md);
- `table`: ``delaystab certify``'s table (`certify`: the plan of rows, escalation, windows,
  the verdict); `claims`: the search for each kind of claim; `result`: the `Row`,
  `ConsensusMode` and `Report` it returns (`ClaimKind`, the typed kind of a claim).
"""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import CertificationError
from .certificate import Certificate, Verification
from .certificate import verify as _verify_data
from .result import ClaimKind, Report, Row
from .table import certify as _certify

__all__ = ["certify", "verify", "Certificate", "Verification", "Report", "Row", "ClaimKind"]


def certify(source, **options) -> Report:
    """Certify an `ErrorDDE`, a `LinearDDE` or a file path (see `table.certify`)."""
    if isinstance(source, (str, Path)):
        from ..symbolic.error_dde import derive
        source = derive(source)
    return _certify(source, **options)


def verify(certificate) -> list[Verification]:
    """Re-check certificates with the trusted kernel (`delaystab.kernel.checker`): a path to a
    JSON file (one certificate, a list or a bundle), JSON data or a `Certificate`. Returns
    one `Verification` (the kernel's `Result`) per certificate."""
    from ..kernel import FormatError, certificates
    if isinstance(certificate, Certificate):
        data = [certificate.to_json()]
    elif isinstance(certificate, (str, Path)):
        loaded = json.loads(Path(certificate).read_text(encoding="utf-8"))
        data = certificates(loaded)
    elif isinstance(certificate, dict):
        try:
            data = certificates(certificate)
        except FormatError as err:
            raise CertificationError(str(err)) from None
    else:
        data = list(certificate)
    return [_verify_data(d) for d in data]
