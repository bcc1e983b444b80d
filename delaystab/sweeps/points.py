"""One chunk of a sweep, evaluated where a worker runs it: each point's spec built from
the file's text, the analyses run through the library, every variable a float (booleans
1/0, NaN where an analysis gives nothing), and any failure recorded with its error.

A chunk is a plain picklable `Task` (the file's text, not a parsed spec: a worker on
another machine needs nothing but delaystab installed). Within a chunk the parsed and
derived systems are reused between points that differ only in ``tau`` or parameters.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

#: each analysis's variables: (name, units, what)
VARIABLES = {
    "exact": (("spectral_abscissa", "1/s", "rightmost root's real part at the point's delays "
               "(disagreement dynamics when there is a consensus mode)"),
              ("stable", "1", "1 when asymptotically stable (to consensus) at the point"),
              ("delay_margin", "s", "exact delay margin along the ray of the delays (inf: "
               "stable for every delay; 0: unstable without delay)"),
              ("delay_independent", "1", "1 when stable for every constant delay")),
    "certify": (("certified", "1", "1 when certify's table proves the point's delay"),
                ("certified_delay", "s", "largest certified delay of the best range or "
                 "every-delay certificate (inf: every delay; NaN: none)")),
    "validate": (("agrees", "1", "1 when every simulation agrees with the analyses"),
                 ("linear_rate", "1/s", "measured rate of the linear error DDE at the "
                  "point's delay"),
                 ("nonlinear_rate", "1/s", "measured rate of the full loop at the point's "
                  "delay (NaN without robots)")),
    "simulate": (("max_tracking_error", "rad", "max over agents, joints and time of "
                  "|q - q_d|"),
                 ("final_disagreement", "rad", "max_i |q_i - mean_j q_j| at t_end"),
                 ("max_torque", "N m", "max over agents, joints and time of |u|"),
                 ("blew_up", "1", "1 when the run diverged before t_end")),
}


@dataclass(frozen=True)
class Task:
    """A chunk: points ``start`` .. ``start + len(points) - 1`` of the sweep."""

    index: int
    start: int
    points: tuple            # tuple of {name: value} dicts
    text: str
    file: str
    kinds: dict              # name -> "tau" | "parameter" | "path"
    fixed: dict              # --set values
    analyses: tuple[str, ...]


@dataclass
class ChunkResult:
    index: int
    start: int
    values: dict             # variable -> (len,) float array
    errors: list             # "" or the point's error
    seconds: float = 0.0
    worker: str = ""
    extra: dict = field(default_factory=dict)


def variables(analyses) -> list[tuple[str, str, str]]:
    return [v for a in analyses for v in VARIABLES[a]]


def evaluate(task: Task, on_point=None) -> ChunkResult | None:
    """Run every point of ``task`` (a failure is that point's error, not the chunk's).
    ``on_point(k, seconds)``, when given, is called after the k-th point (1-based) with the
    seconds it took; returning False abandons the chunk (the result is then None)."""
    import os
    import socket
    start = time.perf_counter()
    names = [v[0] for v in variables(task.analyses)]
    out = {n: np.full(len(task.points), np.nan) for n in names}
    errors = [""] * len(task.points)
    cache: dict = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for k, point in enumerate(task.points):
            began = time.perf_counter()
            try:
                row = _point(task, point, cache)
            except Exception as err:                       # recorded, never dropped
                errors[k] = _error_text(err)
                row = {}
            for n, v in row.items():
                out[n][k] = v
            if on_point is not None and on_point(k + 1, time.perf_counter() - began) is False:
                return None
    return ChunkResult(task.index, task.start, out, errors, time.perf_counter() - start,
                       f"{socket.gethostname()}:{os.getpid()}")


def _error_text(err: Exception) -> str:
    problem = getattr(err, "problem", None)
    key = getattr(err, "key", None)
    text = problem or str(err) or type(err).__name__
    if key and problem:
        text = f"{key}: {text}"
    return f"{type(err).__name__}: {text}"[:500]


def _spec(task: Task, point: dict, cache: dict):
    """The point's spec: paths written into the file's data, parameters given, every delay
    scaled to the point's ``tau`` (module docstring of `delaystab.sweeps.axes`)."""
    from ..spec import network_file as specs
    paths = tuple(sorted((n, v) for n, v in point.items() if task.kinds[n] == "path"))
    base = cache.get(paths)
    if base is None:
        text = task.text
        if paths:                    # written in place: an error's line is the file's
            from ..spec.yaml_edit import edit
            from .axes import split_path
            text = edit(text, [(split_path(n), float(v)) for n, v in paths], file=task.file)
        base = specs.loads(text, file=task.file)
        cache[paths] = base
    values = dict(task.fixed)
    values.update({n: v for n, v in point.items() if task.kinds[n] == "parameter"})
    spec = specs.with_values(base, values)
    if "weights" in point:
        spec = _weights_scaled(spec, point["weights"])
    return spec


def _weights_scaled(net, factor: float):
    """The network with every coupling weight times ``factor`` (> 0, exactly rational)."""
    import dataclasses

    from ..model.exact_numbers import exact_value
    if not factor > 0:
        raise ValueError(f"weights = {factor:g}: the weights' factor must be > 0 (a weight "
                         "must stay positive definite)")
    f = exact_value(factor)
    return dataclasses.replace(net, edges=tuple(dataclasses.replace(e, weight=e.weight * f)
                                                for e in net.edges))


def _numeric(task: Task, point: dict, cache: dict):
    """(spec without the tau scaling, its ErrorDDE, LinearDDE), derived once per spec."""
    from ..symbolic.error_dde import derive
    key = ("derived",) + tuple(sorted((n, v) for n, v in point.items() if n != "tau"))
    if key not in cache:
        spec = _spec(task, point, cache)
        dde = derive(spec)
        cache[key] = (spec, dde, dde.numeric())
    return cache[key]


def _scaled(task: Task, point: dict, cache: dict):
    """The point's spec with its delays at ``tau`` (the ray's point), and the factor."""
    from ..spec import network_file as specs
    spec = _spec(task, point, cache)
    if "tau" not in point:
        return spec
    return specs.at_tau(spec, point["tau"])


def _point(task: Task, point: dict, cache: dict) -> dict:
    for n, v in point.items():
        if not math.isfinite(v):
            raise ValueError(f"{n} = {v}: not a finite number")
    if "tau" in point and point["tau"] < 0:
        raise ValueError(f"tau = {point['tau']:g} s: a delay must be >= 0")
    row = {}
    for analysis in task.analyses:
        row.update(_ANALYSES[analysis](task, point, cache))
    return row


def _exact(task, point, cache) -> dict:
    """The point's roots (`exact_analysis.roots_at`) and the stability set along the ray of
    its system, computed and cross-checked once per system in the chunk (points that differ
    only in tau share it) up to the chunk's largest tau."""
    from ..exact_analysis.analysis import roots_at, stability_set
    from ..exact_analysis.crossings import default_scale_max
    _, _, num = _numeric(task, point, cache)
    if not num.terms:
        raise ValueError("the system has no delayed term")
    c_max = max(num.taus)
    key = ("stability",) + tuple(sorted((n, v) for n, v in point.items() if n != "tau"))
    if key not in cache:
        top = max((p.get("tau", 0.0) for p in task.points), default=0.0)
        scale = max(default_scale_max(c_max), 1.1 * top / c_max)
        cache[key] = stability_set(num, scale)
    st = cache[key]
    spectrum = roots_at(num, point.get("tau"))
    margin = st.delay_margin
    return {"spectral_abscissa": float(spectrum.spectral_abscissa),
            "stable": float(spectrum.stable),
            "delay_margin": math.inf if margin is None else margin,
            "delay_independent": float(bool(st.delay_independent))}


def _certify(task, point, cache) -> dict:
    from ..lmi.table import certify
    from ..symbolic.error_dde import derive
    spec = _scaled(task, point, cache)
    from ..model.switching import refuse_certificate
    refuse_certificate(spec, "a sweep's certify")    # one mode's certificate is no answer
    result = certify(derive(spec))
    best = math.nan
    for row in result.rows:
        if row.certificate is None or not row.applies or row.kind not in (
                "range", "delay-independent"):
            continue
        h = row.tau_certified
        if h is not None and (math.isnan(best) or h > best) and (
                row.kind == "delay-independent" or row.exact_interval[0] == 0):
            best = h
    return {"certified": float(result.nominal_certified), "certified_delay": best}


def _validate(task, point, cache) -> dict:
    from ..spec import network_file as specs
    from ..validation.agreement import validate
    spec = _scaled(task, point, cache)
    v = validate(spec)
    largest = specs.largest_delay(spec)
    first = next((c for c in v.checks if not c.delay and abs(c.tau - largest)
                  <= 1e-9 * max(largest, 1e-300)), None)        # the point's own delay
    return {"agrees": float(v.agrees),
            "linear_rate": math.nan if first is None or first.linear_rate is None
            else first.linear_rate,
            "nonlinear_rate": math.nan if first is None or first.nonlinear_rate is None
            else first.nonlinear_rate}


def _simulate(task, point, cache) -> dict:
    from ..sim import simulate
    spec = _scaled(task, point, cache)
    run = simulate(spec)
    s = run.summary(0)
    u = run.u[0]
    return {"max_tracking_error": s["max_tracking_error"],
            "final_disagreement": s["final_disagreement"],
            "max_torque": float(np.nanmax(np.abs(u))) if np.isfinite(u).any() else math.nan,
            "blew_up": float(bool(run.blew_up[0]))}


_ANALYSES = {"exact": _exact, "certify": _certify, "validate": _validate,
             "simulate": _simulate}
