"""Lyapunov–Krasovskii certificates of delay margins, proven without trusting the solver.

- `system`: the exact rational system (and its exact reduction to the disagreement);
- `ops`, `criterion`: the shared program form, in floats for the solvers and in balls (or
  rigorous float intervals, `delaystab.kernel.float_proof`) for proofs; `conic`: the margin
  problem handed to Clarabel directly;
- the criteria are defined in the trusted kernel, one registry `delaystab.kernel.CRITERIA`
  (names, labels, orders, kinds, programme builders: delay-independent, Bessel-Legendre
  with Jensen its order 0 and Wirtinger its order 1, the coupled criterion of several
  delays, the time-varying ones), which checks certificates without any of this package;
  `consensus` is the explicit certificate of a cross-coupled network;
- `search`: solving and proving at chosen delays (the proofs are the kernel's), the largest
  certified delay; `covering`: a range's pieces, two-point solves laid from its ends inwards;
  `blocks`: a decomposable system solved block by block, proven whole; `hierarchy`: a lower
  Bessel–Legendre order's certificate as one of a higher order;
- `certificate`: the JSON certificate (docs/certificate-format.md);
- `table`: ``delaystab certify``'s table (`certify`: the plan of rows, escalation, windows,
  the verdict); `claims`: the search for each kind of claim; `result`: the `Row`,
  `ConsensusMode` and `CertifyResult` it returns (`ClaimKind`, the typed kind of a claim).
"""

from __future__ import annotations

from pathlib import Path

from .certificate import Certificate, Verification
from .default_table import check_methods
from .request import certify_switching_network, resolve_methods
from .result import ClaimKind, CertifyResult, Row
from .table import certify as _certify

__all__ = ["certify", "Certificate", "Verification", "CertifyResult", "Row", "ClaimKind"]


def certify(source, *, values=None, method=None, order=None, **options):
    """Certify an `ErrorDDE`, a `LinearDDE`, a loaded network file (`Network`, `RawSystem`,
    `SwitchingNetwork`) or a file path: `table.certify`'s table (a `CertifyResult`), or for a
    switching network the common functional over its modes (a `SwitchingResult`,
    `request.certify_switching_network`). ``values``: the file's parameters (``--set``);
    ``method`` and ``order``: one criterion (`request.resolve_methods`), instead of
    ``methods``.

    Raises `SpecError` (before any solve) for a system without a delayed term, an unknown
    criterion or an order the trusted kernel does not prove in ``methods``
    (`default_table.check_methods`), a ``tau_max`` or ``decay`` not positive, and a negative
    ``rate``; keys are the command line's option names. Raises
    `delaystab.errors.NotCertifiable` (an answer, not a failure) for a system of a class no
    criterion certifies (`request.not_certified` is that answer as a result)."""
    from ..model.switching import SwitchingNetwork
    named = resolve_methods(method, order)
    if named is not None:
        if options.get("methods") is not None:
            from ..errors import SpecError
            raise SpecError("give one criterion (method, order) or a list (methods), not both",
                            key="--method")
        options["methods"] = named
    if isinstance(source, (str, Path)):
        from ..spec.network_file import load
        source = load(source)
    if isinstance(source, SwitchingNetwork):
        return certify_switching_network(source, values=values, **options)
    from ..model.network import Network
    from ..model.raw_system import RawSystem
    if isinstance(source, (Network, RawSystem)):
        from ..symbolic.error_dde import derive
        source = derive(source, values or {})
    elif values:
        if not hasattr(source, "subs"):
            from ..errors import SpecError
            raise SpecError("parameter values need a network file or its derivation (a "
                            "numeric system has no parameters)", key="--set")
        source = source.subs(values)
    _check_options(source, **options)
    return _certify(source, **options)


def _check_options(source, methods=None, tau_max=None, rate="file", decay=None, **_) -> None:
    from ..errors import SpecError

    terms = getattr(source, "terms", None)
    if terms is not None and not terms:
        spec = getattr(source, "spec", None)
        raise SpecError("the system has no delayed term: nothing to certify",
                        file=getattr(spec, "file", None))
    check_methods(methods or ())
    if tau_max is not None and not tau_max > 0:
        raise SpecError(f"must be positive, got {tau_max}", key="--tau-max")
    if rate is not None and not isinstance(rate, str) and rate < 0:
        raise SpecError(f"a rate bound cannot be negative, got {rate}", key="--rate")
    if decay is not None and not decay > 0:
        raise SpecError(f"must be positive, got {decay}", key="--decay")
