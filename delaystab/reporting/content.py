"""The report's content: everything the tool knows about one file, collected for the page.

`build` runs the stages in the order data flows — derive, exact, certify, simulate and
validate, proofs — and returns a `ReportData` (`delaystab.reporting.data`), which
`delaystab.reporting.html.render` turns into one self-contained HTML page and
`delaystab.reporting.pdf.write_pdf` into a PDF.

Each analysis runs once: certify and validate take the exact analysis (and validate
certify's result, whose best certificate it tests) from the stages before them. A file
stating uncertainty gets the robust section (`robust_section`). Size: about 450 lines because it still re-phrases the stages' results for the template (the peak-gain
labels, the crossings' directions, the verdict sentence); those belong with the results'
own text.
"""

from __future__ import annotations

import json
import time

from ..errors import DelaystabError, SpecError
from ..model.network import Network
from ..presentation.plotting import detached_figures
from .data import ReportData, ReportDraft, provenance as _provenance
from .matrices import equation, matrices
from .setting import setting as _setting
from ..model.switching import SwitchingNetwork

__all__ = ["build"]

STAGES = ("derive", "exact", "certify", "simulate", "proofs")


def _delay_text(name: str, delay) -> str:
    if delay.varying:
        return f"{name} = {delay.label()} (time-varying; bounds in s)"
    return f"{name} = {delay.label()} s"


#: The Padé comparison (eight orders, each a scan of the delays with a dense eigenvalue
#: problem of n (order + 1) states) is in the report up to this many states, and with
#: --quick up to `PADE_QUICK_STATES` (at 30 states it costs 11 s of a 32 s report --quick).
PADE_STATES = 30
PADE_QUICK_STATES = 20
#: The stability chart's grid of delays (plus points at the ends of every stability
#: interval). With --quick, a system whose chart collocation has `QUICK_CHART_ROWS` rows or
#: more (n (40 + 1): 15 states) gets `QUICK_CHART_POINTS`: at 30 states a point costs
#: 0.15-0.8 s (`benchmarks/chart_speed.py`).
CHART_POINTS = 81
QUICK_CHART_POINTS = 31
QUICK_CHART_ROWS = 600


@detached_figures()
def build(source, *, values: dict | None = None, quick: bool = False, progress=None,
          command: str | None = None, thorough: bool = False, sweeps=(),
          designs=()) -> ReportData:
    """Run every stage for a network file (path) and collect the report's content.

    Parameters
    ----------
    values: parameter values (``--set``).
    quick: skip the long simulations (the nonlinear runs and the validation) and the seed's
        proofs (the same for every file; `delaystab proofs` runs them), and the Padé
        comparison above `PADE_QUICK_STATES` states.
    thorough: certify with the whole LMI hierarchy (`delaystab.lmi.certify`'s ``thorough``).
    sweeps: stored sweeps of this file (``delaystab sweep --out``, .nc or .zarr) whose charts
        and summaries the report includes; a sweep of another file is refused (`SpecError`).
    designs: ``delaystab design --json`` outputs whose designed file this file is (SHA-256
        checked): the report shows each design's before/after and its trajectory.
    progress: called with (stage name, fraction done) as the stages run.

    Every figure is drawn on a `matplotlib.figure.Figure` pyplot does not manage
    (`delaystab.presentation.plotting.detached_figures`).
    """
    from ..spec import network_file as specs
    from ..exact_analysis.chart import abscissa_curve
    from ..exact_analysis.analysis import exact, of_graph
    from ..model.limit_set import of as limit_of
    from ..lmi import certify
    from ..symbolic.error_dde import derive
    from . import inclusions
    from ..exact_analysis.stability_chart import stability_figure
    from .figures import network_graph, png_data_uri

    def step(name, k):
        if progress:
            progress(name, k / len(STAGES))

    seconds = {}
    path = str(source)
    spec = specs.load(source)
    if isinstance(spec, SwitchingNetwork):     # the modes and the switched certificate
        from .switching import build_switching
        return build_switching(spec, path, command, values, quick, progress)
    data = ReportDraft(title=spec.name, file=path,
                      command=command or f"delaystab report {path} -o report.html",
                      verdict="", verdict_ok=False)
    data.sections["warnings"] = list(spec.warnings)

    # 1-2. the setting and the derivation
    step("derive", 0)
    t0 = time.perf_counter()
    dde = derive(spec, values or {})
    num = dde.numeric()
    data.sections["setting"] = _setting(dde.spec)
    if isinstance(dde.spec, Network):
        data.figures["graph"] = png_data_uri(network_graph(dde.spec))
    data.sections["derivation"] = {
        "equation": equation(dde),
        "delays": [_delay_text("τ" if len(dde.terms) == 1 else f"τ{k + 1}", term.delay)
                   for k, term in enumerate(dde.terms)],
        "matrices": matrices(dde),
        "text": dde.to_text(),
        "notes": dde.notes(),
        "consensus_dimension": num.consensus_dimension,
        "limit": None if not num.consensus_dimension else limit_of(dde),
        "decouples": num.decouples,
        "states": dde.n_states,
    }
    seconds["derive"] = time.perf_counter() - t0

    # 3. the exact analysis
    step("exact", 1)
    t0 = time.perf_counter()
    if not num.terms:
        raise SpecError("the system has no delayed term: nothing to report on", file=path)
    pade_states = PADE_QUICK_STATES if quick else PADE_STATES
    analysis = of_graph(exact(num, pade=num.n_states <= pade_states, gains=True), dde)
    analysis = _proven(dde, analysis)
    data.sections["pade_note"] = None if num.n_states <= pade_states else (
        f"Padé comparison not computed: {num.n_states} states, above {pade_states}"
        + (" with --quick" if quick else "") + " (its cost grows with the cube of the states "
        "times the order); `delaystab exact FILE --pade` computes it.")
    points = CHART_POINTS
    if quick and num.n_states * 41 >= QUICK_CHART_ROWS:
        points = QUICK_CHART_POINTS
    curve = abscissa_curve(num, analysis, points=points)
    data.sections["chart_points"] = points
    data.figures["chart"] = png_data_uri(stability_figure(analysis, curve))
    ex = analysis.to_json()                 # as `delaystab exact --json` prints it, unchanged
    words = {1: "into the right half-plane", -1: "back to the left half-plane",
             0: "touching (no change)"}
    crossings = [dict(c, direction_text=words.get(c["direction"], str(c["direction"])))
                 for c in ex.get("crossings", [])]
    data.sections["gains"] = _gains(num, spec, ex.get("peak_gains", []))
    data.sections["exact"] = {"summary": analysis.summary(), "json": ex, "crossings": crossings,
                              "spectrum_verdict": analysis.nominal_verdict(),
                              "proven": None if analysis.proven is None else (
                                  analysis.proven.digits() if analysis.proven.proven
                                  else analysis.proven.reason)}
    seconds["exact"] = time.perf_counter() - t0

    # 4. certificates
    step("certify", 2)
    t0 = time.perf_counter()
    certified = None
    try:
        certified = certify(dde, l2=True, exact=analysis, thorough=thorough)
        rows = []
        for r in certified.table:
            c = r.pop("row").certificate
            r["json"] = None if c is None else json.dumps(c.to_json(), indent=1)
            rows.append(r)
        data.sections["certify"] = {"rows": rows, "nominal_certified": certified.nominal_certified,
                                    "nominal_by": certified.nominal_by,
                                    "nominal_tau": certified.nominal_tau,
                                    "notes": list(certified.notes),
                                    "exact_text": certified.exact_text(),
                                    "capped": any(r["capped"] for r in rows),
                                    "reduction": certified.system.reduction,
                                    "certified_states": certified.system.n}
    except DelaystabError as err:
        data.sections["certify"] = {"error": str(err), "rows": [], "nominal_certified": False}
    seconds["certify"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    try:
        data.sections["robust"] = robust_section(spec, values, quick)
    except DelaystabError as err:
        data.sections["robust"] = {"error": str(err)}
    seconds["robust"] = time.perf_counter() - t0

    # 5. simulations
    step("simulate", 3)
    t0 = time.perf_counter()
    data.sections["simulate"] = _simulations(spec, dde, quick, data.figures, values,
                                             exact=analysis, certified=certified)
    data.sections["engines"] = _engines(spec, quick, values)
    seconds["simulate"] = time.perf_counter() - t0
    data.sections["sweeps"] = inclusions.sweeps(sweeps, path, data.figures)
    data.sections["designs"] = inclusions.designs(designs, path, data.figures)

    # 6. proofs
    step("proofs", 4)
    t0 = time.perf_counter()
    # the seed's proofs are the same for every file (a minute of sympy): --quick leaves them
    # to `delaystab proofs`, and the section says so
    data.sections["proofs"] = [] if quick else _proofs()
    data.sections["proofs_skipped"] = quick
    seconds["proofs"] = time.perf_counter() - t0
    step("done", 5)

    cert = data.sections["certify"]
    nominal = ", ".join(f"{t:.6g}" for t in analysis.nominal_taus)
    if cert.get("nominal_certified"):
        data.verdict = (f"Certified: at the nominal delay {nominal} s the system "
                        + (("converges to consensus" if analysis.consensus_possible else
                            "converges to the kernel of A + sum B_k (the agents need not agree)")
                           if num.has_consensus_mode else "is asymptotically stable")
                        + f" ({cert['nominal_by']}). Exact analysis: {analysis.summary()}.")
        data.verdict_ok = True
    else:
        data.verdict = (f"Not certified at the nominal delay {nominal} s. Exact analysis: "
                        f"{analysis.summary()}.")
    data.seconds = seconds
    data.provenance = _provenance(data.command, seconds, path)
    return data.result()


def robust_section(spec, values, quick: bool) -> dict | None:
    """The robust section of a file stating uncertainty (None without): the uncertain error
    DDE (its text: how each parameter enters), the box, the certified robust bound of the
    largest delay [s] (`delaystab.lmi.robust.certify_robust`: the best of Jensen, Wirtinger
    and N = 2 at the box's vertices) beside what it is compared with
    (`delaystab.exact_analysis.worst_case.comparison_margin`: for a two-delay box the exact
    margin along the box's scaling, else the smallest exact delay margin found over the box;
    4 random starts with --quick, else its default), their ratio and the vertex count."""
    if not getattr(spec, "uncertainty", None):
        return None
    from ..exact_analysis.worst_case import comparison_margin
    from ..lmi.robust import certify_robust
    from ..spec.network_file import with_values
    from ..symbolic.uncertain import derive_uncertain
    u = derive_uncertain(with_values(spec, values or {}))
    worst = comparison_margin(u, **({"starts": 4} if quick else {}))
    report = certify_robust(u, worst=worst)
    kept = None if report.order is None else report.functional_name(report.order)
    c, w = report.certified_margin, worst.value
    finite = c is not None and c != float("inf") and w != float("inf")
    return {"every_delay": c == float("inf"), "gap_seconds": w - c if finite else None,"dde": u.to_text(), "box": u.uncertainty.statement(),
            "entering": [{"parameter": p, "interval": i, "how": h} for p, i, h in u.entering()],
            "certified": report.certified_margin, "worst": worst.value,
            "compared": "exact" if worst.quantity == "exact margin" else "worst found",
            "varying": bool(report.varying),
            "worst_point": {k: float(v) for k, v in worst.point.items()},
            "gap": report.gap, "vertices": report.vertices, "box_certified": report.box_certified,
            "functional": kept if kept or report.certified_margin is None else "consensus",
            "theorem": None if report.theorem is None else report.theorem["statement"],
            "refused": report.refused, "json": json.dumps(report.to_json(), indent=1)}


_GAIN_LABELS = {
    ("d", "state"): ("the forcing d(t)", "the error state ζ (all states)"),
    ("d", "disagreement"): ("the forcing d(t)", "the disagreement (ζ projected off the "
                            "consensus subspace)"),
}


def _gains(num, spec, gains: list[dict]) -> list[dict]:
    """The peak gains as rows with readable labels. The reference-to-position gain of
    `delaystab.exact_analysis.frequency` is that of the stacked output [q_1; ...; q_p] (sqrt(p) times a
    robot's gain when the robots move alike); the report gives each robot's (the largest
    over the robots, seed's q_d -> q_i) and the stacked one, each labelled."""
    rows = []
    for g in gains:
        key = (g["input"], g["output"])
        if key != ("reference", "position"):
            src, dst = _GAIN_LABELS.get(key, key)
            rows.append({"from": src, "to": dst, "peak": g["value"], "omega": g["omega"]})
            continue
        p = len(spec.agents) if isinstance(spec, Network) else 1
        if g["value"] is not None and p > 1:
            value, omega = per_robot_gain(num, p)
            rows.append({"from": "the reference q_d", "to": "one robot's position q_i (the "
                         "largest over the robots)", "peak": value, "omega": omega})
        rows.append({"from": "the reference q_d", "to": f"the stacked positions [q_1; …; q_{p}] "
                     f"of all {p} robots (√{p} × a robot's gain when they move alike)"
                     if p > 1 else "the position q", "peak": g["value"], "omega": g["omega"]})
    return rows


def per_robot_gain(num, p: int) -> tuple[float, float]:
    """sup over omega and over the robots i of the largest singular value of the response
    from q_d to q_i (n x n; exact, `delaystab.exact_analysis.frequency.response`), refined around the grid's
    best point. Returns (gain, omega [rad/s])."""
    import numpy as np
    from scipy.optimize import minimize_scalar

    from ..exact_analysis.frequency import default_frequencies, response

    n = num.n_states // p

    def gain(w):
        H = response(num, [w], input="reference", output="position")[:, :, 0]
        return max(float(np.linalg.svd(H[i * n:(i + 1) * n], compute_uv=False)[0])
                   for i in range(p))

    grid = default_frequencies(num, 300)
    values = np.array([gain(w) for w in grid])
    k = int(values.argmax())
    best, best_w = float(values[k]), float(grid[k])
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    if hi > lo:
        res = minimize_scalar(lambda w: -gain(w), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10 * hi})
        if -res.fun > best:
            best, best_w = float(-res.fun), float(res.x)
    return best, best_w


def _simulations(spec, dde, quick, figures, values, exact=None, certified=None) -> dict:
    """The seed-style figures (with and without the file's measurement error) and the
    validation table (from the report's own exact analysis and certify result, not
    computed again); the nonlinear runs are skipped with ``quick``."""
    import dataclasses

    from ..sim import plots, simulate
    from ..validation.agreement import validate
    from ..model.setup import Disturbances
    from .figures import png_data_uri

    out = {"ran": False, "figures": [], "validation": None, "quick": quick}
    if not isinstance(spec, Network) or not spec.setup.has_robots:
        out["reason"] = "the file has no robot section (a raw linear DDE): no arms to simulate"
    elif quick:
        out["reason"] = "--quick: the nonlinear simulations and the validation were skipped"
    else:
        with_error = simulate(spec, values=values)
        disturbances = spec.setup.disturbances
        if disturbances:
            clean = simulate(spec, dataclasses.replace(spec.setup, disturbances=Disturbances()),
                             values=values)
            affected, what = _affected(spec, disturbances)
            for k in range(spec.dof):
                figures[f"seed_joint{k + 1}"] = png_data_uri(plots.seed_joint(
                    with_error, clean, k, error_label=f"with {what}",
                    clean_label=f"without {what}"))
                out["figures"].append((f"seed_joint{k + 1}", f"Joint {k + 1}: positions against q_d "
                                       "and velocities, solid with the file's disturbances, dashed without "
                                       "(the seed's Figs. 1-3)"))
            figures["seed_torques"] = png_data_uri(plots.seed_torques(with_error, clean, affected,
                                                                      what=what))
            out["figures"].append(("seed_torques", f"Torques, {affected} (affected) in black; an "
                                   "enlarged window (the seed's Fig. 4)"))
        figures["overview"] = png_data_uri(plots.overview(with_error))
        out["figures"].append(("overview", "The closed loop with the file's settings: positions, "
                               "velocities, torques"))
        out["summary"] = with_error.summary(0)
        out["ran"] = True
        try:
            if certified is None:      # certify failed (its section says why)
                raise DelaystabError("certify found no result to validate against")
            v = validate(dde, exact=exact, certified=certified)     # derived once
            out["validation"] = v.to_json()
        except DelaystabError as err:
            out["validation_error"] = getattr(err, "problem", None) or str(err)
    return out


def _engines(spec, quick, values) -> dict | None:
    """URDF arms: the file's run on both physics engines side by side (Pinocchio's dynamics,
    the reference, and MuJoCo's step with the URDF's damping, friction and stops), one row
    each: final and tail disagreement [rad], peak torque [N m], limit events and whether
    the certified margin's premise holds, and the largest difference of the two
    trajectories [rad]. None for link-table arms; a reason instead of rows with ``quick``
    or without the mujoco extra."""
    import numpy as np

    from ..sim import simulate
    if not isinstance(spec, Network) or not spec.setup.has_robots or not spec.setup.robot.rigid:
        return None
    if quick:
        return {"rows": [], "reason": "--quick: the engines' runs were skipped"}
    rows, runs = [], []
    for engine in ("pinocchio", "mujoco"):
        try:
            run = simulate(spec, values=values, engine=engine)
        except SpecError as err:         # the mujoco extra is missing
            rows.append({"engine": engine, "error": err.problem})
            continue
        sm, limits = run.summary(0), run.limits[0]
        rows.append({"engine": run.dynamics, "final_disagreement": sm["final_disagreement"],
                     "tail_disagreement": sm["tail_disagreement"],
                     "max_torque": max(sm["max_torque"].values()),
                     "events": len(limits.events), "premise": limits.premise(),
                     "seconds": run.seconds.get("integrate")})
        runs.append(run)
    out = {"rows": rows, "difference": None}
    if len(runs) == 2:
        out["difference"] = float(np.nanmax(np.abs(runs[0].q - runs[1].q)))
    return out


def _affected(spec, disturbances) -> tuple[str, str]:
    """The agent the seed-style figures single out, and what disturbs the runs: the first
    agent (in the file's order) with a measurement error or an applied torque, else the
    first named by a saturation, else the first agent; "measurement error" when that is
    the only kind, else "disturbances"."""
    first = [d.agent for d in (*disturbances.measurements, *disturbances.torques)] or \
        [d.agent for d in disturbances.saturations]
    affected = next((a for a in spec.agents if a in first), spec.agents[0])
    what = "measurement error" if disturbances.kinds == ("measurement",) else "disturbances"
    return affected, what


def _proofs() -> list[dict]:
    """Every proof's entry (`delaystab.proofs.run`: a failed or crashing proof is an entry
    saying so, not the end of the report)."""
    from .. import proofs
    return proofs.run()


def _proven(dde, analysis):
    """``analysis`` with the stability set proven by a crossing-set certificate of the
    exact ``dde`` (`delaystab.lmi.crossing_set.prove`; certify's table reuses it), or as
    it is when there is no set along the ray to prove."""
    import dataclasses
    from fractions import Fraction

    from ..lmi.crossing_set import prove
    if analysis.stability is None:
        return analysis
    proven = prove(dde, limit=Fraction(analysis.stability.scale_max),
                   analysis=analysis.stability)
    return dataclasses.replace(analysis, proven=proven)
