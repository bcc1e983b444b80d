"""The exact model of a derived system: what `delaystab certify` certifies, what a
certificate stores (`delaystab.kernel.model.Model`) and what ``delaystab verify CERT MODEL``
re-derives from a network or raw-system file to compare (a switching network's: the
switched model of its modes, `switched_model`). Matrices are read exactly: the
derivation's rationals (decimals as typed) as they are, a float as its shortest round-trip
decimal (`float_fraction`).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ..errors import SpecError
from ..kernel import Model


def float_fraction(x) -> Fraction:
    """The package's one conversion of a float to an exact rational: the shortest decimal
    that reads back as the same float (Python's ``repr``), exactly, so that
    ``float(float_fraction(x)) == x`` always and a value typed as ``0.3`` is 3/10 whether
    it came from the file or through a float (never ``sympy.nsimplify``, which rounds to 15
    digits and may return an irrational such as sqrt(2)). ValueError when not finite."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"not a finite number: {x}")
    return Fraction(repr(x))


def to_fraction(v) -> Fraction:
    """An exact rational from a sympy Rational, int, Fraction or float (by the package's one
    convention, `float_fraction`: its shortest round-trip decimal,
    so that a derived system and its float form have one exact model)."""
    if isinstance(v, Fraction):
        return v
    if isinstance(v, (int, np.integer)):
        return Fraction(int(v))
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            raise SpecError(f"non-finite matrix entry {v}")
        return float_fraction(v)
    if isinstance(v, str):
        try:
            return Fraction(v.strip())                       # a decimal or p/q, exactly
        except ValueError:
            raise SpecError(f"the value {v!r} is not a rational number") from None
    if getattr(v, "is_Rational", False):                   # sympy, without importing it
        return Fraction(int(v.p), int(v.q))
    if getattr(v, "is_Float", False) and getattr(v, "is_finite", False):
        import sympy                                        # a sympy Float: its exact value
        q = sympy.Rational(v)                               # (never nsimplify, which rounds)
        return Fraction(int(q.p), int(q.q))
    raise SpecError(f"the matrix entry {v} is irrational: exact certificates need rational "
                    "data (give the weights as decimals or fractions)")


def fractions_of(M) -> np.ndarray:
    """A matrix (sympy, numpy or nested lists) as a numpy object array of Fractions."""
    if hasattr(M, "tolist"):
        M = M.tolist()
    arr = np.array([[to_fraction(v) for v in row] for row in M], dtype=object)
    return arr.reshape(len(M), -1) if len(M) else np.zeros((0, 0), dtype=object)


def model_of(dde, forcing: bool = False) -> Model:
    """The exact model of an `ErrorDDE` or a `LinearDDE` (what `certify` certifies):
    delay-free terms dropped from the list (the derivation has already summed them into A),
    delays ascending, time-varying bounds exact. ``forcing``: with the reference forcing
    d(t) = sum_m F_m q_d(t - s_m) (seed eqs. 25-27; terms of one input delay summed, s_m
    ascending), the model of a tracking claim; `SpecError` when the system has none or a
    forcing delay is time-varying."""
    terms = [(fractions_of(t.B), t.delay) for t in dde.terms if not t.delay.is_zero]
    delays = []
    for B, d in terms:
        v = None
        if d.varying:
            v = (to_fraction(d.min), to_fraction(d.max), None if d.rate is None else to_fraction(d.rate))
        delays.append((to_fraction(d.max), B, v))
    delays.sort(key=lambda t: t[0])
    return Model(fractions_of(dde.A), tuple(delays), _forcing(dde) if forcing else ())


def switched_model(ddes) -> Model:
    """The exact switched model of the modes' derived systems (`model_of` of each, the first
    as A and delays, the others as ``modes``; the same delays in every mode, else
    `SpecError`): what ``certify`` certifies for a switching network and ``verify CERT
    MODEL`` compares with."""
    models = [model_of(d) for d in ddes]
    first = models[0]
    for j, m in enumerate(models[1:], start=2):
        if [(t, v) for t, _, v in m.delays] != [(t, v) for t, _, v in first.delays]:
            raise SpecError(f"mode {j} has other delays than mode 1: the modes of a switching "
                            "graph share their delays")
    return Model(first.A, first.delays, (), tuple((m.A, m.delays) for m in models[1:]))


def _forcing(dde) -> tuple:
    """((s_m, F_m), ...) exact, one term per input delay s_m [s], ascending."""
    if not getattr(dde, "forcing", ()):
        raise SpecError("the system has no reference forcing (a raw system, or the "
                        "self-delayed scheme, where the reference cancels): no tracking gain")
    terms: dict = {}
    for f in dde.forcing:
        d = f.delay
        if d is not None and d.varying:
            raise SpecError("a tracking claim needs constant delays (the reference's delay "
                            "is time-varying)")
        s = Fraction(0) if d is None or d.is_zero else to_fraction(d.max)
        F = fractions_of(f.F)
        terms[s] = F if s not in terms else terms[s] + F
    return tuple(sorted(terms.items(), key=lambda t: t[0]))
