"""The linear DDE as the LMI criteria see it: exact rational matrices for the proof, floats
for the solver, and, for a consensus mode, the exact reduction to the disagreement.

A certificate must prove stability of the user's system, not of its floating-point
rounding: the matrices are kept as exact rationals (from the derivation, which reads
decimals exactly, or from the exact binary value of a float the user passed). Delays are
the nominal delays c_k of the ray, sorted; a criterion certifies factors r (delays r c_k).

When A + sum B_k is singular (the seed's consensus mode) a certificate of stability is
impossible (zero is a root for every delay); what can be certified is convergence to the
consensus subspace C = ker(A + sum B_k). If C and a complement are invariant under A and
every B_k (the system *decouples*: regular graphs, the self-delayed scheme), the
disagreement coordinates y with x = W y + C a obey the autonomous DDE
y' = A_W y + sum B_W,k y(t - tau_k), A W = W A_W (W a rational basis of the invariant
complement), and stability of that DDE is exactly convergence to consensus. It is computed
here in exact rational arithmetic (python-flint), and the invariance is checked exactly.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..errors import InternalError, NotCertifiable, SpecError
from ..model.exact_model import fractions_of, model_of
from ..model.exact_model import to_fraction as _to_fraction
from ..kernel import CertSystem as _KernelSystem
from ..kernel import fmpq_of, fractions_from_fmpq, full, rational_nullspace, reduce
from ..model.reduction import ConsensusReduction

__all__ = ["CertSystem", "cert_system", "consensus_block", "fmpq_of", "fractions_from_fmpq",
           "fractions_of", "rational_nullspace", "to_fraction"]


@dataclass(frozen=True, eq=False)
class CertSystem(_KernelSystem):
    """The kernel's certified system (`delaystab.kernel.system.CertSystem`) with the solver's
    floats and a JSON form of its own (not the certificate's; see `delaystab.kernel`).
    ``consensus_reduction``: the `ConsensusReduction` it was reduced by (None when built
    without one)."""

    consensus_reduction: ConsensusReduction | None = None

    def __repr__(self) -> str:
        return (f"CertSystem({self.name[:60]!r}, {self.n} states, delays [s] "
                f"{', '.join(f'{float(c):.6g}' for c in self.delays[:4])}"
                f"{', ...' if len(self.delays) > 4 else ''}, reduction {self.reduction})")

    @property
    def A_float(self) -> np.ndarray:
        return self.A.astype(float)

    @property
    def Bs_float(self) -> tuple[np.ndarray, ...]:
        return tuple(B.astype(float) for B in self.Bs)

    def to_json(self) -> dict:
        """The data a verifier needs, exactly (rationals as strings)."""
        def mat(M):
            return [[str(v) for v in row] for row in M]
        out = {"name": self.name, "states": self.n, "A": mat(self.A),
               "delays": [{"tau": str(c), "B": mat(B)} for c, B in zip(self.delays, self.Bs)],
               "reduction": self.reduction, "full_states": self.full_states,
               "consensus_dimension": self.consensus_dimension}
        if self.decay is not None:
            out["decay"] = {"alpha": str(self.decay[0]), "factor": str(self.decay[1])}
        if self.io is not None:
            E = self.io[0]
            out["io"] = {"C": mat(self.io[1]), **(
                {"inputs": [{"tau": str(s), "E": mat(M)} for s, M in E]}
                if isinstance(E, tuple) else {"E": mat(E)})}
        return out

    @classmethod
    def from_json(cls, data: dict) -> "CertSystem":
        def mat(rows):
            return np.array([[Fraction(v) for v in row] for row in rows], dtype=object).reshape(
                len(rows), -1)
        return cls(name=data.get("name", ""), A=mat(data["A"]),
                   Bs=tuple(mat(d["B"]) for d in data["delays"]),
                   delays=tuple(Fraction(d["tau"]) for d in data["delays"]),
                   reduction=data.get("reduction", "none"),
                   full_states=int(data.get("full_states", len(data["A"]))),
                   consensus_dimension=int(data.get("consensus_dimension", 0)),
                   decay=None if "decay" not in data else (Fraction(data["decay"]["alpha"]),
                                                           Fraction(data["decay"]["factor"])),
                   io=None if "io" not in data else (_inputs(data["io"], mat), mat(data["io"]["C"])))


def _inputs(io: dict, mat):
    """The input matrix E, or the tuple of (s_m, E_m) of a reference forcing, of `to_json`."""
    if "inputs" in io:
        return tuple((Fraction(t["tau"]), mat(t["E"])) for t in io["inputs"])
    return mat(io["E"])


def to_fraction(v):
    """An exact rational (`delaystab.model.exact_model.to_fraction`; a `SpecError` for irrational
    or non-finite values: the input's fault)."""
    return _to_fraction(v)


def cert_system(dde, reference: bool = False) -> CertSystem:
    """The `CertSystem` of an `ErrorDDE` (exact) or a `LinearDDE` (its floats, exactly),
    reduced to the disagreement dynamics when there is a consensus mode. The exact model is
    `delaystab.model.exact_model.model_of` (what a certificate stores and `verify MODEL`
    re-derives); the reduction is `delaystab.kernel.system.reduce` (what the kernel checks).
    ``reference``: the model keeps the reference forcing, and the system's input is q_d
    (a tracking claim's system, `delaystab.kernel.system.CertSystem.io`).

    Raises `NotCertifiable` (an answer) when there is a consensus mode but the system does not
    decouple (then the disagreement is not an autonomous DDE and this reduction would be
    wrong; see `delaystab.lmi.consensus` for what can be certified instead)."""
    missing = getattr(dde, "free_parameters", None)
    if missing:
        raise SpecError("parameters " + ", ".join(missing) + " need values (--set)")
    model = model_of(dde, reference)  # a SpecError for irrational or non-finite entries
    red = reduction_of(dde, model)
    if red.dimension == 0:
        return full(model, dde.name, CertSystem)
    if red.dimension == model.n:
        raise NotCertifiable("A + sum B_k = 0: the consensus subspace is the whole state "
                             "space, so there is no disagreement to certify")
    W = red.complement
    if W is None:
        raise NotCertifiable(
            "the system has a consensus mode (A + sum B_k singular) but does not decouple: "
            "its disagreement dynamics are not an autonomous DDE, so no reduced certificate "
            "is possible here (no complement of the consensus subspace is invariant under A "
            "and every B_k: neither the orthogonal one nor the kernel of the left null "
            "vectors of A + sum B_k)")
    try:
        system = reduce(model, W, dde.name, CertSystem)
    except ValueError as err:
        raise InternalError(f"the exact reduction failed ({err})") from None
    return dataclasses.replace(system, consensus_reduction=red)


def reduction_of(dde, model) -> ConsensusReduction:
    """The exact `ConsensusReduction` of ``dde`` as certified: the one its derivation
    decided (an `ErrorDDE`, or a `LinearDDE` that carries an exact one), else decided here
    from the exact model (a `LinearDDE` built from floats: their binary values). The kernel
    re-proves the reduction it uses (`delaystab.kernel.system.reduce`)."""
    red = getattr(dde, "reduction", None)
    if red is not None and red.exact and red.consensus is not None:
        return red
    return ConsensusReduction.exactly(model.A, [B for _, B, _ in model.delays])


def consensus_block(system: CertSystem):
    """The dynamics inside the consensus subspace C = ker(A + sum B_k) of a reduced
    (``disagreement``) system, exactly: a rational basis C and (A_C, [B_C,k]) with
    M C = C M_C for A and every B_k (C is invariant when the system decouples), so that the
    consensus coordinates c of x = W y + C c obey c' = A_C c + sum_k B_C,k c(t - tau_k) on
    their own. A_C + sum B_C,k = 0: zero is a root of this block for every delay.
    Returns (C, A_C, [B_C,k]) as numpy object arrays of Fractions."""
    if system.reduction != "disagreement" or system.original is None:
        raise InternalError("no consensus block without a reduction")
    A, Bs = system.original["A"], system.original["Bs"]
    red = system.consensus_reduction or ConsensusReduction.exactly(A, Bs)
    try:
        return red.consensus_block(A, Bs)
    except ValueError as err:
        raise InternalError(str(err)) from None
