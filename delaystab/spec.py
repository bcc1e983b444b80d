"""Network files (YAML) -> validated `Network` or `RawSystem`.

Every problem with user input is raised here as a `SpecError` whose text is one line
``FILE: key.path: what is wrong (line N)``. Two forms of file exist, told apart by their
top-level keys: a *network* (``dof``, ``agents``, ``coupling``, ``delay``; the seed's
setting, section 3) and a *raw linear DDE* (``system``). The simulator's sections
(``robot``, ``controller``, ``reference``, ``initial``, ``disturbances``, ``simulation``)
are kept as given for the simulator, which validates them.

Numbers may be replaced by expressions of named parameters (``weight: a``, ``tau: h/2``),
which the file declares in a top-level list ``parameters: [a, h]``; a name used but not
declared is an error at load (most often a mistyped number, ``weight: "one"``). The values
come from ``--set`` (`with_values` substitutes them and validates the result again).

Size: about 480 lines: the whole network and raw-system grammar with its located errors
and the declared parameters, kept in one place so that every input error is raised here.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import sympy as sp

from . import expression
from .delay import Delay, format_value
from .errors import SpecError
from .network import SCHEMES, Edge, Network
from .raw_system import RawSystem
from .yaml_source import Mapping, parse_yaml

SIMULATION_SECTIONS = ("robot", "controller", "reference", "initial", "disturbances",
                       "simulation")
_NETWORK_KEYS = (("name", "description", "parameters", "dof", "agents", "coupling", "delay")
                 + SIMULATION_SECTIONS)
_RAW_KEYS = ("name", "description", "parameters", "system")


def load(path) -> Network | RawSystem:
    """Read and validate a network file. Raises `SpecError` on any problem."""
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError("no such file", file=file) from None
    except IsADirectoryError:
        raise SpecError("is a directory, not a network file", file=file) from None
    except UnicodeDecodeError as err:
        raise SpecError(f"not UTF-8 text (byte {err.start})", file=file) from None
    except OSError as err:
        raise SpecError(f"cannot read: {err.strerror}", file=file) from None
    return loads(text, file=file)


def loads(text: str, *, file: str = "<string>") -> Network | RawSystem:
    """Validate a network file's text (see `load`)."""
    data = parse_yaml(text, file=file)
    r = _Reader(file)
    if data is None:
        r.fail(None, "the file is empty: expected a network (agents, coupling) or a system")
    if not isinstance(data, dict):
        r.fail(None, "expected a mapping at the top level: a network (dof, agents, coupling, "
                     "delay) or a raw DDE (system)", getattr(data, "line", None))
    network_keys = {"dof", "agents", "coupling"} & set(data)
    if "system" in data and network_keys:
        r.fail("system", "a file is either a network (" + ", ".join(sorted(network_keys))
               + ") or a raw DDE (system), not both", data.line_of("system"))
    if not network_keys and "system" not in data:
        r.fail(None, "neither a network (dof, agents, coupling, delay) nor a raw DDE (system)",
               getattr(data, "line", None))
    r.declared = _declared(r, data)
    spec = _raw_system(r, data) if "system" in data else _network(r, data)
    unused = [name for name in r.declared if name not in parameters(spec)]
    if unused:
        warning = (f"{file}: parameters: declared but used nowhere: " + ", ".join(unused))
        spec = dataclasses.replace(spec, warnings=spec.warnings + (warning,))
    return spec


def _declared(r: "_Reader", data) -> dict[str, int | None]:
    """The top-level ``parameters:`` list: name -> its line."""
    if data.get("parameters") is None:
        return {}
    line = data.line_of("parameters")
    if isinstance(data["parameters"], dict):
        r.fail("parameters", "expected a list of names, e.g. parameters: [a, h] (their "
               "values are given with --set a=2,h=0.4), got a mapping", line)
    items = r.sequence(data["parameters"], "parameters", line)
    out: dict[str, int | None] = {}
    for k, name in enumerate(items):
        where = items.line_of(k) if hasattr(items, "line_of") else line
        problem = expression.name_problem(name)
        if problem:
            r.fail(f"parameters[{k}]", problem, where)
        if name in out:
            r.fail(f"parameters[{k}]", f"parameter {name!r} is declared twice", where)
        out[name] = where
    return out


# --------------------------------------------------------------------------- networks

def _network(r: "_Reader", data) -> Network:
    r.keys(data, None, _NETWORK_KEYS, required=("dof", "agents", "coupling"))
    name = r.title(data)
    dof = data["dof"]
    if isinstance(dof, bool) or not isinstance(dof, int) or dof < 1:
        r.fail("dof", f"expected a positive integer (joints per agent), got {_show(dof)}",
               data.line_of("dof"))

    agents_raw = r.sequence(data["agents"], "agents", data.line_of("agents"))
    if not agents_raw:
        r.fail("agents", "the list of agents is empty", data.line_of("agents"))
    agents: list[str] = []
    for k, a in enumerate(agents_raw):
        key = f"agents[{k}]"
        if isinstance(a, bool) or not isinstance(a, (str, int)) or str(a).strip() == "":
            r.fail(key, f"an agent's name must be a non-empty string, got {_show(a)}",
                   agents_raw.line_of(k))
        a = str(a)
        if a in agents:
            r.fail(key, f"agent {a!r} is listed twice", agents_raw.line_of(k))
        agents.append(a)

    default_delay = None
    if "delay" in data:
        default_delay = _default_delay(r, data["delay"], data.line_of("delay"))

    coupling = r.mapping(data["coupling"], "coupling", data.line_of("coupling"))
    r.keys(coupling, "coupling", ("scheme", "edges", "pinning"), required=("edges",))
    scheme = coupling.get("scheme", "cross-coupled")
    if scheme not in SCHEMES:
        r.fail("coupling.scheme", f"unknown scheme {_show(scheme)} (expected one of: "
               + ", ".join(SCHEMES) + ")", coupling.line_of("scheme"))

    edges_raw = coupling["edges"]
    if edges_raw is None:
        edges_raw = []
    edges_raw = r.sequence(edges_raw, "coupling.edges", coupling.line_of("edges"))
    edges: list[Edge] = []
    seen: dict[frozenset, str] = {}
    for k, item in enumerate(edges_raw):
        key = f"coupling.edges[{k}]"
        line = edges_raw.line_of(k)
        item = r.mapping(item, key, line)
        r.keys(item, key, ("between", "weight", "tau"), required=("between", "weight"))
        pair = r.sequence(item["between"], key + ".between", item.line_of("between"))
        if len(pair) != 2:
            r.fail(key + ".between", f"an edge joins exactly two agents, got {len(pair)}",
                   item.line_of("between"))
        pair = tuple(str(a) if isinstance(a, (str, int)) and not isinstance(a, bool) else a
                     for a in pair)
        for a in pair:
            if a not in agents:
                r.fail(key + ".between", f"unknown agent {_show(a)} (agents: "
                       + ", ".join(agents) + ")", item.line_of("between"))
        if pair[0] == pair[1]:
            r.fail(key + ".between", f"a self-loop ({pair[0]} to itself): an edge joins two "
                   "different agents", item.line_of("between"))
        if frozenset(pair) in seen:
            r.fail(key + ".between", f"duplicate edge {pair[0]}-{pair[1]} (also "
                   f"{seen[frozenset(pair)]})", item.line_of("between"))
        seen[frozenset(pair)] = key
        label = f"edge {pair[0]}-{pair[1]}"
        weight = r.block(item["weight"], key + ".weight", item.line_of("weight"), dof, label)
        if "tau" in item:
            delay = r.delay(item["tau"], key + ".tau", item.line_of("tau"))
        elif default_delay is not None:
            delay = default_delay
        else:
            r.fail("delay", f"missing: {label} ({key}) has no tau of its own and the file "
                   "gives no default delay (delay: {tau: ...})", getattr(data, "line", None))
        edges.append(Edge(pair, weight, delay, key, line))

    pinning = []
    if coupling.get("pinning") is not None:
        pins = r.mapping(coupling["pinning"], "coupling.pinning", coupling.line_of("pinning"))
        for a, gain in pins.items():
            key = f"coupling.pinning.{a}"
            if str(a) not in agents:
                r.fail(key, f"unknown agent {_show(a)} (agents: " + ", ".join(agents) + ")",
                       pins.line_of(a))
            pinning.append((str(a), r.block(gain, key, pins.line_of(a), dof,
                                            f"pinning gain of {a}")))
        pinning.sort(key=lambda p: agents.index(p[0]))

    sections = Mapping({k: data[k] for k in SIMULATION_SECTIONS if k in data})
    sections.line = getattr(data, "line", None)
    sections.key_lines = {k: data.line_of(k) for k in sections}
    net = Network(name=name, dof=dof, agents=tuple(agents), scheme=scheme, edges=tuple(edges),
                  pinning=tuple(pinning), delay=default_delay, sections=sections, file=r.file)
    comps = net.components()
    if len(comps) > 1:
        parts = " | ".join(" ".join(c) for c in comps)
        warning = (f"{r.file}: coupling.edges: the graph is disconnected ({len(comps)} "
                   f"components: {parts}); each component is analysed on its own")
        net = dataclasses.replace(net, warnings=(warning,))
    return net


def _default_delay(r: "_Reader", value, line) -> Delay:
    section = r.mapping(value, "delay", line, hint="e.g. delay: {tau: 0.4}")
    if "tau" in section:
        r.keys(section, "delay", ("tau",))
        return r.delay(section["tau"], "delay.tau", section.line_of("tau"))
    if "max" in section:
        return r.delay(section, "delay", line)
    r.fail("delay", "expected tau (a constant delay) or max and rate (a time-varying delay)",
           line)


# --------------------------------------------------------------------------- raw systems

def _raw_system(r: "_Reader", data) -> RawSystem:
    r.keys(data, None, _RAW_KEYS, required=("system",))
    name = r.title(data)
    system = r.mapping(data["system"], "system", data.line_of("system"))
    r.keys(system, "system", ("A", "delays"), required=("A",))
    A = r.square(system["A"], "system.A", system.line_of("A"))
    N = A.shape[0]
    delays_raw = system.get("delays") or []
    delays_raw = r.sequence(delays_raw, "system.delays", system.line_of("delays"))
    terms = []
    for k, item in enumerate(delays_raw):
        key = f"system.delays[{k}]"
        item = r.mapping(item, key, delays_raw.line_of(k))
        r.keys(item, key, ("B", "tau"), required=("B", "tau"))
        B = r.square(item["B"], key + ".B", item.line_of("B"), size=N)
        terms.append((B, r.delay(item["tau"], key + ".tau", item.line_of("tau"))))
    return RawSystem(name=name, A=A, delays=tuple(terms), file=r.file)


# --------------------------------------------------------------------------- parameters

def parameters(spec: Network | RawSystem) -> list[str]:
    """Names of the spec's free parameters, sorted."""
    return sorted(expression.parameter_names(_all_exprs(spec)))


def with_values(spec: Network | RawSystem, values: dict) -> Network | RawSystem:
    """The spec with parameters replaced by numbers (``{"a": 2, "h": 0.4}``), validated again
    (a weight must still be positive definite, a delay non-negative).

    Raises `SpecError` (key ``--set``) for a name the file does not use.
    """
    if not values:
        return spec
    known = parameters(spec)
    subs = {}
    for name, value in values.items():
        if name not in known:
            has = (", ".join(known) if known else
                   "none; a file declares them in a top-level 'parameters:' list")
            raise SpecError(f"the file has no parameter {name!r} (its parameters: {has})",
                            file=spec.file, key="--set")
        value = expression.parse(value) if not isinstance(value, sp.Basic) else value
        if not value.is_number or value.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
            raise SpecError(f"{name}={value}: not a finite number", key="--set")
        subs[expression.parameter(name)] = value
    given = ", ".join(f"{k}={format_value(v)}" for k, v in values.items())
    r = _Reader(spec.file, context=f"with {given}, ")
    if isinstance(spec, RawSystem):
        A = r.checked_entries(spec.A.subs(subs), "system.A", None)
        terms = []
        for k, (B, delay) in enumerate(spec.delays):
            key = f"system.delays[{k}]"
            terms.append((r.checked_entries(B.subs(subs), key + ".B", None),
                          r.checked_delay(delay.subs(subs), key + ".tau", None)))
        return dataclasses.replace(spec, A=A, delays=tuple(terms))
    edges = []
    for e in spec.edges:
        weight = r.checked_block(e.weight.subs(subs), e.key + ".weight", e.line,
                                 f"edge {e.label}")
        delay = r.checked_delay(e.delay.subs(subs), e.key + ".tau", e.line)
        edges.append(dataclasses.replace(e, weight=weight, delay=delay))
    pinning = tuple((a, r.checked_block(K.subs(subs), f"coupling.pinning.{a}", None,
                                        f"pinning gain of {a}")) for a, K in spec.pinning)
    delay = None if spec.delay is None else r.checked_delay(spec.delay.subs(subs), "delay", None)
    return dataclasses.replace(spec, edges=tuple(edges), pinning=pinning, delay=delay)


def _all_exprs(spec):
    out = sp.Tuple()
    if isinstance(spec, RawSystem):
        items = [spec.A] + [x for B, d in spec.delays for x in (B, d.max, d.min, d.rate)]
    else:
        items = [x for e in spec.edges for x in (e.weight, e.delay.max, e.delay.min, e.delay.rate)]
        items += [K for _, K in spec.pinning]
        if spec.delay is not None:
            items += [spec.delay.max, spec.delay.min, spec.delay.rate]
    return sp.Tuple(*[x for x in items if x is not None]) if items else out


# --------------------------------------------------------------------------- the reader

class _Reader:
    """Checks of one file's values, each raising a located `SpecError`."""

    def __init__(self, file: str | None, context: str = ""):
        self.file = file
        self.context = context   # prefix of every problem, e.g. "with a=2, "
        self.declared = {}       # the file's parameters (names allowed in expressions)

    def fail(self, key, problem, line=None):
        raise SpecError(self.context + problem, file=self.file, key=key, line=line)

    def title(self, data) -> str:
        name = data.get("name")
        if name is None:
            return Path(self.file).stem if self.file else "unnamed"
        if not isinstance(name, (str, int, float)) or isinstance(name, bool):
            self.fail("name", f"expected a string, got {_show(name)}", data.line_of("name"))
        return str(name)

    def keys(self, mapping, key, allowed, required=()):
        for k in mapping:
            if k not in allowed:
                where = f"{key}.{k}" if key else str(k)
                self.fail(where, "unknown key (expected one of: " + ", ".join(allowed) + ")",
                          mapping.line_of(k))
        for k in required:
            if k not in mapping:
                where = f"{key}.{k}" if key else k
                self.fail(where, "missing", getattr(mapping, "line", None))

    def mapping(self, value, key, line, hint=""):
        if not isinstance(value, dict):
            extra = f" ({hint})" if hint else ""
            self.fail(key, f"expected a mapping{extra}, got {_show(value)}", line)
        return value

    def sequence(self, value, key, line):
        if not isinstance(value, list):
            self.fail(key, f"expected a list, got {_show(value)}", line)
        return value

    def expr(self, value, key, line) -> sp.Expr:
        try:
            return expression.parse(value, declared=self.declared)
        except SpecError as err:
            self.fail(key, err.problem, line)

    # -- delays
    def delay(self, value, key, line) -> Delay:
        """A constant delay (number or expression) or a time-varying one {max, min, rate}."""
        if isinstance(value, dict):
            self.keys(value, key, ("max", "min", "rate"), required=("max",))
            hi = self.expr(value["max"], key + ".max", value.line_of("max"))
            lo = (self.expr(value["min"], key + ".min", value.line_of("min"))
                  if value.get("min") is not None else sp.Integer(0))
            rate = (self.expr(value["rate"], key + ".rate", value.line_of("rate"))
                    if value.get("rate") is not None else None)
            return self.checked_delay(Delay(hi, lo, rate, varying=True), key,
                                      value.line_of("max"))
        return self.checked_delay(Delay(self.expr(value, key, line)), key, line)

    def checked_delay(self, delay: Delay, key, line) -> Delay:
        parts = [("max" if delay.varying else None, delay.max)]
        if delay.varying:
            parts += [("min", delay.min), ("rate", delay.rate)]
        for sub, v in parts:
            if v is None:
                continue
            where = f"{key}.{sub}" if sub else key
            what = "a delay rate" if sub == "rate" else "a delay"
            if v.is_number and v < 0:
                self.fail(where, f"{what} cannot be negative, got {format_value(v)}", line)
        if delay.varying and (delay.max - delay.min).is_number and delay.max < delay.min:
            self.fail(key, f"min ({format_value(delay.min)}) exceeds max "
                      f"({format_value(delay.max)})", line)
        return delay

    # -- matrices
    def block(self, value, key, line, n, label) -> sp.ImmutableMatrix:
        """A weight or gain: scalar (c I_n), n diagonal entries, or a full n x n matrix."""
        if isinstance(value, list):
            if all(not isinstance(v, list) for v in value):
                if len(value) != n:
                    self._size_error(key, line, n, f"a list of {len(value)} diagonal entries")
                entries = [self.expr(v, f"{key}[{i}]", line) for i, v in enumerate(value)]
                M = sp.diag(*entries)
            else:
                M = self._rows(value, key, line, n, expected=lambda: self._size_error(
                    key, line, n, _describe_rows(value)))
        elif isinstance(value, dict):
            self.fail(key, f"expected a scalar, a list of {n} diagonal entries or a {n}x{n} "
                      "matrix, got a mapping", line)
        else:
            M = sp.eye(n) * self.expr(value, key, line)
        return self.checked_block(sp.ImmutableMatrix(M), key, line, label)

    def checked_block(self, M, key, line, label) -> sp.ImmutableMatrix:
        """A weight or gain must be symmetric and positive definite (checked exactly)."""
        M = sp.ImmutableMatrix(M)
        n = M.shape[0]
        for i in range(n):
            for j in range(i + 1, n):
                if sp.simplify(M[i, j] - M[j, i]) != 0:
                    self.fail(key, f"{label}: not symmetric (entry [{i}][{j}] = "
                              f"{format_value(M[i, j])} but [{j}][{i}] = "
                              f"{format_value(M[j, i])})", line)
        if not M.free_symbols:
            if not is_positive_definite(M):
                lam = float(np.linalg.eigvalsh(np.array(M.tolist(), dtype=float)).min())
                what = "not positive" if n == 1 else "not positive definite"
                self.fail(key, f"{label}: {what} (smallest eigenvalue {lam:.6g})", line)
        return M

    def square(self, value, key, line, size=None) -> sp.ImmutableMatrix:
        """A raw system's matrix: a list of rows, or a scalar (c I; 1x1 for A)."""
        if isinstance(value, list):
            n = size if size is not None else len(value)
            if n == 0:
                self.fail(key, "an empty matrix", line)
            M = self._rows(value, key, line, n, expected=lambda: self.fail(
                key, f"expected a {n}x{n} matrix (the size of system.A), got "
                + _describe_rows(value), line))
            return self.checked_entries(M, key, line)
        if isinstance(value, dict):
            self.fail(key, "expected a matrix (list of rows) or a scalar, got a mapping", line)
        c = self.expr(value, key, line)
        return sp.ImmutableMatrix(sp.eye(size or 1) * c)

    def checked_entries(self, M, key, line) -> sp.ImmutableMatrix:
        for (i, j), v in np.ndenumerate(np.array(M.tolist(), dtype=object)):
            if v.is_number and (v.has(sp.nan, sp.zoo, sp.oo, -sp.oo) or v.is_real is False):
                self.fail(f"{key}[{i}][{j}]", f"not a finite real number ({v})", line)
        return sp.ImmutableMatrix(M)

    def _rows(self, value, key, line, n, expected):
        if len(value) != n or not all(isinstance(row, list) and len(row) == n for row in value):
            expected()
        rows = [[self.expr(v, f"{key}[{i}][{j}]", getattr(value, "line_of", lambda _: line)(i))
                 for j, v in enumerate(row)] for i, row in enumerate(value)]
        return sp.ImmutableMatrix(rows)

    def _size_error(self, key, line, n, got):
        self.fail(key, f"expected a scalar, a list of {n} diagonal entries or a {n}x{n} matrix "
                  f"(dof is {n}), got {got}", line)


def is_positive_definite(M: sp.Matrix) -> bool:
    """Exact test of a numeric symmetric matrix: rational LDL^T pivots when every entry is
    rational, otherwise eigenvalues to 50 significant digits."""
    if all(v.is_Rational for v in M):
        A = sp.Matrix(M)
        n = A.shape[0]
        for k in range(n):
            if A[k, k] <= 0:
                return False
            for i in range(k + 1, n):
                f = A[i, k] / A[k, k]
                for j in range(k, n):
                    A[i, j] -= f * A[k, j]
        return True
    import mpmath
    with mpmath.workdps(50):
        ev = mpmath.eigsy(mpmath.matrix([[sp.N(v, 60) for v in row] for row in M.tolist()]))[0]
        return min(ev) > 0


def _describe_rows(value) -> str:
    if not all(isinstance(row, list) for row in value):
        return "a mix of numbers and rows"
    lengths = sorted({len(row) for row in value})
    if len(lengths) == 1:
        return f"a {len(value)}x{lengths[0]} matrix"
    return f"{len(value)} rows of lengths " + "/".join(str(n) for n in lengths)


def _show(value) -> str:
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
