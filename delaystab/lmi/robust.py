"""Robust certificates: one Lyapunov–Krasovskii functional for the whole uncertainty box of
a file, found by an SDP over the box's vertices and proven by the kernel
(`delaystab.kernel.robust`, whose docstring is the theorem and its proof).

`robust_system` turns an `delaystab.symbolic.uncertain.UncertainDDE` into the kernel's exact
model: A(theta) and B_k(theta) as monomials of the matrix parameters (refused when a
parameter enters non-affinely, i.e. a monomial has a parameter squared, or a coefficient is
irrational), one delayed term per distinct delay, each delay tau_k in [0, r c_k] with c_k the
upper end of its interval (`delaystab.certificates.robust.robust_system`, shared with
``verify``). `certify_robust` finds the largest factor r at which the
vertex LMIs are feasible and proven (bisection, `delaystab.lmi.search.largest`), for each
functional in turn: Jensen (order 0), then Wirtinger (order 1) from Jensen's factor up, then
Bessel-Legendre N = 2 where affordable (`AFFORDABLE_WORK`); the best proven factor is kept.
r >= 1 certifies the file's box, and r c_k is the certified robust bound of each delay.
Beside it the worst case found by the exact analysis (`delaystab.exact_analysis.worst_case`),
or, for a box of two delays and nothing else, the exact margin along the box's scaling from
the exact two-delay region (`delaystab.exact_analysis.delay_region`): then the ratio is the
true gap.

Jensen's vertex count is 2^m for the m uncertain matrix parameters (the uncertain delays add
no vertex: the functional's delay bounds cover each whole interval [0, h_k]); each vertex is
one block of (K + 2) n rows, K the delayed terms and n the states. The moment functionals
(order N >= 1) add a factor 2^K (each delay at 0 and at its bound, the functional being
affine in the delays) and N K n rows per block. `growth` states these counts before any
solve (the report's ``growth``); a box whose Jensen blocks x rows^3 exceed `MAX_WORK` is
refused before solving, with the count and the estimated seconds of one solve. The corners
are not reduced (the kernel enumerates every corner itself), the rows are: when the states'
coupling graph (the union of the non-zero patterns of every monomial matrix) has J > 1
components, each restricted system is certified alone (identical ones once) and the
certificate is the kernel's decoupled claim (`delaystab.kernel.robust_decoupled`: the direct
sum, exact, the factor the least block's); `MAX_WORK` then applies to the largest block. A
system with a zero
root for every delay (a network's consensus mode, no agent pinned) is not certified: the
functional proves asymptotic stability of every point.

Time-varying delays (a range with a rate, `delaystab.model.uncertainty.Parameter.rate`):
one functional only, Jensen with the reciprocally convex combination
(`delaystab.kernel.robust_varying`): 2^m vertex blocks of (2 K + 2) n rows, the constant
delays of the file in it with rate 0. The worst case found by the exact analysis is over
constant delays (those are among the time-varying ones): an upper bound of the time-varying
robust margin, so certified / worst found is not a certified-vs-true gap there. A consensus
mode with time-varying delays is refused (the consensus functional proves constant delays).

Size: about 550 lines: one request (file -> robust system -> the functionals in turn, each a
bisection of the factor) with its report, its cost statement (`growth`) and the certificate
it writes, and its split into decoupled blocks; the proofs are the kernel's.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..certificates.robust import robust_system
from ..errors import NotCertifiable
from ..kernel import (ROBUST_MAX_ORDER, RobustSystem, restrict_robust, robust_check,
                      robust_format, robust_program, robust_rows, robust_vertex_count)
from .search import Certifier, largest

#: relative tolerance of the certified factor's bisection
RTOL = 1e-3
#: the factor searched up to when the worst case found has no finite margin
R_MAX = 100.0
#: the moment functionals are tried while (vertex blocks) x rows^3 stays below this (the
#: interior-point cost of one solve grows like it: 64 blocks of 21 rows take ~4 s a solve; the
#: Wirtinger blocks of the pinned line of benchmarks/robust.py are 64 x 21^3 = 5.9 x 10^5)
AFFORDABLE_WORK = 6 * 10 ** 5
#: the largest (vertex blocks) x rows^3 of Jensen's functional that is solved at all; beyond
#: it `certify_robust` refuses before any solve, with the estimated cost (`growth`): at
#: SECONDS_PER_WORK one solve of 3 x 10^6 takes ~20 s and a bisection minutes; on a busy
#: machine several times that (benchmarks/robust_growth.py measures it)
MAX_WORK = 3 * 10 ** 6
#: the seconds of one interior-point solve per unit of (blocks) x rows^3 (64 blocks of 21
#: rows take ~4 s on 2 busy cores)
SECONDS_PER_WORK = 4 / (64 * 21 ** 3)
#: the solves of the bisection of a moment functional (it starts at the lower order's factor)
MORE_SOLVES = 8
#: the printed names of the functionals, by Legendre order
FUNCTIONAL_NAMES = {0: "Jensen", 1: "Wirtinger", 2: "Bessel-Legendre N=2"}
#: the printed name of the time-varying functional
VARYING_NAME = "Jensen + reciprocally convex"


@dataclass(frozen=True)
class RobustReport:
    """A robust certification.

    factor: the largest r certified (None: none), delays tau_k in [0, r c_k].
    box_certified: r >= 1, the file's whole box.
    bounds: per delayed term (label, certified upper bound [s]).
    certificate: the JSON certificate at the largest r (None without one).
    theorem: the kernel's theorem of it.
    worst: the worst case found (`WorstCase`, a margin; quantity ``"exact margin"`` for a
        two-delay box: the exact margin along the box's scaling), or None.
    vertices: the blocks proven by the certificate kept (2^m for Jensen; 2^m x 2^K for the
        moment functionals); seconds: the certification's wall time (the worst case's its own).
    refused: the reason nothing could be certified (one line), or None.
    growth: per functional (`Growth`), the vertex blocks and rows its proof costs.
    order: the Legendre order of the certificate kept (0 Jensen, 1 Wirtinger, 2), or None.
    tried: per functional tried (order, the largest factor proven or None, solves).
    varying: per delayed term (label, rate bound: None constant, a Fraction, "unbounded")
        when a delay is time-varying, else (): the worst case found is then over constant
        delays only, an upper bound of the time-varying margin.
    """

    name: str
    factor: Fraction | None
    box_certified: bool
    bounds: tuple
    certificate: dict | None
    theorem: dict | None
    worst: object
    vertices: int
    seconds: float
    refused: str | None = None
    solves: int = 0
    order: int | None = None
    tried: tuple = ()
    growth: tuple = ()
    varying: tuple = ()
    decoupled: str | None = None

    @property
    def ok(self) -> bool:
        return self.box_certified

    def functional_name(self, order) -> str:
        return VARYING_NAME if self.varying else FUNCTIONAL_NAMES[order]

    @property
    def certified_margin(self) -> float | None:
        """The certified robust bound of the largest delay [s]."""
        return max((h for _, h in self.bounds), default=None)

    @property
    def gap(self) -> float | None:
        """certified / worst found, or / exact for a two-delay box (1 is the best: no gap),
        None when either is missing."""
        w = None if self.worst is None else self.worst.value
        c = self.certified_margin
        if c is None or w is None:
            return None
        if math.isinf(c):
            return 1.0                  # every delay certified: nothing above it to find
        if not math.isfinite(w):
            return None                 # no finite worst case: certified up to the factor searched
        return c / w

    def to_text(self) -> str:
        lines = [f"Robust certificate: {self.name}"]
        if self.refused:
            lines.append(f"  not certified: {self.refused}")
        elif self.theorem:
            lines.append("  theorem: " + self.theorem["statement"])
        worst = "-" if self.worst is None else (
            "inf" if math.isinf(self.worst.value) else f"{self.worst.value:.6g} s")
        against = "exact" if getattr(self.worst, "quantity", None) == "exact margin" \
            else "worst found"
        cert = "-" if self.certified_margin is None else "every delay" if math.isinf(
            self.certified_margin) else f"{self.certified_margin:.6g} s"
        ratio = "-" if self.gap is None else f"{self.gap:.3f}"
        lines.append(f"  {'certified tau_max':>18} {against:>12} {'ratio':>6} "
                     f"{'vertices':>8} {'time':>7}")
        lines.append(f"  {cert:>18} {worst:>12} {ratio:>6} {self.vertices:>8} "
                     f"{self.seconds:>6.1f}s")
        lines.append("  the file's box: " + ("certified" if self.box_certified
                                             else "NOT certified"))
        if self.growth:
            lines.append("  vertex blocks: " + "; ".join(g.text() for g in self.growth))
        if self.decoupled:
            lines.append("  split: " + self.decoupled)
        if self.varying:
            lines.append("  time-varying delays: " + ", ".join(
                f"{lab} {_rate_text(rate)}" for lab, rate in self.varying))
            lines.append("  worst found: over CONSTANT delays (the exact analysis), an upper "
                         "bound of the time-varying margin; the ratio is not a "
                         "certified-vs-true gap")
        if self.tried:
            lines.append("  functionals: " + ", ".join(
                f"{self.functional_name(o)} r = " + ("-" if r is None else f"{float(r):.6g}")
                for o, r, _ in self.tried) + (
                f" (kept: {self.functional_name(self.order)})" if self.order is not None
                else ""))
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {"name": self.name, "box_certified": self.box_certified,
                "status": "certified" if self.box_certified else "not certified",
                "factor": None if self.factor is None else str(self.factor),
                "bounds": [{"label": lab, "max": None if math.isinf(h) else h}
                           for lab, h in self.bounds],
                "certified_margin": None if self.certified_margin is None or math.isinf(
                    self.certified_margin) else self.certified_margin, "gap": self.gap,
                "worst": None if self.worst is None else self.worst.to_json(),
                "vertices": self.vertices, "seconds": self.seconds, "solves": self.solves,
                "refused": self.refused,
                "functional": None if self.order is None else self.functional_name(self.order),
                "order": self.order,
                "time_varying": [{"label": lab, "rate": None if rate is None else str(rate)}
                                 for lab, rate in self.varying],
                "worst_over": "constant delays (an upper bound of the time-varying margin)"
                if self.varying else "the box",
                "tried": [{"functional": self.functional_name(o), "order": o,
                           "factor": None if r is None else str(r), "solves": n}
                          for o, r, n in self.tried],
                "growth": [g.to_json() for g in self.growth],
                "decoupled": self.decoupled,
                "theorem": None if self.theorem is None else self.theorem["statement"]}


@dataclass(frozen=True)
class Growth:
    """What one functional's proof costs: 2^m parameter corners (m the uncertain matrix
    parameters) times 2^K' delay ends (K' the delays with a moment: order >= 1), each a
    block of ``rows`` rows; the interior-point work grows like blocks x rows^3."""

    order: int
    m: int
    delay_ends: int
    blocks: int
    rows: int
    #: the functional's name (`FUNCTIONAL_NAMES`, `VARYING_NAME`)
    name: str = ""

    @property
    def work(self) -> int:
        return self.blocks * self.rows ** 3

    @property
    def seconds(self) -> float:
        """The estimated seconds of one solve (`SECONDS_PER_WORK`)."""
        return self.work * SECONDS_PER_WORK

    def text(self) -> str:
        count = f"2^{self.m}" + (f" x 2^{self.delay_ends}" if self.delay_ends else "")
        cost = "<1 s" if self.seconds < 1 else f"~{self.seconds:.2g} s"
        return (f"{self.name} {count} = {self.blocks} of {self.rows} rows "
                f"({cost} a solve)")

    def to_json(self) -> dict:
        return {"functional": self.name, "order": self.order,
                "parameters": self.m, "delay_ends": self.delay_ends, "blocks": self.blocks,
                "rows": self.rows, "work": self.work, "seconds_per_solve": self.seconds}


def growth(system: RobustSystem) -> tuple[Growth, ...]:
    """Per functional (Jensen, Wirtinger, N = 2; the time-varying one alone when a delay
    varies), the blocks and rows of its proof."""
    out = []
    if system.rates:                      # time-varying: the one functional
        return (Growth(0, len(system.names), 0, robust_vertex_count(system, 0),
                       robust_rows(system, 0), VARYING_NAME),)
    for order in range(ROBUST_MAX_ORDER + 1):
        blocks = robust_vertex_count(system, order)
        ends = 0 if not order else sum(1 for c in system.c if c > 0)
        out.append(Growth(order, len(system.names), ends, blocks, robust_rows(system, order),
                          FUNCTIONAL_NAMES[order]))
    return tuple(out)


def _rate_text(rate) -> str:
    return "constant" if rate is None else "any rate" if rate == "unbounded" else \
        f"|rate| <= {float(rate):.6g}"


def _certificate(system: RobustSystem, r: Fraction, values: dict, name: str,
                 order: int = 0) -> dict:
    def rows(M):
        return [[str(v) for v in row] for row in M]
    head = {"functional": "bessel-legendre-vertices", "order": order} if order else {}
    delays = [{"label": lab, "bound": str(c)} for lab, c in zip(system.labels, system.c)]
    if system.rates:
        head = {"functional": "jensen-rcc-vertices"}
        for item, rate in zip(delays, system.rates):
            item["rate"] = None if rate is None else str(rate)
    return {
        "format": robust_format, "name": name, **head,
        "box": [{"name": nm, "lo": str(a), "hi": str(b)}
                for nm, a, b in zip(system.names, system.lo, system.hi)],
        "delays": delays,
        "model": {"n": system.n,
                  "A": [{"monomial": list(m), "matrix": rows(C)} for m, C in system.A],
                  "B": [[{"monomial": list(m), "matrix": rows(C)} for m, C in b]
                        for b in system.B]},
        "factor": None if r is None else str(r),
        "decision": {k: np.asarray(v, dtype=float).tolist() for k, v in values.items()}}


def certify_robust(u, *, worst=None, solver: str = "auto", rtol: float = RTOL,
                   note=None) -> RobustReport:
    """The largest certified factor r of the file's delay bounds over its whole box, the
    certificate there (proven by the kernel before it is returned) and the comparison with
    ``worst`` (a `WorstCase` margin, or None). ``note``: called with one line, the vertex
    blocks' growth (`growth`), before any solve."""
    t0 = time.perf_counter()
    vertices = 2 ** len(u.uncertainty.matrix_parameters)
    if not u.symbolic.terms:
        return _refused(u, "the system has no delayed term", worst, vertices, t0)
    try:
        system = robust_system(u)
    except NotCertifiable as err:
        return _refused(u, str(err), worst, vertices, t0)
    costs = growth(system)
    nominal = u.at({})
    S = nominal.A + sum(t.B for t in nominal.terms)
    sv = np.linalg.svd(S, compute_uv=False)
    varying = tuple(zip(system.labels, system.rates))
    if sv.min() <= 1e-9 * max(1.0, sv.max()):
        if varying:
            return _refused(u, "a zero characteristic root for every delay (a consensus mode: "
                            "no agent pinned, or A + sum B_k singular) with time-varying "
                            "delays: the consensus functional proves constant delays only",
                            worst, vertices, t0, varying)
        cert, reason = _lasalle(u, system)
        if cert is None:
            return _refused(u, "a zero characteristic root for every delay (a consensus mode: "
                            "no agent pinned, or A + sum B_k singular) and " + reason,
                            worst, vertices, t0)
        checked = robust_check(cert)                 # the kernel's own reading and proof
        if not checked.verified:
            return _refused(u, "a consensus mode, and the kernel did not prove the explicit "
                            "certificate (" + ", ".join(checked.failed[:3]) + ")", worst,
                            vertices, t0)
        bounds = tuple((lab, math.inf) for lab in system.labels)
        return RobustReport(u.name, None, True, bounds, cert, checked.theorem, worst,
                            vertices, time.perf_counter() - t0, None, 0, growth=costs[:1])
    split = groups(system)
    split = split if len(split) > 1 else None
    parts = None if split is None else [restrict_robust(system, g) for g in split]
    if note is not None:
        note("vertex blocks: " + "; ".join(g.text() for g in costs) + (
            "" if split is None else "; " + _split_text(system, split, parts, costs)))
    first = costs[0] if split is None else max(
        (growth(part)[0] for part in parts), key=lambda g: g.work)
    if first.work > MAX_WORK:              # refused before any solve, with its cost
        return dataclasses.replace(_refused(u, (
            f"the box's vertex blocks, {first.text()}" + ("" if split is None else
                                                          " for the largest decoupled block")
            + f", are beyond the affordable work ({first.work:.3g} blocks x rows^3 > "
            f"MAX_WORK = {MAX_WORK:.0e}): fix or "
            "narrow some parameters"), worst, vertices, t0), growth=costs)
    c_max = max(system.c)
    if c_max == 0:
        return _refused(u, "every delay bound is 0", worst, vertices, t0)
    hi = R_MAX
    open_top = worst is not None and math.isfinite(worst.value)
    if open_top:
        hi = min(R_MAX, worst.value / float(c_max))     # nothing is certified beyond it
    hi = max(hi, 1e-6)
    if split is not None:
        return _certify_split(u, system, split, parts, costs, worst, hi, open_top, solver,
                              rtol, t0)
    best, tried, solves = _best(system, costs, hi, open_top, solver, rtol, u.name, varying)
    seconds = time.perf_counter() - t0
    if best is None:
        return RobustReport(u.name, None, False, (), None, None, worst, vertices, seconds,
                            "the vertex LMIs are infeasible or not proven at every factor "
                            "tried", solves, None, tuple(tried), costs, varying)
    order, r, cert, checked = best
    bounds = tuple((lab, float(r * c)) for lab, c in zip(system.labels, system.c))
    return RobustReport(u.name, r, r >= 1, bounds, cert, checked.theorem, worst,
                        robust_vertex_count(system, order), seconds, None, solves, order,
                        tuple(tried), costs, varying)


def _best(system, costs, hi, open_top, solver, rtol, name, varying):
    """(order, r, certificate, kernel result) of the best functional proven for ``system``
    (None), the functionals tried and the solves: each a bisection of the factor up to
    ``hi``, the moment ones from the lower order's factor up while affordable."""
    best, tried, solves = None, [], 0
    for order in range(ROBUST_MAX_ORDER + 1 if not varying else 1):
        if order and costs[order].work > AFFORDABLE_WORK:
            break
        if best is not None and best[1] >= hi * (1 - rtol):
            break                                       # at the worst case found already
        certifier = Certifier(system, robust_program, npoints=1, solver=solver,
                              params={"order": order})
        lo = None if best is None else float(best[1])
        found = largest(lambda r: certifier.attempt([Fraction(r)]), hi, lo=lo, rtol=rtol,
                        open_top=open_top, **({"max_solves": MORE_SOLVES} if order else {}))
        solves += certifier.solves
        r = found.points[0] if found is not None and found.verified else None
        if r is not None and (best is None or r > best[1]):
            cert = _certificate(system, r, found.values, name, order)
            checked = robust_check(cert)                 # the kernel's own reading and proof
            if checked.verified:
                best = (order, r, cert, checked)
            else:
                r = None
        tried.append((order, r, certifier.solves))
    return best, tried, solves


def groups(system: RobustSystem) -> tuple:
    """The connected components of the states' coupling graph: the union of the non-zero
    patterns of every monomial matrix of A and of every B_k (each group sorted)."""
    from scipy.sparse.csgraph import connected_components
    pattern = np.zeros((system.n, system.n), dtype=bool)
    for b in (system.A,) + tuple(system.B):
        for _, C in b:
            pattern |= np.asarray(C != 0)
    _, label = connected_components(pattern, directed=False)
    out: dict = {}
    for i, c in enumerate(label):
        out.setdefault(int(c), []).append(i)
    return tuple(tuple(g) for g in sorted(out.values()))


def _certify_split(u, system, split, restricted, costs, worst, hi, open_top, solver, rtol,
                   t0):
    """The decoupled certificate (`delaystab.kernel.robust_decoupled`): each group's
    restricted system certified by `_best` (identical restrictions solved once), the factor
    the least of theirs."""
    varying = tuple(zip(system.labels, system.rates))
    solved: dict = {}
    parts, solves = [], 0
    for g, part in zip(split, restricted):
        key = _key(part)
        if key not in solved:
            solved[key] = _best(part, growth(part), hi, open_top, solver, rtol,
                                f"{u.name} (states {list(g)})", varying)
            solves += solved[key][2]
        parts.append(solved[key][0])
    # the functionals tried: the limiting block's (unproven first, then the least factor)
    tried = tuple(min(solved.values(), key=lambda s: (s[0] is not None,
                                                      s[0][1] if s[0] else 0))[1])
    seconds = time.perf_counter() - t0
    blocks = _split_text(system, split, restricted, costs)
    if any(p is None for p in parts):
        return RobustReport(u.name, None, False, (), None, None, worst, 0, seconds,
                            "the vertex LMIs of a decoupled block are infeasible or not "
                            "proven at every factor tried", solves, None, tuple(tried), costs,
                            varying, blocks)
    r = min(p[1] for p in parts)
    cert = _certificate(system, r, {}, u.name)
    del cert["decision"]
    cert.update(functional="decoupled", groups=[list(g) for g in split],
                parts=[p[2] for p in parts])
    checked = robust_check(cert)                     # the kernel's own reading and proof
    if not checked.verified:
        return RobustReport(u.name, None, False, (), None, None, worst, 0, seconds,
                            "the kernel did not prove the decoupled certificate (" + ", ".join(
                                checked.failed[:3]) + ")", solves, None, tuple(tried), costs,
                            varying, blocks)
    bounds = tuple((lab, float(r * c)) for lab, c in zip(system.labels, system.c))
    limiting = min(parts, key=lambda p: p[1])[0]       # the limiting block's functional
    return RobustReport(u.name, r, r >= 1, bounds, cert, checked.theorem, worst,
                        checked.theorem["vertices"], seconds, None, solves,
                        limiting, tuple(tried), costs, varying, blocks)


def _key(part: RobustSystem) -> str:
    """The exact model of a restricted system as text (equal text: the same system)."""
    return repr((part.n, [(m, C.tolist()) for m, C in part.A],
                 [[(m, C.tolist()) for m, C in b] for b in part.B]))


def _split_text(system, split, parts, costs) -> str:
    """How the decoupling divides the work: the blocks, and the first functional's (Jensen's,
    or the time-varying one's) blocks x rows^3 of the distinct restricted systems against
    the whole system's."""
    sizes = sorted({len(g) for g in split})
    distinct = {_key(p): growth(p)[0].work for p in parts}
    work = sum(distinct.values())
    return (f"{len(split)} decoupled blocks of " + "/".join(map(str, sizes)) + " states "
            f"({len(distinct)} distinct, each solved once; the functionals listed are the limiting "
            f"block's): {costs[0].name} 2^{len(system.names)} vertex "
            f"blocks each; work {work:.3g} blocks x rows^3 against {costs[0].work:.3g} for "
            "the whole system")


def _lasalle(u, system: RobustSystem):
    """(the ``measurement-lasalle`` certificate, None) for a cross-coupled network whose
    only matrix parameters are measurement gain errors, or (None, why not): the explicit
    certificate of the nominal system, D_k the block row sums of B_k0 (each agent's degree
    in the links of delay k), in the coordinates y = Delta x (`delaystab.kernel.robust`)."""
    spec = u.symbolic.spec
    params = u.uncertainty.matrix_parameters
    if getattr(spec, "scheme", None) != "cross-coupled" or \
            any(p.kind != "measurement" for p in params):
        return None, ("the robust consensus certificate covers measurement gain errors on a "
                      "cross-coupled network only (pin an agent for the vertex functional)")
    n = spec.dof
    masks = [[spec.index(p.name[len("delta["):-1]) * n + k for k in range(n)] for p in params]
    Ds = []
    for b in system.B:
        B0 = dict(b).get((), np.full((system.n, system.n), Fraction(0), dtype=object))
        D = np.full(B0.shape, Fraction(0), dtype=object)
        for i in range(system.n // n):
            rows = slice(i * n, (i + 1) * n)
            D[rows, rows] = sum((B0[rows, j * n:(j + 1) * n] for j in range(system.n // n)),
                                np.full((n, n), Fraction(0), dtype=object))
        Ds.append(D)
    cert = _certificate(system, None, {}, u.name)
    del cert["factor"]
    cert["functional"] = "measurement-lasalle"
    cert["decision"] = {"masks": masks, "D": [[[str(v) for v in row] for row in D]
                                              for D in Ds]}
    return cert, None


def _refused(u, reason, worst, vertices, t0, varying=()) -> RobustReport:
    return RobustReport(u.name, None, False, (), None, None, worst, vertices,
                        time.perf_counter() - t0, reason, varying=varying)


def certify_file(spec, *, solver: str = "auto", values=None, note=None,
                 **others) -> RobustReport:
    """``delaystab certify --robust``: the uncertain error DDE of ``spec`` (a file stating
    uncertainty, after ``values``, the ``--set`` parameters; `SpecError` otherwise), the
    worst case found (its delay margin) and the robust certificate beside it. ``others``:
    the options of another claim (method, order, kinds, rate, decay, l2, sparsity), each
    refused when given (`SpecError` keyed by its option): a robust certificate is one
    functional over the box. ``note``: as for `certify_robust`."""
    from ..errors import SpecError
    flags = {"method": "--method", "order": "--order", "kinds": "--kind", "rate": "--rate",
             "decay": "--decay", "l2": "--l2", "sparsity": "--sparsity"}
    for name, value in others.items():
        if name in flags and value is not None and value != "file":
            raise SpecError("a robust certificate is one functional over the box (Jensen, "
                            "Wirtinger or Bessel-Legendre N=2, one block per delay, the "
                            "best proven kept; Jensen + reciprocally convex for time-varying "
                            "delay ranges, their rates from the file): no other claim or "
                            "criterion", key=flags[name])
    if values:
        from ..spec.network_file import with_values
        spec = with_values(spec, values)
    from ..exact_analysis.worst_case import comparison_margin
    from ..symbolic.uncertain import derive_uncertain
    u = derive_uncertain(spec)
    return certify_robust(u, worst=comparison_margin(u), solver=solver, note=note)


def write_certificate(report: RobustReport, path) -> bool:
    """Write the report's certificate (JSON) to ``path``; False, writing nothing, when there
    is none (no file claims what was not proven)."""
    from ..jsonio import dumps
    if report.certificate is None:
        return False
    with open(path, "w", encoding="utf-8") as out:
        out.write(dumps(report.certificate) + "\n")
    return True
