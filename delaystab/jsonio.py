"""JSON for every delaystab result: one conversion (`jsonable`) and one printer (`dumps`).

Every ``to_json()`` of the library returns ``jsonable(...)`` of its fields, and every
``--json`` of the command line prints ``dumps(result.to_json())``, so the library's JSON and
the command line's are the same data. The convention, applied everywhere:

- a finite float stays a float; **inf, -inf and NaN become null** (JSON has none of them).
  A null where a number is expected means *unbounded* for a bound (a delay margin, the
  upper end of a stability interval ``[lo, null]``, an L2 gain with a pole on the axis:
  +inf), and *undefined* for a quantity that has no value (NaN, e.g. the frequency of an
  infinite peak gain, a rate not measured); each key's documentation says which;
- a `fractions.Fraction` becomes its exact string, ``"p/q"`` or ``"p"`` (as in the
  certificate format, docs/certificate-format.md); `fraction` reads it back exactly;
- numpy arrays become nested lists, numpy scalars Python numbers (bool, int, float);
- a complex number becomes ``[re, im]``;
- tuples (and sets, sorted) become lists, dictionary keys strings, an `enum.Enum` its
  value, a `pathlib.Path` its text;
- an object with a ``to_json()`` method becomes the conversion of what it returns.

Units are those of each result (delays in s, frequencies in rad/s, rates and spectral
abscissas in 1/s, angles in rad, torques in N m).
"""

from __future__ import annotations

import enum
import json
import math
from fractions import Fraction
from pathlib import PurePath

import numpy as np

__all__ = ["jsonable", "dumps", "fraction"]


def jsonable(value):
    """``value`` as JSON-ready data (dict, list, str, int, float, bool, None) by the module's
    convention; idempotent (converting converted data changes nothing)."""
    if isinstance(value, enum.Enum):
        return jsonable(value.value)
    if value is None or isinstance(value, bool):
        return value
    if isinstance(value, str):
        return str(value)
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, Fraction):
        return str(value)
    if isinstance(value, np.ndarray):
        return [jsonable(v) for v in value.tolist()] if value.ndim else jsonable(value.item())
    if isinstance(value, np.generic):
        return jsonable(value.item())
    if isinstance(value, complex):
        return [jsonable(value.real), jsonable(value.imag)]
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, (set, frozenset)):
        return sorted(jsonable(v) for v in value)
    if isinstance(value, PurePath):
        return str(value)
    to_json = getattr(value, "to_json", None)
    if callable(to_json):
        return jsonable(to_json())
    raise TypeError(f"no JSON form for {type(value).__name__}: {value!r}")


def dumps(value) -> str:
    """The printed JSON of ``value`` (converted by `jsonable`; strict JSON, never
    ``Infinity``/``NaN``). An object prints one key per line with each value compact, so
    that matrices stay readable; a list one item per line."""
    data = jsonable(value)

    def compact(v):
        return json.dumps(v, allow_nan=False)

    if isinstance(data, dict) and data:
        return "{\n" + ",\n".join(f"  {compact(k)}: {compact(v)}" for k, v in data.items()) + "\n}"
    if isinstance(data, list) and data:
        return "[\n" + ",\n".join(f"  {compact(v)}" for v in data) + "\n]"
    return compact(data)


def fraction(text) -> Fraction:
    """A number written by `jsonable` read back exactly: ``"p/q"`` (a Fraction's form), an
    int or a float (a float is an exact binary rational)."""
    if isinstance(text, bool) or text is None:
        raise ValueError(f"not a number: {text!r}")
    return Fraction(text)
