"""The outcome of every analysis, typed: each result has a ``status`` member of an enum here,
and its ``ok`` is derived from it (``ok`` is ``status.ok``: the status's exit code is 0), as
scipy's ``OptimizeResult.success`` is ``status >= 0`` (the `solve_ivp` convention).

A status is what the command prints as its verdict and exits with: code 0 for the positive
answer (stable, certified, agree, proven, met, completed), 1 for a negative answer. Errors
are not statuses: bad input raises `delaystab.errors.SpecError` (exit 2), our own failures
and a solver's raise (exit 3). In JSON a status is its word (``"status": "certified"``) and
``ok`` is kept beside it, derived, for the scripts that test one boolean.

A root module beside `errors` because every layer's results use it and it imports nothing.
"""

from __future__ import annotations

from enum import Enum

__all__ = ["Status", "ExactStatus", "CertifyStatus", "VerifyStatus", "BindingStatus",
           "ValidationStatus", "SimulationStatus", "DesignStatus", "SweepStatus"]


class Status(Enum):
    """A result's outcome: a word (its ``value``, as JSON writes it) and an exit code."""

    def __new__(cls, word: str, code: int):
        member = object.__new__(cls)
        member._value_ = word
        member.code = code
        return member

    @property
    def ok(self) -> bool:
        """The positive answer: the command exits 0."""
        return self.code == 0

    @classmethod
    def of(cls, yes: bool, no=None):
        """The member for a yes/no verdict: the first member (code 0) when ``yes``, else
        ``no`` (default: the first member with code 1)."""
        if yes:
            return next(m for m in cls if m.code == 0)
        return no if no is not None else next(m for m in cls if m.code != 0)

    def __str__(self) -> str:
        return self.value


class ExactStatus(Status):
    """`delaystab exact`: the system at its nominal delays."""
    STABLE = ("stable", 0)                  # asymptotically stable (modulo a consensus mode)
    NOT_STABLE = ("not stable", 1)          # unstable, on the boundary, or not decided


class CertifyStatus(Status):
    """`delaystab certify`: the nominal delays against the certificates found."""
    CERTIFIED = ("certified", 0)            # a certificate covers the nominal delays
    NOT_CERTIFIED = ("not certified", 1)    # none does (the solver was not sure, or they fall short)
    NOT_CERTIFIABLE = ("not certifiable", 1)  # no criterion certifies this class of system


class VerifyStatus(Status):
    """`delaystab verify`: a certificate file (with a network file: against it)."""
    PROVEN = ("proven", 0)                  # every certificate re-proven (and covering the file)
    NOT_PROVEN = ("not proven", 1)


class BindingStatus(Status):
    """One certificate against a network file (`delaystab.certificates.binding`)."""
    COVERS = ("covers", 0)                  # the same system, and the theorem covers its delays
    OTHER_SYSTEM = ("another system", 1)    # the certificate is about a different system
    NOT_COVERED = ("not covered", 1)        # the system, but not the delays the file declares


class ValidationStatus(Status):
    """`delaystab validate`: the simulations against the analyses' claims."""
    AGREE = ("agree", 0)
    DISAGREE = ("do not agree", 1)


class SimulationStatus(Status):
    """`delaystab simulate`: whether every run reached its end."""
    COMPLETED = ("completed", 0)
    BLEW_UP = ("blew up", 1)                # a run left the state bound


class DesignStatus(Status):
    """`delaystab design`: the targets on the designed network."""
    CERTIFIED = ("certified", 0)            # every target met and certified
    NOT_CERTIFIED = ("not certified", 1)


class SweepStatus(Status):
    """A stored sweep: whether every point was computed."""
    COMPLETE = ("complete", 0)
    POINTS_FAILED = ("points failed", 1)


class ProofsStatus(Status):
    """``delaystab proofs``: every derivation's steps hold (whatever its verdict)."""
    HOLD = ("every step holds", 0)
    FAILED = ("a step failed", 1)           # a statement or a formula fed in is wrong
    ERROR = ("a proof could not run", 3)    # a bug in a proof
