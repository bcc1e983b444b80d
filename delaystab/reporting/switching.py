"""The report of a switching network: every mode's graph, equation and exact
analysis, the common Lyapunov-Krasovskii functional's certificates for arbitrary switching,
and the validation of the file's switching signal (`delaystab.validation.switching`), in the
compact template ``templates/switching.html.j2``.

The single-system report's sections (the stability chart, the certify table, the seed-style
figures) describe one system; for a switching file each would describe one mode, so they are
replaced here by their per-mode and switched counterparts.
"""

from __future__ import annotations

import json
import math
import time

from .data import ReportData, ReportDraft, provenance as _provenance


def build_switching(spec, path: str, command: str | None, values: dict | None = None,
                    quick: bool = False, progress=None) -> ReportData:
    """The `ReportData` of a switching network ``spec`` (the file ``path``). ``quick``:
    the validation's simulations are skipped."""
    from ..exact_analysis.analysis import exact
    from ..lmi.switching import certify_switching
    from ..spec.network_file import with_values
    from ..symbolic.switching import mode_systems
    from .figures import network_graph, png_data_uri
    from .setting import setting

    seconds = {}
    net = with_values(spec, values) if values else spec
    data = ReportDraft(title=spec.name, file=path,
                      command=command or f"delaystab report {path} -o report.html",
                      verdict="", verdict_ok=False)
    data.sections["warnings"] = list(spec.warnings)
    t0 = time.perf_counter()
    ddes = mode_systems(net)
    modes = []
    for k, (mode, dde) in enumerate(zip(net.modes, ddes)):
        if progress:
            progress(f"mode {k}", k / (len(ddes) + 2))
        analysis = exact(dde.numeric())
        margin = analysis.stability.delay_margin
        data.figures[f"graph{k}"] = png_data_uri(network_graph(mode))
        modes.append({"index": k, "setting": setting(mode), "figure": f"graph{k}",
                      "equation": dde.to_text(), "summary": analysis.summary(),
                      "margin": math.inf if margin is None else float(margin),
                      "abscissa": float(analysis.spectrum.spectral_abscissa)})
    seconds["derive and exact"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    cert = certify_switching(ddes, name=spec.name)
    from ..lmi.search import fmt_down
    from ..presentation.wording import delay
    rows = [{"criterion": r.label, "tau_certified": r.tau_certified, "seconds": r.seconds,
             "h": "not certified" if r.tau_certified is None else
             delay(fmt_down(r.tau_certified), capped=r.capped),
             "note": r.note,
             "json": None if r.certificate is None else json.dumps(r.certificate.to_json(),
                                                                 indent=1)}
            for r in cert.rows]
    seconds["certify"] = time.perf_counter() - t0
    validation = None
    if not quick and net.setup.has_robots:
        if progress:
            progress("validate", len(ddes) / (len(ddes) + 2))
        from ..validation.switching import validate_switching
        t0 = time.perf_counter()
        validation = validate_switching(net).to_json()
        seconds["validate"] = time.perf_counter() - t0
    switching = ("arbitrarily" if isinstance(net.switching, str) else
                 f"with a minimum dwell time of {net.switching:g} s (certified for arbitrary "
                 "switching, which covers it)")
    data.sections["switching"] = {"modes": modes, "rule": switching, "rows": rows,
                                  "ok": cert.ok, "nominal_tau": cert.nominal_tau,
                                  "consensus": bool(cert.consensus_dimension),
                                  "validation": validation, "quick": quick}
    best = cert.best
    subject = ("is asymptotically stable" if not cert.consensus_dimension else
               "converges to consensus" if cert.limit is None or cert.limit.consensus else
               "converges to the kernel of A + sum B_k (the agents need not agree)")
    if cert.ok:
        data.verdict = (f"Certified: for every switching signal among the {len(modes)} modes the "
                        f"system {subject} at the nominal delay {cert.nominal_tau:.6g} s "
                        f"({best.label}, every constant delay in [0, {fmt_down(best.tau_certified)}] "
                        "s, a common Lyapunov-Krasovskii functional).")
        data.verdict_ok = True
    else:
        data.verdict = (f"Not certified for arbitrary switching at the nominal delay "
                        f"{cert.nominal_tau:.6g} s" + ("" if best is None else
                                                       f" (certified up to "
                                                       f"{delay(fmt_down(best.tau_certified), capped=best.capped)} s)")
                        + "; each mode alone: " + "; ".join(m["summary"] for m in modes) + ".")
    if progress:
        progress("done", 1.0)
    data.seconds = seconds
    data.provenance = _provenance(data.command, seconds, path)
    return data.result()
