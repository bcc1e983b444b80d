"""``delaystab validate``: do simulations agree with the certificates and the exact spectrum?

For a file's system this picks delays that the analyses make claims about: inside the range
certified by a Lyapunov–Krasovskii certificate, and beyond the exact delay margin (for a
system stable for every delay: at long delays, where the decay is slow). At each it runs
the linear error DDE, and for a network with robots also the full nonlinear SMC-controlled
arms, with a *constant* reference (so that the forcing d(t) vanishes and what is left is the
homogeneous dynamics the analyses are about), and measures the exponential rate of the
distance to the consensus subspace (of the state itself when there is no consensus mode):
the slope of log |U^T zeta(t)| fitted over the window where it is between 1e-8 and 1e-1 of
its peak (decay) or until it has grown a thousandfold (growth). The measured rate must have
the sign the claim implies (negative inside a certified range, positive beyond the exact
margin) and agree with the exact spectral abscissa to within `REL_TOL` relative plus
`ABS_TOL`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .errors import SpecError
from .jsonio import jsonable
from .network import Network
from .raw_system import RawSystem

#: Agreement of a measured rate with the spectral abscissa: |rate - abscissa| <=
#: REL_TOL |abscissa| + ABS_TOL [1/s].
REL_TOL, ABS_TOL = 0.1, 0.02


@dataclass(frozen=True)
class Check:
    """One delay: what the analyses claim and what the simulations measured."""

    tau: float
    claim: str                      # "certified stable", "exactly stable", "unstable"
    abscissa: float
    linear_rate: float | None
    nonlinear_rate: float | None
    agrees: bool
    note: str = ""

    def to_json(self) -> dict:
        return jsonable(dataclasses.asdict(self))


@dataclass(frozen=True, eq=False)
class Validation:
    name: str
    checks: tuple[Check, ...]
    certified: tuple[float, float] | None
    margin: float | None
    measure: str
    seconds: float = 0.0
    notes: tuple[str, ...] = field(default=())

    @property
    def agrees(self) -> bool:
        return all(c.agrees for c in self.checks)

    @property
    def ok(self) -> bool:
        """The verdict every command's result has under this name (and its JSON as ``ok``):
        true exactly when the command exits 0. Here: every simulation agrees with the analyses' claims."""
        return self.agrees

    def to_json(self) -> dict:
        """Through `delaystab.jsonio` (``exact_delay_margin`` null: unbounded)."""
        return jsonable({"ok": self.ok, "name": self.name, "agrees": self.agrees,
                         "certified_interval": self.certified, "exact_delay_margin": self.margin,
                         "measure": self.measure, "checks": [c.to_json() for c in self.checks],
                         "notes": list(self.notes), "seconds": self.seconds})

    def to_text(self) -> str:
        """What ``delaystab validate`` prints: the claims, one line per delay [s] with the
        abscissa and the measured rates [1/s], the notes and the verdict."""
        v = self
        cert = ("none" if v.certified is None else
                f"[{v.certified[0]:.8g}, {v.certified[1]:.8g}] s")
        margin = "inf" if v.margin is None else f"{v.margin:.8g} s"
        lines = [v.name,
                 f"  certified range (Wirtinger): {cert}; exact delay margin: {margin}",
                 f"  measured: the exponential rate of {v.measure} in runs with a constant "
                 "reference",
                 f"\n  {'tau [s]':>10} {'claim':<17} {'abscissa':>10} {'linear DDE':>11} "
                 f"{'full loop':>10} {'agrees':>7}"]
        for c in v.checks:
            lin = "-" if c.linear_rate is None else f"{c.linear_rate:.5g}"
            non = "-" if c.nonlinear_rate is None else f"{c.nonlinear_rate:.5g}"
            lines.append(f"  {c.tau:>10.5g} {c.claim:<17} {c.abscissa:>10.5g} {lin:>11} "
                         f"{non:>10} {'yes' if c.agrees else 'NO':>7}"
                         + (f"   {c.note}" if c.note else ""))
        for note in v.notes:
            lines.append(f"  note: {note}")
        lines.append(f"Verdict: the simulations {'agree' if v.agrees else 'DO NOT agree'} with "
                     "the certificate and the exact spectrum.")
        return "\n".join(lines)


def measured_rate(t: np.ndarray, y: np.ndarray, growing: bool) -> float | None:
    """The exponential rate of y(t) > 0: the least-squares slope of log y over its clean
    window (see the module docstring); None if there is no usable window."""
    ok = np.isfinite(y) & (y > 0)
    if ok.sum() < 20:
        return None
    t, y = t[ok], y[ok]
    if growing:
        start = y[0] if y[0] > 0 else y[y > 0][0]
        mask = (y < 1e3 * max(start, 1e-300)) & (t >= t[0] + 0.1 * (t[-1] - t[0]))
        big = np.flatnonzero(y > 1e-3 * y.max())
        if mask.sum() < 20 and big.size:
            mask = np.zeros_like(y, dtype=bool)
            mask[big[0]:] = True
    else:
        peak = np.max(y)
        below = np.flatnonzero(y < 1e-1 * peak)
        if below.size == 0:
            return None
        first = below[0]
        mask = np.zeros_like(y, dtype=bool)
        mask[first:] = y[first:] > 1e-8 * peak
    if mask.sum() < 20 or t[mask][-1] - t[mask][0] <= 0:
        return None
    slope = np.polyfit(t[mask], np.log(y[mask]), 1)[0]
    return float(slope)


def _constant_reference(setup):
    """The run's setup with its reference frozen at q_d(0) and no disturbances: then d = 0
    and the runs show the homogeneous dynamics the analyses are about."""
    from .sim.setup import Disturbances

    return dataclasses.replace(setup, reference=setup.reference.frozen(),
                               disturbances=Disturbances())



def unstable_delay(exact) -> float | None:
    """A delay [s] at which the exact analysis finds the system unstable (a root strictly
    right of the axis, not only touching it): 1.15 times the end of the first stability
    window when that lies in no window, else the middle of the first gap between windows or
    past the last one (up to tau_max); None when there is none (windows that meet at
    touching points only)."""
    windows = exact.intervals_tau()
    if not windows or windows[0][1] is None:
        return None
    top = exact.scale_max * exact.tau_scale

    def stable(t):
        return any(lo < t and (hi is None or t < hi) for lo, hi in windows)
    first = 1.15 * windows[0][1]
    if first <= top and not stable(first):
        return first
    for (_, end), (start, _) in zip(windows, windows[1:]):
        if end is not None and start > end * (1 + 1e-9):
            return 0.5 * (end + start)
    end = windows[-1][1]
    if end is not None and end < top * (1 - 1e-9):
        return min(1.15 * end, 0.5 * (end + top))
    return None

def validate(source, *, values: dict | None = None, certify_method=("wirtinger", None),
             progress=None, exact=None, certificate=None) -> Validation:
    """Validate a network file or spec (see the module docstring).

    ``exact``: the file's exact stability set (`DelayStability`, or the `ExactAnalysis` of
    `delaystab.exact` holding it) when already computed; ``certificate``: a range
    certificate (`delaystab.lmi.Certificate`) of the file's system already found, used
    instead of certifying with ``certify_method`` (a point or a time-varying certificate
    is not a range: then the method runs)."""
    import time

    from . import spec as specs
    from .crossings import stability_intervals
    from .lmi.table import certify
    from .sim import simulate
    from .spectrum import rightmost_roots
    from .symbolic.error_dde import derive

    t0 = time.perf_counter()
    if isinstance(source, str) or hasattr(source, "read_text"):
        source = specs.load(source)
    source = specs.with_values(source, values or {})
    dde = derive(source)
    num = dde.numeric()
    if len(num.terms) != 1:
        raise SpecError("validate handles one delay (every edge with the same delay) for now",
                        file=source.file)
    if num.terms[0].delay.varying:
        raise SpecError("validate runs constant delays; the file's delay is time-varying",
                        file=source.file)
    nominal = num.taus[0]
    exact = getattr(exact, "stability", exact)
    if exact is None or tuple(exact.ray) != tuple(num.taus):
        exact = stability_intervals(num, check=False)
    cert = certificate if certificate is not None and certificate.kind == "range" else None
    if cert is None:
        report = certify(dde, methods=[certify_method], kinds=("range",),
                         tau_max=max(10.0, 10 * nominal), rtol=1e-3, exact=exact)
        cert = next((r.certificate for r in report.rows
                     if r.kind == "range" and r.certificate), None)
    certified = None if cert is None else cert.interval
    notes = []
    points: list[tuple[float, str]] = []
    if cert is not None and cert.interval[0] <= nominal <= cert.interval[1]:
        points.append((nominal, "certified stable"))
    if certified is not None:
        lo, hi = certified
        points += [(lo + 0.5 * (hi - lo), "certified stable"), (lo + 0.95 * (hi - lo), "certified stable")]
    else:
        notes.append("no range certificate: the stable points tested are the exact ones")
        for lo, hi in exact.intervals_tau():
            top = hi if hi is not None else 10 * nominal
            points.append((0.5 * (lo + top), "exactly stable"))
            break
    unstable = unstable_delay(exact)
    if unstable is not None:
        points.append((unstable, "unstable"))
    elif exact.intervals and exact.intervals[0][1] is not None:
        notes.append("no unstable delay to test up to tau_max: the stability windows meet at "
                     "delays where a root touches the imaginary axis and returns")
    if exact.delay_independent:
        points.append((10 * nominal, "exactly stable"))
        notes.append("stable for every delay: tested at ten times the nominal delay too")
    U = num.disagreement_basis
    measure = ("distance to the consensus subspace |U^T zeta|" if num.has_consensus_mode
               else "|zeta|" if isinstance(source, Network) else "|x|")
    robots = isinstance(source, Network) and source.setup.has_robots
    frozen = _constant_reference(source.setup) if isinstance(source, Network) else None
    checks = []
    # the distance to the consensus subspace of a decoupled system decays like the roots of
    # the disagreement block alone; the consensus block's other roots only move the
    # consensus value
    governing = num.reduced() if num.has_consensus_mode and num.decouples else num
    if governing is not num:
        notes.append("the consensus and disagreement subspaces decouple: the measured rate is "
                     "compared with the abscissa of the disagreement dynamics")
    for k, (tau, claim) in enumerate(points):
        sp_ = rightmost_roots(governing, k=2, taus=[tau], complete_to=0.0)
        sigma = sp_.spectral_abscissa
        growing = sigma > 0
        t_end = float(min(400.0, max(15.0, 14.0 / max(abs(sigma), 1e-3))))
        if growing:
            t_end = float(min(t_end, max(10.0, 12.0 / max(sigma, 1e-3))))
        dt = 1e-3 if tau >= 0.04 else 10 ** math.floor(math.log10(tau / 40))
        t_end = math.ceil(t_end)                      # a whole number of steps
        record = dt * max(1, round(t_end / 20000 / dt))
        rates = []
        for linear in ((True, False) if robots else (True,)):
            run = simulate(source, frozen, tau=tau, linear=linear, t_end=float(t_end), dt=dt,
                           record_dt=record)
            if isinstance(source, RawSystem):
                y = np.linalg.norm(run.q[0].reshape(len(run.t), -1), axis=1)
            else:
                z = run.zeta[0].reshape(len(run.t), -1)
                y = np.linalg.norm(z @ U, axis=1)
            rates.append(measured_rate(run.t, y, growing))
        lin = rates[0]
        nonlin = rates[1] if robots else None
        ok = True
        note = ""
        for name, rate in (("linear", lin), ("nonlinear", nonlin)):
            if name == "nonlinear" and not robots:
                continue
            if rate is None:
                ok, note = False, f"no clean window to measure the {name} rate"
                continue
            if claim != "unstable" and rate >= 0:
                ok, note = False, f"the {name} run does not decay where the analysis claims stability"
            if claim == "unstable" and rate <= 0:
                ok, note = False, f"the {name} run does not grow beyond the exact margin"
            if abs(rate - sigma) > REL_TOL * abs(sigma) + ABS_TOL:
                ok = False
                note = note or f"the {name} rate differs from the spectral abscissa"
        checks.append(Check(float(tau), claim, float(sigma), lin, nonlin, ok, note))
        if progress:
            progress((k + 1) / len(points))
    return Validation(source.name, tuple(checks), certified, exact.delay_margin, measure,
                      time.perf_counter() - t0, tuple(notes))
