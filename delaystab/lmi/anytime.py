"""certify's anytime escalation: after the cheap default rows, the criteria they left out,
tried while the time budget lasts, each chosen by a cost model of this run's own solves.

The default table (`delaystab.lmi.default_table`) runs the criteria whose matrix
inequalities take seconds. Where that leaves the certified margin short of the exact one,
a heavier criterion often closes the gap: on a 48-state pinned path with full 3x3 weights
the default's agent-sparse Jensen row certifies 0.67 of the exact margin, Wirtinger with
the neighbour pattern 0.998. `escalate` tries such steps (the left-out criteria on the full
matrices, and for a network's full state the agent and neighbour patterns of
`delaystab.lmi.sparsity`), range claims only (the delay margin certificate), until

- the best range certificate reaches `TARGET` of the exact margin, or
- no remaining step's predicted cost fits in what is left of the budget.

**The cost model.** A solve's time grows with the number v of free coordinates of the
criterion's decision matrices (after a pattern's restriction; of the largest block when the
system is solved block by block) as c v^p: p = `DENSE_POWER` for full matrices (one dense
cone), `SPARSE_POWER` for a pattern (Clarabel's chordal decomposition splits its cones).
The constant c of each kind starts from a prior measured on this machine (`DENSE_PRIOR`,
`SPARSE_PRIOR`) and is replaced by the latest row of that kind this run solved (its seconds
per solve); a step's cost is its per-solve time times `SOLVES` (an escalated search to the
relative tolerance `RTOL`, its range cover included). The strongest step that fits is run
first (`Step.rank`: the agent pattern last, then the higher Bessel-Legendre order, then
full matrices before the neighbour pattern); a
weaker step of the same pattern is dropped once a stronger one certified (a higher order
certifies at least as much, `delaystab.lmi.hierarchy`).

Every step not run is named in one note with why and its predicted cost. The budget is
wall time from the start of `delaystab.lmi.table.certify` [s]; a step once started runs to
its end (a search cannot stop halfway with a certificate), so the wall time can exceed the
budget by one step's misprediction.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

#: certify's default time budget [s] (``--budget``): about a minute and a half
DEFAULT_BUDGET = 90.0
#: the escalation stops once a range certificate reaches this fraction of the exact margin
TARGET = 0.99
#: the escalated searches' relative tolerance (the default rows': 1e-6)
RTOL = 2e-3
#: the solves an escalated range search takes (point search to RTOL, then its cover)
SOLVES = 9
#: per-solve seconds = c v^p, v the free decision coordinates (module docstring)
DENSE_POWER, SPARSE_POWER = 3.0, 2.0
#: the priors of c [s per coordinate^p] until this run measured a solve of the kind: a
#: 48-row dense Jensen programme (900 coordinates) about 4 s per solve; the agent-sparse
#: Jensen programme of 48 states (288 coordinates) about 0.45 s (2 cores, 2026-12-25)
DENSE_PRIOR, SPARSE_PRIOR = 5.2e-9, 5.4e-6
#: the steps not run that the note names (the cheapest; the others are counted)
NAMED = 4
#: the candidates' patterns, strongest first (None: the full matrices)
PATTERNS = (None, "neighbour", "agent")
#: the criteria an escalation may try, weakest first ((method, order))
LADDER = (("jensen", None), ("wirtinger", None), ("bessel-legendre", 2), ("bessel-legendre", 3))


@dataclass(frozen=True)
class Step:
    """One escalation step: a criterion, its order and pattern (None: full matrices), the
    free coordinates of its decision matrices and its predicted cost [s]."""

    method: str
    order: int | None
    pattern: str | None
    coordinates: int
    seconds: float = math.nan

    @property
    def key(self) -> tuple:
        return (self.method, self.order, self.pattern)

    @property
    def label(self) -> str:
        from .result import row_label
        return row_label(self.method, self.order) + \
            ("" if self.pattern is None else f" ({self.pattern}-sparse)")

    @property
    def rank(self) -> tuple:
        """Strength: the agent pattern last (on a 48-state pinned path with full weights
        agent-sparse Bessel-Legendre N=3 certifies 0.676 of the exact margin), then the
        Bessel-Legendre order (neighbour-sparse Wirtinger 0.998, full or neighbour-sparse
        Jensen 0.90), then full matrices over the neighbour pattern."""
        from .hierarchy import order_of
        return (self.pattern != "agent", order_of(self.method, self.order),
                -PATTERNS.index(self.pattern))


def coordinates(system, method: str, order, pattern) -> int:
    """The free coordinates of (method, order)'s decision matrices on ``system`` restricted
    to ``pattern`` (an `AgentBlocks`, or None: of the largest block, as the block solve
    sees them)."""
    from .blocks import largest_block
    from .certificate import builder
    from .ops import FloatOps
    from .sparsity import free_coordinates, masks
    target = system if pattern is not None else largest_block(system)
    params = {} if order is None else {"order": order}
    program = builder(method)(target, FloatOps(), **params)
    mask = masks(program, pattern)[0]
    return int(sum(free_coordinates(v, mask[v.name]).sum() for v in program.variables))


class CostModel:
    """Per-solve seconds c v^p of each kind (dense, sparse), c from the priors until a row of
    the kind is observed."""

    def __init__(self):
        self.c = {"dense": DENSE_PRIOR, "sparse": SPARSE_PRIOR}

    @staticmethod
    def kind(pattern) -> str:
        return "dense" if pattern is None else "sparse"

    @staticmethod
    def power(kind: str) -> float:
        return DENSE_POWER if kind == "dense" else SPARSE_POWER

    def observe(self, pattern, coords: int, seconds: float, solves: int) -> None:
        if solves > 0 and coords > 0 and seconds > 0:
            kind = self.kind(pattern)
            self.c[kind] = seconds / solves / coords ** self.power(kind)

    def predict(self, pattern, coords: int) -> float:
        kind = self.kind(pattern)
        return self.c[kind] * coords ** self.power(kind) * SOLVES


def _pattern(name, source, system):
    """The `AgentBlocks` of ``name`` on ``source``'s network (None for None); None too when
    the pattern does not apply (no network, a reduced system)."""
    if name is None:
        return None
    from ..errors import SpecError
    from .sparsity import table_pattern
    try:
        return table_pattern(name, source, system, [("jensen", None)], ("range",), False, None)
    except SpecError:
        return False


def _dominated(method, order, pattern, ran) -> bool:
    """Whether a row already run certifies at least what (method, order, pattern) could: the
    same or a higher Bessel-Legendre order with the same or a weaker restriction."""
    from .hierarchy import order_of
    level, weak = order_of(method, order), PATTERNS.index(pattern)
    return any(m in dict(LADDER) and order_of(m, o) is not None and order_of(m, o) >= level
               and PATTERNS.index(p) <= weak for m, o, p in ran if p in PATTERNS)


def ratio(rows, home) -> float:
    """The best range certificate's end over the home window's (factors): 0 without one."""
    from .result import ClaimKind
    lo, hi = home
    best = 0.0
    for r in rows:
        c = r.certificate
        if c is not None and r.applies and r.claim is ClaimKind.RANGE and \
                float(c.factors[0]) <= lo:
            best = max(best, float(c.factors[1]) / hi)
    return best


def escalate(source, system, rows, exact, cap, solver, deadline: float, progress=None,
             proven=()):
    """(new rows, notes): the escalation steps run after ``rows`` (the module docstring),
    until `TARGET`, or ``deadline`` (a `time.perf_counter` value) leaves no step affordable.
    Only for a nominal window from 0 with a finite exact end (a finite delay margin), and
    not when ``proven`` (the crossing-set rows) or ``rows`` reach `TARGET` already (then
    nothing is escalated and the table's own notes name what it left out)."""
    from .claims import search_window
    from .result import home_window
    home = home_window(exact)
    if home is None or home[0] != 0 or home[1] is None or \
            max(ratio(proven, home), ratio(rows, home)) >= TARGET:
        return [], []
    model = CostModel()
    ran = set()
    for r in rows:                        # calibrate on this run's own solves
        ran.add((r.method, r.order, r.sparsity))
        if r.certificate is not None and r.solves and (r.method, r.order) in LADDER:
            pat = _pattern(r.sparsity, source, system)
            if pat is not False:
                model.observe(r.sparsity, coordinates(system, r.method, r.order, pat),
                              r.seconds, r.solves)
    steps, patterns = [], {}
    for name in PATTERNS:
        pat = _pattern(name, source, system)
        if pat is False:
            continue
        patterns[name] = pat
        for method, order in LADDER:
            if not _dominated(method, order, name, ran):
                steps.append(Step(method, order, name, coordinates(system, method, order, pat)))
    new, notes = [], []
    while steps:
        best = ratio(rows + new, home)
        if best >= TARGET:
            break
        left = deadline - time.perf_counter()
        priced = [Step(s.method, s.order, s.pattern, s.coordinates,
                       model.predict(s.pattern, s.coordinates)) for s in steps]
        fits = [s for s in priced if s.seconds <= left]
        if not fits:
            break
        step = max(fits, key=lambda s: (s.rank, -s.seconds))
        if progress is not None:
            progress(f"{step.label}: best {best:.2f} of exact, {left:.0f} s left", None)
        row = search_window(system, step.method, step.order, "range", exact, cap, solver, RTOL,
                            sparsity=patterns[step.pattern])
        new.append(row)
        model.observe(step.pattern, step.coordinates, row.seconds, row.solves)
        steps = [s for s in steps if s.key != step.key and not (
            s.pattern == step.pattern and s.rank < step.rank and row.certificate is not None)]
    best = ratio(rows + new, home)
    left = max(0.0, deadline - time.perf_counter())
    if steps:
        why = (f"the ratio target {TARGET:g} of the exact margin is reached" if best >= TARGET
               else f"{_seconds(left)} of the time budget left")
        ordered = sorted(steps, key=lambda s: model.predict(s.pattern, s.coordinates))
        costs = ", ".join(f"{s.label} ~{_seconds(model.predict(s.pattern, s.coordinates))}"
                          for s in ordered[:NAMED]) + \
            ("" if len(ordered) <= NAMED else f" and {len(ordered) - NAMED} costlier")
        notes.append(f"not run, {why} (each with its predicted range search): {costs}; run "
                     "one with --method M [--order N] [--sparsity P], or give a larger --budget")
    return new, notes


def _seconds(s: float) -> str:
    return f"{s:.0f} s" if s < 600 else f"{s / 60:.0f} min"
