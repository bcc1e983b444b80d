"""``delaystab validate`` on a file stating uncertainty: time-domain runs of the uncertain
error DDE at points of the certified robust box, each of which must decay.

The box sampled is the robust certificate's (`delaystab.lmi.robust.certify_file`): every
matrix parameter in its interval, every delay tau_k in [0, h_k], h_k the certified robust
bound (the file's upper end when the certificate covers every delay, or when nothing is
certified: the runs then test the file's own box, and the check says so). The points: the
corners (each parameter at an end, each delay at 0 or h_k; at most `MAX_CORNERS`, a seeded
sample beyond) and `RANDOM_POINTS` seeded uniform points inside. At each the linear error
DDE zeta' = A(theta) zeta + sum_k B_k(theta) zeta(t - tau_k) runs from a generic constant
history (`delaystab.sim.linear_dde.integrate`; a delay 0 merged into A, equal delays into
one term), and the rate of
the distance to ker(A(theta) + sum_k B_k(theta)) (the consensus subspace; the state itself
when it is {0}) is measured as `delaystab.validation.rates` does. A point agrees when its
rate is negative and, where the exact spectral abscissa sigma of the point is negative (no
consensus mode), within `delaystab.validation.rates.tolerance` of it; the run lasts
`MIN_EFOLDS` e-folds of sigma, up to `T_MAX` s. Rates in 1/s, delays in s.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .rates import fitted_rate, rate_verdict
from .setup import T_MAX

#: most corners run (a seeded sample of the corners beyond it)
MAX_CORNERS = 16
#: seeded uniform points inside the box, besides the corners
RANDOM_POINTS = 4
#: e-folds of the slowest predicted mode a run lasts (as `delaystab.validation.agreement`)
MIN_EFOLDS = 14.0
#: the run's time step [s] against the fastest time scale 1/|A| and the shortest delay
STEPS_PER_SCALE = 40


@dataclass(frozen=True)
class BoxRun:
    """One point of the box: its parameters and delays, the exact abscissa there [1/s]
    (None with a consensus mode), the measured rate [1/s] (None: no clean window), agrees."""

    kind: str
    point: dict
    taus: tuple[float, ...]
    abscissa: float | None
    rate: float | None
    agrees: bool
    note: str = ""

    def to_json(self) -> dict:
        return {"kind": self.kind, "point": self.point, "taus": list(self.taus),
                "abscissa": self.abscissa, "rate": self.rate, "agrees": self.agrees,
                "note": self.note}


@dataclass(frozen=True)
class RobustValidation:
    """The runs of `validate_robust`: ``bounds`` the delays' upper ends sampled [s],
    ``certified`` whether they are a proven robust certificate's, ``corners`` the corner
    count of the box (before sampling), ``box_certified`` whether that box holds the file's.
    ``ok``: a certificate, and every run agrees with it (the file's box need not be
    certified: `delaystab certify --robust` says whether it is)."""

    name: str
    bounds: tuple[tuple[str, float], ...]
    certified: bool
    corners: int
    runs: tuple[BoxRun, ...]
    certificate: str
    box_certified: bool = False

    @property
    def ok(self) -> bool:
        return self.certified and all(r.agrees for r in self.runs)

    @property
    def status(self) -> str:
        return "agrees" if self.ok else "disagrees"

    def to_text(self) -> str:
        lines = [f"Robust validation: {self.name}",
                 f"  box: {self.certificate}; delays " + ", ".join(
                     f"{lab} in [0, {h:.6g}] s" for lab, h in self.bounds),
                 f"  runs: {sum(r.kind == 'corner' for r in self.runs)} of {self.corners} "
                 f"corners, {sum(r.kind == 'random' for r in self.runs)} random points "
                 "(linear error DDE, generic constant history)",
                 f"  {'point':<7} {'abscissa':>10} {'rate':>10}  agrees"]
        for r in self.runs:
            a = "-" if r.abscissa is None else f"{r.abscissa:.5g}"
            m = "-" if r.rate is None else f"{r.rate:.5g}"
            lines.append(f"  {r.kind:<7} {a:>10} {m:>10}  {'yes' if r.agrees else 'NO'}"
                         + (f" ({r.note})" if r.note else ""))
        lines.append("  verdict: " + ("every run decays, as certified" if self.ok else
                                      "NOT certified: the runs test the file's box" if
                                      not self.certified else "a run disagrees"))
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {"name": self.name, "ok": self.ok, "status": self.status,
                "certified": self.certified, "box_certified": self.box_certified,
                "certificate": self.certificate,
                "bounds": [{"label": lab, "max": h} for lab, h in self.bounds],
                "corners": self.corners, "runs": [r.to_json() for r in self.runs]}


def points(u, bounds, seed: int = 0):
    """[(kind, parameters name -> float, delays)] of the box: corners (sampled beyond
    `MAX_CORNERS`), then `RANDOM_POINTS` uniform points; seeded."""
    params = u.uncertainty.matrix_parameters
    rng = np.random.default_rng(seed)
    ends = [(float(p.lo), float(p.hi)) for p in params] + [(0.0, h) for h in bounds]
    corners = list(itertools.product(*ends))
    if len(corners) > MAX_CORNERS:
        keep = sorted(rng.choice(len(corners), MAX_CORNERS, replace=False))
        corners = [corners[i] for i in keep]
    out = [("corner", c) for c in corners]
    out += [("random", tuple(rng.uniform(a, b) for a, b in ends)) for _ in range(RANDOM_POINTS)]
    m = len(params)
    return [(kind, {p.name: v for p, v in zip(params, c[:m])}, tuple(c[m:]))
            for kind, c in out], 2 ** len(ends)


def run_point(u, point: dict, taus, seed: int = 0) -> BoxRun:
    """The linear run at one point and its judgement (module docstring)."""
    from ..exact_analysis.spectrum import spectral_abscissa
    from ..model.dde import DelayTerm, LinearDDE
    from ..model.delay import Delay
    from ..sim import linear_dde
    base = u.at(point)
    A = base.A + sum(t.B for t, tau in zip(base.terms, taus) if tau == 0)
    merged: dict = {}                 # equal delays summed (the integrator keys B by delay)
    for t, tau in zip(base.terms, taus):
        if tau > 0:
            merged[float(tau)] = merged.get(float(tau), 0) + t.B
    terms = tuple(DelayTerm(B, Delay(tau)) for tau, B in merged.items())
    dde = LinearDDE(A=A, terms=terms, state_labels=base.state_labels, name=base.name)
    S = A + sum(t.B for t in terms)
    _, sv, vt = np.linalg.svd(S)
    null = vt[sv <= 1e-9 * max(1.0, sv.max())]
    sigma = None if len(null) else float(spectral_abscissa(dde))
    n = dde.n_states
    scale = max(1.0, float(np.abs(A).sum(axis=1).max()) + sum(
        float(np.abs(t.B).sum(axis=1).max()) for t in terms))
    shortest = min([float(t.delay.max) for t in terms] + [1.0 / scale])
    h = shortest / STEPS_PER_SCALE
    x0 = np.random.default_rng(seed).uniform(0.5, 1.5, n)
    history = lambda t: (np.tile(x0, (len(t), 1)), np.zeros((len(t), n)))  # noqa: E731
    # a consensus mode has no abscissa to size the run: 30 s first, T_MAX if too short
    lengths = [float(min(T_MAX, max(10.0, (MIN_EFOLDS + 2.0) / abs(sigma))))] if \
        sigma is not None and sigma < 0 else [30.0, T_MAX]
    for t_end in lengths:
        record = max(1, int(t_end / h) // 4000)
        run = linear_dde.integrate(dde, x0=x0, history=history, grid_h=h, t_end=t_end,
                                   record_every=record)
        x = run.x[0]
        if len(null):
            x = x - (x @ null.T) @ null
        y = np.linalg.norm(x, axis=1)
        if run.status[0] != -1:
            rate, window = None, 0.0
            ok, note = False, "the run blew up"
            break
        rate, window = fitted_rate(run.t, y, growing=False)
        ok, note = rate_verdict("stable", [("linear", rate, sigma, window)])
        if rate is not None:
            break
    return BoxRun("", {k: float(v) for k, v in point.items()}, tuple(float(t) for t in taus),
                  sigma, rate, ok, note)


def validate_robust(u, report, *, seed: int = 0) -> RobustValidation:
    """Runs at the corners and random points of ``report``'s certified box (a
    `delaystab.lmi.robust.RobustReport` of ``u``, an `UncertainDDE`); module docstring."""
    file_bounds = [float(hi) for _, hi in u.delay_bounds]
    certified = report.certificate is not None
    if certified and report.bounds and all(math.isfinite(h) for _, h in report.bounds):
        bounds = [h for _, h in report.bounds]
        what = f"the certified robust box (factor {float(report.factor):.6g})"
    else:
        bounds = file_bounds
        what = ("the file's box, certified for every delay" if certified else
                "the file's box (nothing certified)")
    labels = [lab for lab, _ in report.bounds] if report.bounds else [
        f"tau_{k + 1}" for k in range(len(bounds))]
    sampled, corners = points(u, bounds, seed)
    runs = []
    for i, (kind, point, taus) in enumerate(sampled):
        r = run_point(u, point, taus, seed + i)
        runs.append(BoxRun(kind, r.point, r.taus, r.abscissa, r.rate, r.agrees, r.note))
    return RobustValidation(u.name, tuple(zip(labels, bounds)), certified, corners,
                            tuple(runs), what, report.box_certified)


def validate_robust_file(spec, *, values=None, solver: str = "auto") -> RobustValidation:
    """``delaystab validate`` of a file stating uncertainty (``values``: its ``--set``
    parameters): the robust certificate (`delaystab.lmi.robust.certify_robust`, without the
    worst-case search: the runs need only the certified box), then `validate_robust`."""
    from ..lmi.robust import certify_robust
    from ..spec.network_file import with_values
    from ..symbolic.uncertain import derive_uncertain
    u = derive_uncertain(with_values(spec, values or {}))
    return validate_robust(u, certify_robust(u, solver=solver))
