"""The robust claim: one Lyapunov–Krasovskii functional for every point of a box of
parameters and every combination of independent constant delays, proven at the box's
vertices.

The system. x' = A(theta) x + sum_k B_k(theta) x(t - tau_k), theta in the box
prod_i [lo_i, hi_i], the tau_k constant and independent, each in [0, r c_k] (r > 0 the
factor, c_k >= 0 the delay bounds). The certificate states A and the B_k as sums of
monomials, M(theta) = sum_m M_m prod_{i in m} theta_i, each monomial a set of distinct
parameters: so every entry is affine in each theta_i when the others are fixed
(multi-affine). The kernel reads this model, enumerates the 2^m vertices of the box itself
(so they are the box's) and evaluates the model there exactly.

The functional (Jensen, one integral block per delay; Fridman, Introduction to Time-Delay
Systems, 2014, section 3.6, in the form with independent delays):

    V = x^T P x + sum_k int_{t - tau_k}^t x^T S_k x ds
        + sum_k h_k int_{-h_k}^0 int_{t + s}^t x'^T R_k x' du ds,      h_k = r c_k.

With xi = [x; x(t - tau_1); ...; x(t - tau_K)], x' = F xi, F = [A, B_1, ..., B_K], and
Jensen's inequality h_k int_{t-h_k}^t x'^T R_k x' >= (h_k / tau_k) |x - x(t - tau_k)|^2_{R_k}
>= |x - x(t - tau_k)|^2_{R_k} for 0 < tau_k <= h_k (for tau_k = 0 both sides vanish):

    V' <= xi^T [He(E_0^T P F) + sum_k (E_0^T S_k E_0 - E_k^T S_k E_k)
                - sum_k (E_0 - E_k)^T R_k (E_0 - E_k) + F^T H F] xi,     H = sum_k h_k^2 R_k.

By a Schur complement (H > 0) the bracket is < 0 iff, with z = [xi; w], G_F z = F xi,
G_W z = w,

    Phi = He(G_0^T P G_F) + sum_k (G_0^T S_k G_0 - G_k^T S_k G_k)
          - sum_k (G_0 - G_k)^T R_k (G_0 - G_k) + sum_k h_k^2 (He(G_W^T R_k G_F) - G_W^T R_k G_W)
        < 0,

which is affine in F for fixed decision matrices. With P, S_k, R_k > 0, V >= x^T P x and
V' <= -eps |x|^2, so the system is asymptotically stable (the Lyapunov–Krasovskii theorem,
Gu, Kharitonov & Chen 2003) for every such choice of delays. Phi(theta) is multi-affine in
theta, so lambda_max(Phi(theta)) is convex in each theta_i alone and its maximum over the
box is at a vertex: Phi < 0 at the 2^m vertices gives Phi < 0 on the whole box.

The moment functionals (``"functional": "bessel-legendre-vertices"``, ``"order": N``,
N = 1 Wirtinger, N = 2; Seuret & Gouaisbaut, Automatica 49(9), 2013 and Systems & Control
Letters 81, 2015, here for independent unknown constant delays). For each delay k, L_j the
Legendre polynomials shifted to the window [t - tau_k, t] (L_j(t) = 1, L_j(t - tau_k) =
(-1)^j), Omega_{k,j} = int_{t-tau_k}^t L_j x (j < N), z = [x; Omega_{k,j}]:

    V = z^T P z + sum_k int_{t-tau_k}^t x^T S_k x + sum_k tau_k int_{-tau_k}^0 int_{t+s}^t x'^T R_k x',

every term at the true (constant, unknown) delays tau_k (a delay with c_k = 0 keeps N_k = 0:
no moment). With xi = [x; x(t - tau_k); Omega_{k,j}/tau_k], Gamma_{k,j} xi = int L_j x' =
x - (-1)^j x(t - tau_k) - sum_{i<j} (2i+1)(1 - (-1)^{i+j}) Omega_{k,i}/tau_k (= d/dt
Omega_{k,j}), z = (G_0 + sum_k tau_k G_{1,k}) xi, z' = H xi = [F xi; Gamma_{k,j} xi], the
Bessel-Legendre inequality tau_k int_{t-tau_k}^t x'^T R_k x' >= sum_{j<=N} (2j+1)
|Gamma_{k,j} xi|^2_{R_k}, and tau_k^2 |F xi|^2_{R_k} = max_{w_k} (2 tau_k w_k^T R_k F xi -
w_k^T R_k w_k) (one Schur block w_k per delay, G_{W,k} z = w_k):

    Phi(theta, tau) = He((G_0 + sum_k tau_k G_{1,k})^T P H) + sum_k (G_0^T S_k G_0 - G_k^T S_k G_k)
          - sum_k sum_{j<=N} (2j+1) Gamma_{k,j}^T R_k Gamma_{k,j}
          + sum_k (tau_k He(G_{W,k}^T R_k G_F) - G_{W,k}^T R_k G_{W,k}) < 0.

Phi is affine in each tau_k and multi-affine in theta (F is; there is no product of two
tau's), so its maximum eigenvalue over the box x prod_k [0, h_k] is at a vertex: the kernel
proves the 2^m x 2^K' blocks with every tau_k in {0, h_k} (K' the delays with c_k > 0). At
tau_k = 0 the xi with x(t - tau_k) = x, Omega_{k,0}/tau_k = x, Omega_{k,j>0}/tau_k = 0 (the
window's limit) and w_k = 0 zeroes every k term, so the same block proves the system with
B_k merged into A. Positivity: V >= z^T [P + sum_k (1/tau_k) diag((2j+1) S_k)] z
(Bessel) >= z^T [P + sum_k (1/h_k) diag((2j+1) S_k)] z, the "positivity" block at the
factor r (S_k > 0). P, S_k, R_k fixed for the whole box, V' <= -eps |x|^2 at every point of
it. With P's moment rows zero the blocks at the delays' ends h_k are Jensen's, and those at
tau_k = 0 weaker: never weaker than Jensen, up to strictness.

Time-varying delays (``"functional": "jensen-rcc-vertices"``): each entry of ``delays``
states its ``rate``: null (a constant delay), a rational mu_k >= 0 (tau_k(t) in [0, r c_k],
tau_k' <= mu_k) or "unbounded"; the functional, its theorem and its proof are
`delaystab.kernel.robust_varying`'s (one block per delay, Jensen and the reciprocally convex
combination, independent of tau_k(t), so the 2^m vertices of the box alone). This module
reads the rates and states the theorem.

Size: about 630 lines, a third of them this docstring: four functionals of one claim
(Jensen, the moment functionals of order 1..2, the consensus one, and the reader and theorem
of the time-varying one), the strict reader of its certificate (box, monomial model, delays,
order, decision) and the theorem; split further it would separate a claim's reader from the
functionals it reads.

Decoupled systems (``"functional": "decoupled"``): when the states split into groups that
no monomial matrix couples, the claim is the direct sum of one ordinary certificate per
group; the theorem, its proof and the checks are `delaystab.kernel.robust_decoupled`'s.

`program` builds these blocks (one "vertex j" block per vertex, and P, S_k, R_k > 0) in an
arithmetic backend, for the solver (floats) and the proof (balls); `check` reads a robust
certificate strictly, proves every block and states the theorem.

The second functional (``"functional": "measurement-lasalle"``): measurement gain errors on
a network with a consensus mode. When every matrix is M(theta) = M_0 Delta(theta),
Delta = I + sum_i theta_i E_i with E_i disjoint diagonal 0/1 masks (agent i's states: its
positions read as (1 + delta_i) q_i) and every lo_i > -1 (Delta > 0), the kernel checks that
form exactly on the stated monomials (the constant one M_0, one monomial theta_i with
coefficient M_0 E_i, no other) and proves the nominal explicit certificate of
`delaystab.kernel.consensus` for (A_0, B_k0, D_k). Then for each theta in the box, y =
Delta x gives y' = Delta (A_0 y + sum_k B_k0 y(t - tau_k)) (Delta constant), and the
parameter-dependent functional V = y^T Delta^-1 y + sum_k int_{t-tau_k}^t y^T D_k y has
V' = xi^T M_0 xi <= 0 with M_0 the nominal matrix of `consensus` (y^T Delta^-1 Delta = y^T):
the checks (a)-(c) there, read in y, give by the Krasovskii–LaSalle principle that every
solution converges to ker(A_0 + sum B_k0) in y, i.e. to the consensus subspace
ker(A(theta) + sum B_k(theta)) in x, for every set of constant delays tau_k >= 0 and every
theta in the box (asymptotically stable when that subspace is {0}).
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from . import robust_decoupled as decoupled
from . import robust_varying as varying
from .consensus import check as consensus_checks
from .model import FormatError, matrix, rational
from .program import Block, Program, Term, Var, check_blocks, evaluate_blocks, proof_ops

#: the format a robust certificate states
FORMAT = "delaystab-robust-certificate/1"
#: most uncertain parameters of a claim (2^m vertices, one block each)
MAX_PARAMETERS = 16
#: most states, delays and monomials a claim may state
MAX_STATES, MAX_DELAYS, MAX_MONOMIALS = 400, 64, 4096
#: most rows of one block ((K + 2) n) and of vertices x rows^3 (the proof's work, bounded
#: before any is done: a stranger's certificate is proven in seconds or refused)
MAX_ROWS, MAX_WORK = 1200, 2 * 10 ** 9
#: the highest Legendre order of the moment functional (1 Wirtinger, 2 Bessel-Legendre)
MAX_ORDER = 2
_NAME = re.compile(r"[^\x00-\x1f]{1,200}")


@dataclass(frozen=True)
class RobustSystem:
    """The exact model of a robust claim.

    names, lo, hi: the box's parameters and their intervals (lo < hi, exact).
    A, B: the monomial forms, lists of (monomial: tuple of names, matrix: Fraction array);
        B one list per delayed term.
    c: per delayed term its bound c_k >= 0 (the delays tau_k in [0, r c_k]).
    labels: per delayed term its printed name.
    rates: empty for constant delays; for the time-varying functional
        (`delaystab.kernel.robust_varying`) per delayed term its rate bound: None (constant),
        a Fraction mu_k >= 0 (tau_k' <= mu_k) or ``"unbounded"``.
    """

    n: int
    names: tuple[str, ...]
    lo: tuple[Fraction, ...]
    hi: tuple[Fraction, ...]
    A: tuple
    B: tuple
    c: tuple[Fraction, ...]
    labels: tuple[str, ...]
    rates: tuple = ()

    def at(self, point: dict):
        """(A, [B_k]) at ``point`` (name -> Fraction), exactly."""
        def value(monomials):
            M = np.full((self.n, self.n), Fraction(0), dtype=object)
            for mono, C in monomials:
                factor = Fraction(1)
                for name in mono:
                    factor *= point[name]
                if factor:
                    M = M + C * factor
            return M
        return value(self.A), [value(b) for b in self.B]

    def vertices(self):
        """The 2^m corners of the box, name -> Fraction, lexicographic (lo before hi)."""
        for corner in itertools.product(*zip(self.lo, self.hi)):
            yield dict(zip(self.names, corner))


def orders(system: RobustSystem, order: int) -> list[int]:
    """Per delayed term its Legendre order N_k: ``order``, or 0 for a delay bound c_k = 0
    (that delay is always 0: no moment of an empty window); 0 for the time-varying one."""
    if system.rates:
        return [0] * len(system.c)
    return [order if c > 0 else 0 for c in system.c]


def vertex_count(system: RobustSystem, order: int = 0) -> int:
    """The blocks proven: 2^m parameter corners, times 2 delay ends per delay with a
    moment (order >= 1, c_k > 0)."""
    return 2 ** len(system.names) * 2 ** sum(1 for N in orders(system, order) if N)


def rows(system: RobustSystem, order: int = 0) -> int:
    """The rows of one vertex block: (K + 2) n for Jensen, (2 K + 1 + sum_k N_k) n for the
    moment functionals (one Schur block per delay)."""
    if system.rates:
        return varying.rows(system)
    K, nw = len(system.c), sum(orders(system, order))
    return ((K + 2) if not nw else (2 * K + 1 + nw)) * system.n


def program(system: RobustSystem, ops, order: int = 0) -> Program:
    """The blocks of the robust claim of Legendre order ``order`` (0 Jensen, 1 Wirtinger,
    2 Bessel-Legendre N = 2) in the backend ``ops`` at the factor r (the P terms of the
    moments carry r: tau_k = r c_k at a delay end; the Schur terms r^2: h_k^2 = r^2 c_k^2;
    the moments' positivity 1/r); module docstring."""
    if order not in range(MAX_ORDER + 1) or (order and system.rates):
        raise ValueError(f"the order must be in 0..{MAX_ORDER} (0 for time-varying delays)")
    if system.rates:
        return varying.program(system, ops)
    n, K = system.n, len(system.c)
    Ns = orders(system, order)
    nw = sum(Ns)
    nv = 1 if not nw else K                         # the Schur blocks: one, or one per delay
    m = K + 1 + nw + nv                             # x, x(t - tau_k), Omega_{k,j}/tau_k, w
    G = [ops.selector(i, m, n) for i in range(m)]
    G0 = G[0]
    GW = [G[K + 1 + nw + (k if nw else 0)] for k in range(K)]
    base = [K + 1 + sum(Ns[:k]) for k in range(K)]  # the block of Omega_{k,0}/tau_k

    def gamma(k, j):                                # int L_j x' on [t - tau_k, t]
        row = ops.add(G0, ops.scale(-((-1) ** j), G[k + 1]))
        for i in range(j):
            coef = (2 * i + 1) * (1 - (-1) ** (i + j))
            if coef:
                row = ops.add(row, ops.scale(-coef, G[base[k] + i]))
        return row

    mz = 1 + nw
    zero_row = ops.zeros(n, m * n)
    moments = [(k, j) for k in range(K) for j in range(Ns[k])]
    Gz0 = ops.blocks([[G0]] + [[zero_row] for _ in moments])
    Gz1 = [ops.blocks([[zero_row]] + [[ops.scale(system.c[k], G[base[k] + j]) if k == l
                                       else zero_row] for l, j in moments])
           for k in range(K)]                       # Omega_{k,j} = tau_k (Omega_{k,j}/tau_k)
    variables = [Var("P", mz * n)] + [Var(f"S{k}", n) for k in range(K)] + \
        [Var(f"R{k}", n) for k in range(K)]
    ends = list(itertools.product(*[(False, True) if N else (False,) for N in Ns]))
    blocks = []
    zero = ops.zeros(n, n)
    for j, point in enumerate(system.vertices()):
        A, Bs = system.at(point)
        GF = ops.blocks([[ops.mat(A)] + [ops.mat(B) for B in Bs] +
                         [zero for _ in range(nw + nv)]])
        H = ops.blocks([[GF]] + [[gamma(k, i)] for k, i in moments])
        common = [Term(0, Gz0, "P", H, sym=True)]
        for k in range(K):
            c2 = system.c[k] * system.c[k]
            common += [Term(0, G0, f"S{k}", G0), Term(0, ops.scale(-1, G[k + 1]), f"S{k}", G[k + 1])]
            if nw:                                  # tau_k^2 F^T R_k F: He(tau_k w_k R_k F) - w_k R_k w_k
                common.append(Term(0, ops.scale(-1, GW[k]), f"R{k}", GW[k]))
            else:                                   # h_k^2 F^T R_k F, one w for all k
                common += [Term(2, ops.scale(c2, GW[k]), f"R{k}", GF, sym=True),
                           Term(2, ops.scale(-c2, GW[k]), f"R{k}", GW[k])]
            for i in range(Ns[k] + 1):
                g = gamma(k, i)
                common.append(Term(0, ops.scale(-(2 * i + 1), g), f"R{k}", g))
        for at_end in ends:
            terms = common + [t for k in range(K) if at_end[k] for t in (
                Term(1, Gz1[k], "P", H, sym=True),
                Term(1, ops.scale(system.c[k], GW[k]), f"R{k}", GF, sym=True))]
            name = f"vertex {j}" if not moments else f"vertex {j}, delays at " + "".join(
                "h" if e else "0" for e, N in zip(at_end, Ns) if N)
            blocks.append(Block(name, m * n, tuple(terms), "neg", role="delay"))
    eye = ops.eye(n)
    if moments:
        eye_z = ops.eye(mz * n)
        pos = [Term(0, eye_z, "P", eye_z)]
        for idx, (k, i) in enumerate(moments):
            sel = ops.selector(1 + idx, mz, n)
            pos.append(Term(-1, ops.scale(Fraction(2 * i + 1) / system.c[k], sel), f"S{k}", sel))
        blocks.append(Block("positivity", mz * n, tuple(pos), "pos", role="upper"))
    for v in variables[0 if not moments else 1:]:
        blocks.append(Block(v.name, n, (Term(0, eye, v.name, eye),), "pos", role="static"))
    return Program("robust-jensen" if not order else f"robust-bessel-legendre-{order}",
                   tuple(variables), tuple(blocks), {"order": order})


@dataclass(frozen=True)
class RobustResult:
    """A robust certificate checked: ``verified`` when every block is proven; ``failed``
    the blocks that are not; ``theorem`` what it proves (``statement``, ``box``,
    ``delays``)."""

    verified: bool
    theorem: dict
    failed: tuple[str, ...]
    blocks: int

    @property
    def ok(self) -> bool:
        return self.verified


#: the functionals a robust certificate may state
FUNCTIONALS = ("jensen-vertices", "bessel-legendre-vertices", "measurement-lasalle",
               "jensen-rcc-vertices", decoupled.FUNCTIONAL)
#: the functional of time-varying delays (`delaystab.kernel.robust_varying`)
VARYING = "jensen-rcc-vertices"


def order_of(data) -> int:
    """The Legendre order a (well-formed) certificate states: 0 for ``jensen-vertices``
    (no ``order`` key), 1..`MAX_ORDER` for ``bessel-legendre-vertices`` (required)."""
    if data.get("functional") != "bessel-legendre-vertices":
        if "order" in data:
            raise FormatError("order: only the bessel-legendre-vertices functional states one")
        return 0
    order = data.get("order")
    if isinstance(order, bool) or not isinstance(order, int) or \
            not 1 <= order <= MAX_ORDER:
        raise FormatError(f"order: expected an integer in 1..{MAX_ORDER}")
    return order


def read(data) -> tuple[RobustSystem, Fraction, dict]:
    """(the system, the factor r, the decision matrices) of a robust certificate, read
    strictly (`FormatError` naming the JSON path on anything malformed). For the
    ``measurement-lasalle`` functional r is None and the decision holds ``masks`` (one list
    of state indices per parameter) and ``D`` (the exact matrices D_k)."""
    if not isinstance(data, dict):
        raise FormatError("robust certificate: expected an object")
    if data.get("functional", "jensen-vertices") not in FUNCTIONALS:
        raise FormatError("functional: expected one of " + ", ".join(FUNCTIONALS))
    if data.get("functional") == "measurement-lasalle":
        return _read_lasalle(data)
    if data.get("functional") == decoupled.FUNCTIONAL:     # the whole model, its groups
        system = _system(data)
        return system, rational(data.get("factor"), "factor"), {
            "groups": decoupled.read_groups(data.get("groups"), system.n)}
    allowed = {"format", "box", "delays", "model", "factor", "decision", "name", "functional",
               "order"}
    for key in data:
        if key not in allowed:
            raise FormatError(f"robust certificate: unknown key {str(key)[:60]!r}")
    order = order_of(data)
    system = _system(data, order)
    r = rational(data.get("factor"), "factor")
    if r <= 0:
        raise FormatError("factor: must be positive")
    n, B = system.n, system.B
    decision = data.get("decision")
    expected = ["P"] + [f"S{k}" for k in range(len(B))] + [f"R{k}" for k in range(len(B))]
    if system.rates:
        expected = varying.decision_names(system)
    _keys(decision, "decision", tuple(expected))
    values = {}
    sizes = {name: n for name in expected}
    sizes["P"] = (1 + sum(orders(system, order))) * n
    for name in expected:
        M, size = decision[name], sizes[name]
        if not isinstance(M, list) or len(M) != size or not all(
                isinstance(row, list) and len(row) == size and all(
                    isinstance(v, float) and np.isfinite(v) for v in row) for row in M):
            raise FormatError(f"decision.{name}: expected a {size}x{size} matrix of finite "
                              "floats")
        values[name] = np.array(M, dtype=float)
    return system, r, values


def _read_lasalle(data):
    allowed = {"format", "box", "delays", "model", "decision", "name", "functional"}
    for key in data:
        if key not in allowed:
            raise FormatError(f"robust certificate: unknown key {str(key)[:60]!r}")
    system = _system(data)
    n = system.n
    decision = data.get("decision")
    _keys(decision, "decision", ("masks", "D"))
    masks = _list(decision["masks"], "decision.masks", MAX_PARAMETERS)
    if len(masks) != len(system.names):
        raise FormatError("decision.masks: expected one list of states per box parameter")
    used: set = set()
    out = []
    for i, mask in enumerate(masks):
        where = f"decision.masks[{i}]"
        if not isinstance(mask, list) or not mask or not all(
                isinstance(j, int) and not isinstance(j, bool) and 0 <= j < n for j in mask):
            raise FormatError(f"{where}: expected a non-empty list of state indices")
        if len(set(mask)) != len(mask) or used & set(mask):
            raise FormatError(f"{where}: the masks must be disjoint")
        used |= set(mask)
        out.append(tuple(mask))
    Ds = _list(decision["D"], "decision.D", MAX_DELAYS)
    if len(Ds) != len(system.B):
        raise FormatError("decision.D: expected one matrix per delayed term")
    D = [matrix(M, f"decision.D[{k}]", (n, n)) for k, M in enumerate(Ds)]
    return system, None, {"masks": tuple(out), "D": D}


def _system(data, order: int = 0) -> RobustSystem:
    if data.get("format") != FORMAT:
        raise FormatError(f"format: expected {FORMAT!r}")
    box = _list(data.get("box"), "box", MAX_PARAMETERS)
    names, lo, hi = [], [], []
    for i, item in enumerate(box):
        where = f"box[{i}]"
        _keys(item, where, ("name", "lo", "hi"))
        name = item["name"]
        if not isinstance(name, str) or not _NAME.fullmatch(name) or name in names:
            raise FormatError(f"{where}.name: expected a new name (a non-empty string)")
        a, b = rational(item["lo"], where + ".lo"), rational(item["hi"], where + ".hi")
        if not a < b:
            raise FormatError(f"{where}: lo must be below hi")
        names.append(name)
        lo.append(a)
        hi.append(b)
    model = data.get("model")
    _keys(model, "model", ("n", "A", "B"))
    n = model["n"]
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_STATES:
        raise FormatError(f"model.n: expected a number of states in 1..{MAX_STATES}")
    Bs = _list(model["B"], "model.B", MAX_DELAYS)
    size = ((len(Bs) + 2) if not order else (len(Bs) * (2 + order) + 1)) * n
    whole = data.get("functional") == decoupled.FUNCTIONAL   # its parts bound the work
    tv = data.get("functional") == VARYING or whole and isinstance(data.get("delays"), list) \
        and bool(data["delays"]) and isinstance(data["delays"][0], dict) and \
        "rate" in data["delays"][0]
    if tv:
        size = (2 * len(Bs) + 2) * n
    count = 2 ** len(names) * (2 ** len(Bs) if order else 1)
    if not whole and size > MAX_ROWS or not whole and count * size ** 3 > MAX_WORK:
        raise FormatError(f"model: {count} vertices of {size} rows is more than the "
                          f"kernel proves (MAX_ROWS {MAX_ROWS}, MAX_WORK {MAX_WORK:.0e})")
    A = _monomials(model["A"], "model.A", n, names)
    B = tuple(_monomials(b, f"model.B[{k}]", n, names) for k, b in enumerate(Bs))
    delays = _list(data.get("delays"), "delays", MAX_DELAYS)
    if len(delays) != len(B) or not B:
        raise FormatError("delays: expected one entry per delayed term of model.B (at least "
                          "one)")
    c, labels, rates = [], [], []
    for k, item in enumerate(delays):
        _keys(item, f"delays[{k}]", ("label", "bound", "rate") if tv else ("label", "bound"))
        if tv:
            rates.append(_rate(item["rate"], f"delays[{k}].rate"))
        label = item["label"]
        if not isinstance(label, str) or not _NAME.fullmatch(label):
            raise FormatError(f"delays[{k}].label: expected a non-empty string")
        bound = rational(item["bound"], f"delays[{k}].bound")
        if bound < 0:
            raise FormatError(f"delays[{k}].bound: must be >= 0")
        c.append(bound)
        labels.append(label)
    return RobustSystem(n, tuple(names), tuple(lo), tuple(hi), A, B, tuple(c), tuple(labels),
                        tuple(rates))


def _rate(value, where):
    """A delay's rate bound: null (constant), "unbounded", or a rational mu >= 0."""
    if value is None or value == varying.UNBOUNDED:
        return value
    mu = rational(value, where)
    if mu < 0:
        raise FormatError(f"{where}: must be >= 0")
    return mu


def check(data) -> RobustResult:
    """Prove a robust certificate: every vertex block and P, S_k, R_k > 0, in balls (or
    rigorous float intervals for large blocks), and state the theorem; or, for the
    ``measurement-lasalle`` functional, the form M_0 Delta(theta) and the nominal explicit
    certificate, exactly (module docstring)."""
    if isinstance(data, dict) and data.get("functional") == decoupled.FUNCTIONAL:
        ok, claim, failed, blocks, _, _ = decoupled.check(
            data, _system, read, check,
            lambda s, r: theorem(s, r)["statement"].partition(": one Lyapunov")[0],
            lambda s, part: vertex_count(s, order_of(part)) * rows(s, order_of(part)) ** 3,
            MAX_WORK)
        return RobustResult(ok, claim, failed, blocks)
    system, r, values = read(data)
    if r is None:
        results = lasalle_checks(system, values["masks"], values["D"])
        failed = tuple(name for name, ok in results if not ok)
        return RobustResult(not failed, lasalle_theorem(system), failed, len(results))
    order = order_of(data)
    prog, ops = proof_ops(program, system, order=order)
    try:
        results = check_blocks(evaluate_blocks(prog, values, [r], ops), ops)
    except (ArithmeticError, ValueError) as err:
        results = [(f"the proof could not be evaluated ({err})", False)]
    failed = tuple(name for name, ok in results if not ok)
    return RobustResult(not failed, theorem(system, r, order), failed, len(results))


def theorem(system: RobustSystem, r: Fraction, order: int = 0) -> dict:
    """What a proven robust certificate states."""
    delays = [(label, r * c) for label, c in zip(system.labels, system.c)]
    box = [(name, lo, hi) for name, lo, hi in zip(system.names, system.lo, system.hi)]
    if system.rates:
        return _varying_theorem(system, r, delays, box)
    text = ("asymptotically stable for every constant " + ", ".join(
        f"{label} in [0, {_num(h)}] s" for label, h in delays) + " (independently)")
    if box:
        text += " and every " + ", ".join(f"{name} in [{_num(a)}, {_num(b)}]"
                                          for name, a, b in box)
    kind = {0: "Jensen", 1: "Wirtinger (Bessel-Legendre N = 1)"}.get(
        order, f"Bessel-Legendre N = {order}")
    count = vertex_count(system, order)
    where = f"the {count} vertices of the box" if count == 2 ** len(box) else (
        f"the {count} vertices of the box and of the delays' intervals")
    text += (f": one Lyapunov-Krasovskii functional ({kind}, one integral block per delay) "
             f"proven at {where}, A and B_k multi-affine in the parameters")
    return {"statement": text, "delays": [{"label": lab, "max": str(h)} for lab, h in delays],
            "box": [{"name": n, "lo": str(a), "hi": str(b)} for n, a, b in box],
            "vertices": count, "order": order}


def _varying_theorem(system: RobustSystem, r: Fraction, delays, box) -> dict:
    """What a proven ``jensen-rcc-vertices`` certificate states."""
    def one(label, h, rate):
        if rate is None:
            return f"constant {label} in [0, {_num(h)}] s"
        bound = "any rate" if rate == varying.UNBOUNDED else f"|{label}'(t)| <= {_num(rate)}"
        return f"{label}(t) in [0, {_num(h)}] s with {bound}"
    text = ("asymptotically stable for every " + ", ".join(
        one(label, h, rate) for (label, h), rate in zip(delays, system.rates))
        + " (independently, time-varying)")
    if box:
        text += " and every " + ", ".join(f"{name} in [{_num(a)}, {_num(b)}]"
                                          for name, a, b in box)
    count = vertex_count(system)
    text += (": one Lyapunov-Krasovskii functional (Jensen and the reciprocally convex "
             f"combination, one block per delay) proven at the {count} vertices of the box, "
             "A and B_k multi-affine in the parameters")
    return {"statement": text,
            "delays": [{"label": lab, "max": str(h),
                        "rate": None if rate is None else str(rate)}
                       for (lab, h), rate in zip(delays, system.rates)],
            "box": [{"name": n, "lo": str(a), "hi": str(b)} for n, a, b in box],
            "vertices": count, "order": 0, "time_varying": True}


def _num(q: Fraction) -> str:
    return str(q.numerator) if q.denominator == 1 else f"{float(q):.10g}" if \
        _decimal(q) else str(q)


def _decimal(q: Fraction) -> bool:
    d = q.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    return d == 1


def _keys(item, where, keys) -> None:
    if not isinstance(item, dict):
        raise FormatError(f"{where}: expected an object")
    for k in item:
        if k not in keys:
            raise FormatError(f"{where}: unknown key {str(k)[:60]!r}")
    for k in keys:
        if k not in item:
            raise FormatError(f"{where}.{k}: missing")


def _list(value, where, most) -> list:
    if not isinstance(value, list):
        raise FormatError(f"{where}: expected a list")
    if len(value) > most:
        raise FormatError(f"{where}: more than {most} entries")
    return value


def _monomials(value, where, n, names) -> tuple:
    """[(monomial, matrix)]: each monomial a list of distinct box names (multi-affine)."""
    items = _list(value, where, MAX_MONOMIALS)
    out, seen = [], set()
    for j, item in enumerate(items):
        at = f"{where}[{j}]"
        _keys(item, at, ("monomial", "matrix"))
        mono = item["monomial"]
        if not isinstance(mono, list) or not all(isinstance(x, str) and x in names
                                                 for x in mono):
            raise FormatError(f"{at}.monomial: expected a list of the box's names")
        if len(set(mono)) != len(mono):
            raise FormatError(f"{at}.monomial: a parameter repeated (the model must be "
                              "affine in each parameter)")
        key = frozenset(mono)
        if key in seen:
            raise FormatError(f"{at}.monomial: stated twice")
        seen.add(key)
        M = matrix(item["matrix"], at + ".matrix", (n, n))
        out.append((tuple(mono), M))
    return tuple(out)


def lasalle_checks(system: RobustSystem, masks, Ds) -> list[tuple[str, bool]]:
    """The exact checks of the ``measurement-lasalle`` functional: every lo_i > -1, every
    matrix exactly M_0 (I + sum_i theta_i E_i) on its monomials, and the nominal explicit
    certificate (`delaystab.kernel.consensus.check`) of (A_0, B_k0, D_k)."""
    n = system.n
    out = [("every 1 + theta_i > 0 on the box", all(lo > -1 for lo in system.lo))]

    def form(monomials) -> tuple[bool, np.ndarray]:
        terms = {m: C for m, C in monomials}
        zero = np.full((n, n), Fraction(0), dtype=object)
        M0 = terms.get((), zero)
        if any(len(m) > 1 for m in terms) or set(terms) - {()} - {(x,) for x in system.names}:
            return False, M0
        for name, mask in zip(system.names, masks):
            E = np.full((n, n), Fraction(0), dtype=object)
            for j in mask:
                E[j, j] = Fraction(1)
            if not np.array_equal(terms.get((name,), zero), M0.dot(E)):
                return False, M0
        return True, M0
    okA, A0 = form(system.A)
    forms = [form(b) for b in system.B]
    out.append(("A(theta) = A_0 Delta(theta) and B_k(theta) = B_k0 Delta(theta) exactly",
                okA and all(ok for ok, _ in forms)))
    out += consensus_checks(A0, [B0 for _, B0 in forms], Ds)
    return out


def lasalle_theorem(system: RobustSystem) -> dict:
    """What a proven ``measurement-lasalle`` certificate states."""
    box = [(name, lo, hi) for name, lo, hi in zip(system.names, system.lo, system.hi)]
    text = ("every solution converges to the consensus subspace ker(A + sum B_k) (asymptotic "
            "stability when it is {0}) for every set of constant delays " + ", ".join(
                system.labels) + " >= 0 (independently) and every " + ", ".join(
                f"{name} in [{_num(a)}, {_num(b)}]" for name, a, b in box)
            + ": the explicit Lyapunov-Krasovskii certificate of the nominal system in the "
            "coordinates y = Delta(theta) x, V = y^T Delta^-1 y + sum_k int y^T D_k y, and "
            "the Krasovskii-LaSalle invariance principle")
    return {"statement": text, "delays": [{"label": lab, "max": None} for lab in system.labels],
            "box": [{"name": n, "lo": str(a), "hi": str(b)} for n, a, b in box],
            "vertices": None}
