"""The least stable point of an uncertainty box, searched for with the exact analysis.

Two questions about an `delaystab.symbolic.uncertain.UncertainDDE`:

- `worst_abscissa`: the largest spectral abscissa [1/s] over the box, every parameter and
  every uncertain delay in its interval (the zero root of a consensus mode excluded, as
  `delaystab.exact_analysis.spectrum.spectral_abscissa` does). The box is stable iff it is
  negative; a point with a positive abscissa is a counterexample to any robust claim.
- `worst_margin`: the robust delay margin, min over the matrix parameters theta and the
  directions d in [0, 1]^K (max_k d_k = 1) of the exact delay margin along the ray
  tau = s d (`delaystab.exact_analysis.analysis.stability_set`): every tau in [0, T]^K lies on
  one such ray at s = max_k tau_k, so the box [0, T]^K x Theta is stable iff T is below it.

The search (the nonsmooth optimisation of ``design`` in reverse, each point computed
exactly): the box's vertices first (all 2^m when at most `MAX_VERTICES`, else that many
drawn at random), then `STARTS` random points, then a compass search (a derivative-free
local search that needs no smoothness: Kolda, Lewis & Torczon, SIAM Review 45, 2003) from
the `LOCAL` best points found, in the box scaled to [0, 1]^m. What it finds is a point of
the box and its exact value: an upper bound on the robust margin (a lower bound on the
worst abscissa), never a proof; the proof is `delaystab.lmi.robust`'s.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass

import numpy as np

from ..model.dde import DelayTerm, LinearDDE
from ..model.delay import Delay
from ..symbolic.uncertain import derive_uncertain
from .analysis import stability_set
from .delay_region import not_applicable, uncertain_region
from .spectrum import spectral_abscissa

#: most vertices evaluated (beyond, that many drawn at random)
MAX_VERTICES = 256
#: random starting points after the vertices
STARTS = 16
#: best points refined by the local search
LOCAL = 3
#: smallest step of the compass search (in the box scaled to [0, 1])
MIN_STEP = 1e-3


@dataclass(frozen=True)
class WorstCase:
    """The least stable point found.

    quantity: ``"abscissa"`` [1/s] or ``"margin"`` [s] (inf: stable for every delay on
        every ray tried).
    value: its exact value at ``point``.
    point: parameter name -> value (a margin's uncertain delays: the direction's entries
        times the margin, i.e. the first unstable delays).
    evaluations: exact analyses run; vertices: how many of them were vertices (of
        ``box_vertices``); seconds: wall time.
    examined: a margin's rays were examined up to this largest delay [s].
    """

    quantity: str
    value: float
    point: dict
    evaluations: int
    vertices: int
    box_vertices: int
    seconds: float
    examined: float | None = None

    @property
    def unstable(self) -> bool:
        """A point of the box found unstable (abscissa search only)."""
        return self.quantity == "abscissa" and self.value > 0

    def to_json(self) -> dict:
        value = None if math.isinf(self.value) else self.value
        return {"quantity": self.quantity, "value": value,
                "point": {k: float(v) for k, v in self.point.items()},
                "evaluations": self.evaluations, "vertices": self.vertices,
                "box_vertices": self.box_vertices, "seconds": self.seconds,
                "examined": self.examined}

    def to_text(self) -> str:
        unit = "1/s" if self.quantity == "abscissa" else "s"
        what = {"abscissa": "largest spectral abscissa", "margin": "smallest delay margin",
                "exact margin": "exact margin along the box's scaling"}[self.quantity]
        value = f"inf (no crossing up to {self.examined:g} s on any ray tried)" \
            if math.isinf(self.value) \
            else f"{self.value:.10g} {unit}"
        at = ", ".join(f"{k} = {v:.6g}" for k, v in self.point.items())
        return (f"Worst case found ({what}): {value}\n  at {at or 'the nominal point'}\n"
                f"  {self.evaluations} exact analyses ({self.vertices} of the "
                f"{self.box_vertices} vertices), {self.seconds:.1f} s")


def worst_abscissa(u, *, seed: int = 0, starts: int = STARTS) -> WorstCase:
    """The largest spectral abscissa found over the whole box (delays included)."""
    params = list(u.uncertainty.parameters)

    def value(x):
        return spectral_abscissa(u.at(_point(params, x)))
    x, best, n, nv, total, secs = _search(value, len(params), seed, starts, maximise=True)
    return WorstCase("abscissa", best, _point(params, x), n, nv, total, secs, None)


def worst_margin(u, *, seed: int = 0, starts: int = STARTS, tau_max: float | None = None
                 ) -> WorstCase:
    """The smallest delay margin found over the matrix parameters and the rays of the
    delays (every delayed term's delay in [0, T], independently), each ray examined up to
    ``tau_max`` [s] (default: the larger of 10 s and ten times the largest delay bound); a
    margin at or beyond it counts as inf (no crossing found there)."""
    params = list(u.uncertainty.matrix_parameters)
    K = len(u.symbolic.terms)
    if tau_max is None:
        tau_max = max([10.0] + [10.0 * float(hi) for _, hi in u.delay_bounds])

    def value(x):
        theta, d = x[:len(params)], _direction(x[len(params):])
        margin = _ray_margin(u.at(_point(params, theta)), d, tau_max)
        return math.inf if margin >= tau_max * (1 - 1e-9) else margin
    x, best, n, nv, total, secs = _search(value, len(params) + K, seed, starts,
                                          maximise=False)
    point = _point(params, x[:len(params)])
    d = _direction(x[len(params):])
    if math.isfinite(best):
        names = [name or f"tau_{k + 1}" for k, name in enumerate(u.delay_names)]
        point.update({name: best * dk for name, dk in zip(names, d)})
    return WorstCase("margin", best, point, n, nv, total, secs, tau_max)


def _point(params, x) -> dict:
    return {p.name: float(p.lo) + float(xi) * float(p.hi - p.lo) for p, xi in zip(params, x)}


def _direction(x) -> np.ndarray:
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    return np.ones_like(x) if x.size == 0 or x.max() <= 0 else x / x.max()


def _ray_margin(dde: LinearDDE, d: np.ndarray, tau_max: float) -> float:
    """The exact delay margin [s of the largest delay] of ``dde`` with its delays d (terms
    with d_k = 0 folded into A)."""
    A = dde.A.copy()
    terms = []
    for t, dk in zip(dde.terms, d):
        if dk <= 0:
            A = A + t.B
        else:
            terms.append(DelayTerm(t.B, Delay(float(dk))))
    ray = LinearDDE(A=A, terms=tuple(terms), name=dde.name)
    if not terms:
        return math.inf if spectral_abscissa(ray) < 0 else 0.0
    margin = stability_set(ray, tau_max / max(t.tau for t in terms)).delay_margin
    return math.inf if margin is None else float(margin)


def _search(value, m: int, seed: int, starts: int, maximise: bool):
    """(best x in [0, 1]^m, its value, evaluations, vertices evaluated, 2^m, seconds)."""
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    sign = -1.0 if maximise else 1.0          # minimise sign * value
    seen: dict[tuple, float] = {}

    def f(x) -> float:
        key = tuple(np.round(x, 12))
        if key not in seen:
            seen[key] = sign * value(np.asarray(x, dtype=float))
        return seen[key]
    total = 2 ** m
    if total <= MAX_VERTICES:
        corners = [np.array(c, dtype=float) for c in itertools.product((0.0, 1.0), repeat=m)]
    else:
        corners = [rng.integers(0, 2, m).astype(float) for _ in range(MAX_VERTICES)]
    for c in corners:
        f(c)
    nv = len(seen)
    for _ in range(starts):
        f(rng.random(m))
    ranked = sorted(seen.items(), key=lambda kv: kv[1])[:LOCAL]
    for key, fx in ranked:
        if math.isfinite(fx):                 # a plateau of inf gives the search no direction
            _compass(f, np.array(key, dtype=float))
    key, best = min(seen.items(), key=lambda kv: kv[1])
    return (np.array(key), sign * best, len(seen), nv, total, time.perf_counter() - t0)


def _compass(f, x: np.ndarray, step: float = 0.25) -> np.ndarray:
    """Compass search in [0, 1]^m: try x +- step e_i, move on improvement, halve the step
    otherwise, until `MIN_STEP` (or the value is infinite everywhere around)."""
    fx = f(x)
    while step >= MIN_STEP:
        moved = False
        for i in range(len(x)):
            for s in (step, -step):
                y = x.copy()
                y[i] = min(1.0, max(0.0, y[i] + s))
                if y[i] == x[i]:
                    continue
                fy = f(y)
                if fy < fx:
                    x, fx, moved = y, fy, True
                    break
            if moved:
                break
        if not moved:
            step /= 2
    return x


@dataclass(frozen=True)
class WorstCases:
    """What ``delaystab exact FILE --worst`` prints: the largest abscissa over the file's
    box (at its delays) and the smallest delay margin over its parameters and delay rays."""

    name: str
    box: str
    abscissa: WorstCase
    margin: WorstCase
    region: object = None           # the exact two-delay `DelayRegion`, when it applies

    @property
    def decided(self) -> bool:
        """The exact two-delay region decided the box (stable or unstable)."""
        return self.region is not None and self.region.verdict != "undecided"

    @property
    def ok(self) -> bool:
        """The box decided stable exactly, or (not decided) no point found unstable."""
        if self.abscissa.unstable:
            return False
        return self.region.verdict == "stable" if self.decided else True

    @property
    def status(self) -> str:
        if self.decided:
            return "stable (exact)" if self.region.verdict == "stable" else "unstable (exact)"
        return "unstable point found" if self.abscissa.unstable else "no unstable point found"

    def to_text(self) -> str:
        if self.abscissa.unstable:
            verdict = "UNSTABLE at a point of the box"
        elif self.decided:
            verdict = ("STABLE at every point of the box (the exact two-delay region)"
                       if self.region.verdict == "stable" else
                       "UNSTABLE: a crossing curve meets the box (the exact two-delay region)")
        else:
            verdict = "no unstable point found (a search, not a proof: see certify --robust)"
        parts = [f"Worst case over the box: {self.name}", f"  box: {self.box}",
                 self.abscissa.to_text(), self.margin.to_text()]
        if self.region is not None:
            parts.append(self.region.to_text())
        return "\n".join(parts + [f"  {verdict}"])

    def to_json(self) -> dict:
        return {"name": self.name, "box": self.box, "ok": self.ok, "status": self.status,
                "abscissa": self.abscissa.to_json(), "margin": self.margin.to_json(),
                "region": None if self.region is None else self.region.to_json()}


def worst_case(spec, *, seed: int = 0, tau_max: float | None = None) -> WorstCases:
    """Both searches on a spec whose file states uncertainty (`SpecError` when it does not),
    and the exact two-delay region beside them when it applies."""
    u = derive_uncertain(spec)
    region = None if not_applicable(u) else uncertain_region(u, tau_max=tau_max)
    return WorstCases(u.name, u.uncertainty.statement(), worst_abscissa(u, seed=seed),
                      worst_margin(u, seed=seed, tau_max=tau_max), region)


def exact_margin(region) -> WorstCase:
    """A `DelayRegion`'s exact margin as a `WorstCase` (quantity ``"exact margin"``): the
    largest delay [s] of the first unstable box [0, r* hi1] x [0, r* hi2] (inf: none within
    the window), at the point where the region's boundary is touched."""
    point = {} if region.factor_point is None else dict(
        zip(region.labels, (float(t) for t in region.factor_point["tau"])))
    return WorstCase("exact margin", region.margin, point, region.polishes, 0, 0,
                     region.seconds, region.window * max(hi for _, hi in region.box))


def comparison_margin(u, *, seed: int = 0, starts: int = STARTS,
                      tau_max: float | None = None) -> WorstCase:
    """What a robust certificate of ``u`` is compared against: the exact margin along the
    box's scaling for a two-delay box whose region gives it to `delay_region.TOL`
    (`exact_margin`), else the smallest delay margin found (`worst_margin`)."""
    if not not_applicable(u):
        region = uncertain_region(u, tau_max=tau_max)
        if region.margin_known:
            return exact_margin(region)
    return worst_margin(u, seed=seed, starts=starts, tau_max=tau_max)
