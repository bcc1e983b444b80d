"""Whether a box of two constant delays lies in the exact stable region of the (tau1, tau2)
plane, and the exact robust margin along the box's scaling.

For x' = A x + B1 x(t - tau1) + B2 x(t - tau2) (retarded, real matrices) the number of
characteristic roots with Re s > 0 changes only where a root crosses the imaginary axis
(continuity of the roots in the delays, e.g. Michiels & Niculescu, "Stability and
Stabilization of Time-Delay Systems", SIAM 2007, Prop. 1.14): on the stability crossing
curves (`delaystab.exact_analysis.crossing_curves`, Gu, Niculescu & Chen 2005) for a root
j omega, omega > 0, and, for a consensus mode (a zero root for every delay), on the line
where that zero root is double (`CrossingCurves.zero_root_line`, a real root through 0). So
a closed box [lo1, hi1] x [lo2, hi2] (connected) is stable at every point iff it is stable at
one point (its centre: the rightmost root by `delaystab.exact_analysis.spectrum`) and no
curve and no zero-root line meets it. The margin along the box's scaling is

    r* = sup {r : [0, r hi1] x [0, r hi2] stable} = min over the curves in the quadrant of
         phi(tau) = max(tau1 / hi1, tau2 / hi2)

(0 when unstable at tau = 0): the box of delays a robust certificate's factor r claims
(`delaystab.lmi.robust`: tau_k in [0, r c_k]), so r_certified <= r* always.

Accuracy. The curves are Newton-polished points joined by chords. The minimum over the curves
of phi, and of the box's scaled distance psi(tau) = max_k max(lo_k - tau_k, tau_k - hi_k) /
hi_k (psi <= 0 inside the box), is found by branch and bound over the chords: a chord PQ
bounds f on its arc below by min(f(P), f(Q)) - L dev, L = 1 / min(hi_k) the Lipschitz
constant of phi and psi, dev the arc's deviation from the chord: 3/4 of the chord's length on
the continuation's own samples (its tangent turns by less than 26 degrees a step), and on a
refined chord twice the deviation measured on its parent (the offsets of the new points from
the parent chord) over SUBDIVIDE^2, plus 1e-4 of its length (a smooth arc's deviation falls
with the square of the length). Chords whose bound may be lower than the best point by more
than `TOL` are split into `SUBDIVIDE` pieces, each new point polished by Newton's method on
the chord's normal line. `TOL` = 1e-6 of the box's upper ends: far above the polished points'
accuracy (residual 1e-9 relative, positions ~1e-9 of the box on well-conditioned curves),
cheap to reach (a few subdivisions of the 1 %-of-the-window continuation steps). A curve
that passes within TOL of the box (psi in (-POINT_TOL, TOL]) leaves the box "undecided":
that close, the box touches the region's boundary and no sampled answer is trustworthy. The
margin r* is reported with its achieved bound (`factor_tolerance`).

Not decided either: a block whose zero root has multiplicity 2 or more for every delay (its
double-root set is not a line), a root on the axis of multiplicity two
(`AnalysisError` of the curves), continuation ends left unfinished, or the spectrum at a box
corner contradicting the curves (a loop smaller than the seed grid missed). Systems that
split into blocks (`delaystab.model.decomposition`, a network's copies per coordinate) are
decided block by block: the region is the intersection of the blocks' regions.

Units: delays in s, frequencies in rad/s; phi, psi and the tolerances in units of the box's
upper ends (dimensionless).

Size: about 500 lines, one decision: the branch and bound over the curves' chords exists only
for it (its two functions, phi and psi, are the box's), beside the result and the file entry.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError, SpecError
from ..model.dde import LinearDDE
from ..model.decomposition import decompose
from ..status import ExactStatus
from .blocks import block_systems
from .crossing_curves import CurveSegment, crossing_curves
from .spectrum import ABSCISSA_TOL, rightmost_roots

#: decision tolerance, in units of the box's upper ends (module docstring)
TOL = 1e-6
#: a polished curve point this far inside the box (same units) is inside
POINT_TOL = 1e-9
#: pieces a refined chord is split into
SUBDIVIDE = 8
#: the deviation of an unrefined chord's arc, in chord lengths
ARC = 0.75
#: most Newton polishes per minimisation (beyond, the bound reached is reported)
MAX_POLISH = 3000
#: default window of the margin: the box scaled by up to this factor of 10 s / largest end
WINDOW_SECONDS = 10.0


@dataclass(frozen=True)
class DelayRegion:
    """The exact decision of a two-delay box.

    verdict: ``"stable"`` (every point of the closed box asymptotically stable, a consensus
        mode's zero root excluded), ``"unstable"`` (a point of the box is not: a root on the
        imaginary axis or in the right half-plane there) or ``"undecided"`` (``reason``).
    box: ((lo1, hi1), (lo2, hi2)) [s]; labels: the two delays' names.
    entry: where a curve meets the box, {"tau": [tau1, tau2] [s], "omega": rad/s (0 for the
        zero-root line)}, or None; at the centre: the spectral abscissa there [1/s].
    distance: the least psi over the curves (scaled distance to the box, < 0 inside).
    factor: r*, the largest r with [0, r hi1] x [0, r hi2] stable (inf: no crossing within
        the window, ``window`` x the box); factor_tolerance: its bound; factor_point: where
        the region's boundary is touched at r* (as ``entry``), or None.
    """

    name: str
    box: tuple
    labels: tuple
    verdict: str
    entry: dict | None
    at_centre: float
    distance: float
    factor: float
    factor_tolerance: float
    factor_point: dict | None
    window: float
    blocks: int
    polishes: int
    seconds: float
    reason: str | None = None

    @property
    def status(self) -> ExactStatus:
        return ExactStatus.of(self.verdict == "stable")

    @property
    def ok(self) -> bool:
        return self.status.ok

    @property
    def margin_known(self) -> bool:
        """r* is known to `TOL` (every block traced, the bound reached)."""
        return self.factor_tolerance <= 10 * TOL * max(1.0, self.factor) \
            if math.isfinite(self.factor) else self.factor_tolerance == 0

    @property
    def margin(self) -> float:
        """r* times the largest upper end [s]: the largest delay of the first unstable
        scaled box (comparable with a robust certificate's bound of the largest delay)."""
        return self.factor * max(hi for _, hi in self.box)

    def to_text(self) -> str:
        (a1, b1), (a2, b2) = self.box
        n1, n2 = self.labels
        head = (f"Exact two-delay region: {n1} in [{a1:g}, {b1:g}] s x {n2} in "
                f"[{a2:g}, {b2:g}] s: {self.verdict.upper()}")
        lines = [head]
        if self.reason:
            lines.append(f"  {self.reason}")
        if self.entry is not None:
            t = self.entry["tau"]
            lines.append(f"  a root on the imaginary axis (omega = {self.entry['omega']:.6g} "
                         f"rad/s) at {n1} = {t[0]:.6g} s, {n2} = {t[1]:.6g} s")
        if math.isinf(self.factor):
            lines.append(f"  exact scaled margin: none up to r = {self.window:g} "
                         f"(tau_k in [0, r x hi_k])")
        else:
            lines.append(f"  exact scaled margin r* = {self.factor:.8g} (+- "
                         f"{self.factor_tolerance:.1g}): tau_k in [0, r* hi_k], largest "
                         f"delay {self.margin:.8g} s")
        lines.append(f"  {self.blocks} block(s), {self.polishes} Newton polishes, "
                     f"{self.seconds:.1f} s; undecided within {TOL:g} of the box's ends")
        return "\n".join(lines)

    def to_json(self) -> dict:
        def finite(x):
            return None if x is None or not math.isfinite(x) else float(x)
        return {"name": self.name, "verdict": self.verdict, "status": self.status.value,
                "ok": self.ok, "box": [list(map(float, b)) for b in self.box],
                "labels": list(self.labels), "entry": self.entry,
                "abscissa_at_centre": self.at_centre, "distance": finite(self.distance),
                "factor": finite(self.factor), "factor_tolerance": finite(self.factor_tolerance),
                "factor_point": self.factor_point, "margin": finite(self.margin),
                "window": self.window, "tolerance": TOL, "blocks": self.blocks,
                "polishes": self.polishes, "seconds": self.seconds, "reason": self.reason}


# --------------------------------------------------------------------------- minimisation

class _MaxAffine:
    """f(tau) = max_i (a_i . tau + b_i) (convex, piecewise affine; phi and psi), +inf where
    a delay is negative when ``quadrant``."""

    def __init__(self, a, b, quadrant: bool):
        self.a, self.b, self.quadrant = np.asarray(a, dtype=float), np.asarray(b, dtype=float), quadrant
        self.lip = float(np.linalg.norm(self.a, axis=1).max())      # Lipschitz, Euclidean

    def __call__(self, tau) -> float:
        tau = np.asarray(tau, dtype=float)
        if self.quadrant and tau.min() < 0:
            return math.inf
        return float(np.max(self.a @ tau + self.b))

    def on_chord(self, P, Q) -> float:
        """The exact minimum over the straight chord PQ (its part in the quadrant)."""
        d = Q - P
        t_lo, t_hi = 0.0, 1.0
        if self.quadrant:
            for k in range(2):
                if d[k] == 0:
                    if P[k] < 0:
                        return math.inf
                elif d[k] > 0:
                    t_lo = max(t_lo, -P[k] / d[k])
                else:
                    t_hi = min(t_hi, -P[k] / d[k])
            if t_lo > t_hi:
                return math.inf
        ts = [t_lo, t_hi]
        slope, value = self.a @ d, self.a @ P + self.b        # piece i: value_i + t slope_i
        for i in range(len(slope)):
            for j in range(i + 1, len(slope)):
                if slope[i] != slope[j]:
                    t = (value[j] - value[i]) / (slope[i] - slope[j])
                    if t_lo < t < t_hi:
                        ts.append(t)
        return float(min(np.max(value + t * slope) for t in ts))


@dataclass
class _Chord:
    curves: object          # the block's CrossingCurves
    P: np.ndarray
    Q: np.ndarray
    wP: float
    wQ: float
    low: float              # min of f over the straight chord
    dev: float              # bound on the arc's deviation from PQ [s]
    final: bool = False     # a polish on it failed: not split again

    def bound(self, lip: float) -> float:
        return self.low - lip * self.dev


def _polish(c: _Chord, t: float):
    """The curve point on the normal of chord PQ through P + t (Q - P): (tau, omega) or None."""
    d = c.Q - c.P
    length = float(np.linalg.norm(d))
    n = np.array([-d[1], d[0]]) / length
    x = c.P + t * d
    seg = CurveSegment(np.array([c.P[0], c.Q[0]]), np.array([c.P[1], c.Q[1]]),
                       np.array([c.wP, c.wQ]), np.zeros((2, 2)))
    local = dataclasses.replace(c.curves, segments=(seg,))
    with np.errstate(all="ignore"):
        hits = local.segment_crossings(x - length * n, x + length * n)
    if not hits:
        return None
    h = min(hits, key=lambda h: abs(h["r"] - 0.5))
    return np.asarray(h["tau"], dtype=float), float(h["omega"])


def _split(c: _Chord, f: _MaxAffine):
    """The `SUBDIVIDE` pieces of chord ``c`` (new points polished), or [c final] when a
    polish fails; and the new points (tau, omega, f)."""
    d = c.Q - c.P
    length = float(np.linalg.norm(d))
    new, offsets = [], []
    for i in range(1, SUBDIVIDE):
        hit = _polish(c, i / SUBDIVIDE)
        if hit is None:
            return [dataclasses.replace(c, final=True)], new
        tau, w = hit
        offsets.append(abs(d[0] * (tau - c.P)[1] - d[1] * (tau - c.P)[0]) / length)
        new.append((tau, w))
    dev = 2 * max(offsets) / SUBDIVIDE ** 2
    pts = [(c.P, c.wP)] + new + [(c.Q, c.wQ)]
    return [_Chord(c.curves, p, q, wp, wq, f.on_chord(p, q),
                   min(ARC * float(np.linalg.norm(q - p)),
                       dev + 1e-4 * float(np.linalg.norm(q - p))))
            for (p, wp), (q, wq) in zip(pts[:-1], pts[1:])], new


def _minimum(chords: list, points: list, f: _MaxAffine, tol: float, *, stop_below=-math.inf,
             enough=math.inf, budget=MAX_POLISH):
    """Branch and bound of min f over the arcs of ``chords`` (module docstring).

    points: (tau, omega) curve points (the chords' ends). Splits every chord whose bound is
    below both (best value - ``tol``) and ``enough``, until there is none, a point below
    ``stop_below`` is found, or ``budget`` polishes are spent. Returns (best value, its
    (tau, omega) or None, the lower bound over every arc, polishes)."""
    best, arg = math.inf, None
    for tau, w in points:
        v = f(tau)
        if v < best:
            best, arg = v, (tau, w)
    lip, polishes = f.lip, 0
    chords = [dataclasses.replace(c, low=f.on_chord(c.P, c.Q)) for c in chords]
    while best >= stop_below:
        todo = [c for c in chords if not c.final and c.bound(lip) < min(best - tol, enough)]
        if not todo or polishes + (SUBDIVIDE - 1) * len(todo) > budget:
            break
        todo.sort(key=lambda c: c.bound(lip))
        done = {id(c) for c in todo}
        kept = [c for c in chords if id(c) not in done]
        for c in todo:
            pieces, new = _split(c, f)
            polishes += SUBDIVIDE - 1
            kept += pieces
            for tau, w in new:
                if (v := f(tau)) < best:
                    best, arg = v, (tau, w)
        chords = kept
    lower = min([best] + [c.bound(lip) for c in chords])
    return best, arg, lower, polishes


# --------------------------------------------------------------------------- the decision

def _blocks(dde: LinearDDE) -> list[LinearDDE]:
    """The distinct blocks of ``dde`` (itself when it does not split, or when the blocks'
    consensus dimensions do not add up to its own)."""
    d = decompose(dde.A, dde.Bs)
    if len(d.blocks) == 1:
        return [dde]
    blocks = block_systems(dde, d)
    if sum(b.consensus_dimension * m for b, m in blocks) != dde.consensus_dimension:
        return [dde]
    return [b for b, _ in blocks]


def _abscissa(dde: LinearDDE, taus) -> tuple[float, float]:
    """(spectral abscissa [1/s] at ``taus``, the marginal band ABSCISSA_TOL x scale)."""
    with np.errstate(all="ignore"):
        s = rightmost_roots(dde, k=4, taus=list(taus))
    return float(s.spectral_abscissa), ABSCISSA_TOL * s.scale


def _line_hit(line, box):
    """Where the zero-root line a0 + a1 tau1 + a2 tau2 = 0 meets the closed box: (signed
    values at the corners, scaled by |a1| hi1 + |a2| hi2, and a point of the line in the box
    or None)."""
    (a1, b1), (a2, b2) = box
    a0, k1, k2 = line
    corners = [(a1, a2), (b1, a2), (b1, b2), (a1, b2)]
    scale = max(abs(k1) * b1 + abs(k2) * b2, 1e-300)
    g = [(a0 + k1 * t1 + k2 * t2) / scale for t1, t2 in corners]
    point = None
    for (p, gp), (q, gq) in zip(zip(corners, g), zip(corners[1:] + corners[:1], g[1:] + g[:1])):
        if gp == 0 or gp * gq < 0:
            s = gp / (gp - gq) if gp != gq else 0.0
            point = [p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])]
            break
    return g, point


def _line_factor(line, c) -> tuple[float, list | None]:
    """The least r at which [0, r c1] x [0, r c2] meets the zero-root line (inf: never)."""
    a0, k1, k2 = line
    if a0 == 0:
        return 0.0, [0.0, 0.0]
    best, point = math.inf, None
    for corner in ((c[0], 0.0), (0.0, c[1]), (c[0], c[1])):
        k = k1 * corner[0] + k2 * corner[1]
        if k != 0 and -a0 / k > 0 and -a0 / k < best:
            best, point = -a0 / k, [-a0 / k * corner[0], -a0 / k * corner[1]]
    return best, point


def delay_region(dde: LinearDDE, box, *, labels=("tau1", "tau2"), tau_max: float | None = None,
                 name: str | None = None) -> DelayRegion:
    """Decide whether the closed box ((lo1, hi1), (lo2, hi2)) [s] of the two delays of ``dde``
    (exactly two delayed terms; their own delays are ignored) is stable, and the exact
    margin r* along its scaling, the curves examined up to the largest delay ``tau_max`` [s]
    (default max(10 s, 10 x the largest upper end), as `worst_case.worst_margin`)."""
    t0 = time.perf_counter()
    if len(dde.terms) != 2:
        raise SpecError(f"the two-delay region needs exactly two delayed terms, got "
                        f"{len(dde.terms)}", key="delays")
    box = tuple((float(lo), float(hi)) for lo, hi in box)
    for k, (lo, hi) in enumerate(box):
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo <= hi and hi > 0):
            raise SpecError(f"expected 0 <= lo <= hi, hi > 0 [s], got [{lo}, {hi}]",
                            key=str(labels[k]))
    c = np.array([hi for _, hi in box])
    lo = np.array([a for a, _ in box])
    if tau_max is None:
        tau_max = max(WINDOW_SECONDS, 10.0 * float(c.max()))
    window = max(1.0, float(tau_max) / float(c.max()))
    phi = _MaxAffine([[1 / c[0], 0], [0, 1 / c[1]]], [0, 0], quadrant=True)
    psi = _MaxAffine([[-1 / c[0], 0], [1 / c[0], 0], [0, -1 / c[1]], [0, 1 / c[1]]],
                     [lo[0] / c[0], -1, lo[1] / c[1], -1], quadrant=False)

    reasons, chords, points, lines, blocks, at_origin = [], [], [], [], _blocks(dde), 0
    for b in blocks:
        if not any(np.any(B) for B in b.Bs):          # no delay: the same at every delay
            ev = np.linalg.eigvals(b.A)
            at_origin += int((ev.real > ABSCISSA_TOL * max(1.0, np.abs(ev).max())).sum())
            continue
        try:
            with np.errstate(all="ignore"):
                curves = crossing_curves(b, window * c[0], window * c[1])
        except AnalysisError as err:
            reasons.append(f"the crossing curves could not be traced: {err}")
            continue
        at_origin += curves.unstable_at_origin
        if curves.unfinished:
            reasons.append(f"{curves.unfinished} crossing curve end(s) left unfinished "
                           "(a double root on the axis?)")
        if curves.consensus_dimension > 1 or (curves.consensus_dimension == 1 and
                                              curves.zero_root_line is None):
            reasons.append("a zero root of multiplicity > 1 for every delay in one block: "
                           "where it grows further is not a line")
        elif curves.zero_root_line is not None:
            lines.append(curves.zero_root_line)
        for p, q in (((0, 0), window * c), ((0, 0), (window * c[0], 0)),
                     ((0, 0), (0, window * c[1]))):   # phi's kink and the axes: polished
            with np.errstate(all="ignore"):
                points += [(np.asarray(h["tau"], dtype=float), float(h["omega"]))
                           for h in curves.segment_crossings(p, q)]
        for seg in curves.segments:
            P = seg.points
            points += list(zip(P, seg.omega))
            for i in range(len(P) - 1):
                chords.append(_Chord(curves, P[i], P[i + 1], float(seg.omega[i]),
                                     float(seg.omega[i + 1]), 0.0,
                                     ARC * float(np.linalg.norm(P[i + 1] - P[i]))))
    polishes = 0

    # the margin along the scaling: min phi over the curves and the zero-root lines
    if at_origin:
        factor, f_tol, f_point = 0.0, 0.0, {"tau": [0.0, 0.0], "omega": None}
    else:
        factor, arg, lower, n = _minimum(chords, points, phi, TOL, enough=window)
        polishes += n
        f_tol = max(0.0, factor - lower) if math.isfinite(factor) else 0.0
        f_point = None if arg is None else {"tau": arg[0].tolist(), "omega": arg[1]}
        for line in lines:
            r, pt = _line_factor(line, c)
            if r < factor:
                factor, f_point = r, {"tau": pt, "omega": 0.0}
        if factor > window:
            factor, f_tol, f_point = math.inf, 0.0, None
    # the box: psi over the curves, the zero-root lines, the spectrum at the centre
    dist, arg, lower, n = _minimum(chords, points, psi, TOL / 2,
                                   stop_below=-POINT_TOL, enough=2 * TOL)
    polishes += n
    entry = None if arg is None or dist > TOL else {"tau": arg[0].tolist(), "omega": arg[1]}
    inside, near = dist < -POINT_TOL, lower <= TOL
    for line in lines:
        g, pt = _line_hit(line, box)
        if min(g) < -TOL and max(g) > TOL:
            inside, entry = True, {"tau": pt, "omega": 0.0}
        elif min(g) <= TOL and max(g) >= -TOL:
            near = True
            entry = entry or {"tau": pt, "omega": 0.0}
    if inside:
        entry = _edge_entry(chords, box) or entry
    centre = [(a + b) / 2 for a, b in box]
    sa, band = _abscissa(dde, centre)
    if inside:
        verdict, reason = "unstable", None
    elif sa > band:
        verdict, reason = "unstable", "unstable at the box's centre"
    elif reasons:
        verdict, reason = "undecided", reasons[0]
    elif near or sa >= -band:
        verdict, reason = "undecided", (f"a crossing curve passes within {TOL:g} of the box "
                                        "(its boundary touches the stable region's)")
    else:
        verdict, reason = "stable", None
        for corner in ((lo[0], lo[1]), (c[0], lo[1]), (lo[0], c[1]), (c[0], c[1])):
            s, tol = _abscissa(dde, corner)
            if s >= -tol:
                verdict = "undecided"
                reason = (f"the spectrum at the corner ({corner[0]:g}, {corner[1]:g}) s has "
                          f"abscissa {s:.3g} 1/s, which the curves do not explain")
                break
    if reasons:                       # a block not traced: r* is not known either
        f_tol = math.inf
    return DelayRegion(name if name is not None else dde.name, box, tuple(labels), verdict,
                       entry, sa, dist, factor, f_tol, f_point, window, len(blocks), polishes,
                       time.perf_counter() - t0, reason)


def _edge_entry(chords, box):
    """The first point (polished) where a curve crosses the box's edges, or None."""
    (a1, b1), (a2, b2) = box
    corners = [np.array(p, dtype=float) for p in ((a1, a2), (b1, a2), (b1, b2), (a1, b2))]
    for curves in {id(ch.curves): ch.curves for ch in chords}.values():
        for p, q in zip(corners, corners[1:] + corners[:1]):
            with np.errstate(all="ignore"):
                hits = curves.segment_crossings(p, q)
            if hits:
                return {"tau": [float(x) for x in hits[0]["tau"]], "omega": hits[0]["omega"]}
    return None


# --------------------------------------------------------------------------- from a file

def not_applicable(u, point: dict | None = None) -> str | None:
    """Why the two-delay region does not decide the box of ``u`` (an
    `delaystab.symbolic.uncertain.UncertainDDE`), or None when it does: exactly two delayed
    terms, every matrix parameter fixed (none uncertain, or all given in ``point``), both
    upper ends positive."""
    if len(u.symbolic.terms) != 2:
        return f"{len(u.symbolic.terms)} delayed terms, not two"
    free = [p.name for p in u.uncertainty.matrix_parameters if p.name not in (point or {})]
    if free:
        return "uncertain parameters besides the delays: " + ", ".join(free)
    if any(float(hi) <= 0 for _, hi in u.delay_bounds):
        return "a delay fixed at 0"
    return None


def uncertain_region(u, point: dict | None = None, *, tau_max: float | None = None
                     ) -> DelayRegion:
    """`delay_region` of a file's two-delay box (`not_applicable` says when it applies;
    `SpecError` keyed ``uncertainty`` otherwise), the matrix parameters at ``point``."""
    why = not_applicable(u, point)
    if why is not None:
        raise SpecError(f"the exact two-delay region does not apply: {why}",
                        file=getattr(u.symbolic.spec, "file", None), key="uncertainty")
    labels = [n or f"tau_{k + 1}" for k, n in enumerate(u.delay_names)]
    box = [(float(lo), float(hi)) for lo, hi in u.delay_bounds]
    return delay_region(u.at(point), box, labels=labels, tau_max=tau_max, name=u.name)
