"""Numbers as typed, and as double precision can carry them.

`decimal_number` reads a decimal's text into the exact rational of its digits (never
through a float: ``0.20000000000000000001`` stays itself, ``1e-400`` is not 0); `exact_value`
holds the package's one conversion of a float into an exact rational (its shortest
round-trip decimal);
`float_value` computes a numeric sympy expression in Python floats, node by node (never by
sympy's arbitrary precision, which a tower such as exp(exp(exp(40))) would keep busy for
hours); `check_magnitude` refuses a number outside what the numeric analyses can carry
(`delaystab.limits`: MAX_MAGNITUDE, MIN_MAGNITUDE, MAX_DIGITS).
"""

from __future__ import annotations

import math
import re

import sympy as sp

from .. import limits
from ..errors import SpecError

DECIMAL = re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?$")


def decimal_number(text: str) -> sp.Rational:
    """The exact rational of a decimal's text (``"1e-400"`` -> 10^-400), its digits and
    exponent bounded by `MAX_DIGITS`."""
    text = text.strip().replace("_", "")
    if not DECIMAL.match(text):
        raise SpecError(f"not a decimal number: {text!r}")
    mantissa, _, exponent = text.lower().partition("e")
    digits = sum(c.isdigit() for c in mantissa)
    if digits > limits.MAX_DIGITS or (exponent and abs(int(exponent)) > limits.MAX_DIGITS):
        raise SpecError(f"the number {text[:40]!r} has " + limits.over(
            "MAX_DIGITS", f"more than {limits.MAX_DIGITS} digits or a larger exponent"))
    sign = -1 if mantissa.startswith("-") else 1
    whole, _, frac = mantissa.lstrip("+-").partition(".")
    p = int((whole + frac) or "0")
    shift = (int(exponent) if exponent else 0) - len(frac)
    return sp.Rational(sign * p * 10 ** shift) if shift >= 0 else \
        sp.Rational(sign * p, 10 ** -shift)


def exact_value(x) -> sp.Expr:
    """``x`` as an exact sympy value: a float (a Python, numpy or sympy Float) by the
    package's one convention (`delaystab.model.exact_model.float_fraction`: its shortest
    round-trip decimal, so that ``float(exact_value(x)) == x``), an int as an Integer, and
    a sympy expression that is exact already (a Rational, a parameter, sqrt(2)/10) as it
    is."""
    if isinstance(x, sp.Basic) and not x.is_Float:
        return x
    if isinstance(x, int) or type(x).__name__.startswith(("int", "uint")):
        return sp.Integer(int(x))
    from .exact_model import float_fraction
    q = float_fraction(x)
    return sp.Rational(q.numerator, q.denominator)


def check_magnitude(value: sp.Expr, text: str) -> None:
    """Refuse a number that double precision cannot carry: not finite, larger than
    `MAX_MAGNITUDE`, or nonzero and smaller than `MIN_MAGNITUDE` in magnitude."""
    try:
        x = float_value(value)
    except (OverflowError, ValueError, ZeroDivisionError):
        x = math.inf
    if not math.isfinite(x) or abs(x) > limits.MAX_MAGNITUDE:
        raise SpecError(f"{short(text)} is too large: a number's magnitude is at most "
                        f"{limits.MAX_MAGNITUDE:g} (MAX_MAGNITUDE)")
    if abs(x) < limits.MIN_MAGNITUDE and value != 0:
        raise SpecError(f"{short(text)} is below the resolution {limits.MIN_MAGNITUDE:g} "
                        "(MIN_MAGNITUDE) of a nonzero number; write 0 for zero")


def short(text) -> str:
    """``text`` quoted for a message, cut to 60 characters and "..." when longer than 80."""
    text = str(text)
    return repr(text) if len(text) <= 80 else repr(text[:60] + "...")


MATH = {
    "sqrt": lambda x: math.sqrt(x) if x >= 0 else complex(0, math.sqrt(-x)),
    "exp": math.exp, "log": math.log, "sin": math.sin, "cos": math.cos, "tan": math.tan,
    "sinh": math.sinh, "cosh": math.cosh, "tanh": math.tanh, "asin": math.asin,
    "acos": math.acos, "atan": math.atan, "abs": abs,
    "sign": lambda x: float((x > 0) - (x < 0)),
}


def float_value(expr) -> float:
    """The value of a numeric sympy expression in floating point, computed node by node in
    Python floats (never by sympy's arbitrary precision, which a tower such as
    exp(exp(exp(40))) would make run for hours); raises OverflowError, ValueError or
    ZeroDivisionError when it has none."""
    if isinstance(expr, (int, float)):
        return float(expr)
    if expr.is_Rational:
        return int(expr.p) / int(expr.q)            # correctly rounded; OverflowError
    if expr is sp.pi:
        return math.pi
    if expr is sp.E:
        return math.e
    if expr.is_Float:
        return float(expr)
    args = [float_value(a) for a in expr.args]
    if expr.is_Add:
        return math.fsum(args)
    if expr.is_Mul:
        out = 1.0
        for a in args:
            out *= a
        return out
    if expr.is_Pow:
        out = args[0] ** args[1]
        if isinstance(out, complex):
            raise ValueError("not real")
        return out
    name = type(expr).__name__.lower()
    fn = MATH.get({"abs": "abs"}.get(name, name))
    if fn is None or len(args) != 1:
        raise ValueError(f"cannot evaluate {expr}")
    out = fn(args[0])
    if isinstance(out, complex):
        raise ValueError("not real")
    return out


