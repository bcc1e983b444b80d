"""The interval values of the uncertainty keys (`delaystab.spec.uncertainty`): a number,
an interval ``[lo, hi]``, a relative range ``P%``, a scalar ``{nominal, range}`` and a
weight's or pinning gain's intervals per entry, each problem a located `SpecError`.

A weight in an interval keeps the weight's forms (scalar, n diagonal entries, a full
symmetric matrix) with an interval per entry; the (i, j) and (j, i) entries of a full one
are one parameter, so their intervals must be equal, and the weight must be positive
definite at every point of the box, decided exactly (`delaystab.model.interval_matrix`:
a sufficient norm test, then Rohn's sign-vertex test). A relative range ``P%`` is offered
because that is how hand-tuned gains are stated ("every weight within +-10 %") and because
a matrix weight's intervals written entry by entry are long and easy to get asymmetric.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import sympy as sp

from .. import limits
from ..model.delay import format_value
from ..model.interval_matrix import positive_definite_box
from ..model.uncertainty import Parameter
from .reader import Reader, show


def scalar_interval(r: Reader, value, key, line, name, kind, label,
                     positive: bool = False) -> Parameter:
    """``{nominal: v, range: [lo, hi]}`` (nominal optional: the midpoint), or
    ``{nominal: v, range: P%}`` (v -+ P % of |v|)."""
    r.keys(value, key, ("nominal", "range"), required=("range",))
    if _percent(value["range"]) is not None:
        centre = _nominal_of(r, value, key)
        lo, hi = _relative(r, value, key, centre)
    else:
        lo, hi = interval(r, value["range"], key + ".range", value.line_of("range"))
    if positive and lo <= 0:
        r.fail(key + ".range", f"a {kind} must be positive at every point of its range, "
               f"got {lo}", value.line_of("range"))
    if value.get("nominal") is None:
        nominal = (lo + hi) / 2
    else:
        nominal = number(r, value["nominal"], key + ".nominal", value.line_of("nominal"))
        if not lo <= nominal <= hi:
            r.fail(key + ".nominal", f"the nominal value {nominal} is outside the range "
                   f"[{lo}, {hi}]", value.line_of("nominal"))
    return Parameter(name, kind, key, label, nominal, lo, hi, value.line_of("range"))


def weight(r: Reader, value, key, line, name, kind, label, found: list[Parameter],
           dof: int | None = None):
    """A weight or pinning gain with an interval, in any of the weight's forms: a scalar
    ``{nominal: w, range: [lo, hi]}``, n diagonal entries ``{nominal: [w1, .., wn], range:
    [[lo1, hi1], .., [lon, hin]]}`` or a full symmetric matrix ``{nominal: [[..], ..],
    range: [[[lo, hi], ..], ..]}`` (an interval per entry; the (i, j) and (j, i) entries
    are one parameter, so their intervals must be equal), or any form with ``range: P%``
    (each entry v within v -+ P % of |v|; a zero entry stays 0). The uncertain entries are
    appended to ``found`` (one `Parameter` per entry i <= j with lo < hi, keyed
    ``KEY[i][j]``); the weight must be positive definite at every point of the box
    (`delaystab.model.interval_matrix`). ``dof``: the file's joints per agent when known
    (a matrix of another size is refused before its entries are read). Returns the nominal
    value in the file's form."""
    r.keys(value, key, ("nominal", "range"), required=("range",))
    form = _form(r, value, key)
    if form == "scalar":
        p = scalar_interval(r, value, key, line, name, kind, label, positive=True)
        if p.lo < p.hi:
            found.append(p)
        return str(p.nominal)
    rline = value.line_of("range")
    n = len(value["nominal"] if value.get("nominal") is not None else value["range"])
    if dof is not None and n != dof:
        r.fail(key, f"expected {dof} diagonal entries or a {dof}x{dof} matrix (dof is {dof}), "
               f"got {n} " + ("rows" if form == "matrix" else "entries"), line)
    if n > limits.MAX_DOF:
        r.fail(key, limits.over("MAX_DOF", f"a {n}x{n} weight"), line)
    centre = _nominal_of(r, value, key) if value.get("nominal") is not None else None
    if _percent(value["range"]) is not None:
        if centre is None:
            r.fail(key + ".nominal", "missing: a relative range (P%) is relative to the "
                   "nominal value", line)
        box = [[_relative(r, value, key, v) for v in row] for row in centre]
    else:
        box = _range_entries(r, value["range"], key + ".range", rline, n, form)
    if centre is None:
        centre = [[(lo + hi) / 2 for lo, hi in row] for row in box]
    nline = value.line_of("nominal")
    for i in range(n):
        for j in range(n):
            lo, hi = box[i][j]
            if not lo <= centre[i][j] <= hi:
                r.fail(f"{key}.nominal{_at(form, i, j)}", f"the nominal value {centre[i][j]} "
                       f"is outside the range [{lo}, {hi}]", nline)
            if j > i and centre[i][j] != centre[j][i]:
                r.fail(key + ".nominal", f"{label}: not symmetric (entry [{i}][{j}] = "
                       f"{centre[i][j]} but [{j}][{i}] = {centre[j][i]})", nline)
            if j > i and box[i][j] != box[j][i]:
                r.fail(key + ".range", f"{label}: the intervals of entries [{i}][{j}] "
                       f"{list(map(str, box[i][j]))} and [{j}][{i}] "
                       f"{list(map(str, box[j][i]))} differ: they are one parameter of a "
                       "symmetric weight", rline)
    count = sum(1 for i in range(n) for j in range(i, n) if box[i][j][0] < box[i][j][1])
    if len(found) + count > limits.MAX_UNCERTAIN_PARAMETERS:
        r.fail(key + ".range", limits.over("MAX_UNCERTAIN_PARAMETERS", f"{len(found) + count} "
               f"uncertain parameters so far (this weight's {count} entries)"), rline)
    _positive_definite_box(r, box, key + ".range", rline, label)
    for i in range(n):
        for j in range(i, n):
            lo, hi = box[i][j]
            if lo < hi:
                found.append(Parameter(f"{name}[{i + 1},{j + 1}]", kind, f"{key}[{i}][{j}]",
                                       f"{label} [{i + 1},{j + 1}]", centre[i][j], lo, hi,
                                       rline))
    if form == "diagonal":
        return [str(centre[i][i]) for i in range(n)]
    return [[str(v) for v in row] for row in centre]


def _form(r: Reader, value, key) -> str:
    """"scalar", "diagonal" or "matrix": the nominal's form, else the range's (an interval
    [lo, hi], a list of intervals, rows of intervals)."""
    nominal = value.get("nominal")
    if nominal is not None:
        if not isinstance(nominal, list):
            return "scalar"
        if nominal and all(isinstance(row, list) for row in nominal):
            return "matrix"
        if nominal and not any(isinstance(row, list) for row in nominal):
            return "diagonal"
        r.fail(key + ".nominal", "expected a number, a list of diagonal entries or a matrix "
               "(list of rows), got " + ("an empty list" if not nominal else
                                         "a mix of numbers and rows"), value.line_of("nominal"))
    rng = value["range"]
    if not isinstance(rng, list) or not rng or not isinstance(rng[0], list):
        return "scalar"
    return "matrix" if rng[0] and isinstance(rng[0][0], list) else "diagonal"


def _nominal_of(r: Reader, value, key) -> list | sp.Rational:
    """The nominal value: a number, or the matrix of a diagonal or full nominal (rows of
    rationals; a full one square)."""
    nominal, line = value.get("nominal"), value.line_of("nominal")
    if nominal is None:
        r.fail(key + ".nominal", "missing: a relative range (P%) is relative to the nominal "
               "value", getattr(value, "line", None))
    if not isinstance(nominal, list):
        return number(r, nominal, key + ".nominal", line)
    n = len(nominal)
    if n > limits.MAX_DOF:
        r.fail(key + ".nominal", limits.over("MAX_DOF", f"a weight of {n} rows"), line)
    if not any(isinstance(v, list) for v in nominal):
        diag = [number(r, v, f"{key}.nominal[{i}]", line) for i, v in enumerate(nominal)]
        return [[diag[i] if i == j else sp.Integer(0) for j in range(n)] for i in range(n)]
    if not all(isinstance(row, list) and len(row) == n for row in nominal):
        r.fail(key + ".nominal", f"expected a square matrix (list of {n} rows of {n}), got "
               + _rows_text(nominal), line)
    return [[number(r, v, f"{key}.nominal[{i}][{j}]", line) for j, v in enumerate(row)]
            for i, row in enumerate(nominal)]


def _range_entries(r: Reader, rng, key, line, n: int, form: str) -> list:
    """The n x n intervals of a diagonal (a list of n intervals, off-diagonal 0) or full
    (n rows of n intervals) range."""
    if not isinstance(rng, list) or len(rng) != n:
        r.fail(key, f"expected {n} " + ("intervals [lo, hi], one per diagonal entry"
               if form == "diagonal" else "rows of intervals [lo, hi]") + " (the nominal's "
               f"size), got {show(rng)}", line)
    zero = (sp.Integer(0), sp.Integer(0))
    if form == "diagonal":
        ends = [interval(r, v, f"{key}[{i}]", line) for i, v in enumerate(rng)]
        return [[ends[i] if i == j else zero for j in range(n)] for i in range(n)]
    if not all(isinstance(row, list) and len(row) == n for row in rng):
        r.fail(key, f"expected {n} rows of {n} intervals [lo, hi], got " + _rows_text(rng),
               line)
    return [[interval(r, v, f"{key}[{i}][{j}]", line) for j, v in enumerate(row)]
            for i, row in enumerate(rng)]


def _at(form: str, i: int, j: int) -> str:
    return f"[{i}]" if form == "diagonal" else f"[{i}][{j}]"


def _rows_text(rows) -> str:
    if not all(isinstance(row, list) for row in rows):
        return "a mix of numbers and rows"
    return f"{len(rows)} rows of lengths " + "/".join(sorted({str(len(x)) for x in rows}))


def _positive_definite_box(r: Reader, box, key, line, label) -> None:
    """Refuse (one located line) a weight box with a point that is not positive definite,
    or whose positive definiteness cannot be decided cheaply."""
    def frac(v):
        return Fraction(int(v.p), int(v.q))
    centre = [[frac((lo + hi) / 2) for lo, hi in row] for row in box]
    radius = [[frac((hi - lo) / 2) for lo, hi in row] for row in box]
    ok, witness = positive_definite_box(centre, radius)
    if ok is None:
        r.fail(key, f"{label}: cannot decide cheaply that every point of the range is "
               "positive definite (neither lambda_min(nominal centre) > the radius' row-sum "
               "bound nor Rohn's sign-vertex test within its budget): narrow the range", line)
    if not ok:
        lam = float(np.linalg.eigvalsh(np.array(witness, dtype=float)).min())
        shown = "[" + ", ".join("[" + ", ".join(format_value(sp.Rational(v.numerator,
                                                                          v.denominator))
                                                for v in row) + "]" for row in witness) + "]"
        r.fail(key, f"{label}: not positive definite at every point of its range (at "
               f"{shown}, a corner of the box: smallest eigenvalue {lam:.6g})", line)


def _percent(value) -> str | None:
    """The text P of a relative range ``"P%"``, None for anything else."""
    if isinstance(value, str) and value.strip().endswith("%"):
        return value.strip()[:-1].strip()
    return None


def _relative(r: Reader, value, key, v) -> tuple[sp.Rational, sp.Rational]:
    """[v - P|v|/100, v + P|v|/100] of ``range: P%`` (0 <= P < 100)."""
    line = value.line_of("range")
    p = number(r, _percent(value["range"]), key + ".range", line)
    if not 0 <= p < 100:
        r.fail(key + ".range", f"a relative range must be at least 0 % and below 100 %, got "
               f"{p} %", line)
    return v - p * abs(v) / 100, v + p * abs(v) / 100


def interval(r: Reader, value, key, line) -> tuple[sp.Rational, sp.Rational]:
    if not isinstance(value, list) or len(value) != 2:
        r.fail(key, f"expected an interval [lo, hi] of two numbers, got {show(value)}", line)
    lo = number(r, value[0], key + "[0]", line)
    hi = number(r, value[1], key + "[1]", line)
    if lo > hi:
        r.fail(key, f"an interval's lower end ({lo}) exceeds its upper end ({hi})", line)
    return lo, hi


def number(r: Reader, value, key, line) -> sp.Rational:
    if isinstance(value, (bool, list, dict)) or value is None:
        r.fail(key, f"expected a number, got {show(value)}", line)
    v = r.expr(value, key, line)
    r.finite(v, key, line)
    if not v.is_Rational:
        r.fail(key, f"expected a rational number (a decimal or p/q) without parameters, "
               f"got {v}", line)
    return v
