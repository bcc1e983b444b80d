"""Safe parsing of the numbers and expressions a network file may contain.

Weights, delays and matrix entries may be numbers or arithmetic expressions of named
parameters (``a``, ``2*a``, ``h/2``, ``sqrt(2)``); references in the simulator's sections
are expressions of the time ``t``. Strings are parsed with Python's :mod:`ast` and turned
into sympy objects node by node: nothing is ever evaluated, so a file cannot run code.

Decimal numbers become exact rationals (``0.6`` -> 3/5), so the symbolic derivation is
exact and the numeric matrices are the correctly rounded floats of what the user typed.
"""

from __future__ import annotations

import ast
import difflib
import math
import re

import sympy as sp

from .errors import SpecError

#: The name of time in expressions of t (references, disturbances).
TIME = sp.Symbol("t", real=True)

_FUNCTIONS = {
    "sqrt": sp.sqrt, "exp": sp.exp, "log": sp.log, "sin": sp.sin, "cos": sp.cos,
    "tan": sp.tan, "sinh": sp.sinh, "cosh": sp.cosh, "tanh": sp.tanh, "asin": sp.asin,
    "acos": sp.acos, "atan": sp.atan, "abs": sp.Abs, "sign": sp.sign,
}
_CONSTANTS = {"pi": sp.pi}
# Names that look like numbers or clash with sympy's special values: refuse rather than
# silently making a parameter of them.
_RESERVED = {"nan", "NaN", "inf", "Inf", "infinity", "oo", "zoo", "I", "E", "e", "j", "None",
             "True", "False", "true", "false"}
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
_OPERATORS = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a ** b,
}


def parameter(name: str) -> sp.Symbol:
    """The sympy symbol of a named parameter (real; one symbol per name everywhere)."""
    return sp.Symbol(name, real=True)


def number(x: float | int) -> sp.Rational:
    """An exact rational for a Python number, as typed (0.6 -> 3/5); raises on inf/nan."""
    if isinstance(x, bool):
        raise SpecError(f"expected a number, got {str(x).lower()}")
    if isinstance(x, int):
        return sp.Integer(x)
    if not math.isfinite(x):
        raise SpecError(f"not a finite number ({x})")
    return sp.Rational(repr(x))


def parse(value, *, allow_time: bool = False, declared=None) -> sp.Expr:
    """A number or an expression string -> sympy expression.

    Parameters
    ----------
    value:
        an ``int``/``float`` (converted exactly) or a string such as ``"2*a"``, ``"h/2"``,
        ``"0.5*sin(t)"``.
    allow_time:
        whether the time ``t`` may appear (references and disturbances only).
    declared:
        the names that may appear as parameters (a network file's top-level
        ``parameters:`` list); any other name is an error with a hint. None accepts every
        well-formed name (library use, ``--set`` values).

    Raises
    ------
    SpecError
        with a message naming the problem (the caller adds file and key).
    """
    if isinstance(value, bool) or value is None:
        raise SpecError(f"expected a number or an expression, got {show(value)}")
    if isinstance(value, (int, float)):
        return number(value)
    if not isinstance(value, str):
        raise SpecError(f"expected a number or an expression, got {show(value)}")
    text = value.strip()
    if not text:
        raise SpecError("empty expression")
    try:
        # a^2 means a power to a user (and binds tighter than +, as ** does)
        tree = ast.parse(text.replace("^", "**"), mode="eval")
    except SyntaxError:
        raise SpecError(f"cannot parse expression {value!r}") from None
    expr = _convert(tree.body, text, allow_time, declared)
    if expr.is_number:
        if expr.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
            raise SpecError(f"{value!r} is not a finite number")
        if expr.is_real is False:
            raise SpecError(f"{value!r} is not a real number")
    return expr


def _convert(node, text: str, allow_time: bool, declared) -> sp.Expr:
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise SpecError(f"unexpected {node.value!r} in expression {text!r}")
        if isinstance(node.value, float) and not math.isfinite(node.value):
            raise SpecError(f"{text!r} is not a finite number")
        return number(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        operand = _convert(node.operand, text, allow_time, declared)
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
        left = _convert(node.left, text, allow_time, declared)
        right = _convert(node.right, text, allow_time, declared)
        if isinstance(node.op, ast.Div) and right == 0:
            raise SpecError(f"division by zero in {text!r}")
        return _OPERATORS[type(node.op)](left, right)
    if isinstance(node, ast.Name):
        return _name(node.id, text, allow_time, declared)
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in _FUNCTIONS:
            known = ", ".join(sorted(_FUNCTIONS))
            name = getattr(node.func, "id", "?")
            raise SpecError(f"unknown function {name!r} in {text!r} (known: {known})")
        if node.keywords or len(node.args) != 1:
            raise SpecError(f"{node.func.id}() takes one argument in {text!r}")
        return _FUNCTIONS[node.func.id](_convert(node.args[0], text, allow_time, declared))
    raise SpecError(f"unsupported syntax in expression {text!r}")


def _name(name: str, text: str, allow_time: bool, declared) -> sp.Expr:
    if name in _CONSTANTS:
        return _CONSTANTS[name]
    if name in _RESERVED:
        raise SpecError(f"{text!r} is not a finite number" if name.lower().startswith(("nan", "inf"))
                        else f"{name!r} is reserved and cannot name a parameter in {text!r}")
    if name in _FUNCTIONS:
        raise SpecError(f"{name!r} is a function and needs an argument in {text!r}")
    if name == "t":
        if allow_time:
            return TIME
        raise SpecError(f"the time t cannot appear here ({text!r}): this value must be constant")
    if not _NAME.match(name):
        raise SpecError(f"{name!r} cannot name a parameter (letters, digits and _ only)")
    if declared is not None and name not in declared:
        raise SpecError(undeclared(name, text, declared))
    return parameter(name)


def undeclared(name: str, text: str, declared) -> str:
    """The message for a name used in ``text`` that the file does not declare."""
    where = "" if text == name else f" in {text!r}"
    close = difflib.get_close_matches(name, sorted(declared), n=1)
    if close:
        hint = f"did you mean {close[0]!r}?"
    elif declared:
        hint = "the declared parameters are " + ", ".join(sorted(declared)) + ";"
    else:
        hint = "did you mean a number?"
    return (f"{name!r}{where} is not a declared parameter; {hint} parameters are declared "
            "in a top-level 'parameters:' list")


def name_problem(name) -> str | None:
    """Why ``name`` cannot be declared as a parameter (None when it can)."""
    if isinstance(name, bool) or not isinstance(name, str):
        return f"a parameter's name must be a string, got {show(name)}"
    if name in _FUNCTIONS:
        return f"{name!r} is a function (sqrt, sin, ...) and cannot name a parameter"
    if name in _CONSTANTS:
        return f"{name!r} is the constant {_CONSTANTS[name]} and cannot name a parameter"
    if name == "t":
        return "'t' is the time (references, disturbances) and cannot name a parameter"
    if name in _RESERVED:
        return f"{name!r} is reserved and cannot name a parameter"
    if not _NAME.match(name):
        return (f"{name!r} cannot name a parameter (a letter, then letters, digits and _)")
    return None


def parameter_names(expr) -> set[str]:
    """Names of the free parameters of a sympy object (the time t excluded)."""
    return {s.name for s in getattr(expr, "free_symbols", set()) if s != TIME}


def parse_assignment(text: str) -> tuple[str, sp.Rational | sp.Expr]:
    """``"a=2"`` -> ("a", 2): a value given on the command line with ``--set``."""
    name, sep, rhs = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise SpecError(f"expected NAME=VALUE, got {text!r}", key="--set")
    if not _NAME.match(name) or name in _RESERVED or name == "t":
        raise SpecError(f"{name!r} is not a parameter name", key="--set")
    value = parse(rhs.strip())
    if not value.is_number:
        raise SpecError(f"the value of {name} must be a number, got {rhs.strip()!r}", key="--set")
    return name, value


def show(value) -> str:
    """A YAML value as an error message names it ("nothing (null)", "a mapping", "a list",
    the value itself)."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return repr(value)
