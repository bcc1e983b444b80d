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

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import sympy as sp
from flint import fmpq, fmpq_mat

from ..errors import CertificationError


def to_fraction(v) -> Fraction:
    """An exact rational from a sympy Rational, int, Fraction or float (its binary value)."""
    if isinstance(v, Fraction):
        return v
    if isinstance(v, (int, np.integer)):
        return Fraction(int(v))
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            raise CertificationError(f"non-finite matrix entry {v}")
        return Fraction(float(v))
    if isinstance(v, str):
        try:
            return Fraction(v.strip())          # a decimal or p/q, exactly
        except ValueError:
            v = sp.sympify(v)
    # never sp.nsimplify: it rounds (nsimplify(Rational(2000000000004, 10**13)) is 1/5)
    v = sp.sympify(v) if not isinstance(v, sp.Basic) else v
    if v.is_Float:
        if not v.is_finite:
            raise CertificationError(f"non-finite value {v}")
        v = sp.Rational(v)                       # the Float's exact binary value
    if v.is_Rational:
        return Fraction(int(v.p), int(v.q))
    raise CertificationError(f"the matrix entry {v} is irrational: exact certificates need "
                             "rational data (give the weights as decimals or fractions)")


def fractions_of(M) -> np.ndarray:
    """A matrix (sympy, numpy or nested lists) as a numpy object array of Fractions."""
    if hasattr(M, "tolist"):
        M = M.tolist()
    arr = np.array([[to_fraction(v) for v in row] for row in M], dtype=object)
    return arr.reshape(len(M), -1) if len(M) else np.zeros((0, 0), dtype=object)


def fmpq_of(M: np.ndarray) -> fmpq_mat:
    r, c = M.shape
    return fmpq_mat(r, c, [fmpq(v.numerator, v.denominator) for v in M.ravel()])


def fractions_from_fmpq(M: fmpq_mat) -> np.ndarray:
    out = np.empty((M.nrows(), M.ncols()), dtype=object)
    for i in range(M.nrows()):
        for j in range(M.ncols()):
            q = M[i, j]
            out[i, j] = Fraction(int(q.p), int(q.q))
    return out


def rational_nullspace(M: fmpq_mat) -> fmpq_mat:
    """An exact basis (columns) of ker M, from the reduced row echelon form."""
    R, rank = M.rref()
    n = M.ncols()
    pivots, row = [], 0
    for j in range(n):
        if row < rank and R[row, j] != 0:
            pivots.append(j)
            row += 1
    free = [j for j in range(n) if j not in pivots]
    basis = fmpq_mat(n, len(free))
    for c, f in enumerate(free):
        basis[f, c] = 1
        for r, p in enumerate(pivots):
            basis[p, c] = -R[r, f]
    return basis


def _in_span(Y: fmpq_mat, W: fmpq_mat) -> bool:
    """Whether every column of Y lies in the column span of W (exactly)."""
    if W.ncols() == 0:
        return all(Y[i, j] == 0 for i in range(Y.nrows()) for j in range(Y.ncols()))
    G = W.transpose() * W
    coeff = G.solve(W.transpose() * Y)
    return W * coeff == Y


@dataclass(frozen=True, eq=False)
class CertSystem:
    """x' = A x + sum_k B_k x(t - r c_k): exact data for certificates.

    Attributes
    ----------
    name: a title.
    A, Bs: exact matrices (numpy object arrays of Fractions), of the disagreement dynamics
        when ``reduction`` is ``disagreement``.
    delays: the nominal delays c_k [s] (exact, ascending, > 0), a factor r means delays r c_k.
    time_varying: per delay, its (min, max, rate) bounds when time-varying (exact Fractions;
        rate None when unknown), else None.
    reduction: ``none`` or ``disagreement``.
    full_states: the number of states of the original system.
    consensus_dimension: dim ker(A + sum B_k) of the original system.
    original: for a reduced system, the original exact {"A", "Bs", "W"} (W the rational basis
        of the invariant disagreement subspace with A W = W A_reduced).
    io: (E, C) exact, for an L2-gain certificate of x' = ... + E w, z = C x: E = C = I for a
        system, and for the disagreement dynamics E = (W^T W)^{-1} W^T, C = W, so that w is the
        original forcing d and |z| the size of the disagreement part of the original state.
    decay: (alpha, r) exact: the criteria then see z = e^{alpha t} x, the system
        z' = (A + alpha I) z + sum_k e^{alpha r c_k} B_k z(t - r c_k) at the factor r, whose
        stability means every solution of the original decays at least like e^{-alpha t}
        (exactly equivalent for constant delays); see `matrices`.
    """

    name: str
    A: np.ndarray
    Bs: tuple[np.ndarray, ...]
    delays: tuple[Fraction, ...]
    reduction: str = "none"
    full_states: int = 0
    consensus_dimension: int = 0
    time_varying: tuple = ()
    original: dict | None = None
    decay: tuple | None = None
    io: tuple | None = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def A_float(self) -> np.ndarray:
        return self.A.astype(float)

    @property
    def Bs_float(self) -> tuple[np.ndarray, ...]:
        return tuple(B.astype(float) for B in self.Bs)

    @property
    def tau_max(self) -> Fraction:
        return max(self.delays)

    def matrices(self, ops):
        """A and the B_k in the backend ``ops``, transformed for a decay rate if one is set
        (e^{alpha r c_k} computed by the backend: a float, or a rigorous ball)."""
        A = ops.mat(self.A)
        Bs = [ops.mat(B) for B in self.Bs]
        if self.decay is not None:
            alpha, r = self.decay
            A = ops.add(A, ops.scale(alpha, ops.eye(self.n)))
            Bs = [ops.scale_exp(alpha * r * c, B) for c, B in zip(self.delays, Bs)]
        return A, Bs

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
            out["io"] = {"E": mat(self.io[0]), "C": mat(self.io[1])}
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
                   io=None if "io" not in data else (mat(data["io"]["E"]), mat(data["io"]["C"])))


def cert_system(dde) -> CertSystem:
    """The `CertSystem` of an `ErrorDDE` (exact) or a `LinearDDE` (its floats, exactly),
    reduced to the disagreement dynamics when there is a consensus mode.

    Raises `CertificationError` when there is a consensus mode but the system does not
    decouple (then the disagreement is not an autonomous DDE and this reduction would be
    wrong; see `delaystab.lmi.consensus` for what can be certified instead)."""
    if hasattr(dde, "coupling_sum") and hasattr(dde, "spec"):       # ErrorDDE
        missing = dde.free_parameters
        if missing:
            raise CertificationError("parameters " + ", ".join(missing) + " need values")
        A = fractions_of(dde.A)
        terms = [(fractions_of(t.B), t.delay) for t in dde.terms]
        name = dde.name
    else:                                                           # LinearDDE
        A = fractions_of(dde.A)
        terms = [(fractions_of(t.B), t.delay) for t in dde.terms]
        name = dde.name
    terms = [(B, d) for B, d in terms if not d.is_zero]
    terms.sort(key=lambda bd: float(bd[1].max))
    # exact: the spec reads decimals as exact rationals, and nothing here may round them
    delays = tuple(to_fraction(d.max) for _, d in terms)
    tv = tuple(((to_fraction(d.min), to_fraction(d.max),
                 None if d.rate is None else to_fraction(d.rate))
                if d.varying else None) for _, d in terms)
    Bs = tuple(B for B, _ in terms)
    N = A.shape[0]
    S = fmpq_of(A)
    for B in Bs:
        S = S + fmpq_of(B)
    C = rational_nullspace(S)
    if C.ncols() == 0:
        eye = fractions_of(np.eye(N, dtype=int))
        return CertSystem(name, A, Bs, delays, "none", N, 0, tv, io=(eye, eye))
    if C.ncols() == N:
        raise CertificationError("A + sum B_k = 0: the consensus subspace is the whole state "
                                 "space, so there is no disagreement to certify")
    W = rational_nullspace(C.transpose())
    mats = [fmpq_of(A)] + [fmpq_of(B) for B in Bs]
    decouples = all(_in_span(M * C, C) and _in_span(M * W, W) for M in mats)
    if not decouples:
        raise CertificationError(
            "the system has a consensus mode (A + sum B_k singular) but does not decouple: "
            "its disagreement dynamics are not an autonomous DDE, so no reduced certificate "
            "is possible here")
    G = W.transpose() * W
    reduced = [G.solve(W.transpose() * M * W) for M in mats]
    for M, R in zip(mats, reduced):
        if M * W != W * R:
            raise CertificationError("internal: the exact reduction failed")
    E = fractions_from_fmpq(G.solve(W.transpose()))
    return CertSystem(name, fractions_from_fmpq(reduced[0]),
                      tuple(fractions_from_fmpq(R) for R in reduced[1:]), delays,
                      "disagreement", N, C.ncols(), tv,
                      {"A": A, "Bs": list(Bs), "W": fractions_from_fmpq(W)},
                      io=(E, fractions_from_fmpq(W)))


def consensus_block(system: CertSystem):
    """The dynamics inside the consensus subspace C = ker(A + sum B_k) of a reduced
    (``disagreement``) system, exactly: a rational basis C and (A_C, [B_C,k]) with
    M C = C M_C for A and every B_k (C is invariant when the system decouples), so that the
    consensus coordinates c of x = W y + C c obey c' = A_C c + sum_k B_C,k c(t - tau_k) on
    their own. A_C + sum B_C,k = 0: zero is a root of this block for every delay.
    Returns (C, A_C, [B_C,k]) as numpy object arrays of Fractions."""
    if system.reduction != "disagreement" or system.original is None:
        raise CertificationError("internal: no consensus block without a reduction")
    A, Bs = system.original["A"], system.original["Bs"]
    mats = [fmpq_of(A)] + [fmpq_of(B) for B in Bs]
    S = mats[0]
    for M in mats[1:]:
        S = S + M
    C = rational_nullspace(S)
    G = C.transpose() * C
    blocks = [G.solve(C.transpose() * M * C) for M in mats]
    for M, R in zip(mats, blocks):
        if M * C != C * R:
            raise CertificationError("internal: the consensus subspace is not invariant")
    return (fractions_from_fmpq(C), fractions_from_fmpq(blocks[0]),
            [fractions_from_fmpq(R) for R in blocks[1:]])
