"""Network files (YAML) -> validated `Network`, `SwitchingNetwork` or `RawSystem`.

Every problem with user input is raised here as a `SpecError` whose text is one line
``FILE: key.path: what is wrong (line N)``. Two forms of file exist, told apart by their
top-level keys: a *network* (``dof``, ``agents``, ``coupling``, ``delay``; the seed's
setting, section 3) and a *raw linear DDE* (``system``). A network's simulator sections
(``robot``, ``controller``, ``reference``, ``initial``, ``disturbances``, ``simulation``)
are read here too, by `delaystab.spec.simulation`, into the typed `Network.setup`
(`delaystab.model.setup.Setup`); the value checks shared by both are `delaystab.spec.reader`.

Numbers may be replaced by expressions of named parameters (``weight: a``, ``tau: h/2``),
which the file declares in a top-level list ``parameters: [a, h]``; a name used but not
declared is an error at load (most often a mistyped number, ``weight: "one"``). The values
come from ``--set`` (`with_values` substitutes them and validates the result again).

Size: about 470 lines: the network file's grammar (agents, coupling, edges, pinning,
delays, parameters, raw systems) read in one pass with one reader's positions.
"""

from __future__ import annotations

import dataclasses

import sympy as sp

from ..model import expression
from ..model.exact_numbers import exact_value
from ..model.switching import SwitchingNetwork, graphs as graphs_of
from .. import limits
from . import plausibility, simulation as spec_simulation, switching, uncertainty
from ..model.delay import Delay, format_value
from ..errors import SpecError
from ..model.network import SCHEMES, Edge, Network, spanning_tree_roots
from ..model.raw_system import RawSystem
from .reader import Reader as _Reader
from .reader import show as _show
from .yaml_source import parse_yaml

SIMULATION_SECTIONS = spec_simulation.SECTIONS
_NETWORK_KEYS = (("name", "description", "parameters", "dof", "agents", "coupling", "delay")
                 + SIMULATION_SECTIONS)
_RAW_KEYS = ("name", "description", "parameters", "system")


def load(path) -> Network | SwitchingNetwork | RawSystem:
    """Read and validate a network file. Raises `SpecError` on any problem."""
    file = str(path)
    try:
        with open(path, "rb") as stream:        # at most the limit (a FIFO, /dev/zero: bounded)
            raw = stream.read(limits.MAX_FILE_BYTES + 1)
        if len(raw) > limits.MAX_FILE_BYTES:
            raise SpecError("the file is " + limits.over(
                "MAX_FILE_BYTES", f"larger than {limits.MAX_FILE_BYTES} bytes"), file=file)
        text = raw.decode("utf-8")
    except FileNotFoundError:
        raise SpecError("no such file", file=file) from None
    except IsADirectoryError:
        raise SpecError("is a directory, not a network file", file=file) from None
    except UnicodeDecodeError as err:
        raise SpecError(f"not UTF-8 text (byte {err.start})", file=file) from None
    except OSError as err:
        raise SpecError(f"cannot read: {err.strerror}", file=file) from None
    return loads(text, file=file)


def loads(text: str, *, file: str = "<string>") -> Network | SwitchingNetwork | RawSystem:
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
    found, section = uncertainty.extract(r, data)
    spec = _raw_system(r, data) if "system" in data else _network(r, data)
    if found or section is not None:
        if section is not None and isinstance(spec, RawSystem):
            r.fail("uncertainty", "measurement errors apply to a network's agents, not to a "
                   "raw system (give its entries intervals instead)", section[1])
        agents = list(getattr(spec, "agents", ()))
        spec = dataclasses.replace(spec, uncertainty=uncertainty.measurement(
            r, section, agents, found))
    unused = [name for name in r.declared if name not in parameters(spec)]
    if unused:
        warning = (f"{file}: parameters: declared but used nowhere: " + ", ".join(unused))
        spec = dataclasses.replace(spec, warnings=spec.warnings + (warning,))
    return plausibility.checked(spec)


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

    if dof > limits.MAX_DOF:
        r.fail("dof", limits.over("MAX_DOF", f"{dof} joints per agent"), data.line_of("dof"))
    agents_raw = r.sequence(data["agents"], "agents", data.line_of("agents"))
    if not agents_raw:
        r.fail("agents", "the list of agents is empty", data.line_of("agents"))
    if dof * len(agents_raw) > limits.MAX_STATES:
        r.fail("agents", limits.over("MAX_STATES", f"{len(agents_raw)} agents of {dof} joints "
               f"make {dof * len(agents_raw)} states"), data.line_of("agents"))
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
    r.keys(coupling, "coupling", ("scheme", "edges", "pinning", "modes", "switching"))
    scheme = coupling.get("scheme", "cross-coupled")
    if scheme not in SCHEMES:
        r.fail("coupling.scheme", f"unknown scheme {_show(scheme)} (expected one of: "
               + ", ".join(SCHEMES) + ")", coupling.line_of("scheme"))
    modes_raw = switching.read_modes(r, coupling) if "modes" in coupling else None
    if modes_raw is None:
        if "switching" in coupling:
            r.fail("coupling.switching", "applies to switching graphs only (coupling.modes: "
                   "a list of graphs, each with its edges)", coupling.line_of("switching"))
        if "edges" not in coupling:
            r.fail("coupling.edges", "missing", getattr(coupling, "line", None))
        coupled = [(coupling, "coupling")]
    else:
        coupled = modes_raw
    graphs = []
    for section, prefix in coupled:
        edges = _edges(r, section, prefix, agents, dof, default_delay, data)
        graphs.append((edges, _pinning(r, section, prefix, agents, dof)))
    _check_entries(r, dof * len(agents), [e.delay for g, _ in graphs for e in g]
                   + ([default_delay] if default_delay is not None else []), "coupling",
                   data.line_of("coupling"))
    if modes_raw is None:
        (edges, pinning), = graphs
        net = Network(name=name, dof=dof, agents=tuple(agents), scheme=scheme,
                      edges=tuple(edges), pinning=tuple(pinning), delay=default_delay,
                      file=r.file)
    else:
        net = SwitchingNetwork(
            name=name, dof=dof, agents=tuple(agents), scheme=scheme, delay=default_delay,
            file=r.file, switching=switching.read_switching(r, coupling),
            modes=tuple(Network(name=f"{name}, mode {k}", dof=dof, agents=tuple(agents),
                                scheme=scheme, edges=tuple(e), pinning=tuple(pin),
                                delay=default_delay, file=r.file)
                        for k, (e, pin) in enumerate(graphs)))
    net = dataclasses.replace(net, setup=spec_simulation.read(r, data, net))
    switched = isinstance(net, SwitchingNetwork)
    if switched:                    # the modes share the setup (without the switching signal)
        alone = dataclasses.replace(net.setup, simulation=dataclasses.replace(
            net.setup.simulation, switching=None))
        net = dataclasses.replace(net, modes=tuple(dataclasses.replace(m, setup=alone)
                                                   for m in net.modes))
    warnings = []
    for mode, (_, prefix) in zip(graphs_of(net), coupled):
        warnings += _graph_warnings(r, mode, prefix, switched=switched)
    return dataclasses.replace(net, warnings=tuple(warnings)) if warnings else net


def _check_entries(r: "_Reader", states: int, delays, key, line) -> None:
    """(K + 1) N^2, the entries of A, B_1..B_K for K distinct delays, within the limit."""
    distinct = {(d.max, d.min, d.rate, d.varying) for d in delays if not d.is_zero}
    entries = (len(distinct) + 1) * states * states
    if entries > limits.MAX_MATRIX_ENTRIES:
        r.fail(key, limits.over("MAX_MATRIX_ENTRIES", f"{len(distinct)} distinct delays on "
               f"{states} states make matrices of {entries} entries"), line)


def _graph_warnings(r: "_Reader", net: Network, prefix: str, switched: bool) -> list[str]:
    """A disconnected graph, a directed graph without a spanning tree: warnings (``prefix``
    the coupling section's key; ``switched``: the graph is one mode of a switching file)."""
    out = []
    alone = ("; only this mode alone is judged (switching between graphs that each lack a "
             "spanning tree can still reach consensus jointly)") if switched else ""
    comps = net.components()
    if len(comps) > 1:
        parts = " | ".join(" ".join(c) for c in comps)
        out.append(f"{r.file}: {prefix}.edges: the graph is disconnected ({len(comps)} "
                   f"components: {parts}); each component is analysed on its own" + alone)
    if net.directed and spanning_tree_roots(net) is None:
        out.append(f"{r.file}: {prefix}.edges: " + _no_spanning_tree(net) + alone)
    return out


def _edges(r: "_Reader", section, prefix: str, agents, dof, default_delay, data) -> list[Edge]:
    """The ``edges`` list of a coupling section (``coupling`` or ``coupling.modes[k]``)."""
    edges_raw = section["edges"]
    if edges_raw is None:
        edges_raw = []
    edges_raw = r.sequence(edges_raw, f"{prefix}.edges", section.line_of("edges"))
    edges: list[Edge] = []
    seen: dict[tuple[str, str], tuple[str, bool]] = {}   # (i uses j) -> (key, directed)
    for k, item in enumerate(edges_raw):
        key = f"{prefix}.edges[{k}]"
        line = edges_raw.line_of(k)
        item = r.mapping(item, key, line)
        pair, directed = _edge_ends(r, item, key, agents)
        edge = Edge(pair, sp.ImmutableMatrix([[0]]), Delay(0), key, line, directed)
        where = key + (".from" if directed else ".between")
        where_line = item.line_of("from" if directed else "between")
        for i, j in edge.uses:
            if (i, j) in seen and not directed and not seen[(i, j)][1]:
                r.fail(where, f"duplicate edge {pair[0]}-{pair[1]} (also {seen[(i, j)][0]})",
                       where_line)
            if (i, j) in seen:
                r.fail(where, f"duplicate edge {edge.label}: {i} already uses {j} through "
                       f"{seen[(i, j)][0]}", where_line)
        for i, j in edge.uses:
            seen[(i, j)] = (key, directed)
        label = f"edge {edge.label}"
        weight = r.block(item["weight"], key + ".weight", item.line_of("weight"), dof, label)
        if "tau" in item:
            delay = r.delay(item["tau"], key + ".tau", item.line_of("tau"))
        elif default_delay is not None:
            delay = default_delay
        else:
            r.fail("delay", f"missing: {label} ({key}) has no tau of its own and the file "
                   "gives no default delay (delay: {tau: ...})", getattr(data, "line", None))
        edges.append(Edge(pair, weight, delay, key, line, directed))
    return edges


def _pinning(r: "_Reader", section, prefix: str, agents, dof) -> list:
    """The optional ``pinning`` of a coupling section: (agent, gain) in agent order."""
    pinning = []
    if section.get("pinning") is not None:
        pins = r.mapping(section["pinning"], f"{prefix}.pinning", section.line_of("pinning"))
        for a, gain in pins.items():
            key = f"{prefix}.pinning.{a}"
            if str(a) not in agents:
                r.fail(key, f"unknown agent {_show(a)} (agents: " + ", ".join(agents) + ")",
                       pins.line_of(a))
            pinning.append((str(a), r.block(gain, key, pins.line_of(a), dof,
                                            f"pinning gain of {a}")))
        pinning.sort(key=lambda p: agents.index(p[0]))
    return pinning


def _edge_ends(r: "_Reader", item, key: str, agents: list[str]) -> tuple[tuple, bool]:
    """The (a, b) of ``between: [a, b]`` or the (from, to) of a directed edge, checked."""
    if "between" in item and ("from" in item or "to" in item):
        r.fail(key, "an edge is either undirected (between) or directed (from, to), not both",
               item.line_of("between"))
    if "between" in item or not ("from" in item or "to" in item):
        r.keys(item, key, ("between", "weight", "tau"), required=("between", "weight"))
        pair = r.sequence(item["between"], key + ".between", item.line_of("between"))
        if len(pair) != 2:
            r.fail(key + ".between", f"an edge joins exactly two agents, got {len(pair)}",
                   item.line_of("between"))
        names, where, directed = list(pair), [key + ".between"] * 2, False
        lines = [item.line_of("between")] * 2
    else:
        r.keys(item, key, ("from", "to", "weight", "tau"), required=("from", "to", "weight"))
        names, where, directed = [item["from"], item["to"]], [key + ".from", key + ".to"], True
        lines = [item.line_of("from"), item.line_of("to")]
    names = [str(a) if isinstance(a, (str, int)) and not isinstance(a, bool) else a
             for a in names]
    for a, at, line in zip(names, where, lines):
        if a not in agents:
            r.fail(at, f"unknown agent {_show(a)} (agents: " + ", ".join(agents) + ")", line)
    if names[0] == names[1]:
        r.fail(where[0], f"a self-loop ({names[0]} to itself): an edge joins two different "
               "agents", lines[0])
    return tuple(names), directed


def _no_spanning_tree(net: Network) -> str:
    """The warning for a directed graph in which no agent (or, pinned, not the reference)
    reaches every agent."""
    if net.pinning:
        return ("not every agent hears the reference, directly or through the agents it "
                "uses (no directed spanning tree rooted at the pinned agents): tracking "
                "and consensus are impossible; the analysis is of the system as it is, with "
                "its zero characteristic root of the unreached agents")
    return ("the directed graph (j -> i when i uses j) has no directed spanning tree (no "
            "agent is heard, directly or through others, by all): consensus is impossible; "
            f"the analysis is of the system as it is, with its zero root of multiplicity "
            f"more than n = {net.dof}")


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
    if isinstance(system["A"], list) and len(system["A"]) > limits.MAX_STATES:
        r.fail("system.A", limits.over("MAX_STATES", f"{len(system['A'])} states"),
               system.line_of("A"))
    A = r.square(system["A"], "system.A", system.line_of("A"))
    N = A.shape[0]
    delays_raw = system.get("delays") or []
    delays_raw = r.sequence(delays_raw, "system.delays", system.line_of("delays"))
    if (len(delays_raw) + 1) * N * N > limits.MAX_MATRIX_ENTRIES:
        r.fail("system.delays", limits.over("MAX_MATRIX_ENTRIES", f"{len(delays_raw)} delays on "
               f"{N} states make matrices of {(len(delays_raw) + 1) * N * N} entries"),
               system.line_of("delays"))
    terms = []
    for k, item in enumerate(delays_raw):
        key = f"system.delays[{k}]"
        item = r.mapping(item, key, delays_raw.line_of(k))
        r.keys(item, key, ("B", "tau"), required=("B", "tau"))
        B = r.square(item["B"], key + ".B", item.line_of("B"), size=N)
        terms.append((B, r.delay(item["tau"], key + ".tau", item.line_of("tau"))))
    return RawSystem(name=name, A=A, delays=tuple(terms), file=r.file)


# --------------------------------------------------------------------------- parameters

def parameters(spec) -> list[str]:
    """Names of the spec's free parameters, sorted."""
    return sorted(expression.parameter_names(_all_exprs(spec)))


def with_values(spec, values: dict):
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
    delay = None if spec.delay is None else r.checked_delay(spec.delay.subs(subs), "delay", None)
    if isinstance(spec, SwitchingNetwork):
        modes = tuple(_coupling_values(r, m, subs, delay) for m in spec.modes)
        return dataclasses.replace(spec, delay=delay, modes=modes)
    return _coupling_values(r, spec, subs, delay)


def _coupling_values(r: "_Reader", net: Network, subs: dict, delay) -> Network:
    """One graph's edges and pinning with the values ``subs``, checked again."""
    edges = []
    for e in net.edges:
        weight = r.checked_block(e.weight.subs(subs), e.key + ".weight", e.line,
                                 f"edge {e.label}")
        edges.append(dataclasses.replace(e, weight=weight, delay=r.checked_delay(
            e.delay.subs(subs), e.key + ".tau", e.line)))
    prefix = edges[0].key.rsplit(".edges", 1)[0] if edges else "coupling"
    pinning = tuple((a, r.checked_block(K.subs(subs), f"{prefix}.pinning.{a}", None,
                                        f"pinning gain of {a}")) for a, K in net.pinning)
    return dataclasses.replace(net, edges=tuple(edges), pinning=pinning, delay=delay)


def at_factor(spec, r):
    """The spec with every delay replaced by the constant r times its nominal value (a
    time-varying delay's upper bound): the point r of the ray of delays that exact and
    certify analyse, exactly (r a float by the package's one convention,
    `delaystab.model.exact_numbers.exact_value`, or an exact rational). For a point given
    by its largest delay use `at_tau`."""
    factor = exact_value(r)

    def scaled(d):
        return None if d is None else Delay(exact_value(d.nominal) * factor)
    if isinstance(spec, RawSystem):
        return dataclasses.replace(spec, delays=tuple((B, scaled(d)) for B, d in spec.delays))

    def graph(net):
        return dataclasses.replace(net, delay=scaled(net.delay), edges=tuple(
            dataclasses.replace(e, delay=scaled(e.delay)) for e in net.edges))
    if isinstance(spec, SwitchingNetwork):
        return dataclasses.replace(spec, delay=scaled(spec.delay),
                                   modes=tuple(graph(m) for m in spec.modes))
    return graph(spec)


def at_tau(spec, tau):
    """The point of the ray whose largest delay is ``tau`` [s], exactly: `at_factor` with
    the factor exact(tau) / max_k c_k computed in rationals (so the largest delay is tau
    itself, not tau / max_k c_k rounded in floating point and multiplied back). `ValueError`
    when the file has no positive delay."""
    delays = [d for _, d in spec.delays] if isinstance(spec, RawSystem) else \
        [e.delay for m in graphs_of(spec) for e in m.edges]
    exact = [exact_value(d.nominal) for d in delays if d is not None]
    largest = max(exact, key=float, default=0)
    if not float(largest) > 0:
        raise ValueError("the file has no delay to scale to tau")
    return at_factor(spec, exact_value(tau) / largest)


def largest_delay(spec) -> float:
    """The largest nominal delay [s] of a spec whose delays have values (the ray's scale)."""
    delays = [d for _, d in spec.delays] if isinstance(spec, RawSystem) else \
        [e.delay for m in graphs_of(spec) for e in m.edges]
    return max((float(d.nominal) for d in delays), default=0.0)


def _all_exprs(spec):
    out = sp.Tuple()
    if isinstance(spec, RawSystem):
        items = [spec.A] + [x for B, d in spec.delays for x in (B, d.max, d.min, d.rate)]
    else:
        graphs = graphs_of(spec)
        items = [x for m in graphs for e in m.edges
                 for x in (e.weight, e.delay.max, e.delay.min, e.delay.rate)]
        items += [K for m in graphs for _, K in m.pinning]
        if spec.delay is not None:
            items += [spec.delay.max, spec.delay.min, spec.delay.rate]
    return sp.Tuple(*[x for x in items if x is not None]) if items else out
