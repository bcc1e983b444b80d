"""The uncertainty keys of a network file, read into a `delaystab.model.uncertainty.Uncertainty`.

Grammar (every interval is a list of two rational numbers ``[lo, hi]``, lo <= hi; an
interval of one point is no uncertainty):

- a link's delay ``coupling.edges[k].tau: [lo, hi]`` [s]: constant but unknown, each link on
  its own (lo >= 0, both within the delay limits); the nominal delay is hi; or
  ``tau: {range: [lo, hi], rate: mu}``: time-varying, tau(t) in [lo, hi] with |tau'(t)| <= mu
  (mu >= 0, dimensionless; ``rate: unbounded`` for any rate; ``rate: null`` or no rate: as
  the list, constant but unknown; a rate needs lo < hi);
- a scalar weight ``coupling.edges[k].weight: {nominal: w, range: [lo, hi]}`` and a scalar
  pinning gain ``coupling.pinning.AGENT: {nominal: k, range: [lo, hi]}`` (lo > 0, so that the
  weight is positive at every point; nominal defaults to the midpoint);
- a matrix weight or pinning gain per entry, in the weight's own forms: n diagonal entries
  ``{nominal: [w1, .., wn], range: [[lo1, hi1], .., [lon, hin]]}`` or a full symmetric
  matrix ``{nominal: [[..], ..], range: [[[lo, hi], ..], ..]}``; the (i, j) and (j, i)
  entries are one parameter (their intervals must be equal), and the weight must be
  positive definite at every point of the box (decided exactly:
  `delaystab.model.interval_matrix`);
- any of these with ``range: P%`` (0 <= P < 100) instead: each entry v in v -+ P % of |v|
  (a zero entry stays 0), as an engineer states hand-tuned gains ("within +-10 %");
- a measurement gain error ``uncertainty: {measurement: {AGENT: [lo, hi]}}``, or
  ``{measurement: {all: [lo, hi]}}`` for every agent: the agent's positions are read as
  (1 + delta) q, lo > -1 (a positive measured gain), |delta| <= `MAX_GAIN_ERROR`;
- a raw system's entry ``system.A[i][j]`` or ``system.delays[k].B[i][j]``:
  ``{nominal: v, range: [lo, hi]}``, and its delay ``system.delays[k].tau: [lo, hi]``.

`extract` takes these out of the parsed YAML tree before the network grammar
(`delaystab.spec.network_file`) reads it, leaving the nominal value in their place, so that
every analysis that ignores the uncertainty reads the nominal file; `measurement` reads the
measurement section once the agents are known. Every problem is a one-line `SpecError` naming
the file and the dotted key.
"""

from __future__ import annotations

import sympy as sp

from .. import limits
from ..model.delay import Delay
from ..model.uncertainty import UNBOUNDED, Parameter, Uncertainty
from .intervals import interval as _interval, number as _number
from .intervals import scalar_interval as _scalar_interval, weight as _weight
from .reader import Reader, show

#: the largest relative measurement gain error |delta| a file may state
MAX_GAIN_ERROR = 10


def extract(r: Reader, data) -> tuple[list[Parameter], object]:
    """The uncertain parameters of the tree ``data`` (a network's edges and pinning, or a
    raw system's entries and delays), each replaced in the tree by its nominal value, and
    the raw ``uncertainty`` section (None when absent; removed from the tree)."""
    found: list[Parameter] = []
    section = None
    if isinstance(data, dict) and "uncertainty" in data:
        section = (data["uncertainty"], data.line_of("uncertainty"))
        del data["uncertainty"]
    if not isinstance(data, dict):
        return found, section
    coupling = data.get("coupling")
    if isinstance(coupling, dict):
        if "modes" in coupling and (section is not None or _has_ranges(coupling)):
            r.fail("coupling.modes", "uncertainty (delay ranges, weight intervals, "
                   "measurement errors) is not supported in a switching file")
        dof = data.get("dof")
        dof = dof if isinstance(dof, int) and not isinstance(dof, bool) and dof > 0 else None
        _edges(r, coupling, found, dof)
        _pinning(r, coupling, found, dof)
    system = data.get("system")
    if isinstance(system, dict):
        _raw(r, system, found)
    if len(found) > limits.MAX_UNCERTAIN_PARAMETERS:
        r.fail(found[limits.MAX_UNCERTAIN_PARAMETERS].key, limits.over(
            "MAX_UNCERTAIN_PARAMETERS", f"{len(found)} uncertain parameters (a box of "
            f"2^{len(found)} vertices)"), found[limits.MAX_UNCERTAIN_PARAMETERS].line)
    return found, section


def measurement(r: Reader, section, agents, found: list[Parameter]) -> Uncertainty:
    """The box: ``found`` plus the measurement gain errors of the ``uncertainty`` section
    (``section``: (value, line) from `extract`, or None), checked against ``agents``."""
    params = list(found)
    if section is not None:
        value, line = section
        value = r.mapping(value, "uncertainty", line,
                          hint="e.g. uncertainty: {measurement: {R1: [-0.2, 0.2]}}")
        r.keys(value, "uncertainty", ("measurement",), required=("measurement",))
        gains = r.mapping(value["measurement"], "uncertainty.measurement",
                          value.line_of("measurement"), hint="e.g. {R1: [-0.2, 0.2]} or "
                          "{all: [-0.2, 0.2]}")
        if "all" in gains and len(gains) > 1:
            r.fail("uncertainty.measurement.all", "'all' gives every agent's error: no "
                   "agent may be named beside it", gains.line_of("all"))
        if "all" in gains:
            named = [(a, gains["all"], "uncertainty.measurement.all", gains.line_of("all"))
                     for a in agents]
        else:
            named = []
            for a in gains:
                key = f"uncertainty.measurement.{a}"
                if str(a) not in agents:
                    r.fail(key, f"unknown agent {show(a)} (agents: " + ", ".join(agents)
                           + ")", gains.line_of(a))
                named.append((str(a), gains[a], key, gains.line_of(a)))
            named.sort(key=lambda item: agents.index(item[0]))
        for agent, interval, key, where in named:
            lo, hi = _interval(r, interval, key, where)
            if lo <= -1:
                r.fail(key, f"a measurement gain error must stay above -1 (the measured "
                       f"gain 1 + delta positive), got {lo}", where)
            if max(abs(lo), abs(hi)) > MAX_GAIN_ERROR:
                r.fail(key, f"a measurement gain error beyond +-{MAX_GAIN_ERROR} "
                       "(MAX_GAIN_ERROR): a relative error, 0.2 for 20 %", where)
            if lo < hi:
                params.append(Parameter(f"delta[{agent}]", "measurement", key,
                                        f"measurement {agent}", _nominal(0, lo, hi), lo, hi,
                                        where))
    if len(params) > limits.MAX_UNCERTAIN_PARAMETERS:
        extra = params[limits.MAX_UNCERTAIN_PARAMETERS]
        r.fail(extra.key, limits.over("MAX_UNCERTAIN_PARAMETERS", f"{len(params)} uncertain "
               f"parameters (a box of 2^{len(params)} vertices)"), extra.line)
    return Uncertainty(tuple(params))


def _nominal(value, lo, hi):
    """0 for an error interval containing it, else the interval's midpoint."""
    value = sp.Rational(value)
    return value if lo <= value <= hi else (lo + hi) / 2


def _has_ranges(coupling) -> bool:
    modes = coupling.get("modes")
    for mode in modes if isinstance(modes, list) else []:
        if not isinstance(mode, dict):
            continue
        edges = mode.get("edges")
        for item in edges if isinstance(edges, list) else []:
            if isinstance(item, dict) and (_is_delay_range(item.get("tau"))
                                           or _is_interval(item.get("weight"))):
                return True
        if isinstance(mode.get("pinning"), dict) and any(
                _is_interval(v) for v in mode["pinning"].values()):
            return True
    return False


def _is_interval(value) -> bool:
    return isinstance(value, dict) and ("range" in value or "nominal" in value)


def _is_delay_range(value) -> bool:
    """``[lo, hi]`` or ``{range: [lo, hi], rate: mu}`` (a dict without ``range`` is the
    network grammar's time-varying delay ``{max, min, rate}``)."""
    return isinstance(value, list) or (isinstance(value, dict) and "range" in value)


def _edges(r: Reader, coupling, found: list[Parameter], dof: int | None = None) -> None:
    edges = coupling.get("edges")
    if not isinstance(edges, list):
        return
    for k, item in enumerate(edges):
        if not isinstance(item, dict):
            continue
        key = f"coupling.edges[{k}]"
        label = _edge_label(item, k)
        if _is_delay_range(item.get("tau")):
            _delay_range(r, item, key, f"tau[{label}]", f"tau {label}", found)
        if _is_interval(item.get("weight")):
            item["weight"] = _weight(r, item["weight"], key + ".weight",
                                     item.line_of("weight"), f"w[{label}]", "weight",
                                     f"weight {label}", found, dof)


def _edge_label(item, k: int) -> str:
    """``R1-R2`` (undirected), ``R1->R2`` (directed), ``edge k`` when the ends are malformed
    (the network grammar refuses the edge after)."""
    pair = item.get("between")
    if isinstance(pair, list) and len(pair) == 2 and all(
            isinstance(a, (str, int)) and not isinstance(a, bool) for a in pair):
        return f"{pair[0]}-{pair[1]}"
    ends = item.get("from"), item.get("to")
    if all(isinstance(a, (str, int)) and not isinstance(a, bool) for a in ends):
        return f"{ends[0]}->{ends[1]}"
    return f"edge {k}"


def _pinning(r: Reader, coupling, found: list[Parameter], dof: int | None = None) -> None:
    pins = coupling.get("pinning")
    if not isinstance(pins, dict):
        return
    for a, gain in list(pins.items()):
        if _is_interval(gain):
            pins[a] = _weight(r, gain, f"coupling.pinning.{a}", pins.line_of(a), f"k[{a}]",
                              "pinning", f"pinning {a}", found, dof)


def _raw(r: Reader, system, found: list[Parameter]) -> None:
    if _is_interval(system.get("A")):
        system["A"] = _scalar_entry(r, system["A"], "system.A", system.line_of("A"), "A", found)
    _entries(r, system.get("A"), "system.A", system.line_of("A"), "A", found)
    delays = system.get("delays")
    if not isinstance(delays, list):
        return
    for k, item in enumerate(delays):
        if not isinstance(item, dict):
            continue
        key = f"system.delays[{k}]"
        if _is_interval(item.get("B")):
            item["B"] = _scalar_entry(r, item["B"], key + ".B", item.line_of("B"), f"B{k + 1}",
                                      found)
        _entries(r, item.get("B"), key + ".B", item.line_of("B"), f"B{k + 1}", found)
        if _is_delay_range(item.get("tau")):
            _delay_range(r, item, key, f"tau[{k + 1}]", f"tau_{k + 1}", found)


def _delay_range(r: Reader, item, key: str, name: str, label: str,
                 found: list[Parameter]) -> None:
    """``item["tau"]`` given as [lo, hi] (a constant but unknown delay) or as {range: [lo,
    hi], rate: mu} (time-varying when the rate is not null): each end checked as a delay,
    the upper end kept as the nominal, and a parameter when lo < hi."""
    where, value, at, rate = item.line_of("tau"), item["tau"], key + ".tau", None
    if isinstance(value, dict):
        r.keys(value, at, ("range", "rate"), required=("range",))
        where = value.line_of("range")
        rate = _rate(r, value.get("rate"), at + ".rate", value.line_of("rate"))
        value, at = value["range"], at + ".range"
    lo, hi = _interval(r, value, at, where)
    for end, v in (("[0]", lo), ("[1]", hi)):
        r.checked_delay(Delay(v), at + end, where)
    if rate is not None and lo == hi:
        r.fail(key + ".tau.rate", f"a rate on a point delay (the range [{lo}, {hi}] has one "
               "point, so tau(t) cannot vary): give lo < hi or drop the rate", where)
    item["tau"] = str(hi)
    if lo < hi:
        found.append(Parameter(name, "delay", key + ".tau", label, hi, lo, hi, where, rate))


def _rate(r: Reader, value, key, line):
    """A delay's rate bound: None (absent or null), `UNBOUNDED`, or a rational mu >= 0."""
    if value is None:
        return None
    if value == UNBOUNDED:
        return UNBOUNDED
    if (isinstance(value, float) and value == float("inf")) or (
            isinstance(value, str) and value.strip().lower() in ("inf", "infinity", "oo")):
        r.fail(key, f"write 'rate: {UNBOUNDED}' for a delay that may vary at any rate", line)
    mu = _number(r, value, key, line)
    if mu < 0:
        r.fail(key, f"a delay rate cannot be negative, got {mu}", line)
    return mu


def _scalar_entry(r: Reader, value, key, line, name, found: list[Parameter]) -> str:
    """A raw matrix given as one uncertain scalar (c I; 1x1 for A): its nominal value."""
    p = _scalar_interval(r, value, key, line, name, "entry", name)
    if p.lo < p.hi:
        found.append(p)
    return str(p.nominal)


def _entries(r: Reader, rows, key, line, name, found: list[Parameter]) -> None:
    """The interval entries of a raw system's matrix given as a list of rows."""
    if not isinstance(rows, list):
        return
    for i, row in enumerate(rows):
        if not isinstance(row, list):
            continue
        for j, v in enumerate(row):
            if _is_interval(v):
                where = rows.line_of(i) if hasattr(rows, "line_of") else line
                p = _scalar_interval(r, v, f"{key}[{i}][{j}]", where,
                                     f"{name}[{i + 1},{j + 1}]", "entry",
                                     f"{name}[{i + 1},{j + 1}]")
                row[j] = str(p.nominal)
                if p.lo < p.hi:
                    found.append(p)
