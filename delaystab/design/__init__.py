"""Design: choose a network's gains for a delay margin or a decay rate, with a certificate.

>>> from delaystab.design import design
>>> r = design("examples/self_delayed_ring.yaml", target="margin=0.6")   # doctest: +SKIP
>>> r.certified, r.after["delay_margin"]                                 # doctest: +SKIP

The tunable gains are the file's coupling weights and pinning gains, their structure kept
(`delaystab.design.gains`: a scalar weight stays scalar, a diagonal one diagonal, a full
one is scaled), positive and bounded by ``max_gain``. The error DDE is affine in them, so the
design works on an `AffineFamily` (`delaystab.design.family`) and optimises the exact
quantity (`delaystab.design.objectives`: the delay margin, or minus the spectral abscissa of
the disagreement dynamics at a delay) by nonsmooth quasi-Newton steps with gradient sampling
(`delaystab.design.optimize`; Burke, Lewis & Overton; the method behind HIFOO and
TDS-CONTROL): the objective is the target's shortfall plus a small pull towards the file's
gains (`_objective`), so the design meets the target with the gains closest to the file's. The optimum is then certified by certify's table on the designed network: a
range certificate of [0, H] (or of every delay) for ``margin=H``, a decay certificate at the
delay for ``decay=ALPHA``. When the certificate falls short, the target is raised internally
(the LMIs are conservative) and the optimisation repeated, up to `ROUNDS` times.

The surface gain lambda does not enter the error DDE; it bounds the whole loop's decay
(-lambda, `delaystab.symbolic.sliding_loop`): ``tune="lambda"`` (or ``all``) raises
lambda_min to the decay target when the loop's slowest mode is the surface's.
"""

from __future__ import annotations

import hashlib
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import SpecError
from .gains import TUNE, apply, bounds, tunable, write_values

#: how many times the internal target is raised when the certificate falls short, and by
#: what factor each time (on the margin or the decay rate asked for)
ROUNDS, RAISE = 3, (1.02, 1.06, 1.15)


@dataclass(frozen=True, eq=False)
class DesignResult:
    """A design: the gains before and after, the exact quantities before and after, the
    certificate of the target (certify's `CertifyResult` on the designed network) and the
    optimisation's trajectory (objective per iteration, every round)."""

    name: str
    target: str
    goal: float
    tau: float | None
    gains: tuple                      # ((name, before, after), ...)
    before: dict
    after: dict
    certified: bool
    certified_by: str | None
    certified_value: float | None
    history: tuple
    rounds: int
    network: object
    certify_result: object = None
    notes: tuple = ()
    seconds: float = 0.0
    text: str | None = None           # the designed file's YAML
    extra: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.certified

    def to_json(self) -> dict:
        from ..jsonio import jsonable
        return jsonable({"ok": self.ok, "name": self.name, "target": self.target,
                         "goal": self.goal, "tau": self.tau,
                         "gains": [{"name": n, "before": b, "after": a} for n, b, a in self.gains],
                         "before": self.before, "after": self.after,
                         "certified": self.certified, "certified_by": self.certified_by,
                         "certified_value": self.certified_value,
                         "history": [list(h) for h in self.history], "rounds": self.rounds,
                         "notes": list(self.notes), "seconds": self.seconds,
                         "designed_sha256": None if self.text is None else
                         hashlib.sha256(self.text.encode()).hexdigest()})

    def to_text(self) -> str:
        what = "delay margin [s]" if self.target == "margin" else "decay rate [1/s]"
        lines = [self.name,
                 f"  target: {what} >= {self.goal:.6g}"
                 + (f" at tau = {self.tau:.6g} s" if self.tau is not None else ""),
                 f"\n  {'':<24} {'before':>12} {'after':>12}"]
        for key, label in (("delay_margin", "delay margin [s]"),
                           ("decay", "decay at tau [1/s]"),
                           ("loop_decay", "whole loop decay [1/s]"),
                           ("tracking_gain", "tracking gain q_d->zeta")):
            if key in self.before or key in self.after:
                lines.append(f"  {label:<24} {_fmt(self.before.get(key)):>12} "
                             f"{_fmt(self.after.get(key)):>12}")
        for name, b, a in self.gains:
            lines.append(f"  {name:<24} {_fmt(b):>12} {_fmt(a):>12}")
        lines.append(f"  optimisation: {sum(len(h) - 1 for h in self.history)} iterations in "
                     f"{self.rounds} round{'s' if self.rounds != 1 else ''} (the objective per "
                     "iteration: --json's history)")
        for n in self.notes:
            lines.append(f"  note: {n}")
        if self.certified:
            lines.append(f"Verdict: target met and certified ({self.certified_by}: "
                         f"{_fmt(self.certified_value)}).")
        else:
            lines.append("Verdict: the target is NOT certified"
                         + (f" (best certified {_fmt(self.certified_value)})"
                            if self.certified_value is not None else "") + ".")
        return "\n".join(lines)


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return f"{v:.6g}"


def parse_target(text: str) -> tuple[str, float]:
    """``"margin=0.6"`` -> ("margin", 0.6); ``"decay=0.5"`` -> ("decay", 0.5)."""
    kind, sep, value = str(text).partition("=")
    kind = kind.strip()
    if not sep or kind not in ("margin", "decay"):
        raise SpecError(f"expected margin=H or decay=ALPHA, got {text!r}", key="--target")
    try:
        v = float(value)
    except ValueError:
        raise SpecError(f"{kind}: expected a number, got {value.strip()!r}",
                        key="--target") from None
    if not (math.isfinite(v) and v > 0):
        raise SpecError(f"{kind}: must be a positive finite number, got {value.strip()!r}",
                        key="--target")
    return kind, v


def design(source, target: str = "margin=1", *, tau: float | None = None,
           tune: str = "weights", max_gain: float = 10.0, values: dict | None = None,
           max_iter: int = 60, progress=None) -> DesignResult:
    """Design the gains of a network file for ``target`` (module docstring).

    target: ``margin=H`` (every constant delay in [0, H] [s], along the ray of the file's
        delays) or ``decay=ALPHA`` (every solution decays like e^{-ALPHA t} [1/s] at the delay
        ``tau``, default the file's largest delay).
    tune: ``weights`` | ``pinning`` | ``lambda`` | ``all``.
    max_gain: the bound on every gain (its matrix's largest eigenvalue).
    values: the file's parameters (``--set``).
    """
    from .. import spec as specs
    from ..lmi.table import certify
    from ..network import Network
    from ..symbolic.error_dde import derive
    from .family import AffineFamily
    from .optimize import minimize
    t0 = time.perf_counter()
    kind, goal = parse_target(target)
    path = Path(source)
    text = path.read_text(encoding="utf-8")
    net = specs.with_values(specs.loads(text, file=str(path)), values or {})
    if not isinstance(net, Network):
        raise SpecError("design tunes a network's gains; the file is a raw system",
                        file=str(path))
    if tune not in TUNE:
        raise SpecError(f"unknown {tune!r}: one of {', '.join(TUNE)}", key="--tune")
    if tau is not None and not (math.isfinite(tau) and tau > 0):
        raise SpecError(f"must be a positive delay, got {tau!r}", key="--tau")
    if kind == "margin" and tau is not None:
        raise SpecError("--tau is for a decay target (a margin is over every delay up to H)",
                        key="--tau")
    gains = tunable(net, tune, max_gain) if tune != "lambda" else []
    if not gains and tune != "lambda":
        raise SpecError(f"the file has no {'pinning gains' if tune == 'pinning' else 'gains'} "
                        "to tune", key="--tune", file=str(path))
    base = derive(net).numeric()
    if not base.terms:
        raise SpecError("the system has no delayed term: nothing to design for",
                        file=str(path))
    scale = max(base.taus)
    at = tau if tau is not None else scale
    p0 = np.array([g.value for g in gains])
    lower, upper = bounds(gains) if gains else (np.zeros(0), np.zeros(0))
    if np.any(p0 > upper * (1 + 1e-12)):
        raise SpecError(f"a gain of the file is above --max-gain {max_gain:g}: raise it",
                        key="--max-gain")
    p0 = np.clip(p0, lower, upper)
    notes = []
    family = None
    if gains:
        def build(p):
            return derive(apply(net, gains, p)).numeric()
        family = AffineFamily.from_function(build, p0, tuple(g.name for g in gains),
                                            lower, upper,
                                            consensus_dimension=base.consensus_dimension,
                                            name=net.name)
    before = _measure(kind, at, goal, base)
    history, rounds, p = [], 0, p0.copy()
    cert_by, cert_value, certified = None, None, False
    data = text
    for rounds in range(1, ROUNDS + 1):
        aim = goal * RAISE[rounds - 1]
        if family is not None:
            f = _objective(family, kind, aim, at, p0)
            result = minimize(f, p, lower, upper, max_iter=max_iter)
            history.append(tuple(float(v) for v in result.history))
            if _objective(family, kind, aim, at, p0, 0.0)(result.p)[0] > 0:
                # the aim is not reached: the best the gains can do, without the pull
                result = minimize(_objective(family, kind, aim, at, p0, 0.0), result.p,
                                  lower, upper, max_iter=max_iter)
                history.append(tuple(float(v) for v in result.history))
            p = np.clip(_rounded(result.p), lower, upper)
        lam = _lambda(net, tune, kind, aim, max_gain, notes)
        # the designed file is the one source: what is certified is what it says
        data = (f"# designed by delaystab design from {path.name}: target {target}, tune "
                f"{tune}, max gain {max_gain:g}\n" + _designed_yaml(text, str(path), gains, p, lam))
        designed = specs.with_values(specs.loads(data, file=str(path)), values or {})
        checked = designed if kind == "margin" or abs(at - scale) <= 1e-12 * scale \
            else specs.at_factor(designed, at / scale)     # certify at the target's delay
        dde = derive(checked)
        cert = certify(dde, decay=goal if kind == "decay" else None,
                       tau_max=None if kind == "decay" else max(10.0, 2 * goal))
        certified, cert_by, cert_value = _certified(cert, kind, goal, at)
        if progress:
            progress(f"round {rounds}", rounds / ROUNDS)
        if certified or family is None:
            break
        if cert_value is None:         # no criterion certifies this kind of claim at all here:
            why = next((r.note for r in cert.rows if r.note and r.certificate is None), "")
            notes.append("certify proves no " + ("range" if kind == "margin" else "decay")
                         + " certificate of this system at any level" + (f" ({why})" if why
                                                                          else "")
                         + ": raising the aim cannot help")
            break
        reached = _measure(kind, at, goal, derive(designed).numeric())
        if kind == "margin" and reached["delay_margin"] < goal:
            break                     # the exact optimum itself falls short: no use raising
        if kind == "decay" and reached["decay"] < goal:
            break
    after = _measure(kind, at, goal, derive(designed).numeric())
    _loop_decay(designed, before, after, net)
    loop = after.get("loop_decay", math.inf)
    if kind == "decay" and loop < goal * (1 - 1e-9) and loop < after["decay"] * (1 - 1e-9):
        notes.append(f"the whole loop decays at {after['loop_decay']:.6g} 1/s only: its slowest "
                     "mode is the sliding surface's -lambda or the boundary layer's -K/phi, "
                     "which the coupling gains do not move"
                     + ("" if tune in ("lambda", "all") else " (--tune lambda or all raises "
                        "lambda)"))
    if not certified:
        exact_met = (after["delay_margin"] >= goal if kind == "margin"
                     else min(after["decay"], after.get("loop_decay", math.inf)) >= goal)
        notes.append("the exact optimum meets the target but no certificate reaches it"
                     if exact_met else
                     f"the exact optimum within --max-gain {max_gain:g} does not meet the target")
    return DesignResult(
        name=net.name, target=kind, goal=goal, tau=at if kind == "decay" else None,
        gains=tuple((g.name, g.value, float(v)) for g, v in zip(gains, p)),
        before=before, after=after, certified=certified, certified_by=cert_by,
        certified_value=cert_value, history=tuple(history), rounds=rounds, network=designed,
        certify_result=cert, notes=tuple(notes), seconds=time.perf_counter() - t0, text=data)


#: the weight of the pull towards the file's gains (relative to the target's shortfall)
PULL = 1e-2


def _objective(family, kind, aim, at, p0, pull=PULL):
    """f(p) -> (value, gradient) to minimise: the target's relative shortfall
    max(aim - q(p), 0) / aim (q the margin or the decay rate) plus ``PULL`` times the squared
    distance from the file's gains ``p0`` (each relative to its range). An exact penalty: its
    minimum meets the aim with the gains closest to the file's, rather than driving them to
    whatever extreme overshoots the target most (a margin grows without bound as the
    weights shrink, at the cost of the decay rate). ``pull=0``: the shortfall alone (the
    best the gains can do, for a target out of reach)."""
    from .objectives import abscissa, delay_margin
    top = max(10.0, 4.0 * aim) if kind == "margin" else None
    width = np.maximum(family.upper - family.lower, 1e-300)

    def f(p):
        p = np.asarray(p, dtype=float)
        d = (p - p0) / width
        value, grad = pull * float(d @ d), 2.0 * pull * d / width
        if kind == "margin":
            q, g = delay_margin(family, p, top)[:2]
        else:
            a, g = abscissa(family, p, at)[:2]
            q, g = -a, None if g is None else -np.asarray(g, dtype=float)
        if q < aim:
            if g is None:
                return value + (aim - min(q, aim)) / aim, None       # finite differences
            value += (aim - q) / aim
            grad = grad - np.asarray(g, dtype=float) / aim
        return value, grad
    return f


def _measure(kind, at, goal, num) -> dict:
    """The exact delay margin [s], the decay rate [1/s] at ``at`` and, where the reference
    forces the error DDE (the cross-coupled scheme), the exact tracking gain: the L2 gain from
    q_d to zeta = q - q_d (`delaystab.frequency.peak_gain`; shown, not designed for)."""
    from ..exact_analysis import roots_at, stability_set
    st = stability_set(num, max(10.0, 4.0 * goal) / max(num.taus) if kind == "margin" else None)
    margin = st.delay_margin
    spectrum = roots_at(num, at)
    out = {"delay_margin": math.inf if margin is None else float(margin),
           "decay": -float(spectrum.spectral_abscissa)}
    if num.forcing:          # the exact L2 gain from the reference q_d to the error zeta
        from ..frequency import peak_gain
        out["tracking_gain"] = float(peak_gain(num, input="reference", output="state").value)
    return out


def _lambda(net, tune, kind, aim, max_gain, notes):
    """The controller's lambda per joint raised to ``aim`` for a decay target (tune lambda or
    all), or None to keep the file's."""
    setup = getattr(net, "setup", None)
    if tune not in ("lambda", "all") or kind != "decay" or setup is None \
            or not setup.has_robots:
        return None
    lam = np.asarray(setup.controller.lam, dtype=float)
    if lam.min() >= aim:
        return None
    new = np.maximum(lam, min(aim, max_gain))
    notes.append(f"lambda raised from {lam.min():.6g} to {new.min():.6g} 1/s (the sliding "
                 "surface's mode -lambda bounds the whole loop's decay)")
    return tuple(float(v) for v in _rounded(new))


def _rounded(p) -> np.ndarray:
    """Gains to 6 significant digits: what the designed file holds, exactly."""
    return np.array([float(f"{v:.6g}") for v in np.asarray(p, dtype=float)])


def _loop_decay(designed, before, after, original) -> None:
    """The whole loop's decay (slowest mode, `sliding_loop`) where the file has a controller."""
    from ..symbolic.error_dde import derive
    from ..symbolic.sliding_loop import sliding_loop, slowest_mode
    for net, out in ((original, before), (designed, after)):
        try:
            loop = sliding_loop(derive(net))
        except Exception:
            loop = None
        if loop is not None:
            out["loop_decay"] = -float(slowest_mode(loop, -out["decay"])[0])


def _certified(cert, kind, goal, at):
    """(target certified, by which criterion, the certified value) from certify's table."""
    best, by = None, None
    for row in cert.rows:
        c = row.certificate
        if c is None or not row.applies:
            continue
        if kind == "margin" and row.kind in ("range", "delay-independent"):
            iv = row.exact_interval
            if row.kind == "delay-independent":
                return True, row.label, math.inf
            if iv[0] == 0:
                h = row.tau_certified
                if best is None or h > best:
                    best, by = h, row.label
        if kind == "decay" and row.decay is not None and row.kind in ("range", "point"):
            lo, hi = (float(x) for x in row.exact_interval)   # decay proven at these delays
            tol = 1e-9 * at
            if lo - tol <= at <= hi + tol and (best is None or row.decay > best):
                best, by = float(row.decay), f"{row.label}, decay"
    return (best is not None and best >= goal * (1 - 1e-12)), by, best


def _designed_yaml(text, file, gains, p, lam) -> str:
    """The file's YAML with the designed gains (and lambda, if tuned) written in."""
    import yaml

    from ..sweep.axes import plain_data
    data = plain_data(text, file)
    write_values(data, gains, p)
    if lam is not None and isinstance(data.get("controller"), dict):
        data["controller"]["lambda"] = lam[0] if len(set(lam)) == 1 else list(lam)
    return yaml.safe_dump(data, sort_keys=False)
