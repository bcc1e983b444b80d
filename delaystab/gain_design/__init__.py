"""Design: choose a network's gains for a delay margin, a decay rate or a tracking gain, with
a certificate.

>>> from delaystab.gain_design import design
>>> r = design("examples/self_delayed_ring.yaml", target="margin=0.6")   # doctest: +SKIP
>>> r.certified, r.after["delay_margin"]                                 # doctest: +SKIP

The tunable gains are the file's coupling weights and pinning gains, their structure kept
(`delaystab.gain_design.gains`: a scalar weight stays scalar, a diagonal one diagonal, a full
one is scaled), positive and bounded by ``max_gain``. The error DDE is affine in them, so the
design works on an `AffineFamily` (`delaystab.gain_design.family`) and optimises the exact
quantities (`delaystab.gain_design.objectives`: the delay margin, minus the spectral abscissa of
the disagreement dynamics at a delay, the H-infinity norm from q_d to zeta) by nonsmooth
quasi-Newton steps with gradient sampling (`delaystab.gain_design.optimize`; Burke, Lewis &
Overton; the method behind HIFOO and TDS-CONTROL): the objective is the targets' weighted
shortfalls plus a small pull towards the file's gains (`delaystab.gain_design.targets`), so the
design meets the targets with the gains closest to the file's. The optimum is then certified
by certify's table on the designed network: a range certificate of [0, H] (or of every
delay) for ``margin=H``, a decay certificate at the delay for ``decay=ALPHA``, an L2-gain
certificate from the reference (`delaystab.lmi.frequency_bound`) for ``tracking=E``. When a
certificate falls short, its target is raised internally (the LMIs are conservative) and the
optimisation repeated, up to `ROUNDS` times.

The surface gain lambda does not enter the error DDE; it bounds the whole loop's decay
(-lambda, `delaystab.symbolic.sliding_loop`): ``tune="lambda"`` (or ``all``) raises
lambda_min to the decay target when the loop's slowest mode is the surface's.

Size: about 480 lines: the design loop and its result object (its text and JSON are a
third); the steps it drives live in the package's modules.
"""

from __future__ import annotations

import hashlib
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import SpecError
from ..status import DesignStatus
from .gains import TUNE, bounds, family_of, tunable, value_changes
from .targets import QUANTITY, Target, certified, measure, objective, parse_targets

#: how many times the internal target is raised when the certificate falls short, and by
#: what factor each time (on the margin or the decay rate asked for)
ROUNDS, RAISE = 3, (1.02, 1.06, 1.15)


#: the exact quantities of the before/after table: the key of ``before``/``after`` (and of
#: the JSON) -> (the row's name, its unit)
QUANTITY_ROWS = {"delay_margin": ("delay margin", "s"), "decay": ("decay rate at tau", "1/s"),
                 "loop_decay": ("whole loop decay rate", "1/s"),
                 "tracking_gain": ("tracking gain", "")}


@dataclass(frozen=True, eq=False)
class DesignResult:
    """A design: the gains before and after, the exact quantities before and after, the
    certificates of the targets (certify's `CertifyResult` on the designed network; one per
    delay examined) and the optimisation's trajectory (objective per iteration, every round).

    ``targets``: one dict per target (kind, goal, weight, certified, certified_by,
    certified_value); ``target``/``goal``/``certified_by``/``certified_value`` are the first
    target's (``target`` the kinds joined by "+" when there are several)."""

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
    targets: tuple = ()
    certify_results: tuple = ()
    #: the input file's path and text (what `diff` compares the designed text with)
    source: str | None = None
    original: str | None = None

    def __repr__(self) -> str:
        state = "certified" if self.certified else "NOT certified"
        return (f"DesignResult({self.name!r}, target {self.target} {self.goal:.6g}, "
                f"{len(self.gains)} gains, {state})")

    @property
    def status(self) -> DesignStatus:
        """CERTIFIED when every target is met and certified on the designed network."""
        return DesignStatus.of(self.certified)

    @property
    def ok(self) -> bool:
        """``status.ok`` (exit 0; the JSON's ``certified`` is derived from it)."""
        return self.status.ok

    def diff(self, tofile: str | None = None) -> str:
        """The unified diff from the input file to the designed one (only the lines whose
        values changed, with three lines of context); "" when nothing changed."""
        from ..spec.yaml_edit import unified_diff
        if self.text is None or self.original is None:
            return ""
        name = self.source or "input"
        return unified_diff(self.original, self.text, name, tofile or f"{name} (designed)")

    def to_dataframe(self):
        """The before/after table as a `pandas.DataFrame`: one row per exact quantity
        (delay margin [s], decay rate and the whole loop's [1/s], tracking gain) and per
        gain, columns ``before`` and ``after``, indexed by name (pandas is optional:
        `delaystab.presentation.tables`)."""
        from ..presentation.tables import dataframe
        rows = [{"name": key, "before": self.before.get(key), "after": self.after.get(key)}
                for key in ("delay_margin", "decay", "loop_decay", "tracking_gain")
                if key in self.before or key in self.after]
        rows += [{"name": n, "before": b, "after": a} for n, b, a in self.gains]
        return dataframe(rows, ("name", "before", "after"), index="name")

    def to_table(self):
        """The before/after table as a `delaystab.presentation.tables.Table` (the writers of
        ``delaystab design --format csv|latex|markdown``): one row per exact quantity (delay
        margin [s], decay rate at tau and the whole loop's [1/s], tracking gain: named as in
        `QUANTITY_ROWS`) and per gain, columns name, unit, before, after (inf: unbounded)."""
        from ..presentation.tables import Column, Table
        rows = [(label, unit, self.before.get(key), self.after.get(key))
                for key, (label, unit) in QUANTITY_ROWS.items()
                if key in self.before or key in self.after]
        rows += [(n, "", b, a) for n, b, a in self.gains]
        return Table(f"{self.name}: before and after the design (delaystab design)",
                     (Column("name", kind="text"), Column("unit", kind="text"),
                      Column("before", digits=6), Column("after", digits=6)), tuple(rows))

    def to_json(self) -> dict:
        from ..jsonio import jsonable
        return jsonable({"ok": self.ok, "status": str(self.status), "name": self.name,
                         "target": self.target,
                         "goal": self.goal, "tau": self.tau, "targets": list(self.targets),
                         "gains": [{"name": n, "before": b, "after": a} for n, b, a in self.gains],
                         "before": self.before, "after": self.after,
                         "certified": self.certified, "certified_by": self.certified_by,
                         "certified_value": self.certified_value,
                         "history": [list(h) for h in self.history], "rounds": self.rounds,
                         "notes": list(self.notes), "seconds": self.seconds,
                         "method": self.extra.get("method", "nonsmooth"),
                         "designed_sha256": None if self.text is None else
                         hashlib.sha256(self.text.encode()).hexdigest(),
                         "diff": self.diff()})

    def to_text(self) -> str:
        at = f" at tau = {self.tau:.6g} s" if self.tau is not None else ""
        lines = [self.name]
        for t in self.targets:
            sign = "<=" if t["kind"] == "tracking" else ">="
            w = "" if t["weight"] == 1.0 else f" (weight {t['weight']:g})"
            lines.append(f"  target: {Target(t['kind'], t['goal']).label} {sign} "
                         f"{t['goal']:.6g}{at if t['kind'] != 'margin' else ''}{w}")
        lines.append(f"\n  {'':<24} {'before':>12} {'after':>12}")
        for key, label in (("delay_margin", "delay margin [s]"),
                           ("decay", "decay at tau [1/s]"),
                           ("loop_decay", "whole loop decay [1/s]"),
                           ("tracking_gain", "tracking gain q_d->zeta")):
            if key in self.before or key in self.after:
                lines.append(f"  {label:<24} {_fmt(self.before.get(key)):>12} "
                             f"{_fmt(self.after.get(key)):>12}")
        for name, b, a in self.gains:
            lines.append(f"  {name:<24} {_fmt(b):>12} {_fmt(a):>12}")
        what = ("the LMI value per outer iteration" if self.extra.get("method") == "lmi"
                else "the objective per iteration")
        lines.append(f"  optimisation: {sum(len(h) - 1 for h in self.history)} iterations in "
                     f"{self.rounds} round{'s' if self.rounds != 1 else ''} ({what}: "
                     "--json's history)")
        for n in self.notes:
            lines.append(f"  note: {n}")
        for t in self.targets:
            if len(self.targets) > 1 or not t["certified"]:
                state = "certified" if t["certified"] else "NOT certified"
                lines.append(f"  {t['kind']}: {state}" + (
                    f" ({t['certified_by']}: {_fmt(t['certified_value'])})"
                    if t["certified_value"] is not None else ""))
        if self.certified:
            lines.append("Verdict: " + ("every target" if len(self.targets) > 1 else "target")
                         + " met and certified" + (
                             f" ({self.certified_by}: {_fmt(self.certified_value)})."
                             if len(self.targets) == 1 else "."))
        else:
            lines.append("Verdict: " + ("the targets are" if len(self.targets) > 1 else
                                        "the target is") + " NOT certified"
                         + (f" (best certified {_fmt(self.certified_value)})"
                            if len(self.targets) == 1 and self.certified_value is not None
                            else "") + ".")
        return "\n".join(lines)


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return f"{v:.6g}"


def parse_target(text: str) -> tuple[str, float]:
    """The kind and goal of a single target (`parse_targets`): ``"margin=0.6"`` ->
    ("margin", 0.6)."""
    targets = parse_targets(text)
    if len(targets) != 1:
        raise SpecError("expected one target", key="--target")
    return targets[0].kind, targets[0].goal


def design(source, target: str = "margin=1", *, tau: float | None = None,
           tune: str = "weights", max_gain: float = 10.0, values: dict | None = None,
           max_iter: int = 60, progress=None, method: str = "nonsmooth") -> DesignResult:
    """Design the gains of a network file for ``target`` (module docstring;
    `delaystab.gain_design.targets`).

    target: ``margin=H`` (every constant delay in [0, H] [s], along the ray of the file's
        delays), ``decay=ALPHA`` (every solution decays like e^{-ALPHA t} [1/s] at the delay
        ``tau``, default the file's largest delay), ``tracking=E`` (the L2 gain from q_d to
        zeta at ``tau`` at most E), or several, comma-separated, each with a weight ``W*``.
    tune: ``weights`` | ``pinning`` | ``lambda`` | ``all``.
    max_gain: the bound on every gain (its matrix's largest eigenvalue).
    values: the file's parameters (``--set``).
    method: ``nonsmooth`` (the exact quantities, module docstring) or ``lmi`` (the LMI
        synthesis of `delaystab.gain_design.lmi_synthesis`, for one margin or decay target; its
        history is the solver's LMI value per outer iteration).
    """
    from ..spec import network_file as specs
    from ..model.network import Network
    from ..symbolic.error_dde import derive
    from .optimize import minimize
    t0 = time.perf_counter()
    targets = parse_targets(target)
    kinds = {t.kind for t in targets}
    if method not in ("nonsmooth", "lmi"):
        raise SpecError(f"unknown {method!r}: nonsmooth or lmi", key="--method")
    if method == "lmi" and (len(targets) != 1 or kinds == {"tracking"}):
        raise SpecError("the LMI synthesis designs for one margin or decay target",
                        key="--method")
    path = Path(source)
    text = path.read_text(encoding="utf-8")
    net = specs.with_values(specs.loads(text, file=str(path)), values or {})
    from ..model.switching import refuse_certificate
    refuse_certificate(net, "design")            # one mode's certificate is no answer
    if not isinstance(net, Network):
        raise SpecError("design tunes a network's gains; the file is a raw system",
                        file=str(path))
    if tune not in TUNE:
        raise SpecError(f"unknown {tune!r}: one of {', '.join(TUNE)}", key="--tune")
    if tau is not None and not (math.isfinite(tau) and tau > 0):
        raise SpecError(f"must be a positive delay, got {tau!r}", key="--tau")
    if kinds == {"margin"} and tau is not None:
        raise SpecError("--tau is for a decay or tracking target (a margin is over every "
                        "delay up to H)", key="--tau")
    gains = tunable(net, tune, max_gain) if tune != "lambda" else []
    if not gains and tune != "lambda":
        raise SpecError(f"the file has no {'pinning gains' if tune == 'pinning' else 'gains'} "
                        "to tune", key="--tune", file=str(path))
    base = derive(net).numeric()
    if not base.terms:
        raise SpecError("the system has no delayed term: nothing to design for",
                        file=str(path))
    if "tracking" in kinds and not base.forcing:
        raise SpecError("a tracking target needs the reference forcing of the cross-coupled "
                        "scheme (the self-delayed scheme's error does not see q_d)",
                        key="--target", file=str(path))
    if "tracking" in kinds and tune == "lambda":
        raise SpecError("lambda does not enter the tracking gain of the error DDE: tune "
                        "weights, pinning or all", key="--tune")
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
        family = family_of(net, gains, p0)
    before = measure(targets, at, base, scale)
    history, rounds, p = [], 0, p0.copy()
    raise_by = {t.kind: RAISE[0] for t in targets}
    optimising = 0.0                   # [s] in the optimiser (the rest: certify, measures)
    status = {}
    data = text
    for rounds in range(1, ROUNDS + 1):
        aims = tuple(t.raised(raise_by[t.kind]) for t in targets)
        t_opt = time.perf_counter()
        if family is not None and method == "lmi":
            p = _lmi_gains(family, aims[0], at, p, notes, history)
        elif family is not None:
            result = minimize(objective(family, aims, at, p0, PULL), p, lower, upper,
                              max_iter=max_iter)
            history.append(tuple(float(v) for v in result.history))
            if objective(family, aims, at, p0, 0.0)(result.p)[0] > 0:
                # an aim is not reached: the best the gains can do, without the pull
                result = minimize(objective(family, aims, at, p0, 0.0), result.p,
                                  lower, upper, max_iter=max_iter)
                history.append(tuple(float(v) for v in result.history))
            p = np.clip(_rounded(result.p), lower, upper)
        optimising += time.perf_counter() - t_opt
        decay_aim = next((a.goal for a in aims if a.kind == "decay"), None)
        lam = _lambda(net, tune, decay_aim, max_gain, notes)
        # the designed file is the one source: what is certified is what it says
        data = designed_text(text, str(path), gains, p, lam, net.dof)
        designed = specs.with_values(specs.loads(data, file=str(path)), values or {})
        status, results = _certify(designed, targets, at, scale)
        if progress:
            progress(f"round {rounds}", rounds / ROUNDS)
        if all(ok for ok, _, _ in status.values()) or family is None:
            break
        reached = measure(targets, at, derive(designed).numeric(), scale)
        hopeless = False
        for t in targets:
            ok, _, value = status[t.kind]
            if ok:
                continue
            if value is None:          # no criterion certifies this kind of claim at all here
                why = next((r.note for res in results for r in res.rows
                            if r.note and r.certificate is None), "")
                notes.append(f"certify proves no {t.kind} certificate of this system at any "
                             "level" + (f" ({why})" if why else "") + ": raising the aim "
                             "cannot help")
                hopeless = True
            elif not t.met(reached[QUANTITY[t.kind]]):
                hopeless = True        # the exact optimum itself falls short: no use raising
            else:
                raise_by[t.kind] = RAISE[min(rounds, len(RAISE) - 1)]
        if hopeless:
            break
    after = measure(targets, at, derive(designed).numeric(), scale)
    _loop_decay(designed, before, after, net)
    loop = after.get("loop_decay", math.inf)
    goal_decay = next((t.goal for t in targets if t.kind == "decay"), None)
    if goal_decay is not None and loop < goal_decay * (1 - 1e-9) \
            and loop < after["decay"] * (1 - 1e-9):
        notes.append(f"the whole loop decays at {after['loop_decay']:.6g} 1/s only: its slowest "
                     "mode is the sliding surface's -lambda or the boundary layer's -K/phi, "
                     "which the coupling gains do not move"
                     + ("" if tune in ("lambda", "all") else " (--tune lambda or all raises "
                        "lambda)"))
    for t in targets:
        if status.get(t.kind, (False,))[0]:
            continue
        value = after[QUANTITY[t.kind]]
        if t.kind == "decay":
            value = min(value, after.get("loop_decay", math.inf))
        notes.append(f"{t.kind}: the exact optimum meets the target but no certificate reaches "
                     "it" if t.met(value) else
                     f"{t.kind}: the exact optimum within --max-gain {max_gain:g} does not meet "
                     "the target")
    if kinds - {"margin"} and abs(at - scale) > 1e-12 * scale:
        notes.append(f"the {' and '.join(sorted(kinds - {'margin'}))} certificates are of the "
                     f"designed file at tau = {at:.12g} s: delaystab verify CERT DESIGNED "
                     f"--tau {at:.12g}")
    rows = tuple({"kind": t.kind, "goal": t.goal, "weight": t.weight,
                  "certified": status[t.kind][0], "certified_by": status[t.kind][1],
                  "certified_value": status[t.kind][2]} for t in targets)
    first = rows[0]
    return DesignResult(
        name=net.name, target="+".join(t.kind for t in targets), goal=targets[0].goal,
        tau=at if kinds != {"margin"} else None,
        gains=tuple((g.name, g.value, float(v)) for g, v in zip(gains, p)),
        before=before, after=after, certified=all(r["certified"] for r in rows),
        certified_by=first["certified_by"], certified_value=first["certified_value"],
        history=tuple(history), rounds=rounds, network=designed,
        certify_result=results[0] if results else None, notes=tuple(notes),
        seconds=time.perf_counter() - t0, text=data, targets=rows, source=str(path),
        original=text,
        certify_results=tuple(results),
        extra={"method": method, "optimisation_seconds": optimising})


#: the weight of the pull towards the file's gains (relative to the targets' shortfalls)
PULL = 1e-2


def _lmi_gains(family, aim, at, p, notes, history):
    """The gains of the LMI synthesis for ``aim`` (rounded into the box); its LMI values
    per outer iteration go to ``history``, its status to ``notes`` when it falls short."""
    from .lmi_synthesis import synthesize
    try:
        synth = synthesize(family, aim.kind, aim.goal, at if aim.kind == "decay" else None,
                           p0=p)
    except ValueError as err:
        raise SpecError(f"the LMI synthesis does not apply: {err}", key="--method") from None
    history.append(tuple(float(v) for v in synth.history))
    if synth.lmi_value is None or synth.lmi_value < aim.goal:
        notes.append(f"the LMI synthesis reached {synth.lmi_value} only ({synth.status})")
    return np.clip(_rounded(synth.p), family.lower, family.upper)


def _certify(designed, targets, at, scale):
    """({kind: (certified, by, value)}, [CertifyResult, ...]): certify's table on the
    designed network (a margin target), and at the design's delay ``at`` (decay and
    tracking targets; the same run when ``at`` is the file's delay)."""
    from ..spec import network_file as specs
    from ..lmi.table import certify
    from ..symbolic.error_dde import derive
    kinds = {t.kind for t in targets}
    same = abs(at - scale) <= 1e-12 * scale
    decay = next((t.goal for t in targets if t.kind == "decay"), None)
    track = "reference" if "tracking" in kinds else False
    runs = []
    if "margin" in kinds:
        goal = next(t.goal for t in targets if t.kind == "margin")
        runs.append((designed, {"tau_max": max(10.0, 2 * goal)} | (
            {"decay": decay, "l2": track} if same else {})))
    if (kinds - {"margin"}) and not (same and "margin" in kinds):
        checked = designed if same else specs.at_tau(designed, at)
        runs.append((checked, {"decay": decay, "l2": track}))
    results = [certify(derive(net), **options) for net, options in runs]
    status = {}
    for t in targets:
        found = [certified(r, t, at) for r in results]
        status[t.kind] = max(found, key=lambda f: (f[0], f[2] is not None))
    return status, results


def _lambda(net, tune, aim, max_gain, notes):
    """The controller's lambda per joint raised to ``aim`` for a decay target (tune lambda or
    all; ``aim`` None: no decay target), or None to keep the file's."""
    setup = getattr(net, "setup", None)
    if tune not in ("lambda", "all") or aim is None or setup is None \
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


def designed_text(text: str, file: str, gains, p, lam=None, n: int = 1) -> str:
    """The file's text with the designed gains ``p`` (and lambda per joint, if tuned)
    written in place of its values (`delaystab.spec.yaml_edit.edit`: comments, layout and every
    other value as the user wrote them); ``n`` the joints per agent."""
    from ..spec.yaml_edit import edit, plain
    from ..spec.yaml_source import parse_yaml
    data = plain(parse_yaml(text, file=file))
    changes = value_changes(data, gains, p, n)
    if lam is not None:
        given = (data.get("controller") or {}).get("lambda")
        changes.append((["controller", "lambda"], list(lam) if isinstance(given, list) or
                        len(set(lam)) > 1 else lam[0]))
    return edit(text, changes, file=file)
